//! Plane geometry in floating point: points, segments, polygons, boolean
//! operations on the grid, and the collision model's clearance rule
//! (module `clearance`) that the plan checker and every planner share.
//!
//! Nothing here knows about objects, regions or planners.

pub(crate) mod clearance;
pub(crate) mod disc;
pub(crate) mod overlay;
pub mod shape;
pub(crate) mod stand;

use serde::{Deserialize, Serialize};

/// A point (or vector) of the plane.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
}

impl From<[f64; 2]> for Point {
    fn from(p: [f64; 2]) -> Self {
        Point::new(p[0], p[1])
    }
}

impl From<Point> for [f64; 2] {
    fn from(p: Point) -> Self {
        [p.x, p.y]
    }
}

impl Point {
    /// The point `(x, y)`.
    pub const fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }
    /// Vector sum.
    pub(crate) fn plus(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
    /// Vector difference.
    pub(crate) fn minus(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
    /// Scalar multiple.
    pub(crate) fn scale(self, s: f64) -> Point {
        Point::new(self.x * s, self.y * s)
    }
    /// Dot product.
    pub(crate) fn dot(self, o: Point) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z-component of the cross product.
    pub(crate) fn cross(self, o: Point) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Euclidean length.
    pub(crate) fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }
    /// Distance to `o`.
    pub(crate) fn dist(self, o: Point) -> f64 {
        self.minus(o).norm()
    }
    /// Whether both coordinates are finite.
    pub(crate) fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

/// Distance from `p` to the segment `[a, b]`.
pub(crate) fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b.minus(a);
    let len2 = ab.dot(ab);
    if len2 == 0.0 {
        return p.dist(a);
    }
    let t = (p.minus(a).dot(ab) / len2).clamp(0.0, 1.0);
    p.dist(a.plus(ab.scale(t)))
}

/// Squared distance from `p` to the segment `[a, b]` (no square root, for
/// comparisons in hot loops).
pub(crate) fn point_segment_distance_sq(p: Point, a: Point, b: Point) -> f64 {
    let ab = b.minus(a);
    let len2 = ab.dot(ab);
    let t = if len2 == 0.0 {
        0.0
    } else {
        (p.minus(a).dot(ab) / len2).clamp(0.0, 1.0)
    };
    let d = p.minus(a.plus(ab.scale(t)));
    d.dot(d)
}

/// Distance from `p` to the polyline (infinite for an empty one).
pub(crate) fn point_polyline_distance(p: Point, path: &[Point]) -> f64 {
    match path {
        [] => f64::INFINITY,
        [a] => p.dist(*a),
        _ => path
            .windows(2)
            .map(|w| point_segment_distance(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Whether the closed segments `[a, b]` and `[c, d]` intersect.
pub(crate) fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    b.minus(a).cross(c.minus(a))
}

fn on_segment(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Distance between the segments `[a, b]` and `[c, d]` (0 when they cross).
pub(crate) fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Edges of a closed polygon ring, as `(from, to)` pairs.
pub(crate) fn ring_edges(ring: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    (0..ring.len()).map(move |i| (ring[i], ring[(i + 1) % ring.len()]))
}

/// Twice the signed area of a ring (positive when counter-clockwise).
pub(crate) fn ring_signed_area2(ring: &[Point]) -> f64 {
    ring_edges(ring).map(|(a, b)| a.cross(b)).sum()
}

/// Whether `p` lies inside the ring (even-odd rule; points on the boundary may go either way).
pub(crate) fn point_in_ring(p: Point, ring: &[Point]) -> bool {
    let mut inside = false;
    for (a, b) in ring_edges(ring) {
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the boundary of the ring.
pub(crate) fn point_ring_distance(p: Point, ring: &[Point]) -> f64 {
    ring_edges(ring)
        .map(|(a, b)| point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Distance from the segment `[a, b]` to the boundary of the ring.
pub(crate) fn segment_ring_distance(a: Point, b: Point, ring: &[Point]) -> f64 {
    ring_edges(ring)
        .map(|(c, d)| segment_segment_distance(a, b, c, d))
        .fold(f64::INFINITY, f64::min)
}

/// Why a ring is not a simple polygon.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum RingDefect {
    /// Fewer than three distinct vertices, or zero area.
    Degenerate,
    /// Two non-adjacent edges meet; the indices of their first vertices.
    SelfIntersecting(usize, usize),
    /// A coordinate is NaN or infinite; the vertex index.
    NonFinite(usize),
}

/// Checks that a ring is a simple polygon with positive area.
///
/// # Complexity
/// O(m^2) in the number of vertices; rings here are small.
pub(crate) fn check_simple_ring(ring: &[Point]) -> Result<(), RingDefect> {
    if let Some(i) = ring.iter().position(|p| !p.is_finite()) {
        return Err(RingDefect::NonFinite(i));
    }
    let m = ring.len();
    let scale = bbox_extent(ring).powi(2);
    let flat = ring
        .iter()
        .all(|&p| orient(ring[0], ring[1 % m], p).abs() <= f64::EPSILON * scale);
    if m < 3 || flat {
        return Err(RingDefect::Degenerate);
    }
    for i in 0..m {
        let (a, b) = (ring[i], ring[(i + 1) % m]);
        if a == b {
            return Err(RingDefect::Degenerate);
        }
        for j in i + 1..m {
            let adjacent = j == i + 1 || (i == 0 && j == m - 1);
            let (c, d) = (ring[j], ring[(j + 1) % m]);
            if adjacent {
                // Adjacent edges may only share their common vertex: reject folds back.
                let shared = if j == i + 1 { b } else { a };
                let (u, v) = if j == i + 1 { (a, d) } else { (b, c) };
                if orient(u, shared, v) == 0.0 && u.minus(shared).dot(v.minus(shared)) > 0.0 {
                    return Err(RingDefect::SelfIntersecting(i, j));
                }
            } else if segments_intersect(a, b, c, d) {
                return Err(RingDefect::SelfIntersecting(i, j));
            }
        }
    }
    if ring_signed_area2(ring).abs() <= f64::EPSILON * scale {
        return Err(RingDefect::Degenerate);
    }
    Ok(())
}

fn bbox_extent(ring: &[Point]) -> f64 {
    let (lo, hi) = bbox(ring);
    (hi.x - lo.x).max(hi.y - lo.y)
}

/// Convex hull of a point set, counter-clockwise, without collinear points
/// (Andrew's monotone chain).
pub(crate) fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && orient(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Points bucketed by a uniform grid of square cells: the points within one
/// cell side of a place lie in its own cell and the eight around it.
#[derive(Clone, Debug)]
pub(crate) struct PointGrid {
    cell: f64,
    cells: rustc_hash::FxHashMap<(i64, i64), Vec<usize>>,
}

impl PointGrid {
    /// The grid of `points` (point `i` under index `i`) with cells of side
    /// `cell` (positive).
    pub(crate) fn new(points: impl IntoIterator<Item = Point>, cell: f64) -> Self {
        let mut grid = PointGrid {
            cell: cell.max(f64::MIN_POSITIVE),
            cells: Default::default(),
        };
        for (i, p) in points.into_iter().enumerate() {
            grid.cells.entry(grid.key(p)).or_default().push(i);
        }
        grid
    }

    fn key(&self, p: Point) -> (i64, i64) {
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    /// The points of the cells round `p`'s (every point within one cell side
    /// of `p`, and some farther), in no particular order.
    pub(crate) fn near(&self, p: Point) -> impl Iterator<Item = usize> + '_ {
        let (cx, cy) = self.key(p);
        (-1..=1).flat_map(move |dx| {
            (-1..=1).flat_map(move |dy| {
                self.cells
                    .get(&(cx + dx, cy + dy))
                    .into_iter()
                    .flatten()
                    .copied()
            })
        })
    }
}

/// Axis-aligned bounding box `(min, max)` of a non-empty point list.
pub(crate) fn bbox(points: &[Point]) -> (Point, Point) {
    let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distances() {
        let (a, b) = (Point::new(0.0, 0.0), Point::new(2.0, 0.0));
        assert_eq!(point_segment_distance(Point::new(1.0, 1.0), a, b), 1.0);
        assert_eq!(point_segment_distance(Point::new(3.0, 0.0), a, b), 1.0);
        let (c, d) = (Point::new(1.0, -1.0), Point::new(1.0, 1.0));
        assert_eq!(segment_segment_distance(a, b, c, d), 0.0);
        let (c, d) = (Point::new(0.0, 2.0), Point::new(2.0, 3.0));
        assert_eq!(segment_segment_distance(a, b, c, d), 2.0);
    }

    #[test]
    fn simple_rings() {
        let sq = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Point::new(x, y));
        assert_eq!(check_simple_ring(&sq), Ok(()));
        let bow = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(|(x, y)| Point::new(x, y));
        assert!(matches!(
            check_simple_ring(&bow),
            Err(RingDefect::SelfIntersecting(..))
        ));
        let line = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)].map(|(x, y)| Point::new(x, y));
        assert_eq!(check_simple_ring(&line), Err(RingDefect::Degenerate));
        assert!(point_in_ring(Point::new(0.5, 0.5), &sq));
        assert!(!point_in_ring(Point::new(1.5, 0.5), &sq));
    }
}
