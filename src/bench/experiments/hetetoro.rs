//! The public HeteTORO tables (Gao et al., IROS 2023: rectangles, ellipses,
//! polyominoes and outlines of household objects, each with a start and a
//! goal orientation), planned in the plane: an object slides, and turns only
//! in place where the turn meets nothing. Per family, density and n: solved,
//! proved, undecided, actions, the bound and the times.

use super::{BenchOptions, Report, Spec, finish, per_density_figure};
use crate::bench::Task;
use crate::bench::{BenchError, Class};
use crate::instance::Instance;
use std::path::Path;
use std::sync::Arc;

/// The families of the benchmark, each with its class in the tables.
pub(crate) const FAMILIES: [(&str, Class); 9] = [
    ("identical_discs", Class::IdenticalDiscs),
    ("two_sized_discs", Class::TwoSizedDiscs),
    ("various_ellipses", Class::Ellipses),
    ("various_sticks", Class::Sticks),
    ("thin_sticks", Class::ThinSticks),
    ("random_general", Class::General),
    ("Tetris0", Class::Tetris),
    ("YCB0", Class::Ycb0),
    ("YCB1", Class::Ycb1),
];

/// The default setting, or the quick one: every density and n the dataset
/// has (empty lists), `instances` valid tables per cell.
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: Vec::new(),
        objects: if quick {
            vec![8, 10, 11, 14, 20]
        } else {
            Vec::new()
        },
        instances: if quick { 2 } else { 5 },
        time_limit: if quick { 10.0 } else { 60.0 },
        planners: vec!["lazy".into()],
    }
}

/// The number after `prefix` in a folder name such as `Density=0.25`.
fn value<T: std::str::FromStr>(name: &str, prefix: &str) -> Option<T> {
    name.strip_prefix(prefix)?.parse().ok()
}

/// The subfolders of `dir` whose names hold a number after `prefix`, by
/// that number.
fn numbered<T: std::str::FromStr + PartialOrd + Copy>(
    dir: &Path,
    prefix: &str,
) -> Vec<(T, std::path::PathBuf)> {
    let mut out: Vec<(T, std::path::PathBuf)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| Some((value(&e.file_name().to_string_lossy(), prefix)?, e.path())))
        .collect();
    out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    out
}

/// Runs the HeteTORO tables under `dataset` (the folder holding
/// `various_sticks`, `YCB0`, ... and `shapes`) and writes `hetetoro.csv`,
/// `.md`, `.svg`. Files the loader refuses (objects that overlap or leave the
/// workspace, as some of `Tetris0` and `YCB` do) are skipped: each cell takes
/// its first `instances` valid tables by id.
///
/// # Errors
/// A folder without any family, I/O errors.
pub fn hetetoro(opts: &BenchOptions, dataset: &Path) -> Result<Report, BenchError> {
    let spec = spec(opts.quick).with_options(opts);
    let mut tasks = Vec::new();
    for (family, class) in FAMILIES {
        for (d, ddir) in numbered::<f64>(&dataset.join(family), "Density=") {
            if !spec.densities.is_empty() && !spec.densities.iter().any(|&x| (x - d).abs() < 1e-9) {
                continue;
            }
            for (n, ndir) in numbered::<usize>(&ddir, "numObjs=") {
                if !spec.objects.is_empty() && !spec.objects.contains(&n) {
                    continue;
                }
                let mut files: Vec<(usize, std::path::PathBuf)> = std::fs::read_dir(&ndir)
                    .into_iter()
                    .flatten()
                    .flatten()
                    .filter_map(|e| {
                        let name = e.file_name().to_string_lossy().into_owned();
                        let id = name.split('_').next()?.parse().ok()?;
                        name.ends_with(".json").then(|| (id, e.path()))
                    })
                    .collect();
                files.sort();
                let mut taken = 0;
                for (id, file) in files {
                    if taken == spec.instances {
                        break;
                    }
                    let Ok(inst) = Instance::load_hetetoro(&file, None) else {
                        continue;
                    };
                    taken += 1;
                    let inst = Arc::new(inst);
                    for p in &spec.planners {
                        tasks.push(Task {
                            experiment: "hetetoro".into(),
                            instance_id: format!("{family}_d{d}_n{n}_{id}"),
                            instance: inst.clone(),
                            class,
                            seed: id as u64,
                            planner: p.clone(),
                            density: Some(d),
                        });
                    }
                }
            }
        }
    }
    if tasks.is_empty() {
        return Err(BenchError::NoDataset {
            path: dataset.to_path_buf(),
        });
    }
    finish("hetetoro", opts, tasks, spec.time_limit, true, |rows| {
        per_density_figure("HeteTORO tables", rows, &spec.planners)
    })
}
