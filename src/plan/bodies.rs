//! The checker's rules for objects of any shape: each step of a path slides
//! (the reference point moves, the angle stays) or turns in place (the angle
//! changes through every value between, the point stays), never both; at
//! every instant the moving object's interior overlaps no other object's and
//! no wall by more than the contact tolerance.
//!
//! A slide is tested on the exact area the object sweeps; a turn by splitting
//! it into angle intervals until each is proved clear or overlapping (see
//! `geometry::shape::turn_hit`).

use super::Plan;
use super::check::{CheckError, Fault};
use crate::geometry::Point;
use crate::geometry::clearance::{self, WallHit, WallPieces};
use crate::geometry::shape::{Body, Piece, Pose, Shape, pieces_gap, turn_hit};
use crate::instance::Instance;

/// [`super::check`] for an instance of objects of any shape (the plan's shape
/// checked already).
pub(super) fn check_bodies(inst: &Instance, plan: &Plan) -> Result<(), CheckError> {
    let n = inst.n();
    let bodies: Vec<Body> = inst.shapes.outlines.iter().map(Shape::body).collect();
    let walls = WallPieces::new(inst.workspace.ring(), &inst.obstacles);
    let wall_pieces = walls.all();
    let mut at: Vec<Pose> = (0..n).map(|i| inst.start_pose(i)).collect();
    let mut placed: Vec<Vec<Piece>> = (0..n).map(|i| bodies[i].placed(&at[i])).collect();
    let mut boxes: Vec<(Point, Point)> = placed.iter().map(|p| pieces_box(p)).collect();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        let fail = |fault| {
            Err(CheckError {
                action: Some(k),
                fault,
            })
        };
        if inst.same_place(act.path[0], at[o].at) && !inst.same_pose(o, act.pose(0), at[o]) {
            return fail(Fault::WrongStartAngle {
                object: o,
                path_angle: act.angle(0),
                angle: at[o].theta,
            });
        }
        if !inst.same_pose(o, act.pose(0), at[o]) {
            return fail(Fault::WrongStart {
                object: o,
                path_start: act.path[0],
                at: at[o].at,
            });
        }
        // Where it stands, the pose the path starts from as the object sees
        // it (its own angle, not one the symmetry maps onto it).
        let body = &bodies[o];
        for s in 0..act.path.len().saturating_sub(1) {
            let (a, b) = (act.pose(s), act.pose(s + 1));
            let slides = a.at != b.at;
            let turns = a.theta != b.theta;
            if slides && turns && !body.pieces.iter().all(|p| p.core.len() == 1) {
                return fail(Fault::SlideAndTurn {
                    object: o,
                    segment: s,
                });
            }
            let others = (0..n).filter(|&j| j != o);
            if slides {
                let sweep = clearance::swept(&body.placed(&a), b.at.minus(a.at));
                if let Some(hit) = walls.hit(&sweep, clearance::body_tolerance(body.reach, 0.0)) {
                    return fail(wall_fault(o, s, hit));
                }
                let swept_box = pieces_box(&sweep);
                for j in others {
                    // Boxes apart: the interiors cannot meet.
                    if boxes_apart(swept_box, boxes[j]) {
                        continue;
                    }
                    let tol = clearance::body_tolerance(body.reach, bodies[j].reach);
                    let g = pieces_gap(&sweep, &placed[j], f64::INFINITY);
                    if g < -tol {
                        return fail(Fault::Overlaps {
                            object: o,
                            segment: s,
                            other: j,
                            depth: -g,
                        });
                    }
                }
            } else if turns && !inst.shapes.outlines[o].is_disc() {
                let tol = clearance::body_tolerance(body.reach, inst.radius);
                let mut all: Vec<&[Piece]> = vec![&wall_pieces];
                let ids: Vec<usize> = others.collect();
                all.extend(ids.iter().map(|&j| placed[j].as_slice()));
                if let Some(hit) = turn_hit(
                    &body.pieces,
                    body.reach,
                    a.at,
                    (a.theta, b.theta),
                    &all,
                    tol,
                ) {
                    return fail(match hit {
                        0 => Fault::HitsWall {
                            object: o,
                            segment: s,
                            obstacle: None,
                        },
                        h => Fault::Overlaps {
                            object: o,
                            segment: s,
                            other: ids[h - 1],
                            depth: tol,
                        },
                    });
                }
            }
        }
        at[o] = act.pose(act.path.len() - 1);
        placed[o] = bodies[o].placed(&at[o]);
        boxes[o] = pieces_box(&placed[o]);
    }
    for (i, pose) in at.iter().enumerate() {
        if !inst.same_pose(i, *pose, inst.goal_pose(i)) {
            return Err(CheckError {
                action: None,
                fault: Fault::Unfinished {
                    object: i,
                    at: pose.at,
                    goal: inst.goals[i],
                },
            });
        }
    }
    Ok(())
}

/// The box `(min, max)` of pieces (grown by their radii).
fn pieces_box(pieces: &[Piece]) -> (Point, Point) {
    pieces.iter().map(Piece::bbox).fold(
        (
            Point::new(f64::MAX, f64::MAX),
            Point::new(f64::MIN, f64::MIN),
        ),
        |(lo, hi), (a, b)| {
            (
                Point::new(lo.x.min(a.x), lo.y.min(a.y)),
                Point::new(hi.x.max(b.x), hi.y.max(b.y)),
            )
        },
    )
}

/// Whether two boxes are apart (touching is not apart).
fn boxes_apart(a: (Point, Point), b: (Point, Point)) -> bool {
    a.1.x < b.0.x || b.1.x < a.0.x || a.1.y < b.0.y || b.1.y < a.0.y
}

fn wall_fault(object: usize, segment: usize, hit: WallHit) -> Fault {
    Fault::HitsWall {
        object,
        segment,
        obstacle: match hit {
            WallHit::InObstacle { obstacle } | WallHit::NearObstacle { obstacle, .. } => {
                Some(obstacle)
            }
            WallHit::Outside | WallHit::NearWall { .. } => None,
        },
    }
}
