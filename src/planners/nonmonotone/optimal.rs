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
//! DFS_DP cuts dead arrangements. The first plan found is optimal among the
//! candidates; `exhausted` once the budget passes `max_extra`.

use super::Problem;
use super::buffers::BufferSettings;
use crate::bitset::ObjSet;
use crate::instance::PositionId;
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
    let mut s = Search {
        prob,
        limits,
        failed: FxHashMap::default(),
        path: Vec::new(),
        nodes: 0,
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
