//! fmRS, after Krontiris and Bekris (2016): one path per object with the fewest
//! constraints, then a topological sort of the dependency graph those paths
//! induce. Fast and incomplete: a cycle means `exhausted`, never `not_monotone`.

use super::MonotoneProblem;
use crate::bitset::PosSet;
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings, realize_moves};
use crate::regions::RegionGraph;
use serde::Serialize;
use std::collections::BTreeSet;

/// Settings of fmRS (none).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Fmrs {}

/// `before[i]`: the objects that must move before `i` given one path per object.
/// `None` when an object has no path at all.
pub(crate) fn dependency_graph(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
) -> Option<Vec<BTreeSet<usize>>> {
    let n = prob.n;
    let mut before = vec![BTreeSet::new(); n];
    for &i in &prob.movable {
        let own = PosSet::single(prob.from[i]).with(prob.to[i]);
        let w = graph.min_constraint_walk(prob.from[i], prob.to[i], &prob.fixed, &own)?;
        let crossed = w.interference.difference(&own);
        for &j in &prob.movable {
            if j == i {
                continue;
            }
            if crossed.contains(prob.from[j]) {
                // The path crosses j's current position: j must have left first.
                before[i].insert(j);
            }
            if crossed.contains(prob.to[j]) {
                // The path crosses goal(j): i must pass before j arrives.
                before[j].insert(i);
            }
        }
    }
    Some(before)
}

/// Kahn's algorithm, smallest index first; `None` on a cycle.
pub(crate) fn topological_order(
    objects: &[usize],
    before: &[BTreeSet<usize>],
) -> Option<Vec<usize>> {
    let mut remaining: BTreeSet<usize> = objects.iter().copied().collect();
    let mut order = Vec::with_capacity(objects.len());
    while !remaining.is_empty() {
        let next = *remaining
            .iter()
            .find(|&&i| before[i].iter().all(|j| !remaining.contains(j)))?;
        remaining.remove(&next);
        order.push(next);
    }
    Some(order)
}

/// fmRS on `prob`: an order of the movable objects, or why there is none
/// ("an object has no path", "dependency cycle").
pub(crate) fn order(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
) -> Result<Vec<usize>, &'static str> {
    let before = dependency_graph(graph, prob).ok_or("an object has no path")?;
    topological_order(&prob.movable, &before).ok_or("dependency cycle")
}

impl Planner for Fmrs {
    planner_settings!(name: "fmrs", specs: Specs::INCOMPLETE_MONOTONE);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(graph) = ctx.graph(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let prob = MonotoneProblem::new(ctx.instance);
        let Some(before) = dependency_graph(graph, &prob) else {
            return Outcome::unsolved(Status::Exhausted).reason("an object has no path");
        };
        if limits.expired() {
            return Outcome::unsolved(Status::Timeout);
        }
        let Some(order) = topological_order(&prob.movable, &before) else {
            return Outcome::unsolved(Status::Exhausted).reason("dependency cycle");
        };
        let moves: Vec<_> = order.iter().map(|&o| (o, prob.to[o])).collect();
        Outcome::realized(realize_moves(graph, prob.from.clone(), &moves))
    }
}
