//! Beyond the paper's sizes: planners (default `lazy` and `informed`) on
//! generated instances at density 0.3 with 30 and 50 objects (or as given).

use super::{BenchOptions, Report, Spec, finish, generated_tasks, per_density_figure};
use crate::bench::BenchError;

/// The default setting, or the quick one.
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: vec![0.3],
        objects: if quick { vec![30] } else { vec![30, 50] },
        instances: if quick { 4 } else { 10 },
        time_limit: if quick { 20.0 } else { 60.0 },
        planners: ["lazy", "informed"].map(String::from).to_vec(),
    }
}

/// Runs the sweep and writes `sweep.csv`, `.md`, `.svg`.
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn sweep(opts: &BenchOptions) -> Result<Report, BenchError> {
    let spec = spec(opts.quick).with_options(opts);
    let tasks = generated_tasks("sweep", 7, &spec, opts)?;
    finish("sweep", opts, tasks, spec.time_limit, true, |rows| {
        per_density_figure(
            "Beyond the paper: larger and denser instances",
            rows,
            &spec.planners,
        )
    })
}
