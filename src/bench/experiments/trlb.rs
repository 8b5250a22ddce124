//! The public TRLB disc arrangements (Gao et al., ICRA 2022; the folder
//! `disk_experiments/arrangements` of the arc-l/TRLB repository) as start/goal
//! pairs `(2k, 2k+1)`: success rate and time per density and n.

use super::{BenchOptions, Report, Spec, finish, per_density_figure};
use crate::bench::{BenchError, Class, Task};
use crate::instance::Instance;
use std::path::Path;
use std::sync::Arc;

/// Where `bench trlb` looks by default: the folder a `git clone
/// https://github.com/arc-l/TRLB` in the current folder creates.
pub const DEFAULT_DATASET: &str = "TRLB/disk_experiments/arrangements";

/// The default setting, or the quick one (`instances` counts pairs).
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: if quick {
            vec![0.2, 0.3]
        } else {
            vec![0.2, 0.3, 0.4]
        },
        objects: if quick {
            vec![10, 20, 30]
        } else {
            vec![10, 20, 30, 50, 100]
        },
        instances: if quick { 3 } else { 10 },
        time_limit: if quick { 10.0 } else { 60.0 },
        planners: ["lazy", "dfs-dp"].map(String::from).to_vec(),
    }
}

/// Checks that `dataset` holds arrangements, before anything is written.
///
/// # Errors
/// [`BenchError::NoDataset`] with what to do.
pub fn check_dataset(dataset: &Path) -> Result<(), BenchError> {
    let has_density_folder = std::fs::read_dir(dataset).is_ok_and(|entries| {
        entries
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("D="))
    });
    if has_density_folder {
        Ok(())
    } else {
        Err(BenchError::NoDataset {
            path: dataset.to_path_buf(),
        })
    }
}

/// Runs the TRLB pairs found under `dataset` and writes `trlb.csv`, `.md`, `.svg`.
///
/// # Errors
/// A missing dataset folder (or one without the pairs asked for), I/O errors.
pub fn trlb(opts: &BenchOptions, dataset: &Path) -> Result<Report, BenchError> {
    check_dataset(dataset)?;
    let spec = spec(opts.quick).with_options(opts);
    let mut tasks = Vec::new();
    for &d in &spec.densities {
        for &n in &spec.objects {
            let dir = dataset.join(format!("D={d}")).join(format!("n={n}"));
            if !dir.is_dir() {
                continue;
            }
            for k in 0..spec.instances {
                let file = |id: usize| dir.join(format!("{id}_{n}_{d}.json"));
                let (a, b) = (file(2 * k), file(2 * k + 1));
                if !a.is_file() || !b.is_file() {
                    continue;
                }
                let inst = Instance::load_trlb(&a, &b)
                    .map_err(|source| BenchError::Instance { path: a, source })?;
                let inst = Arc::new(inst);
                for p in &spec.planners {
                    tasks.push(Task {
                        experiment: "trlb".into(),
                        instance_id: format!("trlb_d{d}_n{n}_{}-{}", 2 * k, 2 * k + 1),
                        instance: inst.clone(),
                        class: Class::None,
                        seed: k as u64,
                        planner: p.clone(),
                        density: None,
                    });
                }
            }
        }
    }
    if tasks.is_empty() {
        return Err(BenchError::NoDataset {
            path: dataset.to_path_buf(),
        });
    }
    finish("trlb", opts, tasks, spec.time_limit, true, |rows| {
        per_density_figure("TRLB arrangements", rows, &spec.planners)
    })
}
