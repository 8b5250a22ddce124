//! Boolean operations on polygons through `i_overlay`, on an integer grid.
//!
//! `i_overlay` is robust because it works on integer coordinates. [`Grid`] maps
//! the plane onto that grid; every tolerance elsewhere is expressed in grid steps
//! or in multiples of the disc radius, never as an absolute number.

use super::Point;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay::{Overlay, ShapeType};
use i_overlay::core::overlay_rule::OverlayRule;
pub use i_overlay::i_float::int::point::IntPoint;

/// A closed ring of grid points.
pub(crate) type IntRing = Vec<IntPoint<i32>>;
/// An outer ring followed by its holes (outer counter-clockwise, holes clockwise).
pub(crate) type IntShape = Vec<IntRing>;

/// An affine map from the plane to the `i32` grid.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    origin: Point,
    scale: f64,
}

impl Grid {
    /// Largest grid coordinate used; `i_overlay` accepts up to 2^30.
    const LIMIT: f64 = (1u64 << 29) as f64;

    /// A grid covering the box `lo..hi` with about `2^21` steps per `unit`
    /// (or fewer, when the box would not fit the grid otherwise).
    pub(crate) fn new(lo: Point, hi: Point, unit: f64) -> Self {
        let origin = Point::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
        let half = (0.5 * (hi.x - lo.x)).max(0.5 * (hi.y - lo.y)).max(unit);
        let scale = ((1u64 << 21) as f64 / unit).min(Self::LIMIT / half);
        Grid { origin, scale }
    }

    /// Length of one grid step in plane units.
    pub(crate) fn step(&self) -> f64 {
        1.0 / self.scale
    }

    /// The grid point nearest to `p`.
    pub(crate) fn to_int(self, p: Point) -> IntPoint<i32> {
        let x = ((p.x - self.origin.x) * self.scale).round();
        let y = ((p.y - self.origin.y) * self.scale).round();
        IntPoint::new(
            x.clamp(-Self::LIMIT, Self::LIMIT) as i32,
            y.clamp(-Self::LIMIT, Self::LIMIT) as i32,
        )
    }

    /// The plane point of a grid point.
    pub(crate) fn to_point(self, p: IntPoint<i32>) -> Point {
        Point::new(
            p.x as f64 / self.scale + self.origin.x,
            p.y as f64 / self.scale + self.origin.y,
        )
    }

    /// A ring on the grid.
    pub(crate) fn ring(&self, ring: &[Point]) -> IntRing {
        let mut out: IntRing = ring.iter().map(|&p| self.to_int(p)).collect();
        out.dedup();
        out
    }

    /// A grid ring back in the plane.
    pub(crate) fn points(&self, ring: &[IntPoint<i32>]) -> Vec<Point> {
        ring.iter().map(|&p| self.to_point(p)).collect()
    }
}

/// `subject \ clip`, both read with the non-zero rule (overlaps allowed).
pub(crate) fn difference(subject: &[IntShape], clip: &[IntShape]) -> Vec<IntShape> {
    let mut o = Overlay::new(64);
    o.add_source(subject, ShapeType::Subject);
    o.add_source(clip, ShapeType::Clip);
    o.overlay(OverlayRule::Difference, FillRule::NonZero)
}

/// `subject ∩ clip`, both read with the non-zero rule.
pub(crate) fn intersection(subject: &[IntShape], clip: &[IntShape]) -> Vec<IntShape> {
    let mut o = Overlay::new(64);
    o.add_source(subject, ShapeType::Subject);
    o.add_source(clip, ShapeType::Clip);
    o.overlay(OverlayRule::Intersect, FillRule::NonZero)
}

/// The union of the given shapes (non-zero rule).
pub(crate) fn union(shapes: &[IntShape]) -> Vec<IntShape> {
    let mut o = Overlay::new(shapes.iter().flatten().map(Vec::len).sum());
    o.add_source(shapes, ShapeType::Subject);
    o.overlay(OverlayRule::Subject, FillRule::NonZero)
}

/// Splits `shape` by the contour `cutter` into `(shape ∩ cutter, shape \ cutter)`,
/// each as its connected pieces, with one graph build for both.
pub(crate) fn split(shape: &IntShape, cutter: &[IntPoint<i32>]) -> (Vec<IntShape>, Vec<IntShape>) {
    let mut o = Overlay::new(shape.iter().map(Vec::len).sum::<usize>() + cutter.len());
    o.add_source(shape, ShapeType::Subject);
    o.add_contour(cutter, ShapeType::Clip);
    match o.build_graph_view(FillRule::NonZero) {
        None => (Vec::new(), Vec::new()),
        Some(graph) => {
            let mut buf = Default::default();
            let inside = graph.extract_shapes(OverlayRule::Intersect, &mut buf);
            let outside = graph.extract_shapes(OverlayRule::Difference, &mut buf);
            (inside, outside)
        }
    }
}

/// Twice the signed area of the triangle `a b c` (positive when
/// counter-clockwise), exact on the grid.
pub(crate) fn orient(a: IntPoint<i32>, b: IntPoint<i32>, c: IntPoint<i32>) -> i64 {
    (b.x as i64 - a.x as i64) * (c.y as i64 - a.y as i64)
        - (b.y as i64 - a.y as i64) * (c.x as i64 - a.x as i64)
}

/// Whether the closed segments `a b` and `c d` meet (touching counts),
/// exactly: [`crate::geometry::segments_intersect`] on the grid, where the
/// products of coordinates up to 2^29 need integers to stay exact.
pub(crate) fn segments_meet(
    a: IntPoint<i32>,
    b: IntPoint<i32>,
    c: IntPoint<i32>,
    d: IntPoint<i32>,
) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)) {
        return true;
    }
    let on = |p: IntPoint<i32>, q: IntPoint<i32>, x: IntPoint<i32>| {
        p.x.min(q.x) <= x.x && x.x <= p.x.max(q.x) && p.y.min(q.y) <= x.y && x.y <= p.y.max(q.y)
    };
    (d1 == 0 && on(c, d, a))
        || (d2 == 0 && on(c, d, b))
        || (d3 == 0 && on(a, b, c))
        || (d4 == 0 && on(a, b, d))
}

/// Twice the signed area of a grid ring, exactly.
pub(crate) fn ring_area2(ring: &[IntPoint<i32>]) -> i128 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.x as i128 * b.y as i128 - a.y as i128 * b.x as i128
        })
        .sum()
}

/// Twice the area of a shape (outer minus holes), exactly.
pub(crate) fn shape_area2(shape: &IntShape) -> i128 {
    shape.iter().map(|r| ring_area2(r)).sum::<i128>().abs()
}

/// Whether the grid point lies inside the shape (even-odd over all rings, exact).
pub(crate) fn shape_contains(shape: &IntShape, p: IntPoint<i32>) -> bool {
    let mut inside = false;
    for ring in shape {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if (a.y > p.y) != (b.y > p.y) {
                // p.x < a.x + (p.y - a.y) (b.x - a.x) / (b.y - a.y), in exact integers.
                let lhs = (p.x as i128 - a.x as i128) * (b.y as i128 - a.y as i128);
                let rhs = (p.y as i128 - a.y as i128) * (b.x as i128 - a.x as i128);
                let below = if b.y > a.y { lhs < rhs } else { lhs > rhs };
                if below {
                    inside = !inside;
                }
            }
        }
    }
    inside
}

/// Bounding box `(min, max)` of a shape's outer ring.
pub(crate) fn shape_bbox(shape: &IntShape) -> (IntPoint<i32>, IntPoint<i32>) {
    ring_bbox(&shape[0])
}

/// Bounding box `(min, max)` of a ring.
pub(crate) fn ring_bbox(ring: &[IntPoint<i32>]) -> (IntPoint<i32>, IntPoint<i32>) {
    let mut lo = IntPoint::new(i32::MAX, i32::MAX);
    let mut hi = IntPoint::new(i32::MIN, i32::MIN);
    for p in ring {
        lo = IntPoint::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = IntPoint::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: i32, y0: i32, s: i32) -> IntRing {
        vec![
            IntPoint::new(x0, y0),
            IntPoint::new(x0 + s, y0),
            IntPoint::new(x0 + s, y0 + s),
            IntPoint::new(x0, y0 + s),
        ]
    }

    #[test]
    fn split_halves_add_up() {
        let shape = vec![square(0, 0, 100)];
        let (inside, outside) = split(&shape, &square(50, 50, 100));
        let a_in: i128 = inside.iter().map(shape_area2).sum();
        let a_out: i128 = outside.iter().map(shape_area2).sum();
        assert_eq!(a_in, 2 * 2500);
        assert_eq!(a_out, 2 * 7500);
        assert!(shape_contains(&inside[0], IntPoint::new(75, 75)));
        assert!(!shape_contains(&outside[0], IntPoint::new(75, 75)));
    }

    #[test]
    fn grid_round_trip_is_within_half_a_step() {
        let g = Grid::new(Point::new(-3.0, 0.0), Point::new(1e6, 10.0), 1.0);
        let p = Point::new(12345.678, 3.21);
        let q = g.to_point(g.to_int(p));
        assert!(p.dist(q) <= g.step());
    }
}
