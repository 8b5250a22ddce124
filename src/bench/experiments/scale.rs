//! Beyond the paper: how `lazy`'s work grows with the table, on generated
//! tables at density 0.3 from 10 to 1,000 objects: the first plan's time,
//! the whole run's and the peak memory against n on log scales, each with
//! the exponent of the power law fitted to its medians.

use super::{BenchOptions, Report, Spec, finish, generated_tasks};
use crate::bench::plot::{Chart, Series, figure};
use crate::bench::{BenchError, Row, median};
use crate::plan::Status;

/// The default setting, or the quick one.
pub(crate) fn spec(quick: bool) -> Spec {
    Spec {
        densities: vec![0.3],
        objects: if quick {
            vec![10, 20, 50]
        } else {
            vec![10, 20, 50, 100, 200, 500, 1000]
        },
        instances: if quick { 2 } else { 3 },
        time_limit: if quick { 20.0 } else { 120.0 },
        planners: vec!["lazy".into()],
    }
}

/// Runs the experiment and writes `scale.csv`, `.md`, `.svg`. Peak memory
/// is the heap a run allocated on its thread (measured where the counting
/// allocator is installed, as in the `rearrange` binary).
///
/// # Errors
/// I/O errors and instances that cannot be generated.
pub fn scale(opts: &BenchOptions) -> Result<Report, BenchError> {
    let spec = spec(opts.quick).with_options(opts);
    let tasks = generated_tasks("scale", 11, &spec, opts)?;
    finish("scale", opts, tasks, spec.time_limit, true, |rows| {
        growth_figure(rows, &spec.planners)
    })
}

/// The medians of `value` over the solved runs of each n, for one planner.
fn medians(rows: &[Row], planner: &str, value: impl Fn(&Row) -> Option<f64>) -> Vec<(f64, f64)> {
    let mut ns: Vec<usize> = rows.iter().map(|r| r.objects).collect();
    ns.sort_unstable();
    ns.dedup();
    ns.into_iter()
        .filter_map(|n| {
            let mut v: Vec<f64> = rows
                .iter()
                .filter(|r| r.objects == n && r.planner == planner && r.status == Status::Solved)
                .filter_map(&value)
                .filter(|x| x.is_finite() && *x > 0.0)
                .collect();
            v.sort_by(f64::total_cmp);
            (!v.is_empty()).then(|| (n as f64, median(&v)))
        })
        .collect()
}

/// The exponent `k` of the least-squares fit `y = c n^k` on log scales;
/// `None` with fewer than two points.
pub(crate) fn fitted_exponent(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        .map(|&(x, y)| (x.ln(), y.ln()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let m = logs.len() as f64;
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / m,
        logs.iter().map(|p| p.1).sum::<f64>() / m,
    );
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// A chart's title, unit and the value of a row it shows.
type Growth = (&'static str, &'static str, fn(&Row) -> Option<f64>);

/// Three log-log charts (first plan, whole run, peak memory), a line per
/// planner named with its fitted exponent.
fn growth_figure(rows: &[Row], planners: &[String]) -> String {
    let metrics: [Growth; 3] = [
        ("first plan", "seconds", |r| {
            r.first_plan_s.or(Some(r.time_s))
        }),
        ("whole run", "seconds", |r| Some(r.time_s)),
        ("peak memory", "MB", |r| {
            r.peak_mem_bytes.map(|b| b as f64 / 1e6)
        }),
    ];
    let charts: Vec<Chart> = metrics
        .iter()
        .map(|&(title, unit, value)| {
            let series = planners
                .iter()
                .map(|p| {
                    let points = medians(rows, p, value);
                    let name = match fitted_exponent(&points) {
                        Some(k) => format!("{p}: n^{k:.2}"),
                        None => p.clone(),
                    };
                    Series { name, points }
                })
                .collect();
            Chart {
                log_x: true,
                ..Chart::by_objects(
                    format!("{title} (median of the solved)"),
                    unit,
                    series,
                    true,
                )
            }
        })
        .collect();
    figure(
        "Beyond the paper: growth with the number of objects (density 0.3, log scales)",
        &charts,
        3,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fitted_exponent_of_a_power_law_is_its_power() {
        let cube: Vec<(f64, f64)> = [10.0, 20.0, 50.0, 100.0]
            .iter()
            .map(|&n: &f64| (n, 0.5 * n.powi(3)))
            .collect();
        assert!((fitted_exponent(&cube).unwrap() - 3.0).abs() < 1e-9);
        let flat = [(10.0, 2.0), (1000.0, 2.0)];
        assert!(fitted_exponent(&flat).unwrap().abs() < 1e-12);
        assert_eq!(fitted_exponent(&[(10.0, 1.0)]), None);
    }
}
