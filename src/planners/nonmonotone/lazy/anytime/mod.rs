//! The anytime loop of one solve: runs, then the exhaustive search for fewer
//! actions, until the plan is known to be good enough or the work budget is
//! spent.
//!
//! The first run is greedy (a fast first plan), the second uses the lookahead,
//! later ones add noise with and without it in turn. Once a plan exists, on
//! instances with at most [`Lazy::exhaustive_objects`] objects away from their
//! goals, the exhaustive search (that of `optimal`) over the candidate positions of
//! [`Lazy::buffers`] looks for a plan with fewer extra actions (a capped
//! attempt, descending: first one action fewer than the best plan, then fewer
//! than the plan it found); on instances with at most
//! [`Lazy::final_exhaustive_objects`] such objects it may go on with more
//! nodes when the runs stop. The loop
//! stops at the lower bound (the plan is then optimal), when the exhaustive
//! search proves that no plan with fewer actions exists among its candidates,
//! after [`Lazy::patience`] runs without a better plan, after [`Lazy::runs`]
//! runs, at the node budget or at the deadline. When the first runs reach no
//! plan, the plan through a lattice of slots ([`lattice`], for tables packed
//! near their limit) is made once; it is kept only for want of a better one,
//! and the loop goes on as though there were none until a run reaches the
//! goals.
//!
//! Every budget that steers the loop counts nodes (see [`Run::nodes`] and the
//! exhaustive search's nodes): a run after the first may make [`RUN_SHARE`]
//! times the first run's nodes. The deadline only ends the solve, so the same
//! instance and seed give the same plan whenever the deadline is not what
//! stopped it.

mod deeper;
mod improve;
mod runs;
#[cfg(test)]
mod tests;

use super::Lazy;
use super::guide::Parkers;
use super::reinsert::Moves;
use super::run::{Stuck, World};
use crate::bitset::ObjSet;
use crate::instance::PositionId;
use crate::plan::{Action, Status};
use crate::planners::bounds::{self, LowerBound};
use crate::planners::nonmonotone::buffers::BufferedGraph;
use crate::planners::nonmonotone::exhaustive;
use crate::planners::nonmonotone::lattice;
use crate::planners::nonmonotone::start_arrangement;
use crate::planners::{Context, Limits, Outcome, realize_moves_with, straight_plan};
use crate::regions::{RealizeError, RegionGraph};
use std::rc::Rc;
use std::time::Instant;

/// A run after the first may make this many times the first run's nodes ...
const RUN_SHARE: u64 = 5;
/// ... and at least this many: on small tables the first run is a few dozen
/// nodes, and a run that backtracks needs room.
const MIN_RUN_NODES: u64 = 2_000;

/// Runs made before the exhaustive search starts: the greedy one and the one
/// with the lookahead.
const FIRST_RUNS: u32 = 2;
/// Runs made before the exhaustive search starts on a table of shapes.
const SHAPED_FIRST_RUNS: u32 = 8;
/// Objects away from their goals from which ruin and recreate starts right
/// after the greedy run instead of after [`FIRST_RUNS`] runs. On the public
/// 200-object tables the run with the lookahead took 16 s for a plan no shorter
/// once improved, and ruin and recreate gains more in that time (mean gap 46.6
/// against 50.8); on 50-object tables the lookahead's plan is the better start
/// (generated tables: 14.6 against 15.9).
const RECREATE_EARLY_OBJECTS: usize = 120;

/// A plan with exact paths.
struct Found {
    actions: Vec<Action>,
}

/// Why a run gave no plan.
#[derive(Debug)]
enum Failure {
    /// The run got stuck.
    Stuck(Stuck),
    /// The run's moves had no exact path.
    NoExactPath(RealizeError),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Stuck(s) => s.fmt(f),
            Failure::NoExactPath(e) => write!(f, "no exact path: {e}"),
        }
    }
}

/// Why the loop stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stop {
    /// The plan meets the lower bound: it is optimal.
    LowerBound,
    /// The exhaustive search proved that no plan with fewer actions exists
    /// among its candidates.
    OptimalAmongCandidates,
    /// [`Lazy::patience`] runs in a row found no better plan, and then
    /// [`Lazy::recreate_patience`] tries of ruin and recreate.
    Patience,
    /// [`Lazy::runs`] runs were made.
    Runs,
    /// The node budget was spent.
    NodeBudget,
    /// The deadline passed.
    Deadline,
}

impl Stop {
    fn as_str(self) -> &'static str {
        match self {
            Stop::LowerBound => "the plan meets the lower bound",
            Stop::OptimalAmongCandidates => "no plan with fewer actions among the candidate spots",
            Stop::Patience => {
                "no better plan in the last runs, nor in the last tries of ruin and recreate"
            }
            Stop::Runs => "every run was made",
            Stop::NodeBudget => "the node budget was spent",
            Stop::Deadline => "the time limit was reached",
        }
    }
}

/// The state of the loop from one round to the next.
struct Round {
    /// Objects away from their goals at the start.
    moving: usize,
    /// The in-plane bound, once the first plan is out.
    bound: Option<usize>,
    /// Runs after which ruin and recreate starts.
    recreate_after: u32,
    exhaustive_tried: bool,
    final_tried: bool,
    lattice_tried: bool,
    /// Runs since the best plan last improved.
    stale: u32,
    /// Whether the best plan has not been through ruin and recreate yet.
    fresh: bool,
}

/// The anytime search of one solve.
pub(super) struct Anytime<'c> {
    cfg: &'c Lazy,
    ctx: &'c Context<'c>,
    /// The graph of the instance's positions, which every run's world starts
    /// from.
    base: Rc<RegionGraph>,
    limits: &'c Limits,
    goals: Vec<PositionId>,
    start: Vec<PositionId>,
    started: Instant,
    best: Option<Found>,
    /// The decisions of the best plan and the world they were made in.
    best_plan: Option<(Moves, World)>,
    first_plan_s: Option<f64>,
    final_plan_s: Option<f64>,
    first_run_nodes: Option<u64>,
    runs: u32,
    /// Nodes of every run and every exhaustive search so far.
    nodes: u64,
    failures: Vec<Failure>,
    optimal: bool,
    stop: Option<Stop>,
    /// The graph of the exhaustive search, once it ran.
    buffered: Option<Rc<BufferedGraph>>,
    /// What the exhaustive searches proved so far, on [`Anytime::buffered`]:
    /// the next one resumes from there.
    memo: exhaustive::Memo,
    /// The objects that park in the plans of the best length, for the
    /// exhaustive search's guide.
    parkers: Parkers,
    /// Whether the best plan is the lattice's and no run has reached the
    /// goals.
    from_lattice: bool,
    /// The objects left away from their goals where the runs that failed
    /// got stuck: later runs bring them home first, while their ways are
    /// still open (an object the greedy order leaves for late can be walled
    /// in by the others at their goals).
    urgent: ObjSet,
    /// The lower bounds, once computed.
    overhand: Option<LowerBound>,
    plane: Option<LowerBound>,
}

impl<'c> Anytime<'c> {
    /// The search of the context's instance; `None` if the deadline passes
    /// while the region graph is built.
    pub fn new(cfg: &'c Lazy, ctx: &'c Context<'c>, limits: &'c Limits) -> Option<Self> {
        let started = Instant::now();
        let base = ctx.graph(limits)?;
        Some(Anytime {
            cfg,
            ctx,
            base: Rc::new(base.clone()),
            limits,
            goals: ctx.instance.goal_ids().collect(),
            start: start_arrangement(base.space()),
            started,
            best: None,
            best_plan: None,
            first_plan_s: None,
            final_plan_s: None,
            first_run_nodes: None,
            runs: 0,
            nodes: 0,
            failures: Vec::new(),
            optimal: false,
            stop: None,
            buffered: None,
            memo: exhaustive::Memo::default(),
            parkers: Parkers::default(),
            from_lattice: false,
            urgent: ObjSet::new(),
            overhand: None,
            plane: None,
        })
    }

    /// The plan `moves` of `world` with exact paths, or why there is none.
    fn realize(&self, world: &mut World, moves: &Moves) -> Result<Found, Failure> {
        realize_moves_with(
            &world.graph,
            self.start.clone(),
            moves,
            &mut world.paths,
            self.limits,
        )
        .map(|actions| Found { actions })
        .map_err(Failure::NoExactPath)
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
        self.from_lattice = false;
        self.ctx.progress.offer_plan(found.actions.len());
        if self.first_plan_s.is_none() {
            // The overhand bound costs milliseconds: taken with the first
            // plan, it is reported even when improving that plan takes the
            // rest of the time (tables of a thousand objects).
            self.overhand();
        }
        self.first_plan_s.get_or_insert(elapsed);
        self.final_plan_s = Some(elapsed);
        self.best = Some(found);
        true
    }

    fn best_len(&self) -> Option<usize> {
        self.best.as_ref().map(|b| b.actions.len())
    }

    /// Why the loop must stop now, if it must.
    fn limit_reached(&self) -> Option<Stop> {
        if self.limits.expired() {
            Some(Stop::Deadline)
        } else if self.limits.max_nodes.is_some_and(|m| self.nodes >= m) {
            Some(Stop::NodeBudget)
        } else {
            None
        }
    }

    /// The overhand bound, computed once (and kept, to be reported, when
    /// the deadline did not cut it short).
    fn overhand(&mut self) -> LowerBound {
        if let Some(b) = self.overhand {
            return b;
        }
        let b = bounds::lower_bound_within(self.ctx.instance, self.limits);
        if !self.limits.expired() {
            self.overhand = Some(b);
        }
        b
    }

    /// The in-plane bound within what is left of the limits (computed once),
    /// or the overhand one where they stop it first (weaker, as valid).
    fn bound(&mut self) -> LowerBound {
        if let Some(b) = self.plane {
            return b;
        }
        // The overhand bound first: cheap, and reported beside the other.
        self.overhand();
        let limits = self.limits.after(self.nodes);
        match bounds::plane_bound(self.ctx, &limits) {
            Some(b) => *self.plane.insert(b),
            None => self.overhand(),
        }
    }

    /// Objects away from their goals at the start.
    fn moving(&self) -> usize {
        self.start
            .iter()
            .zip(&self.goals)
            .filter(|(a, g)| a != g)
            .count()
    }

    /// The loop (see the module doc).
    pub fn search(&mut self) {
        if self.straight_first() {
            return;
        }
        let moving = self.moving();
        let mut round = Round {
            moving,
            bound: None,
            recreate_after: if moving >= RECREATE_EARLY_OBJECTS {
                1
            } else {
                FIRST_RUNS
            },
            exhaustive_tried: false,
            final_tried: false,
            lattice_tried: false,
            stale: 0,
            fresh: false,
        };
        let stop = loop {
            if let Some(stop) = self.step(&mut round) {
                break stop;
            }
        };
        self.stop = Some(self.last_search(stop, moving));
    }

    /// Straight moves checked exactly: they find the passages exactly one
    /// disc wide that the decomposition loses, and when they take every
    /// object home the plan meets the lower bound (the loop then ends before
    /// it begins: `true`).
    fn straight_first(&mut self) -> bool {
        let Some(actions) = straight_plan(self.ctx.instance) else {
            return false;
        };
        let len = actions.len();
        self.offer(Found { actions });
        if len <= self.overhand().actions {
            self.stop = Some(Stop::LowerBound);
            return true;
        }
        false
    }

    /// One round of the loop: a run, its plan improved and kept when better,
    /// then what the plans so far call for. Why the loop stops, when it does.
    fn step(&mut self, round: &mut Round) -> Option<Stop> {
        if let Some(stop) = self.limit_reached() {
            return Some(stop);
        }
        if self.runs >= self.cfg.runs && !self.limits.keep_improving {
            return Some(Stop::Runs);
        }
        self.make_run(round);
        match self.best_len().filter(|_| !self.from_lattice) {
            None => self.without_plan(round),
            Some(best) => self.with_plan(round, best),
        }
    }

    /// No run reached the goals yet. On a table packed near its limit, the
    /// lattice's plans (once, the shorter kept): a first plan, kept only for
    /// want of a better one (the loop goes on as before it). On instances small enough, the
    /// exhaustive search over the candidates may (once, with its first
    /// budget), as for fewer actions in [`Anytime::with_plan`]; a proof that
    /// none of them has a plan within its extra actions says nothing of the
    /// lattice's.
    fn without_plan(&mut self, round: &mut Round) -> Option<Stop> {
        if !round.lattice_tried && self.runs >= FIRST_RUNS && self.cfg.lattice_nodes > 0 {
            round.lattice_tried = true;
            // Through the lattice first (it fails less often and sooner),
            // offered as soon as it is found and again once shortened; then
            // the direct plan, kept when shorter.
            let limits = self.limits.after(self.nodes);
            let (inst, nodes) = (self.ctx.instance, self.cfg.lattice_nodes);
            let found = lattice::plan(inst, &limits, nodes, &mut |actions| {
                self.from_lattice = self.offer(Found { actions });
            });
            self.keep_lattice(found);
            let limits = self.limits.after(self.nodes);
            self.keep_lattice(lattice::direct_plan(inst, &limits, nodes));
        }
        if self.exhaustive_due(round) {
            round.exhaustive_tried = true;
            let unsolved = round.moving + self.cfg.exhaustive_extra as usize + 1;
            let found = self.exhaustive(unsolved, round.moving, self.cfg.exhaustive_nodes);
            if found && self.best.is_some() && !self.from_lattice {
                return Some(Stop::OptimalAmongCandidates);
            }
            self.optimal = false;
        }
        None
    }

    /// Counts a lattice search's states and keeps its plan when shorter
    /// than the best (marked as the lattice's).
    fn keep_lattice(&mut self, (actions, spent): (Option<Vec<Action>>, u64)) {
        self.nodes += spent;
        self.ctx.progress.set_nodes(self.nodes);
        if let Some(actions) = actions
            && self.offer(Found { actions })
        {
            self.from_lattice = true;
        }
    }

    /// A run has reached the goals: stop at the bound; ruin and recreate on
    /// each new best plan once the first runs are made (on large tables, the
    /// greedy one only); the exhaustive search for fewer extra actions on
    /// instances small enough for it (its cost grows steeply with the objects
    /// and the extra actions); the patience.
    fn with_plan(&mut self, round: &mut Round, best: usize) -> Option<Stop> {
        // The in-plane bound costs an outer decomposition: it is computed
        // once the first plan is out.
        let bound = match round.bound {
            Some(b) => b,
            None => *round.bound.insert(self.bound().actions),
        };
        if best <= bound {
            return Some(Stop::LowerBound);
        }
        if round.fresh && self.runs >= round.recreate_after {
            round.fresh = false;
            self.recreate(bound);
            if self.best_len().is_some_and(|b| b <= bound) {
                return Some(Stop::LowerBound);
            }
            if let Some(stop) = self.limit_reached() {
                return Some(stop);
            }
        }
        let best = self.best_len().unwrap_or(best);
        if self.exhaustive_due(round) {
            round.exhaustive_tried = true;
            if self.exhaustive(best, round.moving, self.cfg.exhaustive_nodes) {
                return Some(Stop::OptimalAmongCandidates);
            }
        }
        if round.stale >= self.cfg.patience {
            if !self.limits.keep_improving {
                return Some(Stop::Patience);
            }
            // Asked to keep improving: once the runs stop paying, the
            // exhaustive search gets all that is left (once, on small
            // instances), then more runs.
            if !round.final_tried && round.moving <= self.cfg.final_exhaustive_objects {
                round.final_tried = true;
                if self.exhaustive(best, round.moving, u64::MAX) {
                    return Some(Stop::OptimalAmongCandidates);
                }
            }
            round.stale = 0;
        }
        None
    }

    /// Whether the first capped exhaustive search is due now.
    fn exhaustive_due(&self, round: &Round) -> bool {
        // On a table of shapes the search's graph holds every candidate in
        // every class of outline and orientation, seconds to build: runs,
        // which often succeed where the first two did not, come first.
        let first = if self.ctx.instance.is_shaped() {
            SHAPED_FIRST_RUNS
        } else {
            FIRST_RUNS
        };
        !round.exhaustive_tried
            && self.runs >= first
            && self.cfg.exhaustive_nodes > 0
            && round.moving <= self.cfg.exhaustive_objects
    }

    /// On small instances, once the runs stop, the exhaustive search goes on
    /// with more nodes from what it proved (its memo): why the solve stops.
    fn last_search(&mut self, stop: Stop, moving: usize) -> Stop {
        match self.best_len() {
            Some(best)
                if matches!(stop, Stop::Patience | Stop::Runs)
                    && self.cfg.final_exhaustive_nodes > 0
                    && moving <= self.cfg.final_exhaustive_objects =>
            {
                if self.exhaustive(best, moving, self.cfg.final_exhaustive_nodes) {
                    Stop::OptimalAmongCandidates
                } else {
                    self.limit_reached().unwrap_or(stop)
                }
            }
            _ => stop,
        }
    }

    /// The solve's outcome.
    pub fn outcome(self) -> Outcome {
        let stop = self.stop.unwrap_or(Stop::Runs);
        let mut out = match self.best {
            Some(f) => Outcome {
                status: Status::Solved,
                actions: f.actions,
                stats: Default::default(),
            },
            None if stop == Stop::Deadline => Outcome::unsolved(Status::Timeout),
            None if stop == Stop::NodeBudget => {
                Outcome::unsolved(Status::Exhausted).reason("node budget")
            }
            None => Outcome::unsolved(Status::Exhausted).reason(format!(
                "no run reached the goals ({}){}",
                self.failures
                    .first()
                    .map_or_else(String::new, |f| f.to_string()),
                lattice::not_for(self.ctx.instance)
                    .map_or_else(String::new, |why| format!("; {why}"))
            )),
        };
        if let Some(bg) = &self.buffered {
            out = out.on_graph(bg);
        }
        out.stats.first_plan_s = self.first_plan_s;
        out.stats.final_plan_s = self.final_plan_s;
        out.stats.lower_bound = self.overhand.map(|b| b.actions);
        out.stats.plane_lower_bound = self.plane.map(|b| b.actions);
        out.stat("runs", self.runs)
            .stat("lattice_plan", self.from_lattice)
            .stat("optimal_among_candidates", self.optimal)
            .stat("stopped", stop.as_str())
            .nodes(self.nodes)
    }
}
