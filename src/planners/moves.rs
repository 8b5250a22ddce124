//! Moves as planners decide them, (object, target position), and the exact
//! actions made from them.

use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::clearance;
use crate::instance::{Instance, PositionId};
use crate::plan::Action;
use crate::regions::{Interrupt, RealizeError, RegionGraph, Route, realize_bodies, realize_trying};
use rustc_hash::FxHashMap;

/// The positions held in arrangement `at` by every object but `o`: what `o`'s
/// walks must avoid.
pub(crate) fn held_by_others(at: &[PositionId], o: usize) -> PosSet {
    at.iter()
        .enumerate()
        .filter(|&(j, _)| j != o)
        .map(|(_, &p)| p)
        .collect()
}

/// An arrangement with the set of positions it holds, kept up to date as its
/// objects move, so that what a mover must avoid costs a copy of the set
/// instead of a pass over every object (plans of hundreds of objects replay
/// thousands of moves).
///
/// No two objects hold one position, as in every arrangement a valid plan
/// goes through.
#[derive(Clone)]
pub(crate) struct Held {
    at: Vec<PositionId>,
    set: PosSet,
}

impl Held {
    /// Arrangement `at` (no position held twice).
    pub fn new(at: Vec<PositionId>) -> Self {
        let set: PosSet = at.iter().copied().collect();
        debug_assert_eq!(set.len(), at.len(), "a position held twice");
        Held { at, set }
    }

    /// Where each object stands.
    pub fn at(&self) -> &[PositionId] {
        &self.at
    }

    /// The positions held by every object but `o`: [`held_by_others`].
    pub fn by_others(&self, o: usize) -> PosSet {
        self.set.without(self.at[o])
    }

    /// Object `o` moves to `to`, which no other object holds.
    pub fn apply(&mut self, o: usize, to: PositionId) {
        self.set.remove(self.at[o]);
        self.set.insert(to);
        self.at[o] = to;
    }
}

/// Turns a sequence of `(object, target position)` decisions into exact actions.
///
/// `at` holds each object's position id at the start; the positions occupied by
/// the other objects at each move are forbidden to the mover.
///
/// # Errors
/// The first move for which no exact path is found.
pub(crate) fn realize_moves(
    graph: &RegionGraph,
    at: Vec<PositionId>,
    moves: &[(usize, PositionId)],
) -> Result<Vec<Action>, RealizeError> {
    realize_moves_with(graph, at, moves, &mut PathCache::default(), &())
}

/// Exact paths found for moves, by (from, to) position, for
/// [`realize_moves_with`] to try again on plans over the same graph.
#[derive(Clone, Default)]
pub(crate) struct PathCache(FxHashMap<(PositionId, PositionId), Route>);

/// [`realize_moves`] that first tries, for a move with no straight path, the
/// path `cache` holds for its ends: it is kept when each of its segments passes
/// the exact test against the discs where they are now (the test of straight
/// moves), and found afresh otherwise. Plans that differ in a few moves, as an
/// improving search makes them, then pay for those moves only.
///
/// `interrupt` is asked before each move: a plan of a thousand moves among
/// five hundred discs takes seconds.
///
/// # Errors
/// The first move for which no exact path is found, or
/// [`RealizeError::Interrupted`].
pub(crate) fn realize_moves_with(
    graph: &RegionGraph,
    at: Vec<PositionId>,
    moves: &[(usize, PositionId)],
    cache: &mut PathCache,
    interrupt: &impl Interrupt,
) -> Result<Vec<Action>, RealizeError> {
    let mut actions = Vec::with_capacity(moves.len());
    let bodies = graph.space().shaped.is_some();
    // Each body's angle as its moves leave it: a position keeps the angle of
    // its class, which may differ from the body's by a turn of its symmetry.
    let mut angle: Vec<f64> = match &graph.space().shaped {
        Some(sh) => at.iter().map(|&p| sh.angle_of[p]).collect(),
        None => Vec::new(),
    };
    let mut held = Held::new(at);
    for &(o, to) in moves {
        if interrupt.should_stop() {
            return Err(RealizeError::Interrupted);
        }
        let from = held.at()[o];
        let kept = cache.0.get(&(from, to));
        let occupied = held.by_others(o);
        let route = if bodies {
            let mut route = realize_bodies(graph, from, to, &occupied, kept)?;
            let shift = angle[o] - route.angles[0];
            let fixed = route.clone();
            for a in &mut route.angles {
                *a += shift;
            }
            angle[o] = *route.angles.last().expect("a route");
            if fixed.points.len() > 2 && cache.0.get(&(from, to)) != Some(&fixed) {
                cache.0.insert((from, to), fixed);
            }
            route
        } else {
            let kept = kept.map(|r| r.points.as_slice());
            Route::sliding(realize_trying(graph, from, to, &occupied, kept)?)
        };
        if !bodies && route.points.len() > 2 && cache.0.get(&(from, to)) != Some(&route) {
            cache.0.insert((from, to), route.clone());
        }
        actions.push(Action {
            object: o,
            path: route.points,
            angles: route.angles,
        });
        held.apply(o, to);
    }
    Ok(actions)
}

/// Whether object `o` slides straight from `a` to `b` while the others
/// stand at `at`, clear of them and of the walls (workspace boundary `ring`):
/// the exact form of the clearance rule, the checker's.
pub(crate) fn slide_is_clear(
    inst: &Instance,
    ring: &[Point],
    at: &[Point],
    o: usize,
    a: Point,
    b: Point,
) -> bool {
    let r = inst.radius_of(o);
    clearance::segment_wall_hit(ring, &inst.obstacles, a, b, r).is_none()
        && clearance::segment_disc_hit(
            a,
            b,
            r,
            at.iter()
                .enumerate()
                .filter(|&(j, _)| j != o)
                .map(|(j, &q)| (j, q, inst.radius_of(j))),
        )
        .is_none()
}

/// Segment tests [`straight_plan`] may make before it gives up: it runs before
/// the search on every instance, so that a table of thousands of objects pays
/// a few milliseconds at most.
const STRAIGHT_TESTS: usize = 4_000_000;

/// A monotone plan of straight moves found by the exact checker's own test,
/// with no decomposition: while some object away from its goal has a straight
/// segment to it that keeps clear of the walls, the obstacles and the other
/// discs where they are now, it moves. `None` when objects remain that no
/// straight move takes home.
///
/// The decomposition is conservative (its discs a little larger than the true
/// ones), so it loses passages exactly one disc wide, such as a slot in a tray
/// of touching discs; the straight segment along such a slot, the mover
/// touching its neighbours all the way, is confirmed here. One action per
/// object away from its goal: such a plan meets the lower bound.
pub(crate) fn straight_plan(inst: &Instance) -> Option<Vec<Action>> {
    if inst.is_shaped() {
        return straight_bodies_plan(inst);
    }
    let ring = inst.workspace.ring();
    straight_moves(inst, inst.starts.clone(), |at, o| {
        let (a, b) = (at[o], inst.goals[o]);
        slide_is_clear(inst, &ring, at, o, a, b).then(|| (Action::sliding(o, vec![a, b]), b))
    })
}

/// The loop of the straight plans: while some object away from its goal
/// has a move home (`home`: the action and where it leaves the object, the
/// others standing at `at`), it moves; `None` when objects remain that none
/// takes home, or past [`STRAIGHT_TESTS`] tests.
fn straight_moves<S: Copy>(
    inst: &Instance,
    mut at: Vec<S>,
    mut home: impl FnMut(&[S], usize) -> Option<(Action, S)>,
) -> Option<Vec<Action>> {
    let mut left = inst.moving();
    let mut actions = Vec::with_capacity(left.len());
    let mut tests = 0usize;
    while !left.is_empty() {
        let before = left.len();
        let mut k = 0;
        while k < left.len() {
            tests += inst.n();
            if tests > STRAIGHT_TESTS {
                return None;
            }
            let o = left[k];
            match home(&at, o) {
                Some((action, end)) => {
                    actions.push(action);
                    at[o] = end;
                    left.swap_remove(k);
                }
                None => k += 1,
            }
        }
        if left.len() == before {
            return None;
        }
    }
    Some(actions)
}

/// [`straight_plan`] for objects of any shape: each object slides straight
/// to its goal, turning first where it stands or last at its goal when its
/// goal's angle is of another class (the nearer way first), each step by the
/// planners' exact tests.
fn straight_bodies_plan(inst: &Instance) -> Option<Vec<Action>> {
    use crate::geometry::clearance::WallPieces;
    use crate::geometry::clearance::swept;
    use crate::geometry::shape::{Body, Pose, pieces_gap, turn_hit};
    let n = inst.n();
    let walls = WallPieces::new(inst.workspace.ring(), &inst.obstacles);
    let wall_pieces = walls.all();
    let bodies: Vec<Body> = (0..n).map(|i| inst.shape_of(i).body()).collect();
    let safety = crate::regions::BODY_SAFETY * inst.radius;
    let placed = |at: &[Pose], j: usize| bodies[j].placed(&at[j]);
    let near = |at: &[Pose], o: usize, a: Point, b: Point| -> Vec<usize> {
        let reach = bodies[o].reach;
        (0..n)
            .filter(|&j| j != o)
            .filter(|&j| {
                crate::geometry::point_segment_distance(at[j].at, a, b) < reach + bodies[j].reach
            })
            .collect()
    };
    let slide = |at: &[Pose], o: usize, a: Pose, b: Point| -> bool {
        let sweep = swept(&bodies[o].placed(&a), b.minus(a.at));
        walls.hit(&sweep, -safety).is_none()
            && near(at, o, a.at, b)
                .into_iter()
                .all(|j| pieces_gap(&sweep, &placed(at, j), safety + 1e-300) >= safety)
    };
    let turn = |at: &[Pose], o: usize, q: Point, (from, to): (f64, f64)| -> bool {
        let others: Vec<Vec<crate::geometry::shape::Piece>> = near(at, o, q, q)
            .into_iter()
            .map(|j| placed(at, j))
            .collect();
        let mut all: Vec<&[crate::geometry::shape::Piece]> = vec![&wall_pieces];
        all.extend(others.iter().map(Vec::as_slice));
        turn_hit(
            &bodies[o].pieces,
            bodies[o].reach,
            q,
            (from, to),
            &all,
            -safety,
        )
        .is_none()
    };
    let at: Vec<Pose> = (0..n).map(|i| inst.start_pose(i)).collect();
    straight_moves(inst, at, |at, o| {
        let (a, goal) = (at[o], inst.goal_pose(o));
        let shape = inst.shape_of(o);
        let (path, angles) = if crate::instance::same_angle(&shape, a.theta, goal.theta) {
            slide(at, o, a, goal.at).then(|| (vec![a.at, goal.at], vec![a.theta; 2]))?
        } else {
            shape
                .turn_targets(a.theta, goal.theta)
                .into_iter()
                .find_map(|end| {
                    if turn(at, o, a.at, (a.theta, end))
                        && slide(at, o, Pose::new(a.at, end), goal.at)
                    {
                        Some((vec![a.at, a.at, goal.at], vec![a.theta, end, end]))
                    } else if slide(at, o, a, goal.at) && turn(at, o, goal.at, (a.theta, end)) {
                        Some((vec![a.at, goal.at, goal.at], vec![a.theta, a.theta, end]))
                    } else {
                        None
                    }
                })?
        };
        let end = Pose::new(goal.at, *angles.last().expect("a route"));
        Some((
            Action {
                object: o,
                path,
                angles,
            },
            end,
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regions::RegionSettings;

    /// Whether every segment of `actions` passes the checker's test, the
    /// others standing where the actions before put them.
    fn exact(inst: &Instance, actions: &[Action]) -> bool {
        let ring = inst.workspace.ring();
        let mut at = inst.starts.clone();
        actions.iter().all(|act| {
            let o = act.object;
            let ok = act
                .path
                .windows(2)
                .all(|leg| slide_is_clear(inst, &ring, &at, o, leg[0], leg[1]));
            at[o] = *act.path.last().unwrap();
            ok
        })
    }

    /// Object 0 goes round object 1, which stands on the straight line. The
    /// path found for that is tried again on later plans: kept while it stays
    /// clear, found afresh once object 2 parks on it.
    #[test]
    fn a_cached_path_is_kept_only_while_it_stays_clear() {
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 10, "height": 7},
                "starts": [[2, 3.5], [5, 3.5], [8.9, 5.9]],
                "goals": [[8, 3.5], [5, 3.5], [8.9, 5.9]],
                "buffers": [[5, 5.8], [5, 1.2]]}"#,
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let (start, goal, above, below) = (vec![0, 1, 2], 3, 6, 7);
        let mut cache = PathCache::default();
        let round = realize_moves_with(&g, start.clone(), &[(0, goal)], &mut cache, &()).unwrap();
        assert!(exact(&inst, &round));
        let path = round[0].path.clone();
        assert!(path.len() > 2, "no straight path: {path:?}");
        // With object 2 parked on the side the path does not take: the same
        // path, from the cache.
        let went_above = path.iter().any(|p| p.y > 3.5 + 1.0);
        let (off, on) = if went_above {
            (below, above)
        } else {
            (above, below)
        };
        let kept =
            realize_moves_with(&g, start.clone(), &[(2, off), (0, goal)], &mut cache, &()).unwrap();
        assert_eq!(kept[1].path, path);
        assert!(exact(&inst, &kept));
        // Object 2 parked on that side: a new path, exact too.
        let moved = realize_moves_with(&g, start, &[(2, on), (0, goal)], &mut cache, &()).unwrap();
        assert_ne!(moved[1].path, path);
        assert!(exact(&inst, &moved));
    }

    /// A deadline that has passed stops the paths before the first move.
    #[test]
    fn paths_stop_at_the_deadline() {
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 10, "height": 7},
                "starts": [[2, 3.5]], "goals": [[8, 3.5]]}"#,
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let passed = crate::planners::Limits::with_time(Some(0.0));
        let mut cache = PathCache::default();
        assert_eq!(
            realize_moves_with(&g, vec![0], &[(0, 1)], &mut cache, &passed),
            Err(RealizeError::Interrupted)
        );
        assert!(realize_moves_with(&g, vec![0], &[(0, 1)], &mut cache, &()).is_ok());
    }
}
