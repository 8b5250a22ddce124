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
//! arrangement the largest budget with which it was proved to fail. With no
//! budget left the remaining problem is monotone and the precedence analysis of
//! DFS_DP cuts dead arrangements; with some left, an arrangement whose objects
//! away from home form more disjoint cycles of "`i`'s goal is under `j`" than
//! the budget is cut (each cycle sends one of its objects elsewhere first).
//! The first plan found is optimal among the candidates; `exhausted` once the
//! budget passes `max_extra`.

use super::Problem;
use super::buffers::BufferSettings;
use crate::bitset::{ObjSet, PosSet};
use crate::instance::{PositionId, discs_collide};
use crate::plan::Status;
use crate::planners::monotone::dfs_dp::precedence;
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

/// How often (in nodes) the deadline is read: each node may run a precedence
/// analysis, so this is well under a millisecond.
const CLOCK_STRIDE: u64 = 64;

enum Step {
    Found,
    Failed,
    Stopped,
}

struct Search<'p, 'a> {
    prob: &'p mut Problem<'a>,
    limits: &'p Limits,
    /// Largest budget each arrangement failed with.
    failed: FxHashMap<Box<[u32]>, u32>,
    path: Vec<(usize, PositionId)>,
    nodes: u64,
    /// For each object, the positions whose disc overlaps its goal: while
    /// another object stands on one, it cannot go home.
    blocks: Vec<PosSet>,
}

/// The positions of `prob`'s graph whose disc overlaps each object's goal
/// (the goal itself left out).
fn goal_blockers(prob: &Problem) -> Vec<PosSet> {
    let space = &prob.bg.graph.space;
    prob.goals
        .iter()
        .map(|&g| {
            (0..space.centres.len())
                .filter(|&q| {
                    q != g && discs_collide(space.centres[g], space.centres[q], space.radius)
                })
                .collect()
        })
        .collect()
}

/// A lower bound on the extra actions any plan needs from `at`: the number of
/// vertex-disjoint cycles (found greedily, pairs first) among the `pending`
/// objects, where `i` waits for `j` while `j` stands on a position that
/// overlaps `i`'s goal. On such a cycle no object can go home first, so one
/// of them moves elsewhere before: an extra action per cycle, and disjoint
/// cycles need different objects.
fn disjoint_cycles(blocks: &[PosSet], at: &[PositionId], pending: &[usize]) -> u32 {
    let waits = |i: usize, j: usize| i != j && blocks[i].contains(at[j]);
    let mut alive: Vec<usize> = pending.to_vec();
    let mut count = 0;
    // Pairs first: they use the fewest objects.
    let mut k = 0;
    while k < alive.len() {
        let i = alive[k];
        if let Some(m) = (k + 1..alive.len()).find(|&m| waits(i, alive[m]) && waits(alive[m], i)) {
            alive.remove(m);
            alive.remove(k);
            count += 1;
        } else {
            k += 1;
        }
    }
    // Then any cycle, by depth-first search over what is left.
    while let Some(cycle) = find_cycle(&alive, &waits) {
        alive.retain(|v| !cycle.contains(v));
        count += 1;
    }
    count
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
    fn run(&mut self, at: &mut Vec<PositionId>, budget: u32) -> Step {
        let key: Box<[u32]> = at.iter().map(|&p| p as u32).collect();
        if self.failed.get(&key).is_some_and(|&b| b >= budget) {
            return Step::Failed;
        }
        self.nodes += 1;
        if self.nodes.is_multiple_of(CLOCK_STRIDE) {
            self.prob.progress.set_nodes(self.nodes);
            if self.limits.expired() {
                return Step::Stopped;
            }
        }
        if self.limits.max_nodes.is_some_and(|m| self.nodes > m) {
            return Step::Stopped;
        }
        let pending = self.prob.pending(at);
        if pending.is_empty() {
            return Step::Found;
        }
        if budget > 0 && disjoint_cycles(&self.blocks, at, &pending) > budget {
            self.failed.insert(key, budget);
            return Step::Failed;
        }
        if budget == 0 {
            let sched = Schedule::monotone(at, &self.prob.goals, &ObjSet::new());
            let graph = &self.prob.bg.graph;
            if precedence::analyse(graph, &sched, &MoveSet::new(), &mut self.prob.dict).is_none() {
                self.failed.insert(key, budget);
                return Step::Failed;
            }
        }
        // Goal moves (free), then parking moves (one extra each), then taking an
        // object off its goal (two extra).
        for &o in &pending {
            let g = self.prob.goals[o];
            if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, g, budget) {
                return s;
            }
        }
        if budget >= 1 {
            for &o in &pending {
                for p in self.prob.bg.all_candidates(at, &self.prob.goals, o) {
                    if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, p, budget - 1) {
                        return s;
                    }
                }
            }
        }
        if budget >= 2 {
            for o in self.prob.at_goal(at) {
                for p in self.prob.bg.all_candidates(at, &self.prob.goals, o) {
                    if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, p, budget - 2) {
                        return s;
                    }
                }
            }
        }
        self.failed.insert(key, budget);
        Step::Failed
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
        let bound = ctx.plane_bound();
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
    let blocks = goal_blockers(prob);
    let mut s = Search {
        prob,
        limits,
        failed: FxHashMap::default(),
        path: Vec::new(),
        nodes: 0,
        blocks,
    };
    for extra in from_extra..=max_extra {
        let mut at = s.prob.start();
        match s.run(&mut at, extra) {
            Step::Found => {
                let moves = std::mem::take(&mut s.path);
                return (Deepening::Found { extra, moves }, s.nodes);
            }
            Step::Failed => {}
            Step::Stopped => return (Deepening::Stopped, s.nodes),
        }
    }
    (Deepening::NoneWithin, s.nodes)
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn disjoint_cycles_count_what_must_step_aside() {
        let at: Vec<PositionId> = (0..6).collect();
        let all: Vec<usize> = (0..6).collect();
        let count = |pairs: &[(usize, usize)], pending: &[usize]| {
            disjoint_cycles(&waiting(6, pairs), &at, pending)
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
