//! Rearrangement instances: workspace, obstacles, starts, goals and buffers;
//! their JSON form (see `docs/FORMAT.md`), the TRLB arrangement files, and the
//! validation that rejects bad input with a message naming the culprit.

use crate::geometry::Point;
use crate::geometry::clearance;
use crate::geometry::shape::{Pose, Shape};
use std::fmt;

mod error;
mod hetetoro;
mod json;
#[cfg(test)]
mod tests;
mod trlb;
pub(crate) mod validate;

pub use error::InstanceError;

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
    /// The objects' shapes and angles, when they are not all discs (see
    /// [`Shapes`]; empty for discs).
    pub shapes: Shapes,
}

/// The objects' outlines and the angles of the starts, goals and buffers, for
/// objects that are not all discs. Empty (the default) for discs, which
/// [`Instance::radius`] and [`Instance::radii`] describe; a table whose
/// shapes are all discs is read as discs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shapes {
    /// Object `i`'s outline in its own frame (empty: discs).
    pub outlines: Vec<Shape>,
    /// The angle of each start (radians, counter-clockwise; empty: all 0).
    pub start_angles: Vec<f64>,
    /// The angle of each goal (empty: all 0).
    pub goal_angles: Vec<f64>,
    /// The angle of each instance buffer (empty: all 0).
    pub buffer_angles: Vec<f64>,
}

impl Shapes {
    /// Whether the objects are discs.
    pub fn is_empty(&self) -> bool {
        self.outlines.is_empty()
    }
}

/// Whether angles `a` and `b` give `shape` the same outline: they differ by
/// a multiple of its symmetry (within a relative `1e-9` of a turn; any angle
/// for a disc).
pub(crate) fn same_angle(shape: &Shape, a: f64, b: f64) -> bool {
    let Some(period) = shape.symmetry() else {
        return true;
    };
    let k = ((a - b) / period).round();
    ((a - b) - k * period).abs() <= 1e-9 * std::f64::consts::TAU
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

    /// Whether the objects have shapes other than discs (see [`Shapes`]).
    pub fn is_shaped(&self) -> bool {
        !self.shapes.is_empty()
    }

    /// Object `i`'s outline: its shape, or the disc of its radius.
    pub fn shape_of(&self, i: usize) -> Shape {
        match self.shapes.outlines.get(i) {
            Some(s) => s.clone(),
            None => Shape::Disc(self.radius_of(i)),
        }
    }

    /// The pose of position `id`: its centre and its angle.
    pub(crate) fn pose(&self, id: PositionId) -> Pose {
        let (kind, k) = kind_of(self.n(), id);
        let angles = match kind {
            PositionKind::Start => &self.shapes.start_angles,
            PositionKind::Goal => &self.shapes.goal_angles,
            PositionKind::Buffer => &self.shapes.buffer_angles,
        };
        Pose::new(self.position(id), angles.get(k).copied().unwrap_or(0.0))
    }

    /// Object `i` standing at `pose`, for overlap tests: a disc, or a body
    /// placed by the pose.
    pub(crate) fn stand(&self, i: usize, pose: Pose) -> crate::geometry::stand::Stand {
        use crate::geometry::stand::Stand;
        if !self.is_shaped() {
            return Stand::Disc(pose.at, self.radius_of(i));
        }
        let body = self.shape_of(i).body();
        Stand::Body {
            at: pose.at,
            reach: body.reach,
            pieces: body.placed(&pose),
        }
    }

    /// Object `i`'s start pose.
    pub fn start_pose(&self, i: usize) -> Pose {
        self.pose(i)
    }

    /// Object `i`'s goal pose.
    pub fn goal_pose(&self, i: usize) -> Pose {
        self.pose(goal_id(self.n(), i))
    }

    /// Whether `a` and `b` are one place on this table: the checker's test
    /// of an object standing where it should (see
    /// [`clearance::same_place`]).
    pub(crate) fn same_place(&self, a: Point, b: Point) -> bool {
        clearance::same_place(a, b, self.radius)
    }

    /// Whether poses `a` and `b` of object `i` are one: the same place,
    /// and, for an object that is not a disc, angles that differ by a turn
    /// that maps its shape onto itself (within the checker's tolerance).
    pub(crate) fn same_pose(&self, i: usize, a: Pose, b: Pose) -> bool {
        self.same_place(a.at, b.at) && same_angle(&self.shape_of(i), a.theta, b.theta)
    }

    /// Whether object `i` starts at its goal: it need never move.
    pub fn stays(&self, i: usize) -> bool {
        if self.is_shaped() {
            return self.same_pose(i, self.start_pose(i), self.goal_pose(i));
        }
        self.same_place(self.starts[i], self.goals[i])
    }

    /// The objects away from their goals, in id order.
    pub(crate) fn moving(&self) -> Vec<usize> {
        (0..self.n()).filter(|&i| !self.stays(i)).collect()
    }

    /// The paper's density: `n pi r^2 / area of the workspace`; with
    /// [`Instance::radii`], the discs' summed area over the workspace's; with
    /// shapes, their summed area over the workspace's.
    pub fn density(&self) -> f64 {
        if self.is_shaped() {
            let area: f64 = self.shapes.outlines.iter().map(Shape::area).sum();
            return area / self.workspace.area();
        }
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
}
