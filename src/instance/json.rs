//! The instance file (JSON): reading, checking and writing it.

use super::{Instance, InstanceError, PositionKind, Shapes, Workspace};
use crate::geometry::Point;
use crate::geometry::shape::Shape;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    workspace: WorkspaceJson,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    obstacles: Vec<Vec<[f64; 2]>>,
    starts: Vec<Vec<f64>>,
    goals: Vec<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    buffers: Vec<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radii: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    shapes: Option<Vec<Shape>>,
}

/// Poses `[x, y]` or `[x, y, theta]` as centres and angles (0 when left out).
fn poses(kind: PositionKind, v: &[Vec<f64>]) -> Result<(Vec<Point>, Vec<f64>), InstanceError> {
    let mut at = Vec::with_capacity(v.len());
    let mut angles = Vec::with_capacity(v.len());
    for (i, p) in v.iter().enumerate() {
        match p.as_slice() {
            [x, y] => {
                at.push(Point::new(*x, *y));
                angles.push(0.0);
            }
            [x, y, theta] => {
                at.push(Point::new(*x, *y));
                angles.push(*theta);
            }
            _ => {
                return Err(InstanceError::Json(format!(
                    "{kind} {i} has {} numbers: a pose is [x, y] or [x, y, theta]",
                    p.len()
                )));
            }
        }
    }
    Ok((at, angles))
}

/// The poses as JSON arrays: `[x, y]` where the angle is 0.
fn pose_arrays(at: &[Point], angles: &[f64]) -> Vec<Vec<f64>> {
    at.iter()
        .enumerate()
        .map(|(i, p)| match angles.get(i).copied().unwrap_or(0.0) {
            0.0 => vec![p.x, p.y],
            t => vec![p.x, p.y, t],
        })
        .collect()
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    width: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    height: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    polygon: Option<Vec<[f64; 2]>>,
}

pub(super) fn points(v: &[[f64; 2]]) -> Vec<Point> {
    v.iter().map(|&p| Point::from(p)).collect()
}

pub(super) fn ccw(mut ring: Vec<Point>) -> Vec<Point> {
    if crate::geometry::ring_signed_area2(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

impl Instance {
    /// Parses and validates an instance from its JSON text.
    ///
    /// # Errors
    /// Every defect listed in `docs/FORMAT.md`, as an [`InstanceError`] naming the culprit.
    pub fn from_json(text: &str) -> Result<Self, InstanceError> {
        let raw: InstanceJson =
            serde_json::from_str(text).map_err(|e| InstanceError::Json(e.to_string()))?;
        let workspace = match (
            raw.workspace.width,
            raw.workspace.height,
            raw.workspace.polygon,
        ) {
            (Some(width), Some(height), None) => Workspace::Rect { width, height },
            (None, None, Some(p)) => Workspace::Polygon(ccw(points(&p))),
            _ => return Err(InstanceError::WorkspaceForm),
        };
        let (starts, start_angles) = poses(PositionKind::Start, &raw.starts)?;
        let (goals, goal_angles) = poses(PositionKind::Goal, &raw.goals)?;
        let (buffers, buffer_angles) = poses(PositionKind::Buffer, &raw.buffers)?;
        let obstacles = raw.obstacles.iter().map(|o| ccw(points(o))).collect();
        if let Some(outlines) = raw.shapes {
            if raw.radius.is_some() || raw.radii.is_some() {
                return Err(InstanceError::Json(
                    "give `shapes` or `radius` / `radii`, not both".into(),
                ));
            }
            let shapes = Shapes {
                outlines,
                start_angles,
                goal_angles,
                buffer_angles,
            };
            return Instance::with_shapes(workspace, obstacles, starts, goals, buffers, shapes);
        }
        let (radius, radii) = match (raw.radius, raw.radii) {
            (None, None) => return Err(InstanceError::Json("missing field `radius`".into())),
            (None, Some(radii)) if radii.is_empty() => {
                return Err(InstanceError::Json(
                    "`radii` is empty and `radius` is missing: give `radius`, or one radius per object"
                        .into(),
                ));
            }
            (Some(r), None) => (r, Vec::new()),
            (given, Some(radii)) => {
                if let Some(r) = given {
                    super::validate::finite_positive("radius", r)?;
                }
                // `validate` checks each of `radii` before this largest.
                let largest = radii.iter().copied().fold(0.0, f64::max);
                (largest, radii)
            }
        };
        // Discs: angles say nothing.
        let mut inst = Instance {
            radius,
            radii,
            workspace,
            obstacles,
            starts,
            goals,
            buffers,
            shapes: Shapes::default(),
        };
        if inst.radii.len() == inst.starts.len() && inst.radii.iter().all(|&r| r == inst.radius) {
            inst.radii.clear();
        }
        inst.validate()?;
        Ok(inst)
    }

    /// The instance of objects of the given shapes (see [`Shapes`]), checked;
    /// when every shape is a disc, the instance of those discs (angles
    /// dropped), as [`Instance::from_json`] reads a file with `radii`.
    ///
    /// # Errors
    /// Everything [`Instance::validate`] rejects.
    pub fn with_shapes(
        workspace: Workspace,
        obstacles: Vec<Vec<Point>>,
        starts: Vec<Point>,
        goals: Vec<Point>,
        buffers: Vec<Point>,
        mut shapes: Shapes,
    ) -> Result<Self, InstanceError> {
        let discs: Option<Vec<f64>> = shapes
            .outlines
            .iter()
            .map(|s| match s {
                Shape::Disc(r) => Some(*r),
                _ => None,
            })
            .collect();
        let radii = discs.unwrap_or_default();
        let all_discs = radii.len() == shapes.outlines.len() && !radii.is_empty();
        if all_discs {
            shapes = Shapes::default();
        }
        // The largest object's reach: the scale of the grid and of the
        // tolerances.
        let radius = if all_discs {
            radii.iter().copied().fold(0.0, f64::max)
        } else {
            shapes.outlines.iter().map(Shape::reach).fold(0.0, f64::max)
        };
        let mut inst = Instance {
            radius: if radius > 0.0 { radius } else { 1.0 },
            radii: if all_discs { radii } else { Vec::new() },
            workspace,
            obstacles,
            starts,
            goals,
            buffers,
            shapes,
        };
        if inst.radii.len() == inst.starts.len() && inst.radii.iter().all(|&r| r == inst.radius) {
            inst.radii.clear();
        }
        if inst.shapes.start_angles.iter().all(|&a| a == 0.0)
            && inst.shapes.goal_angles.iter().all(|&a| a == 0.0)
            && inst.shapes.buffer_angles.iter().all(|&a| a == 0.0)
        {
            inst.shapes.start_angles.clear();
            inst.shapes.goal_angles.clear();
            inst.shapes.buffer_angles.clear();
        }
        inst.validate()?;
        Ok(inst)
    }

    /// Reads an instance file: the instance format, or a public HeteTORO
    /// file (see [`Instance::load_hetetoro`], its shapes from the `shapes`
    /// folder beside it).
    ///
    /// # Errors
    /// I/O failures and everything [`Instance::from_json`] (or
    /// [`Instance::load_hetetoro`]) rejects.
    pub fn load(path: &Path) -> Result<Self, InstanceError> {
        let text = std::fs::read_to_string(path).map_err(|source| InstanceError::Io {
            path: path.display().to_string(),
            source,
        })?;
        if super::hetetoro::looks_like_hetetoro(&text) {
            return Self::load_hetetoro(path, None);
        }
        Self::from_json(&text)
    }

    /// The JSON text of the instance (the format [`Instance::from_json`] reads).
    pub fn to_json(&self) -> String {
        let arr = |v: &[Point]| v.iter().map(|&p| p.into()).collect::<Vec<[f64; 2]>>();
        let workspace = match &self.workspace {
            Workspace::Rect { width, height } => WorkspaceJson {
                width: Some(*width),
                height: Some(*height),
                polygon: None,
            },
            Workspace::Polygon(p) => WorkspaceJson {
                width: None,
                height: None,
                polygon: Some(arr(p)),
            },
        };
        let sh = &self.shapes;
        let raw = InstanceJson {
            radius: (!self.is_shaped()).then_some(self.radius),
            radii: (!self.radii.is_empty()).then(|| self.radii.clone()),
            workspace,
            obstacles: self.obstacles.iter().map(|o| arr(o)).collect(),
            starts: pose_arrays(&self.starts, &sh.start_angles),
            goals: pose_arrays(&self.goals, &sh.goal_angles),
            buffers: pose_arrays(&self.buffers, &sh.buffer_angles),
            shapes: self.is_shaped().then(|| sh.outlines.clone()),
        };
        serde_json::to_string_pretty(&raw).expect("instance serialises")
    }
}
