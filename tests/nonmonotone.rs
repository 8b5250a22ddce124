//! Non-monotone planners on constructed cases with known optima, against the
//! exhaustive optimum on random instances, and for reproducibility.

mod common;

use rearrange::generate::{GenerateSpec, generate};
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};

const NON_MONOTONE: [&str; 6] = [
    "informed",
    "rrt-mrs",
    "rrt-fmrs",
    "rrt-dfs-dp",
    "supernode-rrt",
    "optimal",
];

fn run_with(inst: &Instance, planner: &str, limits: Limits, seed: u64) -> Plan {
    let p = planners::by_name(planner).unwrap();
    let ctx = Context::new(inst, seed);
    let plan = planners::solve(p.as_ref(), &ctx, &limits);
    common::assert_valid(inst, &plan, planner);
    plan
}

/// A node budget that decides the outcome, with a deadline far enough away
/// never to: results that do not depend on the machine's speed.
fn nodes(n: u64) -> Limits {
    Limits {
        max_nodes: Some(n),
        ..Limits::with_time(Some(300.0))
    }
}

fn solved_with(inst: &Instance, planner: &str) -> (usize, usize) {
    let plan = run_with(inst, planner, nodes(200_000), 1);
    assert_eq!(plan.status, Status::Solved, "{planner}: {:?}", plan.stats);
    (plan.actions.len(), plan.buffers_used())
}

#[test]
fn a_ring_of_five_needs_one_buffer() {
    let inst = common::fixture("ring5.json");
    assert_eq!(
        run_with(&inst, "dfs-dp", nodes(20_000), 0).status,
        Status::NotMonotone
    );
    assert_eq!(solved_with(&inst, "optimal"), (6, 1));
    assert_eq!(solved_with(&inst, "informed"), (6, 1));
    for p in NON_MONOTONE {
        let (actions, _) = solved_with(&inst, p);
        assert!(actions >= 6, "{p} beat the optimum");
    }
}

#[test]
fn two_independent_rings_need_two_buffers() {
    let inst = common::fixture("two_rings.json");
    assert_eq!(solved_with(&inst, "optimal"), (10, 2));
    let (actions, buffers) = solved_with(&inst, "informed");
    assert!(actions >= 10 && buffers >= 2);
}

#[test]
fn a_swap_in_a_corridor_with_a_pocket_takes_three_actions() {
    let inst = common::fixture("pocket_swap.json");
    assert_eq!(
        run_with(&inst, "dfs-dp", nodes(20_000), 0).status,
        Status::NotMonotone
    );
    assert_eq!(solved_with(&inst, "optimal"), (3, 1));
    assert_eq!(solved_with(&inst, "informed"), (3, 1));
}

#[test]
fn a_swap_in_a_corridor_without_a_pocket_is_never_solved() {
    let inst = common::fixture("corridor_swap.json");
    for p in NON_MONOTONE {
        let plan = run_with(&inst, p, nodes(20_000), 3);
        assert!(
            matches!(plan.status, Status::Exhausted),
            "{p}: {:?}",
            plan.status
        );
    }
}

#[test]
fn informed_never_beats_the_optimum_on_random_instances() {
    let mut compared = 0;
    for seed in 0..12u64 {
        let inst = generate(&GenerateSpec {
            objects: 7 + (seed % 4) as usize,
            density: 0.225,
            seed: 100 + seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        })
        .unwrap();
        let opt = run_with(&inst, "optimal", nodes(200_000), seed);
        let inf = run_with(&inst, "informed", nodes(200_000), seed);
        if opt.status == Status::Solved {
            assert_eq!(inf.status, Status::Solved, "seed {seed}");
            assert!(inf.actions.len() >= opt.actions.len(), "seed {seed}");
            compared += 1;
        }
        for p in ["rrt-dfs-dp", "supernode-rrt", "rrt-mrs", "rrt-fmrs"] {
            let plan = run_with(&inst, p, nodes(20_000), seed);
            if plan.status == Status::Solved && opt.status == Status::Solved {
                assert!(plan.actions.len() >= opt.actions.len(), "{p} seed {seed}");
            }
        }
    }
    assert!(compared >= 8, "only {compared} instances compared");
}

#[test]
fn the_same_seed_gives_the_same_plan() {
    let inst = generate(&GenerateSpec {
        objects: 12,
        density: 0.25,
        seed: 5,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap();
    // A node budget instead of a deadline: the outcome may not depend on speed.
    let budget = |p: &str| {
        let planner = planners::by_name(p).unwrap();
        let ctx = Context::new(&inst, 9);
        let limits = Limits {
            max_nodes: Some(3000),
            ..Limits::default()
        };
        planners::solve(planner.as_ref(), &ctx, &limits)
    };
    for p in NON_MONOTONE {
        let a = budget(p);
        let b = budget(p);
        common::assert_valid(&inst, &a, "first run");
        assert_eq!(a.status, b.status, "{p}");
        assert_eq!(
            serde_json::to_string(&a.actions).unwrap(),
            serde_json::to_string(&b.actions).unwrap(),
            "{p}"
        );
    }
}
