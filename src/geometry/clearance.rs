//! The collision model's clearance rule, in one place: when two discs
//! collide, when a disc leaves the workspace or meets an obstacle, where a
//! disc moving along a segment first breaks either, and when two points are
//! the same place.
//!
//! Two forms of one rule:
//!
//! - the **exact** form ([`segment_wall_hit`], [`segment_disc_hit`],
//!   [`discs_overlap`]): distances compared with the contact distance less a
//!   relative tolerance of [`CONTACT_TOLERANCE`], which only absorbs the
//!   rounding of the distance computation, so that touching configurations
//!   are accepted however they are written. The plan checker judges plans
//!   with it;
//! - the **planners'** form ([`Walls::leg_clear`]), for the hot loops that try
//!   thousands of segments: squared distances, and a hair stricter than the
//!   exact form ([`SQUARED_SAFETY`]), so that what it passes the exact form
//!   passes too.
//!
//! Objects of any shape (`super::shape`) follow the same rule: interiors may
//! not overlap by more than [`body_tolerance`].
//!
//! The independent judge of both is the test suite's own replay
//! (`tests/common`), which shares no code with this module.

use super::shape::{Piece, convex_pieces, inner_point, pieces_gap};
use super::{
    Point, PointGrid, point_in_ring, point_segment_distance, point_segment_distance_sq, ring_edges,
    segment_ring_distance,
};

/// Relative tolerance of every contact test: two discs of radii `ra` and
/// `rb` collide when their centres are closer than `(ra + rb) (1 -
/// CONTACT_TOLERANCE)`; a disc of radius `r` hits a wall when its centre is
/// closer than `r (1 - CONTACT_TOLERANCE)` to it.
pub(crate) const CONTACT_TOLERANCE: f64 = 1e-9;

/// How much stricter than the exact form the planners' squared tests are,
/// relative: squared distances round differently from the checker's, by far
/// less than this.
pub(crate) const SQUARED_SAFETY: f64 = 1e-12;

/// The distance below which discs of radii `ra` and `rb` collide: closer
/// centres overlap, this far or farther they at most touch.
#[inline]
pub(crate) fn contact(ra: f64, rb: f64) -> f64 {
    (ra + rb) * (1.0 - CONTACT_TOLERANCE)
}

/// The distance from a wall below which the centre of a disc of radius `r`
/// takes the disc through it.
#[inline]
pub(crate) fn wall_contact(r: f64) -> f64 {
    r * (1.0 - CONTACT_TOLERANCE)
}

/// Whether `a` and `b` are one place, on a table whose objects have size
/// `scale` (the instance's radius): closer than the contact tolerance of
/// that size. Where an object "stands at its goal" is decided by this test
/// alone, the checker's, so that nothing counts as a move that the checker
/// would count as standing still.
#[inline]
pub(crate) fn same_place(a: Point, b: Point, scale: f64) -> bool {
    a.dist(b) <= scale * CONTACT_TOLERANCE
}

/// Whether discs of radii `ra` at `a` and `rb` at `b` collide (centres closer
/// than [`contact`], touching allowed).
#[inline]
pub(crate) fn discs_overlap(a: Point, ra: f64, b: Point, rb: f64) -> bool {
    let reach = contact(ra, rb);
    // The distance is at least either coordinate's difference: most pairs of
    // a planner's tests are far apart, and this spares their square root.
    if (a.x - b.x).abs() >= reach || (a.y - b.y).abs() >= reach {
        return false;
    }
    a.dist(b) < reach
}

/// The grid of `discs` whose cells are as wide as the largest contact
/// distance between one of them and a disc of radius at most `widest_other`.
fn disc_grid(discs: &[(Point, f64)], widest_other: f64) -> PointGrid {
    let largest = discs.iter().map(|d| d.1).fold(0.0, f64::max);
    PointGrid::new(discs.iter().map(|d| d.0), largest + widest_other)
}

/// The first pair `(i, j)`, `i < j`, of colliding discs (disc `i` of radius
/// `radii[i]` at `points[i]`).
///
/// # Complexity
/// Linear in the discs for tables of bounded density (a uniform grid).
pub(crate) fn first_colliding_pair(points: &[Point], radii: &[f64]) -> Option<(usize, usize)> {
    let discs: Vec<(Point, f64)> = points.iter().copied().zip(radii.iter().copied()).collect();
    let widest = radii.iter().copied().fold(0.0, f64::max);
    let grid = disc_grid(&discs, widest);
    let mut best: Option<(usize, usize)> = None;
    for (j, &(p, rj)) in discs.iter().enumerate() {
        for i in grid.near(p) {
            if i < j
                && discs_overlap(discs[i].0, discs[i].1, p, rj)
                && best.is_none_or(|b| (i, j) < b)
            {
                best = Some((i, j));
            }
        }
    }
    best
}

/// Every pair `(a, b)` of a disc `a` of `here` and a disc `b` of `there` that
/// collide, in increasing order.
///
/// # Complexity
/// Linear in the discs and the pairs for tables of bounded density.
pub(crate) fn overlapping_pairs(
    here: &[(Point, f64)],
    there: &[(Point, f64)],
) -> Vec<(usize, usize)> {
    let widest = here.iter().map(|d| d.1).fold(0.0, f64::max);
    let grid = disc_grid(there, widest);
    let mut pairs = Vec::new();
    for (a, &(p, ra)) in here.iter().enumerate() {
        let first = pairs.len();
        pairs.extend(
            grid.near(p)
                .filter(|&b| discs_overlap(p, ra, there[b].0, there[b].1))
                .map(|b| (a, b)),
        );
        pairs[first..].sort_unstable();
    }
    pairs
}

/// How a disc moving along a segment breaks the walls, first found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum WallHit {
    /// An end of the segment lies outside the workspace.
    Outside,
    /// The disc comes within `distance` of the workspace boundary, closer
    /// than its radius.
    NearWall {
        /// Least distance of the centre to the boundary.
        distance: f64,
    },
    /// The segment starts inside obstacle `obstacle`.
    InObstacle {
        /// The obstacle.
        obstacle: usize,
    },
    /// The disc comes within `distance` of obstacle `obstacle`.
    NearObstacle {
        /// The obstacle.
        obstacle: usize,
        /// Least distance of the centre to it.
        distance: f64,
    },
}

/// Where a disc of radius `r` moving from `a` to `b` first breaks the
/// workspace (boundary `ring`) or the `obstacles`, in the exact form; `None`
/// when it stays inside and clear all along. A segment of one point is a
/// disc at rest.
pub(crate) fn segment_wall_hit(
    ring: &[Point],
    obstacles: &[Vec<Point>],
    a: Point,
    b: Point,
    r: f64,
) -> Option<WallHit> {
    let rmin = wall_contact(r);
    if !point_in_ring(a, ring) || !point_in_ring(b, ring) {
        return Some(WallHit::Outside);
    }
    let distance = segment_ring_distance(a, b, ring);
    if distance < rmin {
        return Some(WallHit::NearWall { distance });
    }
    for (obstacle, o) in obstacles.iter().enumerate() {
        if point_in_ring(a, o) {
            return Some(WallHit::InObstacle { obstacle });
        }
        let distance = segment_ring_distance(a, b, o);
        if distance < rmin {
            return Some(WallHit::NearObstacle { obstacle, distance });
        }
    }
    None
}

/// The first of `others` (index, centre, radius) that a disc of radius `r`
/// moving from `a` to `b` collides with, in the exact form, and the least
/// distance between their centres.
///
/// A centre farther than `r + rj` from the segment's box along an axis is
/// passed over before the distance is taken: it is farther than that from the
/// segment, and [`contact`] is less, so the answer is the same (a replay of a
/// thousand moves among five hundred discs makes millions of these tests).
pub(crate) fn segment_disc_hit(
    a: Point,
    b: Point,
    r: f64,
    others: impl IntoIterator<Item = (usize, Point, f64)>,
) -> Option<(usize, f64)> {
    let (lo, hi) = (
        Point::new(a.x.min(b.x), a.y.min(b.y)),
        Point::new(a.x.max(b.x), a.y.max(b.y)),
    );
    others.into_iter().find_map(|(j, q, rj)| {
        let reach = r + rj;
        if q.x + reach < lo.x || q.x - reach > hi.x || q.y + reach < lo.y || q.y - reach > hi.y {
            return None;
        }
        let d = point_segment_distance(q, a, b);
        (d < contact(r, rj)).then_some((j, d))
    })
}

/// Whether points come closer than `reach` to the segment `[a, b]`: a box test
/// (the segment's box grown by `reach`) before the squared distance, for
/// scanning many discs against one segment.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NearSegment {
    a: Point,
    b: Point,
    lo: Point,
    hi: Point,
    reach2: f64,
}

impl NearSegment {
    #[inline]
    pub(crate) fn new(a: Point, b: Point, reach: f64) -> Self {
        NearSegment {
            a,
            b,
            lo: Point::new(a.x.min(b.x) - reach, a.y.min(b.y) - reach),
            hi: Point::new(a.x.max(b.x) + reach, a.y.max(b.y) + reach),
            reach2: reach * reach,
        }
    }

    /// Whether `c` is closer than `within` (at most the `reach` the segment
    /// was made with) to the segment.
    #[inline]
    pub(crate) fn near_within(&self, c: Point, within: f64) -> bool {
        debug_assert!(within <= self.reach2.sqrt() * (1.0 + 1e-12));
        self.in_box(c) && point_segment_distance_sq(c, self.a, self.b) < within * within
    }

    /// Whether `c` lies inside the segment's box grown by `reach`.
    #[inline]
    fn in_box(&self, c: Point) -> bool {
        c.x > self.lo.x && c.x < self.hi.x && c.y > self.lo.y && c.y < self.hi.y
    }
}

/// The workspace boundary and the obstacles, as the planners' form of the
/// rule tests them.
#[derive(Clone, Debug)]
pub(crate) struct Walls {
    /// The workspace boundary, then each obstacle.
    pub(crate) rings: Vec<Vec<Point>>,
    /// Whether the walls are one convex polygon (no obstacle): then a segment
    /// whose ends keep `r` from the walls keeps it all along.
    convex_room: bool,
}

/// One end of a segment and where it lies among the walls: the part of
/// [`Walls::leg_clear`]'s test that does not depend on the other end.
#[derive(Clone, Copy, Debug)]
pub(crate) struct End {
    p: Point,
    /// Inside the workspace's outer ring.
    in_room: bool,
    /// At least `r` from every edge of the outer ring.
    deep: bool,
    /// Inside an obstacle.
    in_obstacle: bool,
}

impl End {
    /// The point itself.
    pub(crate) fn point(&self) -> Point {
        self.p
    }
}

impl Walls {
    /// The walls of a workspace with boundary `ring` and `obstacles`.
    pub(crate) fn new(ring: Vec<Point>, obstacles: &[Vec<Point>]) -> Self {
        let convex_room = obstacles.is_empty() && is_convex(&ring);
        let mut rings = vec![ring];
        rings.extend(obstacles.iter().cloned());
        Walls { rings, convex_room }
    }

    /// The workspace boundary.
    pub(crate) fn outer(&self) -> &[Point] {
        &self.rings[0]
    }

    /// The obstacles.
    pub(crate) fn obstacles(&self) -> &[Vec<Point>] {
        &self.rings[1..]
    }

    /// What [`Walls::leg_clear`] needs to know of one end of a segment for a
    /// disc of radius `r`, found once for a search that tries many segments
    /// between the same points.
    pub(crate) fn end(&self, p: Point, r: f64) -> End {
        let outer = self.outer();
        // Squared distances to the edges: this runs for every corner a
        // detour tries.
        let keep2 = (wall_contact(r) * (1.0 + SQUARED_SAFETY)).powi(2);
        End {
            p,
            in_room: point_in_ring(p, outer),
            deep: ring_edges(outer).all(|(e0, e1)| point_segment_distance_sq(p, e0, e1) >= keep2),
            in_obstacle: self.obstacles().iter().any(|o| point_in_ring(p, o)),
        }
    }

    /// Whether a disc of radius `r` slides from `a` to `b` (their walls' part
    /// found by [`Walls::end`]) clear of the walls and of `others` (each
    /// disc's centre and radius, none larger than `largest`), in the
    /// planners' form.
    pub(crate) fn leg_clear(
        &self,
        a: End,
        b: End,
        r: f64,
        largest: f64,
        others: impl IntoIterator<Item = (Point, f64)>,
    ) -> bool {
        let rmin = wall_contact(r);
        if !a.in_room || !b.in_room || a.in_obstacle {
            return false;
        }
        // In a convex room the points that keep `r` from the walls form a
        // convex set: two ends well inside it keep the segment inside. Ends
        // near the walls get the exact test of the whole segment.
        let fast = self.convex_room && a.deep && b.deep;
        if !fast && segment_ring_distance(a.p, b.p, self.outer()) < rmin {
            return false;
        }
        if self
            .obstacles()
            .iter()
            .any(|o| segment_ring_distance(a.p, b.p, o) < rmin)
        {
            return false;
        }
        // Discs outside the segment's box grown by the widest contact are
        // far enough.
        let dmin = |rj: f64| contact(r, rj) * (1.0 + SQUARED_SAFETY);
        let segment = NearSegment::new(a.p, b.p, dmin(largest));
        !others
            .into_iter()
            .any(|(c, rj)| segment.near_within(c, dmin(rj)))
    }
}

/// The tolerance of a contact between objects reaching `ra` and `rb` from
/// their reference points: interiors that overlap by less than this only
/// touch (the contact rule of discs, [`contact`], for objects of any shape).
#[inline]
pub(crate) fn body_tolerance(ra: f64, rb: f64) -> f64 {
    (ra + rb) * CONTACT_TOLERANCE
}

/// The workspace boundary's edges and the obstacles' convex pieces, as the
/// tests of objects of any shape take them.
#[derive(Clone, Debug)]
pub(crate) struct WallPieces {
    /// The workspace boundary.
    pub(crate) ring: Vec<Point>,
    /// Its edges, as segments.
    pub(crate) edges: Vec<Piece>,
    /// Each obstacle's convex pieces.
    pub(crate) obstacles: Vec<Vec<Piece>>,
}

impl WallPieces {
    /// The walls of a workspace of boundary `ring` with `obstacles` (simple
    /// counter-clockwise polygons).
    pub(crate) fn new(ring: Vec<Point>, obstacles: &[Vec<Point>]) -> Self {
        let edges = ring_edges(&ring)
            .map(|(a, b)| Piece {
                core: vec![a, b],
                r: 0.0,
            })
            .collect();
        let obstacles = obstacles
            .iter()
            .map(|o| {
                convex_pieces(o)
                    .into_iter()
                    .map(|core| Piece { core, r: 0.0 })
                    .collect()
            })
            .collect();
        WallPieces {
            ring,
            edges,
            obstacles,
        }
    }

    /// How an object of `pieces` (placed, or sweeping its way) breaks the
    /// walls, first found: a point of it outside the workspace, a boundary
    /// edge or an obstacle overlapping it by more than `tol`.
    pub(crate) fn hit(&self, pieces: &[Piece], tol: f64) -> Option<WallHit> {
        if !point_in_ring(inner_point(pieces), &self.ring) {
            return Some(WallHit::Outside);
        }
        let edges = pieces_gap(pieces, &self.edges, f64::INFINITY);
        if edges < -tol {
            return Some(WallHit::NearWall { distance: edges });
        }
        for (obstacle, o) in self.obstacles.iter().enumerate() {
            let g = pieces_gap(pieces, o, f64::INFINITY);
            if g < -tol {
                return Some(WallHit::NearObstacle {
                    obstacle,
                    distance: g,
                });
            }
        }
        None
    }

    /// Every wall as one list of pieces: the edges, then the obstacles'.
    pub(crate) fn all(&self) -> Vec<Piece> {
        let mut out = self.edges.clone();
        out.extend(self.obstacles.iter().flatten().cloned());
        out
    }
}

/// What an object of `pieces` (placed at the start of the slide) sweeps
/// sliding by `d`.
pub(crate) fn swept(pieces: &[Piece], d: Point) -> Vec<Piece> {
    pieces.iter().map(|p| p.swept(d)).collect()
}

/// Whether a ring turns the same way at every corner (collinear corners
/// allowed).
fn is_convex(ring: &[Point]) -> bool {
    let m = ring.len();
    let turn = |k: usize| {
        let (a, b, c) = (ring[k], ring[(k + 1) % m], ring[(k + 2) % m]);
        b.minus(a).cross(c.minus(b))
    };
    (0..m).all(|k| turn(k) >= 0.0) || (0..m).all(|k| turn(k) <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Touching discs are clear in both forms; a hair closer collides in
    /// both; the planners' form never passes what the exact one rejects.
    fn leg(walls: &Walls, a: Point, b: Point, others: &[(Point, f64)]) -> bool {
        walls.leg_clear(
            walls.end(a, 1.0),
            walls.end(b, 1.0),
            1.0,
            1.0,
            others.iter().copied(),
        )
    }

    #[test]
    fn both_forms_agree_on_contact_and_the_planners_form_is_stricter() {
        let walls = Walls::new(
            vec![
                Point::new(0.0, 0.0),
                Point::new(10.0, 0.0),
                Point::new(10.0, 4.0),
                Point::new(0.0, 4.0),
            ],
            &[],
        );
        let (a, b) = (Point::new(1.0, 1.0), Point::new(9.0, 1.0));
        for (gap, clear) in [(2.0, true), (2.0 - 1e-6, false), (2.5, true)] {
            let other = Point::new(5.0, 1.0 + gap);
            let exact = segment_disc_hit(a, b, 1.0, [(0, other, 1.0)]).is_none();
            let fast = leg(&walls, a, b, &[(other, 1.0)]);
            assert_eq!(exact, clear, "gap {gap}");
            assert!(!fast || exact, "gap {gap}");
        }
        // Touching the floor is allowed; a hair lower leaves through it.
        let ring = walls.outer().to_vec();
        assert_eq!(segment_wall_hit(&ring, &[], a, b, 1.0), None);
        let low = Point::new(1.0, 1.0 - 1e-6);
        assert!(matches!(
            segment_wall_hit(&ring, &[], low, b, 1.0),
            Some(WallHit::NearWall { .. })
        ));
        assert!(!leg(&walls, low, b, &[]));
    }

    /// The grid finds the same pairs as the quadratic scan.
    #[test]
    fn the_grid_finds_every_overlapping_pair() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let disc = |rng: &mut rand_chacha::ChaCha8Rng| {
            (
                Point::new(rng.random_range(0.0..30.0), rng.random_range(0.0..30.0)),
                rng.random_range(0.3..1.5),
            )
        };
        let here: Vec<(Point, f64)> = (0..200).map(|_| disc(&mut rng)).collect();
        let there: Vec<(Point, f64)> = (0..150).map(|_| disc(&mut rng)).collect();
        let mut slow = Vec::new();
        for (a, &(p, ra)) in here.iter().enumerate() {
            for (b, &(q, rb)) in there.iter().enumerate() {
                if discs_overlap(p, ra, q, rb) {
                    slow.push((a, b));
                }
            }
        }
        assert!(slow.len() > 50);
        assert_eq!(overlapping_pairs(&here, &there), slow);
        let points: Vec<Point> = here.iter().map(|d| d.0).collect();
        let radii: Vec<f64> = here.iter().map(|d| d.1).collect();
        let first = (0..here.len())
            .flat_map(|j| (0..j).map(move |i| (i, j)))
            .filter(|&(i, j)| discs_overlap(points[i], radii[i], points[j], radii[j]))
            .min();
        assert_eq!(first_colliding_pair(&points, &radii), first);
    }

    /// The box test before the distance changes no answer: random segments
    /// among random discs, many of them just at or just inside contact.
    #[test]
    fn a_segment_hits_the_disc_the_distance_says_it_hits() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut hits = 0;
        for _ in 0..20_000 {
            let a = Point::new(rng.random_range(0.0..10.0), rng.random_range(0.0..10.0));
            let b = Point::new(rng.random_range(0.0..10.0), rng.random_range(0.0..10.0));
            let (r, rj) = (rng.random_range(0.2..1.5), rng.random_range(0.2..1.5));
            // A centre at a distance about r + rj from a point of the segment,
            // in any direction: near the box's edge as often as not.
            let t = rng.random_range(0.0..=1.0);
            let angle = rng.random_range(0.0..std::f64::consts::TAU);
            let d = (r + rj) * rng.random_range(0.999_999_999..1.000_000_001);
            let q = Point::new(
                a.x + t * (b.x - a.x) + d * angle.cos(),
                a.y + t * (b.y - a.y) + d * angle.sin(),
            );
            let expected = point_segment_distance(q, a, b) < contact(r, rj);
            let got = segment_disc_hit(a, b, r, [(0, q, rj)]).is_some();
            assert_eq!(got, expected, "{a:?} {b:?} {q:?} {r} {rj}");
            hits += usize::from(got);
        }
        assert!(hits > 1_000, "{hits}");
    }

    #[test]
    fn one_place_is_one_within_the_tolerance() {
        let p = Point::new(3.0, 4.0);
        assert!(same_place(p, Point::new(3.0 + 1e-10, 4.0), 1.0));
        assert!(!same_place(p, Point::new(3.0 + 1e-8, 4.0), 1.0));
    }
}
