//! Merging the CSV files of a sharded run back into one set of outputs.

use super::fig4::fig4_figure;
use super::fig5::fig5_figure;
use super::fig6::fig6_figure;
use super::sizes::sizes_figure;
use super::{BenchOptions, Report, per_density_figure, write_outputs};
use crate::bench::{BenchError, Row, read_csv};
use std::path::PathBuf;

/// Reads the rows of `files`, all of one experiment.
///
/// # Errors
/// Unreadable files, no rows, files of different experiments.
pub fn read_rows(files: &[PathBuf]) -> Result<Vec<Row>, BenchError> {
    let mut rows = Vec::new();
    for f in files {
        rows.extend(read_csv(f)?);
    }
    let Some(first) = rows.first() else {
        return Err(BenchError::NothingToMerge);
    };
    let name = first.experiment.clone();
    if let Some(r) = rows.iter().find(|r| r.experiment != name) {
        return Err(BenchError::MixedExperiments(name, r.experiment.clone()));
    }
    Ok(rows)
}

/// Writes the outputs of rows already read (see [`read_rows`]): the CSV files
/// of a sharded run merged into one set of outputs (CSV, table, figure) named
/// after their experiment.
///
/// # Errors
/// I/O errors.
pub fn merge_rows(opts: &BenchOptions, rows: Vec<Row>) -> Result<Report, BenchError> {
    let name = rows
        .first()
        .map(|r| r.experiment.clone())
        .unwrap_or_default();
    let mut planners: Vec<String> = Vec::new();
    for r in &rows {
        if !planners.contains(&r.planner) {
            planners.push(r.planner.clone());
        }
    }
    let mut densities: Vec<f64> = rows.iter().map(|r| r.density).collect();
    densities.sort_by(f64::total_cmp);
    densities.dedup_by(|a, b| (*a - *b).abs() < 5e-4);
    let proofs = name != "fig6";
    match name.as_str() {
        "fig4" => write_outputs(&name, opts, rows, false, fig4_figure),
        "fig5" => write_outputs(&name, opts, rows, proofs, |r| {
            fig5_figure(r, &densities, &planners)
        }),
        "fig6" => write_outputs(&name, opts, rows, proofs, |r| fig6_figure(r, &planners)),
        "sizes" => write_outputs(&name, opts, rows, proofs, |r| sizes_figure(r, &planners)),
        _ => write_outputs(&name, opts, rows, proofs, |r| {
            per_density_figure(&name, r, &planners)
        }),
    }
}
