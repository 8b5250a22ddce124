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

mod steps;
#[cfg(test)]
pub(super) mod tests;

use super::Lazy;
use super::parking::SpotCache;
use super::ways::Ways;
use crate::bitset::{ObjSet, PosSet};
use crate::instance::PositionId;
use crate::planners::dictionary::PathDictionary;
use crate::planners::{Limits, PathCache};
use crate::regions::RegionGraph;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::rc::Rc;

/// States of a monotone-finish attempt per pending object (capped by
/// [`Lazy::finish_nodes`]): enough to go straight down when the pruning's
/// order is right; a deeper search per step costs more than the steps it saves.
const FINISH_STATES_PER_OBJECT: u64 = 4;
/// After a monotone finish fails, the next is tried once the objects away
/// from their goals have dropped to this share: each attempt costs a DFS_DP
/// with its precedence analysis, and one that fails seldom succeeds a step
/// later.
const FINISH_BACKOFF: f64 = 0.9;
/// The share after an attempt that ran out of states rather than proving
/// that no monotone finish exists: such an attempt costs a precedence
/// analysis over every pending object per state (seconds on a 200-object
/// table), and on the public tables one succeeded only with two objects left.
const EXHAUSTED_FINISH_BACKOFF: f64 = 0.5;
/// Past the run's start, no monotone finish is tried (unless a step is given
/// up) while more objects than this are away from their goals: each state
/// of the attempt analyses the orderings of all of them, and on the public
/// tables of density 0.3 to 0.5 none with more than two objects left
/// succeeded, while one with 174 left took 1.5 s on a 200-object table.
const FINISH_MAX_PENDING: usize = 64;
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
/// Steps taken back in a run at most [`Lazy::backtracks`], and at most this
/// many over the objects away from their goals at the start (but at least
/// [`MIN_BACKTRACKS`]): a step costs more the more objects there are, and
/// on a 200-object table of density 0.4 the greedy run's first dead end, one
/// object walled in by others at their goals, came 300 steps after the step
/// that could have spared it, while each step taken back tried spots for
/// seconds. The next run brings those objects home first
/// ([`Run::stuck_with`]). On TRLB tables of density 0.4 (50 to 150 objects)
/// and 0.5 (20), 400 solved all that 2,000 did, one of 100 objects more.
const BACKTRACK_OBJECT_STEPS: usize = 400;
const MIN_BACKTRACKS: usize = 4;
/// When the graph passes that size, it is grown again from the instance's
/// positions with only the spots the run's moves use ([`Run::regrow`]): the
/// spots tried and given up, or used by moves taken back since, only cut
/// regions. The run goes on when that leaves at most this share of the cap.
const REGROWN_SHARE: f64 = 0.75;
/// Times the graph may be grown again with no more objects at their goals
/// than at the last time: on tables of large bodies (eight tetrominoes) a
/// run tries a hundred spots for one object, each cutting every layer, and
/// passed the cap before the object was home; without a bound, a run that
/// only tries spots would grow its graph again for ever.
const IDLE_REGROWS: usize = 4;

/// One run's world: the region graph with the spots chosen so far, and what
/// is known about its walks.
pub(super) struct World {
    /// The region graph of the instance's positions and the spots added.
    pub graph: RegionGraph,
    /// The graph of the instance's positions it started from.
    base: Rc<RegionGraph>,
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
        World::on(Rc::new(base.clone()))
    }

    /// A world over a copy of `base`, which it shares (for
    /// [`Run::regrow`]) with the other worlds made on it.
    pub fn on(base: Rc<RegionGraph>) -> Self {
        World {
            graph: (*base).clone(),
            dict: PathDictionary::default(),
            spots: SpotCache::default(),
            max_regions: MAX_GRAPH_GROWTH * base.len() + SPARE_REGIONS,
            paths: PathCache::default(),
            base,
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
    pub limits: &'w Limits,
    /// Work done: arrangements made (moves applied, those taken back
    /// included) and states of the monotone-finish attempts.
    pub nodes: u64,
    /// The next monotone finish is tried once at most this many objects are
    /// away from their goals (see [`FINISH_BACKOFF`]).
    finish_at: usize,
    /// Objects at their goals when the graph was last grown again, if it
    /// was, and how many times it was grown again since more came home.
    regrown_home: Option<(usize, usize)>,
    /// Objects brought home before any other whose way is known (see
    /// [`Run::stuck_with`]).
    pub urgent: ObjSet,
    /// The objects away from their goals where the run first found no
    /// option for a step (its deepest point, as a rule), if it did.
    pub stuck_with: Option<Vec<usize>>,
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
        // Ways through positions just left stay on discs only (see `Ways`).
        let keep_cheaper = world.graph.space().shaped.is_none();
        Run {
            w: world,
            cfg,
            goals,
            at: start,
            moves: Vec::new(),
            ways: Ways::new(n, keep_cheaper),
            rng: ChaCha8Rng::seed_from_u64(style.seed),
            noise: style.noise,
            lookahead: style.lookahead,
            limits,
            nodes: 0,
            finish_at: usize::MAX,
            regrown_home: None,
            urgent: ObjSet::new(),
            stuck_with: None,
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
                self.ways.free(was);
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
        debug_assert!(self.w.graph.is_whole(), "a spot is still partly added");
        let pending = self.pending();
        self.ways
            .refresh(&self.w.graph, &self.at, &self.goals, &pending, self.limits);
    }

    fn check_limits(&mut self) -> Result<(), Stuck> {
        debug_assert!(self.w.graph.is_whole(), "a spot is still partly added");
        if self.limits.expired() {
            Err(Stuck::Limit)
        } else if self.limits.over_budget(self.nodes as usize) {
            Err(Stuck::Budget)
        } else if self.w.graph.len() > self.w.max_regions && !self.regrow()? {
            Err(Stuck::GraphTooLarge)
        } else {
            Ok(())
        }
    }

    /// Grows the world's graph again from the instance's positions with only
    /// the spots where objects stand or that the moves so far use (see
    /// [`RegionGraph::regrown`]; every position keeps its id, the others get
    /// no region), and forgets what was known of the walks and ways of the
    /// old one. Whether the graph is then well within its cap (at most
    /// [`REGROWN_SHARE`] of it). Not (`false`) when it was grown again
    /// [`IDLE_REGROWS`] times since more objects came home: a run that only
    /// tries spots and makes no progress would grow its graph past the cap
    /// for ever.
    ///
    /// # Errors
    /// [`Stuck::Limit`] when the deadline passes while the spots are cut
    /// again (the graph is then left as it was).
    fn regrow(&mut self) -> Result<bool, Stuck> {
        let home = self.n() - self.pending().len();
        let (most, idle) = match self.regrown_home {
            Some((last, idle)) if home <= last => (last, idle + 1),
            _ => (home, 0),
        };
        if idle > IDLE_REGROWS {
            return Ok(false);
        }
        self.regrown_home = Some((most, idle));
        let mut used = PosSet::new();
        for &p in &self.at {
            used.insert(p);
        }
        for m in &self.moves {
            used.insert(m.from);
            used.insert(m.to);
        }
        self.w.graph = self
            .w
            .graph
            .regrown(&self.w.base, |p| used.contains(p), self.limits)
            .ok_or(Stuck::Limit)?;
        self.w.dict = PathDictionary::default();
        self.w.spots = SpotCache::default();
        self.ways.forget_all();
        Ok(self.w.graph.len() as f64 <= REGROWN_SHARE * self.w.max_regions as f64)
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
        let mut backtracks = self
            .cfg
            .backtracks
            .min((BACKTRACK_OBJECT_STEPS / self.pending().len().max(1)).max(MIN_BACKTRACKS) as u32);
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
                    if self.stuck_with.is_none() {
                        self.stuck_with = Some(self.pending());
                    }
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
}
