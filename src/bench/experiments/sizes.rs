//! Beyond the paper: discs of two sizes. Generated tables at densities 0.2
//! and 0.3 with 10 to 50 objects, half of them of radius 1 and half of radius
//! 1.5 (or 2), each beside the same table's counterpart with every disc of
//! one radius: the same number of objects, density, seed and workspace, the
//! radius the one that covers the same area (the quadratic mean of the two).

use super::{BenchOptions, Report, Spec, finish, write_instance};
use crate::bench::plot::{Chart, Series, figure};
use crate::bench::{BenchError, Class, Task, summarise};
use crate::generate::{GenerateSpec, generate};
use crate::instance::Workspace;
use std::sync::Arc;

/// The default setting, or the quick one.
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: if quick { vec![0.3] } else { vec![0.2, 0.3] },
        objects: if quick {
            vec![10, 20]
        } else {
            vec![10, 20, 30, 40, 50]
        },
        instances: if quick { 3 } else { 10 },
        time_limit: if quick { 20.0 } else { 60.0 },
        planners: vec!["lazy".into()],
    }
}

/// The mixes: the larger radius (the smaller is 1, half the objects each),
/// the class of the two-size table and of its one-size counterpart.
const MIXES: [(f64, Class, Class); 2] = [
    (1.5, Class::Mix15, Class::Mix15Uniform),
    (2.0, Class::Mix2, Class::Mix2Uniform),
];

/// Runs the experiment and writes `sizes.csv`, `.md`, `.svg`.
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn sizes(opts: &BenchOptions) -> Result<Report, BenchError> {
    let spec = spec(opts.quick).with_options(opts);
    let inst_dir = opts.out.join("instances");
    let mut tasks = Vec::new();
    for &d in &spec.densities {
        for &n in &spec.objects {
            for k in 0..spec.instances {
                for (m, &(big, mixed_class, uniform_class)) in MIXES.iter().enumerate() {
                    let seed = super::cell_seed(8, d, n, 100 * m + k);
                    let mixed = generate(&GenerateSpec {
                        objects: n,
                        density: d,
                        seed,
                        workspace_width: None,
                        sizes: vec![(1.0, 0.5), (big, 0.5)],
                        shapes: Vec::new(),
                    })?;
                    let Workspace::Rect { width, .. } = mixed.workspace else {
                        unreachable!("the generator makes squares")
                    };
                    let uniform = generate(&GenerateSpec {
                        objects: n,
                        density: d,
                        seed,
                        workspace_width: Some(width),
                        sizes: Vec::new(),
                        shapes: Vec::new(),
                    })?;
                    for (inst, class, tag) in
                        [(mixed, mixed_class, "mix"), (uniform, uniform_class, "one")]
                    {
                        let id = format!("sizes_{tag}{big}_d{d}_n{n}_{k:02}");
                        write_instance(&inst_dir, &id, &inst)?;
                        let inst = Arc::new(inst);
                        for p in &spec.planners {
                            tasks.push(Task {
                                experiment: "sizes".into(),
                                instance_id: id.clone(),
                                instance: inst.clone(),
                                class,
                                seed,
                                planner: p.clone(),
                                density: None,
                            });
                        }
                    }
                }
            }
        }
    }
    let planners = spec.planners.clone();
    finish("sizes", opts, tasks, spec.time_limit, true, |rows| {
        sizes_figure(rows, &planners)
    })
}

/// For each density, the mean gap to the in-plane bound and the median time
/// of the whole run against the number of objects: a line per mix (and
/// planner, when there are several). The table has the solved shares.
pub(crate) fn sizes_figure(rows: &[crate::bench::Row], planners: &[String]) -> String {
    let cells = summarise(rows);
    let mut densities: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
    densities.dedup();
    let classes = [
        Class::Mix15,
        Class::Mix15Uniform,
        Class::Mix2,
        Class::Mix2Uniform,
    ];
    let series = |d: &str, f: &dyn Fn(&crate::bench::Cell) -> f64| -> Vec<Series> {
        planners
            .iter()
            .flat_map(|p| classes.iter().map(move |&c| (p, c)))
            .map(|(p, c)| Series {
                name: if planners.len() == 1 {
                    c.as_str().to_string()
                } else {
                    format!("{p}, {}", c.as_str())
                },
                points: cells
                    .iter()
                    .filter(|((dd, _, cc, pp), _)| dd == d && *cc == c && pp == p)
                    .map(|((_, n, _, _), cell)| (*n as f64, f(cell)))
                    .collect(),
            })
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    let mut charts = Vec::new();
    for d in &densities {
        charts.push(Chart::by_objects(
            format!("mean gap to the in-plane bound, density {d}"),
            "actions",
            series(d, &|c| c.mean_plane_gap),
            false,
        ));
        charts.push(Chart::by_objects(
            format!("median time of the whole run, density {d}"),
            "seconds",
            series(d, &|c| c.median_s),
            true,
        ));
    }
    figure("Discs of two sizes beside one size", &charts, 2)
}
