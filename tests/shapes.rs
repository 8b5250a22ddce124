//! Objects of other shapes than discs: rectangles, ellipses and polygons that
//! slide and turn in place. Every plan is replayed through the crate's checker
//! and through the tests' own judge (`common::bodies`), which knows nothing of
//! the crate's geometry.

mod common;

use rearrange::geometry::Point;
use rearrange::geometry::shape::Shape;
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};
use std::path::PathBuf;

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
    common::bodies::judge(inst, &plan)
        .unwrap_or_else(|e| panic!("{planner}: the judge rejects the plan: {e}"));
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
    assert!(common::bodies::judge(&inst, &in_place).is_err());
    let away =
        plan("[[3, 3, 0], [1.5, 3, 0], [1.5, 3, 1.5707963267948966], [3, 3, 1.5707963267948966]]");
    rearrange::plan::check(&inst, &away).unwrap();
    common::bodies::judge(&inst, &away).unwrap();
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

#[test]
fn the_picture_marks_each_turn_in_place_and_discs_have_none() {
    use rearrange::render::{RenderOptions, render};
    let inst = corridor_turn();
    let plan = solved(&inst, "lazy", &budget(200_000));
    let turns: usize = plan
        .actions
        .iter()
        .map(|a| {
            // Turn steps at one point count once (one mark).
            let mut marks = 0;
            for k in 1..a.path.len() {
                let turning = a.angles.get(k) != a.angles.get(k - 1);
                let again = k >= 2
                    && a.angles.get(k - 1) != a.angles.get(k - 2)
                    && a.path[k - 1] == a.path[k];
                marks += usize::from(turning && !again);
            }
            marks
        })
        .sum();
    assert!(turns >= 1);
    let picture = |inst: &Instance, plan: &Plan| {
        render(
            inst,
            &RenderOptions {
                regions: None,
                plan: Some(plan),
                bad_action: None,
            },
        )
    };
    let svg = picture(&inst, &plan);
    // One mark per turn in the picture, one in the legend.
    assert_eq!(svg.matches("class=\"turn\"").count(), turns + 1, "{svg}");
    assert!(
        svg.contains("object 0 turns +180\u{b0} here")
            || svg.contains("object 0 turns -180\u{b0} here")
    );
    assert!(svg.contains("turn in place"));
    // A plan of discs draws no turn and no such legend row.
    let discs = common::fixture("ring5.json");
    let plan = solved(&discs, "lazy", &budget(200_000));
    let svg = picture(&discs, &plan);
    assert!(!svg.contains("class=\"turn\"") && !svg.contains("turn in place"));
}
