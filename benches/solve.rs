//! One library call as the Python package and the command line make it:
//! `Context::new` and `planners::solve` (region graph, planner, checker, lower
//! bound) on a seeded monotone instance of 30 objects at density 0.1, solved by
//! `dfs-dp`: `cargo bench --bench solve`. `python/benches/overhead.py` times
//! the same call from Python, so that the two medians give the binding's cost.

use criterion::{Criterion, criterion_group, criterion_main};
use rearrange::generate::{GenerateSpec, Kind, generate_kind};
use rearrange::planners::{self, Context, Limits};
use std::hint::black_box;

fn solve(c: &mut Criterion) {
    let spec = GenerateSpec {
        objects: 30,
        density: 0.1,
        seed: 1,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    };
    let (inst, _) = generate_kind(&spec, Kind::Monotone).expect("monotone");
    let planner = planners::by_name("dfs-dp").expect("dfs-dp");
    let mut group = c.benchmark_group("solve_n30_d0.1_monotone");
    group.sample_size(30);
    group.bench_function("dfs-dp", |b| {
        b.iter(|| {
            let ctx = Context::new(&inst, 0);
            let plan = planners::solve(planner.as_ref(), &ctx, &Limits::with_time(None));
            assert!(plan.status == rearrange::plan::Status::Solved);
            black_box(plan)
        })
    });
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
