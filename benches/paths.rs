//! Path realisation alone: the exact path of each object from its start to
//! its goal with the others at their starts (but those on its goal), on
//! seeded tables of 10, 30 and 100 objects at density 0.1 and 0.3:
//! `cargo bench --bench paths`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rearrange::generate::{GenerateSpec, generate};
use rearrange::regions::{RegionGraph, RegionSettings};
use std::hint::black_box;

/// For each object, its move from its start to its goal with every other
/// object at its start except those whose disc covers that goal (a table in
/// the middle of a plan), when a path exists: (object, occupied positions).
fn moves(inst: &rearrange::instance::Instance, graph: &RegionGraph) -> Vec<(usize, Vec<usize>)> {
    let n = inst.n();
    let r = inst.radius;
    let covers = |j: usize, o: usize| {
        let (a, b) = (inst.starts[j], inst.goals[o]);
        (a.x - b.x).hypot(a.y - b.y) < 2.0 * r
    };
    (0..n)
        .filter_map(|o| {
            let occupied: Vec<usize> = (0..n).filter(|&j| j != o && !covers(j, o)).collect();
            (graph.path(o, n + o, &occupied).is_some()).then_some((o, occupied))
        })
        .collect()
}

fn paths(c: &mut Criterion) {
    let mut group = c.benchmark_group("paths");
    group.sample_size(20);
    for density in [0.1, 0.3] {
        for n in [10, 30, 100] {
            let inst = generate(&GenerateSpec {
                objects: n,
                density,
                seed: 1,
                workspace_width: None,
                sizes: Vec::new(),
                shapes: Vec::new(),
            })
            .expect("generate");
            let graph = RegionGraph::build(&inst, RegionSettings::default());
            let moves = moves(&inst, &graph);
            let id = BenchmarkId::new(format!("d{density}"), format!("n{n}_{}moves", moves.len()));
            group.bench_with_input(id, &moves, |b, moves| {
                b.iter(|| {
                    for (o, occupied) in moves {
                        black_box(graph.path(*o, n + o, occupied));
                    }
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, paths);
criterion_main!(benches);
