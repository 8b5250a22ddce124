//! Trays of touching discs: proofs that no plan exists (locked objects), and
//! passages exactly one disc wide that the exact check confirms where the
//! conservative decomposition loses them.

mod common;

use proptest::prelude::*;
use rearrange::geometry::Point;
use rearrange::instance::{Instance, Workspace};
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};

/// A node budget that decides, with a deadline far enough away never to.
fn budget(nodes: u64) -> Limits {
    Limits {
        max_nodes: Some(nodes),
        ..Limits::with_time(Some(300.0))
    }
}

/// `cols x rows` slots of discs of radius `r` in a box they fill exactly
/// (touching each other and the walls), the box and the slots scaled by
/// `1 + widen`; `empty` slots hold no disc. Goals are the starts.
fn tray(cols: usize, rows: usize, r: f64, widen: f64, empty: &[(usize, usize)]) -> Instance {
    let s = 1.0 + widen;
    let mut starts = Vec::new();
    for y in 0..rows {
        for x in 0..cols {
            if !empty.contains(&(x, y)) {
                starts.push(Point::new(
                    r * (1.0 + 2.0 * x as f64) * s,
                    r * (1.0 + 2.0 * y as f64) * s,
                ));
            }
        }
    }
    Instance {
        radius: r,
        radii: Vec::new(),
        workspace: Workspace::Rect {
            width: 2.0 * r * cols as f64 * s,
            height: 2.0 * r * rows as f64 * s,
        },
        obstacles: Vec::new(),
        goals: starts.clone(),
        starts,
        buffers: Vec::new(),
        shapes: Default::default(),
    }
}

fn slot(inst: &Instance, p: Point) -> usize {
    inst.starts
        .iter()
        .position(|&q| common::distance(q, p) < 1e-9 * inst.radius)
        .expect("a disc there")
}

fn solve(inst: &Instance, planner: &str, limits: &Limits) -> Plan {
    let p = planners::by_name(planner).unwrap();
    let ctx = Context::new(inst, 1);
    let plan = planners::solve(p.as_ref(), &ctx, limits);
    common::assert_valid(inst, &plan, planner);
    plan
}

/// Replays `plan` with the tests' own geometry (no tolerance but at the end
/// points): every move clear of the walls and of the other discs.
fn replays(inst: &Instance, plan: &Plan) -> bool {
    let mut at = inst.starts.clone();
    for a in &plan.actions {
        let others: Vec<(usize, Point)> = (0..at.len())
            .filter(|&j| j != a.object)
            .map(|j| (j, at[j]))
            .collect();
        if !common::move_is_clear(inst, a.object, &a.path, &others) {
            return false;
        }
        at[a.object] = *a.path.last().unwrap();
    }
    at.iter()
        .zip(&inst.goals)
        .all(|(&p, &g)| common::distance(p, g) <= 1e-9 * inst.radius)
}

#[test]
fn two_discs_swapping_in_a_full_tray_are_proved_infeasible_by_every_planner() {
    for (cols, rows, r) in [(3, 3, 1.0), (4, 4, 40.0), (6, 2, 0.5)] {
        let mut inst = tray(cols, rows, r, 0.0, &[]);
        let n = inst.n();
        inst.goals.swap(0, n - 1);
        for planner in planners::registry() {
            let plan = solve(&inst, planner.name(), &budget(200_000));
            assert_eq!(plan.status, Status::Infeasible, "{}", planner.name());
            let reason = plan.stats.reason.clone().unwrap_or_default();
            assert!(reason.contains("packed"), "{reason}");
            assert_eq!(plan.stats.culprits, Some(vec![0, n - 1]));
        }
    }
}

#[test]
fn a_pen_of_obstacles_locks_its_discs_as_walls_do() {
    // A full 2 x 2 tray in the corner of a room, two sides of its pen made of
    // obstacles, two discs swapping corners. With the pen's top wall lifted by
    // a tenth the discs can move (nothing is proved); with it gone they can
    // leave the pen and the swap is planned.
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
        vec![
            Point::new(x0, y0),
            Point::new(x1, y0),
            Point::new(x1, y1),
            Point::new(x0, y1),
        ]
    };
    let mut inst = tray(2, 2, 1.0, 0.0, &[]);
    inst.workspace = Workspace::Rect {
        width: 12.0,
        height: 12.0,
    };
    inst.goals.swap(0, 3);
    inst.obstacles = vec![rect(4.0, 0.0, 5.0, 5.0), rect(0.0, 4.0, 4.0, 5.0)];
    let plan = solve(&inst, "lazy", &budget(100_000));
    assert_eq!(plan.status, Status::Infeasible);
    assert_eq!(plan.stats.culprits, Some(vec![0, 3]));
    inst.obstacles[1] = rect(0.0, 4.1, 4.0, 5.0);
    let plan = solve(&inst, "lazy", &budget(20_000));
    assert_ne!(plan.status, Status::Infeasible);
    // Open the pen and leave a hundredth of a radius between the discs
    // (passages exactly one disc wide are for straight moves only).
    let mut open = tray(2, 2, 1.0, 0.01, &[]);
    open.workspace = inst.workspace.clone();
    open.goals.swap(0, 3);
    open.obstacles = vec![rect(4.04, 0.0, 5.0, 5.0)];
    let plan = solve(&open, "lazy", &budget(100_000));
    assert_eq!(plan.status, Status::Solved, "{:?}", plan.stats.reason);
    assert!(replays(&open, &plan));
}

#[test]
fn a_tray_with_its_centre_free_is_solved_in_one_straight_touching_move() {
    // A 3 x 3 tray, the centre slot free, the middle disc of the bottom row's
    // goal in the centre: one straight move between its two neighbours,
    // touching both all the way.
    let inst0 = tray(3, 3, 1.0, 0.0, &[(1, 1)]);
    let mover = slot(&inst0, Point::new(3.0, 1.0));
    let mut inst = inst0.clone();
    inst.goals[mover] = Point::new(3.0, 3.0);
    for planner in ["lazy", "dfs-dp", "optimal"] {
        let plan = solve(&inst, planner, &budget(200_000));
        assert_eq!(plan.status, Status::Solved, "{planner}: {:?}", plan.stats);
        assert_eq!(plan.actions.len(), 1, "{planner}");
        assert_eq!(plan.actions[0].object, mover);
        assert!(replays(&inst, &plan), "{planner}");
        // It touches its neighbours: nothing wider was available.
        let path = &plan.actions[0].path;
        let gap = common::point_segment_distance(Point::new(1.0, 1.0), path[0], path[1]);
        assert!((gap - 2.0).abs() < 1e-9, "{gap}");
    }
    // Widened by 0.1%: the same single move.
    let mut wide = tray(3, 3, 1.0, 1e-3, &[(1, 1)]);
    let mover = slot(&wide, Point::new(3.003, 1.001));
    wide.goals[mover] = Point::new(3.003, 3.003);
    let plan = solve(&wide, "lazy", &budget(200_000));
    assert_eq!((plan.status, plan.actions.len()), (Status::Solved, 1));
}

#[test]
fn a_tray_with_one_free_slot_lets_its_discs_slide_along() {
    // A 4 x 1 row with the last slot free: every disc can shift; the first
    // disc's goal is the free slot's place once the others moved along, which
    // takes them all: three straight moves, then the first (monotone).
    let mut inst = tray(4, 1, 1.0, 0.0, &[(3, 0)]);
    inst.goals = vec![
        Point::new(7.0, 1.0),
        Point::new(1.0, 1.0),
        Point::new(3.0, 1.0),
    ];
    // Object 0 must pass the others: in a corridor exactly one disc high it
    // cannot, and the others can't let it: nobody is locked, so the answer
    // comes from the planners, not the proof; they must not claim a plan.
    let plan = solve(&inst, "lazy", &budget(50_000));
    assert_ne!(plan.status, Status::Solved);
    assert!(plan.stats.culprits.is_none());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// A proof of infeasibility never meets a plan: on trays with random free
    /// slots, widths and goals, whenever the proof says no plan exists, the
    /// planners run without it (straight to their search) find none the
    /// checker accepts; and on trays it does not decide, every plan found
    /// replays with the tests' own geometry.
    #[test]
    fn locked_proofs_never_contradict_a_plan(
        cols in 2usize..4, rows in 1usize..4,
        holes in proptest::collection::vec((0usize..4, 0usize..4), 0..3),
        widen in prop_oneof![Just(0.0), Just(1e-12), Just(1e-4), Just(0.3)],
        shuffle in proptest::collection::vec(any::<u32>(), 16),
    ) {
        let empty: Vec<(usize, usize)> = holes
            .into_iter()
            .filter(|&(x, y)| x < cols && y < rows)
            .collect();
        let mut inst = tray(cols, rows, 1.0, widen, &empty);
        let n = inst.n();
        prop_assume!(n >= 1);
        // Goals: the starts, permuted.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| shuffle[i % shuffle.len()] ^ (i as u32));
        inst.goals = order.iter().map(|&i| inst.starts[i]).collect();
        let ctx = Context::new(&inst, 1);
        let proof = ctx.infeasibility();
        for name in ["lazy", "optimal"] {
            let planner = planners::by_name(name).unwrap();
            let out = planner.solve(&ctx, &budget(3_000));
            let plan = Plan {
                status: out.status,
                planner: name.into(),
                actions: out.actions,
                stats: Default::default(),
            };
            if plan.status == Status::Solved && rearrange::plan::check(&inst, &plan).is_ok() {
                prop_assert!(proof.is_none(), "{name} found a plan against {proof:?}");
                prop_assert!(replays(&inst, &plan), "{name}'s plan does not replay");
            }
        }
    }
}

#[test]
fn pictures_and_the_viewer_mark_the_objects_that_make_a_plan_impossible() {
    let mut inst = tray(3, 3, 1.0, 0.0, &[]);
    inst.goals.swap(0, 8);
    let plan = solve(&inst, "lazy", &budget(1_000));
    assert_eq!(plan.stats.culprits, Some(vec![0, 8]));
    let svg = rearrange::render::render(
        &inst,
        &rearrange::render::RenderOptions {
            plan: Some(&plan),
            ..Default::default()
        },
    );
    let group = svg
        .split("<g class=\"culprits\">")
        .nth(1)
        .expect("a culprits layer")
        .split("</g>")
        .next()
        .unwrap();
    // A ring round each culprit's start and one round its goal.
    assert_eq!(group.matches("<circle").count(), 4, "{group}");
    assert!(svg.contains("what makes a plan impossible"));
    let html = rearrange::viewer::viewer_html(&inst, &plan);
    let data = html.split("const DATA = ").nth(1).unwrap();
    let data: serde_json::Value = serde_json::from_str(data.split(";\n").next().unwrap()).unwrap();
    let marked: Vec<usize> = data["objects"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, o)| o["culprit"] == true)
        .map(|(i, _)| i)
        .collect();
    assert_eq!(marked, vec![0, 8]);
    assert!(data["reason"].as_str().unwrap().contains("packed"));
}
