//! Fig. 5: monotone planners on a square workspace at densities 0.1 and 0.2,
//! n = 10, 20, 30, 20 instances each, 500 s per run. Success counts plans and
//! proofs of non-monotonicity alike (the planner *determined* monotonicity).

use super::{
    BenchOptions, Keep, MEAN_TIME, Report, SUCCESS, Spec, charts, finish, generated_tasks,
};
use crate::bench::plot::figure;
use crate::bench::{BenchError, Row, summarise};

/// The paper's setting, or the quick one.
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: vec![0.1, 0.2],
        objects: vec![10, 20, 30],
        instances: if quick { 5 } else { 20 },
        time_limit: if quick { 10.0 } else { 500.0 },
        planners: ["dfs-dp", "mrs", "fmrs", "ip"].map(String::from).to_vec(),
    }
}

/// Runs Fig. 5 and writes `fig5.csv`, `.md`, `.svg`.
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn fig5(opts: &BenchOptions) -> Result<Report, BenchError> {
    let spec = spec(opts.quick).with_options(opts);
    let tasks = generated_tasks("fig5", 5, &spec, opts)?;
    finish("fig5", opts, tasks, spec.time_limit, true, |rows| {
        fig5_figure(rows, &spec.densities, &spec.planners)
    })
}

/// The Fig. 5 layout: per density, success rate and mean time against n.
pub(crate) fn fig5_figure(rows: &[Row], densities: &[f64], planners: &[String]) -> String {
    let groups: Vec<(String, Keep)> = densities
        .iter()
        .map(|&d| {
            let key = format!("{d:.3}");
            (
                format!("density {d}"),
                Box::new(move |dd: &String, _| *dd == key) as Keep,
            )
        })
        .collect();
    let metrics = [SUCCESS, MEAN_TIME];
    let charts = charts(&summarise(rows), planners, &groups, &metrics);
    figure("Fig. 5: monotone planners", &charts, 2)
}
