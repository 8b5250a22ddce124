//! Discs of different sizes: a small disc passes where a large one cannot,
//! pockets that hold only the small one, and every planner on random tables
//! of two sizes, each plan replayed through the checker and through this
//! file's own replay of the collision rule (`r_i + r_j` between discs, `r_i`
//! from the walls).

mod common;

use rearrange::generate::{GenerateSpec, generate};
use rearrange::geometry::Point;
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits, bounds};

/// Replays `plan` by the rule of the instance format with the tests' own
/// geometry (`common::move_is_clear`), independently of the crate's checker:
/// every move of object `o` keeps `r_o` from the walls and obstacles and
/// `r_o + r_j` from every other disc `j` where it stands, and every object
/// ends at its goal.
fn replays(inst: &Instance, plan: &Plan) -> Result<(), String> {
    let mut at = inst.starts.clone();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        let others: Vec<(usize, Point)> = (0..at.len())
            .filter(|&j| j != o)
            .map(|j| (j, at[j]))
            .collect();
        if !common::move_is_clear(inst, o, &act.path, &others) {
            return Err(format!("action {k}: object {o} comes too close"));
        }
        at[o] = *act.path.last().unwrap();
    }
    match (0..at.len()).find(|&i| common::distance(at[i], inst.goals[i]) > 1e-9 * inst.radius) {
        Some(i) => Err(format!("object {i} does not end at its goal")),
        None => Ok(()),
    }
}

fn run(inst: &Instance, planner: &str, limits: &Limits) -> Plan {
    let p = planners::by_name(planner).unwrap();
    let ctx = Context::new(inst, 1);
    let plan = planners::solve(p.as_ref(), &ctx, limits);
    common::assert_valid(inst, &plan, planner);
    if plan.status == Status::Solved {
        replays(inst, &plan).unwrap_or_else(|e| panic!("{planner}: {e}"));
    }
    plan
}

fn budget() -> Limits {
    Limits {
        max_nodes: Some(200_000),
        ..Limits::with_time(Some(120.0))
    }
}

/// A wall across a 12 x 9 room with a gap 1.2 wide in the middle (a disc of
/// radius 0.5 fits, one of radius 1 does not) and, unless `closed`, one 2.4
/// wide at the top. A small disc and a large one cross from left to right.
fn gate(closed: bool) -> Instance {
    let top = if closed { 9.0 } else { 6.6 };
    Instance::from_json(&format!(
        r#"{{"workspace": {{"width": 12, "height": 9}},
        "obstacles": [[[5.5, 0], [6.5, 0], [6.5, 2.4], [5.5, 2.4]],
                      [[5.5, 3.6], [6.5, 3.6], [6.5, {top}], [5.5, {top}]]],
        "radii": [0.5, 1.0],
        "starts": [[2, 3], [2, 1.2]], "goals": [[10, 3], [10, 1.2]]}}"#
    ))
    .unwrap()
}

/// Where `path` crosses the line `x = 6` (the wall's middle), if it does.
fn crossing(path: &[Point]) -> Option<f64> {
    path.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        ((a.x - 6.0) * (b.x - 6.0) <= 0.0 && a.x != b.x)
            .then(|| a.y + (b.y - a.y) * (6.0 - a.x) / (b.x - a.x))
    })
}

#[test]
fn a_small_disc_passes_a_gap_a_large_one_goes_round() {
    let inst = gate(false);
    for planner in ["dfs-dp", "lazy", "optimal"] {
        let plan = run(&inst, planner, &budget());
        assert_eq!(
            (plan.status, plan.actions.len()),
            (Status::Solved, 2),
            "{planner}"
        );
        for act in &plan.actions {
            let y = crossing(&act.path).expect("the path crosses the wall");
            if act.object == 0 {
                assert!((2.4..3.6).contains(&y), "{planner}: small disc at y = {y}");
            } else {
                assert!(y > 6.6, "{planner}: large disc at y = {y}");
            }
        }
    }
}

#[test]
fn a_large_disc_with_only_a_small_gap_is_proved_stuck() {
    let inst = gate(true);
    for planner in ["dfs-dp", "lazy", "optimal"] {
        let plan = run(&inst, planner, &budget());
        assert_eq!(plan.status, Status::Infeasible, "{planner}");
        let reason = plan.stats.reason.clone().unwrap_or_default();
        assert!(reason.contains("object 1"), "{planner}: {reason}");
    }
    // The same room with two small discs is solved straight through.
    let small = Instance {
        radii: vec![0.5, 0.5],
        radius: 0.5,
        ..gate(true)
    };
    small.validate().unwrap();
    let small = Instance::from_json(&small.to_json()).unwrap();
    assert_eq!(run(&small, "dfs-dp", &budget()).status, Status::Solved);
}

/// A corridor 2.2 high with a pocket 1.2 wide above its middle: a disc of
/// radius 0.5 fits in the pocket, one of radius 1 does not. The large disc
/// and the small one swap ends.
fn pocket_swap() -> Instance {
    Instance::from_json(
        r#"{"workspace": {"polygon": [[0, 0], [12, 0], [12, 2.2], [6.6, 2.2], [6.6, 3.4],
                                     [5.4, 3.4], [5.4, 2.2], [0, 2.2]]},
            "radii": [1.0, 0.5],
            "starts": [[2, 1.1], [10, 1.1]], "goals": [[10, 1.1], [2, 1.1]]}"#,
    )
    .unwrap()
}

#[test]
fn a_large_and_a_small_disc_swap_through_a_pocket_only_the_small_one_fits() {
    let inst = pocket_swap();
    for planner in ["lazy", "optimal"] {
        let plan = run(&inst, planner, &budget());
        assert_eq!(
            (plan.status, plan.actions.len()),
            (Status::Solved, 3),
            "{planner}: {:?}",
            plan.stats
        );
        // The small disc parks in the pocket; the large one never enters it.
        let parked = &plan.actions[0];
        assert_eq!(parked.object, 1, "{planner}");
        assert!(parked.path.last().unwrap().y > 2.2, "{planner}");
        for act in plan.actions.iter().filter(|a| a.object == 0) {
            assert!(act.path.iter().all(|p| p.y <= 1.2 + 1e-9), "{planner}");
        }
    }
    assert_eq!(run(&inst, "dfs-dp", &budget()).status, Status::NotMonotone);
}

/// Tables of two sizes from the generator, small enough for `optimal`.
fn tables() -> Vec<(String, Instance)> {
    let mut out = Vec::new();
    for seed in 0..8u64 {
        let big = if seed % 2 == 0 { 1.5 } else { 2.0 };
        let spec = GenerateSpec {
            objects: 4 + (seed as usize % 4),
            density: 0.2 + 0.02 * seed as f64,
            seed,
            workspace_width: None,
            sizes: vec![(1.0, 0.5), (big, 0.5)],
            shapes: Vec::new(),
        };
        out.push((
            format!("seed {seed}, sizes 1 : {big}"),
            generate(&spec).unwrap(),
        ));
    }
    out
}

#[test]
fn every_planner_on_tables_of_two_sizes_gives_checked_plans_and_none_beats_optimal() {
    let limits = Limits::with_time(Some(20.0));
    let mut proved = 0;
    for (name, inst) in tables() {
        assert!(!inst.radii.is_empty(), "{name}: two sizes");
        let optimal = run(&inst, "optimal", &budget());
        eprintln!(
            "{name}: optimal {:?} in {}",
            optimal.status,
            optimal.actions.len()
        );
        proved += usize::from(optimal.status == Status::Solved);
        let mut monotone: Vec<(String, Status)> = Vec::new();
        for p in planners::registry() {
            let plan = run(&inst, p.name(), &limits);
            if plan.status == Status::Solved && optimal.status == Status::Solved {
                assert!(
                    plan.actions.len() >= optimal.actions.len(),
                    "{} beats optimal on {name}",
                    p.name()
                );
            }
            if optimal.status == Status::Infeasible {
                assert_ne!(plan.status, Status::Solved, "{} on {name}", p.name());
            }
            if p.specs().monotone && p.specs().complete {
                monotone.push((p.name().to_string(), plan.status));
            }
        }
        // The complete monotone planners agree on whether a monotone plan exists.
        let solved: Vec<bool> = monotone
            .iter()
            .filter(|(_, s)| matches!(s, Status::Solved | Status::NotMonotone))
            .map(|(_, s)| *s == Status::Solved)
            .collect();
        assert!(
            solved.windows(2).all(|w| w[0] == w[1]),
            "{name}: {monotone:?}"
        );
        // The lower bound counts the true overlaps of two sizes.
        let ctx = Context::new(&inst, 1);
        if optimal.status == Status::Solved {
            assert!(
                bounds::plane_bound(&ctx, &Limits::default())
                    .unwrap()
                    .actions
                    <= optimal.actions.len(),
                "{name}"
            );
        }
    }
    // Not a test of nothing: most tables have a proven optimum to compare with.
    assert!(proved >= 6, "optimal solved {proved} of 8");
}

/// A large disc and two small ones filling a box exactly: the large one
/// touches three walls and both small ones, which touch each other and the
/// box's other walls.
fn packed_box(goals: &str) -> Instance {
    let x = 1.0 + std::f64::consts::SQRT_2;
    Instance::from_json(&format!(
        r#"{{"workspace": {{"width": {w}, "height": 2}}, "radii": [1.0, 0.5, 0.5],
            "starts": [[1, 1], [{x}, 0.5], [{x}, 1.5]], "goals": {goals}}}"#,
        w = x + 0.5
    ))
    .unwrap()
}

#[test]
fn discs_of_two_sizes_packed_in_a_box_are_proved_locked() {
    let x = 1.0 + std::f64::consts::SQRT_2;
    let swap = packed_box(&format!("[[1, 1], [{x}, 1.5], [{x}, 0.5]]"));
    for planner in ["dfs-dp", "lazy", "optimal"] {
        let plan = run(&swap, planner, &budget());
        assert_eq!(plan.status, Status::Infeasible, "{planner}");
        assert_eq!(
            plan.stats.culprits.as_deref(),
            Some(&[1, 2][..]),
            "{planner}"
        );
    }
    // Nothing to move: solved with no action.
    let stay = packed_box(&format!("[[1, 1], [{x}, 0.5], [{x}, 1.5]]"));
    let plan = run(&stay, "lazy", &budget());
    assert_eq!((plan.status, plan.actions.len()), (Status::Solved, 0));
}

/// The fields `docs/instance.schema.json` declares are the fields the loader
/// reads: every field of the fixtures (a table of shapes among them, and a
/// two-size instance) is declared, the required ones are present, and a
/// field the schema does not declare is rejected by the loader.
#[test]
fn the_instance_schema_declares_what_the_loader_reads() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("docs/instance.schema.json")).unwrap(),
    )
    .unwrap();
    let declared: Vec<&str> = schema["properties"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let required: Vec<&str> = schema["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let mut files: Vec<String> = std::fs::read_dir(root.join("tests/data"))
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect();
    files.push(pocket_swap().to_json());
    files.push(gate(false).to_json());
    for text in &files {
        let v: serde_json::Value = serde_json::from_str(text).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        assert!(
            keys.iter().all(|k| declared.contains(k)),
            "{keys:?} vs {declared:?}"
        );
        assert!(required.iter().all(|k| keys.contains(k)), "{keys:?}");
        // The schema's `anyOf`: a radius, radii or shapes.
        assert!(
            ["radius", "radii", "shapes"]
                .iter()
                .any(|k| keys.contains(k))
        );
    }
    let any_of: Vec<&str> = schema["anyOf"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["required"][0].as_str().unwrap())
        .collect();
    assert_eq!(any_of, ["radius", "radii", "shapes"]);
    let two_sizes = gate(false).to_json();
    for field in declared
        .iter()
        .filter(|f| two_sizes.contains(&format!("\"{f}\"")))
    {
        // Each declared field is known to the loader: a misspelt one is not.
        let text = two_sizes.replacen(&format!("\"{field}\""), "\"bogus\"", 1);
        let e = Instance::from_json(&text).unwrap_err().to_string();
        assert!(e.contains("bogus") || e.contains(field), "{field}: {e}");
    }
}

/// Two tables random cases found: `lazy` parked the large disc on a spot
/// `optimal` did not consider (8 actions against its 9), and a monotone plan
/// that `optimal`'s finer graph lost (DFS_DP 6, `optimal` 7). `optimal`
/// now takes `lazy`'s spots and DFS_DP's plan.
#[test]
fn optimal_is_never_beaten_on_two_tables_random_cases_found() {
    for (seed, big, share, density, fewest) in [
        (
            9489,
            2.308872279466538,
            0.7897451529897086,
            0.2317581981206181,
            8,
        ),
        (
            3036,
            2.216240132653768,
            0.7946362784058945,
            0.29857281058697277,
            6,
        ),
    ] {
        let inst = generate(&GenerateSpec {
            objects: 6,
            density,
            seed,
            workspace_width: None,
            sizes: vec![(1.0, share), (big, 1.0 - share)],
            shapes: Vec::new(),
        })
        .unwrap();
        let optimal = run(&inst, "optimal", &budget());
        assert_eq!(optimal.status, Status::Solved, "seed {seed}");
        assert_eq!(optimal.actions.len(), fewest, "seed {seed}");
        for planner in ["dfs-dp", "lazy", "informed"] {
            let plan = run(&inst, planner, &budget());
            if plan.status == Status::Solved {
                assert!(plan.actions.len() >= fewest, "seed {seed}: {planner}");
            }
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 24,
        // The same cases on every run, CI's included.
        rng_seed: proptest::test_runner::RngSeed::Fixed(34),
        ..proptest::prelude::ProptestConfig::default()
    })]

    /// Random sizes: plans of the complete and the searching planners pass
    /// the checker and the replay, the complete monotone planner's answer is
    /// consistent with the plans found, and nothing beats `optimal`.
    #[test]
    fn random_sizes_give_checked_plans_that_never_beat_optimal(
        seed in 0u64..10_000,
        big in 1.2f64..2.5,
        share in 0.2f64..0.8,
        n in 3usize..7,
        density in 0.12f64..0.3,
    ) {
        let spec = GenerateSpec {
            objects: n,
            density,
            seed,
            workspace_width: None,
            sizes: vec![(1.0, share), (big, 1.0 - share)],
            shapes: Vec::new(),
        };
        let Ok(inst) = generate(&spec) else { return Ok(()) };
        let optimal = run(&inst, "optimal", &budget());
        let limits = Limits::with_time(Some(20.0));
        for planner in ["dfs-dp", "lazy", "informed", "supernode-rrt"] {
            let plan = run(&inst, planner, &limits);
            if plan.status == Status::Solved && optimal.status == Status::Solved {
                proptest::prop_assert!(plan.actions.len() >= optimal.actions.len(), "{planner}");
            }
            if planner == "dfs-dp" && optimal.status == Status::Solved {
                // A monotone plan exists exactly when the optimum moves each
                // object at most once.
                let moving = (0..n).filter(|&i| inst.starts[i] != inst.goals[i]).count();
                proptest::prop_assert_eq!(
                    plan.status == Status::Solved,
                    optimal.actions.len() == moving,
                    "dfs-dp {:?}, optimum {} for {} moving", plan.status, optimal.actions.len(), moving
                );
            }
        }
    }
}
