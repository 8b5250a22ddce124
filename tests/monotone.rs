//! Monotone planners against each other and against known answers.

mod common;

use common::fixture;
use rearrange::bitset::ObjSet;
use rearrange::generate::{GenerateSpec, generate};
use rearrange::instance::Instance;
use rearrange::plan::{Status, check};
use rearrange::planners::monotone::MonotoneProblem;
use rearrange::planners::monotone::dfs_dp::{DfsDp, search};
use rearrange::planners::paths::PathDictionary;
use rearrange::planners::{self, Context, Limits};
use rearrange::regions::{RegionGraph, RegionSettings};

fn small_random() -> Vec<Instance> {
    let mut v = Vec::new();
    for n in [4, 6, 8, 10] {
        for d in [0.1, 0.2, 0.3] {
            for seed in 0..4 {
                v.push(
                    generate(&GenerateSpec {
                        objects: n,
                        density: d,
                        seed: seed * 1000 + n as u64,
                        workspace_width: None,
                    })
                    .unwrap(),
                );
            }
        }
    }
    v
}

fn dfs(inst: &Instance, g: &RegionGraph, prune: bool) -> Status {
    let prob = MonotoneProblem::new(inst);
    let mut dict = PathDictionary::default();
    search(
        g,
        &prob,
        ObjSet::EMPTY,
        &mut dict,
        &Limits::default(),
        &DfsDp { prune },
    )
    .status
}

#[test]
fn pruned_dfs_dp_agrees_with_plain_alg2() {
    let (mut yes, mut no) = (0, 0);
    for inst in small_random() {
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let plain = dfs(&inst, &g, false);
        let pruned = dfs(&inst, &g, true);
        assert_eq!(plain, pruned, "{}", inst.to_json());
        match plain {
            Status::Solved => yes += 1,
            _ => no += 1,
        }
    }
    assert!(yes > 5 && no > 5, "{yes} monotone, {no} not");
}

#[test]
fn solved_monotone_plans_pass_the_checker_with_one_action_per_moving_object() {
    for inst in small_random() {
        let ctx = Context::new(&inst, 0);
        let p = planners::by_name("dfs-dp").unwrap();
        let plan = planners::solve(p.as_ref(), &ctx, &Limits::default());
        if plan.status == Status::Solved {
            check(&inst, &plan).unwrap();
            let moving = (0..inst.n())
                .filter(|&i| inst.starts[i] != inst.goals[i])
                .count();
            assert_eq!(plan.actions.len(), moving);
        } else {
            assert_eq!(plan.status, Status::NotMonotone);
        }
    }
}

#[test]
fn tangent_fixture_is_monotone() {
    let inst = fixture("tangent.json");
    let ctx = Context::new(&inst, 0);
    let plan = planners::solve(
        planners::by_name("dfs-dp").unwrap().as_ref(),
        &ctx,
        &Limits::default(),
    );
    assert_eq!(plan.status, Status::Solved);
    check(&inst, &plan).unwrap();
}
