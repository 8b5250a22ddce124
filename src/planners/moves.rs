//! Moves as planners decide them, (object, target position), and the exact
//! actions made from them.

use crate::bitset::PosSet;
use crate::instance::PositionId;
use crate::plan::Action;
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
