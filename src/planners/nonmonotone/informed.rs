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

use super::{Problem, Tree, solved_moves, stopped, tree_stats};
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, Planner, Specs};
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// Settings of the informed search.
///
/// Expanding a node takes two passes over its perturbations (objects by
/// `D_I + D_O`, buffers by rank): first every candidate buffer of every object
/// with the pruned EDFS_DP alone, which finds a plan with one more perturbation
/// from this node whenever the candidates hold one; then, when none does, the
/// `buffers_per_object` best buffers of each object again, letting each failed
/// call add up to `explore` reached arrangements to the tree (new super-node
/// roots for later expansions).
#[derive(Clone, Copy, Debug)]
pub struct Informed {
    /// Buffers per object whose failed calls grow the tree.
    pub buffers_per_object: usize,
    /// Most arrangements one failed call adds to the tree.
    pub explore: u64,
    /// Extra actions the bounded exhaustive search at the start may use (0: off).
    pub exact_extra: u32,
    /// Nodes that bounded search may expand.
    pub exact_nodes: u64,
}

impl Default for Informed {
    fn default() -> Self {
        Informed {
            buffers_per_object: 3,
            explore: 50,
            exact_extra: 2,
            exact_nodes: 20_000,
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
/// fewest perturbations, then the most objects at goal, then the oldest. Roots
/// wait in a priority queue, fed with the nodes added since the last call.
#[derive(Default)]
struct Frontier {
    heap: std::collections::BinaryHeap<std::cmp::Reverse<(u16, u16, u32)>>,
    seen: usize,
}

impl Frontier {
    fn select(&mut self, tree: &Tree) -> Option<u32> {
        for (i, n) in tree.nodes.iter().enumerate().skip(self.seen) {
            if n.root && !n.expanded {
                let key = (n.perturbations, u16::MAX - n.at_goal, i as u32);
                self.heap.push(std::cmp::Reverse(key));
            }
        }
        self.seen = tree.len();
        while let Some(std::cmp::Reverse((_, _, id))) = self.heap.pop() {
            if !tree.nodes[id as usize].expanded {
                return Some(id);
            }
        }
        None
    }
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
        json!({
            "buffers_per_object": self.buffers_per_object,
            "explore": self.explore,
            "exact_extra": self.exact_extra,
            "exact_nodes": self.exact_nodes,
        })
    }

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(bg) = ctx.buffered(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let mut prob = Problem::new(ctx, bg);
        prob.explore = self.explore;
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.seed);
        let start: Vec<usize> = (0..prob.n).collect();
        let mut tree = Tree::new(&start, &prob.goals);
        let mut calls = 0u64;
        let mut expansions = 0u64;
        let mut random_picks = 0u64;
        let result = |prob: &Problem, out: Outcome, tree: &Tree, calls, exp, rnd| {
            tree_stats(prob, out, tree, calls)
                .stat("expansions", exp)
                .stat("random_expansions", rnd)
                .stat(
                    "best_at_goal",
                    tree.nodes.iter().map(|n| n.at_goal).max().unwrap_or(0),
                )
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
        let mut frontier = Frontier::default();
        loop {
            if let Some(out) = stopped(limits, &tree) {
                return result(&prob, out, &tree, calls, expansions, random_picks);
            }
            // Lines 6-7.
            let node = match frontier.select(&tree) {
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
            // Lines 8-13, first pass: every candidate, no tree growth.
            let objects = prob.rank_objects(&at);
            let ranked: Vec<Vec<usize>> = objects
                .iter()
                .take_while(|_| !limits.expired())
                .map(|&o| bg.rank(&at, &prob.goals, o, &mut prob.dict, usize::MAX, true))
                .collect();
            let explore = std::mem::replace(&mut prob.explore, 0);
            for (&o, buffers) in objects.iter().zip(&ranked) {
                // The precedence analysis of the root leaves `o` out whatever its
                // buffer: when it proves the root dead, no buffer of `o` helps.
                if buffers
                    .first()
                    .is_some_and(|&b| !prob.root_alive(&at, o, b))
                {
                    continue;
                }
                for &b in buffers {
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
                }
            }
            // Beyond the paper: at the start arrangement, before any tree growth,
            // a bounded exhaustive search for plans with at most `exact_extra`
            // extra actions (any objects, any candidate positions, in any order).
            if node == 0 && self.exact_extra > 0 {
                let bounded = Limits {
                    max_nodes: Some(
                        limits
                            .max_nodes
                            .map_or(self.exact_nodes, |m| m.min(self.exact_nodes)),
                    ),
                    ..*limits
                };
                if let Some(moves) =
                    super::optimal::fewest_actions(&mut prob, self.exact_extra, &bounded)
                {
                    let out = prob.finish(&moves);
                    return result(&prob, out, &tree, calls, expansions, random_picks);
                }
            }
            prob.explore = explore;
            // Second pass: the best buffers again, growing the tree.
            for (&o, buffers) in objects.iter().zip(&ranked) {
                for &b in buffers.iter().take(self.buffers_per_object) {
                    if limits.expired() {
                        break;
                    }
                    let (sched, res) = prob.edfs(&at, &[(o, vec![b])], limits);
                    calls += 1;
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
        if res.status == Status::Solved {
            let out = prob.finish(&solved_moves(&tree, 0, &sched, &res));
            return tree_stats(&prob, out, &tree, calls);
        }
        tree.graft(0, &sched, &res);
        let mut roots: Vec<u32> = vec![0];
        let mut known = tree.len();
        for _ in 0..self.max_perturbations {
            if let Some(out) = stopped(limits, &tree) {
                return tree_stats(&prob, out, &tree, calls);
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
                return tree_stats(&prob, out, &tree, calls);
            }
            tree.graft(node, &sched, &res);
            roots.extend(
                (known..tree.len())
                    .filter(|&i| tree.nodes[i].root)
                    .map(|i| i as u32),
            );
            known = tree.len();
        }
        tree_stats(&prob, Outcome::unsolved(Status::Exhausted), &tree, calls)
    }
}
