//! Beyond the paper: whether a time limit holds. Every kind of table the
//! project serves (a ring of thousands of discs along a strip, a large
//! generated table, discs of two sizes, objects of other shapes, the public
//! TRLB tables where the lattice runs, the proofs of the monotone planner and
//! the exhaustive search), each solved with the time limit and with none at all (`0`): how
//! long the solve took past its limit.

use super::{BenchOptions, Report, write_instance};
use crate::bench::{BenchError, Class, Row, Task, run, write_csv};
use crate::generate::{GenerateSpec, generate};
use crate::geometry::Point;
use crate::geometry::shape::Shape;
use crate::instance::{Instance, Workspace};
use std::path::Path;
use std::sync::Arc;

/// The default time limit, and the quick one.
fn time_limit(quick: bool) -> f64 {
    if quick { 1.0 } else { 5.0 }
}

/// A ring of `n` discs of radius 1 in a row along a strip 6 wide, each bound
/// for the next one's start (the last for the first's): one cycle of
/// dependencies through every object.
fn ring_strip(n: usize) -> Instance {
    let starts: Vec<Point> = (0..n)
        .map(|k| Point::new(2.5 * k as f64 + 2.0, 3.0))
        .collect();
    let goals = (0..n).map(|k| starts[(k + 1) % n]).collect();
    Instance {
        radius: 1.0,
        radii: Vec::new(),
        workspace: Workspace::Rect {
            width: 2.5 * n as f64 + 2.0,
            height: 6.0,
        },
        obstacles: Vec::new(),
        starts,
        goals,
        buffers: Vec::new(),
        shapes: Default::default(),
    }
}

/// A table's name, the table, and the planners run on it.
type Table = (String, Instance, Vec<&'static str>);

/// The tables and the planners run on each: built here, and the TRLB pairs
/// `(0, 1)` of `dataset` when it holds them.
fn tables(quick: bool, dataset: Option<&Path>) -> Result<Vec<Table>, BenchError> {
    let scale = if quick { 10 } else { 1 };
    let generated = |objects: usize, density: f64, sizes: Vec<(f64, f64)>| {
        generate(&GenerateSpec {
            objects,
            density,
            seed: 1,
            workspace_width: None,
            sizes,
            shapes: Vec::new(),
        })
    };
    // Boxes, L-brackets, ellipses and discs at random angles.
    let bracket = Shape::Polygon(vec![
        Point::new(-1.0, -0.5),
        Point::new(1.0, -0.5),
        Point::new(1.0, 0.5),
        Point::new(0.0, 0.5),
        Point::new(0.0, 1.0),
        Point::new(-1.0, 1.0),
    ]);
    let shaped = generate(&GenerateSpec {
        objects: 60 / scale,
        density: 0.25,
        seed: 1,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: vec![
            (Shape::Rectangle([2.0, 0.8]), 1.0),
            (bracket, 1.0),
            (Shape::Ellipse([1.2, 0.6]), 1.0),
            (Shape::Disc(0.7), 1.0),
        ],
    })?;
    let mut out = vec![
        (
            format!("ring_strip_n{}", 20_000 / scale),
            ring_strip(20_000 / scale),
            vec!["lazy"],
        ),
        (
            format!("generated_d0.3_n{}", 1_000 / scale),
            generated(1_000 / scale, 0.3, Vec::new())?,
            vec!["lazy"],
        ),
        (
            "two_sizes_d0.3_n200".into(),
            generated(200, 0.3, vec![(1.0, 0.5), (2.0, 0.5)])?,
            vec!["lazy"],
        ),
        (
            format!("shapes_d0.25_n{}", 60 / scale),
            shaped,
            vec!["lazy", "optimal"],
        ),
        (
            "proofs_d0.3_n30".into(),
            generated(30, 0.3, Vec::new())?,
            vec!["dfs-dp", "informed", "optimal"],
        ),
    ];
    if let Some(dir) = dataset {
        for (d, n) in [(0.3, 200), (0.5, 30), (0.5, 100)] {
            let folder = dir.join(format!("D={d}")).join(format!("n={n}"));
            let (a, b) = (
                folder.join(format!("0_{n}_{d}.json")),
                folder.join(format!("1_{n}_{d}.json")),
            );
            if a.is_file() && b.is_file() {
                let inst = Instance::load_trlb(&a, &b)
                    .map_err(|source| BenchError::Instance { path: a, source })?;
                out.push((format!("trlb_d{d}_n{n}_0-1"), inst, vec!["lazy"]));
            }
        }
    }
    Ok(out)
}

/// Runs every table with the time limit (`--time-limit`, 5 s by default) and
/// with a limit of 0, and writes `limits.csv` and `limits.md`.
///
/// # Errors
/// I/O errors, instances that cannot be generated or read.
pub fn limits(opts: &BenchOptions, dataset: Option<&Path>) -> Result<Report, BenchError> {
    let limit = opts.time_limit.unwrap_or(time_limit(opts.quick));
    let inst_dir = opts.out.join("instances");
    let mut tasks = Vec::new();
    for (id, inst, planners) in tables(opts.quick, dataset)? {
        write_instance(&inst_dir, &id, &inst)?;
        let inst = Arc::new(inst);
        for p in planners {
            tasks.push(Task {
                experiment: "limits".into(),
                instance_id: id.clone(),
                instance: inst.clone(),
                class: Class::None,
                seed: 0,
                planner: p.into(),
                density: None,
            });
        }
    }
    let mut rows = run(&tasks, opts.budget(limit), opts.threads, opts.progress)?;
    rows.extend(run(&tasks, opts.budget(0.0), opts.threads, opts.progress)?);
    let csv = opts.out.join("limits.csv");
    write_csv(&rows, &csv)?;
    let table = table(&rows);
    let md = opts.out.join("limits.md");
    std::fs::write(&md, &table).map_err(BenchError::io(&md))?;
    Ok(Report {
        rows,
        table,
        files: vec![csv, md],
    })
}

/// One line per run: the table, its objects, the planner, the limit, the
/// status, the seconds the solve took and how far past the limit.
fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| table | objects | planner | limit s | status | seconds | past the limit s |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.3} | {:.3} |\n",
            r.instance,
            r.objects,
            r.planner,
            r.time_limit_s,
            r.status,
            r.time_s,
            (r.time_s - r.time_limit_s).max(0.0),
        ));
    }
    s
}
