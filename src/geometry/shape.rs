//! Objects of any shape: discs, ellipses, rectangles and simple polygons in
//! their own frames, placed by a pose, as unions of convex pieces; the gap
//! between two placed objects, between an object sliding along a segment and
//! one at rest, and whether an object turning in place meets one at rest.
//!
//! Every test here is exact but for curves and turns, which are approximated
//! on the safe side only:
//!
//! - an ellipse is the polygon of `ELLIPSE_SIDES` sides that contains it (the
//!   affine image of a regular polygon circumscribing the unit circle), which
//!   reaches at most `1/cos(pi/ELLIPSE_SIDES) - 1` (0.12%) beyond it; a disc
//!   stays a true disc;
//! - a polygon sliding along a segment sweeps exactly the union of the convex
//!   hulls of each convex piece and its translate;
//! - a turn is split into angle intervals until, on each, the piece at the
//!   interval's middle keeps from the other at least the farthest any of its
//!   points can stray in half the interval (`2 rho sin(w / 4)` for a point at
//!   distance `rho` from the pivot and an interval of width `w`): a turn
//!   proved clear that way is clear at every angle; one that comes within the
//!   contact tolerance without a proof is counted as touching.

use super::{Point, convex_hull, point_segment_distance, ring_signed_area2};
use serde::{Deserialize, Serialize};

/// Sides of the polygon that stands for an ellipse (it contains the ellipse).
pub const ELLIPSE_SIDES: usize = 64;

/// An object's outline in its own frame, around its reference point (the
/// origin of the frame, which a pose places and turns about).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// A disc of this radius, centred on the reference point.
    Disc(f64),
    /// An ellipse of these semi-axes, along the frame's x and y, centred.
    Ellipse([f64; 2]),
    /// A rectangle of these sides, along the frame's x and y, centred.
    Rectangle([f64; 2]),
    /// A simple polygon (either orientation, convex or not).
    Polygon(Vec<Point>),
}

impl Shape {
    /// The distance from the reference point to the outline's farthest point.
    pub fn reach(&self) -> f64 {
        match self {
            Shape::Disc(r) => *r,
            Shape::Ellipse([a, b]) => a.max(*b),
            Shape::Rectangle([w, h]) => 0.5 * w.hypot(*h),
            Shape::Polygon(ring) => ring.iter().map(|p| p.norm()).fold(0.0, f64::max),
        }
    }

    /// The area enclosed.
    pub fn area(&self) -> f64 {
        match self {
            Shape::Disc(r) => std::f64::consts::PI * r * r,
            Shape::Ellipse([a, b]) => std::f64::consts::PI * a * b,
            Shape::Rectangle([w, h]) => w * h,
            Shape::Polygon(ring) => 0.5 * ring_signed_area2(ring).abs(),
        }
    }

    /// The shape scaled by `s` about its reference point.
    pub fn scaled(&self, s: f64) -> Shape {
        match self {
            Shape::Disc(r) => Shape::Disc(r * s),
            Shape::Ellipse([a, b]) => Shape::Ellipse([a * s, b * s]),
            Shape::Rectangle([w, h]) => Shape::Rectangle([w * s, h * s]),
            Shape::Polygon(ring) => Shape::Polygon(ring.iter().map(|v| v.scale(s)).collect()),
        }
    }

    /// Whether the shape is a disc (its angle never matters).
    pub fn is_disc(&self) -> bool {
        matches!(self, Shape::Disc(_))
    }

    /// The least positive turn that maps the shape onto itself (`None` for a
    /// disc, which every turn does): half a turn for an ellipse and a
    /// rectangle, a quarter for a square, and for a polygon the least of a
    /// half, a third, a quarter and a sixth of a turn that maps its vertices
    /// onto its vertices (a full turn when none does).
    pub fn symmetry(&self) -> Option<f64> {
        use std::f64::consts::{PI, TAU};
        match self {
            Shape::Disc(_) => None,
            Shape::Ellipse([a, b]) if a == b => None,
            Shape::Ellipse(_) => Some(PI),
            Shape::Rectangle([w, h]) if w == h => Some(PI / 2.0),
            Shape::Rectangle(_) => Some(PI),
            Shape::Polygon(ring) => {
                let scale = self.reach().max(f64::MIN_POSITIVE);
                let maps = |turn: f64| {
                    ring.iter().all(|&v| {
                        let w = rotate(v, turn);
                        ring.iter().any(|&u| u.dist(w) <= 1e-9 * scale)
                    })
                };
                [6, 4, 3, 2]
                    .into_iter()
                    .map(|k| TAU / k as f64)
                    .find(|&t| maps(t))
                    .or(Some(TAU))
            }
        }
    }

    /// The angles an object at angle `from` turns to for the outline of
    /// angle `to`: the nearer one of `to`'s class (up to the symmetry), then
    /// the one reached turning the other way. A disc needs no turn.
    pub(crate) fn turn_targets(&self, from: f64, to: f64) -> [f64; 2] {
        match self.symmetry() {
            None => [from, from],
            Some(period) => {
                let d = (to - from).rem_euclid(period);
                let near = if d > 0.5 * period { d - period } else { d };
                let far = if near >= 0.0 {
                    near - period
                } else {
                    near + period
                };
                [from + near, from + far]
            }
        }
    }

    /// The outline as a polygon (counter-clockwise) that contains the shape:
    /// a disc as the regular polygon of `sides` sides round it, an ellipse as
    /// the polygon of [`ELLIPSE_SIDES`] sides round it.
    pub(crate) fn outline(&self, sides: usize) -> Vec<Point> {
        match self {
            Shape::Disc(r) => super::disc::circumscribed_polygon(Point::new(0.0, 0.0), *r, sides),
            Shape::Ellipse([a, b]) => {
                let unit =
                    super::disc::circumscribed_polygon(Point::new(0.0, 0.0), 1.0, ELLIPSE_SIDES);
                unit.iter().map(|v| Point::new(a * v.x, b * v.y)).collect()
            }
            Shape::Rectangle([w, h]) => {
                let (x, y) = (0.5 * w, 0.5 * h);
                vec![
                    Point::new(-x, -y),
                    Point::new(x, -y),
                    Point::new(x, y),
                    Point::new(-x, y),
                ]
            }
            Shape::Polygon(ring) => ccw(ring.clone()),
        }
    }

    /// The shape as convex pieces in its own frame, whose union is the shape
    /// (an ellipse: the polygon that contains it).
    pub(crate) fn body(&self) -> Body {
        let pieces = match self {
            Shape::Disc(r) => vec![Piece {
                core: vec![Point::new(0.0, 0.0)],
                r: *r,
            }],
            Shape::Polygon(ring) => convex_pieces(&ccw(ring.clone()))
                .into_iter()
                .map(|core| Piece { core, r: 0.0 })
                .collect(),
            _ => vec![Piece {
                core: self.outline(ELLIPSE_SIDES),
                r: 0.0,
            }],
        };
        Body {
            reach: self.reach(),
            pieces,
        }
    }
}

fn ccw(mut ring: Vec<Point>) -> Vec<Point> {
    if ring_signed_area2(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

/// `p` turned by `angle` about the origin.
#[inline]
pub(crate) fn rotate(p: Point, angle: f64) -> Point {
    let (s, c) = angle.sin_cos();
    Point::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// Where an object stands: its reference point and its angle (radians,
/// counter-clockwise).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose {
    /// The reference point.
    pub at: Point,
    /// The angle.
    pub theta: f64,
}

impl Pose {
    /// The pose at `at` turned by `theta`.
    pub const fn new(at: Point, theta: f64) -> Self {
        Pose { at, theta }
    }

    /// A point of the object's frame placed in the plane.
    #[inline]
    pub(crate) fn place(&self, p: Point) -> Point {
        rotate(p, self.theta).plus(self.at)
    }
}

/// A convex piece of an object: a convex polygon (counter-clockwise; one
/// point or a segment allowed) grown by a radius (a disc is a point grown
/// by its radius, a disc sliding a segment grown by it).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Piece {
    /// The convex core.
    pub(crate) core: Vec<Point>,
    /// The radius it is grown by.
    pub(crate) r: f64,
}

impl Piece {
    /// The piece placed by `pose`.
    pub(crate) fn placed(&self, pose: &Pose) -> Piece {
        Piece {
            core: self.core.iter().map(|&v| pose.place(v)).collect(),
            r: self.r,
        }
    }

    /// What the piece sweeps sliding by `d`: the convex hull of the core and
    /// its translate, grown by the same radius.
    pub(crate) fn swept(&self, d: Point) -> Piece {
        if d == Point::new(0.0, 0.0) {
            return self.clone();
        }
        let mut pts = self.core.clone();
        pts.extend(self.core.iter().map(|&v| v.plus(d)));
        Piece {
            core: convex_hull(&pts),
            r: self.r,
        }
    }

    /// The box `(min, max)` of the piece.
    pub(crate) fn bbox(&self) -> (Point, Point) {
        let (lo, hi) = super::bbox(&self.core);
        let r = Point::new(self.r, self.r);
        (lo.minus(r), hi.plus(r))
    }
}

/// An object as convex pieces in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Body {
    /// The pieces, whose union is the object.
    pub(crate) pieces: Vec<Piece>,
    /// The distance from the reference point to the farthest point.
    pub(crate) reach: f64,
}

impl Body {
    /// The pieces placed by `pose`.
    pub(crate) fn placed(&self, pose: &Pose) -> Vec<Piece> {
        self.pieces.iter().map(|p| p.placed(pose)).collect()
    }
}

/// The signed gap between two pieces: their distance when apart, less than
/// zero (minus the depth they would have to be pushed apart by along the best
/// axis of their cores) when they overlap. The interiors overlap exactly when
/// the gap is negative.
pub(crate) fn gap(a: &Piece, b: &Piece) -> f64 {
    core_gap(&a.core, &b.core) - a.r - b.r
}

/// The signed gap between two convex cores (see [`gap`]).
fn core_gap(a: &[Point], b: &[Point]) -> f64 {
    if let Some(depth) = penetration(a, b) {
        return -depth;
    }
    if a.len() == 1 && b.len() == 1 {
        return a[0].dist(b[0]);
    }
    let mut d = f64::INFINITY;
    for (p, q) in edges(a) {
        for &v in b {
            d = d.min(point_segment_distance(v, p, q));
        }
    }
    for (p, q) in edges(b) {
        for &v in a {
            d = d.min(point_segment_distance(v, p, q));
        }
    }
    d
}

/// The edges of a convex core: none for one point, the segment for two.
fn edges(core: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let m = core.len();
    let count = match m {
        0 | 1 => 0,
        2 => 1,
        _ => m,
    };
    (0..count).map(move |i| (core[i], core[(i + 1) % m]))
}

/// When the closed cores meet, how deep they overlap along the axis where
/// they overlap least (0 when they only touch); `None` when apart.
fn penetration(a: &[Point], b: &[Point]) -> Option<f64> {
    let mut least = f64::INFINITY;
    let mut axes = 0;
    for core in [a, b] {
        for (p, q) in edges(core) {
            let e = q.minus(p);
            let len = e.norm();
            if len == 0.0 {
                continue;
            }
            let n = Point::new(-e.y / len, e.x / len);
            let (alo, ahi) = project(a, n);
            let (blo, bhi) = project(b, n);
            if ahi < blo || bhi < alo {
                return None;
            }
            // How far one must move along the axis to leave the other.
            least = least.min((ahi - blo).min(bhi - alo));
            axes += 1;
        }
    }
    if axes == 0 {
        // Two points: they meet only where they coincide.
        return (a.first() == b.first()).then_some(0.0);
    }
    if a.len() <= 2 && b.len() <= 2 {
        // Two segments (or a point and a segment): the normals above show no
        // gap, but collinear ones may still be apart along their line.
        let (p, q) = (a[0], *a.last().unwrap());
        let e = q.minus(p);
        let len = e.norm();
        if len > 0.0 {
            let u = e.scale(1.0 / len);
            let (alo, ahi) = project(a, u);
            let (blo, bhi) = project(b, u);
            if ahi < blo || bhi < alo {
                return None;
            }
        }
    }
    Some(least)
}

fn project(core: &[Point], n: Point) -> (f64, f64) {
    core.iter()
        .map(|v| v.dot(n))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}

/// The least gap between any piece of `a` and any of `b`, with the pieces
/// whose boxes lie farther apart than `enough` skipped (their gap counts as
/// `enough`).
pub(crate) fn pieces_gap(a: &[Piece], b: &[Piece], enough: f64) -> f64 {
    let mut least = enough;
    for p in a {
        let (plo, phi) = p.bbox();
        for q in b {
            let (qlo, qhi) = q.bbox();
            let apart = (qlo.x - phi.x)
                .max(plo.x - qhi.x)
                .max(qlo.y - phi.y)
                .max(plo.y - qhi.y);
            if apart >= least {
                continue;
            }
            least = least.min(gap(p, q));
        }
    }
    least
}

/// Splits a simple counter-clockwise polygon into convex pieces (ear clipping,
/// then neighbouring triangles merged while the union stays convex).
pub(crate) fn convex_pieces(ring: &[Point]) -> Vec<Vec<Point>> {
    let ring = without_collinear(ring);
    if is_convex_ccw(&ring) {
        return vec![ring];
    }
    let triangles = ear_clip(&ring);
    merge_convex(triangles)
}

/// The ring without repeated vertices and without vertices on the line of
/// their neighbours.
fn without_collinear(ring: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = Vec::with_capacity(ring.len());
    for &p in ring {
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    while pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    let scale = super::bbox(&pts);
    let size = (scale.1.x - scale.0.x).max(scale.1.y - scale.0.y);
    let mut changed = true;
    while changed && pts.len() > 3 {
        changed = false;
        let m = pts.len();
        for i in 0..m {
            let (a, b, c) = (pts[(i + m - 1) % m], pts[i], pts[(i + 1) % m]);
            if b.minus(a).cross(c.minus(b)).abs() <= 1e-14 * size * size {
                pts.remove(i);
                changed = true;
                break;
            }
        }
    }
    pts
}

fn is_convex_ccw(ring: &[Point]) -> bool {
    let m = ring.len();
    (0..m).all(|i| {
        let (a, b, c) = (ring[i], ring[(i + 1) % m], ring[(i + 2) % m]);
        b.minus(a).cross(c.minus(b)) >= 0.0
    })
}

/// Triangles of a simple counter-clockwise polygon by ear clipping.
fn ear_clip(ring: &[Point]) -> Vec<Vec<Point>> {
    let mut idx: Vec<usize> = (0..ring.len()).collect();
    let mut out = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * ring.len() * ring.len() {
        guard += 1;
        let m = idx.len();
        let ear = (0..m).find(|&i| {
            let (a, b, c) = (
                ring[idx[(i + m - 1) % m]],
                ring[idx[i]],
                ring[idx[(i + 1) % m]],
            );
            if b.minus(a).cross(c.minus(b)) <= 0.0 {
                return false;
            }
            // No other vertex inside or on the triangle.
            idx.iter().all(|&k| {
                let p = ring[k];
                if p == a || p == b || p == c {
                    return true;
                }
                let (d1, d2, d3) = (
                    b.minus(a).cross(p.minus(a)),
                    c.minus(b).cross(p.minus(b)),
                    a.minus(c).cross(p.minus(c)),
                );
                !(d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0)
            })
        });
        match ear {
            Some(i) => {
                let m = idx.len();
                out.push(vec![
                    ring[idx[(i + m - 1) % m]],
                    ring[idx[i]],
                    ring[idx[(i + 1) % m]],
                ]);
                idx.remove(i);
            }
            None => break,
        }
    }
    if idx.len() >= 3 {
        // Three left (or a degenerate rest): one last piece, its hull.
        out.push(convex_hull(
            &idx.iter().map(|&k| ring[k]).collect::<Vec<_>>(),
        ));
    }
    out
}

/// Merges pieces that share an edge while the union stays convex
/// (Hertel and Mehlhorn): at most four times as many pieces as the fewest.
fn merge_convex(mut pieces: Vec<Vec<Point>>) -> Vec<Vec<Point>> {
    loop {
        let mut merged = false;
        'outer: for i in 0..pieces.len() {
            for j in i + 1..pieces.len() {
                if let Some(u) = union_if_convex(&pieces[i], &pieces[j]) {
                    pieces[i] = u;
                    pieces.swap_remove(j);
                    merged = true;
                    break 'outer;
                }
            }
        }
        if !merged {
            return pieces;
        }
    }
}

/// The union of two convex counter-clockwise polygons that share an edge
/// (walked in opposite directions), when it is convex.
fn union_if_convex(a: &[Point], b: &[Point]) -> Option<Vec<Point>> {
    let (ma, mb) = (a.len(), b.len());
    for i in 0..ma {
        let (p, q) = (a[i], a[(i + 1) % ma]);
        for j in 0..mb {
            if b[j] == q && b[(j + 1) % mb] == p {
                // a from q round to p, then b from p round to q.
                let mut u: Vec<Point> = (1..=ma).map(|k| a[(i + k) % ma]).collect();
                u.extend((2..mb).map(|k| b[(j + k) % mb]));
                let u = without_collinear(&u);
                return is_convex_ccw(&u).then_some(u);
            }
        }
    }
    None
}

/// The first of `others` (each a placed object's pieces) that an object of
/// `pieces` (in its own frame, reaching `reach` from its reference point)
/// turning about `pivot` from angle `from` to angle `to` comes closer to
/// than `-tol` (overlaps by more than the tolerance), or `None` when it keeps
/// clear of every one at every angle between. A turn is split into intervals
/// (at most `2^MAX_DEPTH`) until each is proved clear or overlapping; one
/// that never is within the tolerance counts as clear (touching).
pub(crate) fn turn_hit(
    pieces: &[Piece],
    reach: f64,
    pivot: Point,
    (from, to): (f64, f64),
    others: &[&[Piece]],
    tol: f64,
) -> Option<usize> {
    let pose = |theta: f64| Pose::new(pivot, theta);
    let pending: Vec<usize> = (0..others.len()).collect();
    turn_hit_in(pieces, reach, &pose, (from, to), others, &pending, tol, 0)
}

/// Depth of the interval splitting of a turn.
const MAX_DEPTH: u32 = 48;

#[allow(clippy::too_many_arguments)]
fn turn_hit_in(
    pieces: &[Piece],
    reach: f64,
    pose: &dyn Fn(f64) -> Pose,
    (a, b): (f64, f64),
    others: &[&[Piece]],
    pending: &[usize],
    tol: f64,
    depth: u32,
) -> Option<usize> {
    if pending.is_empty() {
        return None;
    }
    let mid = 0.5 * (a + b);
    let here: Vec<Piece> = pieces.iter().map(|p| p.placed(&pose(mid))).collect();
    // How far a point of the object can stray from where it stands at `mid`
    // within the interval.
    let stray = 2.0 * reach * (0.25 * (b - a).abs()).sin();
    // A gap of `clear_at` at `mid` keeps at least `-tol` all through the
    // interval (a point strays at most `stray`); below `-tol` it is a hit.
    // With a positive tolerance (the checker's), an interval whose stray is
    // within it is not split further.
    let clear_at = stray - tol;
    let mut open = Vec::new();
    for &k in pending.iter() {
        let g = pieces_gap(&here, others[k], clear_at + tol.abs() + f64::MIN_POSITIVE);
        if g < -tol {
            return Some(k);
        }
        if g < clear_at && stray > tol && depth < MAX_DEPTH {
            open.push(k);
        }
    }
    if open.is_empty() {
        return None;
    }
    if let Some(k) = turn_hit_in(pieces, reach, pose, (a, mid), others, &open, tol, depth + 1) {
        return Some(k);
    }
    turn_hit_in(pieces, reach, pose, (mid, b), others, &open, tol, depth + 1)
}

/// A point of the object (the centroid of its first piece's core, inside
/// that convex piece): with no wall crossing it, the object is inside the
/// workspace when this point is.
pub(crate) fn inner_point(pieces: &[Piece]) -> Point {
    let p = &pieces[0];
    p.core
        .iter()
        .fold(Point::new(0.0, 0.0), |s, &v| s.plus(v))
        .scale(1.0 / p.core.len() as f64)
}

#[cfg(test)]
mod tests;
