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

use super::Lazy;
use super::guide::{Parkers, detouring};
use super::reinsert::{Moves, plan_around, reinsert};
use super::run::{Run, Stuck, Style, World};
use super::shorten::{replay_ok, shorten};
use crate::instance::PositionId;
use crate::plan::{Action, Status};
use crate::planners::bounds::{self, LowerBound};
use crate::planners::nonmonotone::buffers::BufferedGraph;
use crate::planners::nonmonotone::exhaustive::{self, Deepening};
use crate::planners::nonmonotone::lattice;
use crate::planners::nonmonotone::{Problem, start_arrangement};
use crate::planners::{Context, Limits, Outcome, realize_moves, realize_moves_with, straight_plan};
use crate::regions::{RealizeError, RegionGraph};
use rand::seq::{IndexedRandom, SliceRandom};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::rc::Rc;
use std::time::Instant;

/// A run after the first may make this many times the first run's nodes ...
const RUN_SHARE: u64 = 5;
/// ... and at least this many: on small tables the first run is a few dozen
/// nodes, and a run that backtracks needs room.
const MIN_RUN_NODES: u64 = 2_000;

/// Mixed into the solve's seed for the choices of ruin and recreate.
const RECREATE_STREAM: u64 = 0x5EED_0F7E_C7EA_7E00;
/// Runs made before the exhaustive search starts: the greedy one and the one
/// with the lookahead.
const FIRST_RUNS: u32 = 2;
/// Objects away from their goals from which ruin and recreate starts right
/// after the greedy run instead of after [`FIRST_RUNS`] runs. On the public
/// 200-object tables the run with the lookahead took 16 s for a plan no shorter
/// once improved, and ruin and recreate gains more in that time (mean gap 46.6
/// against 50.8); on 50-object tables the lookahead's plan is the better start
/// (generated tables: 14.6 against 15.9).
const RECREATE_EARLY_OBJECTS: usize = 120;
/// Moves before and after a pivot's move whose objects are taken out with it.
const RUIN_WINDOW: usize = 3;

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

/// The anytime search of one solve.
pub(super) struct Anytime<'c> {
    cfg: &'c Lazy,
    ctx: &'c Context<'c>,
    base: &'c RegionGraph,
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
            base,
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
            overhand: None,
            plane: None,
        })
    }

    /// The limits of the next run: what is left of the node budget, and for
    /// runs after the first a share of the first run's nodes, so that one long
    /// search does not take the budget of all the others.
    fn run_limits(&self) -> Limits {
        let limits = self.limits.after(self.nodes);
        match self.first_run_nodes {
            Some(first) => limits.capped((RUN_SHARE * first).max(MIN_RUN_NODES)),
            None => limits,
        }
    }

    /// How the next run chooses: the first greedy (a fast first plan), the
    /// second with the lookahead, later ones with noise, with and without it.
    fn style(&self) -> Style {
        let (noise, lookahead) = match self.runs {
            0 => (0.0, 1),
            1 => (0.0, self.cfg.lookahead),
            k if k % 2 == 0 => (self.cfg.noise, 1),
            _ => (self.cfg.noise, self.cfg.lookahead),
        };
        Style {
            noise,
            lookahead,
            seed: self.ctx.seed.wrapping_add(self.runs as u64),
        }
    }

    /// One run from a fresh copy of the graph of the instance's positions: its
    /// shortened plan and the world it was made in, or why there is none.
    fn one_run(&mut self, limits: &Limits) -> Result<(Moves, World), Failure> {
        let mut world = World::new(self.base);
        let mut run = Run::new(
            &mut world,
            self.cfg,
            self.start.clone(),
            self.goals.clone(),
            self.style(),
            limits,
        );
        let result = run.run();
        let moves = run.decisions();
        let nodes = run.nodes;
        self.nodes += nodes;
        self.first_run_nodes.get_or_insert(nodes);
        self.ctx.progress.set_nodes(self.nodes);
        result.map_err(Failure::Stuck)?;
        let moves = shorten(&world.graph, &mut world.dict, &self.start, moves);
        Ok((moves, world))
    }

    /// Improves a run's plan as a whole: every object that moves more than once
    /// (or at all, when it starts at its goal) is reinserted, most moves first
    /// (see [`reinsert`]), and the plan shortened again, until a pass over them
    /// gains nothing or the node budget runs out. Each reinsertion counts one
    /// node per move of the others.
    fn improve(&mut self, world: &mut World, mut moves: Moves) -> Moves {
        loop {
            let (count, mut objects) = self.detouring(&moves);
            objects.sort_by_key(|&o| (std::cmp::Reverse(count[o]), o));
            let mut gained = false;
            for b in objects {
                let limits = self.limits.after(self.nodes);
                if limits.expired() || limits.over_budget(moves.len()) {
                    return moves;
                }
                let mut work = 0;
                let better = reinsert(
                    &world.graph,
                    &mut world.dict,
                    &self.start,
                    &self.goals,
                    &moves,
                    b,
                    &mut work,
                );
                self.nodes += (moves.len() + 1) as u64;
                self.ctx.progress.set_nodes(self.nodes);
                if let Some(better) = better {
                    moves = shorten(&world.graph, &mut world.dict, &self.start, better);
                    gained = true;
                }
            }
            if !gained {
                return moves;
            }
        }
    }

    /// Ruin and recreate on the best plan: a few objects that interact (one
    /// that moves more than once, and some of those that move just before or
    /// after its moves) are taken out and inserted again one by one, each with
    /// its fewest moves around the rest (see [`plan_around`]); the result is
    /// kept when it has no more actions than the plan (a plan with as many
    /// lets the search move on). Stops after [`Lazy::recreate_patience`] tries
    /// in a row without a better plan, at the bound, or at a limit.
    fn recreate(&mut self, bound: usize) {
        let Some((mut moves, mut world)) = self.best_plan.take() else {
            return;
        };
        let mut rng = ChaCha8Rng::seed_from_u64(self.ctx.seed ^ RECREATE_STREAM);
        let mut fails = 0;
        while fails < self.cfg.recreate_patience && moves.len() > bound {
            if self.limit_reached().is_some() {
                break;
            }
            let (count, pivots) = self.detouring(&moves);
            let Some(&pivot) = pivots.choose(&mut rng) else {
                break;
            };
            // Objects that move around the pivot's moves.
            let mut near: Vec<usize> = Vec::new();
            for (k, &(o, _)) in moves.iter().enumerate() {
                if o != pivot {
                    continue;
                }
                let (lo, hi) = (
                    k.saturating_sub(RUIN_WINDOW),
                    (k + RUIN_WINDOW + 1).min(moves.len()),
                );
                near.extend(moves[lo..hi].iter().map(|m| m.0).filter(|&j| j != pivot));
            }
            near.sort_unstable();
            near.dedup();
            near.shuffle(&mut rng);
            let size = rng.random_range(2..=self.cfg.ruin_size.max(2));
            near.truncate(size - 1);
            let mut removed = near;
            removed.push(pivot);
            removed.shuffle(&mut rng);
            let mut plan: Moves = moves
                .iter()
                .copied()
                .filter(|m| !removed.contains(&m.0))
                .collect();
            let mut rebuilt = true;
            for k in 0..removed.len() {
                let mut work = 0;
                self.nodes += (plan.len() + 1) as u64;
                match plan_around(
                    &world.graph,
                    &mut world.dict,
                    &self.start,
                    &self.goals,
                    &plan,
                    removed[k],
                    &removed[k + 1..],
                    // At most one move more than before for each: a plan that
                    // needs more is not kept anyway.
                    count[removed[k]] + 2,
                    &mut work,
                ) {
                    Some(p) => plan = p,
                    None => {
                        rebuilt = false;
                        break;
                    }
                }
            }
            self.ctx.progress.set_nodes(self.nodes);
            if !rebuilt {
                fails += 1;
                continue;
            }
            let plan = shorten(&world.graph, &mut world.dict, &self.start, plan);
            if plan.len() > moves.len()
                || !replay_ok(&world.graph, &mut world.dict, &self.start, &plan)
            {
                fails += 1;
                continue;
            }
            if plan.len() == moves.len() {
                fails += 1;
                self.count_parkers(&plan, false);
                moves = plan;
                continue;
            }
            match self.realize(&mut world, &plan) {
                Ok(found) => {
                    self.offer(found);
                    self.count_parkers(&plan, true);
                    moves = plan;
                    fails = 0;
                }
                Err(_) => fails += 1,
            }
        }
        self.best_plan = Some((moves, world));
    }

    /// How many times each object moves in `moves`, and the objects that move
    /// more than they must (see [`detouring`]).
    fn detouring(&self, moves: &Moves) -> (Vec<usize>, Vec<usize>) {
        detouring(moves.iter().map(|m| m.0), &self.start, &self.goals)
    }

    /// Counts the objects that park in `moves`, a plan of the best length
    /// (`shorter`: shorter than the plans counted before).
    fn count_parkers(&mut self, moves: &Moves, shorter: bool) {
        let (_, objects) = self.detouring(moves);
        self.parkers.count(&objects, self.goals.len(), shorter);
    }

    /// The plan `moves` of `world` with exact paths, or why there is none.
    fn realize(&self, world: &mut World, moves: &Moves) -> Result<Found, Failure> {
        realize_moves_with(&world.graph, self.start.clone(), moves, &mut world.paths)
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
        let limits = self.limits.after(self.nodes);
        match bounds::plane_bound(self.ctx, &limits) {
            Some(b) => *self.plane.insert(b),
            None => self.overhand(),
        }
    }

    /// The loop (see the module doc).
    pub fn search(&mut self) {
        // Straight moves checked exactly: they find the passages exactly one
        // disc wide that the decomposition loses, and when they take every
        // object home the plan meets the lower bound.
        if let Some(actions) = straight_plan(self.ctx.instance) {
            let len = actions.len();
            self.offer(Found { actions });
            if len <= self.overhand().actions {
                self.stop = Some(Stop::LowerBound);
                return;
            }
        }
        // The in-plane bound costs an outer decomposition: it is computed once
        // the first plan is out.
        let mut bound = usize::MAX;
        let moving = self.goals.len()
            - self
                .start
                .iter()
                .zip(&self.goals)
                .filter(|(a, g)| a == g)
                .count();
        let recreate_after = if moving >= RECREATE_EARLY_OBJECTS {
            1
        } else {
            FIRST_RUNS
        };
        let keep_improving = self.limits.keep_improving;
        let (mut exhaustive_tried, mut final_tried) = (false, false);
        let mut lattice_tried = false;
        let (mut stale, mut fresh) = (0u32, false);
        let stop = loop {
            if let Some(stop) = self.limit_reached() {
                break stop;
            }
            if self.runs >= self.cfg.runs && !keep_improving {
                break Stop::Runs;
            }
            let limits = self.run_limits();
            let result = self.one_run(&limits);
            self.runs += 1;
            stale += 1;
            match result {
                Ok((moves, mut world)) => {
                    // The first plan as it comes, for a fast first answer.
                    if self.best.is_none()
                        && let Ok(found) = self.realize(&mut world, &moves)
                    {
                        self.offer(found);
                    }
                    let moves = self.improve(&mut world, moves);
                    match self.realize(&mut world, &moves) {
                        Ok(found) => {
                            self.from_lattice = false;
                            let first = self.best_plan.is_none();
                            let len = found.actions.len();
                            let better = self.offer(found);
                            if better || self.best_len() == Some(len) {
                                self.count_parkers(&moves, better || first);
                            }
                            if better || first {
                                stale = 0;
                                fresh = true;
                                self.best_plan = Some((moves, world));
                            }
                        }
                        Err(why) => self.failures.push(why),
                    }
                }
                Err(why) => self.failures.push(why),
            }
            let best = self.best_len().filter(|_| !self.from_lattice);
            let Some(best) = best else {
                // No run reached the goals yet. On a table packed near its
                // limit, the lattice plan (once): a first plan, kept only for
                // want of a better one (the loop goes on as before it). On
                // instances small enough, the exhaustive search over the
                // candidates may (once, with its first budget), as for fewer
                // actions below; a proof that none of them has a plan within
                // its extra actions says nothing of the lattice's.
                if !lattice_tried && self.runs >= FIRST_RUNS && self.cfg.lattice_nodes > 0 {
                    lattice_tried = true;
                    let limits = self.limits.after(self.nodes);
                    let (actions, spent) =
                        lattice::plan(self.ctx.instance, &limits, self.cfg.lattice_nodes);
                    self.nodes += spent;
                    self.ctx.progress.set_nodes(self.nodes);
                    if let Some(actions) = actions {
                        self.from_lattice = self.offer(Found { actions });
                    }
                }
                if !exhaustive_tried
                    && self.runs >= FIRST_RUNS
                    && self.cfg.exhaustive_nodes > 0
                    && moving <= self.cfg.exhaustive_objects
                {
                    exhaustive_tried = true;
                    let unsolved = moving + self.cfg.exhaustive_extra as usize + 1;
                    let found = self.exhaustive(unsolved, moving, self.cfg.exhaustive_nodes);
                    if found && self.best.is_some() && !self.from_lattice {
                        break Stop::OptimalAmongCandidates;
                    }
                    self.optimal = false;
                }
                continue;
            };
            if bound == usize::MAX {
                bound = self.bound().actions;
            }
            if best <= bound {
                break Stop::LowerBound;
            }
            // Ruin and recreate on each new best plan, once the first runs
            // are made (on large tables, the greedy one only).
            if fresh && self.runs >= recreate_after {
                fresh = false;
                self.recreate(bound);
                if self.best_len().is_some_and(|b| b <= bound) {
                    break Stop::LowerBound;
                }
                if let Some(stop) = self.limit_reached() {
                    break stop;
                }
            }
            let best = self.best_len().unwrap_or(best);
            // Once a plan exists, look for one with fewer extra actions among the
            // exhaustive search's candidates, on instances small enough for it:
            // its cost grows steeply with the objects and the extra actions.
            if !exhaustive_tried
                && self.runs >= FIRST_RUNS
                && self.cfg.exhaustive_nodes > 0
                && moving <= self.cfg.exhaustive_objects
            {
                exhaustive_tried = true;
                if self.exhaustive(best, moving, self.cfg.exhaustive_nodes) {
                    break Stop::OptimalAmongCandidates;
                }
            }
            if stale >= self.cfg.patience {
                if !keep_improving {
                    break Stop::Patience;
                }
                // Asked to keep improving: once the runs stop paying, the
                // exhaustive search gets all that is left (once, on small
                // instances), then more runs.
                if !final_tried && moving <= self.cfg.final_exhaustive_objects {
                    final_tried = true;
                    if self.exhaustive(best, moving, u64::MAX) {
                        break Stop::OptimalAmongCandidates;
                    }
                }
                stale = 0;
            }
        };
        self.stop = Some(stop);
        // On small instances the exhaustive search goes on with more nodes,
        // from what it proved (its memo).
        if let Some(best) = self.best_len()
            && matches!(stop, Stop::Patience | Stop::Runs)
            && self.cfg.final_exhaustive_nodes > 0
            && moving <= self.cfg.final_exhaustive_objects
        {
            self.stop = Some(
                if self.exhaustive(best, moving, self.cfg.final_exhaustive_nodes) {
                    Stop::OptimalAmongCandidates
                } else {
                    self.limit_reached().unwrap_or(stop)
                },
            );
        }
    }

    /// The exhaustive search for a plan with fewer actions than `best` (and at
    /// most [`Lazy::exhaustive_extra`] extra actions) among the candidate
    /// positions of [`Lazy::buffers`], with at most `nodes` nodes; keeps the
    /// plan it finds. Whether the best plan is then known to be optimal among
    /// those candidates (the search ran to completion).
    fn exhaustive(&mut self, best: usize, moving: usize, nodes: u64) -> bool {
        // A search that cannot reach one action fewer than the best plan only
        // costs time.
        if best - moving > self.cfg.exhaustive_extra as usize + 1 {
            return false;
        }
        let limits = self.limits.after(self.nodes).capped(nodes);
        let Some(bg) = self
            .ctx
            .buffered_with(self.cfg.buffers, &super::parking_spots, &limits)
        else {
            return false;
        };
        let mut extra = (best - moving) as u32;
        // What an earlier search proved holds on the same graph only.
        if !self.buffered.as_ref().is_some_and(|g| Rc::ptr_eq(g, &bg)) {
            self.memo = exhaustive::Memo::default();
        }
        self.buffered = Some(bg.clone());
        let mut prob = Problem::new(self.ctx, &bg);
        let mut guide = self.guide(&bg);
        // Plans with fewer extra actions than the in-plane bound's do not exist.
        let bound = self.bound();
        let floor = (bound.actions - bound.moving) as u32;
        let mut used = 0;
        // Descending: each search looks for a plan with fewer extra actions
        // than the best one at that one level (a search with a budget of `k`
        // extra actions finds any plan with at most `k`), then below the plan
        // it found. A failure there proves the best optimal, without the lower
        // levels an ascending deepening proves first, which cost most of its
        // nodes on these tables.
        self.optimal = loop {
            let cap = extra.saturating_sub(1).min(self.cfg.exhaustive_extra);
            if extra <= floor || self.memo.proved() > cap {
                break self.memo.proved() >= extra || extra <= floor;
            }
            let limits = self
                .limits
                .after(self.nodes)
                .capped(nodes.saturating_sub(used));
            let (result, spent) = exhaustive::deepen_resuming(
                &mut prob,
                &mut self.memo,
                cap,
                cap,
                &limits,
                guide.as_ref(),
            );
            used += spent;
            self.nodes += spent;
            self.ctx.progress.set_nodes(self.nodes);
            match result {
                Deepening::Found { moves, .. } => {
                    match realize_moves(&bg.graph, prob.start(), &moves) {
                        Ok(actions) if actions.len() < moving + extra as usize => {
                            extra = (actions.len() - moving) as u32;
                            self.offer(Found { actions });
                            self.count_parkers(&moves, true);
                            guide = self.guide(&bg);
                        }
                        _ => break false,
                    }
                }
                // No plan with at most `cap` extra actions: the best is optimal
                // when that was one fewer than its own.
                Deepening::NoneWithin => break cap + 1 == extra,
                Deepening::Stopped => break false,
            }
        };
        self.optimal
    }

    /// The guide of the exhaustive search on `bg` from the best plan and the
    /// plans of its length (none from the lattice's plan, whose moves are of
    /// another kind).
    fn guide(&self, bg: &BufferedGraph) -> Option<exhaustive::Guide> {
        let best = self.best.as_ref().filter(|_| !self.from_lattice)?;
        Some(self.parkers.guide(&bg.graph, &best.actions))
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
                "no run reached the goals ({})",
                self.failures
                    .first()
                    .map_or_else(String::new, |f| f.to_string())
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
