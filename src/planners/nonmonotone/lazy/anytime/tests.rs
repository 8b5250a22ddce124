//! The anytime loop: why it stops, and what it keeps.

use super::*;
use crate::generate::{GenerateSpec, generate};
use crate::instance::Instance;

fn fixture(name: &str) -> Instance {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    Instance::load(&path).unwrap()
}

/// The loop on `inst` with `cfg` and `limits`: why it stopped, the runs it
/// made, and the plan's actions (if any).
fn search(inst: &Instance, cfg: &Lazy, limits: &Limits) -> (Stop, u32, Option<usize>) {
    let ctx = Context::new(inst, 0);
    let mut s = Anytime::new(cfg, &ctx, limits).expect("no deadline");
    s.search();
    (s.stop.expect("stopped"), s.runs, s.best_len())
}

fn budget(nodes: u64) -> Limits {
    Limits {
        max_nodes: Some(nodes),
        ..Limits::default()
    }
}

/// A table whose 30 objects lazy does not bring home within the lower bound.
fn crowded() -> Instance {
    generate(&GenerateSpec {
        objects: 30,
        density: 0.3,
        seed: 2,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap()
}

/// Without an exhaustive search, the patience or the runs end the loop.
fn runs_only() -> Lazy {
    Lazy {
        exhaustive_nodes: 0,
        lattice_nodes: 0,
        ..Lazy::default()
    }
}

#[test]
fn straight_moves_that_meet_the_bound_end_the_loop_before_any_run() {
    let inst = Instance::from_json(
        r#"{"radius": 1, "workspace": {"width": 12, "height": 8},
            "starts": [[2, 2], [2, 6]], "goals": [[10, 2], [10, 6]]}"#,
    )
    .unwrap();
    let (stop, runs, actions) = search(&inst, &Lazy::default(), &Limits::default());
    assert_eq!((stop, runs, actions), (Stop::LowerBound, 0, Some(2)));
}

#[test]
fn a_plan_at_the_in_plane_bound_ends_the_loop() {
    // Five discs in a ring, each on the next one's goal: six actions.
    let (stop, runs, actions) = search(&fixture("ring5.json"), &Lazy::default(), &budget(200_000));
    assert_eq!(stop, Stop::LowerBound);
    assert_eq!(actions, Some(6));
    assert!(runs >= 1);
}

#[test]
fn the_patience_ends_the_runs_when_no_better_plan_comes() {
    let cfg = Lazy {
        patience: 1,
        recreate_patience: 5,
        ..runs_only()
    };
    let (stop, runs, actions) = search(&crowded(), &cfg, &budget(2_000_000));
    assert_eq!(stop, Stop::Patience, "{runs} runs");
    assert!(actions.is_some());
    assert!(runs < cfg.runs);
}

#[test]
fn the_runs_cap_ends_the_loop() {
    let cfg = Lazy {
        runs: 1,
        patience: 100,
        recreate_patience: 5,
        ..runs_only()
    };
    let (stop, runs, _) = search(&crowded(), &cfg, &budget(2_000_000));
    assert_eq!((stop, runs), (Stop::Runs, 1));
}

#[test]
fn a_node_budget_ends_the_loop_and_keeps_the_plan_found() {
    let (stop, _, actions) = search(&crowded(), &runs_only(), &budget(300));
    assert_eq!(stop, Stop::NodeBudget);
    // Asked to keep improving, the budget is still what ends it.
    let keep = Limits {
        keep_improving: true,
        ..budget(5_000)
    };
    let (stop, _, more) = search(&crowded(), &runs_only(), &keep);
    assert_eq!(stop, Stop::NodeBudget);
    if let (Some(a), Some(b)) = (actions, more) {
        assert!(b <= a, "more budget, a longer plan: {b} > {a}");
    }
}

#[test]
fn the_same_instance_and_seed_give_the_same_plan() {
    let inst = crowded();
    let plan = |nodes| {
        let ctx = Context::new(&inst, 3);
        let limits = budget(nodes);
        let cfg = Lazy::default();
        let mut s = Anytime::new(&cfg, &ctx, &limits).expect("no deadline");
        s.search();
        s.outcome().actions
    };
    let first = plan(50_000);
    assert!(!first.is_empty());
    assert_eq!(first, plan(50_000));
}

#[test]
fn the_exhaustive_search_proves_the_best_plan_optimal_among_its_candidates() {
    // Ten objects at density 0.35: the plans stay two actions above the
    // in-plane bound, and the exhaustive search finds none shorter among its
    // candidate spots once the first two runs are made.
    let inst = generate(&GenerateSpec {
        objects: 10,
        density: 0.35,
        seed: 0,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap();
    let ctx = Context::new(&inst, 0);
    let (cfg, limits) = (Lazy::default(), budget(400_000));
    let mut s = Anytime::new(&cfg, &ctx, &limits).expect("no deadline");
    s.search();
    assert_eq!(s.stop, Some(Stop::OptimalAmongCandidates));
    assert_eq!(s.runs, FIRST_RUNS);
    assert!(s.optimal);
    let bound = s.plane.expect("computed once a plan was out").actions;
    assert!(s.best_len().unwrap() > bound);
}
