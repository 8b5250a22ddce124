//! Why an instance was rejected: one variant per defect, each carrying what
//! the message names.

use super::PositionKind;
use crate::geometry::Point;
use crate::geometry::shape::Pose;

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
    /// An object of some shape is not inside the workspace.
    #[error("{kind} {index} at ({x}, {y}, angle {theta}) is not inside the workspace (its shape must fit)", x = pose.at.x, y = pose.at.y, theta = pose.theta)]
    ShapeOutsideWorkspace {
        /// Start or goal.
        kind: PositionKind,
        /// Object index.
        index: usize,
        /// Its pose.
        pose: Pose,
    },
    /// Two objects of some shape overlap at their starts or goals.
    #[error("{kind}s of objects {a} and {b} overlap (by {depth})")]
    ShapesOverlap {
        /// Start or goal.
        kind: PositionKind,
        /// First object.
        a: usize,
        /// Second object.
        b: usize,
        /// How far they would have to be pushed apart.
        depth: f64,
    },
    /// An object's outline is not a usable shape.
    #[error("the shape of object {object} {defect}")]
    BadShape {
        /// The object.
        object: usize,
        /// What is wrong with it.
        defect: String,
    },
    /// A list of the shapes or angles does not have one entry per object.
    #[error("{given} {what} for {objects} objects: one per object")]
    ShapesLength {
        /// `shapes`, or the angles of `starts` ...
        what: String,
        /// Its length.
        given: usize,
        /// Entries needed.
        objects: usize,
    },
    /// A named shape of a HeteTORO file is not in its shapes folder.
    #[error("object {object}: no outline for shape {name:?} in {folder}")]
    UnknownShape {
        /// The object.
        object: usize,
        /// The shape's name.
        name: String,
        /// The folder searched.
        folder: String,
    },
    /// The two TRLB files do not describe the same setting.
    #[error("TRLB start and goal files disagree on {0}")]
    TrlbMismatch(String),
}
