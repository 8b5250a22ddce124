//! DFS_DP, the paper's Alg. 2: depth-first search over arrangements (the set of
//! objects already at their goals), each visited once, with transitions tested on
//! the region graph of starts and goals and remembered in the path dictionary.
//!
//! Complete for monotone instances (Proposition 1): it answers `solved` with one
//! action per object that must move, or `not_monotone` once every accessible
//! arrangement has been expanded.

use super::MonotoneProblem;
use crate::bitset::{ObjSet, PosSet};
use crate::plan::Status;
use crate::planners::paths::PathDictionary;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, realize_moves};
use crate::regions::RegionGraph;
use rustc_hash::FxHashSet;
use serde_json::{Value, json};

/// Settings of DFS_DP.
#[derive(Clone, Copy, Debug, Default)]
pub struct DfsDp {}

/// What one DFS_DP run found.
#[derive(Clone, Debug)]
pub struct DfsResult {
    /// `Solved`, `NotMonotone`, `Timeout` or `Exhausted` (node budget).
    pub status: Status,
    /// The objects in the order they move, when solved.
    pub order: Vec<usize>,
    /// Every arrangement found accessible (the search tree's nodes).
    pub visited: FxHashSet<ObjSet>,
}

struct Frame {
    state: ObjSet,
    occupied: PosSet,
    moved: usize,
    next: usize,
}

/// Runs DFS_DP from the arrangement where the objects in `start` are at their
/// goals (the others at their starts) towards the goal arrangement.
pub fn search(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
    start: ObjSet,
    dict: &mut PathDictionary,
    limits: &Limits,
) -> DfsResult {
    let n = prob.n;
    let all = prob.all();
    let mut visited: FxHashSet<ObjSet> = Default::default();
    visited.insert(start);
    let done = |status, order, visited| DfsResult {
        status,
        order,
        visited,
    };
    if start == all {
        return done(Status::Solved, Vec::new(), visited);
    }
    let mut stack = vec![Frame {
        state: start,
        occupied: prob.occupied(&start),
        moved: usize::MAX,
        next: 0,
    }];
    let mut steps: u64 = 0;
    while let Some(top) = stack.last_mut() {
        steps += 1;
        if steps.is_multiple_of(64) && limits.expired() {
            return done(Status::Timeout, Vec::new(), visited);
        }
        if limits.max_nodes.is_some_and(|m| visited.len() as u64 > m) {
            return done(Status::Exhausted, Vec::new(), visited);
        }
        if top.next >= prob.movable.len() {
            stack.pop();
            continue;
        }
        let o = prob.movable[top.next];
        top.next += 1;
        if top.state.contains(o) {
            continue;
        }
        let new = top.state.with(o);
        if visited.contains(&new) {
            continue;
        }
        let forbidden = top.occupied.without(o);
        if !dict.reachable(graph, o, n + o, forbidden) {
            continue;
        }
        visited.insert(new);
        let occupied = forbidden.with(n + o);
        if new == all {
            let mut order: Vec<usize> = stack.iter().skip(1).map(|f| f.moved).collect();
            order.push(o);
            return done(Status::Solved, order, visited);
        }
        stack.push(Frame {
            state: new,
            occupied,
            moved: o,
            next: 0,
        });
    }
    done(Status::NotMonotone, Vec::new(), visited)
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
        json!({})
    }

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(graph) = ctx.graph(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let prob = MonotoneProblem::new(ctx.instance);
        let mut dict = PathDictionary::default();
        let res = search(graph, &prob, ObjSet::EMPTY, &mut dict, limits);
        let stats = |o: Outcome| {
            o.stat("nodes", res.visited.len())
                .stat("graph_searches", dict.searches)
                .stat("dictionary_hits", dict.hits)
        };
        if res.status != Status::Solved {
            return stats(Outcome::unsolved(res.status));
        }
        let n = prob.n;
        let moves: Vec<(usize, usize)> = res.order.iter().map(|&o| (o, n + o)).collect();
        match realize_moves(&graph.space, (0..n).collect(), &moves) {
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
