//! Every registered planner on the shared fixtures and on seeded random instances;
//! every plan is replayed through the checker, and statuses respect the planner's specs.

mod common;

use rearrange::generate::{GenerateSpec, generate};
use rearrange::instance::Instance;
use rearrange::plan::Status;
use rearrange::planners::{self, Context, Limits};

fn instances() -> Vec<(String, Instance)> {
    let mut v: Vec<(String, Instance)> = [
        "corridor.json",
        "l_room.json",
        "obstacle_room.json",
        "tangent.json",
    ]
    .into_iter()
    .map(|f| (f.to_string(), common::fixture(f)))
    .collect();
    for seed in 0..6 {
        let spec = GenerateSpec {
            objects: 6 + seed as usize,
            density: 0.15 + 0.03 * seed as f64,
            seed,
            workspace_width: None,
            sizes: Vec::new(),
        };
        v.push((format!("random seed {seed}"), generate(&spec).unwrap()));
    }
    v
}

#[test]
fn every_planner_gives_checked_plans_and_honest_statuses() {
    for (name, inst) in instances() {
        let ctx = Context::new(&inst, 7);
        for p in planners::registry() {
            let plan = planners::solve(p.as_ref(), &ctx, &Limits::with_time(Some(20.0)));
            common::assert_valid(&inst, &plan, &format!("{} on {name}", p.name()));
            let specs = p.specs();
            if plan.status == Status::Solved && specs.monotone {
                let moving = (0..inst.n())
                    .filter(|&i| inst.starts[i] != inst.goals[i])
                    .count();
                assert_eq!(plan.actions.len(), moving, "{} on {name}", p.name());
            }
            if plan.status == Status::NotMonotone {
                assert!(specs.monotone, "{} may not claim not_monotone", p.name());
            }
            if plan.status == Status::Exhausted && specs.complete {
                // A complete planner runs out of its search space only where a
                // proof is impossible, and then it says why.
                assert!(plan.stats.reason.is_some(), "{} on {name}", p.name());
            }
            assert_eq!(plan.planner, p.name());
            assert!(plan.stats.time_s.is_some());
            assert!(plan.stats.config.is_some());
        }
    }
}

#[test]
fn a_zero_time_limit_gives_timeout() {
    let inst = generate(&GenerateSpec {
        objects: 30,
        density: 0.2,
        seed: 1,
        workspace_width: None,
        sizes: Vec::new(),
    })
    .unwrap();
    for p in planners::registry() {
        let ctx = Context::new(&inst, 0);
        let plan = planners::solve(p.as_ref(), &ctx, &Limits::with_time(Some(0.0)));
        assert_eq!(plan.status, Status::Timeout, "{}", p.name());
    }
}
