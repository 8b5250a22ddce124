//! Monotone planners against each other and against known answers.

mod common;

use common::fixture;
use rearrange::generate::{GenerateSpec, generate};
use rearrange::instance::Instance;
use rearrange::plan::Status;
use rearrange::planners::monotone::dfs_dp::DfsDp;
use rearrange::planners::{self, Context, Limits};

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
                        sizes: Vec::new(),
                        shapes: Vec::new(),
                    })
                    .unwrap(),
                );
            }
        }
    }
    v
}

fn dfs(ctx: &Context, prune: bool) -> Status {
    planners::solve(&DfsDp { prune }, ctx, &Limits::default()).status
}

#[test]
fn pruned_dfs_dp_agrees_with_plain_alg2() {
    let (mut yes, mut no) = (0, 0);
    for inst in small_random() {
        let ctx = Context::new(&inst, 0);
        let plain = dfs(&ctx, false);
        let pruned = dfs(&ctx, true);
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
            common::assert_valid(&inst, &plan, "dfs-dp");
            let moving = (0..inst.n()).filter(|&i| !inst.stays(i)).count();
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
    common::assert_valid(&inst, &plan, "dfs-dp");
}

use rearrange::geometry::Point;
use rearrange::instance::Workspace;

fn pts(v: &[(f64, f64)]) -> Vec<Point> {
    v.iter().map(|&(x, y)| Point::new(x, y)).collect()
}

/// A dead-end corridor opening into a room; four objects in a row in the corridor.
fn chain() -> Instance {
    let inst = Instance {
        radius: 1.0,
        radii: Vec::new(),
        workspace: Workspace::Polygon(pts(&[
            (0.0, 0.0),
            (16.0, 0.0),
            (16.0, 8.0),
            (10.0, 8.0),
            (10.0, 2.4),
            (0.0, 2.4),
        ])),
        obstacles: vec![],
        starts: pts(&[(1.5, 1.2), (3.7, 1.2), (5.9, 1.2), (8.1, 1.2)]),
        goals: pts(&[(12.0, 4.0), (12.5, 6.5), (14.5, 4.5), (14.5, 1.5)]),
        buffers: vec![],
        shapes: Default::default(),
    };
    inst.validate().unwrap();
    inst
}

/// `k` objects on a circle, each goal on the next object's start.
fn ring(k: usize) -> Instance {
    let c = Point::new(7.0, 7.0);
    let at = |i: usize| {
        let a = std::f64::consts::TAU * i as f64 / k as f64;
        Point::new(c.x + 4.0 * a.cos(), c.y + 4.0 * a.sin())
    };
    let inst = Instance {
        radius: 1.0,
        radii: Vec::new(),
        workspace: Workspace::Rect {
            width: 14.0,
            height: 14.0,
        },
        obstacles: vec![],
        starts: (0..k).map(at).collect(),
        goals: (0..k).map(|i| at((i + 1) % k)).collect(),
        buffers: vec![],
        shapes: Default::default(),
    };
    inst.validate().unwrap();
    inst
}

const COMPLETE: [&str; 3] = ["dfs-dp", "mrs", "ip"];

/// Search nodes per run: far more than the complete planners need on these
/// tables. No deadline: the same verdicts at any machine load.
const NODES: u64 = 200_000;

fn run(inst: &Instance, name: &str) -> rearrange::plan::Plan {
    let ctx = Context::new(inst, 0);
    let limits = Limits {
        max_nodes: Some(NODES),
        ..Limits::default()
    };
    let plan = planners::solve(planners::by_name(name).unwrap().as_ref(), &ctx, &limits);
    common::assert_valid(inst, &plan, name);
    plan
}

#[test]
fn chain_moves_back_to_front() {
    let inst = chain();
    for name in COMPLETE {
        let plan = run(&inst, name);
        assert_eq!(plan.status, Status::Solved, "{name}");
        let order: Vec<usize> = plan.actions.iter().map(|a| a.object).collect();
        assert_eq!(order, vec![3, 2, 1, 0], "{name}");
    }
}

#[test]
fn l_room_order_matters() {
    // Object 1 sits in the elbow, object 0 further along the horizontal arm; 0's goal is
    // at the far end of the vertical arm and 1's goal back in the horizontal arm's dead end.
    let inst = Instance {
        radius: 1.0,
        radii: Vec::new(),
        workspace: Workspace::Polygon(pts(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 3.0),
            (3.0, 3.0),
            (3.0, 10.0),
            (0.0, 10.0),
        ])),
        obstacles: vec![],
        starts: pts(&[(1.5, 5.0), (1.5, 1.5)]),
        goals: pts(&[(1.5, 8.5), (8.5, 1.5)]),
        buffers: vec![],
        shapes: Default::default(),
    };
    inst.validate().unwrap();
    for name in COMPLETE {
        let plan = run(&inst, name);
        assert_eq!(plan.status, Status::Solved, "{name}");
        let order: Vec<usize> = plan.actions.iter().map(|a| a.object).collect();
        // 1 can leave the elbow first (to the right) but then 0 ... also goes first: both
        // orders work here; what matters is that every complete planner finds one.
        assert_eq!(order.len(), 2);
    }
    // Now 1's goal is in the vertical arm above 0: 0 must go first.
    let mut swapped = inst.clone();
    swapped.starts = pts(&[(1.5, 1.5), (8.5, 1.5)]);
    swapped.goals = pts(&[(1.5, 8.5), (1.5, 5.0)]);
    swapped.validate().unwrap();
    for name in COMPLETE {
        let plan = run(&swapped, name);
        assert_eq!(plan.status, Status::Solved, "{name}");
        let order: Vec<usize> = plan.actions.iter().map(|a| a.object).collect();
        assert_eq!(order, vec![0, 1], "{name}");
    }
}

#[test]
fn a_cycle_of_goals_is_not_monotone() {
    for k in [3, 5, 7] {
        let inst = ring(k);
        for name in COMPLETE {
            assert_eq!(
                run(&inst, name).status,
                Status::NotMonotone,
                "{name}, ring of {k}"
            );
        }
        assert_eq!(run(&inst, "fmrs").status, Status::Exhausted);
    }
}

#[test]
fn objects_at_their_goals_are_obstacles_and_never_move() {
    let mut inst = chain();
    // Object 4 stands still in the room, away from every path.
    inst.starts.push(Point::new(15.0, 7.0));
    inst.goals.push(Point::new(15.0, 7.0));
    inst.validate().unwrap();
    for name in COMPLETE.into_iter().chain(["fmrs"]) {
        let plan = run(&inst, name);
        if plan.status == Status::Solved {
            assert_eq!(plan.actions.len(), 4, "{name}");
            assert!(plan.actions.iter().all(|a| a.object != 4), "{name}");
        } else {
            assert_eq!(name, "fmrs");
        }
    }
    // Standing in the corridor mouth it blocks everyone: no monotone plan.
    let mut blocked = chain();
    blocked.starts.push(Point::new(10.5, 1.2));
    blocked.goals.push(Point::new(10.5, 1.2));
    blocked.validate().unwrap();
    for name in COMPLETE {
        assert_eq!(run(&blocked, name).status, Status::NotMonotone, "{name}");
    }
}

#[test]
fn complete_planners_agree_and_fmrs_is_never_wrong() {
    let (mut yes, mut no) = (0, 0);
    for inst in small_random().into_iter().filter(|i| i.n() <= 8) {
        let verdicts: Vec<Status> = COMPLETE
            .iter()
            .map(|name| run(&inst, name).status)
            .collect();
        // Each decides within the budget, and all the same way.
        assert!(
            verdicts
                .iter()
                .all(|s| matches!(s, Status::Solved | Status::NotMonotone)),
            "{verdicts:?}\n{}",
            inst.to_json()
        );
        assert!(
            verdicts.windows(2).all(|w| w[0] == w[1]),
            "{verdicts:?}\n{}",
            inst.to_json()
        );
        let dfs = verdicts[0];
        match dfs {
            Status::Solved => yes += 1,
            _ => no += 1,
        }
        let f = run(&inst, "fmrs").status;
        assert!(
            f == Status::Exhausted || f == dfs,
            "fmrs said {f}, dfs-dp {dfs}"
        );
    }
    assert!(yes > 5 && no > 5, "{yes} monotone, {no} not");
}
