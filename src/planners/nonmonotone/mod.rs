//! Non-monotone planners (paper Sec. VI and VII-B): objects may visit buffers.
//!
//! The paper's planners grow a tree of arrangements (module `tree`) from the
//! start arrangement, each edge one move of one object, with EDFS_DP (module
//! `edfs_dp`) as local planner, and stop when the goal arrangement is reached:
//!
//! - [`informed`]: the paper's Alg. 3 (`informed`);
//! - [`supernode_rrt`]: Super-Node-RRT(EDFS_DP), random super-node roots and
//!   random perturbations;
//! - [`rrt`]: `rrt-dfs-dp`, `rrt-mrs`, `rrt-fmrs`: random node, random
//!   perturbation, then a monotone local planner towards the goals.
//!
//! Two search otherwise:
//!
//! - [`optimal`]: the exhaustive search for the fewest actions, by iterative
//!   deepening over the extra actions (no tree, no local planner);
//! - [`lazy`], the default planner: plans built step by step on the region
//!   graph, each object's way cleared by parking the objects on it at spots
//!   chosen from the free space when needed, then improved (beyond the paper).
//!
//! Their candidate buffers come from the module `buffers`; `lazy` adds its
//! own spots as it goes.

pub(crate) mod buffers;
pub(crate) mod edfs_dp;
pub mod exhaustive;
pub mod informed;
pub(crate) mod lattice;
pub mod lazy;
pub mod optimal;
pub mod rrt;
pub mod supernode_rrt;
pub(crate) mod tree;

use crate::instance::{PositionId, goal_id, goal_ids};
use crate::plan::Status;
use crate::planners::dictionary::PathDictionary;
use crate::planners::{Context, Limits, Outcome, realize_moves};
use buffers::{BufferSettings, BufferedGraph};
use tree::Tree;

/// Most arrangements a failed local planner call adds to the tree in the random
/// baselines: enough to give later perturbations varied roots, few enough that
/// one call stays cheap next to the thousands a search makes.
pub(crate) const BASELINE_EXPLORE: u64 = 2000;

/// Perturbations the random baselines try before answering `exhausted`: far more
/// than any run within the paper's time limits makes.
pub(crate) const BASELINE_PERTURBATIONS: u64 = 200_000;

/// What every non-monotone planner works with.
pub(crate) struct Problem<'a> {
    /// Region graph over starts, goals and buffers.
    pub bg: &'a BufferedGraph,
    /// Goal position id of every object.
    pub goals: Vec<PositionId>,
    /// Number of objects.
    pub n: usize,
    /// The path dictionary shared by every local planner call.
    pub dict: PathDictionary,
    /// Where the search reports how far it got.
    pub progress: std::sync::Arc<crate::planners::Progress>,
}

impl<'a> Problem<'a> {
    /// The problem of the context's instance over the buffered graph.
    pub fn new(ctx: &Context, bg: &'a BufferedGraph) -> Self {
        let n = ctx.instance.n();
        Problem {
            bg,
            goals: goal_ids(n).collect(),
            n,
            dict: PathDictionary::default(),
            progress: ctx.progress.clone(),
        }
    }

    /// The start arrangement (see [`start_arrangement`]).
    pub fn start(&self) -> Vec<PositionId> {
        start_arrangement(self.bg.graph.space())
    }

    /// Objects not at their goals in `at`. (An object whose start is its goal
    /// is at its goal from the start; non-monotone planners may still move it
    /// aside and back when it stands in the way.)
    pub fn pending(&self, at: &[PositionId]) -> Vec<usize> {
        (0..self.n).filter(|&o| at[o] != self.goals[o]).collect()
    }

    /// Objects at their goals in `at`.
    pub fn at_goal(&self, at: &[PositionId]) -> Vec<usize> {
        (0..self.n).filter(|&o| at[o] == self.goals[o]).collect()
    }

    /// Whether `o` can move from where it stands in `at` to `to` now.
    pub fn can_move(&mut self, at: &[PositionId], o: usize, to: PositionId) -> bool {
        self.dict.can_move(&self.bg.graph, at, o, to)
    }

    /// A random perturbation at `at`, as the random baselines choose it: an
    /// object not at its goal, and a free candidate position for it.
    pub fn random_perturbation(
        &self,
        at: &[PositionId],
        rng: &mut impl rand::Rng,
    ) -> Option<(usize, PositionId)> {
        use rand::seq::IndexedRandom;
        let &o = self.pending(at).choose(rng)?;
        let &b = self.bg.all_candidates(at, &self.goals, o).choose(rng)?;
        Some((o, b))
    }

    /// Turns decided moves from the start arrangement into an outcome with exact
    /// paths.
    pub fn finish(&self, moves: &[(usize, PositionId)]) -> Outcome {
        Outcome::realized(realize_moves(&self.bg.graph, self.start(), moves))
    }

    /// The outcome a tree search stops with when a limit is reached: `timeout`
    /// past the deadline, `exhausted` past the node budget (the tree's size).
    /// Reports the tree's size as progress.
    pub fn stopped(&self, limits: &Limits, tree: &Tree) -> Option<Outcome> {
        self.progress.set_nodes(tree.len() as u64);
        if limits.expired() {
            Some(Outcome::unsolved(Status::Timeout))
        } else if limits.over_budget(tree.len()) {
            Some(Outcome::unsolved(Status::Exhausted).reason("node budget"))
        } else {
            None
        }
    }

    /// Adds the figures every tree search reports to an outcome.
    pub fn report(&self, out: Outcome, tree: &Tree, calls: u64) -> Outcome {
        out.on_graph(self.bg)
            .stat("graph_searches", self.dict.searches)
            .stat("dictionary_hits", self.dict.hits)
            .nodes(tree.len() as u64)
            .stat("local_planner_calls", calls)
    }
}

/// A random tree search over the candidate positions of `buffers` (the
/// baselines of Sec. VII-B): `search` gets the problem, the seeded random
/// numbers of `ctx` and a tree rooted at the start arrangement, and makes the
/// outcome; `timeout` when the limits stop the candidates' graph first.
pub(crate) fn random_tree_search(
    ctx: &Context,
    buffers: BufferSettings,
    limits: &Limits,
    search: impl FnOnce(&mut Problem, &mut rand_chacha::ChaCha8Rng, Tree) -> Outcome,
) -> Outcome {
    use rand::SeedableRng;
    let Some(bg) = ctx.buffered(buffers, limits) else {
        return Outcome::unsolved(Status::Timeout);
    };
    let mut prob = Problem::new(ctx, &bg);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(ctx.seed);
    let tree = Tree::new(&prob.start(), &prob.goals);
    search(&mut prob, &mut rng, tree)
}

/// The start arrangement: each object on its start, except that an object
/// whose start is its goal stands on its goal position (the same place), so
/// that it counts as at its goal.
pub(crate) fn start_arrangement(space: &crate::regions::Space) -> Vec<PositionId> {
    let n = space.n;
    (0..n)
        .map(|i| if space.stays(i) { goal_id(n, i) } else { i })
        .collect()
}
