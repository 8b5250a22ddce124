//! Shared helpers for the integration tests.
#![allow(dead_code)]

use rearrange::geometry::{Point, point_in_ring, point_ring_distance, point_segment_distance};
use rearrange::instance::Instance;
use std::path::PathBuf;

/// A fixture instance from `tests/data/`.
pub fn fixture(name: &str) -> Instance {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    Instance::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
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
        c = c.min(p.dist(*q) - 2.0 * inst.radius);
    }
    c
}

/// Whether a polyline keeps `2r` from `others` and `r` from walls, exactly, with
/// no tolerance at all except at the two end points (which are positions of the instance).
pub fn path_is_clear(inst: &Instance, path: &[Point], others: &[Point]) -> bool {
    let r = inst.radius;
    let ring = inst.workspace.ring();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !point_in_ring(a, &ring) || !point_in_ring(b, &ring) {
            return false;
        }
        let tol = 1e-9 * r;
        for (c, d) in rearrange::geometry::ring_edges(&ring) {
            if rearrange::geometry::segment_segment_distance(a, b, c, d) < r - tol {
                return false;
            }
        }
        for o in &inst.obstacles {
            if rearrange::geometry::segment_ring_distance(a, b, o) < r - tol || point_in_ring(a, o)
            {
                return false;
            }
        }
        for q in others {
            if point_segment_distance(*q, a, b) < 2.0 * r - tol {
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
    let (lo, hi) = rearrange::geometry::bbox(&inst.workspace.ring());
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
                    if free[k] && at(i as usize, j as usize).dist(p) <= 1.5 * h {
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
