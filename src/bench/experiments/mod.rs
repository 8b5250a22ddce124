//! The experiments of the paper's Sec. VII as task lists, one file per figure,
//! each with its setting (the paper's, and a quick version).

mod fig4;
mod fig5;
mod fig6;
mod merge;
mod sweep;
mod trlb;

pub use fig4::fig4;
pub use fig5::fig5;
pub use fig6::fig6;
pub use merge::{merge, merge_rows, read_rows};
pub use sweep::sweep;
pub use trlb::{DEFAULT_DATASET, check_dataset, trlb};

use super::plot::{Chart, Series, figure};
use super::{
    BenchError, Budget, Cell, CellKey, Class, Row, Task, markdown, run, shard, summarise, write_csv,
};
use crate::generate::{GenerateSpec, generate};
use crate::instance::Instance;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Settings shared by every experiment; `None` fields take the experiment's defaults.
#[derive(Clone, Debug, Default)]
pub struct BenchOptions {
    /// The reduced version (a few minutes).
    pub quick: bool,
    /// Per-run time limit in seconds.
    pub time_limit: Option<f64>,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Where files go.
    pub out: PathBuf,
    /// Planners to run.
    pub planners: Option<Vec<String>>,
    /// Object counts.
    pub objects: Option<Vec<usize>>,
    /// Densities.
    pub densities: Option<Vec<f64>>,
    /// Instances per (density, objects) cell.
    pub instances: Option<usize>,
    /// Run only shard `k` of `n` (1-based).
    pub shard: Option<(usize, usize)>,
    /// Search nodes per run (`None`: no node budget); makes results independent
    /// of machine speed when the time limit is generous.
    pub max_nodes: Option<u64>,
    /// Show a progress bar.
    pub progress: bool,
}

impl BenchOptions {
    /// The budget of each run with time limit `seconds`.
    pub(crate) fn budget(&self, seconds: f64) -> Budget {
        Budget {
            seconds,
            nodes: self.max_nodes,
        }
    }
}

/// The setting of one experiment: its defaults, then the options' overrides.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Spec {
    /// Densities.
    pub(crate) densities: Vec<f64>,
    /// Object counts.
    pub(crate) objects: Vec<usize>,
    /// Instances (or arrangement pairs) per (density, objects) cell.
    pub(crate) instances: usize,
    /// Per-run time limit in seconds.
    pub(crate) time_limit: f64,
    /// Planners to run.
    pub(crate) planners: Vec<String>,
}

impl Spec {
    /// The spec with every setting the options give replaced.
    pub(crate) fn with_options(self, opts: &BenchOptions) -> Spec {
        Spec {
            densities: opts.densities.clone().unwrap_or(self.densities),
            objects: opts.objects.clone().unwrap_or(self.objects),
            instances: opts.instances.unwrap_or(self.instances),
            time_limit: opts.time_limit.unwrap_or(self.time_limit),
            planners: opts.planners.clone().unwrap_or(self.planners),
        }
    }
}

/// What an experiment wrote.
pub struct Report {
    /// The rows.
    pub rows: Vec<Row>,
    /// The Markdown table.
    pub table: String,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Deterministic seed of instance `k` of a cell: the experiment's number, the
/// density in thousandths, the object count and `k`, each in its own decimal
/// digits, so that seeds are readable and no two cells share one.
pub(crate) fn cell_seed(experiment: u64, density: f64, n: usize, k: usize) -> u64 {
    experiment * 1_000_000_000
        + (density * 1000.0).round() as u64 * 1_000_000
        + n as u64 * 1000
        + k as u64
}

/// Writes `inst` as `dir/id.json`.
fn write_instance(dir: &Path, id: &str, inst: &Instance) -> Result<(), BenchError> {
    std::fs::create_dir_all(dir).map_err(BenchError::io(dir))?;
    let path = dir.join(format!("{id}.json"));
    std::fs::write(&path, inst.to_json()).map_err(BenchError::io(&path))
}

/// The seeded generated instance `k` of the cell `(density, n)` of experiment
/// number `experiment`, written to the output's `instances/` folder as
/// `{name}_d{density}_n{n}_{k}.json`, with one task per planner.
fn generated_tasks(
    name: &str,
    experiment: u64,
    spec: &Spec,
    opts: &BenchOptions,
) -> Result<Vec<Task>, BenchError> {
    let inst_dir = opts.out.join("instances");
    let mut tasks = Vec::new();
    for &d in &spec.densities {
        for &n in &spec.objects {
            for k in 0..spec.instances {
                let seed = cell_seed(experiment, d, n, k);
                let inst = generate(&GenerateSpec {
                    objects: n,
                    density: d,
                    seed,
                    workspace_width: None,
                })?;
                let id = format!("{name}_d{d}_n{n}_{k:02}");
                write_instance(&inst_dir, &id, &inst)?;
                let inst = Arc::new(inst);
                for p in &spec.planners {
                    tasks.push(Task {
                        experiment: name.into(),
                        instance_id: id.clone(),
                        instance: inst.clone(),
                        class: Class::None,
                        seed,
                        planner: p.clone(),
                    });
                }
            }
        }
    }
    Ok(tasks)
}

/// One line per planner of `f(cell)` against the number of objects, over the
/// cells whose (density, class) `keep` accepts.
fn by_objects(
    cells: &BTreeMap<CellKey, Cell>,
    planners: &[String],
    keep: impl Fn(&String, Class) -> bool,
    f: &dyn Fn(&Cell) -> f64,
) -> Vec<Series> {
    planners
        .iter()
        .map(|p| Series {
            name: p.clone(),
            points: cells
                .iter()
                .filter(|((d, _, class, pp), _)| pp == p && keep(d, *class))
                .map(|((_, n, _, _), c)| (*n as f64, f(c)))
                .collect(),
        })
        .collect()
}

/// Runs the tasks (or this shard of them) and writes CSV, table and figure.
fn finish(
    name: &str,
    opts: &BenchOptions,
    tasks: Vec<Task>,
    limit: f64,
    proofs_count: bool,
    draw: impl Fn(&[Row]) -> String,
) -> Result<Report, BenchError> {
    let tasks = match opts.shard {
        Some((k, n)) => shard(tasks, k, n),
        None => tasks,
    };
    let rows = run(&tasks, opts.budget(limit), opts.threads, opts.progress)?;
    let name = format!("{name}{}", shard_suffix(opts));
    write_outputs(&name, opts, rows, proofs_count, draw)
}

fn shard_suffix(opts: &BenchOptions) -> String {
    opts.shard
        .map(|(k, n)| format!(".shard{k}of{n}"))
        .unwrap_or_default()
}

/// Success rate and median time against n, one row of charts per density.
pub(crate) fn per_density_figure(title: &str, rows: &[Row], planners: &[String]) -> String {
    let cells = summarise(rows);
    let mut densities: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
    densities.dedup();
    let mut charts = Vec::new();
    for d in densities {
        let series = |f: &dyn Fn(&Cell) -> f64| by_objects(&cells, planners, |dd, _| *dd == d, f);
        charts.push(Chart::by_objects(
            format!("solved share, density {d}"),
            "solved",
            series(&|c| c.solved as f64 / c.runs as f64),
            false,
        ));
        charts.push(Chart::by_objects(
            format!("median time, density {d}"),
            "seconds",
            series(&|c| c.median_s),
            true,
        ));
    }
    figure(title, &charts, 2)
}

/// Writes rows, their table and their figure as `NAME.csv`, `.md`, `.svg`.
fn write_outputs(
    name: &str,
    opts: &BenchOptions,
    rows: Vec<Row>,
    proofs_count: bool,
    draw: impl Fn(&[Row]) -> String,
) -> Result<Report, BenchError> {
    let csv = opts.out.join(format!("{name}.csv"));
    write_csv(&rows, &csv)?;
    let table = markdown(&rows, proofs_count);
    let md = opts.out.join(format!("{name}.md"));
    std::fs::write(&md, &table).map_err(BenchError::io(&md))?;
    let svg = opts.out.join(format!("{name}.svg"));
    std::fs::write(&svg, draw(&rows)).map_err(BenchError::io(&svg))?;
    Ok(Report {
        rows,
        table,
        files: vec![csv, md, svg],
    })
}
