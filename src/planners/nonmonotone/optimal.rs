//! The exhaustive optimum (paper Sec. VII-B): the plan with the fewest actions
//! whose objects park only on candidate positions (the sampled and given
//! buffers, and every start and goal).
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
//! The first plan found is optimal among the candidates; `exhausted` once the
//! budget passes `max_extra`.

use super::Problem;
use super::buffers::BufferSettings;
use crate::bitset::{ObjSet, PosSet};
use crate::geometry::clearance::discs_overlap;
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::monotone::dfs_dp::precedence::{self, Analysis, Detour};
use crate::planners::monotone::dfs_dp::schedule::{MoveSet, Schedule};
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings, straight_plan};
use rustc_hash::FxHashMap;
use serde::Serialize;

/// Settings of the exhaustive search.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Optimal {
    /// Largest number of extra actions tried before answering `exhausted`.
    pub max_extra: u32,
    /// The candidate positions objects may be parked on (besides starts and
    /// goals): the paper's sampled buffers and spots from the free space.
    pub buffers: BufferSettings,
}

/// Free-space spots the exhaustive search considers: enough for a spot in the
/// pockets and beside the gaps of the paper's instances, few enough that the
/// search stays fast on them.
pub(crate) const FREE_SPACE_SPOTS: usize = 24;

/// Runs of `lazy` whose parking spots the exhaustive search considers too: the
/// spots `lazy` finds as moves need them (a pocket the free-space spots miss),
/// so that its plans are among the exhaustive search's.
pub(crate) const LAZY_RUNS: u32 = 2;

impl Default for Optimal {
    fn default() -> Self {
        Optimal {
            max_extra: 4,
            buffers: BufferSettings::with_free_space(FREE_SPACE_SPOTS).with_lazy_runs(LAZY_RUNS),
        }
    }
}

/// An arrangement as a key of the failure memo: inline (no allocation of its
/// own) up to 24 objects, so that a memo of millions of arrangements is freed
/// at once when a search ends at its deadline.
type Key = smallvec::SmallVec<[u32; 24]>;

/// How often (in nodes) the deadline is read: each node may run a precedence
/// analysis, so this is well under a millisecond.
const CLOCK_STRIDE: u64 = 64;

/// Budgets up to which the parking objects are restricted to those that could
/// rescue the necessary orderings ([`precedence::detours`]): its cost grows
/// steeply with the budget, and arrangements with more left are few.
const DETOUR_BUDGET: u32 = 2;

/// Nodes of a restart's unit share (see [`luby`]).
const RESTART_NODES: u64 = 2_000;

/// Luby's sequence 1, 1, 2, 1, 1, 2, 4, 1, ... (`i` from 1): restarts whose
/// shares follow it lose at most a logarithmic factor against the best fixed
/// share.
fn luby(i: u32) -> u64 {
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
fn mix(seed: u64, o: usize) -> u64 {
    let mut x =
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (o as u64).wrapping_add(0xD1B5_4A32_D192_ED03);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^ (x >> 29)
}

enum Step {
    Found,
    Failed,
    Stopped,
}

/// What [`Search::extra_needed`] proves about an arrangement.
struct Needed {
    /// At least this many extra actions.
    extra: u32,
    /// The objects of the disjoint cycles counted: each cycle's extra action
    /// is one of its objects'.
    cycle_members: ObjSet,
    /// Objects at their goals that must leave and come back.
    stepping_aside: ObjSet,
}

impl Needed {
    /// Nothing proved.
    fn none() -> Needed {
        Needed {
            extra: 0,
            cycle_members: ObjSet::new(),
            stepping_aside: ObjSet::new(),
        }
    }

    /// An arrangement from which some object can never get home.
    fn unreachable() -> Needed {
        Needed {
            extra: u32::MAX,
            cycle_members: ObjSet::new(),
            stepping_aside: ObjSet::new(),
        }
    }
}

struct Search<'p, 'a> {
    prob: &'p mut Problem<'a>,
    limits: &'p Limits,
    /// What is proved so far, this search's and earlier ones'.
    memo: &'p mut Memo,
    path: Vec<(usize, PositionId)>,
    nodes: u64,
    /// For each object, the positions whose disc overlaps its goal: while
    /// another object stands on one, it cannot go home.
    blocks: Vec<PosSet>,
    /// Whether the bounds and rules that cut the search apply (the plain
    /// deepening, with only the precedence analysis of DFS_DP at no budget,
    /// is what the tests compare the cut search with).
    pruned: bool,
    /// The current restart's order of the objects (`None`: by index).
    shuffle: Option<u64>,
    /// Nodes after which the current restart gives up.
    stop_at: u64,
    /// The order plans found before suggest for parking moves.
    guide: Option<&'p Guide>,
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
    fn parks(&self, o: usize) -> u32 {
        self.parks.get(o).copied().unwrap_or(0)
    }
}

/// The positions of `prob`'s graph whose disc overlaps each object's goal
/// (the goal itself left out).
fn goal_blockers(prob: &Problem) -> Vec<PosSet> {
    let space = prob.bg.graph.space();
    prob.goals
        .iter()
        .map(|&g| {
            (0..space.centres.len())
                .filter(|&q| {
                    q != g
                        && discs_overlap(
                            space.centres[g],
                            space.radii[g],
                            space.centres[q],
                            space.radii[q],
                        )
                })
                .collect()
        })
        .collect()
}

/// The number of vertex-disjoint cycles (found greedily, pairs first) among
/// the `pending` objects, where `waits(i, j)` says that `i` cannot go home
/// as its first move while `j` has not moved (or that `j`'s first move then
/// cannot be home). On such a cycle the first object to move, or the one it
/// waits for, moves elsewhere: an extra action per cycle, and disjoint cycles
/// need different objects.
fn disjoint_cycles(pending: &[usize], waits: impl Fn(usize, usize) -> bool) -> Vec<Vec<usize>> {
    let mut alive: Vec<usize> = pending.to_vec();
    let mut cycles = Vec::new();
    // Pairs first: they use the fewest objects.
    let mut k = 0;
    while k < alive.len() {
        let i = alive[k];
        if let Some(m) = (k + 1..alive.len()).find(|&m| waits(i, alive[m]) && waits(alive[m], i)) {
            cycles.push(vec![i, alive[m]]);
            alive.remove(m);
            alive.remove(k);
        } else {
            k += 1;
        }
    }
    // Then any cycle, by depth-first search over what is left.
    while let Some(cycle) = find_cycle(&alive, &waits) {
        alive.retain(|v| !cycle.contains(v));
        cycles.push(cycle);
    }
    cycles
}

/// A cycle of `waits` among `alive`, if there is one.
fn find_cycle(alive: &[usize], waits: &impl Fn(usize, usize) -> bool) -> Option<Vec<usize>> {
    // 0: unseen, 1: on the current path, 2: done.
    let mut state = vec![0u8; alive.len()];
    let mut path: Vec<(usize, usize)> = Vec::new();
    for root in 0..alive.len() {
        if state[root] != 0 {
            continue;
        }
        state[root] = 1;
        path.push((root, 0));
        while let Some(&mut (v, ref mut next)) = path.last_mut() {
            if let Some(w) =
                (*next..alive.len()).find(|&w| waits(alive[v], alive[w]) && state[w] != 2)
            {
                *next = w + 1;
                if state[w] == 1 {
                    let from = path.iter().position(|&(u, _)| u == w).expect("on the path");
                    return Some(path[from..].iter().map(|&(u, _)| alive[u]).collect());
                }
                state[w] = 1;
                path.push((w, 0));
            } else {
                state[v] = 2;
                path.pop();
            }
        }
    }
    None
}

impl Search<'_, '_> {
    /// `objects` in the current restart's order (as they are in the first).
    fn in_restart_order(&self, mut objects: Vec<usize>) -> Vec<usize> {
        if let Some(seed) = self.shuffle {
            objects.sort_by_key(|&o| mix(seed, o));
        }
        objects
    }

    fn run(&mut self, at: &mut Vec<PositionId>, budget: u32) -> Step {
        let key: Key = at.iter().map(|&p| p as u32).collect();
        if self.memo.failed.get(&key).is_some_and(|&b| b >= budget) {
            return Step::Failed;
        }
        self.nodes += 1;
        if self.nodes.is_multiple_of(CLOCK_STRIDE) {
            self.prob.progress.set_nodes(self.nodes);
            if self.limits.expired() {
                return Step::Stopped;
            }
        }
        if self.nodes > self.stop_at || self.limits.max_nodes.is_some_and(|m| self.nodes > m) {
            return Step::Stopped;
        }
        let pending = self.in_restart_order(self.prob.pending(at));
        if pending.is_empty() {
            return Step::Found;
        }
        let needed = if self.pruned {
            self.extra_needed(at, &pending)
        } else {
            Needed::none()
        };
        if needed.extra > budget {
            self.memo.failed.insert(key, budget);
            return Step::Failed;
        }
        // Goal moves (free), then parking moves (one extra each), then taking an
        // object off its goal (two extra). With no budget left, only the moves
        // the precedence analysis leaves first: every other pending object
        // must wait for one of them.
        let homeward = if budget == 0 {
            let sched = Schedule::monotone(at, &self.prob.goals, &ObjSet::new());
            let graph = &self.prob.bg.graph;
            let dict = &mut self.prob.dict;
            match precedence::analyse(graph, &sched, &MoveSet::new(), dict, self.limits) {
                Analysis::Dead => {
                    self.memo.failed.insert(key, budget);
                    return Step::Failed;
                }
                Analysis::Stopped => return Step::Stopped,
                Analysis::Order(_) if !self.pruned => pending.clone(),
                Analysis::Order(first) => {
                    self.in_restart_order(first.iter().map(|&k| sched.moves[k].object).collect())
                }
            }
        } else {
            pending.clone()
        };
        for &o in &homeward {
            let g = self.prob.goals[o];
            if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, g, budget) {
                return s;
            }
        }
        // When the bound is tight, every extra action of a plan is the one of a
        // cycle (by one of its objects) or an object at its goal stepping
        // aside: no other object may move elsewhere than home.
        let tight = self.pruned && needed.extra == budget;
        let mut may_park: Option<ObjSet> = tight.then(|| needed.cycle_members.clone());
        if (1..=DETOUR_BUDGET).contains(&budget) && self.pruned {
            // Parking costs one, taking an object off its goal two: a plan
            // that parks within this budget leaves the objects at their goals
            // where they are, and the necessary orderings of the monotone rest
            // say which objects could make the stops. With one extra action
            // left, nothing else is possible.
            let sched = Schedule::monotone(at, &self.prob.goals, &ObjSet::new());
            let graph = &self.prob.bg.graph;
            let k = budget as usize;
            let dict = &mut self.prob.dict;
            match precedence::detours(graph, &sched, &MoveSet::new(), dict, k, self.limits) {
                Detour::Dead if budget == 1 => {
                    self.memo.failed.insert(key, budget);
                    return Step::Failed;
                }
                Detour::Dead => may_park = Some(ObjSet::new()),
                Detour::Any => {}
                Detour::Only(rescuers) => {
                    may_park = Some(match may_park {
                        Some(m) => m.iter().filter(|&o| rescuers.contains(o)).collect(),
                        None => rescuers,
                    });
                }
            }
        }
        if budget >= 1 {
            let guide = self.guide;
            let mut parkers = pending.clone();
            if let Some(g) = guide {
                parkers.sort_by_key(|&o| std::cmp::Reverse(g.parks(o)));
            }
            for &o in &parkers {
                if may_park.as_ref().is_some_and(|m| !m.contains(o)) {
                    continue;
                }
                let mut spots = self.prob.bg.all_candidates(at, &self.prob.goals, o);
                if let Some(g) = guide {
                    spots.sort_by_key(|&p| !g.spots.contains(p));
                }
                for p in spots {
                    if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, p, budget - 1) {
                        return s;
                    }
                }
            }
        }
        if budget >= 2 {
            for o in self.in_restart_order(self.prob.at_goal(at)) {
                if tight && !needed.stepping_aside.contains(o) {
                    continue;
                }
                for p in self.prob.bg.all_candidates(at, &self.prob.goals, o) {
                    if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, p, budget - 2) {
                        return s;
                    }
                }
            }
        }
        self.memo.failed.insert(key, budget);
        Step::Failed
    }

    /// A lower bound on the extra actions any plan (of the search's moves)
    /// needs from `at`, with the same arguments as the in-plane lower bound,
    /// on the search's own graph: the disjoint cycles of waiting among the
    /// `pending` objects (`i` waits for `j` when `j` stands on a position that
    /// overlaps `i`'s goal or that every walk of `i` home crosses, or when
    /// every walk of `j` home crosses `i`'s goal), and two for each object at
    /// its goal that every walk home of a pending object crosses (it leaves
    /// and comes back). `u32::MAX` when a pending object has no walk home.
    fn extra_needed(&mut self, at: &[PositionId], pending: &[usize]) -> Needed {
        let mut crossed: Vec<&PosSet> = Vec::with_capacity(pending.len());
        for &i in pending {
            self.crossed_sets(at[i], i);
        }
        for &i in pending {
            match &self.memo.crossed[&(at[i] as u32, i as u32)] {
                Some(set) => crossed.push(set),
                None => return Needed::unreachable(),
            }
        }
        let goals = &self.prob.goals;
        let blocks = &self.blocks;
        // `waiting[i]`: the objects `i` waits for.
        let mut waiting = vec![ObjSet::new(); at.len()];
        for (a, &i) in pending.iter().enumerate() {
            for (b, &j) in pending.iter().enumerate() {
                if i != j
                    && (blocks[i].contains(at[j])
                        || crossed[a].contains(at[j])
                        || crossed[b].contains(goals[i]))
                {
                    waiting[i].insert(j);
                }
            }
        }
        let cycles = disjoint_cycles(pending, |i, j| waiting[i].contains(j));
        let stepping_aside: ObjSet = (0..at.len())
            .filter(|&j| at[j] == goals[j] && crossed.iter().any(|c| c.contains(at[j])))
            .collect();
        Needed {
            extra: (cycles.len() + 2 * stepping_aside.len()) as u32,
            cycle_members: cycles.into_iter().flatten().collect(),
            stepping_aside,
        }
    }

    /// Fills `crossed` for object `i` standing on `p`: the positions (other
    /// than `p` and the goal) that no walk of the graph from `p` to `i`'s goal
    /// avoids. Only the positions of one walk can be on all of them.
    fn crossed_sets(&mut self, p: PositionId, i: usize) {
        let key = (p as u32, i as u32);
        if self.memo.crossed.contains_key(&key) {
            return;
        }
        let graph = &self.prob.bg.graph;
        let g = self.prob.goals[i];
        let dict = &mut self.prob.dict;
        let set = dict.walk_set(graph, p, g, &PosSet::new()).map(|walk| {
            walk.iter()
                .filter(|&q| q != p && q != g && !dict.reachable(graph, p, g, &PosSet::single(q)))
                .collect()
        });
        self.memo.crossed.insert(key, set);
    }

    fn try_move(
        &mut self,
        at: &mut Vec<PositionId>,
        o: usize,
        to: PositionId,
        budget: u32,
    ) -> Step {
        if !self.prob.can_move(at, o, to) {
            return Step::Failed;
        }
        let was = at[o];
        at[o] = to;
        self.path.push((o, to));
        let s = self.run(at, budget);
        if !matches!(s, Step::Found) {
            self.path.pop();
        }
        at[o] = was;
        s
    }
}

impl Planner for Optimal {
    planner_settings!(name: "optimal", specs: Specs::EXHAUSTIVE, buffers);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(bg) = ctx.buffered(self.buffers, limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let mut prob = Problem::new(ctx, &bg);
        // No plan has fewer extra actions than the in-plane bound proves.
        let bound = ctx
            .plane_bound(limits)
            .unwrap_or_else(|| ctx.lower_bound_within(limits));
        let from = (bound.actions - bound.moving) as u32;
        let (result, nodes) = deepen(&mut prob, from, self.max_extra, limits);
        // A passage exactly one disc wide, which the decomposition loses:
        // straight moves meet the lower bound, so they are optimal.
        let straight = match result {
            Deepening::Found { .. } => None,
            _ => straight_plan(ctx.instance),
        };
        let out = match (result, straight) {
            (Deepening::Found { extra, moves }, _) => {
                prob.finish(&moves).stat("extra_actions", extra)
            }
            (_, Some(actions)) => Outcome::realized(Ok(actions)).stat("extra_actions", 0),
            (Deepening::Stopped, None) if limits.expired() => Outcome::unsolved(Status::Timeout),
            (Deepening::Stopped, None) => {
                Outcome::unsolved(Status::Exhausted).reason("node budget")
            }
            (Deepening::NoneWithin, None) => Outcome::unsolved(Status::Exhausted).reason(format!(
                "no plan with at most {} extra actions among the candidate spots",
                self.max_extra
            )),
        };
        out.on_graph(&bg)
            .stat("graph_searches", prob.dict.searches)
            .stat("dictionary_hits", prob.dict.hits)
            .nodes(nodes)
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
    failed: FxHashMap<Key, u32>,
    /// For an object standing on a position, the positions every walk of the
    /// graph from there to its goal crosses (`None`: no walk at all), computed
    /// when first needed.
    crossed: FxHashMap<(u32, u32), Option<PosSet>>,
    /// No plan over the candidates has fewer extra actions.
    proved: u32,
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
    let blocks = goal_blockers(prob);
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
            let spec = GenerateSpec { objects: n, density, seed, workspace_width: None, sizes: Vec::new() };
            let Ok((inst, _)) = generate_kind(&spec, Kind::NonMonotone) else {
                return Ok(());
            };
            let ctx = Context::new(&inst, 0);
            let limits = Limits { max_nodes: Some(100_000), ..Limits::with_time(None) };
            let bg = ctx.buffered(Optimal::default().buffers, &limits).unwrap();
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

    /// Objects 0..n on positions 0..n (`at[o] = o`), `i` waiting for `j`
    /// for each pair given.
    fn waiting(n: usize, pairs: &[(usize, usize)]) -> Vec<PosSet> {
        (0..n)
            .map(|i| {
                pairs
                    .iter()
                    .filter(|&&(a, _)| a == i)
                    .map(|&(_, b)| b)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn restart_shares_follow_lubys_sequence() {
        let seq: Vec<u64> = (1..=15).map(luby).collect();
        assert_eq!(seq, [1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8]);
    }

    #[test]
    fn disjoint_cycles_count_what_must_step_aside() {
        let at: Vec<PositionId> = (0..6).collect();
        let all: Vec<usize> = (0..6).collect();
        let count = |pairs: &[(usize, usize)], pending: &[usize]| {
            let blocks = waiting(6, pairs);
            disjoint_cycles(pending, |i, j| i != j && blocks[i].contains(at[j])).len()
        };
        // Two swaps: two objects step aside.
        assert_eq!(count(&[(0, 1), (1, 0), (2, 3), (3, 2)], &all), 2);
        // A 3-cycle and a chain: one.
        assert_eq!(count(&[(0, 1), (1, 2), (2, 0), (3, 4), (4, 5)], &all), 1);
        // A chain alone: none, whatever order it is found in.
        assert_eq!(count(&[(5, 4), (4, 3), (3, 2), (2, 1), (1, 0)], &all), 0);
        // Two 3-cycles sharing an object: one object breaks both.
        assert_eq!(
            count(&[(0, 1), (1, 2), (2, 0), (2, 3), (3, 4), (4, 2)], &all),
            1
        );
        // An object at its goal (not pending) waits for nobody.
        assert_eq!(count(&[(0, 1), (1, 0)], &[1, 2, 3]), 0);
    }
}
