//! Points inside the regions' shapes, in grid coordinates times three (so
//! that a triangle's centroid is exact): the labelling points of the
//! decomposition's faces and the interior points of regions.

use crate::geometry::overlay::{IntPoint, IntShape};

/// Three times a point inside the shape: the centroid of the ear at the lowest
/// vertex of the outer ring, when no other vertex lies in that ear.
pub(super) fn ear_point3(shape: &IntShape) -> Option<(i64, i64)> {
    let outer = shape.first()?;
    let m = outer.len();
    if m < 3 {
        return None;
    }
    let k = (0..m).min_by_key(|&i| (outer[i].y, outer[i].x))?;
    let (u, v, w) = (outer[(k + m - 1) % m], outer[k], outer[(k + 1) % m]);
    let orient = |a: IntPoint<i32>, b: IntPoint<i32>, c: IntPoint<i32>| {
        (b.x as i128 - a.x as i128) * (c.y as i128 - a.y as i128)
            - (b.y as i128 - a.y as i128) * (c.x as i128 - a.x as i128)
    };
    let turn = orient(u, v, w);
    if turn == 0 {
        return None;
    }
    let inside = |p: IntPoint<i32>| {
        let (a, b, c) = (orient(u, v, p), orient(v, w, p), orient(w, u, p));
        if turn > 0 {
            a >= 0 && b >= 0 && c >= 0
        } else {
            a <= 0 && b <= 0 && c <= 0
        }
    };
    let blocked = shape
        .iter()
        .flatten()
        .any(|&p| p != u && p != v && p != w && inside(p));
    if blocked {
        return None;
    }
    Some((
        u.x as i64 + v.x as i64 + w.x as i64,
        u.y as i64 + v.y as i64 + w.y as i64,
    ))
}

/// Distance (in thirds of a grid step) from the point `s / 3` to the boundary of the ring.
pub(super) fn boundary_distance3(ring: &[IntPoint<i32>], s: (i64, i64)) -> f64 {
    let n = ring.len();
    let (sx, sy) = (s.0 as f64, s.1 as f64);
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let (ax, ay, bx, by) = (
                3.0 * a.x as f64,
                3.0 * a.y as f64,
                3.0 * b.x as f64,
                3.0 * b.y as f64,
            );
            let (dx, dy) = (bx - ax, by - ay);
            let len2 = dx * dx + dy * dy;
            let t = if len2 == 0.0 {
                0.0
            } else {
                (((sx - ax) * dx + (sy - ay) * dy) / len2).clamp(0.0, 1.0)
            };
            (sx - ax - t * dx).hypot(sy - ay - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Three times a point strictly inside the shape (exact integers): the centroid
/// of the shape's largest triangle.
pub(crate) fn interior_point3(shape: &IntShape) -> Option<(i64, i64)> {
    use i_triangle::int::triangulatable::IntTriangulatable;
    let tri = shape.triangulate();
    let pts = tri.points().clone();
    let idx: Vec<usize> = tri.triangle_indices::<usize>();
    let mut best: Option<(i128, (i64, i64))> = None;
    for t in idx.chunks(3) {
        let (a, b, c) = (pts[t[0]], pts[t[1]], pts[t[2]]);
        let area = ((b.x as i128 - a.x as i128) * (c.y as i128 - a.y as i128)
            - (b.y as i128 - a.y as i128) * (c.x as i128 - a.x as i128))
            .abs();
        if area > 0 && best.is_none_or(|(ba, _)| area > ba) {
            let s = (
                a.x as i64 + b.x as i64 + c.x as i64,
                a.y as i64 + b.y as i64 + c.y as i64,
            );
            best = Some((area, s));
        }
    }
    best.map(|(_, s)| s)
}

/// Three times the centroid of every triangle of the shape's triangulation,
/// largest triangles first (each strictly inside the shape).
pub(crate) fn triangle_centroids3(shape: &IntShape) -> Vec<(i64, i64)> {
    use i_triangle::int::triangulatable::IntTriangulatable;
    let tri = shape.triangulate();
    let pts = tri.points().clone();
    let idx: Vec<usize> = tri.triangle_indices::<usize>();
    let mut out: Vec<(i128, (i64, i64))> = idx
        .chunks(3)
        .filter_map(|t| {
            let (a, b, c) = (pts[t[0]], pts[t[1]], pts[t[2]]);
            let area = ((b.x as i128 - a.x as i128) * (c.y as i128 - a.y as i128)
                - (b.y as i128 - a.y as i128) * (c.x as i128 - a.x as i128))
                .abs();
            (area > 0).then(|| {
                (
                    area,
                    (
                        a.x as i64 + b.x as i64 + c.x as i64,
                        a.y as i64 + b.y as i64 + c.y as i64,
                    ),
                )
            })
        })
        .collect();
    out.sort_by_key(|a| std::cmp::Reverse(a.0));
    out.into_iter().map(|(_, s)| s).collect()
}

/// Whether the point `s / 3` lies strictly inside the convex ring (either orientation).
pub(super) fn inside_convex3(ring: &[IntPoint<i32>], s: (i64, i64)) -> bool {
    let n = ring.len();
    let mut sign = 0i32;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let (ax, ay) = (3 * a.x as i128, 3 * a.y as i128);
        let (bx, by) = (3 * b.x as i128, 3 * b.y as i128);
        let o = (bx - ax) * (s.1 as i128 - ay) - (by - ay) * (s.0 as i128 - ax);
        let sgn = o.signum() as i32;
        if sgn == 0 {
            return false;
        }
        if sign == 0 {
            sign = sgn;
        } else if sgn != sign {
            return false;
        }
    }
    true
}

/// Whether the point `s / 3` lies strictly inside the simple ring (either
/// orientation; a point on an edge is not inside): the crossings of a ray
/// to the right, in exact integers.
pub(super) fn inside_ring3(ring: &[IntPoint<i32>], s: (i64, i64)) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let (ax, ay) = (3 * a.x as i128, 3 * a.y as i128);
        let (bx, by) = (3 * b.x as i128, 3 * b.y as i128);
        let (px, py) = (s.0 as i128, s.1 as i128);
        let o = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
        let on_edge =
            o == 0 && px >= ax.min(bx) && px <= ax.max(bx) && py >= ay.min(by) && py <= ay.max(by);
        if on_edge {
            return false;
        }
        if (ay > py) != (by > py) {
            // The edge crosses the ray's line: right of the point when the
            // turn from a to b round the point has the edge's direction.
            let right = if by > ay { o > 0 } else { o < 0 };
            if right {
                inside = !inside;
            }
        }
    }
    inside
}
