//! Building the region graph (Alg. 1 plus adjacency) on seeded instances at
//! density 0.2: `cargo bench --bench region_graph`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rearrange::generate::{GenerateSpec, generate};
use rearrange::regions::{RegionGraph, RegionSettings};
use std::hint::black_box;

fn region_graph(c: &mut Criterion) {
    let mut group = c.benchmark_group("region_graph_d0.2");
    group.sample_size(20);
    for n in [10, 30, 100] {
        let inst = generate(&GenerateSpec {
            objects: n,
            density: 0.2,
            seed: 1,
            workspace_width: None,
        })
        .expect("generate");
        group.bench_with_input(BenchmarkId::from_parameter(n), &inst, |b, inst| {
            b.iter(|| black_box(RegionGraph::build(inst, RegionSettings::default())))
        });
    }
    group.finish();
}

criterion_group!(benches, region_graph);
criterion_main!(benches);
