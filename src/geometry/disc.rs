//! Conservative polygons for discs.
//!
//! A disc is never a polygon. Where the region decomposition needs one, it uses
//! the regular `k`-gon that *circumscribes* the disc, so the polygon contains the
//! disc and every path that avoids the polygon also avoids the disc.

use super::Point;

/// The regular `k`-gon circumscribing the circle of radius `radius` around `centre`.
///
/// Edge `j` is tangent to the circle at angle `2 pi j / k`, so for `k` divisible by
/// four the polygon has axis-aligned edges. Vertices lie at distance
/// `radius / cos(pi / k)`, counter-clockwise.
///
/// # Panics
/// When `k < 3`.
pub(crate) fn circumscribed_polygon(centre: Point, radius: f64, k: usize) -> Vec<Point> {
    assert!(k >= 3, "a polygon needs at least three sides");
    let half = std::f64::consts::PI / k as f64;
    // Round the vertex radius up by a few ulps so rounding never cuts into the disc.
    regular_polygon(centre, radius / half.cos() * (1.0 + 4.0 * f64::EPSILON), k)
}

/// The regular `k`-gon inscribed in the circle of radius `radius` around
/// `centre` (vertices on the circle, rounded inwards by a few ulps), with the
/// same orientation as [`circumscribed_polygon`]: the polygon lies inside the
/// disc.
///
/// # Panics
/// When `k < 3`.
pub(crate) fn inscribed_polygon(centre: Point, radius: f64, k: usize) -> Vec<Point> {
    assert!(k >= 3, "a polygon needs at least three sides");
    regular_polygon(centre, radius * (1.0 - 4.0 * f64::EPSILON), k)
}

/// The regular `k`-gon with its vertices at `vertex_radius` from `centre`, at
/// the odd multiples of `pi / k` (the orientation both polygons above share).
fn regular_polygon(centre: Point, vertex_radius: f64, k: usize) -> Vec<Point> {
    UNIT_CORNERS.with(|cache| {
        let mut cache = cache.borrow_mut();
        if cache.0 != k {
            let half = std::f64::consts::PI / k as f64;
            let corners = (0..k)
                .map(|j| {
                    let a = (2 * j + 1) as f64 * half;
                    (a.cos(), a.sin())
                })
                .collect();
            *cache = (k, corners);
        }
        cache
            .1
            .iter()
            .map(|&(c, s)| Point::new(centre.x + vertex_radius * c, centre.y + vertex_radius * s))
            .collect()
    })
}

thread_local! {
    /// The cosines and sines of the corners of the last `k`-gon drawn (every
    /// disc of a decomposition has the same `k`): the same numbers as
    /// computing them for each disc, without the trigonometry.
    static UNIT_CORNERS: std::cell::RefCell<(usize, Vec<(f64, f64)>)> =
        const { std::cell::RefCell::new((0, Vec::new())) };
}

/// How far the inscribed `k`-gon falls short of the circle at its edges'
/// midpoints, relative to the radius.
pub(crate) fn undershoot(k: usize) -> f64 {
    1.0 - (std::f64::consts::PI / k as f64).cos()
}

/// How far the circumscribed `k`-gon reaches beyond the circle, relative to its radius.
pub(crate) fn overshoot(k: usize) -> f64 {
    1.0 / (std::f64::consts::PI / k as f64).cos() - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{point_in_ring, point_segment_distance, ring_edges};

    #[test]
    fn polygon_contains_the_disc() {
        for k in [3, 4, 12, 64, 257] {
            let c = Point::new(1.5, -2.0);
            let poly = circumscribed_polygon(c, 2.0, k);
            // Every edge is at distance >= radius from the centre ...
            for (a, b) in ring_edges(&poly) {
                assert!(
                    point_segment_distance(c, a, b) >= 2.0 * (1.0 - 1e-12),
                    "k = {k}"
                );
            }
            // ... and the centre is inside, so the whole disc is inside.
            assert!(point_in_ring(c, &poly));
            for i in 0..360 {
                let a = (i as f64).to_radians();
                let p = Point::new(c.x + 1.999 * a.cos(), c.y + 1.999 * a.sin());
                assert!(point_in_ring(p, &poly), "k = {k}, angle {i}");
            }
        }
    }

    #[test]
    fn inscribed_polygons_lie_inside_the_disc() {
        for k in [3, 8, 64, 1024] {
            let c = Point::new(-4.0, 7.5);
            let poly = inscribed_polygon(c, 2.0, k);
            for p in &poly {
                assert!(p.dist(c) < 2.0, "k = {k}");
            }
            // ... and reach it within the undershoot.
            for (a, b) in ring_edges(&poly) {
                let d = point_segment_distance(c, a, b);
                assert!(d >= 2.0 * (1.0 - undershoot(k)) * (1.0 - 1e-12), "k = {k}");
            }
        }
    }

    #[test]
    fn overshoot_shrinks_with_more_sides() {
        assert!(overshoot(12) > overshoot(64));
        assert!(overshoot(64) < 0.0013);
    }
}
