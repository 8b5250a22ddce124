//! The IP solver (paper Sec. VII-A): choose one path class per object, among the
//! region-graph walks with distinct minimal interference sets, so that the
//! dependency graph is acyclic; an integer program solved with good_lp's
//! pure-Rust microlp backend.
//!
//! Acyclicity uses ordering variables `u` (a topological rank per object): a class
//! of `i` crossing `start(j)` forces `u_j + 1 <= u_i`, one crossing `goal(j)` forces
//! `u_i + 1 <= u_j`, each relaxed by a big M unless the class is chosen.

use super::MonotoneProblem;
use super::proof::{Verdict, decide};
use crate::bitset::PosSet;
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use crate::regions::RegionGraph;
use good_lp::{
    Expression, ProblemVariables, Solution, SolverModel, Variable, WithTimeLimit, constraint,
    microlp, variable,
};
use rustc_hash::FxHashSet;
use serde::Serialize;

/// Settings of the IP solver.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Ip {
    /// Most region-graph searches spent enumerating path classes, per object. Past it
    /// the enumeration is incomplete and an infeasible program only means `exhausted`.
    pub max_searches_per_object: usize,
    /// The integer-programming backend (good_lp's pure-Rust one).
    pub backend: &'static str,
}

impl Default for Ip {
    fn default() -> Self {
        Ip {
            max_searches_per_object: 20_000,
            backend: "microlp",
        }
    }
}

/// All minimal interference sets (outside the object's own start and goal) of walks
/// from `from` to `to` avoiding `forbidden`, by branching on the positions of each
/// walk found; `complete` is false when the search budget ran out first.
pub(crate) fn path_classes(
    graph: &RegionGraph,
    from: usize,
    to: usize,
    forbidden: &PosSet,
    own: &PosSet,
    budget: usize,
    limits: &Limits,
) -> (Vec<PosSet>, bool) {
    let mut found: Vec<PosSet> = Vec::new();
    let mut seen: FxHashSet<PosSet> = Default::default();
    let mut stack = vec![forbidden.clone()];
    let mut searches = 0;
    while let Some(f) = stack.pop() {
        if !seen.insert(f.clone()) {
            continue;
        }
        if searches >= budget || limits.expired() {
            return (minimal(found), false);
        }
        searches += 1;
        let Some(w) = graph.walk(from, to, &f) else {
            continue;
        };
        let s = w.interference.difference(own);
        for p in s.iter() {
            stack.push(f.with(p));
        }
        if !found.contains(&s) {
            found.push(s);
        }
    }
    (minimal(found), true)
}

fn minimal(sets: Vec<PosSet>) -> Vec<PosSet> {
    let mut out: Vec<PosSet> = Vec::new();
    let mut sorted = sets;
    sorted.sort_by_key(|s| s.len());
    for s in sorted {
        if !out.iter().any(|o| o.is_subset(&s)) {
            out.push(s);
        }
    }
    out
}

impl Planner for Ip {
    planner_settings!(name: "ip", specs: Specs::INCOMPLETE_MONOTONE);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let prob = MonotoneProblem::new(ctx.instance);
        let (mut total, mut complete) = (0, true);
        let mut search = |graph: &RegionGraph, limits: &Limits| {
            let (verdict, classes, done) = self.search_on(graph, &prob, limits);
            total += classes;
            complete &= done;
            verdict
        };
        let decision = decide(ctx, limits, &mut search);
        decision
            .outcome(ctx, prob.from.clone())
            .stat("classes", total)
            .stat("enumeration_complete", complete)
    }
}

impl Ip {
    /// The IP on one decomposition: the verdict, the number of path classes,
    /// and whether their enumeration was complete (an infeasible program is a
    /// verdict only then).
    fn search_on(
        &self,
        graph: &RegionGraph,
        prob: &MonotoneProblem,
        limits: &Limits,
    ) -> (Verdict, usize, bool) {
        let n = prob.n;
        let mut classes: Vec<Vec<PosSet>> = vec![Vec::new(); n];
        let mut complete = true;
        for &i in &prob.movable {
            let own = PosSet::single(prob.from[i]).with(prob.to[i]);
            let (c, done) = path_classes(
                graph,
                prob.from[i],
                prob.to[i],
                &prob.fixed,
                &own,
                limits.max_nodes.map_or(self.max_searches_per_object, |m| {
                    self.max_searches_per_object.min(m as usize)
                }),
                limits,
            );
            if limits.expired() {
                return (Verdict::Stopped(Status::Timeout), 0, false);
            }
            complete &= done;
            if c.is_empty() && done {
                // Object `i` has no path at all.
                return (Verdict::NotMonotone(None), 0, true);
            }
            classes[i] = c;
        }
        let total: usize = classes.iter().map(Vec::len).sum();
        let mut vars = ProblemVariables::new();
        let x: Vec<Vec<Variable>> = classes
            .iter()
            .map(|cs| cs.iter().map(|_| vars.add(variable().binary())).collect())
            .collect();
        let u: Vec<Variable> = (0..n)
            .map(|_| vars.add(variable().min(0.0).max(n as f64)))
            .collect();
        let big = n as f64 + 1.0;
        let objective: Expression = classes
            .iter()
            .zip(&x)
            .flat_map(|(cs, xs)| cs.iter().zip(xs).map(|(c, &v)| c.len() as f64 * v))
            .sum();
        let mut model = vars.minimise(objective).using(microlp);
        if let Some(d) = limits.deadline {
            let left = d
                .saturating_duration_since(std::time::Instant::now())
                .as_secs_f64();
            model = model.with_time_limit(left.max(0.001));
        }
        for &i in &prob.movable {
            let one: Expression = x[i].iter().map(|&v| Expression::from(v)).sum();
            model = model.with(constraint!(one == 1.0));
            for (c, &v) in classes[i].iter().zip(&x[i]) {
                for &j in &prob.movable {
                    if j == i {
                        continue;
                    }
                    if c.contains(prob.from[j]) {
                        model = model.with(constraint!(u[j] + 1.0 <= u[i] + big * (1.0 - v)));
                    }
                    if c.contains(prob.to[j]) {
                        model = model.with(constraint!(u[i] + 1.0 <= u[j] + big * (1.0 - v)));
                    }
                }
            }
        }
        let solution = match model.solve() {
            Ok(s) => s,
            Err(good_lp::ResolutionError::Infeasible) if complete => {
                return (Verdict::NotMonotone(None), total, complete);
            }
            Err(_) if limits.expired() => {
                return (Verdict::Stopped(Status::Timeout), total, complete);
            }
            Err(_) => return (Verdict::Stopped(Status::Exhausted), total, complete),
        };
        let mut order = prob.movable.clone();
        order.sort_by(|&a, &b| {
            solution
                .value(u[a])
                .total_cmp(&solution.value(u[b]))
                .then(a.cmp(&b))
        });
        let moves = order.iter().map(|&o| (o, prob.to[o])).collect();
        (Verdict::Solved(moves), total, complete)
    }
}
