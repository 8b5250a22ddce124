//! Limits hold: every kind of table returns under a node budget with the same
//! plan each time; a budget spent stops the bounds too; a stop flag stops a
//! solve whose bounds are not built yet, with no panic.

mod common;

use rearrange::generate::{GenerateSpec, generate};
use rearrange::geometry::Point;
use rearrange::geometry::shape::Shape;
use rearrange::instance::{Instance, Workspace};
use rearrange::plan::Status;
use rearrange::planners::{self, Context, Limits, bounds, stop_when};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// A ring of `n` discs in a row along a strip, each bound for the next one's
/// start: one cycle of dependencies through every object.
fn ring_strip(n: usize) -> Instance {
    let starts: Vec<Point> = (0..n)
        .map(|k| Point::new(2.5 * k as f64 + 2.0, 3.0))
        .collect();
    let goals = (0..n).map(|k| starts[(k + 1) % n]).collect();
    let inst = Instance {
        radius: 1.0,
        radii: Vec::new(),
        workspace: Workspace::Rect {
            width: 2.5 * n as f64 + 2.0,
            height: 6.0,
        },
        obstacles: Vec::new(),
        starts,
        goals,
        buffers: Vec::new(),
        shapes: Default::default(),
    };
    inst.validate().unwrap();
    inst
}

fn generated(objects: usize, density: f64, sizes: Vec<(f64, f64)>) -> Instance {
    generate(&GenerateSpec {
        objects,
        density,
        seed: 1,
        workspace_width: None,
        sizes,
        shapes: Vec::new(),
    })
    .unwrap()
}

/// Every kind of table, with the planners run on it.
fn tables() -> Vec<(String, Instance, Vec<&'static str>)> {
    let mut out = vec![
        (
            "ring strip of 2,000".to_string(),
            ring_strip(2_000),
            vec!["lazy"],
        ),
        (
            "generated d 0.3 n 300".into(),
            generated(300, 0.3, Vec::new()),
            vec!["lazy"],
        ),
        (
            "two sizes d 0.3 n 60".into(),
            generated(60, 0.3, vec![(1.0, 0.5), (2.0, 0.5)]),
            vec!["lazy"],
        ),
        (
            "proofs d 0.3 n 30".into(),
            generated(30, 0.3, Vec::new()),
            vec!["dfs-dp", "informed", "optimal"],
        ),
        (
            "shapes d 0.25 n 12".into(),
            generate(&GenerateSpec {
                objects: 12,
                density: 0.25,
                seed: 1,
                workspace_width: None,
                sizes: Vec::new(),
                shapes: vec![
                    (Shape::Rectangle([2.0, 0.8]), 1.0),
                    (Shape::Ellipse([1.2, 0.6]), 1.0),
                    (Shape::Disc(0.7), 1.0),
                ],
            })
            .unwrap(),
            vec!["lazy", "optimal"],
        ),
    ];
    if let Some(dir) = common::trlb_dataset() {
        for (d, n) in [(0.3, 200), (0.5, 30)] {
            let folder = dir.join(format!("D={d}")).join(format!("n={n}"));
            let inst = Instance::load_trlb(
                &folder.join(format!("0_{n}_{d}.json")),
                &folder.join(format!("1_{n}_{d}.json")),
            )
            .unwrap();
            out.push((format!("TRLB d {d} n {n}"), inst, vec!["lazy"]));
        }
    }
    out
}

/// Under a node budget and no deadline, each kind of table returns, its plan
/// valid when solved, and a second run gives the same plan: the budget
/// counts work, not time.
#[test]
fn every_kind_of_table_returns_under_a_node_budget_with_the_same_plan() {
    let limits = Limits {
        max_nodes: Some(300),
        ..Limits::default()
    };
    for (name, inst, names) in tables() {
        for planner in names {
            let p = planners::by_name(planner).unwrap();
            let run = || {
                let ctx = Context::new(&inst, 0);
                let mut plan = planners::solve(p.as_ref(), &ctx, &limits);
                plan.stats.time_s = None;
                plan.stats.first_plan_s = None;
                plan.stats.final_plan_s = None;
                plan
            };
            let (a, b) = (run(), run());
            common::assert_valid(&inst, &a, &format!("{planner} on {name}"));
            assert_ne!(
                a.status,
                Status::Timeout,
                "{planner} on {name}: no deadline"
            );
            assert_eq!(a, b, "{planner} on {name}: two runs differ");
        }
    }
}

/// `--max-nodes 1`: the planner's budget is spent, so the in-plane bound
/// (an outer decomposition and a DFS_DP proof) is not computed after it.
#[test]
fn a_spent_node_budget_stops_the_bounds() {
    let inst = generated(30, 0.3, Vec::new());
    let limits = Limits {
        max_nodes: Some(1),
        ..Limits::default()
    };
    let ctx = Context::new(&inst, 0);
    let plan = planners::solve(planners::by_name("dfs-dp").unwrap().as_ref(), &ctx, &limits);
    assert!(plan.stats.nodes.unwrap() >= 1);
    assert_eq!(plan.stats.plane_lower_bound, None, "{:?}", plan.stats);
    // With room left, the same solve reports both bounds.
    let roomy = Limits::default();
    let plan = planners::solve(planners::by_name("dfs-dp").unwrap().as_ref(), &ctx, &roomy);
    assert!(plan.stats.lower_bound.is_some() && plan.stats.plane_lower_bound.is_some());
}

/// A raised stop flag (a user's Ctrl-C) before the bounds exist: the bound
/// says it was not computed, the solve says `timeout`, and neither panics;
/// once the flag is down again the bound is there.
#[test]
fn a_stop_flag_stops_a_solve_whose_bounds_are_not_built() {
    let inst = generated(40, 0.3, Vec::new());
    let ctx = Context::new(&inst, 0);
    let flag = Arc::new(AtomicBool::new(true));
    {
        let _guard = stop_when(flag.clone());
        assert_eq!(bounds::plane_bound(&ctx, &Limits::default()), None);
        for p in planners::registry() {
            let plan = planners::solve(p.as_ref(), &ctx, &Limits::default());
            assert_eq!(plan.status, Status::Timeout, "{}", p.name());
        }
    }
    let bound = bounds::plane_bound(&ctx, &Limits::default()).expect("no flag now");
    assert!(bound.actions >= bounds::lower_bound(&inst).actions);
}
