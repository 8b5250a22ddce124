//! The shared state of one instance: region graphs, buffered graphs and the
//! infeasibility check, each built once on first use and reused by every
//! planner run on the context.

use super::infeasibility;
use super::nonmonotone::buffers::{BufferSettings, BufferedGraph, RunsSpots};
use super::{Limits, Planner, Progress};
use crate::instance::Instance;
use crate::regions::{Bound, RegionGraph, RegionSettings};
use serde::Serialize;
use serde_json::Value;
use std::cell::{OnceCell, RefCell};
use std::rc::Rc;
use std::sync::Arc;

/// The settings of one run, as recorded in plan stats and benchmark rows: the
/// planner's own and those of the geometry it works on.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct RunConfig {
    /// The planner's settings.
    pub(crate) planner: Value,
    /// The region decomposition's settings.
    pub(crate) regions: RegionSettings,
    /// The candidate buffers, for planners that use them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) buffers: Option<BufferSettings>,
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
    infeasibility: OnceCell<Option<infeasibility::Infeasible>>,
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
            infeasibility: OnceCell::new(),
        }
    }

    /// The region graph over starts, goals, the instance's buffers and the
    /// candidate buffers of `buffers` (built once per setting), which takes no
    /// spots of `lazy`'s runs (see [`Context::buffered_with`]); `None` if the
    /// deadline passes meanwhile.
    pub(crate) fn buffered(
        &self,
        buffers: BufferSettings,
        limits: &Limits,
    ) -> Option<Rc<BufferedGraph>> {
        debug_assert_eq!(buffers.lazy_runs, 0, "spots of runs need their source");
        self.buffered_with(buffers, &|_, _, _| Vec::new(), limits)
    }

    /// [`Context::buffered`] whose spots of `lazy`'s first
    /// [`BufferSettings::lazy_runs`] runs come from `runs_spots(base, runs,
    /// limits)`, for the graph `base` of the instance's positions (a function
    /// of its arguments alone: the graph is kept per setting).
    pub(crate) fn buffered_with(
        &self,
        buffers: BufferSettings,
        runs_spots: RunsSpots,
        limits: &Limits,
    ) -> Option<Rc<BufferedGraph>> {
        if let Some((_, g)) = self.buffered.borrow().iter().find(|(b, _)| *b == buffers) {
            return Some(g.clone());
        }
        let base = self.graph(limits)?;
        let extra = runs_spots(base, buffers.lazy_runs, limits);
        let g = Rc::new(BufferedGraph::build(
            self.instance,
            base,
            buffers,
            &extra,
            self.seed,
            limits,
        )?);
        self.buffered.borrow_mut().push((buffers, g.clone()));
        Some(g)
    }

    /// The region graph of the instance's positions, if it was built.
    pub(crate) fn built_graph(&self) -> Option<&RegionGraph> {
        self.graph.get()
    }

    /// The region graph of the instance's positions; `None` if the deadline
    /// passes while it is built.
    pub fn graph(&self, limits: &Limits) -> Option<&RegionGraph> {
        if let Some(g) = self.graph.get() {
            return Some(g);
        }
        let g = RegionGraph::of_instance(self.instance, self.settings, Bound::Inner, limits)?;
        Some(self.graph.get_or_init(|| g))
    }

    /// The region graph of the instance's positions with polygons of `segments`
    /// sides on the given side of the true geometry (built once each); `None`
    /// if the deadline passes while it is built.
    pub(crate) fn graph_at(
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
        let g = Rc::new(RegionGraph::of_instance(
            self.instance,
            settings,
            bound,
            limits,
        )?);
        self.refined.borrow_mut().push((key, g.clone()));
        Some(g)
    }

    /// Why no plan exists at all, when that is cheap to prove: locked objects
    /// (packed so tightly that they never leave their starts) away from their
    /// goals or under another's goal, or an object whose start and goal lie in
    /// parts of the free space that the workspace, the obstacles and the
    /// locked objects keep apart. Computed once per context.
    pub fn infeasibility(&self) -> Option<String> {
        self.infeasible().map(|p| p.reason.clone())
    }

    /// The proof behind [`Context::infeasibility`], with the objects it names.
    pub(crate) fn infeasible(&self) -> Option<&infeasibility::Infeasible> {
        self.infeasible_within(&Limits::default())
    }

    /// [`Context::infeasible`] within `limits`: `None` also when they stop
    /// the proofs first (nothing is kept then).
    pub(crate) fn infeasible_within(&self, limits: &Limits) -> Option<&infeasibility::Infeasible> {
        if self.infeasibility.get().is_none() {
            let found = infeasibility::find(self.instance, &self.settings, limits)?;
            let _ = self.infeasibility.set(found);
        }
        self.infeasibility.get().and_then(Option::as_ref)
    }

    /// The settings `planner` runs with in this context.
    pub(crate) fn run_config(&self, planner: &dyn Planner) -> RunConfig {
        RunConfig {
            planner: planner.config(),
            regions: self.settings,
            buffers: planner.buffers(),
        }
    }
}
