//! The informed non-monotone search, the paper's Alg. 3 (`informed`).
//!
//! DFS_DP runs from the start arrangement first (lines 2-4); then the search
//! repeatedly selects an arrangement of the tree (Sec. VI-A: the unexpanded
//! super-node root with the fewest perturbations, then the most objects at their
//! goals; a random node when every root is expanded), selects objects (Sec. VI-B:
//! by `D_I + D_O`) and buffers (Sec. VI-C), and calls EDFS_DP from that
//! arrangement with each perturbation, adding every arrangement it reaches to
//! the tree (lines 6-13).
//!
//! Beyond the paper, expanding a node takes two passes over its perturbations:
//! first every candidate buffer of every object with the pruned EDFS_DP alone,
//! which finds a plan with one more perturbation from this node whenever the
//! candidates hold one; then, when none does, the `buffers_per_object` best
//! buffers of each object again, letting each failed call add up to `explore`
//! reached arrangements to the tree (new super-node roots for later
//! expansions). At the start arrangement a bounded exhaustive search for plans
//! with at most `exact_extra` extra actions runs between the two passes.

use super::Problem;
use super::buffers::BufferSettings;
use super::edfs_dp::{Exploration, Perturbation, edfs_dp, root_alive};
use super::exhaustive::{self, Deepening};
use super::tree::Tree;
use crate::geometry::clearance::discs_overlap;
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use crate::search::MinQueue;
use rand::SeedableRng;
use rand::seq::IndexedRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Settings of the informed search.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Informed {
    /// Buffers per object whose failed calls grow the tree (second pass).
    pub buffers_per_object: usize,
    /// Most arrangements one failed call adds to the tree.
    pub explore: u64,
    /// Extra actions the bounded exhaustive search at the start may use (0: off).
    pub exact_extra: u32,
    /// Nodes that bounded search may expand.
    pub exact_nodes: u64,
    /// The candidate buffers (the paper's sampled ones by default).
    pub buffers: BufferSettings,
}

impl Default for Informed {
    fn default() -> Self {
        Informed {
            buffers_per_object: 3,
            explore: 50,
            exact_extra: 2,
            exact_nodes: 20_000,
            buffers: BufferSettings::PAPER,
        }
    }
}

/// The objects of `at` not at their goals, most constraining and constrained
/// first (paper Sec. VI-B): ranked by `D_I + D_O` in the approximate dependency
/// graph where `j` depends on `i` when the discs at `i`'s current position and
/// at `j`'s goal overlap (centres closer than `2r + 2r`: the paper's
/// `V(A_C[o_i]) ∩ V(A_F[o_j]) ≠ ∅` for discs of radius `2r`, which is how the
/// region decomposition's `D(p)` sees a position; `2 (r_i + r_j)` for discs
/// of two sizes).
pub(crate) fn rank_objects(prob: &Problem, at: &[PositionId]) -> Vec<usize> {
    let space = prob.bg.graph.space();
    let pending = prob.pending(at);
    let edge = |j: usize, i: usize| {
        let (here, there) = (space.centres[at[i]], space.centres[prob.goals[j]]);
        discs_overlap(here, 2.0 * space.radii[i], there, 2.0 * space.radii[j])
    };
    let mut scored: Vec<(usize, usize)> = pending
        .iter()
        .map(|&i| {
            let d_in = pending.iter().filter(|&&j| j != i && edge(j, i)).count();
            let d_out = pending.iter().filter(|&&j| j != i && edge(i, j)).count();
            (d_in + d_out, i)
        })
        .collect();
    scored.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    scored.into_iter().map(|(_, i)| i).collect()
}

/// The paper's expansion-node rule: the unexpanded super-node root with the
/// fewest perturbations, then the most objects at goal, then the oldest. Roots
/// wait in a priority queue, fed with the nodes added since the last call.
struct Frontier {
    /// Roots by perturbations, then most objects at goal (`u32::MAX -
    /// at_goal`), then id.
    roots: MinQueue<(u32, u32), u32>,
    seen: usize,
}

impl Default for Frontier {
    fn default() -> Self {
        Frontier {
            roots: MinQueue::new(),
            seen: 0,
        }
    }
}

impl Frontier {
    fn select(&mut self, tree: &Tree) -> Option<u32> {
        for (i, n) in tree.nodes.iter().enumerate().skip(self.seen) {
            if n.root && !n.expanded {
                self.roots
                    .push((n.perturbations, u32::MAX - n.at_goal), i as u32);
            }
        }
        self.seen = tree.len();
        while let Some((_, id)) = self.roots.pop() {
            if !tree.nodes[id as usize].expanded {
                return Some(id);
            }
        }
        None
    }
}

/// One run of the informed search.
struct Search<'p, 'a> {
    cfg: &'p Informed,
    prob: Problem<'a>,
    limits: &'p Limits,
    tree: Tree,
    frontier: Frontier,
    rng: ChaCha8Rng,
    calls: u64,
    expansions: u64,
    random_picks: u64,
}

/// Where a step of the search leaves it.
enum Step {
    /// Keep searching.
    Continue,
    /// Moves from the start arrangement that reach the goals.
    Found(Vec<(usize, PositionId)>),
    /// Stopped: the outcome without plan.
    Stop(Box<Outcome>),
}

impl Search<'_, '_> {
    /// Lines 2-4: DFS_DP from the start; what it reaches becomes the tree.
    fn start(&mut self) -> Step {
        let start = self.prob.start();
        let (sched, res) = edfs_dp(
            &mut self.prob,
            &start,
            &[],
            Exploration::Explore {
                states: self.cfg.explore,
            },
            self.limits,
        );
        self.calls += 1;
        if res.status == Status::Solved {
            return Step::Found(self.tree.solved_moves(0, &sched, &res));
        }
        self.tree.graft(0, &sched, &res);
        Step::Continue
    }

    /// Lines 6-7: the node to expand next; `None` when the search must stop
    /// (a limit is reached, or every node is expanded).
    fn select(&mut self) -> Option<u32> {
        if self.prob.stopped(self.limits, &self.tree).is_some() {
            return None;
        }
        if let Some(id) = self.frontier.select(&self.tree) {
            return Some(id);
        }
        let open: Vec<u32> = (0..self.tree.len() as u32)
            .filter(|&i| !self.tree.nodes[i as usize].expanded && !self.tree.is_goal(i))
            .collect();
        let id = *open.choose(&mut self.rng)?;
        self.random_picks += 1;
        Some(id)
    }

    /// Why the search stopped without a plan.
    fn stop(&self) -> Outcome {
        self.prob
            .stopped(self.limits, &self.tree)
            .unwrap_or_else(|| Outcome::unsolved(Status::Exhausted))
    }

    /// Lines 8-13 from `node`: both passes, and the bounded exhaustive search
    /// at the start arrangement between them.
    fn expand(&mut self, node: u32) -> Step {
        self.tree.nodes[node as usize].expanded = true;
        self.expansions += 1;
        let at = self.tree.arrangement(node);
        let objects = rank_objects(&self.prob, &at);
        let ranked: Vec<Vec<usize>> = objects
            .iter()
            .take_while(|_| !self.limits.expired())
            .map(|&o| {
                self.prob
                    .bg
                    .rank(&at, &self.prob.goals, o, &mut self.prob.dict)
            })
            .collect();
        // First pass: every candidate, no tree growth.
        for (&o, buffers) in objects.iter().zip(&ranked) {
            // The precedence analysis of the root leaves `o` out whatever its
            // buffer: when it proves the root dead, no buffer of `o` helps.
            let limits = self.limits;
            if buffers.first().is_some_and(|&b| {
                !root_alive(&mut self.prob, &at, &[Perturbation::new(o, b)], limits)
            }) {
                continue;
            }
            for &b in buffers {
                if self.limits.expired() {
                    break;
                }
                if let Some(moves) = self.call(node, &at, o, b, Exploration::Decide) {
                    return Step::Found(moves);
                }
            }
        }
        if node == 0 && self.cfg.exact_extra > 0 {
            let bounded = self.limits.capped(self.cfg.exact_nodes);
            if let (Deepening::Found { moves, .. }, _) =
                exhaustive::deepen(&mut self.prob, 0, self.cfg.exact_extra, &bounded)
            {
                return Step::Found(moves);
            }
        }
        // Second pass: the best buffers again, growing the tree.
        let explore = Exploration::Explore {
            states: self.cfg.explore,
        };
        for (&o, buffers) in objects.iter().zip(&ranked) {
            for &b in buffers.iter().take(self.cfg.buffers_per_object) {
                if self.limits.expired() {
                    break;
                }
                if let Some(moves) = self.call(node, &at, o, b, explore) {
                    return Step::Found(moves);
                }
            }
        }
        Step::Continue
    }

    /// One EDFS_DP call from `node` with `P(o, b)`: the moves to the goals when
    /// it solves, otherwise `None` with what it reached grafted onto the tree
    /// (nothing for [`Exploration::Decide`]).
    fn call(
        &mut self,
        node: u32,
        at: &[PositionId],
        o: usize,
        b: PositionId,
        exploration: Exploration,
    ) -> Option<Vec<(usize, PositionId)>> {
        let perturbation = [Perturbation::new(o, b)];
        let (sched, res) = edfs_dp(&mut self.prob, at, &perturbation, exploration, self.limits);
        self.calls += 1;
        if res.status == Status::Solved {
            return Some(self.tree.solved_moves(node, &sched, &res));
        }
        if exploration != Exploration::Decide {
            self.tree.graft(node, &sched, &res);
        }
        None
    }

    /// The outcome with the search's figures.
    fn finish(&self, out: Outcome) -> Outcome {
        let best = self.tree.nodes.iter().map(|n| n.at_goal).max().unwrap_or(0);
        self.prob
            .report(out, &self.tree, self.calls)
            .stat("expansions", self.expansions)
            .stat("random_expansions", self.random_picks)
            .stat("best_at_goal", best)
    }
}

impl Planner for Informed {
    planner_settings!(name: "informed", specs: Specs::NON_MONOTONE, buffers);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let Some(bg) = ctx.buffered(self.buffers, limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let prob = Problem::new(ctx, &bg);
        let tree = Tree::new(&prob.start(), &prob.goals);
        let mut search = Search {
            cfg: self,
            prob,
            limits,
            tree,
            frontier: Frontier::default(),
            rng: ChaCha8Rng::seed_from_u64(ctx.seed),
            calls: 0,
            expansions: 0,
            random_picks: 0,
        };
        let mut step = search.start();
        loop {
            match step {
                Step::Found(moves) => {
                    let out = search.prob.finish(&moves);
                    return search.finish(out);
                }
                Step::Stop(out) => return search.finish(*out),
                Step::Continue => {}
            }
            step = match search.select() {
                Some(node) => search.expand(node),
                None => Step::Stop(Box::new(search.stop())),
            };
        }
    }
}
