//! The experiments of the paper's Sec. VII as task lists, one file per figure,
//! each with its setting (the paper's, and a quick version).

mod fig4;
mod fig5;
mod fig6;
mod hetetoro;
mod limits;
mod merge;
mod scale;
mod sizes;
mod sweep;
mod trlb;

pub use fig4::fig4;
pub use fig5::fig5;
pub use fig6::fig6;
pub use hetetoro::hetetoro;
pub use limits::limits;
pub use merge::{merge_rows, read_rows};
pub use scale::scale;
pub use sizes::sizes;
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

/// Deterministic seed of instance `k` of a cell. While `k` and `n` are below
/// a thousand and the density is a whole number of thousandths, the seed is
/// readable: the experiment's number, the density in thousandths, `n` and `k`
/// in their own decimal digits (`6_225_010_003`: Fig. 6, density 0.225, 10
/// objects, instance 3). Past that, the top bit is set and the same four
/// fields are packed in bits of their own (4 bits for the experiment, 20 for
/// the density in millionths, 20 for `n`, 19 for `k`). Either way no two cells
/// share a seed, as long as their densities differ by a millionth at least.
///
/// # Panics
/// When an argument is past its field (experiment 16, `n` 2^20, `k` 2^19, a
/// density of 1): no experiment comes near them.
pub(crate) fn cell_seed(experiment: u64, density: f64, n: usize, k: usize) -> u64 {
    let milli = density * 1000.0;
    if k < 1000 && n < 1000 && (milli - milli.round()).abs() < 1e-9 {
        return experiment * 1_000_000_000
            + milli.round() as u64 * 1_000_000
            + n as u64 * 1000
            + k as u64;
    }
    let micro = (density * 1e6).round() as u64;
    assert!(
        experiment < 16 && micro < 1 << 20 && n < 1 << 20 && k < 1 << 19,
        "cell ({experiment}, {density}, {n}, {k}) past the seed's fields"
    );
    1 << 63 | experiment << 59 | micro << 39 | (n as u64) << 19 | k as u64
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
                    sizes: Vec::new(),
                    shapes: Vec::new(),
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
                        density: None,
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
    keep: &dyn Fn(&String, Class) -> bool,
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

/// One chart of a figure: what it plots of each cell.
pub(crate) struct Metric {
    /// The chart's title, before the group's label.
    pub title: &'static str,
    /// The y axis.
    pub y_label: &'static str,
    /// The value of a cell.
    pub value: fn(&Cell) -> f64,
    /// Log scale.
    pub log_y: bool,
}

/// The share of runs that solved or proved their answer (`not_monotone`).
pub(crate) const SUCCESS: Metric = Metric {
    title: "success rate",
    y_label: "success rate",
    value: |c| (c.solved + c.proved) as f64 / c.runs as f64,
    log_y: false,
};
/// The mean time of the runs.
pub(crate) const MEAN_TIME: Metric = Metric {
    title: "mean time",
    y_label: "seconds",
    value: |c| c.mean_s,
    log_y: true,
};

/// Which cells, by (density, class), a group of charts shows.
pub(crate) type Keep = Box<dyn Fn(&String, Class) -> bool>;

/// The charts of a figure: for each group (a label and the cells it keeps),
/// one chart per metric, each a line per planner against the number of
/// objects.
pub(crate) fn charts(
    cells: &BTreeMap<CellKey, Cell>,
    planners: &[String],
    groups: &[(String, Keep)],
    metrics: &[Metric],
) -> Vec<Chart> {
    let mut charts = Vec::new();
    for (label, keep) in groups {
        for m in metrics {
            charts.push(Chart::by_objects(
                format!("{}, {label}", m.title),
                m.y_label,
                by_objects(cells, planners, keep, &m.value),
                m.log_y,
            ));
        }
    }
    charts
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
    let groups: Vec<(String, Keep)> = densities
        .into_iter()
        .map(|d| {
            (
                format!("density {d}"),
                Box::new(move |dd: &String, _| *dd == d) as Keep,
            )
        })
        .collect();
    let metrics = [
        Metric {
            title: "solved share",
            y_label: "solved",
            value: |c| c.solved as f64 / c.runs as f64,
            ..SUCCESS
        },
        Metric {
            title: "median time",
            value: |c| c.median_s,
            ..MEAN_TIME
        },
    ];
    figure(title, &charts(&cells, planners, &groups, &metrics), 2)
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

#[cfg(test)]
mod tests {
    use super::cell_seed;

    #[test]
    fn no_two_cells_share_a_seed() {
        assert_eq!(cell_seed(6, 0.225, 10, 3), 6_225_010_003);
        let mut seen = std::collections::HashSet::new();
        for experiment in [4, 5, 6] {
            for density in [0.1, 0.2, 0.225, 0.2255, 0.3] {
                for n in [10, 999, 1000, 2000] {
                    for k in [0, 1, 999, 1000, 1001, 40_000] {
                        assert!(
                            seen.insert(cell_seed(experiment, density, n, k)),
                            "({experiment}, {density}, {n}, {k})"
                        );
                    }
                }
            }
        }
    }
}
