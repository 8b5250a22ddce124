//! Non-monotone planners (paper Sec. VI and VII-B): objects may visit buffers.
//!
//! All of them grow a [`Tree`] of arrangements from the start arrangement, each
//! edge one move of one object, and stop when the goal arrangement is reached:
//!
//! - [`informed`]: the paper's Alg. 3 (`informed`), and `supernode-rrt`, which
//!   expands random super-node roots with random perturbations;
//! - [`rrt`]: `rrt-dfs-dp`, `rrt-mrs`, `rrt-fmrs`: random node, random
//!   perturbation, then a monotone local planner towards the goals;
//! - [`optimal`]: the exhaustive search for the fewest actions.

pub mod informed;
pub mod optimal;
pub mod rrt;

use crate::bitset::ObjSet;
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::buffers::BufferedGraph;
use crate::planners::monotone::immobile;
use crate::planners::paths::PathDictionary;
use crate::planners::schedule::{self, Schedule};
use crate::planners::{Context, Limits, Outcome, realize_moves};
use rustc_hash::FxHashMap;

/// No object / no move marker in [`Node`].
const NONE: u16 = u16::MAX;

/// One arrangement in the search tree.
#[derive(Clone, Debug)]
pub struct Node {
    /// Position id of every object.
    pub at: Box<[u16]>,
    /// The node it was reached from (the root is its own parent).
    pub parent: u32,
    /// The object moved to reach it.
    pub object: u16,
    /// Where that object was put.
    pub to: u16,
    /// Moves to a position other than the mover's goal on the way from the root.
    pub perturbations: u16,
    /// Objects at their goals.
    pub at_goal: u16,
    /// Whether it roots a super node: the start arrangement, or one reached by a
    /// perturbation (paper Fig. 3).
    pub root: bool,
    /// Whether a planner has expanded it already.
    pub expanded: bool,
}

/// The search tree of arrangements; each arrangement appears once.
#[derive(Clone, Debug)]
pub struct Tree {
    /// The nodes; node 0 is the start arrangement.
    pub nodes: Vec<Node>,
    index: FxHashMap<Box<[u16]>, u32>,
    goals: Vec<PositionId>,
}

impl Tree {
    /// A tree holding only `initial`.
    pub fn new(initial: &[PositionId], goals: &[PositionId]) -> Self {
        let at: Box<[u16]> = initial.iter().map(|&p| p as u16).collect();
        let at_goal = initial.iter().zip(goals).filter(|(a, g)| a == g).count() as u16;
        let mut index = FxHashMap::default();
        index.insert(at.clone(), 0);
        Tree {
            nodes: vec![Node {
                at,
                parent: 0,
                object: NONE,
                to: NONE,
                perturbations: 0,
                at_goal,
                root: true,
                expanded: false,
            }],
            index,
            goals: goals.to_vec(),
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the tree is empty (never: it holds the start).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The arrangement of node `id`.
    pub fn arrangement(&self, id: u32) -> Vec<PositionId> {
        self.nodes[id as usize]
            .at
            .iter()
            .map(|&p| p as usize)
            .collect()
    }

    /// Whether node `id` is the goal arrangement.
    pub fn is_goal(&self, id: u32) -> bool {
        self.nodes[id as usize].at_goal as usize == self.goals.len()
    }

    /// The node reached from `parent` by moving `object` to `to`; an arrangement
    /// already in the tree keeps its node (and its parent).
    pub fn add(&mut self, parent: u32, object: usize, to: PositionId) -> u32 {
        let p = &self.nodes[parent as usize];
        let mut at = p.at.clone();
        let was = at[object] as usize;
        at[object] = to as u16;
        if let Some(&id) = self.index.get(&at) {
            return id;
        }
        let g = self.goals[object];
        let at_goal = p.at_goal + u16::from(to == g) - u16::from(was == g);
        let perturbation = to != g;
        let node = Node {
            at: at.clone(),
            parent,
            object: object as u16,
            to: to as u16,
            perturbations: p.perturbations + u16::from(perturbation),
            at_goal,
            root: perturbation,
            expanded: false,
        };
        let id = self.nodes.len() as u32;
        self.nodes.push(node);
        self.index.insert(at, id);
        id
    }

    /// The moves from the start arrangement to node `id`.
    pub fn moves_to(&self, mut id: u32) -> Vec<(usize, PositionId)> {
        let mut out = Vec::new();
        while id != 0 {
            let n = &self.nodes[id as usize];
            out.push((n.object as usize, n.to as usize));
            id = n.parent;
        }
        out.reverse();
        out
    }

    /// Adds every state a schedule search reached from node `root`.
    pub fn graft(&mut self, root: u32, sched: &Schedule, res: &schedule::SearchResult) {
        let mut ids = Vec::with_capacity(res.tree.len());
        ids.push(root);
        for &(_, parent, k) in res.tree.iter().skip(1) {
            let m = sched.moves[k as usize];
            let id = self.add(ids[parent as usize], m.object, m.to);
            ids.push(id);
        }
    }
}

/// What every non-monotone planner works with.
pub struct Problem<'a> {
    /// Region graph over starts, goals and buffers.
    pub bg: &'a BufferedGraph,
    /// Goal position id of every object.
    pub goals: Vec<PositionId>,
    /// Objects that never move (start equals goal).
    pub immobile: ObjSet,
    /// Number of objects.
    pub n: usize,
    /// The path dictionary shared by every local planner call.
    pub dict: PathDictionary,
    /// Most arrangements a failed local planner call adds to the tree.
    pub explore: u64,
}

impl<'a> Problem<'a> {
    /// The problem of the context's instance over the buffered graph.
    pub fn new(ctx: &Context, bg: &'a BufferedGraph) -> Self {
        let n = ctx.instance.n();
        Problem {
            bg,
            goals: (n..2 * n).collect(),
            immobile: immobile(ctx.instance),
            n,
            dict: PathDictionary::default(),
            explore: 2000,
        }
    }

    /// Objects not at their goals (and not immobile) in `at`.
    pub fn pending(&self, at: &[PositionId]) -> Vec<usize> {
        (0..self.n)
            .filter(|&o| at[o] != self.goals[o] && !self.immobile.contains(o))
            .collect()
    }

    /// The objects of `at` not at their goals, most constraining and constrained
    /// first (paper Sec. VI-B): ranked by `D_I + D_O` in the approximate
    /// dependency graph where `j` depends on `i` when the `2r` discs of `i`'s
    /// current position and `j`'s goal overlap.
    pub fn rank_objects(&self, at: &[PositionId]) -> Vec<usize> {
        let space = &self.bg.graph.space;
        let reach = 4.0 * space.radius * (1.0 - crate::geometry::CONTACT_TOLERANCE);
        let pending = self.pending(at);
        let edge =
            |j: usize, i: usize| space.centres[at[i]].dist(space.centres[self.goals[j]]) < reach;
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

    /// Whether `o` can move from where it stands in `at` to `to` now.
    pub fn can_move(&mut self, at: &[PositionId], o: usize, to: PositionId) -> bool {
        let forbidden = crate::planners::held_by_others(at, o);
        !forbidden.contains(to) && self.dict.reachable(&self.bg.graph, at[o], to, forbidden)
    }

    /// EDFS_DP (paper Sec. V) from `at` with the perturbations `visits` (object,
    /// buffers in order): DFS_DP over the schedule where those objects' moves are
    /// split through the buffers. With no visits it is DFS_DP itself.
    ///
    /// The search prunes with necessary orderings, which decides quickly but
    /// reaches no arrangement when it fails. The search tree of Alg. 3 grows from
    /// the arrangements a failed call reaches, so a failed call is followed by
    /// the paper's unpruned DFS_DP, stopped after [`Problem::explore`] states, and
    /// its result carries that partial tree.
    pub fn edfs(
        &mut self,
        at: &[PositionId],
        visits: &[(usize, Vec<PositionId>)],
        limits: &Limits,
    ) -> (Schedule, schedule::SearchResult) {
        let sched = Schedule::with_visits(at, &self.goals, &self.immobile, visits);
        let graph = &self.bg.graph;
        let root = schedule::MoveSet::EMPTY;
        let res = schedule::search(graph, &sched, root, &mut self.dict, limits, true);
        if res.status != Status::NotMonotone || self.explore == 0 {
            return (sched, res);
        }
        let budget = Limits {
            max_nodes: Some(
                limits
                    .max_nodes
                    .map_or(self.explore, |m| m.min(self.explore)),
            ),
            ..*limits
        };
        let partial = schedule::search(graph, &sched, root, &mut self.dict, &budget, false);
        let res = schedule::SearchResult {
            tree: partial.tree,
            ..res
        };
        (sched, res)
    }

    /// Whether the precedence analysis leaves the root of EDFS_DP with `P(o, b)`
    /// alive. Object `o` has two moves left there, so the analysis ignores it and
    /// the answer is the same for every buffer `b`.
    pub fn root_alive(&mut self, at: &[PositionId], o: usize, b: PositionId) -> bool {
        self.root_alive_with(at, &[(o, vec![b])])
    }

    /// [`Problem::root_alive`] for any visits: the analysis ignores every object
    /// given a visit, whatever its buffers.
    pub fn root_alive_with(
        &mut self,
        at: &[PositionId],
        visits: &[(usize, Vec<PositionId>)],
    ) -> bool {
        let sched = Schedule::with_visits(at, &self.goals, &self.immobile, visits);
        let root = schedule::MoveSet::EMPTY;
        schedule::Precedence::analyse(&self.bg.graph, &sched, &root, &mut self.dict).is_some()
    }

    /// Turns decided moves from the start arrangement into an outcome with exact
    /// paths.
    pub fn finish(&self, moves: &[(usize, PositionId)]) -> Outcome {
        match realize_moves(&self.bg.graph.space, (0..self.n).collect(), moves) {
            Ok(actions) => Outcome {
                status: Status::Solved,
                actions,
                stats: Default::default(),
            },
            Err(e) => Outcome::unsolved(Status::Exhausted).stat("realize_error", e.to_string()),
        }
    }

    /// Adds the dictionary's counters to an outcome.
    pub fn stats(&self, out: Outcome) -> Outcome {
        out.stat("graph_searches", self.dict.searches)
            .stat("dictionary_hits", self.dict.hits)
    }
}

/// The outcome a tree search stops with when a limit is reached: `timeout` past
/// the deadline, `exhausted` past the node budget (the tree's size).
pub fn stopped(limits: &Limits, tree: &Tree) -> Option<Outcome> {
    if limits.expired() {
        Some(Outcome::unsolved(Status::Timeout))
    } else if limits.over_budget(tree.len()) {
        Some(Outcome::unsolved(Status::Exhausted).stat("reason", "node budget"))
    } else {
        None
    }
}

/// Adds the figures every tree search reports to an outcome.
pub fn tree_stats(prob: &Problem, out: Outcome, tree: &Tree, calls: u64) -> Outcome {
    prob.stats(out)
        .stat("nodes", tree.len())
        .stat("local_planner_calls", calls)
}

/// The moves of a solved schedule search, appended to the moves reaching its root.
pub fn solved_moves(
    tree: &Tree,
    root: u32,
    sched: &Schedule,
    res: &schedule::SearchResult,
) -> Vec<(usize, PositionId)> {
    let mut moves = tree.moves_to(root);
    moves.extend(
        res.order
            .iter()
            .map(|&k| (sched.moves[k].object, sched.moves[k].to)),
    );
    moves
}
