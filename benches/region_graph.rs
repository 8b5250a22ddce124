//! Building the region graph: the one-sweep decomposition the crate uses against
//! the paper's literal Alg. 1 (one split per disc and region), on seeded
//! instances at density 0.2, and adding one position to a built graph against
//! building it again (n = 50, density 0.3): `cargo bench --bench region_graph`.

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use rearrange::generate::{GenerateSpec, generate};
use rearrange::geometry::Point;
use rearrange::instance::Instance;
use rearrange::regions::{RegionGraph, RegionSettings};
use std::hint::black_box;

fn instance(n: usize, density: f64) -> Instance {
    generate(&GenerateSpec {
        objects: n,
        density,
        seed: 1,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .expect("generate")
}

fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("region_graph_d0.2");
    group.sample_size(20);
    for n in [10, 30, 100, 200] {
        let inst = instance(n, 0.2);
        group.bench_with_input(BenchmarkId::new("sweep", n), &inst, |b, inst| {
            b.iter(|| black_box(RegionGraph::build(inst, RegionSettings::default())))
        });
        group.bench_with_input(BenchmarkId::new("alg1_splits", n), &inst, |b, inst| {
            b.iter(|| {
                black_box(RegionGraph::build_by_splits(
                    inst,
                    RegionSettings::default(),
                ))
            })
        });
    }
    group.finish();
}

/// Where a planner would park: the point of a fine grid inside the square
/// workspace (a disc's radius from its walls) farthest from every start and goal.
fn most_open_spot(inst: &Instance) -> Point {
    let (side, r) = (inst.workspace.ring()[2].x, inst.radius);
    let steps = 200;
    let clearance = |p: Point| {
        inst.starts
            .iter()
            .chain(&inst.goals)
            .map(|q| (p.x - q.x).hypot(p.y - q.y))
            .fold(f64::INFINITY, f64::min)
    };
    (0..=steps)
        .flat_map(|i| (0..=steps).map(move |j| (i, j)))
        .map(|(i, j)| {
            let t = |k: usize| r + (side - 2.0 * r) * k as f64 / steps as f64;
            Point::new(t(i), t(j))
        })
        .max_by(|a, b| clearance(*a).total_cmp(&clearance(*b)))
        .expect("a grid point")
}

fn add_position(c: &mut Criterion) {
    let mut group = c.benchmark_group("add_position_n50_d0.3");
    group.sample_size(30);
    let inst = instance(50, 0.3);
    let graph = RegionGraph::build(&inst, RegionSettings::default());
    let spot = most_open_spot(&inst);
    group.bench_function("incremental", |b| {
        b.iter_batched(
            || graph.clone(),
            |mut g| black_box(g.add_position(spot)),
            BatchSize::LargeInput,
        )
    });
    let with_spot = Instance {
        buffers: vec![spot],
        ..inst.clone()
    };
    group.bench_function("rebuild", |b| {
        b.iter(|| black_box(RegionGraph::build(&with_spot, RegionSettings::default())))
    });
    group.finish();
}

criterion_group!(benches, build, add_position);
criterion_main!(benches);
