//! Fig. 4: 50 instances of 10 objects per density from 0.025 in steps of 0.025,
//! each classified by DFS_DP as monotone or non-monotone, or failed when it
//! cannot be generated; stops after the first density where every attempt fails.

use super::{BenchOptions, Report, cell_seed, shard_suffix, write_instance, write_outputs};
use crate::bench::plot::{Chart, Series, figure};
use crate::bench::{BenchError, Class, Row, Task, run, shard};
use crate::generate::{GenerateSpec, generate};
use crate::plan::Status;
use std::sync::Arc;

/// Density step of the sweep.
const STEP: f64 = 0.025;
/// Highest density tried: beyond it no random placement of 10 objects succeeds.
const MAX_DENSITY: f64 = 0.875;

/// Runs Fig. 4 and writes `fig4.csv`, `.md`, `.svg`. `objects` (first value),
/// `densities` and `instances` override the defaults.
///
/// # Errors
/// I/O errors.
pub fn fig4(opts: &BenchOptions) -> Result<Report, BenchError> {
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
            None => (STEP * step as f64 * 1000.0).round() / 1000.0,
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
                sizes: Vec::new(),
                shapes: Vec::new(),
            };
            match generate(&spec) {
                Ok(inst) => {
                    let id = format!("fig4_d{d}_{k:02}");
                    write_instance(&inst_dir, &id, &inst)?;
                    tasks.push(Task {
                        experiment: "fig4".into(),
                        instance_id: id,
                        instance: Arc::new(inst),
                        class: Class::None,
                        seed,
                        planner: "dfs-dp".into(),
                        density: None,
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
                        class: Class::Failed,
                        // The generator ran out of its placement attempts.
                        status: Status::Exhausted,
                        actions: 0,
                        buffers: 0,
                        time_s: 0.0,
                        peak_mem_bytes: None,
                        regions: 0,
                        lower_bound: None,
                        gap: None,
                        plane_lower_bound: None,
                        plane_gap: None,
                        first_plan_s: None,
                        time_limit_s: 0.0,
                    });
                }
            }
        }
        let tasks = match opts.shard {
            Some((k, s)) => shard(tasks, k, s),
            None => tasks,
        };
        for mut r in run(&tasks, opts.budget(limit), opts.threads, opts.progress)? {
            r.class = match r.status {
                Status::Solved => Class::Monotone,
                Status::NotMonotone => Class::NonMonotone,
                _ => Class::Undecided,
            };
            // The row's density is the instance's own; keep the nominal one.
            r.density = d;
            rows.push(r);
        }
        if given.is_none() && (failed == count || d >= MAX_DENSITY) {
            break;
        }
    }
    let name = format!("fig4{}", shard_suffix(opts));
    write_outputs(&name, opts, rows, false, fig4_figure)
}

/// The Fig. 4 layout: instances per class against density.
pub(crate) fn fig4_figure(rows: &[Row]) -> String {
    let classes = [
        (Class::Monotone, "monotone"),
        (Class::NonMonotone, "non-monotone"),
        (Class::Failed, "failed"),
        (Class::Undecided, "undecided"),
    ];
    let mut by: std::collections::BTreeMap<i64, [usize; 4]> = Default::default();
    for r in rows {
        let e = by.entry((r.density * 1000.0).round() as i64).or_default();
        if let Some(slot) = classes.iter().position(|(c, _)| *c == r.class) {
            e[slot] += 1;
        } else {
            e[3] += 1;
        }
    }
    let series = classes
        .iter()
        .enumerate()
        .map(|(slot, (_, name))| Series {
            name: (*name).into(),
            points: by
                .iter()
                .map(|(d, c)| (*d as f64 / 1000.0, c[slot] as f64))
                .collect(),
        })
        .collect();
    let chart = Chart {
        title: "instance classes against density (10 objects)".into(),
        x_label: "density".into(),
        y_label: "instances".into(),
        series,
        log_y: false,
        log_x: false,
    };
    figure(
        "Fig. 4: monotone, non-monotone and failed instances",
        &[chart],
        1,
    )
}
