//! Shortening: a run's plan without its detours.
//!
//! A run parks objects as their ways need it, and some parkings turn out to be
//! unnecessary: the object could have waited where it was until its next move.
//! [`shorten`] drops such moves whenever the plan stays valid on the region
//! graph (every move still has a walk avoiding the positions the others hold at
//! that time), and repeats until nothing more can be dropped.

use crate::instance::PositionId;
use crate::planners::Held;
use crate::planners::dictionary::PathDictionary;
use crate::regions::{Interrupt, RegionGraph};

/// Whether the moves are valid on `graph` from `start`: every move has a walk
/// avoiding the positions the others hold at that time.
pub(super) fn replay_ok(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    moves: &[(usize, PositionId)],
) -> bool {
    let mut held = Held::new(start.to_vec());
    for &(o, to) in moves {
        if !dict.can_move_held(graph, &held, o, to) {
            return false;
        }
        held.apply(o, to);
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

/// Whether [`without`]`(start, moves, k)` is valid, for a valid plan `moves`
/// whose move `k` is followed by the same object's next move `j`, and `before`
/// the arrangement before move `k`: only moves `k + 1 ..= j` see another
/// arrangement (the object waits where it was), so only they are replayed.
/// Before `k` and after `j` the arrangements are those of `moves`, and a move
/// that goes nowhere, dropped by [`without`], changes none.
fn dropped_ok(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    before: &Held,
    moves: &[(usize, PositionId)],
    (k, j): (usize, usize),
) -> bool {
    let mut held = before.clone();
    for &(o, to) in &moves[k + 1..=j] {
        if held.at()[o] == to {
            continue;
        }
        if !dict.can_move_held(graph, &held, o, to) {
            return false;
        }
        held.apply(o, to);
    }
    true
}

/// Drops detours: a move of an object that moves again later is removed (the
/// object waits where it was and its next move starts from there), along with
/// any move that then goes nowhere, whenever the plan stays valid. Repeats
/// until nothing more can be dropped, or until `interrupt` says stop (the plan
/// is valid after every step).
///
/// Once the plan is known valid, each trial replays only the moves between the
/// dropped one and the object's next ([`dropped_ok`]): on a plan of a thousand
/// moves, a thousandth of a whole replay for most trials.
pub(super) fn shorten(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    mut moves: Vec<(usize, PositionId)>,
    interrupt: &impl Interrupt,
) -> Vec<(usize, PositionId)> {
    let mut valid = replay_ok(graph, dict, start, &moves);
    let mut k = 0;
    let mut before = Held::new(start.to_vec());
    while k < moves.len() {
        if interrupt.should_stop() {
            break;
        }
        let (o, to) = moves[k];
        if let Some(j) = moves[k + 1..].iter().position(|m| m.0 == o) {
            let j = k + 1 + j;
            let ok = if valid {
                dropped_ok(graph, dict, &before, &moves, (k, j))
            } else {
                replay_ok(graph, dict, start, &without(start, &moves, k))
            };
            if ok {
                moves = without(start, &moves, k);
                valid = true;
                k = 0;
                before = Held::new(start.to_vec());
                continue;
            }
        }
        if before.at()[o] != to {
            before.apply(o, to);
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
        let short = shorten(&g, &mut dict, &[0, 1], moves, &());
        assert_eq!(short, vec![(0, goal0), (1, goal1)]);
        assert!(replay_ok(&g, &mut dict, &[0, 1], &short));
    }

    /// Shortening as it was first written: every trial replays the whole
    /// plan.
    fn shorten_by_whole_replays(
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

    /// Replaying only the moves a dropped move changes drops what replaying
    /// the whole plan drops: random valid plans full of needless moves on
    /// generated tables, and invalid ones (a move past a wall of others).
    #[test]
    fn shortening_by_windows_drops_what_whole_replays_drop() {
        use crate::planners::nonmonotone::lazy::run::tests::generated;
        use rand::{Rng, SeedableRng};
        let mut dropped = 0;
        for seed in 0..12 {
            let (g, start, goals) = generated(12, 0.35, seed);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut dict = PathDictionary::default();
            let positions = g.space().num_positions();
            let mut at = start.clone();
            let mut moves = Vec::new();
            for _ in 0..400 {
                let o = rng.random_range(0..at.len());
                let to = if rng.random_bool(0.3) {
                    goals[o]
                } else {
                    rng.random_range(0..positions)
                };
                if at[o] != to && !at.contains(&to) && dict.can_move(&g, &at, o, to) {
                    moves.push((o, to));
                    at[o] = to;
                }
                if moves.len() == 60 {
                    break;
                }
            }
            assert!(replay_ok(&g, &mut dict, &start, &moves));
            let windows = shorten(&g, &mut dict, &start, moves.clone(), &());
            let whole = shorten_by_whole_replays(&g, &mut dict, &start, moves.clone());
            assert_eq!(windows, whole, "seed {seed}");
            assert!(replay_ok(&g, &mut dict, &start, &windows));
            dropped += moves.len() - windows.len();
            // An invalid plan: the same with one move's target swapped for a
            // position another object holds at that time.
            let mut bad = moves.clone();
            let mut at = start.clone();
            for (i, &(o, to)) in moves.iter().enumerate() {
                if i == moves.len() / 2 {
                    if let Some(&held) = at.iter().find(|&&p| p != at[o]) {
                        bad[i] = (o, held);
                    }
                    break;
                }
                at[o] = to;
            }
            assert_eq!(
                shorten(&g, &mut dict, &start, bad.clone(), &()),
                shorten_by_whole_replays(&g, &mut dict, &start, bad),
                "seed {seed}, invalid plan"
            );
        }
        assert!(dropped > 30, "{dropped}");
    }

    /// Asked to stop at once, shortening returns the plan as it came.
    #[test]
    fn shortening_stops_when_asked() {
        let (_, g) = room();
        let mut dict = PathDictionary::default();
        let moves = vec![(1, 4), (0, 2), (1, 3)];
        let passed = crate::planners::Limits::with_time(Some(0.0));
        assert_eq!(
            shorten(&g, &mut dict, &[0, 1], moves.clone(), &passed),
            moves
        );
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
        assert_eq!(shorten(&g, &mut dict, &[0, 1], moves.clone(), &()), moves);
    }
}
