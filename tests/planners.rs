//! Every registered planner on the shared fixtures and on seeded random
//! instances, under a node budget and no deadline (the same answers at any
//! machine load): every plan is replayed by both checkers, the statuses
//! respect the planners' specs, and the planners agree with each other and
//! with the answers known for these tables.

mod common;

use rearrange::generate::{GenerateSpec, generate};
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};
use std::collections::BTreeMap;

/// Search nodes per run: far more than any planner needs on these tables.
const NODES: u64 = 100_000;

/// The instances, and whether a plan exists (`false` for the two fixtures
/// where two discs would have to pass each other in a corridor one disc
/// wide: no planner proves it, none may solve them).
fn instances() -> Vec<(String, Instance, bool)> {
    let mut v: Vec<(String, Instance, bool)> = [
        ("corridor.json", false),
        ("l_room.json", false),
        ("obstacle_room.json", true),
        ("tangent.json", true),
    ]
    .into_iter()
    .map(|(f, feasible)| (f.to_string(), common::fixture(f), feasible))
    .collect();
    for seed in 0..6 {
        let spec = GenerateSpec {
            objects: 6 + seed as usize,
            density: 0.15 + 0.03 * seed as f64,
            seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        };
        v.push((
            format!("random seed {seed}"),
            generate(&spec).unwrap(),
            true,
        ));
    }
    v
}

/// Every planner's plan on `inst`, by name.
fn plans(inst: &Instance) -> BTreeMap<&'static str, Plan> {
    let limits = Limits {
        max_nodes: Some(NODES),
        ..Limits::default()
    };
    planners::registry()
        .into_iter()
        .map(|p| {
            let ctx = Context::new(inst, 7);
            (p.name(), planners::solve(p.as_ref(), &ctx, &limits))
        })
        .collect()
}

#[test]
fn every_planner_gives_checked_plans_and_honest_statuses() {
    let mut solved_somewhere = 0;
    for (name, inst, feasible) in instances() {
        let plans = plans(&inst);
        let moving = inst
            .starts
            .iter()
            .enumerate()
            .filter(|&(i, _)| !inst.stays(i))
            .count();
        for p in planners::registry() {
            let plan = &plans[p.name()];
            let what = format!("{} on {name}", p.name());
            common::assert_valid(&inst, plan, &what);
            assert_ne!(plan.status, Status::Timeout, "{what}: no deadline was set");
            assert_eq!(plan.planner, p.name());
            assert!(
                plan.stats.time_s.is_some() && plan.stats.config.is_some(),
                "{what}"
            );
            let specs = p.specs();
            if plan.status == Status::Solved {
                solved_somewhere += 1;
                assert!(feasible, "{what}: solved a table known to have no plan");
                if specs.monotone {
                    assert_eq!(plan.actions.len(), moving, "{what}");
                }
                if let Some(lb) = plan.stats.plane_lower_bound {
                    assert!(plan.actions.len() >= lb, "{what}: below the lower bound");
                }
            }
            if plan.status == Status::NotMonotone {
                assert!(specs.monotone, "{what} may not claim not_monotone");
            }
            if specs.complete {
                // A complete planner decides within the budget, and says why
                // when it cannot.
                assert!(
                    matches!(plan.status, Status::Solved | Status::NotMonotone),
                    "{what}: {} ({:?})",
                    plan.status,
                    plan.stats.reason
                );
            }
        }
        // The complete monotone planners agree; fmRS solves only what they
        // solve; a non-monotone planner solves whatever they solve.
        let decision = plans["dfs-dp"].status;
        for p in ["mrs", "ip"] {
            assert_eq!(plans[p].status, decision, "{p} and dfs-dp on {name}");
        }
        if plans["fmrs"].status == Status::Solved {
            assert_eq!(decision, Status::Solved, "fmrs on {name}");
        }
        if !feasible {
            continue;
        }
        // The non-monotone searches of the project solve every feasible table
        // here, and none with fewer actions than the exhaustive optimum.
        let optimum = plans["optimal"].actions.len();
        for p in ["lazy", "informed", "optimal", "rrt-dfs-dp", "supernode-rrt"] {
            assert_eq!(plans[p].status, Status::Solved, "{p} on {name}");
        }
        for (p, plan) in &plans {
            if plan.status == Status::Solved {
                assert!(plan.actions.len() >= optimum, "{p} beats optimal on {name}");
            }
        }
        // On these small tables lazy reaches the optimum.
        assert_eq!(plans["lazy"].actions.len(), optimum, "lazy on {name}");
    }
    assert!(solved_somewhere > 50, "{solved_somewhere} plans in all");
}

#[test]
fn a_zero_time_limit_gives_timeout() {
    let inst = generate(&GenerateSpec {
        objects: 30,
        density: 0.2,
        seed: 1,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap();
    for p in planners::registry() {
        let ctx = Context::new(&inst, 0);
        let plan = planners::solve(p.as_ref(), &ctx, &Limits::with_time(Some(0.0)));
        assert_eq!(plan.status, Status::Timeout, "{}", p.name());
        assert!(plan.actions.is_empty(), "{}", p.name());
    }
}
