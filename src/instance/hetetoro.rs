//! The public HeteTORO files (Gao et al., IROS 2023, arc-l/TRLB branch
//! `heteTORO`): one start/goal pair of objects of many shapes per file.
//!
//! Each object's outline is read as the source drew it when it made the
//! tables: a `disc` of equal length and width is the circle inscribed in the
//! source's octagon (radius `cos(pi/8)` times half its diameter), any other
//! `disc` (an ellipse) that octagon itself (the ellipse's points at 0, 45,
//! ..., 315 degrees of its frame), a `cuboid` the rectangle of its length
//! and width, and a named shape the outline `points` of `shapes/NAME.json`
//! scaled by the larger of its length and width. Poses are `initial_pose`
//! and `goal_pose`.

use super::json::ccw;
use super::{Instance, InstanceError, Shapes, Workspace};
use crate::geometry::overlay::{self, Grid};
use crate::geometry::shape::Shape;
use crate::geometry::{Point, check_simple_ring};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Deserialize)]
struct HeteToroJson {
    #[serde(rename = "Workspace_Width")]
    width: f64,
    #[serde(rename = "Workspace_Height")]
    height: f64,
    #[serde(rename = "number_of_objects", default)]
    number_of_objects: Option<usize>,
    object_list: Vec<ObjectJson>,
}

#[derive(Deserialize)]
struct ObjectJson {
    #[serde(rename = "Object_Shape")]
    shape: String,
    #[serde(rename = "Object_Length")]
    length: f64,
    #[serde(rename = "Object_Width")]
    width: f64,
    initial_pose: [f64; 3],
    goal_pose: [f64; 3],
}

#[derive(Deserialize)]
struct OutlineJson {
    points: Vec<[f64; 2]>,
}

/// Whether a file's JSON text is a HeteTORO instance (it lists `object_list`).
pub(crate) fn looks_like_hetetoro(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.get("object_list").map(|l| l.is_array()))
        .unwrap_or(false)
}

impl Instance {
    /// Reads a HeteTORO instance file (see the module doc), the named shapes'
    /// outlines from `shapes` or, when `None`, from the `shapes` folder beside
    /// the dataset (the nearest folder of that name in the file's folder or
    /// one above it).
    ///
    /// # Errors
    /// I/O and JSON failures, a named shape with no outline, and everything
    /// [`Instance::validate`] rejects (objects that overlap at their starts or
    /// goals, named by pair, or that leave the workspace).
    pub fn load_hetetoro(path: &Path, shapes: Option<&Path>) -> Result<Self, InstanceError> {
        let text = read(path)?;
        let raw: HeteToroJson = serde_json::from_str(&text)
            .map_err(|e| InstanceError::Json(format!("{}: {e}", path.display())))?;
        if raw
            .number_of_objects
            .is_some_and(|k| k != raw.object_list.len())
        {
            return Err(InstanceError::Json(format!(
                "{}: number_of_objects is {} but object_list holds {} objects",
                path.display(),
                raw.number_of_objects.unwrap_or(0),
                raw.object_list.len()
            )));
        }
        let folder = match shapes {
            Some(s) => Some(s.to_path_buf()),
            None => shapes_beside(path),
        };
        let mut outlines = Vec::with_capacity(raw.object_list.len());
        for (i, o) in raw.object_list.iter().enumerate() {
            outlines.push(outline(i, o, folder.as_deref())?);
        }
        let pose_point = |p: [f64; 3]| Point::new(p[0], p[1]);
        let shapes = Shapes {
            outlines,
            start_angles: raw.object_list.iter().map(|o| o.initial_pose[2]).collect(),
            goal_angles: raw.object_list.iter().map(|o| o.goal_pose[2]).collect(),
            buffer_angles: Vec::new(),
        };
        Instance::with_shapes(
            Workspace::Rect {
                width: raw.width,
                height: raw.height,
            },
            Vec::new(),
            raw.object_list
                .iter()
                .map(|o| pose_point(o.initial_pose))
                .collect(),
            raw.object_list
                .iter()
                .map(|o| pose_point(o.goal_pose))
                .collect(),
            Vec::new(),
            shapes,
        )
    }
}

fn read(path: &Path) -> Result<String, InstanceError> {
    std::fs::read_to_string(path).map_err(|source| InstanceError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// The `shapes` folder beside a dataset file: in its folder or the nearest
/// one above that holds it.
fn shapes_beside(path: &Path) -> Option<PathBuf> {
    path.ancestors()
        .skip(1)
        .map(|d| d.join("shapes"))
        .find(|d| d.is_dir())
}

/// Object `i`'s outline (see the module doc).
fn outline(i: usize, o: &ObjectJson, folder: Option<&Path>) -> Result<Shape, InstanceError> {
    match o.shape.as_str() {
        "disc" if o.length == o.width => Ok(Shape::Disc(
            (std::f64::consts::PI / 8.0).cos() * 0.5 * o.length,
        )),
        "disc" => {
            let (a, b) = (0.5 * o.length, 0.5 * o.width);
            Ok(Shape::Polygon(
                (0..8)
                    .map(|k| {
                        let t = std::f64::consts::FRAC_PI_4 * k as f64;
                        Point::new(a * t.cos(), b * t.sin())
                    })
                    .collect(),
            ))
        }
        "cuboid" => Ok(Shape::Rectangle([o.length, o.width])),
        name => {
            let unknown = || InstanceError::UnknownShape {
                object: i,
                name: name.to_string(),
                folder: folder.map_or("(no shapes folder found)".into(), |f| {
                    f.display().to_string()
                }),
            };
            let file = folder.ok_or_else(unknown)?.join(format!("{name}.json"));
            if !file.is_file() {
                return Err(unknown());
            }
            let raw: OutlineJson = serde_json::from_str(&read(&file)?)
                .map_err(|e| InstanceError::Json(format!("{}: {e}", file.display())))?;
            let scale = o.length.max(o.width);
            let ring: Vec<Point> = raw
                .points
                .iter()
                .map(|p| Point::new(p[0] * scale, p[1] * scale))
                .collect();
            Ok(Shape::Polygon(cleaned(ring)))
        }
    }
}

/// A named shape's outline made simple: some of the published outlines touch
/// themselves (a vertex on another edge); their filled area's outer boundary
/// is the outline then.
fn cleaned(ring: Vec<Point>) -> Vec<Point> {
    let ring = ccw(ring);
    if check_simple_ring(&ring).is_ok() {
        return ring;
    }
    let (lo, hi) = crate::geometry::bbox(&ring);
    let unit = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
    let grid = Grid::new(lo, hi, unit);
    let filled = overlay::union(&[vec![grid.ring(&ring)]]);
    let outer = filled
        .iter()
        .max_by_key(|s| overlay::shape_area2(s))
        .and_then(|s| s.first())
        .map(|r| grid.points(r));
    match outer {
        Some(points) if points.len() >= 3 => ccw(points),
        _ => ring,
    }
}
