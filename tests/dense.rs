//! Planning where the paper's candidates fall short: spots only the free space
//! offers, objects at their goals that must step aside, and the lower bound.

mod common;

use rearrange::generate::{GenerateSpec, generate};
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::bounds::{self, lower_bound};
use rearrange::planners::{self, Context, Limits};

/// A node budget that decides, with a deadline far enough away never to.
fn budget(nodes: u64) -> Limits {
    Limits {
        max_nodes: Some(nodes),
        ..Limits::with_time(Some(300.0))
    }
}

fn run(inst: &Instance, planner: &str, limits: Limits) -> Plan {
    let p = planners::by_name(planner).unwrap();
    let ctx = Context::new(inst, 1);
    let plan = planners::solve(p.as_ref(), &ctx, &limits);
    common::assert_valid(inst, &plan, planner);
    plan
}

/// The plans of `lazy` and `optimal` on `inst`, each asserted solved in
/// exactly `actions` actions (the optimum of a scene where it is known).
fn lazy_and_optimal_solve_in(inst: &Instance, actions: usize) -> Vec<Plan> {
    ["lazy", "optimal"]
        .into_iter()
        .map(|planner| {
            let plan = run(inst, planner, budget(200_000));
            assert_eq!(
                (plan.status, plan.actions.len()),
                (Status::Solved, actions),
                "{planner}: {:?}",
                plan.stats
            );
            plan
        })
        .collect()
}

/// Two objects swap the ends of a corridor 2.2 r wide and 12 r long; the only
/// room to let one pass is a side pocket 2.2 r wide and 2.5 r deep starting at
/// `x`, above the corridor or below it. No instance buffer: the spot must come
/// from the free space.
fn pocket_swap(x: f64, above: bool) -> Instance {
    let (w, h, pw, pd) = (12.0, 2.2, 2.2, 2.5);
    let (y0, ring): (f64, Vec<[f64; 2]>) = if above {
        (
            0.0,
            vec![
                [0.0, 0.0],
                [w, 0.0],
                [w, h],
                [x + pw, h],
                [x + pw, h + pd],
                [x, h + pd],
                [x, h],
                [0.0, h],
            ],
        )
    } else {
        (
            pd,
            vec![
                [0.0, pd],
                [x, pd],
                [x, 0.0],
                [x + pw, 0.0],
                [x + pw, pd],
                [w, pd],
                [w, pd + h],
                [0.0, pd + h],
            ],
        )
    };
    let (a, b) = ([1.1, y0 + 1.1], [w - 1.1, y0 + 1.1]);
    let text = serde_json::json!({
        "radius": 1.0,
        "workspace": {"polygon": ring},
        "starts": [a, b],
        "goals": [b, a],
    });
    Instance::from_json(&text.to_string()).unwrap()
}

#[test]
fn a_swap_with_a_pocket_anywhere_takes_three_actions() {
    for above in [true, false] {
        for x in [2.5, 4.9, 7.3] {
            let inst = pocket_swap(x, above);
            assert_eq!(lower_bound(&inst).actions, 3);
            for planner in ["lazy", "optimal"] {
                let plan = run(&inst, planner, budget(200_000));
                assert_eq!(
                    (plan.status, plan.actions.len()),
                    (Status::Solved, 3),
                    "{planner}, pocket at {x}, above {above}: {:?}",
                    plan.stats
                );
            }
        }
    }
}

/// Object 2 must cross a row of two objects already at their goals (start =
/// goal) that touch the side walls; the gap between them is narrower than a
/// disc by `short` (relative to `2r`).
fn narrow_gap(short: f64) -> Instance {
    let d = 4.0 - 2.0 * short;
    let (left, right) = (1.0, 1.0 + d);
    let text = serde_json::json!({
        "radius": 1.0,
        "workspace": {"width": right + 1.0, "height": 12.0},
        "starts": [[left, 6.0], [right, 6.0], [right / 2.0 + 0.5, 1.5]],
        "goals": [[left, 6.0], [right, 6.0], [right / 2.0 + 0.5, 10.5]],
    });
    Instance::from_json(&text.to_string()).unwrap()
}

/// The in-plane lower bound of `inst`, as every plan's stats carry it.
fn plane_bound(inst: &Instance) -> usize {
    bounds::plane_bound(&Context::new(inst, 0), &Limits::default())
        .unwrap()
        .actions
}

#[test]
fn an_object_at_its_goal_steps_aside_for_one_that_must_pass() {
    let inst = narrow_gap(0.01);
    // One object moves; neither of the others needs to by the overlap graph.
    assert_eq!(lower_bound(&inst).actions, 1);
    // In the plane the two at their goals cut its way: one steps aside and
    // back, and the bound meets the optimum.
    assert_eq!(plane_bound(&inst), 3);
    // A gap a hair wider than a disc lets it pass: nothing more is proved.
    assert_eq!(plane_bound(&narrow_gap(-0.01)), 1);
    assert_eq!(
        run(&inst, "dfs-dp", budget(10_000)).status,
        Status::NotMonotone
    );
    for plan in lazy_and_optimal_solve_in(&inst, 3) {
        // The one that stepped aside came back.
        let movers: Vec<usize> = plan.actions.iter().map(|a| a.object).collect();
        assert_eq!(movers.iter().filter(|&&o| o == 2).count(), 1, "{movers:?}");
    }
}

/// A corridor one disc wide with a pocket above its middle: object 0 goes
/// from the left end to the right end, object 1 from the right part to the
/// left part. No goal overlaps the other's start, so the overhand bound is 2;
/// but every walk of 0 crosses 1's start and 1's goal, so the two must pass
/// each other through the pocket: 3 actions, which the in-plane bound proves.
#[test]
fn two_objects_that_must_pass_each_other_in_a_corridor_need_three_actions() {
    let ring = [
        [0.0, 0.0],
        [14.0, 0.0],
        [14.0, 2.2],
        [8.2, 2.2],
        [8.2, 5.0],
        [6.0, 5.0],
        [6.0, 2.2],
        [0.0, 2.2],
    ];
    let text = serde_json::json!({
        "radius": 1.0, "workspace": {"polygon": ring},
        "starts": [[1.1, 1.1], [11.0, 1.1]], "goals": [[12.9, 1.1], [3.5, 1.1]]});
    let inst = Instance::from_json(&text.to_string()).unwrap();
    assert_eq!(lower_bound(&inst).actions, 2);
    assert_eq!(plane_bound(&inst), 3);
    for plan in lazy_and_optimal_solve_in(&inst, 3) {
        assert_eq!(plan.stats.plane_lower_bound, Some(3));
    }
}

/// Object 0 must pass a gate of two discs (objects 1 and 2) in a room 8 high:
/// either disc alone leaves it a way, both together close it, and neither
/// can go home first (their goals overlap 0's start). No ordering is proved
/// with one disc at a time, so the other terms allow a plan of 3 actions; but
/// no order of single moves works, which DFS_DP proves on the outer
/// decomposition: 4 actions, the optimum (one disc steps aside).
#[test]
fn a_gate_that_only_two_discs_close_together_costs_one_action_more() {
    let text = serde_json::json!({
        "radius": 1.0, "workspace": {"width": 12.0, "height": 8.0},
        "starts": [[2.0, 4.0], [6.0, 5.5], [6.0, 2.5]],
        "goals": [[10.0, 4.0], [2.0, 5.9], [2.0, 2.1]]});
    let inst = Instance::from_json(&text.to_string()).unwrap();
    assert_eq!(lower_bound(&inst).actions, 3);
    let bound = bounds::plane_bound(&Context::new(&inst, 0), &Limits::default()).unwrap();
    assert!(bound.not_monotone, "{bound:?}");
    assert_eq!(bound.actions, 4);
    assert_eq!(
        run(&inst, "dfs-dp", budget(10_000)).status,
        Status::NotMonotone
    );
    for plan in lazy_and_optimal_solve_in(&inst, 4) {
        assert_eq!(plan.stats.plane_lower_bound, Some(4));
    }
}

#[test]
fn plans_respect_the_lower_bound_and_the_optimum() {
    let mut compared = 0;
    for seed in 0..10u64 {
        let inst = generate(&GenerateSpec {
            objects: 5 + (seed % 4) as usize,
            density: 0.25,
            seed: 300 + seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        })
        .unwrap();
        let lb = lower_bound(&inst).actions;
        let plane = plane_bound(&inst);
        assert!(
            plane >= lb,
            "seed {seed}: the in-plane bound below the overhand one"
        );
        let lazy = run(&inst, "lazy", budget(400_000));
        let opt = run(&inst, "optimal", budget(400_000));
        assert_eq!(lazy.status, Status::Solved, "seed {seed}: {:?}", lazy.stats);
        assert!(
            lazy.actions.len() >= lb,
            "seed {seed}: below the lower bound"
        );
        assert_eq!(lazy.stats.lower_bound, Some(lb));
        if opt.status == Status::Solved {
            // The optimum among the candidate spots is at least the true one,
            // which no bound exceeds.
            assert!(opt.actions.len() >= plane, "seed {seed}: {plane} > optimum");
            // The same candidates and the same exhaustive search: never worse.
            assert!(
                lazy.actions.len() <= opt.actions.len(),
                "seed {seed}: lazy {} > optimal {}",
                lazy.actions.len(),
                opt.actions.len()
            );
            compared += 1;
        }
    }
    assert!(compared >= 8, "only {compared} compared");
}

#[test]
fn dense_tables_are_solved_within_a_node_budget() {
    // Beyond the paper's sizes: density 0.3, 30 objects.
    for seed in 0..3 {
        let inst = generate(&GenerateSpec {
            objects: 30,
            density: 0.3,
            seed: 7_300_030_000 + seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        })
        .unwrap();
        let plan = run(&inst, "lazy", budget(20_000));
        assert_eq!(plan.status, Status::Solved, "seed {seed}: {:?}", plan.stats);
        assert!(plan.actions.len() >= lower_bound(&inst).actions);
    }
}

#[test]
fn on_small_tables_lazy_reaches_the_optimum() {
    // TRLB D = 0.3, n = 10, pair (0, 1): the runs and ruin and recreate end at
    // 15 actions; the optimum among the candidate spots is 13 (3 above the
    // lower bound) and takes the exhaustive search about 1.1 million nodes,
    // past the default solve's attempts: asked to keep improving, lazy gives
    // the exhaustive search all that is left.
    let Some(inst) = common::trlb_pair("0.3", 10, 0, 1) else {
        return;
    };
    let lazy = run(
        &inst,
        "lazy",
        Limits {
            keep_improving: true,
            ..budget(3_000_000)
        },
    );
    let opt = run(&inst, "optimal", budget(3_000_000));
    assert_eq!(opt.status, Status::Solved, "{:?}", opt.stats);
    assert_eq!(opt.actions.len(), 13);
    assert_eq!(lazy.actions.len(), opt.actions.len(), "{:?}", lazy.stats);
    assert_eq!(
        lazy.stats.extra.get("optimal_among_candidates"),
        Some(&serde_json::Value::Bool(true))
    );
}

#[test]
fn a_table_packed_near_its_limit_is_solved_by_runs_that_bring_the_walled_in_first() {
    // TRLB D = 0.5, n = 10, pair (0, 1): ten discs where a staggered lattice
    // holds twelve. The greedy run walls objects in behind others at their
    // goals; later runs bring those home first and reach the goals, in far
    // fewer actions than the lattice plan (55), once the only one here.
    let Some(inst) = common::trlb_pair("0.5", 10, 0, 1) else {
        return;
    };
    let plan = run(&inst, "lazy", budget(3_000_000));
    assert_eq!(plan.status, Status::Solved, "{:?}", plan.stats);
    let bound = lower_bound(&inst).actions;
    assert!(plan.actions.len() >= bound);
    assert_eq!(
        plan.stats.extra.get("lattice_plan"),
        Some(&serde_json::json!(false))
    );
    assert!(
        plan.actions.len() <= 2 * bound,
        "{} actions, bound {bound}",
        plan.actions.len()
    );
}
