//! DFS_DP, the paper's Alg. 2: depth-first search over the sets of moves already
//! made, each set visited once, with transitions tested on the region graph and
//! remembered in the path dictionary.
//!
//! The search orders the moves of a schedule (`schedule::Schedule`): for DFS_DP one move per object
//! not at its goal, so a state is the set of objects at their goals (the paper's
//! arrangement); EDFS_DP (`planners::nonmonotone::edfs_dp`) runs the same
//! search over schedules whose moves are split through buffers.
//!
//! Complete (Proposition 1 of the paper, extended to split moves): it answers
//! `Solved` with an order, or `NotMonotone` once every accessible state has been
//! expanded, meaning no order of *these* moves works. With pruning
//! (`precedence`) it also answers `NotMonotone` when the necessary orderings
//! prove every completion of a state impossible.

pub(crate) mod precedence;
pub(crate) mod schedule;

use super::MonotoneProblem;
use super::proof::{Verdict, decide};
use crate::plan::Status;
use crate::planners::dictionary::PathDictionary;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use crate::regions::RegionGraph;
use rustc_hash::FxHashSet;
use schedule::{MoveSet, Schedule};
use serde::Serialize;

/// Settings of DFS_DP.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DfsDp {
    /// Prune with necessary orderings (module `precedence`): the paper's Alg. 2
    /// when `false`. Both are complete; pruning settles non-monotone instances
    /// without enumerating every accessible arrangement.
    pub prune: bool,
}

impl Default for DfsDp {
    fn default() -> Self {
        DfsDp { prune: true }
    }
}

/// What one search found.
#[derive(Clone, Debug)]
pub(crate) struct SearchResult {
    /// `Solved`, `NotMonotone`, `Timeout` or `Exhausted` (node budget).
    pub status: Status,
    /// Move indices in the order they are made, when solved.
    pub order: Vec<usize>,
    /// Every accessible state found, in discovery order, with the index (in this
    /// list) of the state it was reached from and the move that reached it. The
    /// first entry is the root, its own parent.
    pub tree: Vec<(MoveSet, u32, u32)>,
    /// States proved dead by the precedence analysis.
    pub pruned: u64,
}

struct Frame {
    state: MoveSet,
    index: u32,
    occupied: crate::bitset::PosSet,
    candidates: Vec<usize>,
    next: usize,
}

/// How often (in search steps) the deadline is read: often enough to stop
/// within a millisecond, rarely enough that reading the clock costs nothing.
const CLOCK_STRIDE: u64 = 16;

/// Depth-first search from the state `start` (moves already made) to the state
/// where every move of the schedule is made. `prune` enables [`precedence`].
pub(crate) fn search(
    graph: &RegionGraph,
    sched: &Schedule,
    start: MoveSet,
    dict: &mut PathDictionary,
    limits: &Limits,
    prune: bool,
) -> SearchResult {
    let all = sched.all();
    let mut seen: FxHashSet<MoveSet> = Default::default();
    seen.insert(start.clone());
    let mut res = SearchResult {
        status: Status::NotMonotone,
        order: Vec::new(),
        tree: vec![(start.clone(), 0, u32::MAX)],
        pruned: 0,
    };
    if start == all {
        res.status = Status::Solved;
        return res;
    }
    let mut pruned = 0u64;
    // The moves to try from a state; `None` when the limits stopped its
    // analysis (nothing is proved of the state then).
    let mut candidates = |state: &MoveSet, dict: &mut PathDictionary| -> Option<Vec<usize>> {
        if !prune {
            return Some(
                (0..sched.moves.len())
                    .filter(|&k| sched.ready(state, k))
                    .collect(),
            );
        }
        match precedence::analyse(graph, sched, state, dict, limits) {
            precedence::Analysis::Order(order) => Some(order),
            precedence::Analysis::Dead => {
                pruned += 1;
                Some(Vec::new())
            }
            precedence::Analysis::Stopped => None,
        }
    };
    let Some(first) = candidates(&start, dict) else {
        res.status = Status::Timeout;
        return res;
    };
    let mut stack = vec![Frame {
        occupied: sched.occupied(&start),
        state: start,
        index: 0,
        candidates: first,
        next: 0,
    }];
    let mut steps: u64 = 0;
    while let Some(top) = stack.last_mut() {
        steps += 1;
        if steps.is_multiple_of(CLOCK_STRIDE) && limits.expired() {
            res.status = Status::Timeout;
            break;
        }
        if limits.over_budget(seen.len()) {
            res.status = Status::Exhausted;
            break;
        }
        if top.next >= top.candidates.len() {
            stack.pop();
            continue;
        }
        let k = top.candidates[top.next];
        top.next += 1;
        let new = top.state.with(k);
        if seen.contains(&new) {
            continue;
        }
        let m = sched.moves[k];
        let forbidden = top.occupied.without(m.from);
        if forbidden.contains(m.to) || !dict.reachable(graph, m.from, m.to, &forbidden) {
            continue;
        }
        seen.insert(new.clone());
        let index = res.tree.len() as u32;
        res.tree.push((new.clone(), top.index, k as u32));
        let occupied = forbidden.with(m.to);
        if new == all {
            res.order = stack
                .iter()
                .skip(1)
                .map(|f| res.tree[f.index as usize].2 as usize)
                .collect();
            res.order.push(k);
            res.status = Status::Solved;
            break;
        }
        let Some(next) = candidates(&new, dict) else {
            res.status = Status::Timeout;
            break;
        };
        stack.push(Frame {
            state: new,
            index,
            occupied,
            candidates: next,
            next: 0,
        });
    }
    res.pruned = pruned;
    res
}

/// Runs DFS_DP on the monotone problem `prob` (from its current arrangement
/// straight to the goals).
pub(crate) fn solve_problem(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
    dict: &mut PathDictionary,
    limits: &Limits,
    cfg: &DfsDp,
) -> (Schedule, SearchResult) {
    let sched = prob.schedule();
    let res = search(graph, &sched, MoveSet::new(), dict, limits, cfg.prune);
    (sched, res)
}

/// What one DFS_DP search on `graph` concluded, with its counts: nodes,
/// pruned nodes, graph searches and dictionary hits.
fn verdict(
    graph: &RegionGraph,
    prob: &MonotoneProblem,
    limits: &Limits,
    cfg: &DfsDp,
) -> (Verdict, [u64; 4]) {
    let mut dict = PathDictionary::recording();
    let (sched, res) = solve_problem(graph, prob, &mut dict, limits, cfg);
    let counts = [res.tree.len() as u64, res.pruned, dict.searches, dict.hits];
    let verdict = match res.status {
        Status::Solved => Verdict::Solved(
            res.order
                .iter()
                .map(|&k| (sched.moves[k].object, sched.moves[k].to))
                .collect(),
        ),
        Status::NotMonotone => Verdict::NotMonotone(Some(dict.failures())),
        other => Verdict::Stopped(other),
    };
    (verdict, counts)
}

/// Whether DFS_DP proves, within `limits` and at most `nodes` search nodes,
/// that `ctx`'s instance has no monotone plan (on the outer decomposition, as
/// `not_monotone` is proved): then every plan moves some object twice.
/// `Some(false)` when a monotone plan exists or `nodes` were spent without a
/// proof; `None` when `limits` (their deadline, or a node budget smaller
/// than `nodes`) stopped it first.
pub(crate) fn proves_not_monotone(ctx: &Context, limits: &Limits, nodes: u64) -> Option<bool> {
    let (cfg, prob) = (DfsDp::default(), MonotoneProblem::new(ctx.instance));
    let mut search = |graph: &RegionGraph, limits: &Limits| verdict(graph, &prob, limits, &cfg).0;
    let own_cap = limits.max_nodes.is_none_or(|m| m >= nodes);
    match decide(ctx, &limits.capped(nodes), &mut search) {
        super::proof::Decision::NotMonotone { .. } => Some(true),
        super::proof::Decision::Stopped(Status::Exhausted) if own_cap => Some(false),
        super::proof::Decision::Stopped(_) => None,
        _ => Some(false),
    }
}

impl Planner for DfsDp {
    planner_settings!(name: "dfs-dp", specs: Specs::COMPLETE_MONOTONE);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let prob = MonotoneProblem::new(ctx.instance);
        let mut total = [0u64; 4];
        let mut search = |graph: &RegionGraph, limits: &Limits| {
            let (verdict, counts) = verdict(graph, &prob, limits, self);
            for (t, c) in total.iter_mut().zip(counts) {
                *t += c;
            }
            verdict
        };
        let decision = decide(ctx, limits, &mut search);
        let [nodes, pruned, searches, hits] = total;
        decision
            .outcome(ctx, prob.from.clone())
            .nodes(nodes)
            .stat("pruned", pruned)
            .stat("graph_searches", searches)
            .stat("dictionary_hits", hits)
    }
}
