//! Super-Node-RRT(EDFS_DP) (paper Sec. VII-B 4): the informed search's tree and
//! local planner without its heuristics. DFS_DP runs from the start, then each
//! step picks a random super-node root, a random object not at its goal and a
//! random free position, and calls EDFS_DP from the root with that perturbation.

use super::buffers::BufferSettings;
use super::edfs_dp::{Exploration, Perturbation, edfs_dp};
use super::{BASELINE_EXPLORE, BASELINE_PERTURBATIONS, random_tree_search};
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use rand::Rng;
use serde::Serialize;

/// Settings of Super-Node-RRT(EDFS_DP).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SupernodeRrt {
    /// Perturbations tried before giving up with `exhausted`.
    pub max_perturbations: u64,
    /// Most arrangements one failed EDFS_DP call adds to the tree.
    pub explore: u64,
    /// The candidate buffers (the paper's sampled ones by default).
    pub buffers: BufferSettings,
}

impl Default for SupernodeRrt {
    fn default() -> Self {
        SupernodeRrt {
            max_perturbations: BASELINE_PERTURBATIONS,
            explore: BASELINE_EXPLORE,
            buffers: BufferSettings::PAPER,
        }
    }
}

impl Planner for SupernodeRrt {
    planner_settings!(name: "supernode-rrt", specs: Specs::NON_MONOTONE, buffers);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        random_tree_search(ctx, self.buffers, limits, |prob, rng, mut tree| {
            let start = prob.start();
            let explore = Exploration::Explore {
                states: self.explore,
            };
            let (sched, res) = edfs_dp(prob, &start, &[], explore, limits);
            let mut calls = 1u64;
            if res.status == Status::Solved {
                let out = prob.finish(&tree.solved_moves(0, &sched, &res));
                return prob.report(out, &tree, calls);
            }
            tree.graft(0, &sched, &res);
            let mut roots: Vec<u32> = vec![0];
            let mut known = tree.len();
            for _ in 0..self.max_perturbations {
                if let Some(out) = prob.stopped(limits, &tree) {
                    return prob.report(out, &tree, calls);
                }
                let node = roots[rng.random_range(0..roots.len())];
                let at = tree.arrangement(node);
                let Some((o, b)) = prob.random_perturbation(&at, rng) else {
                    continue;
                };
                let perturbation = [Perturbation::new(o, b)];
                let (sched, res) = edfs_dp(prob, &at, &perturbation, explore, limits);
                calls += 1;
                if res.status == Status::Solved {
                    let out = prob.finish(&tree.solved_moves(node, &sched, &res));
                    return prob.report(out, &tree, calls);
                }
                tree.graft(node, &sched, &res);
                roots.extend(
                    (known..tree.len())
                        .filter(|&i| tree.nodes[i].root)
                        .map(|i| i as u32),
                );
                known = tree.len();
            }
            prob.report(Outcome::unsolved(Status::Exhausted), &tree, calls)
        })
    }
}
