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
#[derive(Clone, Copy, Debug)]
pub struct DfsDp {
    /// Prune with necessary orderings (see [`Precedence`]): the paper's Alg. 2
    /// when `false`. Both are complete; pruning settles non-monotone instances
    /// without enumerating every accessible arrangement.
    pub prune: bool,
}

impl Default for DfsDp {
    fn default() -> Self {
        DfsDp { prune: true }
    }
}

/// What one DFS_DP run found.
#[derive(Clone, Debug)]
pub struct DfsResult {
    /// `Solved`, `NotMonotone`, `Timeout` or `Exhausted` (node budget).
    pub status: Status,
    /// The objects in the order they move, when solved.
    pub order: Vec<usize>,
    /// Every arrangement found accessible (the search tree's nodes).
    pub visited: FxHashSet<ObjSet>,
    /// Arrangements proved dead by the precedence analysis.
    pub pruned: u64,
}

struct Frame {
    state: ObjSet,
    occupied: PosSet,
    moved: usize,
    /// Objects to try from this arrangement, in order.
    candidates: Vec<usize>,
    next: usize,
}

/// Necessary orderings among the objects still at their starts in an arrangement.
///
/// With `base` the positions surely occupied from now on (objects that never move,
/// objects already at their goals), object `i` must wait for `j` ("`j` before `i`")
/// when no walk of `i` avoids `base` and `start(j)`, and must go before `j` when no
/// walk of `i` avoids `base` and `goal(j)`. Fewer obstacles than at any real move,
/// so these orders hold in every monotone completion: a cycle among them, or an
/// object that cannot move even with its predecessors gone and its successors not
/// yet placed, proves the arrangement dead.
pub struct Precedence;

impl Precedence {
    /// `None` when the arrangement `at_goal` has no monotone completion (proved);
    /// otherwise the objects that may move next (those with no predecessor).
    pub fn analyse(
        graph: &RegionGraph,
        prob: &MonotoneProblem,
        at_goal: &ObjSet,
        dict: &mut PathDictionary,
    ) -> Option<Vec<usize>> {
        let n = prob.n;
        let rest: Vec<usize> = prob
            .movable
            .iter()
            .copied()
            .filter(|&i| !at_goal.contains(i))
            .collect();
        let mut base = prob.fixed;
        for j in at_goal.iter() {
            base.insert(n + j);
        }
        let mut reach = |i: usize, forbidden: PosSet| dict.reachable(graph, i, n + i, forbidden);
        // before[i]: objects that must move before i.
        let mut before = vec![ObjSet::EMPTY; n];
        for &i in &rest {
            if !reach(i, base) {
                return None;
            }
        }
        for &i in &rest {
            for &j in &rest {
                if i == j {
                    continue;
                }
                if !reach(i, base.with(j)) {
                    before[i].insert(j);
                }
                if !reach(i, base.with(n + j)) {
                    before[j].insert(i);
                }
            }
        }
        // Transitive closure (Warshall on bit sets) and cycle check.
        for &k in &rest {
            let bk = before[k];
            for &i in &rest {
                if before[i].contains(k) {
                    before[i] = before[i].union(&bk);
                }
            }
        }
        if rest.iter().any(|&i| before[i].contains(i)) {
            return None;
        }
        // Strong test: when i moves, its predecessors sit on their goals and its
        // successors on their starts.
        for &i in &rest {
            let mut forbidden = base;
            for &j in &rest {
                if before[i].contains(j) {
                    forbidden.insert(n + j);
                } else if before[j].contains(i) {
                    forbidden.insert(j);
                }
            }
            if !reach(i, forbidden) {
                return None;
            }
        }
        Some(rest.into_iter().filter(|&i| before[i].is_empty()).collect())
    }
}

/// Runs DFS_DP from the arrangement where the objects in `start` are at their
/// goals (the others at their starts) towards the goal arrangement.
pub fn search(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
    start: ObjSet,
    dict: &mut PathDictionary,
    limits: &Limits,
    cfg: &DfsDp,
) -> DfsResult {
    let n = prob.n;
    let all = prob.all();
    let mut visited: FxHashSet<ObjSet> = Default::default();
    visited.insert(start);
    let mut pruned = 0u64;
    let result = |status, order, visited, pruned| DfsResult {
        status,
        order,
        visited,
        pruned,
    };
    if start == all {
        return result(Status::Solved, Vec::new(), visited, pruned);
    }
    let candidates = |state: &ObjSet, dict: &mut PathDictionary, pruned: &mut u64| -> Vec<usize> {
        if cfg.prune {
            match Precedence::analyse(graph, prob, state, dict) {
                Some(c) => c,
                None => {
                    *pruned += 1;
                    Vec::new()
                }
            }
        } else {
            prob.movable
                .iter()
                .copied()
                .filter(|&o| !state.contains(o))
                .collect()
        }
    };
    let first = candidates(&start, dict, &mut pruned);
    let mut stack = vec![Frame {
        state: start,
        occupied: prob.occupied(&start),
        moved: usize::MAX,
        candidates: first,
        next: 0,
    }];
    let mut steps: u64 = 0;
    while let Some(top) = stack.last_mut() {
        steps += 1;
        if steps.is_multiple_of(16) && limits.expired() {
            return result(Status::Timeout, Vec::new(), visited, pruned);
        }
        if limits.max_nodes.is_some_and(|m| visited.len() as u64 > m) {
            return result(Status::Exhausted, Vec::new(), visited, pruned);
        }
        if top.next >= top.candidates.len() {
            stack.pop();
            continue;
        }
        let o = top.candidates[top.next];
        top.next += 1;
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
            return result(Status::Solved, order, visited, pruned);
        }
        let next_candidates = candidates(&new, dict, &mut pruned);
        stack.push(Frame {
            state: new,
            occupied,
            moved: o,
            candidates: next_candidates,
            next: 0,
        });
    }
    result(Status::NotMonotone, Vec::new(), visited, pruned)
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
        let res = search(graph, &prob, ObjSet::EMPTY, &mut dict, limits, self);
        let stats = |o: Outcome| {
            o.stat("nodes", res.visited.len())
                .stat("pruned", res.pruned)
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
