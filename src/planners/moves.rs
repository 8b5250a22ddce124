//! Moves as planners decide them, (object, target position), and the exact
//! actions made from them.

use crate::bitset::PosSet;
use crate::instance::{Instance, PositionId};
use crate::plan::{Action, segment_fault};
use crate::regions::{RealizeError, RegionGraph, realize};

/// The positions held in arrangement `at` by every object but `o`: what `o`'s
/// walks must avoid.
pub(crate) fn held_by_others(at: &[PositionId], o: usize) -> PosSet {
    at.iter()
        .enumerate()
        .filter(|&(j, _)| j != o)
        .map(|(_, &p)| p)
        .collect()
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
    mut at: Vec<PositionId>,
    moves: &[(usize, PositionId)],
) -> Result<Vec<Action>, RealizeError> {
    let mut actions = Vec::with_capacity(moves.len());
    for &(o, to) in moves {
        let path = realize(graph, at[o], to, &held_by_others(&at, o))?;
        actions.push(Action { object: o, path });
        at[o] = to;
    }
    Ok(actions)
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
    let ring = inst.workspace.ring();
    let mut at = inst.starts.clone();
    let mut left: Vec<usize> = (0..inst.n())
        .filter(|&i| inst.starts[i] != inst.goals[i])
        .collect();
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
            let (a, b) = (at[o], inst.goals[o]);
            if segment_fault(inst, &ring, &at, o, 0, a, b).is_none() {
                actions.push(Action {
                    object: o,
                    path: vec![a, b],
                });
                at[o] = b;
                left.swap_remove(k);
            } else {
                k += 1;
            }
        }
        if left.len() == before {
            return None;
        }
    }
    Some(actions)
}
