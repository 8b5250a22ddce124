//! A run's moves, undo, options and limits on small scenes; helpers the
//! other tests of `lazy` share.

use super::*;
use crate::instance::Instance;
use crate::regions::RegionSettings;

/// An instance from its JSON, and a world on its region graph.
pub(in crate::planners::nonmonotone::lazy) fn world(json: serde_json::Value) -> (Instance, World) {
    let inst = Instance::from_json(&json.to_string()).unwrap();
    let g = RegionGraph::build(&inst, RegionSettings::default());
    (inst, World::new(&g))
}

/// A generated table of `objects` discs of one size at `density`, its
/// region graph, and its start and goal arrangements.
pub(in crate::planners::nonmonotone::lazy) fn generated(
    objects: usize,
    density: f64,
    seed: u64,
) -> (RegionGraph, Vec<PositionId>, Vec<PositionId>) {
    let inst = crate::generate::generate(&crate::generate::GenerateSpec {
        objects,
        density,
        seed,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap();
    let g = RegionGraph::build(&inst, RegionSettings::default());
    let start = crate::planners::nonmonotone::start_arrangement(g.space());
    (g, start, inst.goal_ids().collect())
}

/// The first run's style: no noise, no lookahead.
pub(in crate::planners::nonmonotone::lazy) fn greedy() -> Style {
    Style {
        noise: 0.0,
        lookahead: 1,
        seed: 0,
    }
}

/// The greedy run of `cfg` in `w` from `start` to `goals`.
pub(in crate::planners::nonmonotone::lazy) fn greedy_run<'w>(
    w: &'w mut World,
    cfg: &'w Lazy,
    start: &[PositionId],
    goals: &[PositionId],
    limits: &'w Limits,
) -> Run<'w> {
    Run::new(w, cfg, start.to_vec(), goals.to_vec(), greedy(), limits)
}

fn no_limits() -> Limits {
    Limits::default()
}

#[test]
fn apply_and_undo_restore_the_arrangement_and_the_moves() {
    let (inst, mut w) = world(serde_json::json!({
        "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
        "starts": [[2.0, 2.0], [6.0, 6.0]], "goals": [[10.0, 10.0], [2.0, 10.0]]}));
    let cfg = Lazy::default();
    let limits = no_limits();
    let goals = inst.goal_ids().collect();
    let mut run = Run::new(&mut w, &cfg, vec![0, 1], goals, greedy(), &limits);
    run.apply(0, 2);
    let mark = run.moves.len();
    run.apply(1, 3);
    run.apply(0, 1);
    run.undo_to(mark);
    assert_eq!(run.at, vec![2, 1]);
    assert_eq!(run.decisions(), vec![(0, 2)]);
    run.undo_to(0);
    assert_eq!((run.at.clone(), run.moves.len()), (vec![0, 1], 0));
    // Every move counted, those taken back included.
    assert_eq!(run.nodes, 3);
}

/// A dense table (5 objects at density 0.35) where the greedy order leads
/// into a step with no option: without steps taken back the run is stuck,
/// with them it takes the previous step's next option and reaches the goals.
#[test]
fn a_run_takes_the_next_option_when_a_step_has_none() {
    let (g, start, goals) = generated(5, 0.35, 3);
    let limits = no_limits();
    let outcome = |backtracks: u32| {
        let cfg = Lazy {
            backtracks,
            ..Lazy::default()
        };
        let mut w = World::new(&g);
        let mut run = greedy_run(&mut w, &cfg, &start, &goals, &limits);
        let result = run.run();
        (result, run.pending().is_empty())
    };
    assert_eq!(outcome(0), (Err(Stuck::NoProgress), false));
    assert_eq!(outcome(Lazy::default().backtracks), (Ok(()), true));
}

#[test]
fn a_run_without_any_way_says_so_in_words() {
    // A corridor one disc wide: the two cannot pass each other at all.
    let (inst, mut w) = world(serde_json::json!({
        "radius": 1.0, "workspace": {"width": 12.0, "height": 2.2},
        "starts": [[1.1, 1.1], [10.9, 1.1]], "goals": [[10.9, 1.1], [1.1, 1.1]]}));
    let cfg = Lazy::default();
    let limits = no_limits();
    let goals = inst.goal_ids().collect();
    let mut run = Run::new(&mut w, &cfg, vec![0, 1], goals, greedy(), &limits);
    let stuck = run.run().unwrap_err();
    assert_eq!(stuck, Stuck::NoProgress);
    assert_eq!(stuck.to_string(), "no object could be brought to its goal");
}

#[test]
fn a_run_stops_at_its_node_budget() {
    let (inst, mut w) = world(serde_json::json!({
        "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
        "starts": [[2.0, 2.0], [5.0, 2.0], [8.0, 2.0]],
        "goals": [[5.0, 2.0], [8.0, 2.0], [2.0, 2.0]]}));
    let cfg = Lazy::default();
    let limits = Limits {
        max_nodes: Some(0),
        ..Limits::default()
    };
    let goals = inst.goal_ids().collect();
    let mut run = Run::new(&mut w, &cfg, vec![0, 1, 2], goals, greedy(), &limits);
    // The first finishing attempt already counts its states.
    assert_eq!(run.run(), Err(Stuck::Budget));
}

#[test]
fn a_stuck_run_names_the_objects_left_and_a_later_run_tries_them_first() {
    // The corridor where neither can pass the other: both are left.
    let (inst, mut w) = world(serde_json::json!({
        "radius": 1.0, "workspace": {"width": 12.0, "height": 2.2},
        "starts": [[1.1, 1.1], [10.9, 1.1]], "goals": [[10.9, 1.1], [1.1, 1.1]]}));
    let (cfg, limits) = (Lazy::default(), no_limits());
    let goals: Vec<_> = inst.goal_ids().collect();
    let mut run = Run::new(&mut w, &cfg, vec![0, 1], goals, greedy(), &limits);
    assert!(run.run().is_err());
    assert_eq!(run.stuck_with, Some(vec![0, 1]));
    // In an open room both ways are free: the cheaper (here the lower id)
    // comes first, unless the other is urgent.
    let (inst, mut w) = world(serde_json::json!({
        "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
        "starts": [[2.0, 2.0], [6.0, 6.0]], "goals": [[10.0, 10.0], [2.0, 10.0]]}));
    let goals: Vec<_> = inst.goal_ids().collect();
    let mut run = Run::new(&mut w, &cfg, vec![0, 1], goals, greedy(), &limits);
    assert_eq!(run.options().unwrap(), vec![0, 1]);
    run.urgent.insert(1);
    assert_eq!(run.options().unwrap(), vec![1, 0]);
    assert_eq!(run.stuck_with, None);
}

#[test]
fn a_graph_grown_past_its_cap_is_grown_again_with_the_spots_in_use() {
    let (g, start, goals) = generated(8, 0.2, 1);
    let base_len = g.len();
    let mut w = World::new(&g);
    w.max_regions = (base_len as f64 / REGROWN_SHARE).ceil() as usize;
    // Spots no object uses, until the graph is past its cap.
    let first = g.space().num_positions();
    let mut rng = <ChaCha8Rng as SeedableRng>::seed_from_u64(4);
    let centres = &g.space().centres;
    let (xs, ys) = (centres.iter().map(|c| c.x), centres.iter().map(|c| c.y));
    let (x0, x1) = (
        xs.clone().fold(f64::MAX, f64::min),
        xs.fold(f64::MIN, f64::max),
    );
    let (y0, y1) = (
        ys.clone().fold(f64::MAX, f64::min),
        ys.fold(f64::MIN, f64::max),
    );
    while w.graph.len() <= w.max_regions {
        let p = crate::geometry::Point::new(rng.random_range(x0..x1), rng.random_range(y0..y1));
        if w.graph.space().in_free_space(p) {
            w.graph.add_position(p);
        }
    }
    let positions = w.graph.space().num_positions();
    let (cfg, limits) = (Lazy::default(), no_limits());
    let mut run = greedy_run(&mut w, &cfg, &start, &goals, &limits);
    assert_eq!(run.check_limits(), Ok(()));
    assert_eq!(
        run.w.graph.len(),
        base_len,
        "only the instance's positions cut it"
    );
    assert_eq!(run.w.graph.space().num_positions(), positions);
    assert!((first..positions).all(|p| run.w.graph.position_region[p].is_none()));
    // The run goes on to the goals on the graph grown again.
    assert_eq!(run.run(), Ok(()));
}
