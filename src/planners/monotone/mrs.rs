//! mRS, the monotone rearrangement solver of Stilman et al. (2007): backtracking
//! over the orders in which objects move to their goals, with no memory of the
//! arrangements already explored (so the same set of placed objects may be
//! searched once per order that reaches it: O(n!) against DFS_DP's O(2^n)).

use super::MonotoneProblem;
use super::proof::{Verdict, decide};
use crate::bitset::{ObjSet, PosSet};
use crate::plan::Status;
use crate::planners::dictionary::PathDictionary;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use crate::regions::RegionGraph;
use serde::Serialize;

/// Settings of mRS (none: the search is the published one).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Mrs {}

struct Search<'a> {
    graph: &'a RegionGraph,
    prob: &'a MonotoneProblem,
    dict: PathDictionary,
    limits: &'a Limits,
    nodes: u64,
    order: Vec<usize>,
}

impl Search<'_> {
    /// `Some(true)` solved, `Some(false)` no order from here, `None` stopped by a limit.
    fn run(&mut self, state: &ObjSet, occupied: &PosSet, all: &ObjSet) -> Option<bool> {
        if state == all {
            return Some(true);
        }
        self.nodes += 1;
        if self.limits.expired() || self.limits.max_nodes.is_some_and(|m| self.nodes > m) {
            return None;
        }
        for k in 0..self.prob.movable.len() {
            let o = self.prob.movable[k];
            if state.contains(o) {
                continue;
            }
            let (from, to) = (self.prob.from[o], self.prob.to[o]);
            let forbidden = occupied.without(from);
            if forbidden.contains(to) || !self.dict.reachable(self.graph, from, to, &forbidden) {
                continue;
            }
            self.order.push(o);
            if self.run(&state.with(o), &forbidden.with(to), all)? {
                return Some(true);
            }
            self.order.pop();
        }
        Some(false)
    }
}

/// mRS on `prob`: the status (`Solved`, `NotMonotone`, `Timeout`, `Exhausted`
/// for the node budget), the order of objects when solved, and the nodes expanded.
pub(crate) fn order(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
    dict: &mut PathDictionary,
    limits: &Limits,
) -> (Status, Vec<usize>, u64) {
    let mut s = Search {
        graph,
        prob,
        dict: std::mem::take(dict),
        limits,
        nodes: 0,
        order: Vec::new(),
    };
    let res = s.run(&ObjSet::new(), &prob.occupied(&ObjSet::new()), &prob.all());
    *dict = s.dict;
    let status = match res {
        None if limits.expired() => Status::Timeout,
        None => Status::Exhausted,
        Some(false) => Status::NotMonotone,
        Some(true) => Status::Solved,
    };
    (status, s.order, s.nodes)
}

impl Planner for Mrs {
    planner_settings!(name: "mrs", specs: Specs::COMPLETE_MONOTONE);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let prob = MonotoneProblem::new(ctx.instance);
        let mut nodes = 0u64;
        let mut search = |graph: &RegionGraph, limits: &Limits| {
            let mut dict = PathDictionary::recording();
            let (status, order, n) = order(graph, &prob, &mut dict, limits);
            nodes += n;
            match status {
                Status::Solved => Verdict::Solved(order.iter().map(|&o| (o, prob.to[o])).collect()),
                Status::NotMonotone => Verdict::NotMonotone(Some(dict.failures())),
                other => Verdict::Stopped(other),
            }
        };
        let decision = decide(ctx, limits, &mut search);
        decision.outcome(ctx, prob.from.clone()).nodes(nodes)
    }
}
