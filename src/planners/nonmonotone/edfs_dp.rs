//! EDFS_DP (paper Sec. V): DFS_DP over the moves of a monotone problem in which
//! perturbations `P(o, b)` split object `o`'s move through buffer `b`: first
//! `current -> b`, then `b -> goal`, in that order. The paper gives one
//! perturbation; the same search takes any number, each with any number of
//! buffers visited in order.

use super::Problem;
use crate::bitset::ObjSet;
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::Limits;
use crate::planners::monotone::dfs_dp::schedule::{MoveSet, Schedule};
use crate::planners::monotone::dfs_dp::{self, SearchResult, precedence};

/// A perturbation: `object` visits `buffers` in order on its way to its goal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Perturbation {
    /// The object moved to buffers.
    pub object: usize,
    /// The buffers it visits, in order.
    pub buffers: Vec<PositionId>,
}

impl Perturbation {
    /// The paper's `P(o, b)`: one buffer.
    pub fn new(object: usize, buffer: PositionId) -> Self {
        Perturbation {
            object,
            buffers: vec![buffer],
        }
    }
}

/// What a call does besides deciding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exploration {
    /// The pruned search alone: it decides quickly, but a failed call reaches
    /// no arrangement worth keeping.
    Decide,
    /// After a failed pruned search, the paper's unpruned DFS_DP stopped after
    /// `states` states, so that the result carries the arrangements it reached
    /// (the partial tree Alg. 3 grows from).
    Explore {
        /// Most states the unpruned search adds.
        states: u64,
    },
}

/// The schedule from `at` where each perturbation's object visits its buffers.
pub fn schedule(prob: &Problem, at: &[PositionId], perturbations: &[Perturbation]) -> Schedule {
    Schedule::with_stops(at, &prob.goals, &ObjSet::new(), |o| {
        perturbations
            .iter()
            .find(|p| p.object == o)
            .map_or(&[][..], |p| &p.buffers[..])
    })
}

/// EDFS_DP from `at` with `perturbations` (none: DFS_DP itself).
pub fn edfs_dp(
    prob: &mut Problem,
    at: &[PositionId],
    perturbations: &[Perturbation],
    exploration: Exploration,
    limits: &Limits,
) -> (Schedule, SearchResult) {
    let sched = schedule(prob, at, perturbations);
    let graph = &prob.bg.graph;
    let root = MoveSet::new();
    let res = dfs_dp::search(graph, &sched, root.clone(), &mut prob.dict, limits, true);
    let states = match exploration {
        Exploration::Explore { states } if res.status == Status::NotMonotone && states > 0 => {
            states
        }
        _ => return (sched, res),
    };
    let partial = dfs_dp::search(
        graph,
        &sched,
        root,
        &mut prob.dict,
        &limits.capped(states),
        false,
    );
    let res = SearchResult {
        tree: partial.tree,
        ..res
    };
    (sched, res)
}

/// Whether the precedence analysis leaves the root of EDFS_DP from `at` with
/// `perturbations` alive. The analysis leaves out every object with several
/// moves, so the answer is the same whatever the perturbed objects' buffers.
/// Alive, too, when `limits` stop the analysis (nothing is proved).
pub fn root_alive(
    prob: &mut Problem,
    at: &[PositionId],
    perturbations: &[Perturbation],
    limits: &Limits,
) -> bool {
    let sched = schedule(prob, at, perturbations);
    let graph = &prob.bg.graph;
    precedence::analyse(graph, &sched, &MoveSet::new(), &mut prob.dict, limits)
        != precedence::Analysis::Dead
}
