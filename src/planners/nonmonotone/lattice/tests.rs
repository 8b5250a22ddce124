use super::*;
use crate::generate::{GenerateSpec, generate};

fn table(objects: usize, density: f64, seed: u64) -> Instance {
    generate(&GenerateSpec {
        objects,
        density,
        seed,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap()
}

/// Discs of radius 1 on a `width` x `height` table, from `starts` to `goals`.
fn on_table(width: f64, height: f64, starts: &[[f64; 2]], goals: &[[f64; 2]]) -> Instance {
    Instance::from_json(
        &serde_json::json!({
            "radius": 1.0, "workspace": {"width": width, "height": height},
            "starts": starts, "goals": goals})
        .to_string(),
    )
    .unwrap()
}

/// Discs on the slots `starts` of a 9 x 9 table of radius 1, going to `goals`.
fn on_slots(starts: &[[f64; 2]], goals: &[[f64; 2]]) -> Instance {
    on_table(9.0, 9.0, starts, goals)
}

#[test]
fn lattices_keep_their_slots_apart_and_inside_the_table() {
    let inst = table(12, 0.3, 5);
    let r = inst.radius;
    let ring = inst.workspace.ring();
    let all = lattices(&inst);
    assert!(!all.is_empty());
    let mut last = f64::INFINITY;
    for slots in &all {
        assert!(slots.len() >= inst.n() + HOLES);
        let mut nearest = f64::INFINITY;
        for (a, &p) in slots.iter().enumerate() {
            assert!(slide_is_clear(&inst, &ring, &[], 0, p, p));
            for &q in &slots[a + 1..] {
                nearest = nearest.min(p.dist(q));
            }
        }
        assert!(nearest >= 2.0 * r * (1.0 - 1e-9), "{nearest}");
        // Roomiest first.
        assert!(nearest <= last * (1.0 + 1e-9));
        last = nearest;
    }
}

#[test]
fn merging_joins_an_objects_moves_in_a_row_and_drops_those_that_return() {
    let p = |x: f64| Point::new(x, 0.0);
    let act = Action::sliding;
    let actions = vec![
        act(0, vec![p(0.0), p(1.0)]),
        act(1, vec![p(5.0), p(6.0), p(5.0)]),
        act(0, vec![p(1.0), p(2.0)]),
        act(2, vec![p(9.0), p(8.0)]),
    ];
    // 1 comes back where it was: dropped, and 0's two moves become one.
    let out = merged(actions);
    assert_eq!(out.len(), 2);
    assert_eq!(
        (out[0].object, out[0].path.clone()),
        (0, vec![p(0.0), p(1.0), p(2.0)])
    );
    assert_eq!(out[1].object, 2);
}

#[test]
fn the_puzzle_exchanges_discs_through_the_holes() {
    // A 3 x 3 square grid of slots 3 apart (radius 1: no slot blocks a slide
    // between two others); seven discs, two holes; discs 0 and 1 trade
    // places, so someone must step aside.
    let slot = |k: usize| [1.5 + 3.0 * (k % 3) as f64, 1.5 + 3.0 * (k / 3) as f64];
    let slots: Vec<Point> = (0..9).map(|k| Point::from(slot(k))).collect();
    let inst = on_slots(
        &(0..7).map(slot).collect::<Vec<_>>(),
        &[1, 0, 2, 3, 4, 5, 6].map(slot),
    );
    let limits = Limits::with_time(None);
    let lattice = Lattice::new(&inst, slots, &limits).expect("no deadline");
    let from: Vec<usize> = (0..7).collect();
    let to = vec![1, 0, 2, 3, 4, 5, 6];
    let (moves, spent) = lattice.puzzle(&from, &to, 100_000, &limits);
    let moves = moves.expect("a puzzle plan");
    assert!(spent > 0);
    let plan = Plan {
        status: Status::Solved,
        planner: String::new(),
        actions: moves,
        stats: Default::default(),
    };
    check(&inst, &plan).unwrap();
    // No plan does it in two moves: one of them must go elsewhere first.
    assert!(plan.actions.len() >= 3);
}

#[test]
fn a_lattice_plan_replays_in_the_checker() {
    // A generated table with room to spare: entry, puzzle and exit give a
    // plan the checker accepts (`plan` checks it, and so does this test).
    let inst = table(8, 0.3, 11);
    let limits = Limits::with_time(None);
    let (actions, spent) = plan(&inst, &limits, 200_000, &mut |_| {});
    let actions = actions.expect("a lattice plan");
    assert!(spent <= 200_000);
    let plan = Plan {
        status: Status::Solved,
        planner: String::new(),
        actions,
        stats: Default::default(),
    };
    check(&inst, &plan).unwrap();
}

#[test]
fn discs_of_different_sizes_are_left_to_the_other_planners() {
    let mut inst = table(6, 0.2, 3);
    inst.radii = vec![inst.radius; inst.n()];
    inst.radii[0] *= 0.5;
    assert_eq!(
        plan(&inst, &Limits::with_time(None), 1_000, &mut |_| {}).0,
        None
    );
}

/// Discs of radius 1 on a 20 x 6 table, from `starts` to `goals`.
fn strip(starts: &[[f64; 2]], goals: &[[f64; 2]]) -> Instance {
    on_table(20.0, 6.0, starts, goals)
}

/// `actions` as a solved plan, for the checker.
fn solved(actions: Vec<Action>) -> Plan {
    Plan {
        status: Status::Solved,
        planner: String::new(),
        actions,
        stats: Default::default(),
    }
}

#[test]
fn polishing_lets_a_disc_wait_or_hurry_instead_of_moving_twice() {
    // Radius 1 on a 20 x 6 table. Disc 0 steps aside to (10, 3) and later
    // goes on to (16, 3); disc 1 moves in between, far from both of 0's
    // places: 0 can wait (one move from (4, 3) to (16, 3) at the end).
    let inst = strip(&[[4.0, 3.0], [2.0, 1.5]], &[[16.0, 3.0], [2.0, 4.5]]);
    let p = Point::new;
    let plan = vec![
        Action::sliding(0, vec![p(4.0, 3.0), p(10.0, 3.0)]),
        Action::sliding(1, vec![p(2.0, 1.5), p(2.0, 4.5)]),
        Action::sliding(0, vec![p(10.0, 3.0), p(16.0, 3.0)]),
    ];
    check(&inst, &solved(plan.clone())).unwrap();
    let mut grid = Grid::new(&inst);
    let limits = Limits::with_time(None);
    let out = polish::polish(&mut grid, plan, &limits);
    assert_eq!(out.len(), 2);
    check(&inst, &solved(out)).unwrap();

    // Now disc 1 passes over 0's start after 0 left it, and 0's goal is
    // clear: 0 must hurry (go on to its goal at once), not wait.
    let inst = strip(&[[4.0, 3.0], [1.5, 3.0]], &[[16.0, 3.0], [6.5, 3.0]]);
    let plan = vec![
        Action::sliding(0, vec![p(4.0, 3.0), p(10.0, 3.0)]),
        Action::sliding(1, vec![p(1.5, 3.0), p(6.5, 3.0)]),
        Action::sliding(0, vec![p(10.0, 3.0), p(16.0, 3.0)]),
    ];
    check(&inst, &solved(plan.clone())).unwrap();
    let mut grid = Grid::new(&inst);
    let out = polish::polish(&mut grid, plan, &limits);
    assert_eq!(out.len(), 2);
    assert_eq!(out[0].object, 0, "0 goes first, all the way");
    check(&inst, &solved(out)).unwrap();
}

#[test]
fn polishing_keeps_the_moves_that_are_needed() {
    // Two discs trade places in a corridor with a bay: one must step into
    // the bay and out again; three moves, none of which can go.
    let inst = Instance::from_json(
        &serde_json::json!({
            "radius": 1.0,
            "workspace": {"polygon": [[0, 0], [12, 0], [12, 2], [7, 2], [7, 4], [5, 4], [5, 2], [0, 2]]},
            "starts": [[1.0, 1.0], [11.0, 1.0]], "goals": [[11.0, 1.0], [1.0, 1.0]]})
        .to_string(),
    )
    .unwrap();
    let p = Point::new;
    let plan = vec![
        Action::sliding(0, vec![p(1.0, 1.0), p(6.0, 1.0), p(6.0, 3.0)]),
        Action::sliding(1, vec![p(11.0, 1.0), p(1.0, 1.0)]),
        Action::sliding(0, vec![p(6.0, 3.0), p(6.0, 1.0), p(11.0, 1.0)]),
    ];
    check(&inst, &solved(plan.clone())).unwrap();
    let mut grid = Grid::new(&inst);
    let out = polish::polish(&mut grid, plan.clone(), &Limits::with_time(None));
    assert_eq!(out, plan);
}

#[test]
fn the_direct_plan_and_the_polished_plans_replay_in_the_checker() {
    // Packed generated tables: the direct search's plan, when it finds one,
    // replays in the checker, and so do both plans once polished, which are
    // never longer than before.
    let limits = Limits::with_time(None);
    let mut direct_found = 0;
    for seed in 0..4 {
        let inst = table(8, 0.45, seed);
        let slots = lattices(&inst).into_iter().next().expect("a lattice");
        let reach = direct_reach(&inst);
        let (raw, _) = direct(&inst, &slots, reach, DIRECT_WEIGHT, 100_000, &limits);
        let (polished, _) = direct_plan(&inst, &limits, 100_000);
        assert_eq!(raw.is_some(), polished.is_some());
        if let (Some(raw), Some(polished)) = (raw, polished) {
            direct_found += 1;
            check(&inst, &solved(raw.clone())).unwrap();
            check(&inst, &solved(polished.clone())).unwrap();
            assert!(polished.len() <= merged(raw).len());
        }
        let mut grid = Grid::new(&inst);
        let (raw, _) = through_lattice(&inst, &mut grid, lattices(&inst), 100_000, &limits);
        let mut early = None;
        let (polished, _) = plan(&inst, &limits, 100_000, &mut |a| early = Some(a));
        assert_eq!(raw.is_some(), polished.is_some());
        assert_eq!(raw.is_some(), early.is_some());
        if let (Some(raw), Some(polished), Some(early)) = (raw, polished, early) {
            // The plan given early is the one found, before shortening.
            assert_eq!(early, merged(raw));
            check(&inst, &solved(early.clone())).unwrap();
            check(&inst, &solved(polished.clone())).unwrap();
            assert!(polished.len() <= early.len());
        }
    }
    assert!(direct_found > 0);
}

#[test]
fn the_lattice_says_why_it_does_not_apply() {
    let mut inst = table(6, 0.2, 3);
    assert_eq!(not_for(&inst), None);
    inst.radii = vec![inst.radius; inst.n()];
    inst.radii[0] *= 0.5;
    assert!(not_for(&inst).is_some_and(|why| why.contains("one size")));
}

#[test]
fn a_window_of_wasted_moves_is_solved_again_in_fewer() {
    // Two discs cross a 20 x 6 table side by side in three steps each, their
    // moves interleaved: one window holds them all, and on the graph of the
    // plan's points (three apart: neighbours) two moves do it, each disc
    // sliding through its three points at once.
    let inst = strip(&[[3.0, 4.0], [3.0, 1.5]], &[[12.0, 4.0], [12.0, 1.5]]);
    let p = Point::new;
    let mut plan = Vec::new();
    for (a, b) in [(3.0, 6.0), (6.0, 9.0), (9.0, 12.0)] {
        plan.push(Action::sliding(0, vec![p(a, 4.0), p(b, 4.0)]));
        plan.push(Action::sliding(1, vec![p(a, 1.5), p(b, 1.5)]));
    }
    check(&inst, &solved(plan.clone())).unwrap();
    let slots = lattices(&inst).into_iter().next().expect("a lattice");
    let limits = Limits::with_time(None);
    let reach = direct_reach(&inst);
    let (out, spent) = windows::shortened(&inst, &slots, reach, plan, 100_000, &limits);
    assert!(spent > 0);
    assert_eq!(out.len(), 2, "{out:?}");
    check(&inst, &solved(out)).unwrap();
}
