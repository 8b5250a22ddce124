//! Shared helpers for the tests: fixtures, and geometry written here again,
//! independently of the crate's own, so that the tests check the crate's paths
//! and decompositions against a second implementation of the collision model.
#![allow(dead_code)]

pub mod bodies;

use rearrange::geometry::Point;
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use std::path::PathBuf;

/// The public TRLB arrangements (arc-l/TRLB) beside the repository, when there
/// is a copy (as on the development machines and in CI); `None` otherwise,
/// after saying that the calling test skips them. With
/// `REARRANGE_REQUIRE_TRLB` set (as CI does), a missing copy fails the test.
pub fn trlb_dataset() -> Option<PathBuf> {
    let dir =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/datasets/trlb-disc-arrangements");
    if dir.join("D=0.3").is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("REARRANGE_REQUIRE_TRLB").is_none(),
        "REARRANGE_REQUIRE_TRLB is set but there are no TRLB arrangements at {}",
        dir.display()
    );
    eprintln!(
        "SKIPPED: no TRLB arrangements at {} (set REARRANGE_REQUIRE_TRLB to make this fail)",
        dir.display()
    );
    None
}

/// A pair of the public TRLB arrangements, `None` (skipped) without the dataset.
pub fn trlb_pair(density: &str, n: usize, start: usize, goal: usize) -> Option<Instance> {
    let dir = trlb_dataset()?
        .join(format!("D={density}"))
        .join(format!("n={n}"));
    let file = |k: usize| dir.join(format!("{k}_{n}_{density}.json"));
    Some(Instance::load_trlb(&file(start), &file(goal)).expect("a TRLB pair"))
}

/// Replays `plan` on `inst` with the geometry of this file alone: a plan that
/// is not solved has no action; a solved one moves each object from where it
/// stands along a polyline that keeps clear of the walls and of the others
/// (touching allowed), and ends with every object at its goal. The second,
/// independent judge beside the crate's checker.
pub fn replay(inst: &Instance, plan: &Plan) -> Result<(), String> {
    if plan.status != Status::Solved {
        return if plan.actions.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "{} with {} actions",
                plan.status,
                plan.actions.len()
            ))
        };
    }
    let same = |a: Point, b: Point| distance(a, b) <= 1e-9 * inst.radius;
    let mut at = inst.starts.clone();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        if o >= inst.n() {
            return Err(format!("action {k}: no object {o}"));
        }
        let Some(&first) = act.path.first() else {
            return Err(format!("action {k}: empty path"));
        };
        if !same(first, at[o]) {
            return Err(format!(
                "action {k}: object {o} does not start where it stands"
            ));
        }
        let others: Vec<(usize, Point)> = (0..inst.n())
            .filter(|&j| j != o)
            .map(|j| (j, at[j]))
            .collect();
        let path: Vec<Point> = if act.path.len() == 1 {
            vec![first, first]
        } else {
            act.path.clone()
        };
        if !move_is_clear(inst, o, &path, &others) {
            return Err(format!(
                "action {k}: object {o} is not clear along its path"
            ));
        }
        at[o] = *act.path.last().expect("not empty");
    }
    match (0..inst.n()).find(|&i| !same(at[i], inst.goals[i])) {
        Some(i) => Err(format!("object {i} does not end at its goal")),
        None => Ok(()),
    }
}

/// The crate's checker and [`replay`] (on objects of other shapes,
/// [`bodies::judge`]) both accept `plan` (`what` names it in the failure).
pub fn assert_valid(inst: &Instance, plan: &Plan, what: &str) {
    if let Err(e) = rearrange::plan::check(inst, plan) {
        panic!("{what}: the checker rejects the plan: {e}");
    }
    let replayed = if inst.is_shaped() && plan.status == Status::Solved {
        bodies::judge(inst, plan)
    } else {
        replay(inst, plan)
    };
    if let Err(e) = replayed {
        panic!("{what}: the independent replay rejects the plan: {e}");
    }
}

/// A fixture instance from `tests/data/`.
pub fn fixture(name: &str) -> Instance {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    Instance::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn sub(a: Point, b: Point) -> (f64, f64) {
    (a.x - b.x, a.y - b.y)
}

fn len(v: (f64, f64)) -> f64 {
    v.0.hypot(v.1)
}

/// Distance between two points.
pub fn distance(a: Point, b: Point) -> f64 {
    len(sub(a, b))
}

/// Distance from `p` to the segment `[a, b]`.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (ab, ap) = (sub(b, a), sub(p, a));
    let l2 = ab.0 * ab.0 + ab.1 * ab.1;
    let t = if l2 > 0.0 {
        ((ap.0 * ab.0 + ap.1 * ab.1) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    len((ap.0 - t * ab.0, ap.1 - t * ab.1))
}

/// Whether the segments `[a, b]` and `[c, d]` cross or touch.
fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let side = |p: Point, q: Point, r: Point| {
        let (u, v) = (sub(q, p), sub(r, p));
        (u.0 * v.1 - u.1 * v.0).signum()
    };
    let (s1, s2) = (side(a, b, c), side(a, b, d));
    let (s3, s4) = (side(c, d, a), side(c, d, b));
    (s1 * s2 < 0.0 && s3 * s4 < 0.0)
        || point_segment_distance(c, a, b) == 0.0
        || point_segment_distance(d, a, b) == 0.0
        || point_segment_distance(a, c, d) == 0.0
        || point_segment_distance(b, c, d) == 0.0
}

/// Distance between the segments `[a, b]` and `[c, d]`.
pub fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_meet(a, b, c, d) {
        return 0.0;
    }
    [
        point_segment_distance(a, c, d),
        point_segment_distance(b, c, d),
        point_segment_distance(c, a, b),
        point_segment_distance(d, a, b),
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

/// The edges of a closed ring.
pub fn edges(ring: &[Point]) -> Vec<(Point, Point)> {
    (0..ring.len())
        .map(|i| (ring[i], ring[(i + 1) % ring.len()]))
        .collect()
}

/// Whether `p` lies inside the ring (by the winding of its edges around `p`).
pub fn point_in_ring(p: Point, ring: &[Point]) -> bool {
    let mut winding = 0i32;
    for (a, b) in edges(ring) {
        let cross = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
        if a.y <= p.y && b.y > p.y && cross > 0.0 {
            winding += 1;
        } else if a.y > p.y && b.y <= p.y && cross < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// Distance from `p` to the boundary of the ring.
pub fn point_ring_distance(p: Point, ring: &[Point]) -> f64 {
    edges(ring)
        .into_iter()
        .map(|(a, b)| point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// The lower left and upper right corners of the points' bounding box.
pub fn bbox(points: &[Point]) -> (Point, Point) {
    let lo = points.iter().fold(Point::new(f64::MAX, f64::MAX), |m, p| {
        Point::new(m.x.min(p.x), m.y.min(p.y))
    });
    let hi = points.iter().fold(Point::new(f64::MIN, f64::MIN), |m, p| {
        Point::new(m.x.max(p.x), m.y.max(p.y))
    });
    (lo, hi)
}

/// Clearance of a point: distance to the nearest wall or obstacle boundary minus
/// `r`, and to the nearest of `others` minus `2r` (negative when colliding).
pub fn clearance(inst: &Instance, p: Point, others: &[Point]) -> f64 {
    let ring = inst.workspace.ring();
    if !point_in_ring(p, &ring) {
        return -1.0;
    }
    let mut c = point_ring_distance(p, &ring) - inst.radius;
    for o in &inst.obstacles {
        if point_in_ring(p, o) {
            return -1.0;
        }
        c = c.min(point_ring_distance(p, o) - inst.radius);
    }
    for q in others {
        c = c.min(len(sub(p, *q)) - 2.0 * inst.radius);
    }
    c
}

/// The radius of object `i`: its own with `radii`, else the instance's.
pub fn radius_of(inst: &Instance, i: usize) -> f64 {
    inst.radii.get(i).copied().unwrap_or(inst.radius)
}

/// Whether a polyline keeps `2r` from `others` and `r` from walls, exactly, with
/// no tolerance at all except at the two end points (which are positions of the
/// instance): [`move_is_clear`] for discs of one radius.
pub fn path_is_clear(inst: &Instance, path: &[Point], others: &[Point]) -> bool {
    let r = inst.radius;
    let others: Vec<(Point, f64)> = others.iter().map(|&q| (q, 2.0 * r)).collect();
    clear_of(inst, r, path, &others)
}

/// Whether a polyline of object `object`'s centre keeps its radius `r_o` from
/// the walls and `r_o + r_j` from each other object `j` at its centre in
/// `others` (discs of any sizes), exactly, as [`path_is_clear`] does.
pub fn move_is_clear(
    inst: &Instance,
    object: usize,
    path: &[Point],
    others: &[(usize, Point)],
) -> bool {
    let r = radius_of(inst, object);
    let others: Vec<(Point, f64)> = others
        .iter()
        .map(|&(j, q)| (q, r + radius_of(inst, j)))
        .collect();
    clear_of(inst, r, path, &others)
}

/// The rule of both: `r` from the walls, each other disc's `reach` from its centre.
fn clear_of(inst: &Instance, r: f64, path: &[Point], others: &[(Point, f64)]) -> bool {
    let ring = inst.workspace.ring();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !point_in_ring(a, &ring) || !point_in_ring(b, &ring) {
            return false;
        }
        let tol = 1e-9 * r;
        for (c, d) in edges(&ring) {
            if segment_segment_distance(a, b, c, d) < r - tol {
                return false;
            }
        }
        for o in &inst.obstacles {
            let near = edges(o)
                .into_iter()
                .any(|(c, d)| segment_segment_distance(a, b, c, d) < r - tol);
            if near || point_in_ring(a, o) {
                return false;
            }
        }
        for &(q, reach) in others {
            if point_segment_distance(q, a, b) < reach - tol {
                return false;
            }
        }
    }
    true
}

/// Sampling-based connectivity: flood fill over a square grid of step `h` of the
/// points whose clearance (see [`clearance`]) is at least `delta` (which may be
/// negative to loosen), seeded at the grid points near `a`, asking whether it
/// reaches the grid points near `b`.
pub fn flood_connected(
    inst: &Instance,
    a: Point,
    b: Point,
    others: &[Point],
    h: f64,
    delta: f64,
) -> bool {
    let (lo, hi) = bbox(&inst.workspace.ring());
    let nx = ((hi.x - lo.x) / h).ceil() as usize + 1;
    let ny = ((hi.y - lo.y) / h).ceil() as usize + 1;
    let at = |i: usize, j: usize| Point::new(lo.x + i as f64 * h, lo.y + j as f64 * h);
    let mut free = vec![false; nx * ny];
    for i in 0..nx {
        for j in 0..ny {
            free[i * ny + j] = clearance(inst, at(i, j), others) >= delta;
        }
    }
    let near = |p: Point| -> Vec<usize> {
        let mut v = Vec::new();
        let (ci, cj) = (
            ((p.x - lo.x) / h).round() as i64,
            ((p.y - lo.y) / h).round() as i64,
        );
        for di in -2..=2 {
            for dj in -2..=2 {
                let (i, j) = (ci + di, cj + dj);
                if i >= 0 && j >= 0 && (i as usize) < nx && (j as usize) < ny {
                    let k = i as usize * ny + j as usize;
                    if free[k] && len(sub(at(i as usize, j as usize), p)) <= 1.5 * h {
                        v.push(k);
                    }
                }
            }
        }
        v
    };
    let targets: std::collections::HashSet<usize> = near(b).into_iter().collect();
    let mut seen = vec![false; nx * ny];
    let mut stack = near(a);
    for &k in &stack {
        seen[k] = true;
    }
    while let Some(k) = stack.pop() {
        if targets.contains(&k) {
            return true;
        }
        let (i, j) = (k / ny, k % ny);
        let mut push = |i2: usize, j2: usize| {
            let k2 = i2 * ny + j2;
            if free[k2] && !seen[k2] {
                seen[k2] = true;
                stack.push(k2);
            }
        };
        if i > 0 {
            push(i - 1, j);
        }
        if i + 1 < nx {
            push(i + 1, j);
        }
        if j > 0 {
            push(i, j - 1);
        }
        if j + 1 < ny {
            push(i, j + 1);
        }
    }
    false
}
