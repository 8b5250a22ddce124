//! The region decomposition and graph against direct geometry (the tests'
//! own, in `tests/common`): interference sets at sampled points, coverage of
//! the free space, connectivity against a flood fill, the inner and outer
//! decompositions around the true free space, exact checks of every realised
//! path, the sweep against the literal Alg. 1, incremental positions and
//! interrupted builds.

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{bbox, fixture, flood_connected, path_is_clear};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rearrange::bitset::PosSet;
use rearrange::generate::{GenerateSpec, generate};
use rearrange::geometry::Point;
use rearrange::geometry::disc::overshoot;
use rearrange::instance::Instance;
use rearrange::regions::{Bound, RegionGraph, RegionSettings, realize, testing};

fn random_instances() -> Vec<Instance> {
    let mut v = Vec::new();
    for (k, (n, d)) in [(6, 0.15), (8, 0.2), (10, 0.25), (12, 0.3), (15, 0.2)]
        .into_iter()
        .enumerate()
    {
        for seed in 0..3 {
            v.push(
                generate(&GenerateSpec {
                    objects: n,
                    density: d,
                    seed: 100 * k as u64 + seed,
                    workspace_width: None,
                    sizes: Vec::new(),
                    shapes: Vec::new(),
                })
                .unwrap(),
            );
        }
    }
    v
}

fn hand_made() -> Vec<Instance> {
    [
        "corridor.json",
        "l_room.json",
        "obstacle_room.json",
        "tangent.json",
    ]
    .into_iter()
    .map(fixture)
    .collect()
}

#[test]
fn interference_sets_agree_with_distances_at_sampled_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for inst in random_instances().iter().chain(hand_made().iter()) {
        let g = RegionGraph::build(inst, RegionSettings::default());
        let band = 2.0 * inst.radius * (1.0 + overshoot(g.space().settings.segments))
            + 2.0 * g.space().margin;
        let (lo, hi) = bbox(&inst.workspace.ring());
        let mut located = 0;
        for _ in 0..3000 {
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            let Some(r) = g.locate_in(0, p) else { continue };
            located += 1;
            let set = &g.regions[r as usize].interference;
            for (q, c) in inst.positions().iter().enumerate() {
                let d = p.dist(*c);
                // Conservative: a true overlap is always in the set ...
                if d < 2.0 * inst.radius {
                    assert!(
                        set.contains(q),
                        "point {p:?} overlaps position {q} (d = {d}) but region {r} says {set:?}"
                    );
                }
                // ... and the set holds nothing beyond the polygon's reach.
                if d > band {
                    assert!(
                        !set.contains(q),
                        "point {p:?} is {d} from position {q} but region {r} has it"
                    );
                }
            }
        }
        assert!(located > 100, "too few sampled points fell in regions");
    }
}

#[test]
fn regions_cover_the_free_space() {
    for inst in random_instances().iter().chain(hand_made().iter()) {
        let g = RegionGraph::build(inst, RegionSettings::default());
        let total: f64 = g.regions.iter().map(|r| r.area).sum();
        let step = g.space().grid.step();
        let free: f64 = g
            .space()
            .free
            .iter()
            .map(|s| rearrange::geometry::overlay::shape_area2(s) as f64 * 0.5 * step * step)
            .sum();
        let r2 = inst.radius * inst.radius;
        // Only slivers below min_area may be lost.
        assert!(
            (free - total).abs() <= 1e-6 * free + 1e-4 * r2,
            "free {free} vs regions {total}"
        );
        if let (rearrange::instance::Workspace::Rect { width, height }, true) =
            (&inst.workspace, inst.obstacles.is_empty())
        {
            let (width, height) = (*width, *height);
            let c = inst.radius + g.space().margin;
            let exact = (width - 2.0 * c) * (height - 2.0 * c);
            // Rounding to the grid moves each side by at most half a step.
            let tol = (width + height) * 2.0 * step;
            assert!((free - exact).abs() <= tol, "free {free} vs {exact}");
        }
        // Regions do not overlap: sampled points fall in at most one region.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let (lo, hi) = bbox(&inst.workspace.ring());
        for _ in 0..500 {
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            let ip = g.space().grid.to_int(p);
            let holders = g
                .regions
                .iter()
                .filter(|r| rearrange::geometry::overlay::shape_contains(&r.shape, ip))
                .count();
            assert!(holders <= 1, "{p:?} lies in {holders} regions");
        }
    }
}

/// Walk existence is bracketed by two flood fills of the true free space: one with
/// every clearance tightened by `delta` (a connection there must be found) and one
/// loosened by `delta` (no connection there means no walk).
fn check_connectivity(
    inst: &Instance,
    g: &RegionGraph,
    from: usize,
    to: usize,
    forbidden: PosSet,
) -> bool {
    let h = 0.04 * inst.radius;
    let delta = 0.08 * inst.radius;
    let others: Vec<Point> = forbidden.iter().map(|q| inst.position(q)).collect();
    let (a, b) = (inst.position(from), inst.position(to));
    let walk = g.walk(from, to, &forbidden).is_some();
    assert_eq!(walk, g.connected(from, to, &forbidden));
    let tight = flood_connected(inst, a, b, &others, h, delta);
    let loose = flood_connected(inst, a, b, &others, h, -delta);
    assert!(
        !tight || walk,
        "flood fill joins {from} -> {to} avoiding {forbidden:?} with margin, the region graph does not"
    );
    assert!(
        !walk || loose,
        "the region graph joins {from} -> {to} avoiding {forbidden:?}, no flood fill does"
    );
    walk
}

/// Calls `f` for `per` random moves on each of nine random instances: the
/// instance, its graph, an object and the positions of the others, each at a
/// random end of its move; and the generator, for more choices.
fn for_random_moves(
    seed: u64,
    per: usize,
    mut f: impl FnMut(&Instance, &RegionGraph, usize, PosSet, &mut ChaCha8Rng),
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for inst in random_instances().iter().take(9) {
        let g = RegionGraph::build(inst, RegionSettings::default());
        let n = inst.n();
        for _ in 0..per {
            let o = rng.random_range(0..n);
            let forbidden: PosSet = (0..n)
                .filter(|&j| j != o)
                .map(|j| if rng.random_bool(0.5) { j } else { n + j })
                .collect();
            f(inst, &g, o, forbidden, &mut rng);
        }
    }
}

#[test]
fn walks_exist_exactly_when_a_flood_fill_joins() {
    let mut yes = 0;
    let mut no = 0;
    for_random_moves(11, 6, |inst, g, o, forbidden, _| {
        if check_connectivity(inst, g, o, inst.n() + o, forbidden) {
            yes += 1;
        } else {
            no += 1;
        }
    });
    assert!(
        yes > 5 && no > 5,
        "both outcomes should occur: {yes} yes, {no} no"
    );
}

#[test]
fn a_separation_keeps_the_ends_apart_by_itself_and_in_every_superset() {
    let mut apart = 0;
    for_random_moves(12, 12, |inst, g, o, forbidden, rng| {
        let goal = inst.n() + o;
        let Some(part) = g.separation(o, goal, &forbidden) else {
            assert!(g.walk(o, goal, &forbidden).is_some());
            return;
        };
        apart += 1;
        assert!(
            part.is_subset(&forbidden),
            "{part:?} not within {forbidden:?}"
        );
        assert!(g.walk(o, goal, &forbidden).is_none());
        assert!(
            !g.connected(o, goal, &part),
            "{part:?} alone does not separate"
        );
        let more = part.with(rng.random_range(0..2 * inst.n()));
        assert!(!g.connected(o, goal, &more), "{more:?} does not separate");
    });
    assert!(apart > 5, "only {apart} separated pairs");
}

#[test]
fn parts_share_a_label_exactly_when_their_regions_are_joined() {
    let (mut joined, mut apart) = (0, 0);
    for_random_moves(13, 12, |inst, g, o, forbidden, rng| {
        let open = |r: usize| !g.regions[r].interference.intersects(&forbidden);
        let mut parts = super::Parts::new(g.regions.len());
        let region = |p: usize| g.position_region[p].map(|r| r as usize);
        // The mover's start against its goal and a position drawn at random,
        // each part labelled when first asked about.
        let a = region(o).unwrap();
        let la = parts.label(g, a, open);
        for q in [inst.n() + o, rng.random_range(0..2 * inst.n())] {
            let b = region(q).unwrap();
            match (la, parts.label(g, b, open)) {
                (Some(la), Some(lb)) => {
                    let walk = g.connected(o, q, &forbidden);
                    assert_eq!(la == lb, walk, "{o} -> {q} avoiding {forbidden:?}");
                    if walk { joined += 1 } else { apart += 1 }
                }
                _ => assert!(!open(a) || !open(b)),
            }
        }
        // Every region of a part is open, and its neighbours are closed or
        // in the same part.
        for r in 0..g.regions.len() {
            let Some(l) = parts.of(r) else { continue };
            assert!(open(r));
            for &nb in &g.adjacency[r] {
                assert!(!open(nb as usize) || parts.of(nb as usize) == Some(l));
            }
        }
        assert!(parts.count() <= 3);
        parts.clear();
        assert_eq!((parts.count(), parts.of(a)), (0, None));
    });
    assert!(joined > 5 && apart > 5, "{joined} joined, {apart} apart");
}

#[test]
fn hand_made_connectivity() {
    // Corridor: object 0 cannot pass object 1, but can reach its goal once 1 is gone.
    let c = fixture("corridor.json");
    let g = RegionGraph::build(&c, RegionSettings::default());
    assert!(!check_connectivity(&c, &g, 0, 2, PosSet::single(1)));
    assert!(check_connectivity(&c, &g, 0, 2, PosSet::new()));
    assert!(check_connectivity(&c, &g, 0, 3, PosSet::single(1)));
    // L-shaped room (arms 3 wide): around the corner, unless the other object sits
    // in the elbow or in the arm.
    let l = fixture("l_room.json");
    let g = RegionGraph::build(&l, RegionSettings::default());
    assert!(check_connectivity(&l, &g, 0, 2, PosSet::new()));
    assert!(!check_connectivity(&l, &g, 0, 2, PosSet::single(1)));
    assert!(!check_connectivity(&l, &g, 0, 2, PosSet::single(3)));
    assert!(check_connectivity(&l, &g, 1, 3, PosSet::single(0)));
    // Room with an obstacle: around it either way; blocked when the other disc
    // closes the passage below the obstacle and the one above is taken too.
    let o = fixture("obstacle_room.json");
    let g = RegionGraph::build(&o, RegionSettings::default());
    assert!(check_connectivity(&o, &g, 0, 2, PosSet::single(1)));
    assert!(check_connectivity(&o, &g, 0, 2, PosSet::new()));
    // Tangent discs: both can leave their touching starts, and the disc touching the wall too.
    let t = fixture("tangent.json");
    let g = RegionGraph::build(&t, RegionSettings::default());
    assert!(check_connectivity(&t, &g, 0, 3, PosSet::single(1).with(2)));
    assert!(check_connectivity(&t, &g, 1, 4, PosSet::single(0).with(2)));
    assert!(check_connectivity(&t, &g, 2, 5, PosSet::single(0).with(1)));
}

#[test]
fn every_realised_path_is_exactly_clear() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut realised = 0;
    for inst in random_instances().iter().chain(hand_made().iter()) {
        let g = RegionGraph::build(inst, RegionSettings::default());
        let n = inst.n();
        for _ in 0..8 {
            let o = rng.random_range(0..n);
            let forbidden: PosSet = (0..n)
                .filter(|&j| j != o)
                .map(|j| if rng.random_bool(0.5) { j } else { n + j })
                .collect();
            if g.walk(o, n + o, &forbidden).is_none() {
                continue;
            }
            let path = realize(&g, o, n + o, &forbidden)
                .unwrap_or_else(|e| panic!("walk exists but no path: {e}"));
            assert_eq!(path[0], inst.starts[o]);
            assert_eq!(*path.last().unwrap(), inst.goals[o]);
            let others: Vec<Point> = forbidden.iter().map(|q| inst.position(q)).collect();
            assert!(
                path_is_clear(inst, &path, &others),
                "path {path:?} is not clear"
            );
            realised += 1;
        }
    }
    assert!(realised > 20, "only {realised} paths realised");
}

#[test]
fn conservative_polygons_never_under_approximate() {
    // Object 0 must cross a row of two discs (objects 1, 2) that touch the side
    // walls; the gap between them is `gap` wider than a disc needs.
    let crossing = |gap: f64| {
        let x2 = 1.0 + 4.0 + gap;
        let text = format!(
            r#"{{"radius": 1, "workspace": {{"width": {w}, "height": 8}},
            "starts": [[3, 1.5], [1, 4], [{x2}, 4]], "goals": [[3, 6.5], [1, 1.2], [{x2}, 1.2]]}}"#,
            w = x2 + 1.0
        );
        Instance::from_json(&text).unwrap()
    };
    let forbidden = PosSet::single(1).with(2);
    // Narrower than a disc by 0.1% of r: no walk, as in exact geometry.
    let narrow = crossing(-1e-3);
    let g = RegionGraph::build(&narrow, RegionSettings::default());
    assert!(
        g.walk(0, 3, &forbidden).is_none(),
        "a walk squeezes through a closed gap"
    );
    assert!(realize(&g, 0, 3, &forbidden).is_err());
    // Wider by 1% of r: a walk, and its exact path keeps 2r from both discs.
    let wide = crossing(1e-2);
    let g = RegionGraph::build(&wide, RegionSettings::default());
    assert!(g.walk(0, 3, &forbidden).is_some(), "the open gap is missed");
    let path = realize(&g, 0, 3, &forbidden).unwrap();
    let others = [wide.starts[1], wide.starts[2]];
    assert!(path_is_clear(&wide, &path, &others), "{path:?}");
}

/// The regions of a graph as comparable data: the sorted interference sets,
/// the sorted pairs of interference sets of adjacent regions, and the
/// interference set of each position's region.
type Signature = (
    Vec<Vec<usize>>,
    Vec<(Vec<usize>, Vec<usize>)>,
    Vec<Option<Vec<usize>>>,
);

fn signature(g: &RegionGraph) -> Signature {
    signature_of(g, true)
}

/// [`signature`], with the adjacency to turn nodes left out when not
/// `with_turns`.
fn signature_of(g: &RegionGraph, with_turns: bool) -> Signature {
    let set = |r: usize| g.regions[r].interference.iter().collect::<Vec<_>>();
    let live: Vec<usize> = (0..g.len())
        .filter(|&r| !g.regions[r].shape.is_empty())
        .collect();
    let mut sets: Vec<Vec<usize>> = live.iter().map(|&r| set(r)).collect();
    sets.sort();
    let mut pairs: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    for &a in &live {
        for &b in &g.adjacency[a] {
            if !with_turns && g.regions[b as usize].turn.is_some() {
                continue;
            }
            let (sa, sb) = (set(a), set(b as usize));
            if (sa.clone(), a) < (sb.clone(), b as usize) {
                pairs.push((sa, sb));
            }
        }
    }
    pairs.sort();
    let located = g
        .position_region
        .iter()
        .map(|r| r.map(|r| set(r as usize)))
        .collect();
    (sets, pairs, located)
}

#[test]
fn the_sweep_gives_the_regions_and_adjacency_of_the_literal_alg1() {
    for inst in random_instances().iter().chain(hand_made().iter()) {
        let space = testing::space(inst, RegionSettings::default());
        let sweep = RegionGraph::build(inst, RegionSettings::default());
        let literal = testing::graph_by_splits(&space);
        assert_eq!(signature(&sweep), signature(&literal), "{}", inst.to_json());
        let (a, b): (f64, f64) = (
            sweep.regions.iter().map(|r| r.area).sum(),
            literal.regions.iter().map(|r| r.area).sum(),
        );
        assert!((a - b).abs() <= 1e-9 * a, "areas {a} vs {b}");
    }
}

#[test]
fn positions_added_one_by_one_give_the_graph_built_with_them() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut added = 0;
    for inst in random_instances().iter().chain(hand_made().iter()) {
        let mut g = RegionGraph::build(inst, RegionSettings::default());
        let (lo, hi) = bbox(&inst.workspace.ring());
        let mut spots = Vec::new();
        while spots.len() < 4 {
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            if g.space().in_free_space(p) {
                spots.push(p);
            }
        }
        for &p in &spots {
            let id = g.add_position(p);
            assert_eq!(id, g.space().num_positions() - 1);
            added += 1;
        }
        let mut centres = inst.positions();
        centres.extend(&spots);
        let whole = testing::graph_of(
            &testing::space_with_positions(inst, &centres, RegionSettings::default()),
            &(),
        )
        .unwrap();
        assert_eq!(signature(&g), signature(&whole), "{}", inst.to_json());
        // Walks agree too, with the new positions occupied or not.
        let n = inst.n();
        let objects: Vec<usize> = (0..5).map(|_| rng.random_range(0..n)).collect();
        assert_same_walks(&g, &whole, n, &objects, &mut rng);
    }
    assert!(added >= 40);
}

/// That `a` and `b` (graphs of the same positions, `n` objects) have a walk
/// home for each of `objects` alike, with random other positions occupied.
fn assert_same_walks(
    a: &RegionGraph,
    b: &RegionGraph,
    n: usize,
    objects: &[usize],
    rng: &mut ChaCha8Rng,
) {
    let positions = a.space().num_positions();
    for &o in objects {
        let forbidden: PosSet = (0..positions)
            .filter(|&q| q != o && q != n + o && rng.random_bool(0.3))
            .collect();
        assert_eq!(
            a.walk(o, n + o, &forbidden).is_some(),
            b.walk(o, n + o, &forbidden).is_some()
        );
    }
}

/// Asks to stop after a given number of checks: a deadline that passes in the
/// middle of a computation, whatever the machine's speed.
struct StopAfter(std::cell::Cell<u32>);

impl rearrange::regions::Interrupt for StopAfter {
    fn should_stop(&self) -> bool {
        let left = self.0.get();
        self.0.set(left.saturating_sub(1));
        left == 0
    }
}

#[test]
fn a_deadline_in_the_middle_of_a_region_graph_build_stops_it() {
    use rearrange::regions::RegionSettings;
    let big = generate(&GenerateSpec {
        objects: 60,
        density: 0.3,
        seed: 2,
        workspace_width: Some(100.0),
        sizes: Vec::new(),
        shapes: Vec::new(),
    })
    .unwrap();
    let space = testing::space(&big, RegionSettings::default());
    // Stopped after 10 reads of the deadline, well before the end: no graph.
    assert!(testing::graph_of(&space, &StopAfter(10.into())).is_none());
    assert!(testing::graph_of(&space, &StopAfter(u32::MAX.into())).is_some());
}

/// The instances of the proofs' test of the two sides.
fn proof_instances() -> Vec<Instance> {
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

#[test]
fn inner_walks_are_outer_walks_and_the_true_free_space_lies_between() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let (mut inner_yes, mut outer_no) = (0, 0);
    for inst in proof_instances() {
        let positions = inst.positions();
        let settings = RegionSettings::default();
        let inner = RegionGraph::build(&inst, settings);
        let outer = testing::graph_of(
            &testing::bounded_space(&inst, &positions, settings, Bound::Outer),
            &(),
        )
        .unwrap();
        let n = inst.n();
        for _ in 0..12 {
            let o = rng.random_range(0..n);
            let forbidden: PosSet = (0..n)
                .filter(|&j| j != o)
                .map(|j| if rng.random_bool(0.5) { j } else { n + j })
                .collect();
            let i = inner.walk(o, n + o, &forbidden).is_some();
            let x = outer.walk(o, n + o, &forbidden).is_some();
            assert!(!i || x, "an inner walk the outer graph does not have");
            // A flood fill of the true free space (a little tightened, for
            // the grid's straight steps) joins only what the outer graph joins.
            let others: Vec<Point> = forbidden.iter().map(|q| positions[q]).collect();
            let h = 0.04 * inst.radius;
            let (a, b) = (positions[o], positions[n + o]);
            let truly = flood_connected(&inst, a, b, &others, h, 1e-3 * inst.radius);
            assert!(!truly || x, "a true way the outer graph misses");
            inner_yes += usize::from(i);
            outer_no += usize::from(!x);
        }
    }
    assert!(inner_yes > 10, "{inner_yes}");
    // Both answers occur, so both assertions above were put to the test.
    assert!(outer_no > 0, "{outer_no}");
}

#[test]
fn discs_of_two_sizes_get_a_layer_each_built_either_way_and_grown_spot_by_spot() {
    use rearrange::regions::{Bound, layers, position_radii};
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for seed in 0..3 {
        let inst = generate(&GenerateSpec {
            objects: 8,
            density: 0.25,
            seed,
            workspace_width: None,
            sizes: vec![(1.0, 0.5), (1.6, 0.5)],
            shapes: Vec::new(),
        })
        .unwrap();
        let mut g = RegionGraph::build(&inst, RegionSettings::default());
        assert_eq!(g.layers.len(), 2);
        assert!(g.regions.iter().any(|r| r.layer == 1));
        // No edge joins two layers, and each position lies in its own.
        for (a, nbs) in g.adjacency.iter().enumerate() {
            assert!(
                nbs.iter()
                    .all(|&b| g.regions[b as usize].layer == g.regions[a].layer)
            );
        }
        for p in 0..2 * inst.n() {
            let r = g.position_region[p].expect("every start and goal is free");
            assert_eq!(
                g.layers[g.regions[r as usize].layer].radius,
                inst.radius_of(p % inst.n())
            );
        }
        let literal = RegionGraph::build_by_splits(&inst, RegionSettings::default());
        assert_eq!(signature(&g), signature(&literal), "{}", inst.to_json());
        // Spots of both sizes added one by one give the graph built with them.
        let (lo, hi) = bbox(&inst.workspace.ring());
        let mut spots: Vec<(Point, f64)> = Vec::new();
        while spots.len() < 4 {
            let k = spots.len() % 2;
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            if g.layers[k].in_free_space(p) {
                spots.push((p, g.layers[k].radius));
            }
        }
        for &(p, r) in &spots {
            g.add_position_touching(p, r);
        }
        let mut centres = inst.positions();
        let mut radii = position_radii(&inst, centres.len());
        for &(p, r) in &spots {
            centres.push(p);
            radii.push(r);
        }
        let whole = RegionGraph::build_layers(
            layers(
                &inst,
                &centres,
                &radii,
                RegionSettings::default(),
                Bound::Inner,
            ),
            &(),
        )
        .unwrap();
        assert_eq!(signature(&g), signature(&whole), "{}", inst.to_json());
        let n = inst.n();
        let objects: Vec<usize> = (0..n).collect();
        assert_same_walks(&g, &whole, n, &objects, &mut rng);
    }
}

#[test]
fn proof_levels_refine_until_the_band_is_below_the_tolerance() {
    use rearrange::geometry::disc::undershoot;
    let s = RegionSettings::default();
    let l = s.proof_levels();
    assert_eq!(l, vec![64, 256, 1024, 4096]);
    let k = *l.last().unwrap();
    assert!(overshoot(k) + undershoot(k) + s.margin / 2.0 <= s.proof_tolerance);
    let coarse = RegionSettings {
        proof_tolerance: 1.0,
        ..s
    };
    assert_eq!(coarse.proof_levels(), vec![64]);
    assert_eq!(s.coarse_proof_segments(), 16);
}

/// Each turn node's ends: the regions of its two layers that hold its pivot.
fn turn_ends_hold_pivots(g: &RegionGraph) -> usize {
    let mut linked = 0;
    for (t, region) in g.regions.iter().enumerate() {
        let Some(turn) = &region.turn else { continue };
        let ends = &g.adjacency[t];
        for &e in ends {
            let end = &g.regions[e as usize];
            assert!(
                turn.layers.contains(&end.layer),
                "turn {t} joined to layer {}",
                end.layer
            );
            assert_eq!(
                g.locate_in(end.layer, turn.at),
                Some(e),
                "turn {t}: end {e} misses the pivot"
            );
        }
        linked += usize::from(ends.len() == 2);
    }
    linked
}

#[test]
fn turn_nodes_stay_joined_as_spots_cut_their_regions() {
    // Spots added next to the pivots cut the regions that hold them: every
    // turn node is joined again to the pieces that hold its pivot, none is
    // lost (a turn node losing an end made walks through it vanish).
    let inst = fixture("shapes_swap.json");
    let mut g = RegionGraph::build(&inst, RegionSettings::default());
    let before = turn_ends_hold_pivots(&g);
    assert!(before > 0, "the fixture has turns");
    let pivots: Vec<(Point, usize)> = g
        .regions
        .iter()
        .filter_map(|r| r.turn.as_ref().map(|t| (t.at, t.layers[0])))
        .collect();
    for (k, (at, layer)) in pivots.into_iter().enumerate().take(8) {
        let kind = g.layers[layer].mover_kind();
        let spot = Point::new(at.x + 0.3 + 0.05 * k as f64, at.y + 0.9);
        if g.locate_in(layer, spot).is_some() {
            g.add_kind_touching(spot, kind);
        }
        assert!(turn_ends_hold_pivots(&g) >= before, "after spot {k}");
    }
}

#[test]
fn an_outline_of_many_pieces_is_coarsened_into_hulls_that_contain_it() {
    use crate::geometry::shape::Shape;
    // A comb: a spine with eight teeth, many convex pieces.
    let mut ring = vec![
        Point::new(0.0, 0.0),
        Point::new(16.0, 0.0),
        Point::new(16.0, 1.0),
    ];
    for k in (0..8).rev() {
        let x = 2.0 * k as f64;
        ring.extend([
            Point::new(x + 2.0, 1.0),
            Point::new(x + 1.5, 1.0),
            Point::new(x + 1.5, 4.0),
            Point::new(x + 0.5, 4.0),
            Point::new(x + 0.5, 1.0),
        ]);
    }
    ring.push(Point::new(0.0, 1.0));
    let exact = Shape::Polygon(ring).body();
    assert!(
        exact.pieces.len() > super::bodies::MAX_PIECES,
        "{}",
        exact.pieces.len()
    );
    let coarse = super::bodies::coarsened(exact.clone(), super::bodies::MAX_PIECES);
    assert!(coarse.pieces.len() <= super::bodies::MAX_PIECES);
    assert_eq!(coarse.reach, exact.reach);
    // Every exact piece lies in one coarse piece (all its vertices in it).
    let inside = |p: Point, core: &[Point]| {
        (0..core.len()).all(|k| {
            let (a, b) = (core[k], core[(k + 1) % core.len()]);
            (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) >= -1e-9
        })
    };
    for piece in &exact.pieces {
        assert!(
            coarse
                .pieces
                .iter()
                .any(|c| piece.core.iter().all(|&v| inside(v, &c.core))),
            "{:?} left out",
            piece.core
        );
    }
}

/// A spot to try: where, what stands there, and the layers of the two
/// objects it is tried for.
type TrialSpot = (Point, super::Kind, [usize; 2]);

/// A table of several families (each object its own size, two classes
/// each), and spots of one family next to the objects of another.
fn families_table(seed: u64) -> (Instance, RegionGraph, Vec<TrialSpot>) {
    use crate::geometry::shape::Shape;
    let inst = generate(&GenerateSpec {
        objects: 6,
        density: 0.2,
        seed,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: vec![
            (Shape::Rectangle([2.0, 0.8]), 1.0),
            (Shape::Ellipse([1.2, 0.6]), 1.0),
            (Shape::Rectangle([1.4, 1.0]), 1.0),
        ],
    })
    .unwrap();
    let g = RegionGraph::build(&inst, RegionSettings::default());
    let n = inst.n();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut spots = Vec::new();
    for _ in 0..1000 {
        if spots.len() == 5 {
            break;
        }
        let (b, o) = (rng.random_range(0..n), rng.random_range(0..n));
        let layer = g.layer_index(b);
        let reg = rng.random_range(0..g.len()) as super::RegionId;
        if g.regions[reg as usize].layer != layer {
            continue;
        }
        if let Some(at) = g.interior_point(reg) {
            spots.push((at, g.layers[layer].mover_kind(), [layer, g.layer_index(o)]));
        }
    }
    assert_eq!(spots.len(), 5);
    (inst, g, spots)
}

#[test]
fn a_spot_cut_into_some_layers_then_kept_is_the_spot_added_whole() {
    for seed in [1, 2, 3] {
        let (inst, base, spots) = families_table(seed);
        let (mut partly, mut whole) = (base.clone(), base);
        let mut deferred = 0;
        for &(at, kind, movers) in &spots {
            let (p, _) = partly.add_kind_in(at, kind, &movers);
            deferred += usize::from(!partly.is_whole());
            partly.complete(p);
            assert!(partly.is_whole());
            whole.add_kind_touching(at, kind);
        }
        assert!(deferred > 0, "some spot left layers for later");
        assert_eq!(signature(&partly), signature(&whole), "seed {seed}");
        assert_eq!(
            turn_ends_hold_pivots(&partly),
            turn_ends_hold_pivots(&whole)
        );
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let objects: Vec<usize> = (0..inst.n()).collect();
        assert_same_walks(&partly, &whole, inst.n(), &objects, &mut rng);
    }
}

#[test]
fn a_spot_given_up_holds_no_object_and_leaves_the_other_layers_alone() {
    for seed in [1, 2, 3] {
        let (inst, base, spots) = families_table(seed);
        for &(at, kind, movers) in &spots {
            let mut g = base.clone();
            let (p, _) = g.add_kind_in(at, kind, &movers);
            let cut: Vec<usize> = (0..g.layers.len())
                .filter(|&k| {
                    g.regions
                        .iter()
                        .any(|r| r.layer == k && r.interference.contains(p))
                })
                .collect();
            g.retire(p);
            assert!(g.is_whole());
            assert_eq!(g.position_region[p], None, "no object may stand there");
            let family = |k: usize| g.layers[k].mover_family();
            let families: Vec<_> = movers.iter().map(|&k| family(k)).collect();
            assert!(
                cut.iter().all(|&k| families.contains(&family(k))),
                "seed {seed}: cut layers {cut:?}, movers {movers:?}"
            );
            // Walks among the other positions are those of the graph without it.
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let objects: Vec<usize> = (0..inst.n()).collect();
            for &o in &objects {
                let forbidden: PosSet = (0..p)
                    .filter(|&q| q != o && q != inst.n() + o && rng.random_bool(0.3))
                    .collect();
                assert_eq!(
                    g.walk(o, inst.n() + o, &forbidden).is_some(),
                    base.walk(o, inst.n() + o, &forbidden).is_some(),
                    "seed {seed}, object {o}"
                );
            }
        }
    }
}

/// `g`'s signature with its positions renumbered by `map` (`None`: a
/// position left out, which must have no region).
fn signature_renumbered(g: &RegionGraph, map: &[Option<usize>]) -> Signature {
    let (sets, pairs, located) = signature_of(g, false);
    let renumber = |set: Vec<usize>| {
        let mut out: Vec<usize> = set.into_iter().map(|q| map[q].unwrap()).collect();
        out.sort_unstable();
        out
    };
    let mut sets: Vec<Vec<usize>> = sets.into_iter().map(renumber).collect();
    sets.sort();
    let mut pairs: Vec<(Vec<usize>, Vec<usize>)> = pairs
        .into_iter()
        .map(|(a, b)| {
            let (a, b) = (renumber(a), renumber(b));
            if a <= b { (a, b) } else { (b, a) }
        })
        .collect();
    pairs.sort();
    let mut kept = Vec::new();
    for (q, r) in located.into_iter().enumerate() {
        match map[q] {
            Some(_) => kept.push(r.map(renumber)),
            None => assert_eq!(r, None, "position {q} was left out"),
        }
    }
    (sets, pairs, kept)
}

#[test]
fn a_graph_grown_again_with_some_spots_is_the_graph_that_only_ever_had_them() {
    type Spots = Vec<(Point, crate::regions::Kind)>;
    let mut tables: Vec<(Instance, RegionGraph, Spots)> = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for inst in random_instances().into_iter().take(4) {
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let (lo, hi) = bbox(&inst.workspace.ring());
        let mut spots = Vec::new();
        while spots.len() < 6 {
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            if g.space().in_free_space(p) {
                spots.push((p, g.space().mover_kind()));
            }
        }
        tables.push((inst, g, spots));
    }
    for seed in [1, 2] {
        let (inst, g, spots) = families_table(seed);
        let spots = spots.iter().map(|&(at, kind, _)| (at, kind)).collect();
        tables.push((inst, g, spots));
    }
    for (inst, base, spots) in &tables {
        let mut grown = base.clone();
        let mut only = base.clone();
        let first = base.space().num_positions();
        let mut map: Vec<Option<usize>> = (0..first).map(Some).collect();
        for (k, &(at, kind)) in spots.iter().enumerate() {
            grown.add_kind_touching(at, kind);
            if k % 2 == 0 {
                map.push(Some(only.add_kind_touching(at, kind).0));
            } else {
                map.push(None);
            }
        }
        let regrown = grown.regrown(base, |p| map[p].is_some(), &()).unwrap();
        assert_eq!(
            regrown.space().num_positions(),
            grown.space().num_positions()
        );
        assert!(regrown.len() < grown.len(), "{}", inst.to_json());
        // The same regions, positions in them and pairs of adjacent regions
        // (turn nodes aside: the regrown graph keeps the turns about the
        // spots left out).
        let (a, b) = (
            signature_renumbered(&regrown, &map),
            signature_of(&only, false),
        );
        assert_eq!(a, b, "{}", inst.to_json());
        // Every turn of the graph grown (and so of the one that only had the
        // kept spots, but for anchors placed differently) is a turn of the
        // regrown one.
        let pivots = |g: &RegionGraph| -> Vec<(u64, u64, [usize; 2])> {
            g.regions
                .iter()
                .filter_map(|r| r.turn.as_ref())
                .map(|t| (t.at.x.to_bits(), t.at.y.to_bits(), t.layers))
                .collect()
        };
        let regrown_pivots = pivots(&regrown);
        for t in pivots(&grown) {
            assert!(regrown_pivots.contains(&t), "turn {t:?} lost");
        }
        // Walks among the instance's positions: what either graph walks,
        // the regrown one walks.
        let n = inst.n();
        for o in 0..n {
            let forbidden: PosSet = (0..first)
                .filter(|&q| q != o && q != n + o && rng.random_bool(0.3))
                .collect();
            let walks = |g: &RegionGraph| g.walk(o, n + o, &forbidden).is_some();
            if walks(&only) || walks(&grown) {
                assert!(walks(&regrown), "{}", inst.to_json());
            }
        }
    }
}

#[test]
fn a_graph_grown_again_keeps_the_turns_about_the_spots_it_leaves_out() {
    // A run tries spots for two objects (cut into their layers only) and
    // gives most up; an object of the same family may turn about a given-up
    // spot's anchor meanwhile. Regrown without those spots, the graph must
    // keep those turns: a move made on the old graph walked through one,
    // and without it the run's plan had no walk left (the thin-stick tables
    // then ended every run without a plan).
    let mut carried = 0;
    for seed in [1, 2, 3] {
        let (_, base, spots) = families_table(seed);
        let mut grown = base.clone();
        for &(at, kind, movers) in &spots {
            let (p, _) = grown.add_kind_in(at, kind, &movers);
            grown.retire(p);
        }
        let regrown = grown.regrown(&base, |_| false, &()).unwrap();
        let turn_at = |g: &RegionGraph, at: Point, layers: [usize; 2]| {
            g.regions.iter().any(|r| {
                r.turn
                    .as_ref()
                    .is_some_and(|t| t.at == at && t.layers == layers)
            })
        };
        for p in base.space().num_positions()..grown.space().num_positions() {
            for r in &grown.regions {
                let Some(t) = &r.turn else { continue };
                if t.at != grown.layers[t.layers[0]].anchors[p] {
                    continue;
                }
                assert!(turn_at(&regrown, t.at, t.layers), "seed {seed}: turn {t:?}");
                // (A spot at an open spot's point turns where the base did.)
                carried += usize::from(!turn_at(&base, t.at, t.layers));
                // What it meets are positions that may hold an object.
                let node = regrown
                    .regions
                    .iter()
                    .find(|r| {
                        r.turn
                            .as_ref()
                            .is_some_and(|u| u.at == t.at && u.layers == t.layers)
                    })
                    .unwrap();
                assert!(
                    node.interference
                        .iter()
                        .all(|q| regrown.position_region[q].is_some())
                );
            }
        }
    }
    assert!(carried > 0, "the spots add turns at their anchors");
}
