//! Shortening: a run's plan without its detours.
//!
//! A run parks objects as their ways need it, and some parkings turn out to be
//! unnecessary: the object could have waited where it was until its next move.
//! [`shorten`] drops such moves whenever the plan stays valid on the region
//! graph (every move still has a walk avoiding the positions the others hold at
//! that time), and repeats until nothing more can be dropped.

use crate::instance::PositionId;
use crate::planners::dictionary::PathDictionary;
use crate::regions::RegionGraph;

/// Whether the moves are valid on `graph` from `start`: every move has a walk
/// avoiding the positions the others hold at that time.
pub(super) fn replay_ok(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    moves: &[(usize, PositionId)],
) -> bool {
    let mut at = start.to_vec();
    for &(o, to) in moves {
        if !dict.can_move(graph, &at, o, to) {
            return false;
        }
        at[o] = to;
    }
    true
}

/// The plan `moves` without move `k` and without any move that then goes
/// nowhere (the object already stands where it would be put).
fn without(
    start: &[PositionId],
    moves: &[(usize, PositionId)],
    k: usize,
) -> Vec<(usize, PositionId)> {
    let mut at = start.to_vec();
    let mut out = Vec::with_capacity(moves.len());
    for (i, &(o, to)) in moves.iter().enumerate() {
        if i == k || at[o] == to {
            continue;
        }
        at[o] = to;
        out.push((o, to));
    }
    out
}

/// Drops detours: a move of an object that moves again later is removed (the
/// object waits where it was and its next move starts from there), along with
/// any move that then goes nowhere, whenever the plan stays valid. Repeats
/// until nothing more can be dropped.
pub(super) fn shorten(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    mut moves: Vec<(usize, PositionId)>,
) -> Vec<(usize, PositionId)> {
    let mut k = 0;
    while k < moves.len() {
        let o = moves[k].0;
        if moves[k + 1..].iter().any(|m| m.0 == o) {
            let trial = without(start, &moves, k);
            if replay_ok(graph, dict, start, &trial) {
                moves = trial;
                k = 0;
                continue;
            }
        }
        k += 1;
    }
    moves
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::regions::RegionSettings;

    fn room() -> (Instance, RegionGraph) {
        // Object 0 goes right, object 1 goes up; a buffer spot in a corner.
        let inst = Instance::from_json(
            &serde_json::json!({
                "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
                "starts": [[2.0, 2.0], [6.0, 6.0]], "goals": [[10.0, 2.0], [6.0, 10.0]],
                "buffers": [[2.0, 10.0]]})
            .to_string(),
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        (inst, g)
    }

    #[test]
    fn a_needless_parking_is_dropped_and_the_plan_stays_valid() {
        let (_, g) = room();
        let (goal0, goal1, buffer) = (2, 3, 4);
        let mut dict = PathDictionary::default();
        // Object 1 is parked in the corner for nothing, then goes home.
        let moves = vec![(1, buffer), (0, goal0), (1, goal1)];
        assert!(replay_ok(&g, &mut dict, &[0, 1], &moves));
        let short = shorten(&g, &mut dict, &[0, 1], moves);
        assert_eq!(short, vec![(0, goal0), (1, goal1)]);
        assert!(replay_ok(&g, &mut dict, &[0, 1], &short));
    }

    #[test]
    fn a_parking_that_clears_a_way_is_kept() {
        // A corridor one disc wide with a pocket: object 1 must wait in the
        // pocket while object 0 passes.
        let (_, g) = super::super::scenes::pocket_corridor();
        let mut dict = PathDictionary::default();
        // Positions: starts 0, 1; goals 2, 3; the buffer 4.
        let moves = vec![(1, 4), (0, 2), (1, 3)];
        assert!(replay_ok(&g, &mut dict, &[0, 1], &moves));
        assert_eq!(shorten(&g, &mut dict, &[0, 1], moves.clone()), moves);
    }
}
