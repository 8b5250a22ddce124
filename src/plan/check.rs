//! The plan checker: a plan replayed on its instance under the rules of the
//! format.

use super::{Plan, Status};
use crate::geometry::Point;
use crate::geometry::clearance::{self, WallHit};
use crate::instance::Instance;
use std::fmt;

/// What is wrong with one action of a plan, or with the plan as a whole.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Fault {
    /// A plan that is not `solved` carries actions.
    ActionsWithoutPlan {
        /// The plan's status.
        status: Status,
        /// How many actions it carries.
        actions: usize,
    },
    /// The action moves an object the instance does not have.
    NoSuchObject {
        /// The object named.
        object: usize,
        /// Objects in the instance.
        objects: usize,
    },
    /// The action's path has no point.
    EmptyPath {
        /// The object.
        object: usize,
    },
    /// A path point is NaN or infinite.
    NonFinite {
        /// The object.
        object: usize,
        /// Index of the point.
        point: usize,
    },
    /// The path does not start where the object stands.
    WrongStart {
        /// The object.
        object: usize,
        /// First point of the path.
        path_start: Point,
        /// Where the object stands.
        at: Point,
    },
    /// The path's first angle is not the object's (up to its symmetry).
    WrongStartAngle {
        /// The object.
        object: usize,
        /// The angle the path starts at.
        path_angle: f64,
        /// The angle the object stands at.
        angle: f64,
    },
    /// A segment leaves the workspace.
    LeavesWorkspace {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
    },
    /// A segment comes closer than `r` to the workspace boundary.
    NearWall {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// Smallest distance of the centre to the boundary.
        distance: f64,
        /// The disc radius.
        radius: f64,
    },
    /// A segment starts inside an obstacle.
    EntersObstacle {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// The obstacle.
        obstacle: usize,
    },
    /// A segment comes closer than `r` to an obstacle.
    NearObstacle {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// The obstacle.
        obstacle: usize,
        /// Smallest distance of the centre to the obstacle.
        distance: f64,
        /// The disc radius.
        radius: f64,
    },
    /// A segment brings the disc closer than the sum of the radii (`2r`
    /// when equal) to another disc.
    Collides {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// The object hit.
        other: usize,
        /// Smallest distance between the centres.
        distance: f64,
        /// The sum of the two discs' radii.
        two_r: f64,
    },
    /// A segment brings an object of some shape into another (interiors
    /// overlapping by `depth`), sliding or turning.
    Overlaps {
        /// The object.
        object: usize,
        /// Index of the segment (a step between two poses).
        segment: usize,
        /// The object hit.
        other: usize,
        /// How deep they overlap (at the worst angle tried, for a turn).
        depth: f64,
    },
    /// A step both slides and turns: the path must do one, then the other.
    SlideAndTurn {
        /// The object.
        object: usize,
        /// Index of the step.
        segment: usize,
    },
    /// A step of an object of some shape leaves the workspace or enters an
    /// obstacle (sliding or turning).
    HitsWall {
        /// The object.
        object: usize,
        /// Index of the step.
        segment: usize,
        /// The obstacle, or `None` for the workspace's boundary.
        obstacle: Option<usize>,
    },
    /// After the last action an object is not at its goal.
    Unfinished {
        /// The object.
        object: usize,
        /// Where it ends.
        at: Point,
        /// Its goal.
        goal: Point,
    },
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fault::ActionsWithoutPlan { status, actions } => {
                write!(f, "status {status} but {actions} actions")
            }
            Fault::NoSuchObject { object, objects } => {
                write!(f, "object {object} does not exist ({objects} objects)")
            }
            Fault::EmptyPath { object } => write!(f, "object {object}: empty path"),
            Fault::NonFinite { object, point } => {
                write!(f, "object {object}: path point {point} is not finite")
            }
            Fault::WrongStart {
                object,
                path_start: p,
                at,
            } => write!(
                f,
                "object {object}: path starts at ({}, {}) but the object is at ({}, {})",
                p.x, p.y, at.x, at.y
            ),
            Fault::WrongStartAngle {
                object,
                path_angle,
                angle,
            } => write!(
                f,
                "object {object}: path starts at angle {path_angle} but the object stands at angle {angle}"
            ),
            Fault::LeavesWorkspace { object, segment } => {
                write!(
                    f,
                    "object {object}, segment {segment}: leaves the workspace"
                )
            }
            Fault::NearWall {
                object,
                segment,
                distance,
                radius,
            } => write!(
                f,
                "object {object}, segment {segment}: comes within {distance} of the workspace boundary (radius {radius})"
            ),
            Fault::EntersObstacle {
                object,
                segment,
                obstacle,
            } => write!(
                f,
                "object {object}, segment {segment}: enters obstacle {obstacle}"
            ),
            Fault::NearObstacle {
                object,
                segment,
                obstacle,
                distance,
                radius,
            } => write!(
                f,
                "object {object}, segment {segment}: comes within {distance} of obstacle {obstacle} (radius {radius})"
            ),
            Fault::Collides {
                object,
                segment,
                other,
                distance,
                two_r,
            } => write!(
                f,
                "object {object}, segment {segment}: collides with object {other}: centres {distance} apart, less than the sum of their radii, {two_r}"
            ),
            Fault::Overlaps {
                object,
                segment,
                other,
                depth,
            } => write!(
                f,
                "object {object}, step {segment}: overlaps object {other} (by {depth})"
            ),
            Fault::SlideAndTurn { object, segment } => write!(
                f,
                "object {object}, step {segment}: slides and turns at once (a step does one or the other)"
            ),
            Fault::HitsWall {
                object,
                segment,
                obstacle,
            } => match obstacle {
                Some(k) => write!(f, "object {object}, step {segment}: enters obstacle {k}"),
                None => write!(f, "object {object}, step {segment}: leaves the workspace"),
            },
            Fault::Unfinished { object, at, goal } => write!(
                f,
                "unfinished: object {object} ends at ({}, {}), its goal is ({}, {})",
                at.x, at.y, goal.x, goal.y
            ),
        }
    }
}

/// Why a plan is invalid.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckError {
    /// Index of the first bad action, `None` for a defect of the plan as a whole.
    pub action: Option<usize>,
    /// What is wrong.
    pub fault: Fault,
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.action {
            Some(i) => write!(f, "action {i}: {}", self.fault),
            None => write!(f, "{}", self.fault),
        }
    }
}

impl std::error::Error for CheckError {}

/// Checks the shape of a plan against an instance: every action names an
/// existing object and has a path of finite points. What drawing and playing a
/// plan needs; [`check`] tests this and the geometry.
///
/// # Errors
/// The first action whose shape is wrong.
pub fn check_shape(inst: &Instance, plan: &Plan) -> Result<(), CheckError> {
    for (k, act) in plan.actions.iter().enumerate() {
        let bad = |fault| {
            Err(CheckError {
                action: Some(k),
                fault,
            })
        };
        let object = act.object;
        if object >= inst.n() {
            return bad(Fault::NoSuchObject {
                object,
                objects: inst.n(),
            });
        }
        if act.path.is_empty() {
            return bad(Fault::EmptyPath { object });
        }
        if let Some(point) = act.path.iter().position(|p| !p.is_finite()) {
            return bad(Fault::NonFinite { object, point });
        }
        if let Some(point) = act.angles.iter().position(|a| !a.is_finite()) {
            return bad(Fault::NonFinite { object, point });
        }
    }
    Ok(())
}

/// Replays `plan` on `inst` under the rules of the plan format.
///
/// A `solved` plan must bring every object to its goal with moves along which
/// the moving disc stays inside the workspace, outside every obstacle, and at
/// least `2r` from every other disc (touching allowed; distances are compared
/// with a relative tolerance of `1e-9` that only absorbs rounding). Objects of
/// other shapes slide or turn, one at a time per step, their interiors never
/// overlapping another's or a wall by more than that tolerance. Any other status must
/// carry no actions.
///
/// # Errors
/// The first bad action and why, or a defect of the plan as a whole.
pub fn check(inst: &Instance, plan: &Plan) -> Result<(), CheckError> {
    let whole = |fault| CheckError {
        action: None,
        fault,
    };
    if plan.status != Status::Solved {
        if !plan.actions.is_empty() {
            return Err(whole(Fault::ActionsWithoutPlan {
                status: plan.status,
                actions: plan.actions.len(),
            }));
        }
        return Ok(());
    }
    check_shape(inst, plan)?;
    if inst.is_shaped() {
        return super::bodies::check_bodies(inst, plan);
    }
    let same = |a: Point, b: Point| inst.same_place(a, b);
    let mut at: Vec<Point> = inst.starts.clone();
    let ring = inst.workspace.ring();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        if !same(act.path[0], at[o]) {
            return Err(CheckError {
                action: Some(k),
                fault: Fault::WrongStart {
                    object: o,
                    path_start: act.path[0],
                    at: at[o],
                },
            });
        }
        let segments: Vec<(Point, Point)> = if act.path.len() == 1 {
            vec![(act.path[0], act.path[0])]
        } else {
            act.path.windows(2).map(|w| (w[0], w[1])).collect()
        };
        for (s, &(a, b)) in segments.iter().enumerate() {
            if let Some(fault) = segment_fault(inst, &ring, &at, o, s, a, b) {
                return Err(CheckError {
                    action: Some(k),
                    fault,
                });
            }
        }
        at[o] = *act.path.last().unwrap();
    }
    for (i, (&p, &g)) in at.iter().zip(&inst.goals).enumerate() {
        if !same(p, g) {
            return Err(whole(Fault::Unfinished {
                object: i,
                at: p,
                goal: g,
            }));
        }
    }
    Ok(())
}

/// What is wrong with object `object` sliding from `a` to `b` (segment
/// `segment` of its action) while the others stand at `at`, by the exact
/// form of the clearance rule.
fn segment_fault(
    inst: &Instance,
    ring: &[Point],
    at: &[Point],
    object: usize,
    segment: usize,
    a: Point,
    b: Point,
) -> Option<Fault> {
    let radius = inst.radius_of(object);
    if let Some(hit) = clearance::segment_wall_hit(ring, &inst.obstacles, a, b, radius) {
        return Some(match hit {
            WallHit::Outside => Fault::LeavesWorkspace { object, segment },
            WallHit::NearWall { distance } => Fault::NearWall {
                object,
                segment,
                distance,
                radius,
            },
            WallHit::InObstacle { obstacle } => Fault::EntersObstacle {
                object,
                segment,
                obstacle,
            },
            WallHit::NearObstacle { obstacle, distance } => Fault::NearObstacle {
                object,
                segment,
                obstacle,
                distance,
                radius,
            },
        });
    }
    let others = at
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != object)
        .map(|(j, &q)| (j, q, inst.radius_of(j)));
    clearance::segment_disc_hit(a, b, radius, others).map(|(other, distance)| Fault::Collides {
        object,
        segment,
        other,
        distance,
        two_r: radius + inst.radius_of(other),
    })
}
