//! DFS_DP, the paper's Alg. 2: depth-first search over arrangements (the set of
//! objects already at their goals), each visited once, with transitions tested on
//! the region graph of starts and goals and remembered in the path dictionary.
//!
//! Complete for monotone instances (Proposition 1): it answers `solved` with one
//! action per object that must move, or `not_monotone` once every accessible
//! arrangement has been expanded.

use super::MonotoneProblem;
use crate::plan::Status;
use crate::planners::paths::PathDictionary;
use crate::planners::schedule::{self, MoveSet, Schedule, SearchResult};
use crate::planners::{Context, Limits, Outcome, Planner, Specs, realize_moves};
use crate::regions::RegionGraph;
use serde_json::{Value, json};

/// Settings of DFS_DP.
#[derive(Clone, Copy, Debug)]
pub struct DfsDp {
    /// Prune with necessary orderings (see [`schedule::Precedence`]): the paper's Alg. 2
    /// when `false`. Both are complete; pruning settles non-monotone instances
    /// without enumerating every accessible arrangement.
    pub prune: bool,
}

impl Default for DfsDp {
    fn default() -> Self {
        DfsDp { prune: true }
    }
}

/// Runs DFS_DP on the monotone problem `prob` (from its current arrangement
/// straight to the goals), in the shared engine of [`crate::planners::schedule`].
pub fn search(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
    dict: &mut PathDictionary,
    limits: &Limits,
    cfg: &DfsDp,
) -> (Schedule, SearchResult) {
    let sched = prob.schedule();
    let res = schedule::search(graph, &sched, MoveSet::EMPTY, dict, limits, cfg.prune);
    (sched, res)
}

impl Planner for DfsDp {
    fn name(&self) -> &'static str {
        "dfs-dp"
    }

    fn specs(&self) -> Specs {
        Specs {
            monotone: true,
            complete: true,
            uses_buffers: false,
            optimal: true,
        }
    }

    fn config(&self) -> Value {
        json!({ "prune": self.prune })
    }

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(graph) = ctx.graph(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let prob = MonotoneProblem::new(ctx.instance);
        let mut dict = PathDictionary::default();
        let (sched, res) = search(graph, &prob, &mut dict, limits, self);
        let stats = |o: Outcome| {
            o.stat("nodes", res.tree.len())
                .stat("pruned", res.pruned)
                .stat("graph_searches", dict.searches)
                .stat("dictionary_hits", dict.hits)
        };
        if res.status != Status::Solved {
            return stats(Outcome::unsolved(res.status));
        }
        let moves: Vec<(usize, usize)> = res
            .order
            .iter()
            .map(|&k| (sched.moves[k].object, sched.moves[k].to))
            .collect();
        match realize_moves(&graph.space, prob.from.clone(), &moves) {
            Ok(actions) => stats(Outcome {
                status: Status::Solved,
                actions,
                stats: Default::default(),
            }),
            Err(e) => {
                stats(Outcome::unsolved(Status::Exhausted).stat("realize_error", e.to_string()))
            }
        }
    }
}
