//! Proofs that hold exactly: passages a hair wider than a disc are used,
//! passages a hair narrower are proved closed (disc-disc, disc-wall and
//! wall-wall gaps, the scene turned to every orientation of the polygons),
//! goals cut off by obstacles are infeasible. (That the inner and outer
//! decompositions bracket the true free space is tested with the regions.)

mod common;

use common::path_is_clear;
use rearrange::generate::{GenerateSpec, generate};
use rearrange::geometry::Point;
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};

/// Relative width of the gaps: a passage `2r (1 +- EPS)` wide.
const EPS: f64 = 1e-4;

/// Turns a scene (positions and a rectangle `w x h`, as a polygon) by `angle`
/// about its centre, into an instance: `fixed` positions are objects whose
/// start is their goal, `mover` goes from `from` to `to`.
fn scene(w: f64, h: f64, fixed: &[[f64; 2]], from: [f64; 2], to: [f64; 2], angle: f64) -> Instance {
    let (c, s) = (angle.cos(), angle.sin());
    let (cx, cy) = (w / 2.0, h / 2.0);
    let turn = |p: [f64; 2]| {
        let (x, y) = (p[0] - cx, p[1] - cy);
        [cx + c * x - s * y, cy + s * x + c * y]
    };
    let ring: Vec<[f64; 2]> = [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
        .into_iter()
        .map(turn)
        .collect();
    let mut starts: Vec<[f64; 2]> = fixed.iter().map(|&p| turn(p)).collect();
    let mut goals = starts.clone();
    starts.push(turn(from));
    goals.push(turn(to));
    let text = serde_json::json!({
        "radius": 1.0,
        "workspace": {"polygon": ring},
        "starts": starts,
        "goals": goals,
    });
    Instance::from_json(&text.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

/// Angles that put the gap against polygon edges, vertices and in between.
fn angles() -> Vec<f64> {
    let vertex = std::f64::consts::PI / 64.0;
    vec![0.0, vertex, 0.5 * vertex, 0.3, 1.0]
}

fn solve(inst: &Instance, planner: &str) -> Plan {
    let p = planners::by_name(planner).unwrap();
    let ctx = Context::new(inst, 0);
    let limits = Limits {
        max_nodes: Some(100_000),
        ..Limits::with_time(Some(120.0))
    };
    let plan = planners::solve(p.as_ref(), &ctx, &limits);
    common::assert_valid(inst, &plan, planner);
    plan
}

/// Two objects at their goals touch the side walls; the third must pass
/// between them through a gap `2r (1 + wider)` wide.
fn between_discs(wider: f64, angle: f64) -> Instance {
    let d = 2.0 + 2.0 * (1.0 + wider);
    let w = d + 2.0;
    scene(
        w,
        12.0,
        &[[1.0, 6.0], [1.0 + d, 6.0]],
        [w / 2.0, 1.5],
        [w / 2.0, 10.5],
        angle,
    )
}

/// One object at its goal touches the right wall; the other must pass between
/// it and the left wall through a gap `2r (1 + wider)` wide.
fn beside_a_disc(wider: f64, angle: f64) -> Instance {
    let x = 1.0 + 2.0 * (1.0 + wider);
    let w = x + 1.0;
    scene(w, 12.0, &[[x, 6.0]], [1.0, 1.5], [1.0, 10.5], angle)
}

/// Two rooms joined by a channel `2r (1 + wider)` wide and `r` long; one
/// object goes from the lower room to the upper one.
fn through_a_channel(wider: f64, angle: f64) -> Instance {
    let (w, half) = (8.0, 1.0 + wider);
    let (c, s) = (angle.cos(), angle.sin());
    let turn = |p: [f64; 2]| {
        let (x, y) = (p[0] - 4.0, p[1] - 6.0);
        [4.0 + c * x - s * y, 6.0 + s * x + c * y]
    };
    let ring: Vec<[f64; 2]> = [
        [0.0, 0.0],
        [w, 0.0],
        [w, 5.5],
        [4.0 + half, 5.5],
        [4.0 + half, 6.5],
        [w, 6.5],
        [w, 12.0],
        [0.0, 12.0],
        [0.0, 6.5],
        [4.0 - half, 6.5],
        [4.0 - half, 5.5],
        [0.0, 5.5],
    ]
    .into_iter()
    .map(turn)
    .collect();
    let text = serde_json::json!({
        "radius": 1.0,
        "workspace": {"polygon": ring},
        "starts": [turn([4.0, 2.0])],
        "goals": [turn([4.0, 10.0])],
    });
    Instance::from_json(&text.to_string()).unwrap()
}

fn expect_open(inst: &Instance, what: &str) {
    for planner in ["dfs-dp", "mrs"] {
        let plan = solve(inst, planner);
        assert_eq!(
            plan.status,
            Status::Solved,
            "{what}, {planner}: {:?}",
            plan.stats
        );
        assert_eq!(plan.actions.len(), 1, "{what}");
        let n = inst.n();
        let others: Vec<Point> = inst.starts[..n - 1].to_vec();
        assert!(
            path_is_clear(inst, &plan.actions[0].path, &others),
            "{what}"
        );
    }
}

fn expect_closed(inst: &Instance, what: &str, status: Status) {
    for planner in ["dfs-dp", "mrs"] {
        let plan = solve(inst, planner);
        assert_eq!(plan.status, status, "{what}, {planner}: {:?}", plan.stats);
    }
}

#[test]
fn a_gap_between_two_discs_a_hair_wider_is_used_and_a_hair_narrower_is_proved_closed() {
    for a in angles() {
        expect_open(&between_discs(EPS, a), &format!("wider, angle {a}"));
        expect_closed(
            &between_discs(-EPS, a),
            &format!("narrower, angle {a}"),
            Status::NotMonotone,
        );
    }
}

#[test]
fn a_gap_between_a_disc_and_a_wall_likewise() {
    for a in angles() {
        expect_open(&beside_a_disc(EPS, a), &format!("wider, angle {a}"));
        expect_closed(
            &beside_a_disc(-EPS, a),
            &format!("narrower, angle {a}"),
            Status::NotMonotone,
        );
    }
}

#[test]
fn a_channel_between_two_walls_likewise_and_a_closed_one_is_infeasible() {
    for a in angles() {
        expect_open(&through_a_channel(EPS, a), &format!("wider, angle {a}"));
        // Nothing but walls: no plan at all, for every planner.
        let closed = through_a_channel(-EPS, a);
        for p in planners::registry() {
            let ctx = Context::new(&closed, 0);
            let plan = planners::solve(p.as_ref(), &ctx, &Limits::with_time(Some(30.0)));
            assert_eq!(plan.status, Status::Infeasible, "angle {a}, {}", p.name());
            assert!(plan.stats.reason.as_deref().unwrap().contains("object 0"));
        }
    }
}

#[test]
fn a_goal_walled_off_by_obstacles_is_infeasible() {
    // A wall from the bottom to the top of the room cuts it in two; object 1's
    // goal is on the other side, object 0 stays on its side.
    let text = r#"{"radius": 1, "workspace": {"width": 12, "height": 6},
        "obstacles": [[[5.5, 0], [6.5, 0], [6.5, 6], [5.5, 6]]],
        "starts": [[2, 2], [2, 4.5]], "goals": [[3, 4], [10, 3]]}"#;
    let inst = Instance::from_json(text).unwrap();
    for p in planners::registry() {
        let ctx = Context::new(&inst, 0);
        let plan = planners::solve(p.as_ref(), &ctx, &Limits::with_time(Some(30.0)));
        assert_eq!(plan.status, Status::Infeasible, "{}", p.name());
        assert!(plan.stats.reason.as_deref().unwrap().contains("object 1"));
    }
    // A door in the wall: feasible again.
    let door = text.replace("[6.5, 6], [5.5, 6]", "[6.5, 2.5], [5.5, 2.5]");
    let inst = Instance::from_json(&door).unwrap();
    let ctx = Context::new(&inst, 0);
    assert_eq!(ctx.infeasibility(), None);
}

fn random_instances() -> Vec<Instance> {
    (0..6)
        .map(|k| {
            generate(&GenerateSpec {
                objects: 6 + k,
                density: 0.15 + 0.03 * k as f64,
                seed: 900 + k as u64,
                workspace_width: None,
                sizes: Vec::new(),
                shapes: Vec::new(),
            })
            .unwrap()
        })
        .collect()
}

/// Whether some order of single moves takes every object home in the
/// tests' own geometry, on a grid of step `h` whose points keep `h` of
/// clearance (so that the segments between neighbouring points are truly
/// clear): a subset of the true plans, searched over the sets of objects at
/// their goals. `true` means a monotone plan exists.
fn monotone_on_a_grid(inst: &Instance, h: f64) -> bool {
    let n = inst.n();
    let mut reached = vec![false; 1 << n];
    reached[0] = true;
    for set in 0..(1usize << n) {
        if !reached[set] {
            continue;
        }
        for i in (0..n).filter(|&i| set & (1 << i) == 0) {
            let others: Vec<Point> = (0..n)
                .filter(|&j| j != i)
                .map(|j| {
                    if set & (1 << j) != 0 {
                        inst.goals[j]
                    } else {
                        inst.starts[j]
                    }
                })
                .collect();
            if common::flood_connected(inst, inst.starts[i], inst.goals[i], &others, h, h) {
                reached[set | 1 << i] = true;
            }
        }
    }
    reached[(1 << n) - 1]
}

#[test]
fn proofs_on_random_instances_agree_with_the_outer_check() {
    // The complete planners agree; every proof names the sides it used, and
    // no order of single moves found on a grid of the tests' own geometry
    // (a subset of the true ways) contradicts it.
    let (mut proved, mut seen_monotone) = (0, 0);
    for inst in random_instances() {
        let d = solve(&inst, "dfs-dp");
        let m = solve(&inst, "mrs");
        assert!(
            matches!(d.status, Status::Solved | Status::NotMonotone),
            "{}",
            d.status
        );
        assert_eq!(d.status, m.status);
        if d.status == Status::NotMonotone {
            proved += 1;
            assert!(d.stats.extra.contains_key("proof_segments"));
            assert!(
                !monotone_on_a_grid(&inst, 0.05 * inst.radius),
                "a monotone order exists: {}",
                inst.to_json()
            );
        } else if monotone_on_a_grid(&inst, 0.05 * inst.radius) {
            seen_monotone += 1;
        }
    }
    // The grid check finds the monotone orders where they exist: it is not
    // blind.
    assert!(
        proved >= 3 && seen_monotone >= 1,
        "{proved} proofs, {seen_monotone} seen"
    );
}
