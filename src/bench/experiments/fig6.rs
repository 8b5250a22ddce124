//! Fig. 6: non-monotone planners at density 0.225, n = 10, 13, 15, 18, 20, on
//! instances the exhaustive optimum (`optimal`) classifies as needing one or two
//! extra actions (1-buffer, 2-buffer), 20 of each per n, 300 s per run.
//!
//! Candidates are generated from consecutive seeds and classified in parallel
//! (the classification runs go to `fig6_classification.csv`); a candidate the
//! optimum cannot settle within the classification limit is skipped.

use super::{
    BenchOptions, Keep, MEAN_TIME, Metric, Report, SUCCESS, Spec, cell_seed, charts, finish,
    write_instance,
};
use crate::bench::plot::figure;
use crate::bench::{BenchError, Class, Row, Task, run, summarise, write_csv};
use crate::generate::{GenerateSpec, generate};
use crate::instance::Instance;
use crate::plan::Status;
use std::sync::Arc;

/// Candidates generated per wanted instance before a class is given up on.
const CANDIDATES_PER_INSTANCE: usize = 40;

/// The paper's setting, or the quick one (`densities[0]` is the density).
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: vec![0.225],
        objects: if quick {
            vec![10, 15]
        } else {
            vec![10, 13, 15, 18, 20]
        },
        instances: if quick { 4 } else { 20 },
        time_limit: if quick { 30.0 } else { 300.0 },
        planners: [
            "rrt-mrs",
            "rrt-fmrs",
            "rrt-dfs-dp",
            "supernode-rrt",
            "informed",
        ]
        .map(String::from)
        .to_vec(),
    }
}

/// Per-run limit of the classifying exhaustive search.
fn classify_limit(quick: bool) -> f64 {
    if quick { 20.0 } else { 120.0 }
}

/// The Fig. 6 class of an instance from the exhaustive optimum's run.
pub(crate) fn buffer_class(inst: &Instance, row: &Row) -> Class {
    if row.status != Status::Solved {
        return Class::Other;
    }
    let moving = inst.moving().len();
    match row.actions.checked_sub(moving) {
        Some(1) => Class::OneBuffer,
        Some(2) => Class::TwoBuffer,
        _ => Class::Other,
    }
}

/// Runs Fig. 6 and writes `fig6.csv`, `.md`, `.svg` and `fig6_classification.csv`.
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn fig6(opts: &BenchOptions) -> Result<Report, BenchError> {
    let spec = spec(opts.quick).with_options(opts);
    let density = spec.densities[0];
    let count = spec.instances;
    let max_candidates = CANDIDATES_PER_INSTANCE * count;
    let inst_dir = opts.out.join("instances");
    let threads = if opts.threads == 0 {
        rayon::current_num_threads()
    } else {
        opts.threads
    };
    let mut tasks = Vec::new();
    let mut classification = Vec::new();
    for &n in &spec.objects {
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
                        sizes: Vec::new(),
                        shapes: Vec::new(),
                    })?;
                    Ok(Task {
                        experiment: "fig6-classify".into(),
                        instance_id: format!("fig6_n{n}_{j:03}"),
                        instance: Arc::new(inst),
                        class: Class::None,
                        seed,
                        planner: "optimal".into(),
                        density: None,
                    })
                })
                .collect::<Result<_, BenchError>>()?;
            k += batch.len();
            let budget = opts.budget(classify_limit(opts.quick));
            let rows = run(&batch, budget, opts.threads, opts.progress)?;
            for (t, mut row) in batch.into_iter().zip(rows) {
                let class = buffer_class(&t.instance, &row);
                row.class = class;
                classification.push(row);
                let slot = match class {
                    Class::OneBuffer => 0,
                    Class::TwoBuffer => 1,
                    _ => continue,
                };
                if found[slot].len() < count {
                    found[slot].push((t.instance_id, t.instance, t.seed));
                }
            }
        }
        for (slot, class) in [Class::OneBuffer, Class::TwoBuffer].into_iter().enumerate() {
            for (id, inst, seed) in &found[slot] {
                let id = format!("{id}_{class}");
                write_instance(&inst_dir, &id, inst)?;
                for p in &spec.planners {
                    tasks.push(Task {
                        experiment: "fig6".into(),
                        instance_id: id.clone(),
                        instance: inst.clone(),
                        class,
                        seed: *seed,
                        planner: p.clone(),
                        density: None,
                    });
                }
            }
        }
    }
    let classification_csv = opts.out.join("fig6_classification.csv");
    write_csv(&classification, &classification_csv)?;
    let mut report = finish("fig6", opts, tasks, spec.time_limit, false, |rows| {
        fig6_figure(rows, &spec.planners)
    })?;
    report.files.push(classification_csv);
    Ok(report)
}

/// The Fig. 6 layout: one row per class; success rate, buffers used, time.
pub(crate) fn fig6_figure(rows: &[Row], planners: &[String]) -> String {
    let groups: Vec<(String, Keep)> = [Class::OneBuffer, Class::TwoBuffer]
        .into_iter()
        .map(|class| {
            (
                class.to_string(),
                Box::new(move |_: &String, c| c == class) as Keep,
            )
        })
        .collect();
    let metrics = [
        SUCCESS,
        Metric {
            title: "buffers used",
            y_label: "mean buffers (solved)",
            value: |c| c.mean_buffers,
            log_y: false,
        },
        MEAN_TIME,
    ];
    let charts = charts(&summarise(rows), planners, &groups, &metrics);
    figure("Fig. 6: non-monotone planners, density 0.225", &charts, 3)
}
