//! Hostile and degenerate input, limits and reproducibility (see README,
//! "Reliability"): no planner panics, every `solved` plan passes the checker,
//! no proof is claimed where the decomposition cannot see, limits hold.

mod common;

use proptest::prelude::*;
use rearrange::generate::{GenerateSpec, generate};
use rearrange::geometry::Point;
use rearrange::instance::{Instance, Workspace};
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits, bounds};
use std::path::Path;
use std::process::Command;

fn inst(text: &str) -> Instance {
    Instance::from_json(text).unwrap_or_else(|e| panic!("{e}"))
}

/// Every planner on `inst` within a node budget (and a deadline far enough away
/// never to decide an answer on these small cases).
fn all_planners(inst: &Instance, nodes: u64) -> Vec<Plan> {
    planners::registry()
        .iter()
        .map(|p| {
            let ctx = Context::new(inst, 3);
            let limits = Limits {
                max_nodes: Some(nodes),
                ..Limits::with_time(Some(120.0))
            };
            let plan = planners::solve(p.as_ref(), &ctx, &limits);
            common::assert_valid(inst, &plan, p.name());
            plan
        })
        .collect()
}

fn status_of<'a>(plans: &'a [Plan], name: &str) -> &'a Plan {
    plans.iter().find(|p| p.planner == name).unwrap()
}

/// Every planner on `inst`: checked plans; `dfs-dp` answers `expected`.
fn degenerate(inst: &Instance, expected: Status, actions: Option<usize>) {
    let plans = all_planners(inst, 20_000);
    let dfs = status_of(&plans, "dfs-dp");
    assert_eq!(dfs.status, expected, "dfs-dp: {:?}", dfs.stats);
    if let Some(a) = actions {
        assert_eq!(dfs.actions.len(), a);
        let opt = status_of(&plans, "optimal");
        assert_eq!(opt.actions.len(), a, "optimal");
    }
}

#[test]
fn tangent_discs_in_a_row_move_away_from_each_other() {
    let i = inst(
        r#"{"radius": 1, "workspace": {"width": 8, "height": 8},
            "starts": [[2, 2], [4, 2], [6, 2]], "goals": [[2, 6], [4, 6], [6, 6]]}"#,
    );
    degenerate(&i, Status::Solved, Some(3));
}

#[test]
fn discs_touching_walls_move() {
    let i = inst(
        r#"{"radius": 1, "workspace": {"width": 8, "height": 8},
            "starts": [[1, 4], [7, 1]], "goals": [[7, 7], [1, 1]]}"#,
    );
    degenerate(&i, Status::Solved, Some(2));
}

#[test]
fn a_start_equal_to_another_goal_and_a_fixed_object() {
    let i = inst(
        r#"{"radius": 1, "workspace": {"width": 12, "height": 6},
            "starts": [[2, 2], [5, 2], [9, 4]], "goals": [[5, 2], [8, 2], [9, 4]]}"#,
    );
    // Object 1 must leave before 0 arrives; object 2 never moves.
    degenerate(&i, Status::Solved, Some(2));
}

#[test]
fn collinear_and_coincident_candidate_buffers() {
    let ring = common::fixture("ring5.json");
    let mut i = ring.clone();
    i.buffers = vec![
        Point::new(17.0, 17.0),
        Point::new(17.0, 17.0),
        Point::new(17.0, 15.0),
        Point::new(17.0, 13.0),
        Point::new(17.0, 11.0),
    ];
    i.validate().unwrap();
    degenerate(&i, Status::NotMonotone, None);
    let plans = all_planners(&i, 20_000);
    assert_eq!(status_of(&plans, "informed").actions.len(), 6);
}

#[test]
fn tiny_and_huge_scales_give_the_same_answers() {
    let ring = common::fixture("ring5.json");
    for k in [1e-3, 1e6] {
        let scale = |p: &Point| Point::new(p.x * k, p.y * k);
        let i = Instance {
            radius: ring.radius * k,
            radii: Vec::new(),
            workspace: Workspace::Rect {
                width: 20.0 * k,
                height: 20.0 * k,
            },
            obstacles: Vec::new(),
            starts: ring.starts.iter().map(scale).collect(),
            goals: ring.goals.iter().map(scale).collect(),
            buffers: Vec::new(),
            shapes: Default::default(),
        };
        i.validate().unwrap();
        let plans = all_planners(&i, 20_000);
        assert_eq!(
            status_of(&plans, "dfs-dp").status,
            Status::NotMonotone,
            "scale {k}"
        );
        assert_eq!(status_of(&plans, "optimal").actions.len(), 6, "scale {k}");
        assert_eq!(status_of(&plans, "informed").actions.len(), 6, "scale {k}");
    }
}

#[test]
fn a_workspace_barely_larger_than_one_disc() {
    // Standing still: solved with no action.
    let still = inst(
        r#"{"radius": 1, "workspace": {"width": 2.000001, "height": 2.000001},
            "starts": [[1.0000005, 1.0000005]], "goals": [[1.0000005, 1.0000005]]}"#,
    );
    degenerate(&still, Status::Solved, Some(0));
    // A move of 8e-7 r exists in exact geometry but is below the decomposition's
    // margin: no planner may claim a proof, none may print an invalid path.
    let nudge = inst(
        r#"{"radius": 1, "workspace": {"width": 2.000001, "height": 2.000001},
            "starts": [[1.0000001, 1.0000005]], "goals": [[1.0000009, 1.0000005]]}"#,
    );
    for plan in all_planners(&nudge, 2_000) {
        assert!(
            matches!(
                plan.status,
                Status::Solved | Status::Exhausted | Status::Timeout
            ),
            "{}: {:?}",
            plan.planner,
            plan.status
        );
    }
}

#[test]
fn an_empty_instance_is_solved_with_no_action() {
    let i =
        inst(r#"{"radius": 1, "workspace": {"width": 5, "height": 5}, "starts": [], "goals": []}"#);
    for plan in all_planners(&i, 20_000) {
        // (The checker, run on every plan, already rules out any action.)
        assert_eq!(plan.status, Status::Solved, "{}", plan.planner);
    }
}

#[test]
fn a_node_budget_stops_every_search_with_exhausted() {
    let i = common::fixture("two_rings.json");
    for p in planners::registry() {
        if p.name() == "fmrs" {
            continue; // a single pass, no search to budget
        }
        let ctx = Context::new(&i, 0);
        let limits = Limits {
            max_nodes: Some(1),
            ..Limits::default()
        };
        let plan = planners::solve(p.as_ref(), &ctx, &limits);
        assert!(
            matches!(plan.status, Status::Exhausted | Status::NotMonotone),
            "{}: {:?}",
            p.name(),
            plan.status
        );
    }
}

#[test]
fn more_positions_than_a_fixed_bit_set_held_are_planned() {
    // Two objects and 520 instance buffers: 524 positions, past the 512 a fixed
    // bit set once held (which made `informed` panic).
    let buffers: Vec<[f64; 2]> = (0..520)
        .map(|k| [3.0 + 3.0 * (k % 26) as f64, 12.0 + 3.0 * (k / 26) as f64])
        .collect();
    let text = serde_json::json!({
        "radius": 1.0,
        "workspace": {"width": 82.0, "height": 75.0},
        "starts": [[2.0, 2.0], [6.0, 2.0]],
        "goals": [[6.0, 2.0], [2.0, 2.0]],
        "buffers": buffers,
    });
    let i = inst(&text.to_string());
    assert_eq!(2 * i.n() + i.buffers.len(), 524);
    let ctx = Context::new(&i, 0);
    let limits = Limits {
        max_nodes: Some(5_000),
        ..Limits::with_time(Some(120.0))
    };
    let p = planners::by_name("informed").unwrap();
    let plan = planners::solve(p.as_ref(), &ctx, &limits);
    common::assert_valid(&i, &plan, "informed");
    // The swap needs one object parked: 3 actions.
    assert_eq!(plan.status, Status::Solved, "{:?}", plan.stats);
    assert_eq!(plan.actions.len(), 3);
}

/// Starts `rearrange solve --stable` on `instance` with `planner` (seed 4,
/// node budget `nodes`, a deadline far enough away never to decide), writing
/// to `out`; the child, to be waited for.
fn start_solve(instance: &Path, planner: &str, nodes: u64, out: &Path) -> std::process::Child {
    let nodes = nodes.to_string();
    Command::new(env!("CARGO_BIN_EXE_rearrange"))
        .arg("solve")
        .arg(instance)
        .args(["--planner", planner, "--seed", "4", "--stable", "--quiet"])
        .args(["--max-nodes", &nodes, "--time-limit", "900", "-o"])
        .arg(out)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

#[test]
fn the_same_seed_gives_byte_identical_plan_files_at_any_load() {
    let dir = std::env::temp_dir().join(format!("rearrange-repro-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let table = |objects: usize, density: f64, seed: u64| {
        let f = dir.join(format!("inst{objects}.json"));
        let inst = generate(&GenerateSpec {
            objects,
            density,
            seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        })
        .unwrap();
        std::fs::write(&f, inst.to_json()).unwrap();
        f
    };
    let (small, dense) = (table(14, 0.25, 8), table(20, 0.3, 3));
    let cases = [
        ("informed", &small, 20_000),
        ("supernode-rrt", &small, 20_000),
        ("rrt-dfs-dp", &small, 20_000),
        ("dfs-dp", &small, 20_000),
        ("optimal", &small, 200_000),
        ("lazy", &small, 200_000),
        ("lazy", &dense, 300_000),
    ];
    for (planner, inst, nodes) in cases {
        let file = |k: usize| dir.join(format!("{planner}-{nodes}-{k}.json"));
        // Once alone, then twice side by side, loading the machine.
        let mut alone = start_solve(inst, planner, nodes, &file(1));
        assert!(
            alone.wait().unwrap().code().is_some_and(|c| c < 2),
            "{planner}"
        );
        let mut beside: Vec<_> = (2..4)
            .map(|k| start_solve(inst, planner, nodes, &file(k)))
            .collect();
        for child in &mut beside {
            assert!(
                child.wait().unwrap().code().is_some_and(|c| c < 2),
                "{planner}"
            );
        }
        let first = std::fs::read(file(1)).unwrap();
        for k in 2..4 {
            assert_eq!(first, std::fs::read(file(k)).unwrap(), "{planner}, run {k}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn benchmark_rows_do_not_depend_on_the_thread_count() {
    use rearrange::bench::{Budget, Class, Task, run};
    use std::sync::Arc;
    let tasks: Vec<Task> = (0..4u64)
        .flat_map(|seed| {
            let inst = Arc::new(
                generate(&GenerateSpec {
                    objects: 8,
                    density: 0.22,
                    seed,
                    workspace_width: None,
                    sizes: Vec::new(),
                    shapes: Vec::new(),
                })
                .unwrap(),
            );
            ["informed", "dfs-dp", "lazy"].map(|p| Task {
                experiment: "test".into(),
                instance_id: format!("s{seed}"),
                instance: inst.clone(),
                class: Class::None,
                seed,
                planner: p.into(),
                density: None,
            })
        })
        .collect();
    // A node budget decides, not the clock: rows may not depend on speed either.
    let budget = Budget {
        seconds: 600.0,
        nodes: Some(20_000),
    };
    let key = |threads| {
        run(&tasks, budget, threads, false)
            .unwrap()
            .into_iter()
            .map(|r| (r.instance, r.planner, r.status, r.actions, r.buffers))
            .collect::<Vec<_>>()
    };
    assert_eq!(key(1), key(2));
}

fn small_instance() -> impl Strategy<Value = Instance> {
    (1usize..6, any::<u64>(), 0.1f64..0.3).prop_map(|(n, seed, density)| {
        generate(&GenerateSpec {
            objects: n,
            density,
            seed,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        })
        .unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn random_small_instances_never_break_a_planner(i in small_instance()) {
        let plans = all_planners(&i, 5_000);
        let dfs = status_of(&plans, "dfs-dp").status;
        let mrs = status_of(&plans, "mrs").status;
        prop_assert_eq!(dfs, mrs);
        let ip = status_of(&plans, "ip").status;
        if matches!(ip, Status::Solved | Status::NotMonotone) {
            prop_assert_eq!(dfs, ip);
        }
        if status_of(&plans, "fmrs").status == Status::Solved {
            prop_assert_eq!(dfs, Status::Solved);
        }
        let opt = status_of(&plans, "optimal");
        for p in &plans {
            if p.status == Status::Solved && opt.status == Status::Solved {
                prop_assert!(p.actions.len() >= opt.actions.len(), "{} beat the optimum", p.planner);
            }
        }
    }

    #[test]
    fn the_in_plane_bound_never_exceeds_the_optimum(
        (n, seed, density) in (2usize..6, any::<u64>(), 0.3f64..0.45)
    ) {
        // Dense little tables, where discs cut each other's ways.
        let Ok(i) = generate(&GenerateSpec { objects: n, density, seed, workspace_width: None, sizes: Vec::new(), shapes: Vec::new() }) else {
            return Ok(());
        };
        let ctx = Context::new(&i, 0);
        let limits = Limits { max_nodes: Some(200_000), ..Limits::with_time(Some(300.0)) };
        let opt = planners::solve(planners::by_name("optimal").unwrap().as_ref(), &ctx, &limits);
        let overhand = bounds::lower_bound(&i).actions;
        let plane = bounds::plane_bound(&ctx, &Limits::default()).unwrap().actions;
        prop_assert!(plane >= overhand);
        if opt.status == Status::Solved {
            prop_assert!(opt.actions.len() >= plane, "bound {} above the optimum {}", plane, opt.actions.len());
        }
    }
}
