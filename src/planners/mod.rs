//! The planner registry: one [`Planner`] trait, one [`Outcome`] type, and the
//! shared [`Context`] (instance, region graphs, settings) every planner reads.
//!
//! Planners decide *which* object goes to *which* position; exact polylines are
//! made from those decisions on the conservative geometry, and [`solve`] replays
//! the result through the independent checker before calling anything `solved`.
//!
//! | name | module | paper |
//! |---|---|---|
//! | `lazy` (default) | [`nonmonotone::lazy`] | beyond the paper: dense tables |
//! | `informed` | [`nonmonotone::informed`] | Alg. 3, Sec. VI |
//! | `dfs-dp` | [`monotone::dfs_dp`] | Alg. 2, Sec. V |
//! | `mrs`, `fmrs`, `ip` | [`monotone::mrs`], [`monotone::fmrs`], [`monotone::ip`] | Sec. VII-A |
//! | `rrt-mrs`, `rrt-fmrs`, `rrt-dfs-dp` | [`nonmonotone::rrt`] | Sec. VII-B 1)-3) |
//! | `supernode-rrt` | [`nonmonotone::supernode_rrt`] | Sec. VII-B 4) |
//! | `optimal` | [`nonmonotone::optimal`] | Sec. VII-B |

pub mod bounds;
pub(crate) mod dictionary;
pub mod monotone;
pub mod nonmonotone;

use crate::bitset::PosSet;
use crate::instance::{Instance, PositionId};
use crate::plan::{Action, Plan, Stats, Status, check};
use crate::regions::{Bound, Interrupt, RealizeError, RegionGraph, RegionSettings, Space, realize};
use nonmonotone::buffers::{BufferSettings, BufferedGraph};
use serde::Serialize;
use serde_json::Value;
use std::cell::{OnceCell, RefCell};
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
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

    /// Whether the deadline has passed, or this thread was asked to stop (see
    /// [`stop_when`]).
    pub fn expired(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d) || stop_requested()
    }

    /// Whether `nodes` search nodes exceed the node budget.
    pub fn over_budget(&self, nodes: usize) -> bool {
        self.max_nodes.is_some_and(|m| nodes as u64 > m)
    }

    /// These limits with the node budget lowered to at most `nodes`.
    pub fn capped(&self, nodes: u64) -> Self {
        Limits {
            max_nodes: Some(self.max_nodes.map_or(nodes, |m| m.min(nodes))),
            ..*self
        }
    }
}

thread_local! {
    /// The stop flag of the planner running on this thread, if any.
    static STOP: RefCell<Option<Arc<std::sync::atomic::AtomicBool>>> = const { RefCell::new(None) };
}

fn stop_requested() -> bool {
    STOP.with(|s| {
        s.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    })
}

/// Until the guard is dropped, every planner running on this thread stops as
/// at its deadline (status `timeout`) once `flag` is set, e.g. by another
/// thread when the user interrupts: [`Limits::expired`] reads it.
pub fn stop_when(flag: Arc<std::sync::atomic::AtomicBool>) -> StopGuard {
    let previous = STOP.with(|s| s.replace(Some(flag)));
    StopGuard { previous }
}

/// Restores the previous stop flag of the thread when dropped (see [`stop_when`]).
pub struct StopGuard {
    previous: Option<Arc<std::sync::atomic::AtomicBool>>,
}

impl Drop for StopGuard {
    fn drop(&mut self) {
        let previous = self.previous.take();
        STOP.with(|s| *s.borrow_mut() = previous);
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

impl Specs {
    /// A non-monotone search that promises a valid plan when it says `solved`,
    /// and nothing more: neither completeness nor the fewest actions.
    pub const NON_MONOTONE: Specs = Specs {
        monotone: false,
        complete: false,
        uses_buffers: true,
        optimal: false,
    };
}

/// A planner's conclusion, before the plan file is written.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The status.
    pub status: Status,
    /// Exact actions when solved.
    pub actions: Vec<Action>,
    /// What the planner reports; [`solve`] adds the figures of the run.
    pub stats: Stats,
}

impl Outcome {
    /// An outcome without actions.
    pub fn unsolved(status: Status) -> Self {
        Outcome {
            status,
            actions: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// `solved` with the actions, or `exhausted` when no exact path was made
    /// for a decided move (the reason says which).
    pub fn realized(actions: Result<Vec<Action>, RealizeError>) -> Self {
        match actions {
            Ok(actions) => Outcome {
                status: Status::Solved,
                actions,
                stats: Stats::default(),
            },
            Err(e) => Outcome::unsolved(Status::Exhausted).reason(format!("no exact path: {e}")),
        }
    }

    /// Adds a planner-specific figure.
    pub fn stat(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.stats.extra.insert(key.into(), value.into());
        self
    }

    /// Sets the number of search nodes.
    pub fn nodes(mut self, nodes: u64) -> Self {
        self.stats.nodes = Some(nodes);
        self
    }

    /// Says why the planner stopped.
    pub fn reason(mut self, reason: impl Into<String>) -> Self {
        self.stats.reason = Some(reason.into());
        self
    }
}

/// The settings of one run, as recorded in plan stats and benchmark rows: the
/// planner's own and those of the geometry it works on.
#[derive(Clone, Debug, Serialize)]
pub struct RunConfig {
    /// The planner's settings.
    pub planner: Value,
    /// The region decomposition's settings.
    pub regions: RegionSettings,
    /// The candidate buffers, for planners that use them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub buffers: Option<BufferSettings>,
}

/// What a running planner has done so far, for a progress display: the planner
/// updates it, another thread may read it at any time.
#[derive(Debug)]
pub struct Progress {
    nodes: AtomicU64,
    best: AtomicU64,
}

impl Default for Progress {
    fn default() -> Self {
        Progress {
            nodes: AtomicU64::new(0),
            best: AtomicU64::new(u64::MAX),
        }
    }
}

impl Progress {
    /// Search nodes made so far.
    pub fn nodes(&self) -> u64 {
        self.nodes.load(Ordering::Relaxed)
    }

    /// Actions of the best plan found so far, if any.
    pub fn best_actions(&self) -> Option<u64> {
        Some(self.best.load(Ordering::Relaxed)).filter(|&b| b != u64::MAX)
    }

    pub(crate) fn set_nodes(&self, nodes: u64) {
        self.nodes.store(nodes, Ordering::Relaxed);
    }

    pub(crate) fn offer_plan(&self, actions: usize) {
        self.best.fetch_min(actions as u64, Ordering::Relaxed);
    }
}

/// A decomposition built for a proof: its sides, its bound, the graph.
type RefinedGraph = ((usize, Bound), Rc<RegionGraph>);

/// The shared state of one instance: the region graphs of its positions, built
/// once on first use and reused by every planner.
pub struct Context<'a> {
    /// The instance.
    pub instance: &'a Instance,
    /// Decomposition settings.
    pub settings: RegionSettings,
    /// Seed for planners that make random choices (and for buffer sampling).
    pub seed: u64,
    /// What the planner has done so far (for a progress display).
    pub progress: Arc<Progress>,
    graph: OnceCell<RegionGraph>,
    /// Outer and refined decompositions built for proofs, by sides and bound.
    refined: RefCell<Vec<RefinedGraph>>,
    /// The buffered graphs built so far, one per candidate setting.
    buffered: RefCell<Vec<(BufferSettings, Rc<BufferedGraph>)>>,
    /// The candidate setting of the last buffered graph asked for.
    last_buffers: RefCell<Option<BufferSettings>>,
    lower_bound: OnceCell<bounds::LowerBound>,
    infeasibility: OnceCell<Option<String>>,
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
            progress: Arc::new(Progress::default()),
            graph: OnceCell::new(),
            refined: RefCell::new(Vec::new()),
            buffered: RefCell::new(Vec::new()),
            last_buffers: RefCell::new(None),
            lower_bound: OnceCell::new(),
            infeasibility: OnceCell::new(),
        }
    }

    /// The instance's lower bound on the actions of every plan (see
    /// [`bounds::lower_bound`]), computed once.
    pub fn lower_bound(&self) -> bounds::LowerBound {
        *self
            .lower_bound
            .get_or_init(|| bounds::lower_bound(self.instance))
    }

    /// The region graph over starts, goals, the instance's buffers and the
    /// candidate buffers of `buffers` (built once per setting); `None` if the
    /// deadline passes meanwhile.
    pub(crate) fn buffered(
        &self,
        buffers: BufferSettings,
        limits: &Limits,
    ) -> Option<Rc<BufferedGraph>> {
        *self.last_buffers.borrow_mut() = Some(buffers);
        if let Some((_, g)) = self.buffered.borrow().iter().find(|(b, _)| *b == buffers) {
            return Some(g.clone());
        }
        let base = self.graph(limits)?;
        let g = Rc::new(BufferedGraph::build(
            self.instance,
            base,
            buffers,
            self.seed,
            limits,
        )?);
        self.buffered.borrow_mut().push((buffers, g.clone()));
        Some(g)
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

    /// The region graph of the instance's positions with polygons of `segments`
    /// sides on the given side of the true geometry (built once each); `None`
    /// if the deadline passes while it is built.
    pub fn graph_at(
        &self,
        segments: usize,
        bound: Bound,
        limits: &Limits,
    ) -> Option<Rc<RegionGraph>> {
        let key = (segments, bound);
        if let Some((_, g)) = self.refined.borrow().iter().find(|(k, _)| *k == key) {
            return Some(g.clone());
        }
        let settings = RegionSettings {
            segments,
            ..self.settings
        };
        let space = Space::bounded(self.instance, &self.instance.positions(), settings, bound);
        let g = Rc::new(RegionGraph::build_interruptible(&space, limits)?);
        self.refined.borrow_mut().push((key, g.clone()));
        Some(g)
    }

    /// Why no plan exists at all, when that is cheap to prove: an object whose
    /// start and goal lie in different connected parts of the free space left by
    /// the workspace and the obstacles alone (taken on the outer side, which
    /// contains the true free space, so the parts are really apart; no other
    /// disc can join them). A rectangle with no obstacle has one part.
    /// Computed once per context.
    pub fn infeasibility(&self) -> Option<String> {
        self.infeasibility
            .get_or_init(|| self.find_infeasibility())
            .clone()
    }

    fn find_infeasibility(&self) -> Option<String> {
        let inst = self.instance;
        if inst.obstacles.is_empty()
            && matches!(inst.workspace, crate::instance::Workspace::Rect { .. })
        {
            return None;
        }
        // The free space alone is cheap even with many sides: take the finest
        // level of the proofs.
        let segments = *monotone::proof::levels(&self.settings)
            .last()
            .expect("at least one level");
        let settings = RegionSettings {
            segments,
            ..self.settings
        };
        let space = Space::bounded(inst, &[], settings, Bound::Outer);
        let part = |p: crate::geometry::Point| {
            let ip = space.grid.to_int(p);
            space
                .free
                .iter()
                .position(|s| crate::geometry::overlay::shape_contains(s, ip))
        };
        (0..inst.n())
            .filter(|&i| inst.starts[i] != inst.goals[i])
            .find(|&i| part(inst.starts[i]) != part(inst.goals[i]))
            .map(|i| {
                format!(
                    "object {i}: its start and its goal lie in parts of the free space that \
                     the workspace and obstacles keep apart"
                )
            })
    }

    /// The settings `planner` runs with in this context.
    pub fn run_config(&self, planner: &dyn Planner) -> RunConfig {
        RunConfig {
            planner: planner.config(),
            regions: self.settings,
            buffers: planner.buffers(),
        }
    }
}

/// A rearrangement planner.
pub trait Planner: Sync {
    /// The registry name.
    fn name(&self) -> &'static str;
    /// What the planner promises.
    fn specs(&self) -> Specs;
    /// The planner's settings (see [`config_of`]).
    fn config(&self) -> Value;
    /// The candidate buffers the planner parks objects on, if it uses any.
    fn buffers(&self) -> Option<BufferSettings> {
        None
    }
    /// Plans for the context's instance within the limits.
    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome;
}

/// A planner's settings struct as the JSON recorded in stats and rows.
pub fn config_of(settings: &impl Serialize) -> Value {
    serde_json::to_value(settings).expect("settings serialise")
}

/// Names of every registered planner, the default first.
pub fn names() -> Vec<&'static str> {
    registry().iter().map(|p| p.name()).collect()
}

/// Every registered planner with its default configuration.
pub fn registry() -> Vec<Box<dyn Planner>> {
    use nonmonotone::rrt::{Local, Rrt};
    vec![
        Box::new(nonmonotone::lazy::Lazy::default()),
        Box::new(nonmonotone::informed::Informed::default()),
        Box::new(monotone::dfs_dp::DfsDp::default()),
        Box::new(monotone::mrs::Mrs::default()),
        Box::new(monotone::fmrs::Fmrs::default()),
        Box::new(monotone::ip::Ip::default()),
        Box::new(Rrt::new(Local::Mrs)),
        Box::new(Rrt::new(Local::Fmrs)),
        Box::new(Rrt::new(Local::DfsDp)),
        Box::new(nonmonotone::supernode_rrt::SupernodeRrt::default()),
        Box::new(nonmonotone::optimal::Optimal::default()),
    ]
}

/// The planner registered under `name`.
pub fn by_name(name: &str) -> Option<Box<dyn Planner>> {
    registry().into_iter().find(|p| p.name() == name)
}

/// The default planner's name: the best non-monotone planner of the crate.
pub fn default_name() -> &'static str {
    "lazy"
}

/// Runs `planner` and returns a plan that is `solved` only if it passes [`check`].
///
/// A solved outcome whose actions fail the checker (which would be a defect of
/// this crate) is reported as `exhausted` with the checker's message as reason.
pub fn solve(planner: &dyn Planner, ctx: &Context, limits: &Limits) -> Plan {
    let t0 = Instant::now();
    *ctx.last_buffers.borrow_mut() = None;
    let mut out = match ctx.infeasibility() {
        Some(reason) => Outcome::unsolved(Status::Infeasible).reason(reason),
        None => planner.solve(ctx, limits),
    };
    if out.status == Status::Solved {
        let draft = Plan {
            status: Status::Solved,
            planner: planner.name().into(),
            actions: std::mem::take(&mut out.actions),
            stats: Stats::default(),
        };
        match check(ctx.instance, &draft) {
            Ok(()) => out.actions = draft.actions,
            Err(e) => {
                out.status = Status::Exhausted;
                out.stats.reason = Some(format!("the checker rejected the plan: {e}"));
            }
        }
    } else {
        out.actions.clear();
    }
    let mut stats = out.stats;
    stats.time_s = Some(t0.elapsed().as_secs_f64());
    if let Some(g) = ctx.graph.get() {
        stats.regions = Some(g.len());
    }
    let last = *ctx.last_buffers.borrow();
    if let Some(settings) = last
        && let Some((_, g)) = ctx.buffered.borrow().iter().find(|(b, _)| *b == settings)
    {
        stats.regions = Some(g.graph.len());
        stats.candidate_buffers = Some(g.buffers.len());
    }
    stats.config = Some(config_of(&ctx.run_config(planner)));
    stats.lower_bound = Some(ctx.lower_bound().actions);
    let mut plan = Plan {
        status: out.status,
        planner: planner.name().into(),
        actions: out.actions,
        stats,
    };
    if plan.status == Status::Solved {
        plan.stats.actions = Some(plan.actions.len());
        plan.stats.buffers = Some(plan.buffers_used());
    }
    plan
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
pub(crate) fn held_by_others(at: &[PositionId], o: usize) -> PosSet {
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
pub(crate) fn realize_moves(
    space: &Space,
    mut at: Vec<PositionId>,
    moves: &[(usize, PositionId)],
) -> Result<Vec<Action>, RealizeError> {
    let mut actions = Vec::with_capacity(moves.len());
    for &(o, to) in moves {
        let path = realize(space, at[o], to, &held_by_others(&at, o))?;
        actions.push(Action { object: o, path });
        at[o] = to;
    }
    Ok(actions)
}
