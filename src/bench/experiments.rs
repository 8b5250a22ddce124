//! The experiments of the paper's Sec. VII as task lists, with their figures.

use super::plot::{Chart, Series, figure};
use super::{Row, Task, markdown, run, shard, summarise, write_csv};
use crate::generate::{GenerateSpec, generate};
use crate::instance::Instance;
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
    /// Show a progress bar.
    pub progress: bool,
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

/// Deterministic seed of instance `k` of a cell.
pub fn cell_seed(experiment: u64, density: f64, n: usize, k: usize) -> u64 {
    experiment * 1_000_000_000
        + (density * 1000.0).round() as u64 * 1_000_000
        + n as u64 * 1000
        + k as u64
}

fn write_instance(dir: &Path, id: &str, inst: &Instance) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join(format!("{id}.json")), inst.to_json())
}

/// Fig. 5: monotone planners on a square workspace at densities 0.1 and 0.2,
/// n = 10, 20, 30, 20 instances each, 500 s per run. Success counts plans and
/// proofs of non-monotonicity alike (the planner *determined* monotonicity).
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn fig5(opts: &BenchOptions) -> Result<Report, String> {
    let densities = opts.densities.clone().unwrap_or(vec![0.1, 0.2]);
    let ns = opts.objects.clone().unwrap_or(vec![10, 20, 30]);
    let count = opts.instances.unwrap_or(if opts.quick { 5 } else { 20 });
    let limit = opts
        .time_limit
        .unwrap_or(if opts.quick { 10.0 } else { 500.0 });
    let planners = opts
        .planners
        .clone()
        .unwrap_or(["dfs-dp", "mrs", "fmrs", "ip"].map(String::from).to_vec());
    let mut tasks = Vec::new();
    let inst_dir = opts.out.join("instances");
    for &d in &densities {
        for &n in &ns {
            for k in 0..count {
                let seed = cell_seed(5, d, n, k);
                let inst = generate(&GenerateSpec {
                    objects: n,
                    density: d,
                    seed,
                    workspace_width: None,
                })
                .map_err(|e| e.to_string())?;
                let id = format!("fig5_d{d}_n{n}_{k:02}");
                write_instance(&inst_dir, &id, &inst).map_err(|e| e.to_string())?;
                let inst = Arc::new(inst);
                for p in &planners {
                    tasks.push(Task {
                        experiment: "fig5".into(),
                        instance_id: id.clone(),
                        instance: inst.clone(),
                        class: String::new(),
                        seed,
                        planner: p.clone(),
                    });
                }
            }
        }
    }
    finish("fig5", opts, tasks, limit, true, |rows| {
        fig5_figure(rows, &densities, &planners)
    })
}

fn fig5_figure(rows: &[Row], densities: &[f64], planners: &[String]) -> String {
    let cells = summarise(rows);
    let mut charts = Vec::new();
    for &d in densities {
        let key = format!("{d:.3}");
        let series = |f: &dyn Fn(&super::Cell) -> f64| -> Vec<Series> {
            planners
                .iter()
                .map(|p| Series {
                    name: p.clone(),
                    points: cells
                        .iter()
                        .filter(|((dd, _, _, pp), _)| *dd == key && pp == p)
                        .map(|((_, n, _, _), c)| (*n as f64, f(c)))
                        .collect(),
                })
                .collect()
        };
        charts.push(Chart {
            title: format!("success rate, density {d}"),
            x_label: "objects".into(),
            y_label: "success rate".into(),
            series: series(&|c| (c.solved + c.proved) as f64 / c.runs as f64),
            log_y: false,
        });
        charts.push(Chart {
            title: format!("mean time, density {d}"),
            x_label: "objects".into(),
            y_label: "seconds".into(),
            series: series(&|c| c.mean_s),
            log_y: true,
        });
    }
    figure("Fig. 5: monotone planners", &charts, 2)
}

/// Runs the tasks (or this shard of them) and writes CSV, table and figure.
fn finish(
    name: &str,
    opts: &BenchOptions,
    tasks: Vec<Task>,
    limit: f64,
    proofs_count: bool,
    draw: impl Fn(&[Row]) -> String,
) -> Result<Report, String> {
    let tasks = match opts.shard {
        Some((k, n)) => shard(tasks, k, n),
        None => tasks,
    };
    let rows = run(&tasks, limit, opts.threads, opts.progress);
    let suffix = opts
        .shard
        .map(|(k, n)| format!(".shard{k}of{n}"))
        .unwrap_or_default();
    let csv = opts.out.join(format!("{name}{suffix}.csv"));
    write_csv(&rows, &csv).map_err(|e| e.to_string())?;
    let table = markdown(&rows, proofs_count);
    let md = opts.out.join(format!("{name}{suffix}.md"));
    std::fs::write(&md, &table).map_err(|e| e.to_string())?;
    let svg = opts.out.join(format!("{name}{suffix}.svg"));
    std::fs::write(&svg, draw(&rows)).map_err(|e| e.to_string())?;
    Ok(Report {
        rows,
        table,
        files: vec![csv, md, svg],
    })
}
