//! The paper's experiments: runs -> rows -> CSV -> tables (and plots).
//!
//! A benchmark is a list of [`Task`]s (one instance, one planner). [`run`] solves
//! them in parallel, each with its own deadline taken when the task starts, and
//! returns one [`Row`] per task; rows go to CSV, and tables group them by cell.
//! [`experiments`] holds one file per figure of the paper's Sec. VII.

pub mod experiments;
mod memory;

pub use memory::Counting as CountingAllocator;
pub(crate) mod plot;

use crate::generate::GenerateError;
use crate::instance::{Instance, InstanceError};
use crate::plan::{Status, check};
use crate::planners::{self, Context, Limits};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why an experiment could not run or write its files.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// A file or folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A CSV file could not be read or written.
    #[error("{path}: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// An instance of the experiment could not be generated.
    #[error("cannot generate an instance: {0}")]
    Generate(#[from] GenerateError),
    /// An instance file of the experiment was rejected.
    #[error("{path}: {source}")]
    Instance {
        /// The file.
        path: PathBuf,
        /// Why it was rejected.
        source: InstanceError,
    },
    /// The TRLB dataset is not where it was looked for.
    #[error(
        "no TRLB arrangements under {path}: get the folder disk_experiments/arrangements of the \
         public arc-l/TRLB repository (git clone https://github.com/arc-l/TRLB) and pass it \
         with --dataset DIR"
    )]
    NoDataset {
        /// The folder searched.
        path: PathBuf,
    },
    /// The files given to merge hold no rows.
    #[error("no rows in the given files")]
    NothingToMerge,
    /// Files of different experiments were given to merge.
    #[error("rows of different experiments ({0} and {1}) cannot be merged")]
    MixedExperiments(String, String),
    /// A setting is out of range.
    #[error("{0}")]
    BadOption(String),
    /// The worker threads could not be started.
    #[error("cannot start {threads} worker threads: {reason}")]
    Threads {
        /// The threads asked for (0: all cores).
        threads: usize,
        /// Why they did not start.
        reason: String,
    },
}

impl BenchError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BenchError + '_ {
        move |source| BenchError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// What kind of instance a row's instance is, when an experiment classifies
/// them (declared in the alphabetical order of the names, which tables follow).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub enum Class {
    /// Not classified.
    #[default]
    #[serde(rename = "")]
    None,
    /// Fig. 6: the optimum has one extra action.
    #[serde(rename = "1-buffer")]
    OneBuffer,
    /// `bench sizes`: half the discs of radius 1, half of radius 1.5.
    #[serde(rename = "1:1.5")]
    Mix15,
    /// `bench sizes`: the counterpart of a 1 : 1.5 table with discs of one size.
    #[serde(rename = "1:1.5 as one size")]
    Mix15Uniform,
    /// `bench sizes`: half the discs of radius 1, half of radius 2.
    #[serde(rename = "1:2")]
    Mix2,
    /// `bench sizes`: the counterpart of a 1 : 2 table with discs of one size.
    #[serde(rename = "1:2 as one size")]
    Mix2Uniform,
    /// Fig. 6: the optimum has two extra actions.
    #[serde(rename = "2-buffer")]
    TwoBuffer,
    /// Fig. 4: no instance could be generated.
    #[serde(rename = "F")]
    Failed,
    /// Fig. 4: DFS_DP found a monotone plan.
    #[serde(rename = "M")]
    Monotone,
    /// Fig. 4: DFS_DP proved that no monotone plan exists.
    #[serde(rename = "Non-M")]
    NonMonotone,
    /// Fig. 6: classified, but neither 1- nor 2-buffer.
    #[serde(rename = "other")]
    Other,
    /// Fig. 4: DFS_DP did not decide within the limit.
    #[serde(rename = "undecided")]
    Undecided,
    /// `bench hetetoro`: discs of one size.
    #[serde(rename = "identical_discs")]
    IdenticalDiscs,
    /// `bench hetetoro`: discs of two sizes.
    #[serde(rename = "two_sized_discs")]
    TwoSizedDiscs,
    /// `bench hetetoro`: ellipses.
    #[serde(rename = "various_ellipses")]
    Ellipses,
    /// `bench hetetoro`: rectangles of various sides.
    #[serde(rename = "various_sticks")]
    Sticks,
    /// `bench hetetoro`: thin rectangles.
    #[serde(rename = "thin_sticks")]
    ThinSticks,
    /// `bench hetetoro`: rectangles and ellipses mixed.
    #[serde(rename = "random_general")]
    General,
    /// `bench hetetoro`: polyominoes.
    #[serde(rename = "Tetris0")]
    Tetris,
    /// `bench hetetoro`: outlines of household objects (first set).
    #[serde(rename = "YCB0")]
    Ycb0,
    /// `bench hetetoro`: outlines of household objects (second set).
    #[serde(rename = "YCB1")]
    Ycb1,
}

impl Class {
    /// The name used in CSV files and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Class::None => "",
            Class::Monotone => "M",
            Class::NonMonotone => "Non-M",
            Class::Failed => "F",
            Class::Undecided => "undecided",
            Class::OneBuffer => "1-buffer",
            Class::Mix15 => "1:1.5",
            Class::Mix15Uniform => "1:1.5 as one size",
            Class::Mix2 => "1:2",
            Class::Mix2Uniform => "1:2 as one size",
            Class::TwoBuffer => "2-buffer",
            Class::Other => "other",
            Class::IdenticalDiscs => "identical_discs",
            Class::TwoSizedDiscs => "two_sized_discs",
            Class::Ellipses => "various_ellipses",
            Class::Sticks => "various_sticks",
            Class::ThinSticks => "thin_sticks",
            Class::General => "random_general",
            Class::Tetris => "Tetris0",
            Class::Ycb0 => "YCB0",
            Class::Ycb1 => "YCB1",
        }
    }
}

impl fmt::Display for Class {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One planner run to make.
#[derive(Clone)]
pub struct Task {
    /// Experiment name (`fig5`, ...).
    pub experiment: String,
    /// Instance identifier (its file name without extension).
    pub instance_id: String,
    /// The instance.
    pub instance: Arc<Instance>,
    /// The instance's class, when known.
    pub class: Class,
    /// Seed the instance was generated with (and the planner's seed).
    pub seed: u64,
    /// Planner registry name.
    pub planner: String,
    /// The density of the cell the run counts in, when it is not the
    /// instance's own (a benchmark's nominal density: its tables' measured
    /// densities scatter around it).
    pub density: Option<f64>,
}

/// One result row: the raw data of every figure.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Row {
    /// Experiment name.
    pub experiment: String,
    /// Planner registry name.
    pub planner: String,
    /// The planner's settings, as JSON.
    pub config: String,
    /// Seed of the instance (and of the planner).
    pub seed: u64,
    /// Instance identifier.
    pub instance: String,
    /// Number of objects.
    pub objects: usize,
    /// The paper's density.
    pub density: f64,
    /// Class of the instance, if known.
    pub class: Class,
    /// Outcome. Rows of instances that could not be generated (Fig. 4) say
    /// `exhausted`: the generator ran out of its attempts.
    pub status: Status,
    /// Actions of the plan (0 unless solved).
    pub actions: usize,
    /// Buffers used by the plan.
    pub buffers: usize,
    /// Wall-clock seconds, region graph included.
    pub time_s: f64,
    /// Peak heap bytes during the run (empty when not measured).
    pub peak_mem_bytes: Option<usize>,
    /// Regions of the instance's region graph (0 if it was never built).
    pub regions: usize,
    /// The lower bound on the actions of every plan (see `planners::bounds`).
    pub lower_bound: Option<usize>,
    /// Actions above the lower bound, when solved.
    pub gap: Option<usize>,
    /// The in-plane lower bound (see `planners::bounds`), at least
    /// [`Row::lower_bound`] (empty in rows written before it existed).
    #[serde(default)]
    pub plane_lower_bound: Option<usize>,
    /// Actions above the in-plane lower bound, when solved.
    #[serde(default)]
    pub plane_gap: Option<usize>,
    /// Seconds to the first plan, for planners that keep improving it.
    pub first_plan_s: Option<f64>,
    /// The time limit of the run.
    pub time_limit_s: f64,
}

/// What each run of a benchmark may spend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Seconds from the run's own start.
    pub seconds: f64,
    /// Search nodes (see [`Limits::max_nodes`]); `None` for no node budget.
    pub nodes: Option<u64>,
}

impl Budget {
    fn limits(&self) -> Limits {
        Limits::new(Some(self.seconds), self.nodes, false)
    }
}

/// Solves every task on `threads` threads (0: all cores), each within `budget`
/// from its own start, with a progress bar on stderr when `progress` is set.
///
/// # Errors
/// [`BenchError::Threads`] when the threads cannot start.
///
/// # Panics
/// When a task names an unknown planner, or a solved plan fails the checker
/// (which [`planners::solve`] already prevents).
pub fn run(
    tasks: &[Task],
    budget: Budget,
    threads: usize,
    progress: bool,
) -> Result<Vec<Row>, BenchError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| BenchError::Threads {
            threads,
            reason: e.to_string(),
        })?;
    let bar = if progress {
        let b = ProgressBar::new(tasks.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
                .expect("template")
                .progress_chars("=> "),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let rows = pool.install(|| {
        tasks
            .par_iter()
            .map(|t| {
                let row = run_one(t, budget);
                bar.inc(1);
                bar.set_message(format!("{} {}: {}", t.planner, t.instance_id, row.status));
                row
            })
            .collect()
    });
    bar.finish_and_clear();
    Ok(rows)
}

/// Runs one task.
pub(crate) fn run_one(t: &Task, budget: Budget) -> Row {
    let planner = planners::by_name(&t.planner).unwrap_or_else(|e| panic!("{e}"));
    let baseline = memory::current();
    memory::reset();
    let ctx = Context::new(&t.instance, t.seed);
    let plan = planners::solve(planner.as_ref(), &ctx, &budget.limits());
    let peak = memory::peak_bytes(baseline);
    assert!(
        check(&t.instance, &plan).is_ok(),
        "planners::solve returned an unchecked plan"
    );
    Row {
        experiment: t.experiment.clone(),
        planner: t.planner.clone(),
        config: planners::config_of(&ctx.run_config(planner.as_ref())).to_string(),
        seed: t.seed,
        instance: t.instance_id.clone(),
        objects: t.instance.n(),
        density: (t.density.unwrap_or_else(|| t.instance.density()) * 1e6).round() / 1e6,
        class: t.class,
        status: plan.status,
        actions: plan.actions.len(),
        buffers: if plan.status == Status::Solved {
            plan.buffers_used()
        } else {
            0
        },
        time_s: plan.stats.time_s.unwrap_or(0.0),
        peak_mem_bytes: peak,
        regions: plan.stats.regions.unwrap_or(0),
        lower_bound: plan.stats.lower_bound,
        gap: gap(&plan, plan.stats.lower_bound),
        plane_lower_bound: plan.stats.plane_lower_bound,
        plane_gap: gap(&plan, plan.stats.plane_lower_bound),
        first_plan_s: plan.stats.first_plan_s,
        time_limit_s: budget.seconds,
    }
}

/// Actions of a solved plan above the bound `lb`.
fn gap(plan: &crate::plan::Plan, lb: Option<usize>) -> Option<usize> {
    lb.filter(|_| plan.status == Status::Solved)
        .map(|lb| plan.actions.len().saturating_sub(lb))
}

/// Writes rows as CSV.
///
/// # Errors
/// [`BenchError::Csv`] when the file cannot be written.
pub fn write_csv(rows: &[Row], path: &Path) -> Result<(), BenchError> {
    let csv_err = |e: &dyn fmt::Display| BenchError::Csv {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut w = csv::Writer::from_path(path).map_err(|e| csv_err(&e))?;
    for r in rows {
        w.serialize(r).map_err(|e| csv_err(&e))?;
    }
    w.flush().map_err(|e| csv_err(&e))
}

/// Reads rows written by [`write_csv`].
///
/// # Errors
/// [`BenchError::Csv`] for unreadable files and rows of another format.
pub fn read_csv(path: &Path) -> Result<Vec<Row>, BenchError> {
    let csv_err = |e: csv::Error| BenchError::Csv {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut r = csv::Reader::from_path(path).map_err(csv_err)?;
    r.deserialize()
        .collect::<Result<Vec<Row>, _>>()
        .map_err(csv_err)
}

/// Aggregate of the rows of one planner in one cell of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Cell {
    /// Runs.
    pub(crate) runs: usize,
    /// Runs that ended `solved`.
    pub(crate) solved: usize,
    /// Runs that ended with a proof (`not_monotone` or `infeasible`).
    pub(crate) proved: usize,
    /// Median seconds over all runs.
    pub(crate) median_s: f64,
    /// Mean seconds over all runs.
    pub(crate) mean_s: f64,
    /// Longest run.
    pub(crate) max_s: f64,
    /// Mean actions over solved runs.
    pub(crate) mean_actions: f64,
    /// Mean buffers over solved runs.
    pub(crate) mean_buffers: f64,
    /// Median seconds to the first plan over solved runs (an anytime planner's
    /// `first_plan_s`, the whole run for the others).
    pub(crate) median_first_s: f64,
    /// Mean gap (actions minus the lower bound) over solved runs.
    pub(crate) mean_gap: f64,
    /// Mean gap to the in-plane lower bound over solved runs.
    pub(crate) mean_plane_gap: f64,
}

/// The key of a [`Cell`]: density (three decimals), objects, class, planner.
pub(crate) type CellKey = (String, usize, Class, String);

/// Groups rows by (density, objects, class, planner).
pub(crate) fn summarise(rows: &[Row]) -> BTreeMap<CellKey, Cell> {
    let mut groups: BTreeMap<CellKey, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        groups
            .entry((
                format!("{:.3}", r.density),
                r.objects,
                r.class,
                r.planner.clone(),
            ))
            .or_default()
            .push(r);
    }
    groups
        .into_iter()
        .map(|(k, rs)| {
            let mut times: Vec<f64> = rs.iter().map(|r| r.time_s).collect();
            times.sort_by(f64::total_cmp);
            let solved: Vec<&&Row> = rs.iter().filter(|r| r.status == Status::Solved).collect();
            let mean = |f: &dyn Fn(&Row) -> f64| {
                if solved.is_empty() {
                    f64::NAN
                } else {
                    solved.iter().map(|r| f(r)).sum::<f64>() / solved.len() as f64
                }
            };
            let cell = Cell {
                runs: rs.len(),
                solved: solved.len(),
                proved: rs
                    .iter()
                    .filter(|r| matches!(r.status, Status::NotMonotone | Status::Infeasible))
                    .count(),
                median_s: median(&times),
                mean_s: times.iter().sum::<f64>() / times.len() as f64,
                max_s: *times.last().unwrap(),
                mean_actions: mean(&|r| r.actions as f64),
                mean_buffers: mean(&|r| r.buffers as f64),
                median_first_s: {
                    let mut first: Vec<f64> = solved
                        .iter()
                        .map(|r| r.first_plan_s.unwrap_or(r.time_s))
                        .collect();
                    first.sort_by(f64::total_cmp);
                    median(&first)
                },
                mean_gap: mean(&|r| r.gap.map_or(f64::NAN, |g| g as f64)),
                mean_plane_gap: mean(&|r| r.plane_gap.map_or(f64::NAN, |g| g as f64)),
            };
            (k, cell)
        })
        .collect()
}

/// Median of sorted values.
pub(crate) fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// A Markdown table of [`summarise`]: success counts both plans and proofs when
/// `proofs_count` (the monotone experiments), only plans otherwise.
pub(crate) fn markdown(rows: &[Row], proofs_count: bool) -> String {
    let mut s = String::from(
        "| density | objects | class | planner | runs | success | solved | proved | median s | mean s | max s | first plan median s | mean actions | mean gap | mean gap (plane) | mean buffers |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for ((d, n, class, planner), c) in summarise(rows) {
        let ok = c.solved + if proofs_count { c.proved } else { 0 };
        s.push_str(&format!(
            "| {d} | {n} | {} | {planner} | {} | {:.0}% | {} | {} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {} | {} |\n",
            if class == Class::None { "-" } else { class.as_str() },
            c.runs,
            100.0 * ok as f64 / c.runs as f64,
            c.solved,
            c.proved,
            c.median_s,
            c.mean_s,
            c.max_s,
            fmt_opt(c.median_first_s, 3),
            fmt_opt(c.mean_actions, 2),
            fmt_opt(c.mean_gap, 2),
            fmt_opt(c.mean_plane_gap, 2),
            fmt_opt(c.mean_buffers, 2),
        ));
    }
    s
}

/// `x` with `digits` decimals, `-` when there is no value (NaN).
fn fmt_opt(x: f64, digits: usize) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{x:.digits$}")
    }
}

/// Keeps the tasks of shard `k` of `n` (1-based), by index modulo `n`.
pub(crate) fn shard(tasks: Vec<Task>, k: usize, n: usize) -> Vec<Task> {
    tasks
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % n == k - 1)
        .map(|(_, t)| t)
        .collect()
}
