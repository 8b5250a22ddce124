//! `lazy`: non-monotone planning for cluttered tables, with buffer spots chosen
//! from the free space only when a move needs them (in the spirit of TRLB's lazy
//! buffer allocation, Gao et al. 2022, taken to the plane, where an object's
//! way is blocked by every disc lying across it, not only by the one on its
//! goal), and an anytime loop that spends the rest of the budget on fewer
//! actions.
//!
//! One run builds a plan step by step from the start arrangement:
//!
//! 1. **monotone finish**: when the overlaps of goals and current positions
//!    leave it possible, DFS_DP (pruned, a few states per object) from the
//!    current arrangement; when it solves, the plan ends there;
//! 2. **the cheapest object goes home**: every object not at its goal has a
//!    *way*, the walk on the region graph that crosses the fewest other objects
//!    (one at its goal weighs two: it must leave and come back; free goals of
//!    others weigh a little, so that ways keep off them). The object whose way
//!    costs least, plus the ways its goal would then cross, minus those its
//!    current position blocks, is moved to its goal; when objects stand on its
//!    way, each is first *parked* clear of its exact path: at its own goal when
//!    that is clear, else at a spot of the free space it can reach now, chosen
//!    among points inside the reachable regions, preferring spots that overlap
//!    no remaining goal, lie near no other object's way, and are close. A spot
//!    becomes a position of the region graph when it is chosen
//!    ([`RegionGraph::add_position`]). When an object cannot leave the path,
//!    it is parked where the mover can still go around, and the way is found
//!    again;
//! 3. **backtracking**: when no object of a step can be brought home, the
//!    previous step takes its next option (a depth-first search over the
//!    steps' options, `backtracks` times at most).
//!
//! Each plan is shortened: a move of an object that moves again later is
//! dropped whenever the plan stays valid without it. The first run is greedy,
//! for a fast first plan; the next one judges the best few options of each
//! step by their outcome (a lookahead); later ones add noise with and without
//! it. Once a plan exists, on instances small enough for it, the exhaustive
//! search of `optimal` over the same candidate positions looks for one with
//! fewer extra actions (a capped attempt); on instances with few objects away
//! from their goals ([`Lazy::exhaustive_objects`]), the time left when the runs
//! stop goes to that search, uncapped. The loop stops at the lower bound (see
//! [`crate::planners::bounds`]: the plan is then optimal), when the exhaustive
//! search proves that no plan with fewer actions exists among its candidates,
//! after `patience` runs without a better plan, after `runs` runs, or at the
//! deadline. Objects whose start is their goal are at their goals from the
//! start, and are parked like any other when they stand in the way.

use super::buffers::BufferSettings;
use super::{Problem, optimal};
use crate::bitset::{ObjSet, PosSet};
use crate::geometry::disc::overshoot;
use crate::geometry::{Point, point_polyline_distance};
use crate::instance::{PositionId, discs_collide};
use crate::plan::{Action, Status};
use crate::planners::dictionary::PathDictionary;
use crate::planners::monotone::dfs_dp::{self, schedule::MoveSet, schedule::Schedule};
use crate::planners::{Context, Limits, Outcome, Planner, Specs, held_by_others, realize_moves};
use crate::regions::{RegionGraph, RegionId, realize};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustc_hash::FxHashMap;
use serde::Serialize;
use std::time::{Duration, Instant};

/// Settings of the `lazy` planner.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Lazy {
    /// Most runs (the first greedy, the others with noise); fewer when the
    /// deadline or the lower bound comes first.
    pub runs: u32,
    /// States DFS_DP may visit in each monotone-finish attempt.
    pub finish_nodes: u64,
    /// Objects tried per clearing step, cheapest first.
    pub clear_tries: usize,
    /// Most actions a run may take, per object away from its goal.
    pub actions_per_object: usize,
    /// Nodes the exhaustive search for a better plan may expand per attempt
    /// (0: never).
    pub exact_nodes: u64,
    /// Most extra actions (beyond one per object away from its goal) that the
    /// exhaustive search looks for: its cost grows steeply with them.
    pub exact_extra: u32,
    /// Most objects away from their goals for which the exhaustive search runs.
    pub exact_objects: usize,
    /// On instances with at most this many objects away from their goals, the
    /// time left once the runs stop goes to the exhaustive search, without
    /// [`Lazy::exact_nodes`]' cap: the plan is then optimal among the candidate
    /// positions whenever that search ends within the budget.
    pub exhaustive_objects: usize,
    /// Steps taken back in all when a run finds no option (a depth-first
    /// search over the options of each step).
    pub backtracks: u32,
    /// Random noise added to the choices of runs after the first (in actions).
    pub noise: f64,
    /// Options each step of the runs after the first makes and judges by
    /// their outcome (the first run takes the cheapest that works, for a fast
    /// first plan).
    pub lookahead: usize,
    /// Runs in a row without a better plan after which the search stops.
    pub patience: u32,
    /// The candidate positions of the exhaustive search (those of `optimal`).
    pub buffers: BufferSettings,
}

impl Default for Lazy {
    fn default() -> Self {
        Lazy {
            runs: 256,
            finish_nodes: 4_000,
            clear_tries: 6,
            actions_per_object: 6,
            exact_nodes: 200_000,
            exact_extra: 6,
            exact_objects: 24,
            exhaustive_objects: 20,
            backtracks: 64,
            noise: 1.5,
            lookahead: 3,
            patience: 24,
            buffers: BufferSettings::with_free_space(optimal::FREE_SPACE_SPOTS),
        }
    }
}

/// Weights of a way's positions, in quarters of an action: an object not at its
/// goal must move anyway (one action), one at its goal must leave and come
/// back (two); a free goal of another object costs a little, so that ways keep
/// off the places objects will stand on when they can.
const PENDING_WEIGHT: u64 = 4;
const AT_GOAL_WEIGHT: u64 = 8;
const FREE_GOAL_WEIGHT: u64 = 1;
/// Cost of an object's move per other object whose way crosses its goal (it
/// will stand in that way) and gain per way crossing where it stands now.
const CONFLICT_COST: f64 = 1.5;
const FREEING_GAIN: f64 = 0.5;
/// Score of a spot per remaining goal it overlaps (that goal waits while the
/// spot is held): several times any other consideration.
const GOAL_PENALTY: f64 = 10.0;
/// Score of a spot per other object whose way passes near it.
const WAY_PENALTY: f64 = 3.0;
/// Score of a spot per radius of travel from where the object stands.
const TRAVEL_PENALTY: f64 = 0.05;
/// States of a monotone-finish attempt per pending object (capped by
/// [`Lazy::finish_nodes`]).
const FINISH_STATES_PER_OBJECT: u64 = 4;
/// What an object with no way at all counts in a lookahead's judgement.
const UNREACHABLE_COST: f64 = 10.0;
/// Spots tried when an object can only be parked on another's path.
const RELAXED_TRIES: usize = 3;
/// A run after the first may take this many times as long as the first (and
/// at least [`MIN_RUN_S`] seconds).
const RUN_SHARE: f64 = 5.0;
const MIN_RUN_S: f64 = 1.0;
/// Share of the time left that the exhaustive search for a better plan may take.
const EXACT_SHARE: f64 = 0.25;

/// One run's world: the region graph with the spots chosen so far.
struct World {
    graph: RegionGraph,
    dict: PathDictionary,
    /// Interior point of each region, by region id and area (a region that a
    /// new spot cuts changes its area, and its point is found again).
    spot_cache: FxHashMap<(RegionId, u64), Option<Point>>,
}

/// An object's preferred way to its goal from where it stands, and the
/// objects on it.
struct Way {
    regions: Vec<RegionId>,
    interference: PosSet,
    blockers: Vec<usize>,
    cost: f64,
}

/// One run: the arrangement, the moves so far, the choices' randomness.
struct Run<'w> {
    w: &'w mut World,
    cfg: &'w Lazy,
    goals: Vec<PositionId>,
    at: Vec<PositionId>,
    moves: Vec<(usize, PositionId)>,
    rng: ChaCha8Rng,
    noise: f64,
    limits: &'w Limits,
    /// Options judged by their outcome per step (1: the cheapest that works).
    lookahead: usize,
    /// Each object's way, kept until a position on it changes.
    ways: Vec<Option<Way>>,
    /// Positions whose occupancy changed since the ways were brought up to date.
    dirty: PosSet,
    /// Regions a new spot covers since the ways were brought up to date.
    covered: Vec<RegionId>,
    /// Arrangements made (moves applied, including those taken back).
    nodes: u64,
}

/// Why a run ended without a plan.
#[derive(Debug)]
enum Stuck {
    /// No object could be brought to its goal.
    NoProgress,
    /// The action cap was reached.
    TooLong,
    /// A limit was reached.
    Limit,
    /// The node budget ran out.
    Budget,
}

impl Run<'_> {
    fn n(&self) -> usize {
        self.at.len()
    }

    fn radius(&self) -> f64 {
        self.w.graph.space.radius
    }

    fn pending(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|&o| self.at[o] != self.goals[o])
            .collect()
    }

    fn reach(&mut self, o: usize, to: PositionId, forbidden: &PosSet) -> bool {
        !forbidden.contains(to)
            && self
                .w
                .dict
                .reachable(&self.w.graph, self.at[o], to, forbidden)
    }

    fn can_move(&mut self, o: usize, to: PositionId) -> bool {
        let forbidden = held_by_others(&self.at, o);
        self.reach(o, to, &forbidden)
    }

    fn apply(&mut self, o: usize, to: PositionId) {
        self.nodes += 1;
        self.dirty.insert(self.at[o]);
        self.dirty.insert(to);
        self.moves.push((o, to));
        self.at[o] = to;
        self.ways[o] = None;
    }

    fn jitter(&mut self) -> f64 {
        if self.noise > 0.0 {
            self.rng.random_range(0.0..self.noise)
        } else {
            0.0
        }
    }

    /// The run: the moves from the start arrangement to the goals, as a
    /// depth-first search over the steps' options: when no option of a step
    /// works, the previous step takes its next one (at most `backtracks` times
    /// in all).
    fn run(&mut self) -> Result<(), Stuck> {
        struct Frame {
            saved: (Vec<PositionId>, usize),
            options: Vec<usize>,
            next: usize,
        }
        let cap = self.cfg.actions_per_object * self.pending().len().max(1);
        let mut backtracks = self.cfg.backtracks;
        let mut stack: Vec<Frame> = Vec::new();
        loop {
            if self.limits.expired() {
                return Err(Stuck::Limit);
            }
            if self.limits.over_budget(self.nodes as usize) {
                return Err(Stuck::Budget);
            }
            if self.pending().is_empty() {
                return Ok(());
            }
            if self.finish_monotone()? {
                return Ok(());
            }
            if self.moves.len() <= cap {
                let options = self.options()?;
                stack.push(Frame {
                    saved: (self.at.clone(), self.moves.len()),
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
                    stack.pop();
                    let Some(parent) = stack.last() else {
                        return Err(Stuck::NoProgress);
                    };
                    if backtracks == 0 {
                        return Err(if self.moves.len() > cap {
                            Stuck::TooLong
                        } else {
                            Stuck::NoProgress
                        });
                    }
                    backtracks -= 1;
                    let saved = parent.saved.clone();
                    self.undo(saved);
                    continue;
                }
                let o = top.options[top.next];
                top.next += 1;
                let saved = top.saved.clone();
                if self.limits.expired() {
                    return Err(Stuck::Limit);
                }
                if self.try_option(o) {
                    break;
                }
                self.undo(saved);
            }
        }
    }

    /// Whether no monotone completion can exist from here, by the overhand
    /// argument alone: a pending object's goal overlaps an object that will not
    /// move again, or the goals and current positions of pending objects
    /// overlap in a cycle (each must wait for the next to leave).
    fn surely_not_monotone(&self) -> bool {
        let pending = self.pending();
        let space = &self.w.graph.space;
        let r = space.radius;
        let centre = |p: PositionId| space.centres[p];
        let stays: Vec<Point> = (0..self.n())
            .filter(|o| !pending.contains(o))
            .map(|o| centre(self.at[o]))
            .collect();
        let mut g: petgraph::graph::DiGraph<(), ()> = petgraph::graph::DiGraph::new();
        let nodes: Vec<_> = pending.iter().map(|_| g.add_node(())).collect();
        for (a, &i) in pending.iter().enumerate() {
            let goal = centre(self.goals[i]);
            if stays.iter().any(|&c| discs_collide(c, goal, r)) {
                return true;
            }
            for (b, &j) in pending.iter().enumerate() {
                if i != j && discs_collide(centre(self.at[j]), goal, r) {
                    g.add_edge(nodes[b], nodes[a], ());
                }
            }
        }
        petgraph::algo::is_cyclic_directed(&g)
    }

    /// Step 1: DFS_DP from here; `true` when it solved (its moves applied).
    fn finish_monotone(&mut self) -> Result<bool, Stuck> {
        if self.surely_not_monotone() {
            return Ok(false);
        }
        let sched = Schedule::monotone(&self.at, &self.goals, &ObjSet::new());
        // Enough states to go straight down when the pruning's order is right;
        // a deeper search per step costs more than the steps it saves.
        let states = self
            .cfg
            .finish_nodes
            .min(FINISH_STATES_PER_OBJECT * sched.moves.len() as u64);
        let limits = self.limits.capped(states.max(FINISH_STATES_PER_OBJECT));
        let res = dfs_dp::search(
            &self.w.graph,
            &sched,
            MoveSet::new(),
            &mut self.w.dict,
            &limits,
            true,
        );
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

    /// Recomputes the ways that a change since the last call may have made
    /// wrong: those crossing a position that was left or taken, or a region a
    /// new spot covers, and those of objects that moved.
    fn update_ways(&mut self) {
        let covered: rustc_hash::FxHashSet<RegionId> = self.covered.drain(..).collect();
        for o in 0..self.n() {
            let stale = match &self.ways[o] {
                None => true,
                Some(w) => {
                    w.interference.intersects(&self.dirty)
                        || w.regions.iter().any(|r| covered.contains(r))
                }
            };
            if stale {
                self.ways[o] = None;
            }
        }
        self.dirty = PosSet::new();
        for o in self.pending() {
            if self.ways[o].is_none() {
                self.ways[o] = self.compute_way(o);
            }
        }
    }

    /// Object `o`'s way to its goal now: the walk that crosses the fewest
    /// objects (weighted by what moving each costs), and those objects.
    fn compute_way(&self, o: usize) -> Option<Way> {
        let (at, goals) = (&self.at, &self.goals);
        let mut holder: FxHashMap<PositionId, usize> = FxHashMap::default();
        for (j, &p) in at.iter().enumerate() {
            holder.insert(p, j);
        }
        let pending_goal = |q: PositionId| {
            q >= self.n() && q < 2 * self.n() && q != goals[o] && at[q - self.n()] != q
        };
        let weight = |q: PositionId| -> u64 {
            match holder.get(&q) {
                Some(&j) if j == o => 0,
                Some(&j) if at[j] == goals[j] => AT_GOAL_WEIGHT,
                Some(_) => PENDING_WEIGHT,
                None if pending_goal(q) => FREE_GOAL_WEIGHT,
                None => 0,
            }
        };
        let w = self
            .w
            .graph
            .min_weight_walk(at[o], goals[o], &PosSet::new(), &weight)?;
        let blockers: Vec<usize> = w
            .interference
            .iter()
            .filter_map(|q| holder.get(&q).copied())
            .filter(|&j| j != o)
            .collect();
        let cost = blockers
            .iter()
            .map(|&j| if at[j] == goals[j] { 2.0 } else { 1.0 })
            .sum();
        Some(Way {
            regions: w.regions,
            interference: w.interference,
            blockers,
            cost,
        })
    }

    /// The objects worth moving to their goals next, cheapest first (at most
    /// `clear_tries`): cost of clearing the way, plus the ways the goal would
    /// then cross, minus the ways leaving the current position frees. With a
    /// lookahead of `k`, the `k` cheapest that succeed are each made, judged by
    /// the actions they took plus the cost of every way left, taken back, and
    /// put first in the order of that judgement.
    fn options(&mut self) -> Result<Vec<usize>, Stuck> {
        self.update_ways();
        let pending = self.pending();
        let mut scored: Vec<(f64, usize)> = Vec::new();
        for &o in &pending {
            let Some(way) = &self.ways[o] else { continue };
            let (goal, here) = (self.goals[o], self.at[o]);
            let (mut conflicts, mut frees) = (0, 0);
            for &j in &pending {
                if let (true, Some(wj)) = (j != o, &self.ways[j]) {
                    conflicts += usize::from(wj.interference.contains(goal));
                    frees += usize::from(wj.interference.contains(here));
                }
            }
            let cost = way.cost + CONFLICT_COST * conflicts as f64 - FREEING_GAIN * frees as f64;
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
            let saved = (self.at.clone(), self.moves.len());
            if self.try_option(o) {
                let taken = (self.moves.len() - saved.1) as f64;
                self.update_ways();
                let left: f64 = self
                    .pending()
                    .iter()
                    .map(|&j| self.ways[j].as_ref().map_or(UNREACHABLE_COST, |w| w.cost))
                    .sum();
                judged.push((taken + left, o));
            }
            self.undo(saved);
        }
        judged.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let first: Vec<usize> = judged.iter().map(|&(_, o)| o).collect();
        order.retain(|o| !first.contains(o));
        Ok(first.into_iter().chain(order).collect())
    }

    /// Moves `o` to its goal, clearing its current way first; `false` (the
    /// arrangement possibly half changed: undo it) when it cannot.
    fn try_option(&mut self, o: usize) -> bool {
        self.update_ways();
        let blockers = self.ways[o]
            .as_ref()
            .map(|w| w.blockers.clone())
            .unwrap_or_default();
        self.clear_and_place(o, &blockers)
    }

    /// Takes back the moves made since `saved` (the arrangement then, and the
    /// number of moves); spots added meanwhile stay in the graph, unused.
    fn undo(&mut self, saved: (Vec<PositionId>, usize)) {
        for k in saved.1..self.moves.len() {
            let (j, _) = self.moves[k];
            self.ways[j] = None;
        }
        for (j, &p) in saved.0.iter().enumerate() {
            if self.at[j] != p {
                self.dirty.insert(self.at[j]);
                self.dirty.insert(p);
            }
        }
        self.at = saved.0;
        self.moves.truncate(saved.1);
    }

    /// Parks the objects on `o`'s way, then moves `o` to its goal; `false`
    /// (with the arrangement half changed) when it cannot. Objects are parked
    /// clear of `o`'s exact path; when one cannot be, it is parked where `o`
    /// still finds another way, and the way is found again.
    fn clear_and_place(&mut self, o: usize, blockers: &[usize]) -> bool {
        let goal = self.goals[o];
        let mut blockers = blockers.to_vec();
        let mut rounds = 2 * blockers.len() + 2;
        while !blockers.is_empty() {
            if rounds == 0 || self.limits.expired() {
                return false;
            }
            rounds -= 1;
            let mut occupied = held_by_others(&self.at, o);
            for &b in &blockers {
                occupied.remove(self.at[b]);
            }
            let Ok(path) = realize(&self.w.graph.space, self.at[o], goal, &occupied) else {
                return false;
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
            match self.compute_way(o) {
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

    /// Parks `b` at a reachable spot, possibly on `o`'s current path, such that
    /// `o`'s way no longer crosses `b`; `false` (nothing changed) when no spot
    /// among the best few does.
    fn park_off_way(&mut self, b: usize, o: usize) -> bool {
        for spot in self.ranked_spots(b, o, &[], 0.0, RELAXED_TRIES) {
            let (p, covered) = self.w.graph.add_position_touching(spot);
            self.covered.extend(covered);
            if !self.can_move(b, p) {
                continue;
            }
            let was = self.at[b];
            self.apply(b, p);
            let through = self.compute_way(o).is_some_and(|w| w.blockers.contains(&b));
            if !through {
                return true;
            }
            // Undo: `b` goes back where it stood.
            self.moves.pop();
            self.dirty.insert(p);
            self.dirty.insert(was);
            self.at[b] = was;
            self.ways[b] = None;
        }
        false
    }

    /// Moves `b` out of the way of `path` (the path `o` will take): to its goal
    /// when that is clear of the path, else to the best spot reachable now.
    fn park(&mut self, b: usize, o: usize, path: &[Point]) -> bool {
        let space = &self.w.graph.space;
        let k = space.settings.segments.max(8);
        // A spot's polygon must miss the path: the polygon reaches
        // `disc_radius (1 + overshoot)` from its centre.
        let keep = space.disc_radius * (1.0 + overshoot(k)) + 4.0 * space.grid.step();
        let clear_of_path = |p: Point| point_polyline_distance(p, path) > keep;
        let gb = self.goals[b];
        if gb != self.at[b] && clear_of_path(space.centres[gb]) && self.can_move(b, gb) {
            self.apply(b, gb);
            return true;
        }
        let Some(spot) = self.ranked_spots(b, o, path, keep, 1).pop() else {
            return false;
        };
        let (p, covered) = self.w.graph.add_position_touching(spot);
        self.covered.extend(covered);
        if !self.can_move(b, p) {
            return false;
        }
        self.apply(b, p);
        true
    }

    /// The `count` best free-space spots for `b`, reachable now and farther than
    /// `keep` from `path`, best first.
    fn ranked_spots(
        &mut self,
        b: usize,
        o: usize,
        path: &[Point],
        keep: f64,
        count: usize,
    ) -> Vec<Point> {
        let others = held_by_others(&self.at, b);
        let regions = self.w.graph.reachable_regions(self.at[b], &others);
        let r = self.radius();
        let here = self.w.graph.space.centres[self.at[b]];
        let occupied: Vec<Point> = others
            .iter()
            .map(|q| self.w.graph.space.centres[q])
            .collect();
        let pending = self.pending();
        let remaining: Vec<Point> = pending
            .iter()
            .filter(|&&j| j != b && j != o)
            .map(|&j| self.w.graph.space.centres[self.goals[j]])
            .collect();
        // Which other objects' ways pass through each region.
        let mut through: FxHashMap<RegionId, Vec<u32>> = FxHashMap::default();
        for &j in &pending {
            if j == b || j == o {
                continue;
            }
            if let Some(w) = &self.ways[j] {
                for &reg in &w.regions {
                    through.entry(reg).or_default().push(j as u32);
                }
            }
        }
        let mut scored: Vec<(f64, Point)> = Vec::new();
        for reg in regions {
            let area = self.w.graph.regions[reg as usize].area;
            let key = (reg, area.to_bits());
            let point = match self.w.spot_cache.get(&key) {
                Some(&p) => p,
                None => {
                    let p = self.w.graph.interior_point(reg);
                    self.w.spot_cache.insert(key, p);
                    p
                }
            };
            let Some(x) = point else { continue };
            if point_polyline_distance(x, path) <= keep
                || occupied.iter().any(|&c| discs_collide(c, x, r))
                || !self.w.graph.space.in_free_space(x)
            {
                continue;
            }
            let goals_hit = remaining
                .iter()
                .filter(|&&g| discs_collide(g, x, r))
                .count();
            // Ways through the spot's region or the regions around it (a disc
            // reaches about two regions away in a cluttered decomposition).
            let mut near: Vec<u32> = Vec::new();
            let adj = &self.w.graph.adjacency;
            let mut ring: Vec<RegionId> = vec![reg];
            ring.extend(adj[reg as usize].iter().copied());
            for &a in &adj[reg as usize] {
                ring.extend(adj[a as usize].iter().copied());
            }
            for q in ring {
                if let Some(js) = through.get(&q) {
                    near.extend(js.iter().copied());
                }
            }
            near.sort_unstable();
            near.dedup();
            let score = GOAL_PENALTY * goals_hit as f64
                + WAY_PENALTY * near.len() as f64
                + TRAVEL_PENALTY * here.dist(x) / r
                + self.jitter();
            scored.push((score, x));
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        scored.truncate(count);
        scored.into_iter().map(|(_, x)| x).collect()
    }
}

/// Whether the moves are valid on `graph` from `start`: every move has a walk
/// avoiding the positions the others hold at that time.
fn replay_ok(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    moves: &[(usize, PositionId)],
) -> bool {
    let mut at = start.to_vec();
    for &(o, to) in moves {
        let forbidden = held_by_others(&at, o);
        if forbidden.contains(to) || !dict.reachable(graph, at[o], to, &forbidden) {
            return false;
        }
        at[o] = to;
    }
    true
}

/// Drops detours: a move of an object that moves again later is removed (the
/// object waits where it was and its next move starts from there), along with
/// any move that then goes nowhere, whenever the plan stays valid. Repeats
/// until nothing more can be dropped.
fn shorten(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    mut moves: Vec<(usize, PositionId)>,
) -> Vec<(usize, PositionId)> {
    let without = |moves: &[(usize, PositionId)], k: usize| -> Vec<(usize, PositionId)> {
        let mut at = start.to_vec();
        let mut out = Vec::with_capacity(moves.len());
        for (i, &(o, to)) in moves.iter().enumerate() {
            if i == k || at[o] == to {
                continue;
            }
            at[o] = to;
            out.push((o, to));
        }
        out
    };
    let mut k = 0;
    while k < moves.len() {
        let o = moves[k].0;
        if moves[k + 1..].iter().any(|m| m.0 == o) {
            let trial = without(&moves, k);
            if replay_ok(graph, dict, start, &trial) {
                moves = trial;
                k = 0;
                continue;
            }
        }
        k += 1;
    }
    moves
}

/// A plan with exact paths.
struct Found {
    actions: Vec<Action>,
}

/// The anytime loop of one solve: runs until the lower bound, a proof that no
/// better plan exists among the exhaustive search's candidates, `patience`
/// runs without a better plan, `runs` runs, or a limit.
struct Anytime<'c> {
    cfg: &'c Lazy,
    ctx: &'c Context<'c>,
    base: &'c RegionGraph,
    limits: &'c Limits,
    goals: Vec<PositionId>,
    start: Vec<PositionId>,
    started: Instant,
    best: Option<Found>,
    first_plan_s: Option<f64>,
    final_plan_s: Option<f64>,
    first_run_s: Option<f64>,
    runs: u32,
    nodes: u64,
    failures: Vec<String>,
    optimal: bool,
}

impl Anytime<'_> {
    /// The limits of the next run: a share of the time for runs after the
    /// first, so that one long search does not take the budget of all the
    /// others, and what is left of the node budget.
    fn run_limits(&self) -> Limits {
        let mut limits = *self.limits;
        if let Some(first) = self.first_run_s {
            let share =
                Instant::now() + Duration::from_secs_f64((RUN_SHARE * first).max(MIN_RUN_S));
            limits.deadline = Some(limits.deadline.map_or(share, |d| d.min(share)));
        }
        limits.max_nodes = self.limits.max_nodes.map(|m| m.saturating_sub(self.nodes));
        limits
    }

    /// One run from a fresh copy of the graph of the instance's positions; the
    /// plan with exact paths, or why there is none. The first run is greedy
    /// (a fast first plan), the second uses the lookahead, later ones add noise
    /// with and without it in turn.
    fn one_run(&mut self, limits: &Limits) -> Result<Found, String> {
        let (noise, lookahead) = match self.runs {
            0 => (0.0, 1),
            1 => (0.0, self.cfg.lookahead),
            k if k % 2 == 0 => (self.cfg.noise, 1),
            _ => (self.cfg.noise, self.cfg.lookahead),
        };
        let mut world = World {
            graph: self.base.clone(),
            dict: PathDictionary::default(),
            spot_cache: FxHashMap::default(),
        };
        let n = self.goals.len();
        let mut run = Run {
            w: &mut world,
            cfg: self.cfg,
            goals: self.goals.clone(),
            at: self.start.clone(),
            moves: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(self.ctx.seed.wrapping_add(self.runs as u64)),
            noise,
            limits,
            lookahead,
            ways: (0..n).map(|_| None).collect(),
            dirty: PosSet::new(),
            covered: Vec::new(),
            nodes: 0,
        };
        let result = run.run();
        let moves = std::mem::take(&mut run.moves);
        self.nodes += run.nodes;
        self.ctx.progress.set_nodes(self.nodes);
        result.map_err(|e| format!("{e:?}"))?;
        let moves = shorten(&world.graph, &mut world.dict, &self.start, moves);
        realize_moves(&world.graph.space, self.start.clone(), &moves)
            .map(|actions| Found { actions })
            .map_err(|e| format!("no exact path: {e}"))
    }

    /// Keeps `found` when it is the best so far; whether it was.
    fn offer(&mut self, found: Found) -> bool {
        if self
            .best
            .as_ref()
            .is_some_and(|b| found.actions.len() >= b.actions.len())
        {
            return false;
        }
        let elapsed = self.started.elapsed().as_secs_f64();
        self.ctx.progress.offer_plan(found.actions.len());
        self.first_plan_s.get_or_insert(elapsed);
        self.final_plan_s = Some(elapsed);
        self.best = Some(found);
        true
    }

    fn search(&mut self) {
        let bound = self.ctx.lower_bound().actions;
        let moving = self
            .start
            .iter()
            .enumerate()
            .filter(|&(i, &p)| p == i)
            .count();
        let mut exact_tried = false;
        let mut stale = 0u32;
        while self.runs < self.cfg.runs && !self.limits.expired() {
            let limits = self.run_limits();
            if limits.max_nodes == Some(0) {
                break;
            }
            let t = Instant::now();
            let result = self.one_run(&limits);
            self.first_run_s.get_or_insert(t.elapsed().as_secs_f64());
            self.runs += 1;
            stale += 1;
            match result {
                Ok(found) => {
                    if self.offer(found) {
                        stale = 0;
                    }
                }
                Err(why) => self.failures.push(why),
            }
            let Some(best) = self.best.as_ref().map(|b| b.actions.len()) else {
                continue;
            };
            if best <= bound || stale >= self.cfg.patience {
                break;
            }
            // Once a plan exists, look for one with fewer extra actions among the
            // exhaustive search's candidates, on instances small enough for it:
            // its cost grows steeply with the objects and the extra actions.
            if !exact_tried && self.cfg.exact_nodes > 0 && moving <= self.cfg.exact_objects {
                exact_tried = true;
                let mut bounded = self.limits.capped(self.cfg.exact_nodes);
                // A share of the time left, so that the runs keep the rest.
                if let Some(d) = self.limits.deadline {
                    let share = d
                        .saturating_duration_since(Instant::now())
                        .mul_f64(EXACT_SHARE);
                    bounded.deadline = Some(Instant::now() + share);
                }
                if self.improve_exactly(best, moving, &bounded) {
                    break;
                }
            }
        }
        // On small instances the rest of the budget goes to the exhaustive search.
        if let Some(best) = self.best.as_ref().map(|b| b.actions.len())
            && best > bound
            && !self.optimal
            && self.cfg.exact_nodes > 0
            && moving <= self.cfg.exhaustive_objects
            && !self.limits.expired()
        {
            let mut rest = *self.limits;
            rest.max_nodes = rest.max_nodes.map(|m| m.saturating_sub(self.nodes));
            self.improve_exactly(best, moving, &rest);
        }
    }

    /// [`Lazy::improve_exactly`] within `limits`, keeping what it finds;
    /// whether the best plan is now known to be optimal among the candidates.
    fn improve_exactly(&mut self, best: usize, moving: usize, limits: &Limits) -> bool {
        let (better, optimal) = self.cfg.improve_exactly(self.ctx, best, moving, limits);
        if let Some(found) = better {
            self.offer(found);
        }
        self.optimal = optimal;
        optimal
    }

    fn outcome(self) -> Outcome {
        let limits = self.limits;
        let mut out = match self.best {
            Some(f) => Outcome {
                status: Status::Solved,
                actions: f.actions,
                stats: Default::default(),
            },
            None if limits.expired() => Outcome::unsolved(Status::Timeout),
            None if limits.max_nodes.is_some_and(|m| self.nodes >= m) => {
                Outcome::unsolved(Status::Exhausted).reason("node budget")
            }
            None => Outcome::unsolved(Status::Exhausted).reason(format!(
                "no run reached the goals ({})",
                self.failures.first().cloned().unwrap_or_default()
            )),
        };
        out.stats.first_plan_s = self.first_plan_s;
        out.stats.final_plan_s = self.final_plan_s;
        out.stat("runs", self.runs)
            .stat("optimal_among_candidates", self.optimal)
            .nodes(self.nodes)
    }
}

impl Planner for Lazy {
    fn name(&self) -> &'static str {
        "lazy"
    }

    fn specs(&self) -> Specs {
        Specs::NON_MONOTONE
    }

    fn config(&self) -> serde_json::Value {
        crate::planners::config_of(self)
    }

    fn buffers(&self) -> Option<BufferSettings> {
        Some(self.buffers)
    }

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        let started = Instant::now();
        let Some(base) = ctx.graph(limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let n = ctx.instance.n();
        let mut search = Anytime {
            cfg: self,
            ctx,
            base,
            limits,
            goals: (n..2 * n).collect(),
            start: super::start_arrangement(&base.space),
            started,
            best: None,
            first_plan_s: None,
            final_plan_s: None,
            first_run_s: None,
            runs: 0,
            nodes: 0,
            failures: Vec::new(),
            optimal: false,
        };
        search.search();
        search.outcome()
    }
}

impl Lazy {
    /// The exhaustive search for a plan with fewer actions than `best` (and at
    /// most [`Lazy::exact_extra`] extra actions) among the candidate positions
    /// of [`Lazy::buffers`], within `limits`: the better plan if found, and
    /// whether the answer is then optimal among those candidates (the search
    /// ran to completion).
    fn improve_exactly(
        &self,
        ctx: &Context,
        best: usize,
        moving: usize,
        limits: &Limits,
    ) -> (Option<Found>, bool) {
        let Some(bg) = ctx.buffered(self.buffers, limits) else {
            return (None, false);
        };
        let extra = (best - moving) as u32;
        let cap = extra.saturating_sub(1).min(self.exact_extra);
        let mut prob = Problem::new(ctx, &bg);
        match optimal::deepen(&mut prob, cap, limits) {
            // Iterative deepening: the first plan found has the fewest extra actions.
            (Ok(_), moves, _) => match realize_moves(&bg.graph.space, prob.start(), &moves) {
                Ok(actions) if actions.len() < best => (Some(Found { actions }), true),
                _ => (None, false),
            },
            // Completed: no plan with at most `cap` extra actions; the best is
            // optimal when that was one fewer than its own.
            (Err(false), _, _) => (None, cap + 1 == extra),
            (Err(true), _, _) => (None, false),
        }
    }
}
