//! The exhaustive search for the plan with the fewest actions whose objects
//! park only on candidate positions (the sampled and given buffers, and every
//! start and goal): the paper's exhaustive optimum (Sec. VII-B, the planner
//! `optimal`), and the search `lazy` and `informed` run on small tables and
//! subproblems.
//!
//! Every object not at its goal needs at least one action, so a plan has
//! `m + k` actions with `m` such objects and `k` *extra* actions: a move to a
//! position other than the mover's goal costs one extra, taking an object off its
//! goal costs two (it must come back). The search deepens `k = 0, 1, 2, ...`
//! (iterative deepening A* with that admissible bound): within a budget it
//! tries goal moves first, then parking moves, and remembers for each
//! arrangement the largest budget with which it was proved to fail. Each
//! budget's search restarts after a share of nodes that grows along Luby's
//! sequence, trying the objects in another (seeded) order; the memo keeps what
//! every restart proved, so the budget's search stays complete, and a plan that
//! one order reaches late another often reaches soon. Cuts, each a proof on the
//! search's own graph (so the optimum over its moves stays):
//!
//! - *the in-plane bound, per arrangement*: the disjoint cycles of waiting
//!   among the objects away from home (`i` waits for `j` when `j` stands on a
//!   position that overlaps `i`'s goal or that every walk of `i` home crosses,
//!   or when every walk of `j` home crosses `i`'s goal), plus two for each
//!   object at its goal that every walk home of another crosses; above the
//!   budget, the arrangement is cut. When it equals the budget, only the
//!   objects of those cycles may move elsewhere than home, and only those
//!   objects at their goals may leave;
//! - *no budget left*: the rest is monotone; the precedence analysis of DFS_DP
//!   cuts dead arrangements and leaves only the moves others wait for;
//! - *one or two extra actions left*: a plan that parks within them leaves
//!   the objects at their goals where they are, and the necessary orderings
//!   among the others say which objects could make the stops (together they
//!   meet every cycle of orderings and each object stuck in every order;
//!   `precedence::detours`): no other object parks. With one left and no such
//!   object, the arrangement is cut.
//!
//! A guide (plans found before, by `lazy`) may order the parking
//! moves: its objects and spots first, the restarts shuffling only the objects
//! it ranks equal. Only the order changes, so the search stays complete; a
//! better plan is often a few changes away from a good one.
//!
//! The first plan found is optimal among the candidates.

mod cuts;
mod search;

use super::Problem;
use crate::bitset::PosSet;
use crate::instance::PositionId;
use crate::planners::Limits;
use rustc_hash::FxHashMap;
use search::{Search, Step};

/// An arrangement as a key of the failure memo: inline (no allocation of its
/// own) up to 24 objects, so that a memo of millions of arrangements is freed
/// at once when a search ends at its deadline.
pub(super) type Key = smallvec::SmallVec<[u32; 24]>;

/// Nodes of a restart's unit share (see [`luby`]).
const RESTART_NODES: u64 = 2_000;

/// Luby's sequence 1, 1, 2, 1, 1, 2, 4, 1, ... (`i` from 1): restarts whose
/// shares follow it lose at most a logarithmic factor against the best fixed
/// share.
pub(super) fn luby(i: u32) -> u64 {
    let mut i = u64::from(i);
    loop {
        let mut k = 1;
        while (1u64 << k) - 1 < i {
            k += 1;
        }
        if i == (1u64 << k) - 1 {
            return 1 << (k - 1);
        }
        i -= (1u64 << (k - 1)) - 1;
    }
}

/// A fixed pseudo-random key of object `o` for the order of restart `seed`.
pub(super) fn mix(seed: u64, o: usize) -> u64 {
    let mut x =
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (o as u64).wrapping_add(0xD1B5_4A32_D192_ED03);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^ (x >> 29)
}

/// What a plan found before suggests to the exhaustive search: which objects
/// to try first for parking, and on which positions. It changes only the
/// order in which parking moves are tried, never which are.
#[derive(Clone, Debug, Default)]
pub(crate) struct Guide {
    /// Per object, how strongly it is suggested as one that parks (higher:
    /// tried earlier; objects beyond the vector score 0).
    pub parks: Vec<u32>,
    /// Positions suggested as parking spots, tried before the others.
    pub spots: PosSet,
}

impl Guide {
    pub(super) fn parks(&self, o: usize) -> u32 {
        self.parks.get(o).copied().unwrap_or(0)
    }
}

/// How an iterative deepening ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Deepening {
    /// The moves of a plan with `extra` extra actions, the fewest of any plan
    /// over the candidates.
    Found {
        /// Extra actions beyond one per object away from its goal.
        extra: u32,
        /// The plan's (object, position) decisions.
        moves: Vec<(usize, PositionId)>,
    },
    /// Proved: no plan with at most the given extra actions exists among the
    /// candidates.
    NoneWithin,
    /// A limit (deadline, stop request or node budget) ended the search.
    Stopped,
}

/// Iterative deepening from the start arrangement, from `from_extra` up to
/// `max_extra` extra actions, within `limits` (its node budget included); how
/// it ended, and the nodes expanded. `from_extra` must be proved: no plan has
/// fewer extra actions (a lower bound's, for instance), so that the levels
/// below it, which would fail, are not searched.
pub(crate) fn deepen(
    prob: &mut Problem,
    from_extra: u32,
    max_extra: u32,
    limits: &Limits,
) -> (Deepening, u64) {
    deepen_with(
        prob,
        &mut Memo::default(),
        from_extra,
        max_extra,
        limits,
        true,
        None,
    )
}

/// What a deepening proved on one graph, kept so that a later deepening on
/// the same graph (the same candidate positions) resumes where it stopped:
/// the arrangements proved to fail with their budgets, the positions walks
/// must cross, and the levels proved empty.
#[derive(Default)]
pub(crate) struct Memo {
    /// Largest budget each arrangement failed with.
    pub(super) failed: FxHashMap<Key, u32>,
    /// For an object standing on a position, the positions every walk of the
    /// graph from there to its goal crosses (`None`: no walk at all), computed
    /// when first needed.
    pub(super) crossed: FxHashMap<(u32, u32), Option<PosSet>>,
    /// No plan over the candidates has fewer extra actions.
    pub(super) proved: u32,
}

impl Memo {
    /// No plan over the candidates has fewer extra actions than this (the
    /// levels below were searched through).
    pub(crate) fn proved(&self) -> u32 {
        self.proved
    }
}

/// [`deepen`], resuming from what `memo` holds (which must come from
/// deepenings over `prob`'s graph) and adding to it, with the parking moves
/// in the order `guide` suggests.
pub(crate) fn deepen_resuming(
    prob: &mut Problem,
    memo: &mut Memo,
    from_extra: u32,
    max_extra: u32,
    limits: &Limits,
    guide: Option<&Guide>,
) -> (Deepening, u64) {
    deepen_with(prob, memo, from_extra, max_extra, limits, true, guide)
}

/// [`deepen_resuming`], with the cuts or without them.
fn deepen_with(
    prob: &mut Problem,
    memo: &mut Memo,
    from_extra: u32,
    max_extra: u32,
    limits: &Limits,
    pruned: bool,
    guide: Option<&Guide>,
) -> (Deepening, u64) {
    let blocks = cuts::goal_blockers(prob);
    let mut s = Search {
        prob,
        limits,
        memo,
        path: Vec::new(),
        nodes: 0,
        blocks,
        pruned,
        shuffle: None,
        stop_at: u64::MAX,
        guide,
    };
    let mut result = Deepening::NoneWithin;
    'levels: for extra in from_extra.max(s.memo.proved)..=max_extra {
        // Restarts (with the cuts): each gives up after its share of nodes
        // (Luby's sequence) and the next tries the objects in another order;
        // what a restart proved stays in the memo, so the level's proof goes
        // on. A plan is often found far sooner in another order.
        for restart in 0u32.. {
            s.shuffle = (restart > 0).then_some(u64::from(restart));
            s.stop_at = if pruned {
                s.nodes.saturating_add(RESTART_NODES * luby(restart + 1))
            } else {
                u64::MAX
            };
            let mut at = s.prob.start();
            match s.run(&mut at, extra) {
                Step::Found => {
                    let moves = std::mem::take(&mut s.path);
                    result = Deepening::Found { extra, moves };
                    break 'levels;
                }
                Step::Failed => {
                    s.memo.proved = s.memo.proved.max(extra + 1);
                    continue 'levels;
                }
                // The restart's share is spent, not the search's.
                Step::Stopped
                    if s.nodes > s.stop_at
                        && !s.limits.expired()
                        && s.limits.max_nodes.is_none_or(|m| s.nodes <= m) => {}
                Step::Stopped => {
                    result = Deepening::Stopped;
                    break 'levels;
                }
            }
        }
    }
    (result, s.nodes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateSpec, Kind, generate_kind};
    use crate::planners::Context;
    use crate::planners::moves::realize_moves;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]

        /// The cuts never change the fewest extra actions, and the plan the
        /// cut search finds is one: on small dense tables that no monotone
        /// plan solves, against the plain deepening. Nor does a guide.
        #[test]
        fn the_cuts_keep_the_optimum(
            (n, seed, density) in (3usize..8, 0u64..1_000_000, 0.3f64..0.45)
        ) {
            let spec = GenerateSpec { objects: n, density, seed, workspace_width: None, sizes: Vec::new(), shapes: Vec::new() };
            let Ok((inst, _)) = generate_kind(&spec, Kind::NonMonotone) else {
                return Ok(());
            };
            let ctx = Context::new(&inst, 0);
            let limits = Limits { max_nodes: Some(100_000), ..Limits::with_time(None) };
            let optimal = super::super::optimal::Optimal::default();
            let bg = optimal.buffered(&ctx, &limits).unwrap();
            let mut cut = Problem::new(&ctx, &bg);
            let (with_cuts, _) = deepen_with(&mut cut, &mut Memo::default(), 0, 3, &limits, true, None);
            let mut plain = Problem::new(&ctx, &bg);
            let (without, _) =
                deepen_with(&mut plain, &mut Memo::default(), 0, 3, &limits, false, None);
            // A guide (here an arbitrary one) changes the order of the moves
            // only: the same fewest extra actions.
            let guide = Guide {
                parks: (0..n).map(|o| (mix(seed, o) % 4) as u32).collect(),
                spots: (0..bg.graph.space().num_positions())
                    .filter(|&p| mix(seed ^ 1, p).is_multiple_of(3))
                    .collect(),
            };
            let mut guided = Problem::new(&ctx, &bg);
            let (with_guide, _) =
                deepen_with(&mut guided, &mut Memo::default(), 0, 3, &limits, true, Some(&guide));
            match (&with_cuts, &with_guide) {
                (Deepening::Stopped, _) | (_, Deepening::Stopped) => {}
                (Deepening::Found { extra: a, .. }, Deepening::Found { extra: b, moves }) => {
                    prop_assert_eq!(a, b);
                    prop_assert!(realize_moves(&bg.graph, guided.start(), moves).is_ok());
                }
                (a, b) => prop_assert_eq!(a, b),
            }
            match (&with_cuts, &without) {
                (Deepening::Stopped, _) | (_, Deepening::Stopped) => {}
                (Deepening::Found { extra: a, moves }, Deepening::Found { extra: b, .. }) => {
                    prop_assert_eq!(a, b);
                    let moving = cut.pending(&cut.start()).len();
                    prop_assert_eq!(moves.len(), moving + *a as usize);
                    prop_assert!(realize_moves(&bg.graph, cut.start(), moves).is_ok());
                }
                (a, b) => prop_assert_eq!(a, b),
            }
        }
    }

    #[test]
    fn restart_shares_follow_lubys_sequence() {
        let seq: Vec<u64> = (1..=15).map(luby).collect();
        assert_eq!(seq, [1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8]);
    }
}
