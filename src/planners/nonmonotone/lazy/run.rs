//! One run: the plan built step by step from the start arrangement.
//!
//! Each step first tries to finish monotonically (DFS_DP from the current
//! arrangement, a few states per object), and otherwise brings one object home:
//! the options are the objects whose [ways](super::ways) cost least, and an
//! option clears the way (parking each object on it, see
//! [`parking`](super::parking)) and moves the object to its goal. When no option
//! of a step works, the previous step takes its next one: a depth-first search
//! over the steps' options, with a bounded number of steps taken back. Every
//! move is applied with [`Run::apply`] and taken back with [`Run::undo_to`], so
//! that the ways stay in step with the arrangement.

use super::Lazy;
use super::parking::SpotCache;
use super::ways::{Ways, find_way};
use crate::bitset::ObjSet;
use crate::geometry::Point;
use crate::geometry::clearance::overlapping_pairs;
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::bounds::dependency_graph;
use crate::planners::dictionary::PathDictionary;
use crate::planners::monotone::dfs_dp::{self, schedule::MoveSet, schedule::Schedule};
use crate::planners::{Limits, PathCache, held_by_others};
use crate::regions::{RegionGraph, realize_in};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// States of a monotone-finish attempt per pending object (capped by
/// [`Lazy::finish_nodes`]): enough to go straight down when the pruning's
/// order is right; a deeper search per step costs more than the steps it saves.
const FINISH_STATES_PER_OBJECT: u64 = 4;
/// After a monotone finish fails, the next is tried once the objects away
/// from their goals have dropped to this share: each attempt costs a DFS_DP
/// with its precedence analysis, and one that fails seldom succeeds a step
/// later.
const FINISH_BACKOFF: f64 = 0.9;
/// What an object with no way at all counts in a lookahead's judgement, in
/// actions: more than any way usually costs.
const UNREACHABLE_COST: f64 = 10.0;
/// Rounds of parking per object on a way: each may need one round to be parked
/// off the way and one more after the way is found again ...
const ROUNDS_PER_BLOCKER: usize = 2;
/// ... and two rounds more for the objects that the new way adds.
const SPARE_ROUNDS: usize = 2;
/// A run's region graph may grow to this many times the regions of the graph
/// it started from (plus [`SPARE_REGIONS`]) with the spots it adds: spots cut
/// regions, every walk and path costs more on a larger graph, and a run that
/// needs this many spots is far from a good plan.
const MAX_GRAPH_GROWTH: usize = 6;
const SPARE_REGIONS: usize = 1_000;

/// One run's world: the region graph with the spots chosen so far, and what
/// is known about its walks.
pub(super) struct World {
    /// The region graph of the instance's positions and the spots added.
    pub graph: RegionGraph,
    /// The path dictionary over that graph.
    pub dict: PathDictionary,
    /// Interior points of its regions, for spots.
    pub spots: SpotCache,
    /// Most regions the graph may grow to.
    pub max_regions: usize,
    /// Exact paths found for the plans made in this world.
    pub paths: PathCache,
}

impl World {
    /// A world over a copy of `base`.
    pub fn new(base: &RegionGraph) -> Self {
        World {
            graph: base.clone(),
            dict: PathDictionary::default(),
            spots: SpotCache::default(),
            max_regions: MAX_GRAPH_GROWTH * base.len() + SPARE_REGIONS,
            paths: PathCache::default(),
        }
    }
}

/// One move of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Move {
    pub object: usize,
    pub from: PositionId,
    pub to: PositionId,
    /// The object whose way the move clears (`object` itself when it is not
    /// a parking move).
    pub clears: usize,
}

/// Why a run ended without a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Stuck {
    /// No option of any step brought an object to its goal.
    NoProgress,
    /// The action cap was reached.
    TooLong,
    /// The deadline passed, or the solve was stopped.
    Limit,
    /// The run's node budget ran out.
    Budget,
    /// The run's spots cut the region graph into too many regions.
    GraphTooLarge,
}

impl std::fmt::Display for Stuck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stuck::NoProgress => "no object could be brought to its goal",
            Stuck::TooLong => "the plan grew past the action cap",
            Stuck::Limit => "the time limit was reached",
            Stuck::Budget => "the run's node budget ran out",
            Stuck::GraphTooLarge => {
                "the run's buffer spots cut the free space into too many regions"
            }
        })
    }
}

/// How a run chooses among the options of a step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Style {
    /// Random noise added to each option's cost, in actions (0: none).
    pub noise: f64,
    /// Options made and judged by their outcome per step (1: the cheapest that
    /// works).
    pub lookahead: usize,
    /// Seed of the noise.
    pub seed: u64,
}

/// One run: the arrangement, the moves so far, the choices' randomness.
pub(super) struct Run<'w> {
    pub w: &'w mut World,
    pub cfg: &'w Lazy,
    pub goals: Vec<PositionId>,
    pub at: Vec<PositionId>,
    pub moves: Vec<Move>,
    pub ways: Ways,
    rng: ChaCha8Rng,
    noise: f64,
    lookahead: usize,
    limits: &'w Limits,
    /// Work done: arrangements made (moves applied, those taken back
    /// included) and states of the monotone-finish attempts.
    pub nodes: u64,
    /// The next monotone finish is tried once at most this many objects are
    /// away from their goals (see [`FINISH_BACKOFF`]).
    finish_at: usize,
}

impl<'w> Run<'w> {
    /// A run from `start` to `goals` in `world`, stopping at `limits` (whose
    /// node budget is the run's own).
    pub fn new(
        world: &'w mut World,
        cfg: &'w Lazy,
        start: Vec<PositionId>,
        goals: Vec<PositionId>,
        style: Style,
        limits: &'w Limits,
    ) -> Self {
        let n = start.len();
        Run {
            w: world,
            cfg,
            goals,
            at: start,
            moves: Vec::new(),
            ways: Ways::new(n),
            rng: ChaCha8Rng::seed_from_u64(style.seed),
            noise: style.noise,
            lookahead: style.lookahead,
            limits,
            nodes: 0,
            finish_at: usize::MAX,
        }
    }

    pub fn n(&self) -> usize {
        self.at.len()
    }

    /// Objects not at their goals.
    pub fn pending(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|&o| self.at[o] != self.goals[o])
            .collect()
    }

    /// The moves so far, as (object, position) decisions.
    pub fn decisions(&self) -> Vec<(usize, PositionId)> {
        self.moves.iter().map(|m| (m.object, m.to)).collect()
    }

    /// Whether `o` can move to `to` now.
    pub fn can_move(&mut self, o: usize, to: PositionId) -> bool {
        self.w.dict.can_move(&self.w.graph, &self.at, o, to)
    }

    /// Moves `o` to `to` (the caller checked that it can).
    pub fn apply(&mut self, o: usize, to: PositionId) {
        self.apply_clearing(o, to, o);
    }

    /// Moves `o` to `to` out of the way of object `clears` (the caller checked
    /// that it can).
    pub fn apply_clearing(&mut self, o: usize, to: PositionId, clears: usize) {
        self.nodes += 1;
        let from = self.at[o];
        self.ways.moved(o, from, to);
        self.moves.push(Move {
            object: o,
            from,
            to,
            clears,
        });
        self.at[o] = to;
    }

    /// Takes back the moves after the first `mark`; spots added meanwhile stay
    /// in the graph, unused.
    pub fn undo_to(&mut self, mark: usize) {
        if self.moves.len() <= mark {
            return;
        }
        let undone: Vec<Move> = self.moves.drain(mark..).collect();
        let mut movers: Vec<(usize, PositionId)> = undone
            .iter()
            .map(|m| (m.object, self.at[m.object]))
            .collect();
        movers.sort_unstable();
        movers.dedup();
        for m in undone.iter().rev() {
            self.at[m.object] = m.from;
        }
        for (o, was) in movers {
            self.ways.forget(o);
            if self.at[o] != was {
                self.ways.touch(was);
                self.ways.touch(self.at[o]);
            }
        }
    }

    /// Random noise for one choice (0 without noise).
    pub fn jitter(&mut self) -> f64 {
        if self.noise > 0.0 {
            self.rng.random_range(0.0..self.noise)
        } else {
            0.0
        }
    }

    /// Brings the ways of the pending objects up to date.
    pub fn refresh_ways(&mut self) {
        let pending = self.pending();
        self.ways
            .refresh(&self.w.graph, &self.at, &self.goals, &pending, self.limits);
    }

    fn check_limits(&self) -> Result<(), Stuck> {
        if self.limits.expired() {
            Err(Stuck::Limit)
        } else if self.limits.over_budget(self.nodes as usize) {
            Err(Stuck::Budget)
        } else if self.w.graph.len() > self.w.max_regions {
            Err(Stuck::GraphTooLarge)
        } else {
            Ok(())
        }
    }

    /// The run: the moves from the start arrangement to the goals, as a
    /// depth-first search over the steps' options: when no option of a step
    /// works, the previous step takes its next one (at most
    /// [`Lazy::backtracks`] times in all). A state past the action cap is a
    /// dead end.
    pub fn run(&mut self) -> Result<(), Stuck> {
        struct Frame {
            /// Moves made before the step.
            mark: usize,
            options: Vec<usize>,
            next: usize,
        }
        let cap = self.cfg.actions_per_object * self.pending().len().max(1);
        let mut backtracks = self.cfg.backtracks;
        let mut stack: Vec<Frame> = Vec::new();
        loop {
            self.check_limits()?;
            if self.pending().is_empty() || self.finish_monotone(false)? {
                return Ok(());
            }
            if self.moves.len() <= cap {
                let options = self.options()?;
                stack.push(Frame {
                    mark: self.moves.len(),
                    options,
                    next: 0,
                });
            }
            // Advance from the deepest step with an option left.
            loop {
                let Some(top) = stack.last_mut() else {
                    return Err(Stuck::NoProgress);
                };
                if top.next >= top.options.len() {
                    // Before the step is given up: a monotone finish from
                    // where it started, tried whatever the backoff says.
                    let mark = top.mark;
                    self.undo_to(mark);
                    if self.finish_monotone(true)? {
                        return Ok(());
                    }
                    stack.pop();
                    if stack.is_empty() {
                        return Err(Stuck::NoProgress);
                    }
                    if backtracks == 0 {
                        return Err(if self.moves.len() > cap {
                            Stuck::TooLong
                        } else {
                            Stuck::NoProgress
                        });
                    }
                    backtracks -= 1;
                    continue;
                }
                let (o, mark) = (top.options[top.next], top.mark);
                top.next += 1;
                self.undo_to(mark);
                if self.limits.expired() {
                    return Err(Stuck::Limit);
                }
                if self.try_option(o) {
                    break;
                }
            }
        }
    }

    /// Whether no monotone completion can exist from here, by the overhand
    /// argument alone: a pending object's goal overlaps an object that will not
    /// move again, or the goals and current positions of pending objects
    /// overlap in a cycle (each must wait for the next to leave). (A
    /// topological sort finds the cycle without recursion: chains of
    /// thousands of dependencies occur.)
    fn surely_not_monotone(&self) -> bool {
        let pending = self.pending();
        let space = self.w.graph.space();
        let centre = |p: PositionId| space.centres[p];
        let at_rest: Vec<(Point, f64)> = (0..self.n())
            .filter(|&j| self.at[j] == self.goals[j])
            .map(|j| (centre(self.at[j]), space.radii[j]))
            .collect();
        let arriving: Vec<(Point, f64)> = pending
            .iter()
            .map(|&i| (centre(self.goals[i]), space.radii[i]))
            .collect();
        let blocked_by_one_at_rest = !overlapping_pairs(&at_rest, &arriving).is_empty();
        blocked_by_one_at_rest
            || petgraph::algo::toposort(
                &dependency_graph(
                    |i| centre(self.at[i]),
                    |i| centre(self.goals[i]),
                    &pending,
                    |i| space.radii[i],
                ),
                None,
            )
            .is_err()
    }

    /// DFS_DP from here; `true` when it solved (its moves applied). Unless
    /// `forced`, tried only once the objects away from their goals have
    /// dropped enough since the last attempt failed.
    fn finish_monotone(&mut self, forced: bool) -> Result<bool, Stuck> {
        let pending = self.pending().len();
        if (pending > self.finish_at && !forced) || self.surely_not_monotone() {
            return Ok(false);
        }
        self.finish_at = (pending as f64 * FINISH_BACKOFF) as usize;
        let sched = Schedule::monotone(&self.at, &self.goals, &ObjSet::new());
        let states = self
            .cfg
            .finish_nodes
            .min(FINISH_STATES_PER_OBJECT * sched.moves.len() as u64)
            .max(FINISH_STATES_PER_OBJECT);
        let limits = self.limits.after(self.nodes).capped(states);
        let res = dfs_dp::search(
            &self.w.graph,
            &sched,
            MoveSet::new(),
            &mut self.w.dict,
            &limits,
            true,
        );
        self.nodes += res.tree.len() as u64;
        match res.status {
            Status::Solved => {
                for &k in &res.order {
                    let m = sched.moves[k];
                    self.apply(m.object, m.to);
                }
                Ok(true)
            }
            Status::Timeout => Err(Stuck::Limit),
            _ => Ok(false),
        }
    }

    /// The objects worth moving to their goals next, cheapest first (at most
    /// [`Lazy::clear_tries`]; see [`Ways::step_cost`]). With a lookahead of
    /// `k`, the `k` cheapest that succeed are each made, judged by the actions
    /// they took plus the cost of every way left, taken back, and put first in
    /// the order of that judgement.
    fn options(&mut self) -> Result<Vec<usize>, Stuck> {
        self.refresh_ways();
        let pending = self.pending();
        let crossings = self
            .ways
            .crossings(&pending, self.w.graph.space().num_positions());
        let mut scored: Vec<(f64, usize)> = Vec::new();
        for &o in &pending {
            let Some(cost) = self.ways.step_cost(o, &self.at, &self.goals, &crossings) else {
                continue;
            };
            let cost = cost + self.jitter();
            scored.push((cost, o));
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut order: Vec<usize> = scored
            .into_iter()
            .take(self.cfg.clear_tries)
            .map(|(_, o)| o)
            .collect();
        if self.lookahead <= 1 {
            return Ok(order);
        }
        let mut judged: Vec<(f64, usize)> = Vec::new();
        for &o in &order {
            if judged.len() == self.lookahead {
                break;
            }
            if self.limits.expired() {
                return Err(Stuck::Limit);
            }
            let mark = self.moves.len();
            if self.try_option(o) {
                let taken = (self.moves.len() - mark) as f64;
                self.refresh_ways();
                let left: f64 = self
                    .pending()
                    .iter()
                    .map(|&j| self.ways.get(j).map_or(UNREACHABLE_COST, |w| w.cost))
                    .sum();
                judged.push((taken + left, o));
            }
            self.undo_to(mark);
        }
        judged.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let first: Vec<usize> = judged.iter().map(|&(_, o)| o).collect();
        order.retain(|o| !first.contains(o));
        Ok(first.into_iter().chain(order).collect())
    }

    /// Moves `o` to its goal, clearing its current way first; `false` (the
    /// arrangement possibly half changed: undo it) when it cannot.
    pub fn try_option(&mut self, o: usize) -> bool {
        self.refresh_ways();
        let blockers = self
            .ways
            .get(o)
            .map(|w| w.blockers.clone())
            .unwrap_or_default();
        self.clear_and_place(o, blockers)
    }

    /// Parks the objects on `o`'s way, then moves `o` to its goal; `false`
    /// (with the arrangement half changed) when it cannot. Objects are parked
    /// clear of `o`'s exact path; when one cannot be, it is parked where `o`
    /// still finds another way, and the way is found again.
    fn clear_and_place(&mut self, o: usize, mut blockers: Vec<usize>) -> bool {
        let goal = self.goals[o];
        let mut rounds = ROUNDS_PER_BLOCKER * blockers.len() + SPARE_ROUNDS;
        while !blockers.is_empty() {
            if rounds == 0 || self.limits.expired() {
                return false;
            }
            rounds -= 1;
            let mut occupied = held_by_others(&self.at, o);
            for &b in &blockers {
                occupied.remove(self.at[b]);
            }
            // The shortest path in the free space, which hugs the discs that
            // stay: what lies in it must move (a detour round polygons runs
            // through more of the free space and leaves fewer spots clear of
            // it). The straight segment when it keeps clear of them, which
            // needs no overlay of the whole free space.
            let space = self.w.graph.layer_of(self.at[o]);
            let others: Vec<_> = occupied.iter().map(|q| space.disc_at(q)).collect();
            let (from, to) = (space.centres[self.at[o]], space.centres[goal]);
            let path = if space.segment_clear(from, to, others.iter().copied()) {
                vec![from, to]
            } else {
                match realize_in(space, self.at[o], goal, &occupied, &others) {
                    Ok(path) => path,
                    Err(_) => return false,
                }
            };
            let mut left = blockers.clone();
            loop {
                let before = left.len();
                left.retain(|&b| !self.park(b, o, &path));
                if left.is_empty() || left.len() == before {
                    break;
                }
            }
            if left.is_empty() {
                break;
            }
            // Some object cannot leave the path: park one where `o` may go around.
            if !left.iter().any(|&b| self.park_off_way(b, o)) {
                return false;
            }
            match find_way(&self.w.graph, &self.at, &self.goals, o) {
                Some(w) => blockers = w.blockers,
                None => return false,
            }
        }
        if !self.can_move(o, goal) {
            return false;
        }
        self.apply(o, goal);
        true
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::regions::RegionSettings;

    /// An instance from its JSON, and a world on its region graph.
    pub(in crate::planners::nonmonotone::lazy) fn world(
        json: serde_json::Value,
    ) -> (Instance, World) {
        let inst = Instance::from_json(&json.to_string()).unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        (inst, World::new(&g))
    }

    /// A generated table of `objects` discs of one size at `density`, its
    /// region graph, and its start and goal arrangements.
    pub(in crate::planners::nonmonotone::lazy) fn generated(
        objects: usize,
        density: f64,
        seed: u64,
    ) -> (RegionGraph, Vec<PositionId>, Vec<PositionId>) {
        let inst = crate::generate::generate(&crate::generate::GenerateSpec {
            objects,
            density,
            seed,
            workspace_width: None,
            sizes: Vec::new(),
        })
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let start = crate::planners::nonmonotone::start_arrangement(g.space());
        (g, start, inst.goal_ids().collect())
    }

    /// The first run's style: no noise, no lookahead.
    pub(in crate::planners::nonmonotone::lazy) fn greedy() -> Style {
        Style {
            noise: 0.0,
            lookahead: 1,
            seed: 0,
        }
    }

    fn no_limits() -> Limits {
        Limits::default()
    }

    #[test]
    fn apply_and_undo_restore_the_arrangement_and_the_moves() {
        let (inst, mut w) = world(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
            "starts": [[2.0, 2.0], [6.0, 6.0]], "goals": [[10.0, 10.0], [2.0, 10.0]]}));
        let cfg = Lazy::default();
        let limits = no_limits();
        let goals = inst.goal_ids().collect();
        let mut run = Run::new(&mut w, &cfg, vec![0, 1], goals, greedy(), &limits);
        run.apply(0, 2);
        let mark = run.moves.len();
        run.apply(1, 3);
        run.apply(0, 1);
        run.undo_to(mark);
        assert_eq!(run.at, vec![2, 1]);
        assert_eq!(run.decisions(), vec![(0, 2)]);
        run.undo_to(0);
        assert_eq!((run.at.clone(), run.moves.len()), (vec![0, 1], 0));
        // Every move counted, those taken back included.
        assert_eq!(run.nodes, 3);
    }

    /// A dense table (5 objects at density 0.35) where the greedy order leads
    /// into a step with no option: without steps taken back the run is stuck,
    /// with them it takes the previous step's next option and reaches the goals.
    #[test]
    fn a_run_takes_the_next_option_when_a_step_has_none() {
        let (g, start, goals) = generated(5, 0.35, 3);
        let limits = no_limits();
        let outcome = |backtracks: u32| {
            let cfg = Lazy {
                backtracks,
                ..Lazy::default()
            };
            let mut w = World::new(&g);
            let mut run = Run::new(
                &mut w,
                &cfg,
                start.clone(),
                goals.clone(),
                greedy(),
                &limits,
            );
            let result = run.run();
            (result, run.pending().is_empty())
        };
        assert_eq!(outcome(0), (Err(Stuck::NoProgress), false));
        assert_eq!(outcome(Lazy::default().backtracks), (Ok(()), true));
    }

    #[test]
    fn a_run_without_any_way_says_so_in_words() {
        // A corridor one disc wide: the two cannot pass each other at all.
        let (inst, mut w) = world(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 2.2},
            "starts": [[1.1, 1.1], [10.9, 1.1]], "goals": [[10.9, 1.1], [1.1, 1.1]]}));
        let cfg = Lazy::default();
        let limits = no_limits();
        let goals = inst.goal_ids().collect();
        let mut run = Run::new(&mut w, &cfg, vec![0, 1], goals, greedy(), &limits);
        let stuck = run.run().unwrap_err();
        assert_eq!(stuck, Stuck::NoProgress);
        assert_eq!(stuck.to_string(), "no object could be brought to its goal");
    }

    #[test]
    fn a_run_stops_at_its_node_budget() {
        let (inst, mut w) = world(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
            "starts": [[2.0, 2.0], [5.0, 2.0], [8.0, 2.0]],
            "goals": [[5.0, 2.0], [8.0, 2.0], [2.0, 2.0]]}));
        let cfg = Lazy::default();
        let limits = Limits {
            max_nodes: Some(0),
            ..Limits::default()
        };
        let goals = inst.goal_ids().collect();
        let mut run = Run::new(&mut w, &cfg, vec![0, 1, 2], goals, greedy(), &limits);
        // The first finishing attempt already counts its states.
        assert_eq!(run.run(), Err(Stuck::Budget));
    }
}
