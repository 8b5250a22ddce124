//! Objects of other shapes than discs: rectangles, ellipses and polygons that
//! slide and turn in place. Every plan is replayed through the crate's checker
//! and through this file's own judge, which knows nothing of the crate's
//! geometry: each outline as a polygon inside it (an ellipse by points on it,
//! so that an overlap of the judge's polygons is an overlap of the true
//! shapes), placed at poses a fine step apart along each slide and each turn,
//! tested against the others at rest, the walls and the obstacles.

mod common;

use rearrange::geometry::Point;
use rearrange::geometry::shape::{Pose, Shape};
use rearrange::instance::{Instance, Workspace};
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};
use std::f64::consts::TAU;
use std::path::PathBuf;

/// The outline of `shape` in its own frame as a polygon inside it.
fn outline(shape: &Shape) -> Vec<Point> {
    let round = |a: f64, b: f64| -> Vec<Point> {
        (0..48)
            .map(|k| {
                let t = TAU * k as f64 / 48.0;
                Point::new(a * t.cos(), b * t.sin())
            })
            .collect()
    };
    match shape {
        Shape::Disc(r) => round(*r, *r),
        Shape::Ellipse([a, b]) => round(*a, *b),
        Shape::Rectangle([w, h]) => {
            let (x, y) = (w / 2.0, h / 2.0);
            vec![
                Point::new(-x, -y),
                Point::new(x, -y),
                Point::new(x, y),
                Point::new(-x, y),
            ]
        }
        Shape::Polygon(ring) => ring.clone(),
    }
}

fn placed(ring: &[Point], at: Point, theta: f64) -> Vec<Point> {
    let (s, c) = theta.sin_cos();
    ring.iter()
        .map(|p| Point::new(at.x + c * p.x - s * p.y, at.y + s * p.x + c * p.y))
        .collect()
}

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Whether the interiors of two simple polygons overlap by more than `eps`:
/// two edges cross with every end more than `eps` off the other's line, or a
/// vertex lies inside the other more than `eps` from its boundary.
fn overlap(a: &[Point], b: &[Point], eps: f64) -> bool {
    let edges = |r: &[Point]| -> Vec<(Point, Point)> {
        (0..r.len()).map(|k| (r[k], r[(k + 1) % r.len()])).collect()
    };
    let side =
        |p: Point, (u, v): (Point, Point)| cross(u, v, p) / common::distance(u, v).max(1e-300);
    for e in edges(a) {
        for f in edges(b) {
            let (s1, s2) = (side(f.0, e), side(f.1, e));
            let (s3, s4) = (side(e.0, f), side(e.1, f));
            if s1 * s2 < 0.0
                && s3 * s4 < 0.0
                && s1.abs().min(s2.abs()) > eps
                && s3.abs().min(s4.abs()) > eps
            {
                return true;
            }
        }
    }
    let deep = |p: Point, r: &[Point]| {
        common::point_in_ring(p, r) && common::point_ring_distance(p, r) > eps
    };
    a.iter().any(|&p| deep(p, b)) || b.iter().any(|&p| deep(p, a))
}

/// Whether `ring` stays in the workspace and out of the obstacles (`eps`
/// of slack).
fn inside(inst: &Instance, ring: &[Point], eps: f64) -> bool {
    let within = match &inst.workspace {
        Workspace::Rect { width, height } => ring
            .iter()
            .all(|p| p.x >= -eps && p.y >= -eps && p.x <= width + eps && p.y <= height + eps),
        Workspace::Polygon(w) => ring
            .iter()
            .all(|&p| common::point_in_ring(p, w) || common::point_ring_distance(p, w) <= eps),
    };
    within && inst.obstacles.iter().all(|o| !overlap(ring, o, eps))
}

/// Replays a solved plan with this file's geometry: each action starts where
/// its object stands, changes either the position or the angle between two
/// consecutive poses, and at poses a fine step apart keeps the object in the
/// workspace and clear of every other object; every object ends at its goal
/// (its angle up to the outline's symmetry).
fn judge(inst: &Instance, plan: &Plan) -> Result<(), String> {
    assert_eq!(plan.status, Status::Solved);
    let n = inst.n();
    let rings: Vec<Vec<Point>> = (0..n).map(|i| outline(&inst.shape_of(i))).collect();
    let scale = (0..n).map(|i| inst.shape_of(i).reach()).fold(0.0, f64::max);
    let eps = 1e-7 * scale;
    let mut at: Vec<Pose> = (0..n).map(|i| inst.start_pose(i)).collect();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        let first = act.pose(0);
        if common::distance(first.at, at[o].at) > 1e-9 * scale
            || !same_angle(&inst.shape_of(o), first.theta, at[o].theta)
        {
            return Err(format!(
                "action {k}: object {o} does not start where it stands"
            ));
        }
        let reach = inst.shape_of(o).reach();
        // The others at rest, each with its centre and reach (a pose farther
        // than the two reaches cannot meet it).
        let others: Vec<(Point, f64, Vec<Point>)> = (0..n)
            .filter(|&j| j != o)
            .map(|j| {
                let r = inst.shape_of(j).reach();
                (
                    at[j].at,
                    reach + r,
                    placed(&rings[j], at[j].at, at[j].theta),
                )
            })
            .collect();
        for s in 0..act.path.len().saturating_sub(1) {
            let (p, q) = (act.pose(s), act.pose(s + 1));
            let (slide, turn) = (common::distance(p.at, q.at), (q.theta - p.theta).abs());
            if slide > 1e-12 * scale && turn > 1e-12 {
                return Err(format!("action {k}: object {o} slides and turns at once"));
            }
            let steps =
                ((slide / (0.01 * reach)).max(turn / 0.005).ceil() as usize).clamp(1, 20_000);
            for t in 0..=steps {
                let f = t as f64 / steps as f64;
                let c = Point::new(
                    p.at.x + f * (q.at.x - p.at.x),
                    p.at.y + f * (q.at.y - p.at.y),
                );
                let ring = placed(&rings[o], c, p.theta + f * (q.theta - p.theta));
                if !inside(inst, &ring, eps) {
                    return Err(format!(
                        "action {k}: object {o} leaves the workspace at {c:?}"
                    ));
                }
                if others
                    .iter()
                    .any(|(x, d, r)| common::distance(c, *x) < *d && overlap(&ring, r, eps))
                {
                    return Err(format!("action {k}: object {o} meets another at {c:?}"));
                }
            }
        }
        at[o] = act.pose(act.path.len() - 1);
    }
    for (i, now) in at.iter().enumerate() {
        let g = inst.goal_pose(i);
        if common::distance(now.at, g.at) > 1e-9 * scale
            || !same_angle(&inst.shape_of(i), now.theta, g.theta)
        {
            return Err(format!("object {i} does not end at its goal"));
        }
    }
    Ok(())
}

fn same_angle(shape: &Shape, a: f64, b: f64) -> bool {
    let Some(period) = shape.symmetry() else {
        return true;
    };
    let d = (a - b).rem_euclid(period);
    d.min(period - d) < 1e-9
}

fn budget(nodes: u64) -> Limits {
    Limits {
        max_nodes: Some(nodes),
        ..Limits::with_time(Some(120.0))
    }
}

/// Solves with `planner`, requires a verdict of `solved`, and replays the
/// plan through the checker and the judge.
fn solved(inst: &Instance, planner: &str, limits: &Limits) -> Plan {
    let p = planners::by_name(planner).unwrap();
    let ctx = Context::new(inst, 1);
    let plan = planners::solve(p.as_ref(), &ctx, limits);
    assert_eq!(plan.status, Status::Solved, "{planner}: {plan:?}");
    rearrange::plan::check(inst, &plan)
        .unwrap_or_else(|e| panic!("{planner}: the checker rejects the plan: {e}"));
    judge(inst, &plan).unwrap_or_else(|e| panic!("{planner}: the judge rejects the plan: {e}"));
    plan
}

fn corridor_turn() -> Instance {
    // An arrow-like polygon (no symmetry) in a corridor 1.4 high must face the
    // other way: it turns only in the open room past x = 6.
    Instance::from_json(
        r#"{"workspace": {"width": 12, "height": 6},
        "obstacles": [[[0, 0], [6, 0], [6, 2.3], [0, 2.3]], [[0, 3.7], [6, 3.7], [6, 6], [0, 6]]],
        "shapes": [{"polygon": [[-1.5, -0.5], [1.5, -0.5], [1.5, 0.5], [-0.5, 0.5]]}, {"disc": 0.6}],
        "starts": [[2, 3, 0], [9, 1]],
        "goals": [[2, 3, 3.141592653589793], [9, 5]]}"#,
    )
    .unwrap()
}

#[test]
fn two_boxes_swap_and_an_ellipse_turns_in_place() {
    let inst = common::fixture("shapes_swap.json");
    assert!(inst.is_shaped());
    // One box parks while the other passes, then the ellipse turns in the
    // middle: four actions, which no plan beats (three objects away, and the
    // boxes' swap needs one of them parked).
    for planner in ["lazy", "informed", "optimal"] {
        let plan = solved(&inst, planner, &budget(200_000));
        assert_eq!(plan.actions.len(), 4, "{planner}");
    }
    // The swap is not monotone: the complete monotone planner says so.
    let p = planners::by_name("dfs-dp").unwrap();
    let plan = planners::solve(p.as_ref(), &Context::new(&inst, 1), &budget(200_000));
    assert_ne!(plan.status, Status::Solved);
    assert!(plan.actions.is_empty());
}

#[test]
fn an_object_turns_where_there_is_room() {
    let inst = corridor_turn();
    for planner in ["lazy", "informed", "optimal", "dfs-dp", "mrs"] {
        let plan = solved(&inst, planner, &budget(200_000));
        assert_eq!(plan.actions.len(), 2, "{planner}");
        let turn = plan.actions.iter().find(|a| a.object == 0).unwrap();
        // Every change of angle happens in the room, none in the corridor.
        for s in 0..turn.path.len() - 1 {
            let (p, q) = (turn.pose(s), turn.pose(s + 1));
            if (q.theta - p.theta).abs() > 1e-12 {
                assert!(p.at.x > 6.0 + 1.5, "{planner}: turns at {:?}", p.at);
            }
        }
    }
}

#[test]
fn the_checker_and_the_judge_refuse_a_turn_into_a_neighbour() {
    // Two boxes 2 x 1 side by side, 0.05 apart: a quarter turn of the first
    // reaches 1.118 from its centre (half its diagonal), past the gap, and
    // sweeps into the second; a slide away first and then the turn does not.
    let inst = Instance::from_json(
        r#"{"workspace": {"width": 12, "height": 6},
        "shapes": [{"rectangle": [2, 1]}, {"rectangle": [2, 1]}],
        "starts": [[3, 3, 0], [5.05, 3, 0]], "goals": [[3, 3, 1.5707963267948966], [5.05, 3, 0]]}"#,
    )
    .unwrap();
    let plan = |path: &str| {
        Plan::from_json(&format!(
            r#"{{"status": "solved", "planner": "test", "actions": [{{"object": 0, "path": {path}}}]}}"#
        ))
        .unwrap()
    };
    let in_place = plan("[[3, 3, 0], [3, 3, 1.5707963267948966]]");
    assert!(rearrange::plan::check(&inst, &in_place).is_err());
    assert!(judge(&inst, &in_place).is_err());
    let away =
        plan("[[3, 3, 0], [1.5, 3, 0], [1.5, 3, 1.5707963267948966], [3, 3, 1.5707963267948966]]");
    rearrange::plan::check(&inst, &away).unwrap();
    judge(&inst, &away).unwrap();
    // The planners find that plan's shape: one action that turns away from
    // the neighbour.
    let found = solved(&inst, "lazy", &budget(100_000));
    assert_eq!(found.actions.len(), 1);
}

/// The public HeteTORO tables beside the repository, `None` (after saying
/// that the caller skips them) when there is no copy; with
/// `REARRANGE_REQUIRE_HETETORO` set (as CI does) a missing copy fails.
#[test]
fn generated_tables_of_mixed_shapes_are_solved_and_none_beats_optimal() {
    use rearrange::generate::{GenerateSpec, generate};
    // Boxes, an L-shaped bracket (not convex), ellipses and discs at random
    // angles.
    let bracket = Shape::Polygon(vec![
        Point::new(-1.0, -0.5),
        Point::new(1.0, -0.5),
        Point::new(1.0, 0.5),
        Point::new(0.0, 0.5),
        Point::new(0.0, 1.0),
        Point::new(-1.0, 1.0),
    ]);
    let mix = vec![
        (Shape::Rectangle([2.0, 0.8]), 1.0),
        (bracket, 1.0),
        (Shape::Ellipse([1.2, 0.6]), 1.0),
        (Shape::Disc(0.7), 1.0),
    ];
    for seed in 1..7 {
        let inst = generate(&GenerateSpec {
            objects: 5,
            density: 0.2,
            seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: mix.clone(),
        })
        .unwrap();
        assert!(inst.is_shaped());
        let optimal = solved(&inst, "optimal", &budget(300_000));
        for planner in ["lazy", "informed"] {
            let plan = solved(&inst, planner, &budget(300_000));
            assert!(
                plan.actions.len() >= optimal.actions.len(),
                "seed {seed}: {planner} beats the optimum"
            );
        }
    }
}

fn hetetoro() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/datasets/hetetoro-objects");
    if dir.join("random_general").is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("REARRANGE_REQUIRE_HETETORO").is_none(),
        "REARRANGE_REQUIRE_HETETORO is set but there are no HeteTORO tables at {}",
        dir.display()
    );
    eprintln!(
        "SKIPPED: no HeteTORO tables at {} (set REARRANGE_REQUIRE_HETETORO to make this fail)",
        dir.display()
    );
    None
}

#[test]
fn public_tables_of_rectangles_and_ellipses_are_solved() {
    let Some(dir) = hetetoro() else { return };
    for id in 0..3 {
        let file = dir.join(format!(
            "random_general/Density=0.20/numObjs=10/{id}_10_0.20.json"
        ));
        let inst = Instance::load(&file).unwrap();
        assert!(inst.is_shaped());
        let plan = solved(&inst, "lazy", &budget(300_000));
        assert!(plan.actions.len() >= 10, "{}", file.display());
    }
}

#[test]
fn public_disc_tables_load_as_discs_and_are_solved() {
    let Some(dir) = hetetoro() else { return };
    let file = dir.join("identical_discs/Density=0.25/numObjs=20/0_20_0.25.json");
    let inst = Instance::load(&file).unwrap();
    assert!(!inst.is_shaped(), "equal discs are read as discs");
    let plan = solved(&inst, "lazy", &budget(20_000));
    common::assert_valid(&inst, &plan, "lazy");
}

#[test]
fn invalid_public_tables_are_refused_naming_the_pair() {
    let Some(dir) = hetetoro() else { return };
    let file = dir.join("YCB1/Density=0.00/numObjs=11/0_11_0.00.json");
    let err = Instance::load(&file).unwrap_err().to_string();
    assert!(err.contains("objects 1 and 5 overlap"), "{err}");
}
