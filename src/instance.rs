//! Rearrangement instances: workspace, obstacles, starts, goals and buffers;
//! their JSON form (see `docs/FORMAT.md`), the TRLB arrangement files, and the
//! validation that rejects bad input with a message naming the culprit.

use crate::geometry::clearance::{self, WallHit};
use crate::geometry::{Point, RingDefect, check_simple_ring};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// Index of a position: starts are `0..n`, goals `n..2n`, buffers `2n..`.
pub type PositionId = usize;

/// What position `id` is among the positions of `n` objects, and the index of
/// its object (or buffer).
pub(crate) fn kind_of(n: usize, id: PositionId) -> (PositionKind, usize) {
    if id < n {
        (PositionKind::Start, id)
    } else if id < 2 * n {
        (PositionKind::Goal, id - n)
    } else {
        (PositionKind::Buffer, id - 2 * n)
    }
}

/// Id of object `i`'s goal among the positions of `n` objects.
pub(crate) fn goal_id(n: usize, i: usize) -> PositionId {
    n + i
}

/// Ids of the goals of `n` objects, object by object.
pub(crate) fn goal_ids(n: usize) -> std::ops::Range<PositionId> {
    n..first_buffer_id(n)
}

/// Id of the first buffer among the positions of `n` objects (the starts and
/// goals come before it).
pub(crate) fn first_buffer_id(n: usize) -> PositionId {
    2 * n
}

/// The object whose goal position `id` is, if it is a goal.
pub(crate) fn goal_object(n: usize, id: PositionId) -> Option<usize> {
    match kind_of(n, id) {
        (PositionKind::Goal, i) => Some(i),
        _ => None,
    }
}

/// The region objects move in.
#[derive(Clone, Debug, PartialEq)]
pub enum Workspace {
    /// The rectangle `[0, width] x [0, height]`.
    Rect {
        /// Extent along x.
        width: f64,
        /// Extent along y.
        height: f64,
    },
    /// A simple polygon, stored counter-clockwise.
    Polygon(Vec<Point>),
}

impl Workspace {
    /// The boundary as a counter-clockwise ring.
    pub fn ring(&self) -> Vec<Point> {
        match self {
            Workspace::Rect { width, height } => vec![
                Point::new(0.0, 0.0),
                Point::new(*width, 0.0),
                Point::new(*width, *height),
                Point::new(0.0, *height),
            ],
            Workspace::Polygon(p) => p.clone(),
        }
    }

    /// Area enclosed by the boundary.
    pub fn area(&self) -> f64 {
        match self {
            Workspace::Rect { width, height } => width * height,
            Workspace::Polygon(p) => 0.5 * crate::geometry::ring_signed_area2(p).abs(),
        }
    }
}

/// A rearrangement problem: move object `i` from `starts[i]` to `goals[i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// Radius of every object; with [`Instance::radii`], the largest radius.
    pub radius: f64,
    /// Radius of each object when they differ (object `i` has `radii[i]`);
    /// empty when every object has [`Instance::radius`]. A list that repeats
    /// one radius is read as that radius alone.
    pub radii: Vec<f64>,
    /// Where the discs must stay.
    pub workspace: Workspace,
    /// Static polygons (counter-clockwise) that discs must stay out of.
    pub obstacles: Vec<Vec<Point>>,
    /// Start centre of each object.
    pub starts: Vec<Point>,
    /// Goal centre of each object.
    pub goals: Vec<Point>,
    /// Extra candidate buffer centres.
    pub buffers: Vec<Point>,
}

/// What a position is, for error messages and pictures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PositionKind {
    /// The start of an object.
    Start,
    /// The goal of an object.
    Goal,
    /// A candidate buffer.
    Buffer,
}

impl fmt::Display for PositionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PositionKind::Start => "start",
            PositionKind::Goal => "goal",
            PositionKind::Buffer => "buffer",
        })
    }
}

/// Why an instance was rejected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InstanceError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Not valid JSON, a missing or unknown field, or a value of the wrong type.
    #[error("invalid instance JSON: {0}")]
    Json(String),
    /// A number that must be finite is not.
    #[error("{field} is not a finite number")]
    NonFinite {
        /// Which field.
        field: String,
    },
    /// A number that must be positive is not.
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// Which field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// The workspace has neither or both of its forms.
    #[error("workspace must have either \"width\" and \"height\" or \"polygon\"")]
    WorkspaceForm,
    /// `starts` and `goals` differ in length.
    #[error("{starts} starts but {goals} goals: every object needs one of each")]
    LengthMismatch {
        /// Number of starts.
        starts: usize,
        /// Number of goals.
        goals: usize,
    },
    /// A polygon is degenerate or self-intersecting.
    #[error("{which} is not a simple polygon: {defect}")]
    BadPolygon {
        /// "workspace" or "obstacle k".
        which: String,
        /// What is wrong with it.
        defect: String,
    },
    /// A disc is not inside the workspace.
    #[error("{kind} {index} at ({x}, {y}) is not inside the workspace (its disc of radius {radius} must fit)", x = point.x, y = point.y)]
    OutsideWorkspace {
        /// Start, goal or buffer.
        kind: PositionKind,
        /// Object (or buffer) index.
        index: usize,
        /// Its centre.
        point: Point,
        /// The disc radius.
        radius: f64,
    },
    /// A disc overlaps an obstacle.
    #[error("{kind} {index} at ({x}, {y}) overlaps obstacle {obstacle}", x = point.x, y = point.y)]
    InsideObstacle {
        /// Start, goal or buffer.
        kind: PositionKind,
        /// Object (or buffer) index.
        index: usize,
        /// Its centre.
        point: Point,
        /// Which obstacle.
        obstacle: usize,
    },
    /// Two starts or two goals collide.
    #[error("{kind}s of objects {a} and {b} overlap: centres {d} apart, less than {} = {two_r}", if *.equal { "2r" } else { "the sum of their radii" })]
    Overlap {
        /// Start or goal.
        kind: PositionKind,
        /// First object.
        a: usize,
        /// Second object.
        b: usize,
        /// Distance between the centres.
        d: f64,
        /// The sum of the two radii (twice the radius when they are equal).
        two_r: f64,
        /// Whether the two radii are equal.
        equal: bool,
    },
    /// `radii` does not give one radius per object.
    #[error("{radii} radii for {objects} objects: `radii` needs one radius per object")]
    RadiiLength {
        /// Length of `radii`.
        radii: usize,
        /// Number of objects.
        objects: usize,
    },
    /// The two TRLB files do not describe the same setting.
    #[error("TRLB start and goal files disagree on {0}")]
    TrlbMismatch(String),
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    workspace: WorkspaceJson,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    obstacles: Vec<Vec<[f64; 2]>>,
    starts: Vec<[f64; 2]>,
    goals: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    buffers: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radii: Option<Vec<f64>>,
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

/// A TRLB arrangement file; its other fields (`Workspace_Density`) follow from
/// these and are not read.
#[derive(Deserialize)]
struct TrlbJson {
    #[serde(rename = "Object_Radius")]
    object_radius: f64,
    #[serde(rename = "Object_Shape", default)]
    object_shape: Option<String>,
    #[serde(rename = "Workspace_Height")]
    workspace_height: f64,
    #[serde(rename = "Workspace_Width")]
    workspace_width: f64,
    #[serde(rename = "number_of_objects", default)]
    number_of_objects: Option<usize>,
    #[serde(rename = "point_list")]
    point_list: Vec<[f64; 2]>,
}

fn points(v: &[[f64; 2]]) -> Vec<Point> {
    v.iter().map(|&p| Point::from(p)).collect()
}

fn ccw(mut ring: Vec<Point>) -> Vec<Point> {
    if crate::geometry::ring_signed_area2(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

impl Instance {
    /// Number of objects.
    pub fn n(&self) -> usize {
        self.starts.len()
    }

    /// Number of positions: starts, goals and buffers.
    pub(crate) fn num_positions(&self) -> usize {
        first_buffer_id(self.n()) + self.buffers.len()
    }

    /// The centre of a position.
    pub(crate) fn position(&self, id: PositionId) -> Point {
        match kind_of(self.n(), id) {
            (PositionKind::Start, i) => self.starts[i],
            (PositionKind::Goal, i) => self.goals[i],
            (PositionKind::Buffer, b) => self.buffers[b],
        }
    }

    /// All position centres, in id order.
    pub(crate) fn positions(&self) -> Vec<Point> {
        (0..self.num_positions())
            .map(|i| self.position(i))
            .collect()
    }

    /// Ids of the objects' goals, object by object.
    pub(crate) fn goal_ids(&self) -> std::ops::Range<PositionId> {
        goal_ids(self.n())
    }

    /// Whether `a` and `b` are one place on this table: the checker's test
    /// of an object standing where it should (see
    /// [`clearance::same_place`]).
    pub(crate) fn same_place(&self, a: Point, b: Point) -> bool {
        clearance::same_place(a, b, self.radius)
    }

    /// Whether object `i` starts at its goal: it need never move.
    pub fn stays(&self, i: usize) -> bool {
        self.same_place(self.starts[i], self.goals[i])
    }

    /// The objects away from their goals, in id order.
    pub(crate) fn moving(&self) -> Vec<usize> {
        (0..self.n()).filter(|&i| !self.stays(i)).collect()
    }

    /// The paper's density: `n pi r^2 / area of the workspace`; with
    /// [`Instance::radii`], the discs' summed area over the workspace's.
    pub fn density(&self) -> f64 {
        let area = if self.radii.is_empty() {
            self.n() as f64 * self.radius * self.radius
        } else {
            self.radii.iter().map(|r| r * r).sum()
        };
        std::f64::consts::PI * area / self.workspace.area()
    }

    /// The radius of object `i`.
    pub fn radius_of(&self, i: usize) -> f64 {
        self.radii.get(i).copied().unwrap_or(self.radius)
    }

    /// The distinct radii of the objects, largest first (one, the
    /// instance's [`Instance::radius`], when all are equal).
    pub(crate) fn object_radii(&self) -> Vec<f64> {
        let mut out = vec![self.radius];
        for &r in &self.radii {
            if !out.contains(&r) {
                out.push(r);
            }
        }
        out.sort_by(|a, b| b.total_cmp(a));
        out
    }

    /// The smallest radius of an object.
    pub(crate) fn smallest_radius(&self) -> f64 {
        self.radii.iter().copied().fold(self.radius, f64::min)
    }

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
                    finite_positive("radius", r)?;
                }
                // `validate` checks each of `radii` before this largest.
                let largest = radii.iter().copied().fold(0.0, f64::max);
                (largest, radii)
            }
        };
        let mut inst = Instance {
            radius,
            radii,
            workspace,
            obstacles: raw.obstacles.iter().map(|o| ccw(points(o))).collect(),
            starts: points(&raw.starts),
            goals: points(&raw.goals),
            buffers: points(&raw.buffers),
        };
        if inst.radii.len() == inst.starts.len() && inst.radii.iter().all(|&r| r == inst.radius) {
            inst.radii.clear();
        }
        inst.validate()?;
        Ok(inst)
    }

    /// Reads an instance file.
    ///
    /// # Errors
    /// I/O failures and everything [`Instance::from_json`] rejects.
    pub fn load(path: &Path) -> Result<Self, InstanceError> {
        let text = std::fs::read_to_string(path).map_err(|source| InstanceError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_json(&text)
    }

    /// Builds an instance from two TRLB arrangement files: object `i` starts at
    /// `point_list[i]` of the first and ends at `point_list[i]` of the second.
    ///
    /// # Errors
    /// I/O and JSON failures, files that disagree on radius, workspace or object
    /// count, and everything [`Instance::validate`] rejects.
    pub fn load_trlb(start: &Path, goal: &Path) -> Result<Self, InstanceError> {
        let read = |p: &Path| -> Result<TrlbJson, InstanceError> {
            let text = std::fs::read_to_string(p).map_err(|source| InstanceError::Io {
                path: p.display().to_string(),
                source,
            })?;
            serde_json::from_str(&text)
                .map_err(|e| InstanceError::Json(format!("{}: {e}", p.display())))
        };
        let (s, g) = (read(start)?, read(goal)?);
        for (f, a) in [(start, &s), (goal, &g)] {
            if let Some(shape) = a.object_shape.as_deref()
                && !matches!(shape, "disc" | "disk")
            {
                return Err(InstanceError::Json(format!(
                    "{}: Object_Shape is {shape:?}; only discs are supported",
                    f.display()
                )));
            }
            if a.number_of_objects.is_some_and(|k| k != a.point_list.len()) {
                return Err(InstanceError::Json(format!(
                    "{}: number_of_objects is {} but point_list holds {} points",
                    f.display(),
                    a.number_of_objects.unwrap_or(0),
                    a.point_list.len()
                )));
            }
        }
        if s.object_radius != g.object_radius {
            return Err(InstanceError::TrlbMismatch("Object_Radius".into()));
        }
        if s.workspace_width != g.workspace_width || s.workspace_height != g.workspace_height {
            return Err(InstanceError::TrlbMismatch("the workspace size".into()));
        }
        if s.point_list.len() != g.point_list.len() {
            return Err(InstanceError::TrlbMismatch("the number of objects".into()));
        }
        let inst = Instance {
            radius: s.object_radius,
            radii: Vec::new(),
            workspace: Workspace::Rect {
                width: s.workspace_width,
                height: s.workspace_height,
            },
            obstacles: Vec::new(),
            starts: points(&s.point_list),
            goals: points(&g.point_list),
            buffers: Vec::new(),
        };
        inst.validate()?;
        Ok(inst)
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
        let raw = InstanceJson {
            radius: Some(self.radius),
            radii: (!self.radii.is_empty()).then(|| self.radii.clone()),
            workspace,
            obstacles: self.obstacles.iter().map(|o| arr(o)).collect(),
            starts: arr(&self.starts),
            goals: arr(&self.goals),
            buffers: arr(&self.buffers),
        };
        serde_json::to_string_pretty(&raw).expect("instance serialises")
    }

    /// Checks every rule of `docs/FORMAT.md`.
    ///
    /// # Errors
    /// The first defect found, naming the object, field or position at fault.
    pub fn validate(&self) -> Result<(), InstanceError> {
        // Each radius before the largest: a bad one is named, not the
        // largest it spoiled.
        for (i, &r) in self.radii.iter().enumerate() {
            finite_positive(&format!("radii[{i}]"), r)?;
        }
        finite_positive("radius", self.radius)?;
        match &self.workspace {
            Workspace::Rect { width, height } => {
                finite_positive("workspace.width", *width)?;
                finite_positive("workspace.height", *height)?;
            }
            Workspace::Polygon(p) => simple("workspace", p)?,
        }
        for (k, o) in self.obstacles.iter().enumerate() {
            simple(&format!("obstacle {k}"), o)?;
        }
        if self.starts.len() != self.goals.len() {
            return Err(InstanceError::LengthMismatch {
                starts: self.starts.len(),
                goals: self.goals.len(),
            });
        }
        if !self.radii.is_empty() && self.radii.len() != self.starts.len() {
            return Err(InstanceError::RadiiLength {
                radii: self.radii.len(),
                objects: self.starts.len(),
            });
        }
        let lists = [
            (PositionKind::Start, &self.starts),
            (PositionKind::Goal, &self.goals),
            (PositionKind::Buffer, &self.buffers),
        ];
        let smallest = self.smallest_radius();
        for (kind, list) in lists {
            for (i, &p) in list.iter().enumerate() {
                if !p.is_finite() {
                    return Err(InstanceError::NonFinite {
                        field: format!("{kind} {i}"),
                    });
                }
                // A buffer is a spot for any object that fits there: it must
                // hold the smallest.
                let r = match kind {
                    PositionKind::Buffer => smallest,
                    _ => self.radius_of(i),
                };
                self.check_disc_placement(kind, i, p, r)?;
            }
        }
        let radii: Vec<f64> = (0..self.n()).map(|i| self.radius_of(i)).collect();
        for (kind, list) in [
            (PositionKind::Start, &self.starts),
            (PositionKind::Goal, &self.goals),
        ] {
            if let Some((a, b)) = clearance::first_colliding_pair(list, &radii) {
                return Err(InstanceError::Overlap {
                    kind,
                    a,
                    b,
                    d: list[a].dist(list[b]),
                    two_r: radii[a] + radii[b],
                    equal: radii[a] == radii[b],
                });
            }
        }
        Ok(())
    }

    fn check_disc_placement(
        &self,
        kind: PositionKind,
        index: usize,
        p: Point,
        radius: f64,
    ) -> Result<(), InstanceError> {
        match clearance::segment_wall_hit(&self.workspace.ring(), &self.obstacles, p, p, radius) {
            None => Ok(()),
            Some(WallHit::Outside | WallHit::NearWall { .. }) => {
                Err(InstanceError::OutsideWorkspace {
                    kind,
                    index,
                    point: p,
                    radius,
                })
            }
            Some(WallHit::InObstacle { obstacle } | WallHit::NearObstacle { obstacle, .. }) => {
                Err(InstanceError::InsideObstacle {
                    kind,
                    index,
                    point: p,
                    obstacle,
                })
            }
        }
    }
}

fn finite_positive(field: &str, value: f64) -> Result<(), InstanceError> {
    if !value.is_finite() {
        return Err(InstanceError::NonFinite {
            field: field.into(),
        });
    }
    if value <= 0.0 {
        return Err(InstanceError::NotPositive {
            field: field.into(),
            value,
        });
    }
    Ok(())
}

fn simple(which: &str, ring: &[Point]) -> Result<(), InstanceError> {
    check_simple_ring(ring).map_err(|d| match d {
        RingDefect::NonFinite(i) => InstanceError::NonFinite {
            field: format!("{which} vertex {i}"),
        },
        RingDefect::Degenerate => InstanceError::BadPolygon {
            which: which.into(),
            defect: "fewer than three distinct vertices or zero area".into(),
        },
        RingDefect::SelfIntersecting(i, j) => InstanceError::BadPolygon {
            which: which.into(),
            defect: format!("edges starting at vertices {i} and {j} intersect"),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str = r#"{"radius": 1, "workspace": {"width": 10, "height": 8},
        "starts": [[2, 2], [5, 2]], "goals": [[2, 6], [5, 6]]}"#;

    #[test]
    fn trlb_files_make_one_instance() {
        let dir = std::env::temp_dir().join(format!("rearrange-trlb-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = |name: &str, pts: &str, count: usize| {
            let p = dir.join(name);
            std::fs::write(
                &p,
                format!(
                    r#"{{"Object_Radius": 10.0, "Object_Shape": "disc", "Workspace_Density": 0.1,
                    "Workspace_Height": 100, "Workspace_Width": 100,
                    "number_of_objects": {count}, "point_list": {pts}}}"#
                ),
            )
            .unwrap();
            p
        };
        let a = file("a.json", "[[20, 20], [60, 60]]", 2);
        let b = file("b.json", "[[60, 20], [20, 60]]", 2);
        let inst = Instance::load_trlb(&a, &b).unwrap();
        assert_eq!(inst.n(), 2);
        assert_eq!(inst.radius, 10.0);
        assert_eq!(inst.goals[1], Point::new(20.0, 60.0));
        let bad = file("c.json", "[[60, 20], [20, 60]]", 3);
        let e = Instance::load_trlb(&a, &bad).unwrap_err().to_string();
        assert!(e.contains("number_of_objects"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn round_trip() {
        let inst = Instance::from_json(OK).unwrap();
        assert_eq!(inst.n(), 2);
        assert_eq!(Instance::from_json(&inst.to_json()).unwrap(), inst);
        assert!((inst.density() - 2.0 * std::f64::consts::PI / 80.0).abs() < 1e-12);
    }

    fn err(text: &str) -> String {
        Instance::from_json(text).unwrap_err().to_string()
    }

    #[test]
    fn rejects_with_the_culprit_named() {
        assert!(err("{").contains("invalid instance JSON"));
        assert!(err(&OK.replace("\"radius\": 1,", "")).contains("radius"));
        assert!(err(&OK.replace("\"radius\"", "\"radius\": 1, \"radios\"")).contains("radios"));
        assert!(
            err(&OK.replace("\"radius\": 1", "\"radius\": -1")).contains("radius must be positive")
        );
        assert!(err(&OK.replace("[5, 6]]", "[5, 6], [8, 6]]")).contains("2 starts but 3 goals"));
        assert!(err(&OK.replace("[5, 2]", "[9.5, 2]")).contains("start 1"));
        assert!(err(&OK.replace("[5, 2]", "[3, 2]")).contains("starts of objects 0 and 1 overlap"));
        let bow = OK.replace(
            r#"{"width": 10, "height": 8}"#,
            r#"{"polygon": [[0,0],[10,10],[10,0],[0,10]]}"#,
        );
        assert!(err(&bow).contains("workspace is not a simple polygon"));
        let obst = OK.replace(
            "\"starts\"",
            "\"obstacles\": [[[4,5],[6,5],[6,7],[4,7]]], \"starts\"",
        );
        assert!(err(&obst).contains("goal 1 at (5, 6) overlaps obstacle 0"));
    }

    #[test]
    fn discs_of_different_sizes_are_read_checked_and_written() {
        let two = r#"{"workspace": {"width": 10, "height": 8}, "radii": [1, 0.5],
            "starts": [[2, 2], [3.6, 2]], "goals": [[2, 6], [5, 6]]}"#;
        let inst = Instance::from_json(two).unwrap();
        assert_eq!((inst.radius, inst.radius_of(1)), (1.0, 0.5));
        assert_eq!(Instance::from_json(&inst.to_json()).unwrap(), inst);
        let area = std::f64::consts::PI * (1.0 + 0.25) / 80.0;
        assert!((inst.density() - area).abs() < 1e-12);
        // Centres 1.6 apart: clear of each other with radii 1 and 0.5,
        // overlapping with 1 and 1.
        assert!(
            err(&two.replace("[1, 0.5]", "[1, 1]")).contains("less than 2r = 2"),
            "{}",
            err(&two.replace("[1, 0.5]", "[1, 1]"))
        );
        let e = err(&two.replace("[1, 0.5]", "[1, 0.7]"));
        assert!(
            e.contains("starts of objects 0 and 1 overlap") && e.contains("sum of their radii"),
            "{e}"
        );
        assert!(err(&two.replace("[1, 0.5]", "[1]")).contains("1 radii for 2 objects"));
        assert!(err(&two.replace("[1, 0.5]", "[1, -0.5]")).contains("radii[1] must be positive"));
        let empty =
            r#"{"workspace": {"width": 4, "height": 4}, "radii": [], "starts": [], "goals": []}"#;
        assert!(err(empty).contains("`radii` is empty"), "{}", err(empty));
        // Each disc fits by its own radius: the small one may stand 0.5 from a wall.
        let wall = two.replace("[5, 6]]", "[9.5, 6]]");
        assert!(Instance::from_json(&wall).is_ok());
        let big = two.replace("[2, 6], [5, 6]", "[9.5, 6], [5, 6]");
        assert!(err(&big).contains("goal 0 at (9.5, 6) is not inside the workspace"));
        // One radius repeated is the uniform instance.
        let same =
            Instance::from_json(&OK.replace("\"radius\": 1,", "\"radii\": [1, 1],")).unwrap();
        assert_eq!(same, Instance::from_json(OK).unwrap());
    }

    #[test]
    fn touching_discs_are_accepted() {
        let t = OK.replace("[5, 2]", "[4, 2]").replace("[2, 2]", "[1, 2]");
        assert!(Instance::from_json(&t).is_ok());
    }

    #[test]
    fn many_objects_load_without_a_cap() {
        let n = 600;
        let pts: Vec<String> = (0..n).map(|i| format!("[{}, 1]", 1 + 2 * i)).collect();
        let text = format!(
            r#"{{"radius": 1, "workspace": {{"width": {}, "height": 2}}, "starts": [{}], "goals": [{}]}}"#,
            2 * n + 2,
            pts.join(","),
            pts.join(",")
        );
        let inst = Instance::from_json(&text).unwrap();
        assert_eq!(inst.num_positions(), 2 * n);
    }
}
