//! Exact paths: a polyline for the moving centre, found as a shortest path in
//! the conservative free space left by the occupied positions, then checked
//! with exact distances (not with the polygons that found it).

use super::space::Space;
use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::overlay::{self, IntPoint, IntShape};
use crate::instance::PositionId;
use i_triangle::int::triangulatable::IntTriangulatable;
use std::collections::BinaryHeap;

/// Why no exact path could be produced.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub(crate) enum RealizeError {
    /// The source or target anchor is not in the free space left by the occupied positions.
    #[error("position {0} is not in the free space")]
    Blocked(PositionId),
    /// The two anchors lie in different connected pieces of the free space.
    #[error("positions {0} and {1} are not connected")]
    Disconnected(PositionId, PositionId),
    /// A polyline was found but failed the exact check (a rounding defect).
    #[error("the path found from {0} to {1} fails the exact clearance check")]
    Unverified(PositionId, PositionId),
}

/// A polyline for a disc moving from position `from` to position `to` while the
/// positions in `occupied` hold other discs. The polyline starts exactly at the
/// centre of `from`, ends exactly at the centre of `to`, and keeps at least `2r`
/// from every occupied centre and `r` from every wall, checked exactly.
///
/// # Errors
/// [`RealizeError`] when the free space does not join the two positions.
pub(crate) fn realize(
    space: &Space,
    from: PositionId,
    to: PositionId,
    occupied: &PosSet,
) -> Result<Vec<Point>, RealizeError> {
    let (src, dst) = (space.centres[from], space.centres[to]);
    let others: Vec<Point> = occupied.iter().map(|q| space.centres[q]).collect();
    if from == to || src == dst {
        return Ok(vec![src, dst]);
    }
    let (a_src, a_dst) = (space.anchors[from], space.anchors[to]);
    // Only discs that could touch the bounding box of the free piece matter; all
    // occupied discs are subtracted (cheap next to the triangulation).
    let clip: Vec<IntShape> = occupied
        .iter()
        .map(|q| vec![space.discs[q].clone()])
        .collect();
    let free = if clip.is_empty() {
        space.free.clone()
    } else {
        overlay::difference(&space.free, &clip)
    };
    let (is, it) = (space.grid.to_int(a_src), space.grid.to_int(a_dst));
    let piece = free
        .iter()
        .find(|s| overlay::shape_contains(s, is))
        .ok_or(RealizeError::Blocked(from))?;
    if !overlay::shape_contains(piece, it) {
        return Err(if free.iter().any(|s| overlay::shape_contains(s, it)) {
            RealizeError::Disconnected(from, to)
        } else {
            RealizeError::Blocked(to)
        });
    }
    let middle =
        shortest_path(space, piece, a_src, a_dst).ok_or(RealizeError::Disconnected(from, to))?;
    let mut path = Vec::with_capacity(middle.len() + 2);
    path.push(src);
    for p in middle {
        if path.last() != Some(&p) {
            path.push(p);
        }
    }
    if path.last() != Some(&dst) {
        path.push(dst);
    }
    if path
        .windows(2)
        .all(|w| space.segment_clear(w[0], w[1], others.iter().copied()))
    {
        Ok(path)
    } else {
        Err(RealizeError::Unverified(from, to))
    }
}

/// The shortest path from `a` to `b` inside `piece` (a polygon with holes):
/// triangulate, find a triangle corridor with A*, pull the string through it.
fn shortest_path(space: &Space, piece: &IntShape, a: Point, b: Point) -> Option<Vec<Point>> {
    let tri = piece.triangulate();
    let pts: Vec<IntPoint<i32>> = tri.points().clone();
    let idx: Vec<usize> = tri.triangle_indices::<usize>();
    let nbr = tri.triangle_neighbors();
    let m = idx.len() / 3;
    let corner = |t: usize, k: usize| pts[idx[3 * t + k]];
    let (ia, ib) = (space.grid.to_int(a), space.grid.to_int(b));
    let contains = |t: usize, p: IntPoint<i32>| {
        let o = |u: IntPoint<i32>, v: IntPoint<i32>| {
            (v.x as i64 - u.x as i64) * (p.y as i64 - u.y as i64)
                - (v.y as i64 - u.y as i64) * (p.x as i64 - u.x as i64)
        };
        let (x, y, z) = (corner(t, 0), corner(t, 1), corner(t, 2));
        let (d0, d1, d2) = (o(x, y), o(y, z), o(z, x));
        (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0)
    };
    let ta = (0..m).find(|&t| contains(t, ia))?;
    let tb = (0..m).find(|&t| contains(t, ib))?;
    let centroid = |t: usize| {
        let (x, y, z) = (
            space.grid.to_point(corner(t, 0)),
            space.grid.to_point(corner(t, 1)),
            space.grid.to_point(corner(t, 2)),
        );
        x.plus(y).plus(z).scale(1.0 / 3.0)
    };
    // A* over triangles, edge cost = distance between centroids.
    let goal_c = b;
    let mut g = vec![f64::INFINITY; m];
    let mut parent = vec![usize::MAX; m];
    let mut heap = BinaryHeap::new();
    g[ta] = 0.0;
    heap.push(HeapItem(-(centroid(ta).dist(goal_c)), ta));
    while let Some(HeapItem(_, t)) = heap.pop() {
        if t == tb {
            break;
        }
        for &nb in &nbr[t] {
            if nb >= m {
                continue;
            }
            let ng = g[t] + centroid(t).dist(centroid(nb));
            if ng < g[nb] {
                g[nb] = ng;
                parent[nb] = t;
                heap.push(HeapItem(-(ng + centroid(nb).dist(goal_c)), nb));
            }
        }
    }
    if !g[tb].is_finite() {
        return None;
    }
    let mut chain = vec![tb];
    while *chain.last().unwrap() != ta {
        chain.push(parent[*chain.last().unwrap()]);
    }
    chain.reverse();
    // Portals (left, right) seen when walking from one triangle into the next.
    let mut portals: Vec<(Point, Point)> = vec![(a, a)];
    for w in chain.windows(2) {
        let (t, u) = (w[0], w[1]);
        let shared: Vec<usize> = (0..3)
            .map(|k| idx[3 * t + k])
            .filter(|v| (0..3).any(|k| idx[3 * u + k] == *v))
            .collect();
        if shared.len() != 2 {
            return None;
        }
        let (p, q) = (
            space.grid.to_point(pts[shared[0]]),
            space.grid.to_point(pts[shared[1]]),
        );
        let c = centroid(t);
        let mid = p.plus(q).scale(0.5);
        let dir = mid.minus(c);
        if dir.cross(p.minus(c)) > 0.0 {
            portals.push((p, q));
        } else {
            portals.push((q, p));
        }
    }
    portals.push((b, b));
    Some(funnel(&portals))
}

struct HeapItem(f64, usize);
impl PartialEq for HeapItem {
    fn eq(&self, o: &Self) -> bool {
        self.0 == o.0
    }
}
impl Eq for HeapItem {}
impl PartialOrd for HeapItem {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for HeapItem {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then(self.1.cmp(&o.1))
    }
}

/// The string-pulling ("simple stupid funnel") algorithm over portals given as
/// (left, right) pairs, the first and last being the degenerate start and end.
fn funnel(portals: &[(Point, Point)]) -> Vec<Point> {
    // cross((b - a), (c - a)) > 0 when c is to the left of a -> b.
    let area = |a: Point, b: Point, c: Point| b.minus(a).cross(c.minus(a));
    let mut path = vec![portals[0].0];
    let (mut apex, mut left, mut right) = (portals[0].0, portals[0].0, portals[0].1);
    let (mut left_i, mut right_i) = (0usize, 0usize);
    let mut i = 1;
    while i < portals.len() {
        let (l, r) = portals[i];
        // Tighten the right side: r must not be left of the left side.
        if area(apex, right, r) >= 0.0 {
            if apex == right || area(apex, left, r) < 0.0 {
                right = r;
                right_i = i;
            } else {
                path.push(left);
                apex = left;
                right = apex;
                right_i = left_i;
                i = left_i + 1;
                continue;
            }
        }
        if area(apex, left, l) <= 0.0 {
            if apex == left || area(apex, right, l) > 0.0 {
                left = l;
                left_i = i;
            } else {
                path.push(right);
                apex = right;
                left = apex;
                left_i = right_i;
                i = right_i + 1;
                continue;
            }
        }
        i += 1;
    }
    let end = portals[portals.len() - 1].0;
    if path.last() != Some(&end) {
        path.push(end);
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn funnel_goes_around_a_corner() {
        // An L-shaped corridor: start bottom-left going right, then up.
        // Portals (left, right) along the way; the path must bend at the inner corner (2, 1).
        let p = |x: f64, y: f64| Point::new(x, y);
        let portals = vec![
            (p(0.5, 0.5), p(0.5, 0.5)),
            (p(1.0, 1.0), p(1.0, 0.0)),
            (p(2.0, 1.0), p(2.0, 0.0)),
            (p(2.0, 1.0), p(3.0, 0.0)),
            (p(2.0, 1.0), p(3.0, 1.0)),
            (p(2.0, 2.0), p(3.0, 2.0)),
            (p(2.5, 3.0), p(2.5, 3.0)),
        ];
        let path = funnel(&portals);
        assert_eq!(path, vec![p(0.5, 0.5), p(2.0, 1.0), p(2.5, 3.0)]);
    }
}
