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

/// One line per planner of `f(cell)` against the number of objects, over the
/// cells whose (density, class) `keep` accepts.
fn by_objects(
    cells: &std::collections::BTreeMap<(String, usize, String, String), super::Cell>,
    planners: &[String],
    keep: impl Fn(&String, &String) -> bool,
    f: &dyn Fn(&super::Cell) -> f64,
) -> Vec<Series> {
    planners
        .iter()
        .map(|p| Series {
            name: p.clone(),
            points: cells
                .iter()
                .filter(|((d, _, class, pp), _)| pp == p && keep(d, class))
                .map(|((_, n, _, _), c)| (*n as f64, f(c)))
                .collect(),
        })
        .collect()
}

fn fig5_figure(rows: &[Row], densities: &[f64], planners: &[String]) -> String {
    let cells = summarise(rows);
    let mut charts = Vec::new();
    for &d in densities {
        let key = format!("{d:.3}");
        let series =
            |f: &dyn Fn(&super::Cell) -> f64| by_objects(&cells, planners, |dd, _| *dd == key, f);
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
    let name = format!("{name}{}", shard_suffix(opts));
    write_outputs(&name, opts, rows, proofs_count, draw)
}

fn shard_suffix(opts: &BenchOptions) -> String {
    opts.shard
        .map(|(k, n)| format!(".shard{k}of{n}"))
        .unwrap_or_default()
}

/// Beyond the paper's sizes: planners (default `informed`) on generated
/// instances at the given densities (default 0.3) and object counts (default 30
/// and 50), `instances` each (default 10), 60 s per run.
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn sweep(opts: &BenchOptions) -> Result<Report, String> {
    let densities = opts.densities.clone().unwrap_or(vec![0.3]);
    let ns = opts
        .objects
        .clone()
        .unwrap_or(if opts.quick { vec![30] } else { vec![30, 50] });
    let count = opts.instances.unwrap_or(if opts.quick { 4 } else { 10 });
    let limit = opts
        .time_limit
        .unwrap_or(if opts.quick { 20.0 } else { 60.0 });
    let planners = opts
        .planners
        .clone()
        .unwrap_or(vec!["informed".to_string()]);
    let inst_dir = opts.out.join("instances");
    let mut tasks = Vec::new();
    for &d in &densities {
        for &n in &ns {
            for k in 0..count {
                let seed = cell_seed(7, d, n, k);
                let inst = generate(&GenerateSpec {
                    objects: n,
                    density: d,
                    seed,
                    workspace_width: None,
                })
                .map_err(|e| e.to_string())?;
                let id = format!("sweep_d{d}_n{n}_{k:02}");
                write_instance(&inst_dir, &id, &inst).map_err(|e| e.to_string())?;
                let inst = Arc::new(inst);
                for p in &planners {
                    tasks.push(Task {
                        experiment: "sweep".into(),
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
    finish("sweep", opts, tasks, limit, true, |rows| {
        per_density_figure(
            "Beyond the paper: larger and denser instances",
            rows,
            &planners,
        )
    })
}

/// Fig. 6 instance classes, by the exhaustive optimum's extra actions.
fn buffer_class(inst: &Instance, row: &Row) -> Option<&'static str> {
    if row.status != "solved" {
        return None;
    }
    let moving = (0..inst.n())
        .filter(|&i| inst.starts[i] != inst.goals[i])
        .count();
    match row.actions.checked_sub(moving) {
        Some(1) => Some("1-buffer"),
        Some(2) => Some("2-buffer"),
        _ => None,
    }
}

/// Fig. 6: non-monotone planners at density 0.225, n = 10, 13, 15, 18, 20, on
/// instances the exhaustive optimum (`optimal`) classifies as needing one or two
/// extra actions (1-buffer, 2-buffer), `instances` of each per n, 300 s per run.
/// Candidates are generated from consecutive seeds and classified in parallel
/// (the classification runs go to `fig6_classification.csv`); a candidate the
/// optimum cannot settle within the classification limit is skipped.
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn fig6(opts: &BenchOptions) -> Result<Report, String> {
    let density = opts
        .densities
        .as_ref()
        .and_then(|d| d.first().copied())
        .unwrap_or(0.225);
    let ns = opts.objects.clone().unwrap_or(if opts.quick {
        vec![10, 15]
    } else {
        vec![10, 13, 15, 18, 20]
    });
    let count = opts.instances.unwrap_or(if opts.quick { 4 } else { 20 });
    let limit = opts
        .time_limit
        .unwrap_or(if opts.quick { 30.0 } else { 300.0 });
    let classify_limit = if opts.quick { 20.0 } else { 120.0 };
    let max_candidates = 40 * count;
    let planners = opts.planners.clone().unwrap_or(
        [
            "rrt-mrs",
            "rrt-fmrs",
            "rrt-dfs-dp",
            "supernode-rrt",
            "informed",
        ]
        .map(String::from)
        .to_vec(),
    );
    let inst_dir = opts.out.join("instances");
    let threads = if opts.threads == 0 {
        rayon::current_num_threads()
    } else {
        opts.threads
    };
    let mut tasks = Vec::new();
    let mut classification = Vec::new();
    for &n in &ns {
        let mut found: [Vec<(String, Arc<Instance>, u64)>; 2] = Default::default();
        let mut k = 0;
        while (found[0].len() < count || found[1].len() < count) && k < max_candidates {
            let batch: Vec<Task> = (k..k + 2 * threads)
                .map(|j| {
                    let seed = cell_seed(6, density, n, j);
                    let inst = generate(&GenerateSpec {
                        objects: n,
                        density,
                        seed,
                        workspace_width: None,
                    })
                    .map_err(|e| e.to_string())?;
                    Ok(Task {
                        experiment: "fig6-classify".into(),
                        instance_id: format!("fig6_n{n}_{j:03}"),
                        instance: Arc::new(inst),
                        class: String::new(),
                        seed,
                        planner: "optimal".into(),
                    })
                })
                .collect::<Result<_, String>>()?;
            k += batch.len();
            let rows = run(&batch, classify_limit, opts.threads, opts.progress);
            for (t, mut row) in batch.into_iter().zip(rows) {
                let class = buffer_class(&t.instance, &row);
                row.class = class.unwrap_or("other").into();
                classification.push(row);
                let slot = match class {
                    Some("1-buffer") => 0,
                    Some("2-buffer") => 1,
                    _ => continue,
                };
                if found[slot].len() < count {
                    found[slot].push((t.instance_id, t.instance, t.seed));
                }
            }
        }
        for (slot, class) in ["1-buffer", "2-buffer"].into_iter().enumerate() {
            for (id, inst, seed) in &found[slot] {
                let id = format!("{id}_{class}");
                write_instance(&inst_dir, &id, inst).map_err(|e| e.to_string())?;
                for p in &planners {
                    tasks.push(Task {
                        experiment: "fig6".into(),
                        instance_id: id.clone(),
                        instance: inst.clone(),
                        class: class.into(),
                        seed: *seed,
                        planner: p.clone(),
                    });
                }
            }
        }
    }
    write_csv(&classification, &opts.out.join("fig6_classification.csv"))
        .map_err(|e| e.to_string())?;
    let mut report = finish("fig6", opts, tasks, limit, false, |rows| {
        fig6_figure(rows, &planners)
    })?;
    report.files.push(opts.out.join("fig6_classification.csv"));
    Ok(report)
}

/// The Fig. 6 layout: one row per class; success rate, buffers used, time.
pub fn fig6_figure(rows: &[Row], planners: &[String]) -> String {
    let cells = summarise(rows);
    let mut charts = Vec::new();
    for class in ["1-buffer", "2-buffer"] {
        let series =
            |f: &dyn Fn(&super::Cell) -> f64| by_objects(&cells, planners, |_, c| c == class, f);
        charts.push(Chart {
            title: format!("success rate, {class}"),
            x_label: "objects".into(),
            y_label: "success rate".into(),
            series: series(&|c| c.solved as f64 / c.runs as f64),
            log_y: false,
        });
        charts.push(Chart {
            title: format!("buffers used, {class}"),
            x_label: "objects".into(),
            y_label: "mean buffers (solved)".into(),
            series: series(&|c| c.mean_buffers),
            log_y: false,
        });
        charts.push(Chart {
            title: format!("mean time, {class}"),
            x_label: "objects".into(),
            y_label: "seconds".into(),
            series: series(&|c| c.mean_s),
            log_y: true,
        });
    }
    figure("Fig. 6: non-monotone planners, density 0.225", &charts, 3)
}

/// Fig. 4: 50 instances of 10 objects per density from 0.025 in steps of 0.025,
/// each classified by DFS_DP as monotone or non-monotone, or failed when it
/// cannot be generated; stops after the first density where every attempt fails.
///
/// # Errors
/// I/O errors.
pub fn fig4(opts: &BenchOptions) -> Result<Report, String> {
    let n = opts
        .objects
        .as_ref()
        .and_then(|o| o.first().copied())
        .unwrap_or(10);
    let count = opts.instances.unwrap_or(if opts.quick { 10 } else { 50 });
    let limit = opts
        .time_limit
        .unwrap_or(if opts.quick { 10.0 } else { 500.0 });
    let inst_dir = opts.out.join("instances");
    let mut rows = Vec::new();
    let given = opts.densities.clone();
    let mut step = 0;
    loop {
        step += 1;
        let d = match &given {
            Some(ds) => match ds.get(step - 1) {
                Some(&d) => d,
                None => break,
            },
            None => (0.025 * step as f64 * 1000.0).round() / 1000.0,
        };
        let mut tasks = Vec::new();
        let mut failed = 0;
        for k in 0..count {
            let seed = cell_seed(4, d, n, k);
            let spec = GenerateSpec {
                objects: n,
                density: d,
                seed,
                workspace_width: None,
            };
            match generate(&spec) {
                Ok(inst) => {
                    let id = format!("fig4_d{d}_{k:02}");
                    write_instance(&inst_dir, &id, &inst).map_err(|e| e.to_string())?;
                    tasks.push(Task {
                        experiment: "fig4".into(),
                        instance_id: id,
                        instance: Arc::new(inst),
                        class: String::new(),
                        seed,
                        planner: "dfs-dp".into(),
                    });
                }
                Err(_) => {
                    failed += 1;
                    if opts.shard.is_some_and(|(k, _)| k != 1) {
                        continue; // one shard reports the failures
                    }
                    rows.push(Row {
                        experiment: "fig4".into(),
                        planner: "generate".into(),
                        config: String::new(),
                        seed,
                        instance: format!("fig4_d{d}_{k:02}"),
                        objects: n,
                        density: d,
                        class: "F".into(),
                        status: "generation_failed".into(),
                        actions: 0,
                        buffers: 0,
                        time_s: 0.0,
                        peak_mem_bytes: None,
                        regions: 0,
                        time_limit_s: 0.0,
                    });
                }
            }
        }
        let tasks = match opts.shard {
            Some((k, s)) => shard(tasks, k, s),
            None => tasks,
        };
        for mut r in run(&tasks, limit, opts.threads, opts.progress) {
            r.class = match r.status.as_str() {
                "solved" => "M",
                "not_monotone" => "Non-M",
                _ => "undecided",
            }
            .into();
            // The row's density is the instance's own; keep the nominal one.
            r.density = d;
            rows.push(r);
        }
        if given.is_none() && (failed == count || d >= 0.875) {
            break;
        }
    }
    let name = format!("fig4{}", shard_suffix(opts));
    write_outputs(&name, opts, rows, false, fig4_figure)
}

/// The Fig. 4 layout: instances per class against density.
pub fn fig4_figure(rows: &[Row]) -> String {
    let mut by: std::collections::BTreeMap<i64, [usize; 4]> = Default::default();
    for r in rows {
        let e = by.entry((r.density * 1000.0).round() as i64).or_default();
        let slot = match r.class.as_str() {
            "M" => 0,
            "Non-M" => 1,
            "F" => 2,
            _ => 3,
        };
        e[slot] += 1;
    }
    let series = |slot: usize, name: &str| Series {
        name: name.into(),
        points: by
            .iter()
            .map(|(d, c)| (*d as f64 / 1000.0, c[slot] as f64))
            .collect(),
    };
    let chart = Chart {
        title: "instance classes against density (10 objects)".into(),
        x_label: "density".into(),
        y_label: "instances".into(),
        series: vec![
            series(0, "monotone"),
            series(1, "non-monotone"),
            series(2, "failed"),
            series(3, "undecided"),
        ],
        log_y: false,
    };
    figure(
        "Fig. 4: monotone, non-monotone and failed instances",
        &[chart],
        1,
    )
}

/// The public TRLB arrangements as start/goal pairs `(2k, 2k+1)`: success rate
/// and time of `informed` and `dfs-dp` per density and n.
///
/// # Errors
/// A missing dataset folder, I/O errors.
pub fn trlb(opts: &BenchOptions, dataset: &Path) -> Result<Report, String> {
    if !dataset.is_dir() {
        return Err(format!(
            "dataset folder {} not found (see ../shared/datasets/trlb-disc-arrangements)",
            dataset.display()
        ));
    }
    let densities = opts.densities.clone().unwrap_or(if opts.quick {
        vec![0.2, 0.3]
    } else {
        vec![0.2, 0.3, 0.4]
    });
    let ns = opts.objects.clone().unwrap_or(if opts.quick {
        vec![10, 20, 30]
    } else {
        vec![10, 20, 30, 50, 100]
    });
    let pairs = opts.instances.unwrap_or(if opts.quick { 3 } else { 10 });
    let limit = opts
        .time_limit
        .unwrap_or(if opts.quick { 10.0 } else { 60.0 });
    let planners = opts
        .planners
        .clone()
        .unwrap_or(["informed", "dfs-dp"].map(String::from).to_vec());
    let mut tasks = Vec::new();
    for &d in &densities {
        for &n in &ns {
            let dir = dataset.join(format!("D={d}")).join(format!("n={n}"));
            if !dir.is_dir() {
                continue;
            }
            for k in 0..pairs {
                let file = |id: usize| dir.join(format!("{id}_{n}_{d}.json"));
                let (a, b) = (file(2 * k), file(2 * k + 1));
                if !a.is_file() || !b.is_file() {
                    continue;
                }
                let inst = Instance::load_trlb(&a, &b).map_err(|e| e.to_string())?;
                let inst = Arc::new(inst);
                for p in &planners {
                    tasks.push(Task {
                        experiment: "trlb".into(),
                        instance_id: format!("trlb_d{d}_n{n}_{}-{}", 2 * k, 2 * k + 1),
                        instance: inst.clone(),
                        class: String::new(),
                        seed: k as u64,
                        planner: p.clone(),
                    });
                }
            }
        }
    }
    if tasks.is_empty() {
        return Err(format!(
            "no arrangement pairs found under {}",
            dataset.display()
        ));
    }
    finish("trlb", opts, tasks, limit, true, |rows| {
        per_density_figure("TRLB arrangements", rows, &planners)
    })
}

/// Success rate and median time against n, one row of charts per density.
pub fn per_density_figure(title: &str, rows: &[Row], planners: &[String]) -> String {
    let cells = summarise(rows);
    let mut densities: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
    densities.dedup();
    let mut charts = Vec::new();
    for d in densities {
        let series =
            |f: &dyn Fn(&super::Cell) -> f64| by_objects(&cells, planners, |dd, _| *dd == d, f);
        charts.push(Chart {
            title: format!("solved share, density {d}"),
            x_label: "objects".into(),
            y_label: "solved".into(),
            series: series(&|c| c.solved as f64 / c.runs as f64),
            log_y: false,
        });
        charts.push(Chart {
            title: format!("median time, density {d}"),
            x_label: "objects".into(),
            y_label: "seconds".into(),
            series: series(&|c| c.median_s),
            log_y: true,
        });
    }
    figure(title, &charts, 2)
}

/// Merges the CSV files of a sharded run into one set of outputs (CSV, table,
/// figure) named after their experiment.
///
/// # Errors
/// Unreadable files, files of different experiments, I/O errors.
pub fn merge(opts: &BenchOptions, files: &[PathBuf]) -> Result<Report, String> {
    let mut rows = Vec::new();
    for f in files {
        rows.extend(super::read_csv(f)?);
    }
    let Some(first) = rows.first() else {
        return Err("no rows in the given files".into());
    };
    let name = first.experiment.clone();
    if let Some(r) = rows.iter().find(|r| r.experiment != name) {
        return Err(format!(
            "rows of different experiments ({name} and {}) cannot be merged",
            r.experiment
        ));
    }
    let planners: Vec<String> = {
        let mut p: Vec<String> = Vec::new();
        for r in &rows {
            if !p.contains(&r.planner) {
                p.push(r.planner.clone());
            }
        }
        p
    };
    let densities: Vec<f64> = {
        let mut d: Vec<f64> = rows.iter().map(|r| r.density).collect();
        d.sort_by(f64::total_cmp);
        d.dedup_by(|a, b| (*a - *b).abs() < 5e-4);
        d
    };
    let proofs = name != "fig6";
    match name.as_str() {
        "fig4" => write_outputs(&name, opts, rows, false, fig4_figure),
        "fig5" => write_outputs(&name, opts, rows, proofs, |r| {
            fig5_figure(r, &densities, &planners)
        }),
        "fig6" => write_outputs(&name, opts, rows, proofs, |r| fig6_figure(r, &planners)),
        _ => write_outputs(&name, opts, rows, proofs, |r| {
            per_density_figure(&name, r, &planners)
        }),
    }
}

/// Writes rows, their table and their figure as `NAME.csv`, `.md`, `.svg`.
fn write_outputs(
    name: &str,
    opts: &BenchOptions,
    rows: Vec<Row>,
    proofs_count: bool,
    draw: impl Fn(&[Row]) -> String,
) -> Result<Report, String> {
    let csv = opts.out.join(format!("{name}.csv"));
    write_csv(&rows, &csv).map_err(|e| e.to_string())?;
    let table = markdown(&rows, proofs_count);
    let md = opts.out.join(format!("{name}.md"));
    std::fs::write(&md, &table).map_err(|e| e.to_string())?;
    let svg = opts.out.join(format!("{name}.svg"));
    std::fs::write(&svg, draw(&rows)).map_err(|e| e.to_string())?;
    Ok(Report {
        rows,
        table,
        files: vec![csv, md, svg],
    })
}
