//! The informed non-monotone search (paper Alg. 3) and its uninformed variant
//! Super-Node-RRT(EDFS_DP) (Sec. VII-B).
//!
//! Both run DFS_DP from the start arrangement first, then repeatedly pick an
//! arrangement of the tree, a perturbation `P(o, b)` and call EDFS_DP from that
//! arrangement, adding every arrangement it reaches to the tree:
//!
//! - `informed` expands super-node roots with the fewest perturbations first,
//!   then those with more objects at their goals; from each it tries objects in
//!   order of `D_I + D_O` and, per object, the best-ranked buffers; when every
//!   root is expanded it expands a random node of the tree;
//! - `supernode-rrt` picks a random root, a random object not at its goal and a
//!   random free buffer each time.

use super::{Problem, Tree, solved_moves};
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, Planner, Specs};
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// Settings of the informed search.
#[derive(Clone, Copy, Debug)]
pub struct Informed {
    /// Buffers tried per object when expanding a node.
    pub buffers_per_object: usize,
}

impl Default for Informed {
    fn default() -> Self {
        Informed {
            buffers_per_object: 3,
        }
    }
}

/// Settings of Super-Node-RRT(EDFS_DP).
#[derive(Clone, Copy, Debug)]
pub struct SupernodeRrt {
    /// Perturbations tried before giving up with `exhausted`.
    pub max_perturbations: u64,
}

impl Default for SupernodeRrt {
    fn default() -> Self {
        SupernodeRrt {
            max_perturbations: 200_000,
        }
    }
}

/// The paper's expansion-node rule: the unexpanded super-node root with the
/// fewest perturbations, then the most objects at goal, then the oldest.
fn select_expansion_node(tree: &Tree) -> Option<u32> {
    tree.nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.root && !n.expanded)
        .min_by_key(|(i, n)| (n.perturbations, std::cmp::Reverse(n.at_goal), *i))
        .map(|(i, _)| i as u32)
}

fn random_unexpanded(tree: &Tree, rng: &mut ChaCha8Rng) -> Option<u32> {
    let open: Vec<u32> = (0..tree.len() as u32)
        .filter(|&i| !tree.nodes[i as usize].expanded && !tree.is_goal(i))
        .collect();
    open.choose(rng).copied()
}

fn specs() -> Specs {
    Specs {
        monotone: false,
        complete: false,
        uses_buffers: true,
        optimal: false,
    }
}

impl Planner for Informed {
    fn name(&self) -> &'static str {
        "informed"
    }

    fn specs(&self) -> Specs {
        specs()
    }

    fn config(&self) -> Value {
        json!({ "buffers_per_object": self.buffers_per_object })
    }

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(bg) = ctx.buffered(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let mut prob = Problem::new(ctx, bg);
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.seed);
        let start: Vec<usize> = (0..prob.n).collect();
        let mut tree = Tree::new(&start, &prob.goals);
        let mut calls = 0u64;
        let mut expansions = 0u64;
        let mut random_picks = 0u64;
        let result = |prob: &Problem, out: Outcome, tree: &Tree, calls, exp, rnd| {
            prob.stats(out)
                .stat("nodes", tree.len())
                .stat("local_planner_calls", calls)
                .stat("expansions", exp)
                .stat("random_expansions", rnd)
        };
        // Lines 2-4: DFS_DP from the start.
        let (sched, res) = prob.edfs(&start, &[], limits);
        calls += 1;
        if res.status == Status::Solved {
            let moves = solved_moves(&tree, 0, &sched, &res);
            let out = prob.finish(&moves);
            return result(&prob, out, &tree, calls, expansions, random_picks);
        }
        tree.graft(0, &sched, &res);
        loop {
            if limits.expired() {
                let out = Outcome::unsolved(Status::Timeout);
                return result(&prob, out, &tree, calls, expansions, random_picks);
            }
            // Lines 6-7.
            let node = match select_expansion_node(&tree) {
                Some(id) => id,
                None => match random_unexpanded(&tree, &mut rng) {
                    Some(id) => {
                        random_picks += 1;
                        id
                    }
                    None => {
                        let out = Outcome::unsolved(Status::Exhausted);
                        return result(&prob, out, &tree, calls, expansions, random_picks);
                    }
                },
            };
            tree.nodes[node as usize].expanded = true;
            expansions += 1;
            let at = tree.arrangement(node);
            // Lines 8-13.
            for o in prob.rank_objects(&at) {
                let buffers = bg.rank(&at, &prob.goals, o, &mut prob.dict, self.buffers_per_object);
                for b in buffers {
                    if limits.expired() {
                        break;
                    }
                    let (sched, res) = prob.edfs(&at, &[(o, vec![b])], limits);
                    calls += 1;
                    if res.status == Status::Solved {
                        let moves = solved_moves(&tree, node, &sched, &res);
                        let out = prob.finish(&moves);
                        return result(&prob, out, &tree, calls, expansions, random_picks);
                    }
                    tree.graft(node, &sched, &res);
                }
            }
        }
    }
}

impl Planner for SupernodeRrt {
    fn name(&self) -> &'static str {
        "supernode-rrt"
    }

    fn specs(&self) -> Specs {
        specs()
    }

    fn config(&self) -> Value {
        json!({ "max_perturbations": self.max_perturbations })
    }

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(bg) = ctx.buffered(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let mut prob = Problem::new(ctx, bg);
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.seed);
        let start: Vec<usize> = (0..prob.n).collect();
        let mut tree = Tree::new(&start, &prob.goals);
        let (sched, res) = prob.edfs(&start, &[], limits);
        let mut calls = 1u64;
        let done = |prob: &Problem, out: Outcome, tree: &Tree, calls: u64| {
            prob.stats(out)
                .stat("nodes", tree.len())
                .stat("local_planner_calls", calls)
        };
        if res.status == Status::Solved {
            let out = prob.finish(&solved_moves(&tree, 0, &sched, &res));
            return done(&prob, out, &tree, calls);
        }
        tree.graft(0, &sched, &res);
        let mut roots: Vec<u32> = vec![0];
        let mut known = tree.len();
        for _ in 0..self.max_perturbations {
            if limits.expired() {
                return done(&prob, Outcome::unsolved(Status::Timeout), &tree, calls);
            }
            let node = roots[rng.random_range(0..roots.len())];
            let at = tree.arrangement(node);
            let pending = prob.pending(&at);
            let Some(&o) = pending.choose(&mut rng) else {
                continue;
            };
            let candidates = bg.all_candidates(&at, &prob.goals, o);
            let Some(&b) = candidates.choose(&mut rng) else {
                continue;
            };
            let (sched, res) = prob.edfs(&at, &[(o, vec![b])], limits);
            calls += 1;
            if res.status == Status::Solved {
                let out = prob.finish(&solved_moves(&tree, node, &sched, &res));
                return done(&prob, out, &tree, calls);
            }
            tree.graft(node, &sched, &res);
            roots.extend(
                (known..tree.len())
                    .filter(|&i| tree.nodes[i].root)
                    .map(|i| i as u32),
            );
            known = tree.len();
        }
        done(&prob, Outcome::unsolved(Status::Exhausted), &tree, calls)
    }
}
