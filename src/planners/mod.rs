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
mod context;
pub(crate) mod dictionary;
mod infeasibility;
mod limits;
pub mod monotone;
mod moves;
pub mod nonmonotone;
pub mod options;
mod progress;
mod solve;

pub use context::Context;
pub use limits::{Limits, StopGuard, stop_when};
pub(crate) use moves::{
    Held, PathCache, held_by_others, realize_moves, realize_moves_with, slide_is_clear,
    straight_plan,
};
pub use progress::Progress;
pub use solve::{monotone_decision, solve};

use crate::plan::{Action, Stats, Status};
use crate::regions::RealizeError;
use nonmonotone::buffers::{BufferSettings, BufferedGraph};
use serde::Serialize;
use serde_json::Value;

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
    /// A monotone planner that decides: `solved` or a proof `not_monotone`.
    pub const COMPLETE_MONOTONE: Specs = Specs {
        monotone: true,
        complete: true,
        uses_buffers: false,
        optimal: true,
    };

    /// A monotone planner that may give up (`exhausted`) without deciding.
    pub const INCOMPLETE_MONOTONE: Specs = Specs {
        complete: false,
        ..Specs::COMPLETE_MONOTONE
    };

    /// Each promise by name, in declaration order: `monotone`, `complete`,
    /// `uses_buffers`, `optimal`.
    pub fn flags(&self) -> [(&'static str, bool); 4] {
        [
            ("monotone", self.monotone),
            ("complete", self.complete),
            ("uses_buffers", self.uses_buffers),
            ("optimal", self.optimal),
        ]
    }

    /// The exhaustive search: the fewest actions among plans over its
    /// candidate buffers, when it finishes.
    pub const EXHAUSTIVE: Specs = Specs {
        monotone: false,
        complete: false,
        uses_buffers: true,
        optimal: true,
    };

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
    pub(crate) fn realized(actions: Result<Vec<Action>, RealizeError>) -> Self {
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
    pub(crate) fn stat(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.stats.extra.insert(key.into(), value.into());
        self
    }

    /// Sets the number of search nodes.
    pub(crate) fn nodes(mut self, nodes: u64) -> Self {
        self.stats.nodes = Some(nodes);
        self
    }

    /// Records the buffered graph the planner worked on: its regions and
    /// candidate buffers go into the stats.
    pub(crate) fn on_graph(mut self, bg: &BufferedGraph) -> Self {
        self.stats.regions = Some(bg.graph.len());
        self.stats.candidate_buffers = Some(bg.buffers.len());
        self
    }

    /// Says why the planner stopped.
    pub(crate) fn reason(mut self, reason: impl Into<String>) -> Self {
        self.stats.reason = Some(reason.into());
        self
    }
}

/// The methods of a [`Planner`] impl that restate the planner's settings: its
/// registry name (unless written by hand), its [`Specs`], its settings as JSON
/// and, with `buffers`, the candidate buffers of its `buffers` field.
macro_rules! planner_settings {
    (specs: $specs:expr $(, $buffers:ident)?) => {
        fn specs(&self) -> $crate::planners::Specs {
            $specs
        }

        fn config(&self) -> serde_json::Value {
            $crate::planners::config_of(self)
        }

        $(planner_settings!(@$buffers);)?
    };
    (name: $name:literal, specs: $specs:expr $(, $buffers:ident)?) => {
        fn name(&self) -> &'static str {
            $name
        }

        planner_settings!(specs: $specs $(, $buffers)?);
    };
    (@buffers) => {
        fn buffers(&self) -> Option<$crate::planners::nonmonotone::buffers::BufferSettings> {
            Some(self.buffers)
        }
    };
}
pub(crate) use planner_settings;

/// A rearrangement planner.
pub trait Planner: Sync {
    /// The registry name.
    fn name(&self) -> &'static str;
    /// What the planner promises.
    fn specs(&self) -> Specs;
    /// The planner's settings as JSON, as recorded in plan stats and
    /// benchmark rows.
    fn config(&self) -> Value;
    /// The candidate buffers the planner parks objects on, if it uses any.
    fn buffers(&self) -> Option<BufferSettings> {
        None
    }
    /// Plans for the context's instance within the limits.
    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome;
}

/// A planner's settings struct as the JSON recorded in stats and rows.
pub(crate) fn config_of(settings: &impl Serialize) -> Value {
    serde_json::to_value(settings).expect("settings serialise")
}

/// Names of every registered planner, the default first.
pub(crate) fn names() -> Vec<&'static str> {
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
///
/// # Errors
/// [`options::OptionError::UnknownPlanner`], listing the known names.
pub fn by_name(name: &str) -> Result<Box<dyn Planner>, options::OptionError> {
    registry()
        .into_iter()
        .find(|p| p.name() == name)
        .ok_or_else(|| options::OptionError::UnknownPlanner {
            name: name.to_string(),
            known: names().join(", "),
        })
}

/// The default planner's name: the best non-monotone planner of the crate.
pub fn default_name() -> &'static str {
    "lazy"
}
