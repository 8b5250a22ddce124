//! The experiment pipeline on tiny settings: files written, rows complete,
//! shards that merge back into the whole run.

use rearrange::bench::experiments::{self, BenchOptions};
use rearrange::bench::{Class, read_csv};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rearrange-bench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn tiny(out: PathBuf) -> BenchOptions {
    BenchOptions {
        // A node budget decides, with a deadline far enough away never to:
        // the shards and the whole run may not differ by the machine's speed.
        time_limit: Some(300.0),
        max_nodes: Some(20_000),
        threads: 2,
        out,
        planners: Some(vec!["informed".into(), "dfs-dp".into()]),
        objects: Some(vec![6, 8]),
        densities: Some(vec![0.2]),
        instances: Some(3),
        ..Default::default()
    }
}

fn key(rows: &[rearrange::bench::Row]) -> Vec<(String, String, String, usize)> {
    let mut v: Vec<_> = rows
        .iter()
        .map(|r| {
            (
                r.instance.clone(),
                r.planner.clone(),
                r.status.to_string(),
                r.actions,
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn shards_merge_back_into_the_whole_run() {
    let whole_dir = dir("whole");
    let whole = experiments::sweep(&tiny(whole_dir.clone())).unwrap();
    assert_eq!(whole.rows.len(), 2 * 2 * 3);
    for f in &whole.files {
        assert!(f.is_file(), "{}", f.display());
    }
    assert!(whole_dir.join("instances/sweep_d0.2_n6_00.json").is_file());
    assert_eq!(read_csv(&whole_dir.join("sweep.csv")).unwrap(), whole.rows);
    let parts = dir("parts");
    let mut files = Vec::new();
    for k in 1..=2 {
        let opts = BenchOptions {
            shard: Some((k, 2)),
            ..tiny(parts.clone())
        };
        experiments::sweep(&opts).unwrap();
        files.push(parts.join(format!("sweep.shard{k}of2.csv")));
    }
    let rows = experiments::read_rows(&files).unwrap();
    let merged = experiments::merge_rows(&tiny(dir("merged")), rows).unwrap();
    assert_eq!(key(&merged.rows), key(&whole.rows));
    assert!(merged.table.contains("| informed |"));
}

#[test]
fn fig4_classifies_instances_and_counts_failures() {
    let out = dir("fig4");
    let opts = BenchOptions {
        densities: Some(vec![0.1, 0.85]),
        instances: Some(4),
        ..tiny(out)
    };
    let report = experiments::fig4(&opts).unwrap();
    let failed = report
        .rows
        .iter()
        .filter(|r| r.class == Class::Failed)
        .count();
    assert_eq!(failed, 4, "density 0.85 cannot be generated");
    assert!(
        report
            .rows
            .iter()
            .filter(|r| r.density == 0.1)
            .all(|r| r.class == Class::Monotone || r.class == Class::NonMonotone)
    );
}

#[test]
fn sizes_runs_two_size_tables_beside_their_one_size_counterparts() {
    let out = dir("sizes");
    let opts = BenchOptions {
        planners: Some(vec!["informed".into()]),
        objects: Some(vec![6]),
        instances: Some(2),
        ..tiny(out.clone())
    };
    let report = experiments::sizes(&opts).unwrap();
    // Two mixes, each a two-size table and its one-size counterpart.
    assert_eq!(report.rows.len(), 2 * 2 * 2);
    for class in [
        Class::Mix15,
        Class::Mix15Uniform,
        Class::Mix2,
        Class::Mix2Uniform,
    ] {
        let rows: Vec<_> = report.rows.iter().filter(|r| r.class == class).collect();
        assert_eq!(rows.len(), 2, "{class}");
        for r in rows {
            assert!(
                (r.density - 0.2).abs() < 1e-9,
                "{class}: density {}",
                r.density
            );
        }
    }
    let mixed =
        rearrange::instance::Instance::load(&out.join("instances/sizes_mix2_d0.2_n6_00.json"))
            .unwrap();
    let one =
        rearrange::instance::Instance::load(&out.join("instances/sizes_one2_d0.2_n6_00.json"))
            .unwrap();
    assert_eq!(mixed.radii.len(), 6);
    assert!(one.radii.is_empty());
    assert_eq!(mixed.workspace, one.workspace);
    assert!(
        report.table.contains("| 1:2 as one size |"),
        "{}",
        report.table
    );
    for f in &report.files {
        assert!(f.is_file(), "{}", f.display());
    }
}

#[test]
fn scale_fits_an_exponent_to_each_growth_and_draws_it_on_log_scales() {
    let out = dir("scale");
    let opts = BenchOptions {
        planners: Some(vec!["lazy".into()]),
        objects: Some(vec![6, 12]),
        densities: Some(vec![0.3]),
        instances: Some(2),
        threads: 1,
        ..tiny(out.clone())
    };
    let report = experiments::scale(&opts).unwrap();
    assert_eq!(report.rows.len(), 2 * 2);
    assert!(out.join("instances/scale_d0.3_n12_01.json").is_file());
    let svg = std::fs::read_to_string(out.join("scale.svg")).unwrap();
    // The two time charts name the lazy line by its fitted exponent; the
    // memory chart has no points here (the counting allocator is the
    // binary's, not the test harness's).
    assert_eq!(svg.matches("lazy: n^").count(), 2, "{svg}");
    for title in ["first plan", "whole run", "peak memory"] {
        assert!(svg.contains(title), "{title} missing");
    }
}
