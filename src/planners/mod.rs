//! The planner registry: one [`Planner`] trait, one [`Outcome`] type, and the
//! shared [`Context`] (instance, region graph, deadline) every planner reads.
//!
//! Planners decide *which* object goes to *which* position; [`realize_moves`]
//! turns those decisions into exact polylines, and [`solve`] replays the result
//! through the independent checker before calling anything `solved`.

pub mod buffers;
pub mod monotone;
pub mod nonmonotone;
pub mod paths;
pub mod schedule;

use crate::bitset::PosSet;
use crate::instance::{Instance, PositionId};
use crate::plan::{Action, Plan, Status, check};
use crate::regions::{Interrupt, RealizeError, RegionGraph, RegionSettings, Space, realize};
use buffers::{BufferSettings, BufferedGraph};
use serde_json::{Map, Value, json};
use std::cell::OnceCell;
use std::time::{Duration, Instant};

/// When a planner must stop.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits {
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
    /// Most search nodes (arrangements) a planner may create; `exhausted` past it.
    pub max_nodes: Option<u64>,
}

impl Limits {
    /// Limits with a time budget from now.
    pub fn with_time(seconds: Option<f64>) -> Self {
        Limits {
            deadline: seconds.map(|s| Instant::now() + Duration::from_secs_f64(s.max(0.0))),
            max_nodes: None,
        }
    }

    /// Whether the deadline has passed.
    pub fn expired(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether `nodes` search nodes exceed the node budget.
    pub fn over_budget(&self, nodes: usize) -> bool {
        self.max_nodes.is_some_and(|m| nodes as u64 > m)
    }
}

impl Interrupt for Limits {
    fn should_stop(&self) -> bool {
        self.expired()
    }
}

/// What a planner can promise, for tests and benchmarks that iterate the registry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Specs {
    /// Plans move each object at most once, and `not_monotone` is a proof.
    pub monotone: bool,
    /// Decides monotonicity: never `exhausted` without a time or node limit.
    pub complete: bool,
    /// May move objects to buffers.
    pub uses_buffers: bool,
    /// Plans have the fewest actions possible (within its buffer candidates).
    pub optimal: bool,
}

/// A planner's conclusion, before the plan file is written.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The status.
    pub status: Status,
    /// Exact actions when solved.
    pub actions: Vec<Action>,
    /// Planner-specific figures.
    pub stats: Map<String, Value>,
}

impl Outcome {
    /// An outcome without actions.
    pub fn unsolved(status: Status) -> Self {
        Outcome {
            status,
            actions: Vec::new(),
            stats: Map::new(),
        }
    }

    /// Adds a figure to the stats.
    pub fn stat(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.stats.insert(key.into(), value.into());
        self
    }
}

/// The shared state of one instance: the region graph of its starts, goals and
/// given buffers, built once on first use and reused by every planner.
pub struct Context<'a> {
    /// The instance.
    pub instance: &'a Instance,
    /// Decomposition settings.
    pub settings: RegionSettings,
    /// Seed for planners that make random choices (and for buffer sampling).
    pub seed: u64,
    /// How candidate buffers are sampled for the non-monotone planners.
    pub buffers: BufferSettings,
    graph: OnceCell<RegionGraph>,
    buffered: OnceCell<BufferedGraph>,
}

impl<'a> Context<'a> {
    /// A context with default decomposition settings.
    pub fn new(instance: &'a Instance, seed: u64) -> Self {
        Self::with_settings(instance, RegionSettings::default(), seed)
    }

    /// A context with explicit settings.
    pub fn with_settings(instance: &'a Instance, settings: RegionSettings, seed: u64) -> Self {
        Context {
            instance,
            settings,
            seed,
            buffers: BufferSettings::default(),
            graph: OnceCell::new(),
            buffered: OnceCell::new(),
        }
    }

    /// The region graph over starts, goals, the instance's buffers and sampled
    /// candidate buffers (built once); `None` if the deadline passes meanwhile.
    pub fn buffered(&self, limits: &Limits) -> Option<&BufferedGraph> {
        if let Some(g) = self.buffered.get() {
            return Some(g);
        }
        let g = BufferedGraph::build(
            self.instance,
            self.settings,
            self.buffers,
            self.seed,
            limits,
        )?;
        Some(self.buffered.get_or_init(|| g))
    }

    /// The region graph of the instance's positions; `None` if the deadline
    /// passes while it is built.
    pub fn graph(&self, limits: &Limits) -> Option<&RegionGraph> {
        if let Some(g) = self.graph.get() {
            return Some(g);
        }
        let space = Space::new(self.instance, self.settings);
        let g = RegionGraph::build_interruptible(&space, limits)?;
        Some(self.graph.get_or_init(|| g))
    }
}

/// A rearrangement planner.
pub trait Planner: Sync {
    /// The registry name (`INTERFACE.md`).
    fn name(&self) -> &'static str;
    /// What the planner promises.
    fn specs(&self) -> Specs;
    /// The planner's settings, as recorded in plan stats and benchmark rows.
    fn config(&self) -> Value;
    /// Plans for the context's instance within the limits.
    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome;
}

/// Names of every registered planner, the default first.
pub fn names() -> Vec<&'static str> {
    registry().iter().map(|p| p.name()).collect()
}

/// Every registered planner with its default configuration.
pub fn registry() -> Vec<Box<dyn Planner>> {
    use nonmonotone::rrt::{Local, Rrt};
    vec![
        Box::new(nonmonotone::informed::Informed::default()),
        Box::new(monotone::dfs_dp::DfsDp::default()),
        Box::new(monotone::mrs::Mrs::default()),
        Box::new(monotone::fmrs::Fmrs::default()),
        Box::new(monotone::ip::Ip::default()),
        Box::new(Rrt::new(Local::Mrs)),
        Box::new(Rrt::new(Local::Fmrs)),
        Box::new(Rrt::new(Local::DfsDp)),
        Box::new(nonmonotone::informed::SupernodeRrt::default()),
        Box::new(nonmonotone::optimal::Optimal::default()),
    ]
}

/// The planner registered under `name`.
pub fn by_name(name: &str) -> Option<Box<dyn Planner>> {
    registry().into_iter().find(|p| p.name() == name)
}

/// The default planner's name.
pub fn default_name() -> &'static str {
    "informed"
}

/// Runs `planner` and returns a plan that is `solved` only if it passes [`check`].
///
/// A solved outcome whose actions fail the checker (which would be a defect of
/// this crate) is reported as `exhausted` with the checker's message in the stats.
pub fn solve(planner: &dyn Planner, ctx: &Context, limits: &Limits) -> Plan {
    let t0 = Instant::now();
    let mut out = planner.solve(ctx, limits);
    if out.status == Status::NotMonotone
        && let Some(reason) = ctx.graph.get().and_then(|g| unmapped(ctx.instance, g))
    {
        // The proof ran on a decomposition that cannot see this position.
        out = Outcome::unsolved(Status::Exhausted).stat("reason", reason);
    }
    if out.status == Status::Solved {
        let draft = Plan {
            status: Status::Solved,
            planner: planner.name().into(),
            actions: out.actions.clone(),
            stats: Map::new(),
        };
        if let Err(e) = check(ctx.instance, &draft) {
            out = Outcome::unsolved(Status::Exhausted).stat("checker_rejected", e.to_string());
        }
    } else {
        out.actions.clear();
    }
    let mut stats = Map::new();
    stats.insert("time_s".into(), json!(t0.elapsed().as_secs_f64()));
    if let Some(g) = ctx.graph.get() {
        stats.insert("regions".into(), json!(g.len()));
    }
    if let Some(g) = ctx.buffered.get() {
        stats.insert("regions".into(), json!(g.graph.len()));
        stats.insert("candidate_buffers".into(), json!(g.buffers.len()));
    }
    stats.insert("config".into(), planner.config());
    stats.extend(out.stats);
    if out.status == Status::Solved {
        let plan = Plan {
            status: out.status,
            planner: planner.name().into(),
            actions: out.actions,
            stats: Map::new(),
        };
        stats.insert("actions".into(), json!(plan.actions.len()));
        stats.insert("buffers".into(), json!(plan.buffers_used()));
        return Plan { stats, ..plan };
    }
    Plan {
        status: out.status,
        planner: planner.name().into(),
        actions: Vec::new(),
        stats,
    }
}

/// A start or goal of a moving object that no region holds (its clearance is
/// below the decomposition's margin), which makes "no walk" answers unproven.
fn unmapped(inst: &Instance, g: &RegionGraph) -> Option<String> {
    let n = inst.n();
    (0..n)
        .filter(|&i| inst.starts[i] != inst.goals[i])
        .flat_map(|i| [(i, "start", i), (i, "goal", n + i)])
        .find(|&(_, _, p)| g.position_region[p].is_none() || g.space.pinched[p])
        .map(|(i, kind, _)| {
            format!(
                "the {kind} of object {i} is pinched or has less clearance than the \
                 decomposition's margin; no proof is possible there"
            )
        })
}

/// Whether `inst` has a monotone plan, decided by DFS_DP within `limits`
/// (`None` when undecided: limit reached or no exact path realised).
pub fn monotone_decision(inst: &Instance, limits: &Limits) -> Option<bool> {
    let ctx = Context::new(inst, 0);
    match solve(&monotone::dfs_dp::DfsDp::default(), &ctx, limits).status {
        Status::Solved => Some(true),
        Status::NotMonotone => Some(false),
        _ => None,
    }
}

/// The positions held in arrangement `at` by every object but `o`: what `o`'s
/// walks must avoid.
pub fn held_by_others(at: &[PositionId], o: usize) -> PosSet {
    at.iter()
        .enumerate()
        .filter(|&(j, _)| j != o)
        .map(|(_, &p)| p)
        .collect()
}

/// Turns a sequence of `(object, target position)` decisions into exact actions.
///
/// `at` holds each object's position id at the start; the positions occupied by
/// the other objects at each move are forbidden to the mover.
///
/// # Errors
/// The first move for which no exact path is found.
pub fn realize_moves(
    space: &Space,
    mut at: Vec<PositionId>,
    moves: &[(usize, PositionId)],
) -> Result<Vec<Action>, RealizeError> {
    let mut actions = Vec::with_capacity(moves.len());
    for &(o, to) in moves {
        let path = realize(space, at[o], to, held_by_others(&at, o))?;
        actions.push(Action { object: o, path });
        at[o] = to;
    }
    Ok(actions)
}
