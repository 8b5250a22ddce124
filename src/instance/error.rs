//! Why an instance was rejected: one variant per defect, each carrying what
//! the message names.

use super::PositionKind;
use crate::geometry::Point;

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
