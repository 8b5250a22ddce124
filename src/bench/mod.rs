//! The paper's experiments: runs -> rows -> CSV -> tables (and plots).
//!
//! A benchmark is a list of [`Task`]s (one instance, one planner). [`run`] solves
//! them in parallel, each with its own deadline taken when the task starts, and
//! returns one [`Row`] per task; rows go to CSV, and [`summarise`] groups them.

pub mod experiments;
pub mod memory;
pub mod plot;

use crate::instance::Instance;
use crate::plan::{Status, check};
use crate::planners::{self, Context, Limits};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// One planner run to make.
#[derive(Clone)]
pub struct Task {
    /// Experiment name (`fig5`, ...).
    pub experiment: String,
    /// Instance identifier (its file name without extension).
    pub instance_id: String,
    /// The instance.
    pub instance: Arc<Instance>,
    /// The instance's class, when known (e.g. `1-buffer`).
    pub class: String,
    /// Seed the instance was generated with (and the planner's seed).
    pub seed: u64,
    /// Planner registry name.
    pub planner: String,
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
    pub class: String,
    /// Outcome.
    pub status: String,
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
    /// The time limit of the run.
    pub time_limit_s: f64,
}

/// Solves every task on `threads` threads (0: all cores), each within `time_limit`
/// seconds of its own start, with a progress bar on stderr when `progress` is set.
///
/// # Panics
/// When a task names an unknown planner, or a solved plan fails the checker
/// (which [`planners::solve`] already prevents).
pub fn run(tasks: &[Task], time_limit: f64, threads: usize, progress: bool) -> Vec<Row> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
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
                let row = run_one(t, time_limit);
                bar.inc(1);
                bar.set_message(format!("{} {}: {}", t.planner, t.instance_id, row.status));
                row
            })
            .collect()
    });
    bar.finish_and_clear();
    rows
}

/// Runs one task.
pub fn run_one(t: &Task, time_limit: f64) -> Row {
    let planner =
        planners::by_name(&t.planner).unwrap_or_else(|| panic!("unknown planner {}", t.planner));
    let baseline = memory::current();
    memory::reset();
    let ctx = Context::new(&t.instance, t.seed);
    let plan = planners::solve(planner.as_ref(), &ctx, &Limits::with_time(Some(time_limit)));
    let peak = memory::peak_bytes(baseline);
    assert!(
        check(&t.instance, &plan).is_ok(),
        "planners::solve returned an unchecked plan"
    );
    let stat = |k: &str| plan.stats.get(k).and_then(|v| v.as_f64()).unwrap_or(0.0);
    Row {
        experiment: t.experiment.clone(),
        planner: t.planner.clone(),
        config: planner.config().to_string(),
        seed: t.seed,
        instance: t.instance_id.clone(),
        objects: t.instance.n(),
        density: (t.instance.density() * 1e6).round() / 1e6,
        class: t.class.clone(),
        status: plan.status.to_string(),
        actions: plan.actions.len(),
        buffers: if plan.status == Status::Solved {
            plan.buffers_used()
        } else {
            0
        },
        time_s: stat("time_s"),
        peak_mem_bytes: peak,
        regions: stat("regions") as usize,
        time_limit_s: time_limit,
    }
}

/// Writes rows as CSV.
///
/// # Errors
/// I/O errors.
pub fn write_csv(rows: &[Row], path: &Path) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()
}

/// Reads rows written by [`write_csv`].
///
/// # Errors
/// I/O and format errors, as text.
pub fn read_csv(path: &Path) -> Result<Vec<Row>, String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    r.deserialize()
        .collect::<Result<Vec<Row>, _>>()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Aggregate of the rows of one planner in one cell of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Runs.
    pub runs: usize,
    /// Runs that ended `solved`.
    pub solved: usize,
    /// Runs that ended with a proof (`not_monotone` or `infeasible`).
    pub proved: usize,
    /// Median seconds over all runs.
    pub median_s: f64,
    /// Mean seconds over all runs.
    pub mean_s: f64,
    /// Longest run.
    pub max_s: f64,
    /// Mean actions over solved runs.
    pub mean_actions: f64,
    /// Mean buffers over solved runs.
    pub mean_buffers: f64,
}

/// Groups rows by (density, objects, class, planner).
pub fn summarise(rows: &[Row]) -> BTreeMap<(String, usize, String, String), Cell> {
    let mut groups: BTreeMap<(String, usize, String, String), Vec<&Row>> = BTreeMap::new();
    for r in rows {
        groups
            .entry((
                format!("{:.3}", r.density),
                r.objects,
                r.class.clone(),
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
            let solved: Vec<&&Row> = rs.iter().filter(|r| r.status == "solved").collect();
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
                    .filter(|r| r.status == "not_monotone" || r.status == "infeasible")
                    .count(),
                median_s: median(&times),
                mean_s: times.iter().sum::<f64>() / times.len() as f64,
                max_s: *times.last().unwrap(),
                mean_actions: mean(&|r| r.actions as f64),
                mean_buffers: mean(&|r| r.buffers as f64),
            };
            (k, cell)
        })
        .collect()
}

/// Median of sorted values.
pub fn median(sorted: &[f64]) -> f64 {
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
pub fn markdown(rows: &[Row], proofs_count: bool) -> String {
    let mut s = String::from(
        "| density | objects | class | planner | runs | success | solved | proved | median s | mean s | max s | mean actions | mean buffers |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for ((d, n, class, planner), c) in summarise(rows) {
        let ok = c.solved + if proofs_count { c.proved } else { 0 };
        s.push_str(&format!(
            "| {d} | {n} | {} | {planner} | {} | {:.0}% | {} | {} | {:.3} | {:.3} | {:.3} | {} | {} |\n",
            if class.is_empty() { "-" } else { &class },
            c.runs,
            100.0 * ok as f64 / c.runs as f64,
            c.solved,
            c.proved,
            c.median_s,
            c.mean_s,
            c.max_s,
            fmt_opt(c.mean_actions),
            fmt_opt(c.mean_buffers),
        ));
    }
    s
}

fn fmt_opt(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{x:.2}")
    }
}

/// Keeps the tasks of shard `k` of `n` (1-based), by index modulo `n`.
pub fn shard(tasks: Vec<Task>, k: usize, n: usize) -> Vec<Task> {
    tasks
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % n == k - 1)
        .map(|(_, t)| t)
        .collect()
}
