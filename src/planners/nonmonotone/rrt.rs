//! RRT-like baselines (paper Sec. VII-B): RRT(mRS), RRT(fmRS), RRT(DFS_DP).
//!
//! The tree of arrangements grows from the start: each step picks a random node,
//! a random object not at its goal and a random free buffer; if the object can
//! move there, the perturbed arrangement joins the tree and the monotone local
//! planner tries to finish from it. DFS_DP adds every arrangement it reaches to
//! the tree; mRS and fmRS only answer whether they finish. Duplicate arrangements
//! are merged (the tree holds each arrangement once).

use super::buffers::BufferSettings;
use super::edfs_dp::{Exploration, edfs_dp};
use super::tree::Tree;
use super::{BASELINE_EXPLORE, BASELINE_PERTURBATIONS, Problem, random_tree_search};
use crate::bitset::ObjSet;
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::monotone::{MonotoneProblem, fmrs, mrs};
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use rand::Rng;
use serde::Serialize;

/// The monotone local planner of an RRT baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Local {
    /// DFS_DP (Alg. 2, with pruning).
    DfsDp,
    /// mRS.
    Mrs,
    /// fmRS.
    Fmrs,
}

/// An RRT baseline with its local planner.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Rrt {
    /// The local planner.
    pub local: Local,
    /// Perturbations tried before giving up with `exhausted`.
    pub max_perturbations: u64,
    /// Most arrangements one failed DFS_DP call adds to the tree.
    pub explore: u64,
    /// The candidate buffers (the paper's sampled ones by default).
    pub buffers: BufferSettings,
}

impl Rrt {
    /// The baseline with `local` and the default budget.
    pub(crate) fn new(local: Local) -> Self {
        Rrt {
            local,
            max_perturbations: BASELINE_PERTURBATIONS,
            explore: BASELINE_EXPLORE,
            buffers: BufferSettings::PAPER,
        }
    }
}

/// Runs the local planner from tree node `node`; the moves from the start when
/// it reaches the goals. DFS_DP grafts what it reached onto the tree.
fn local_plan(
    rrt: &Rrt,
    prob: &mut Problem,
    tree: &mut Tree,
    node: u32,
    limits: &Limits,
) -> Option<Vec<(usize, PositionId)>> {
    let at = tree.arrangement(node);
    match rrt.local {
        Local::DfsDp => {
            let explore = Exploration::Explore {
                states: rrt.explore,
            };
            let (sched, res) = edfs_dp(prob, &at, &[], explore, limits);
            if res.status == Status::Solved {
                return Some(tree.solved_moves(node, &sched, &res));
            }
            tree.graft(node, &sched, &res);
            None
        }
        Local::Mrs | Local::Fmrs => {
            let mp = MonotoneProblem::from_arrangement(&at, &ObjSet::new());
            let order = if rrt.local == Local::Mrs {
                let (status, order, _) = mrs::order(&prob.bg.graph, &mp, &mut prob.dict, limits);
                (status == Status::Solved).then_some(order)?
            } else {
                fmrs::order(&prob.bg.graph, &mp).ok()?
            };
            // fmRS's order rests on one path per object: confirm every move.
            let mut here = at.clone();
            for &o in &order {
                if !prob.can_move(&here, o, mp.to[o]) {
                    return None;
                }
                here[o] = mp.to[o];
            }
            let mut moves = tree.moves_to(node);
            moves.extend(order.iter().map(|&o| (o, mp.to[o])));
            Some(moves)
        }
    }
}

impl Planner for Rrt {
    fn name(&self) -> &'static str {
        match self.local {
            Local::DfsDp => "rrt-dfs-dp",
            Local::Mrs => "rrt-mrs",
            Local::Fmrs => "rrt-fmrs",
        }
    }

    planner_settings!(specs: Specs::NON_MONOTONE, buffers);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        random_tree_search(ctx, self.buffers, limits, |prob, rng, mut tree| {
            let mut calls = 1u64;
            if let Some(moves) = local_plan(self, prob, &mut tree, 0, limits) {
                let out = prob.finish(&moves);
                return prob.report(out, &tree, calls);
            }
            for _ in 0..self.max_perturbations {
                if let Some(out) = prob.stopped(limits, &tree) {
                    return prob.report(out, &tree, calls);
                }
                let node = rng.random_range(0..tree.len()) as u32;
                let at = tree.arrangement(node);
                let Some((o, b)) = prob.random_perturbation(&at, rng) else {
                    continue;
                };
                if !prob.can_move(&at, o, b) {
                    continue;
                }
                let before = tree.len();
                let child = tree.add(node, o, b);
                if tree.len() == before {
                    continue; // already in the tree
                }
                calls += 1;
                if let Some(moves) = local_plan(self, prob, &mut tree, child, limits) {
                    let out = prob.finish(&moves);
                    return prob.report(out, &tree, calls);
                }
            }
            prob.report(Outcome::unsolved(Status::Exhausted), &tree, calls)
        })
    }
}
