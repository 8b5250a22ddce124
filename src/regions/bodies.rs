//! The conservative geometry of objects of any shape: families of objects of
//! one outline, classes (an outline at an angle, up to its symmetry), the
//! configuration-space obstacle `D(p)` of a position for a moving class (the
//! Minkowski sum of the body at rest and the mover turned back, grown by a
//! margin), the free space of a class, and the exact slides and turns of the
//! planners (stricter than the checker's by `BODY_SAFETY`).
//!
//! Every polygon here contains what it stands for: a convex piece's sum is
//! the convex hull of its vertex differences, a disc piece enters as the
//! polygon round it, and the margin is added by moving each edge outwards
//! (its corners then reach farther than the margin, never less).

use crate::geometry::clearance::{WallPieces, body_tolerance};
use crate::geometry::overlay::{self, Grid, IntRing, IntShape};
use crate::geometry::shape::{Body, Piece, Pose, Shape, pieces_gap, rotate, turn_hit};
use crate::geometry::{Point, convex_hull, ring_edges};
use crate::instance::Instance;
use std::sync::Arc;

/// How much more room than the checker's rule the planners keep between
/// objects of any shape, relative to their size: what they accept, the
/// checker accepts whatever the rounding of either computation.
pub(crate) const BODY_SAFETY: f64 = 1e-7;

/// Most convex pieces of a body in the region graph. The configuration-space
/// obstacle of a body at rest for a mover is the union of one sum per pair of
/// their pieces, and a household outline falls into tens of pieces: hundreds
/// of sums per pair of objects, minutes of unions for a table of eleven.
pub(crate) const MAX_PIECES: usize = 6;

/// `body` with at most `max` pieces: while it has more, the two pieces whose
/// convex hull adds the least area to theirs become that hull. Every hull
/// contains its pieces, so the body contains the exact one: plans made with
/// it keep farther from the others than they must (the checker tests the
/// exact pieces).
pub(crate) fn coarsened(body: Body, max: usize) -> Body {
    let area = |core: &[Point]| 0.5 * crate::geometry::ring_signed_area2(core).abs();
    let mut pieces = body.pieces;
    while pieces.len() > max.max(1) {
        let mut best: Option<(f64, usize, usize, Vec<Point>)> = None;
        for i in 0..pieces.len() {
            for j in i + 1..pieces.len() {
                let pts: Vec<Point> = pieces[i]
                    .core
                    .iter()
                    .chain(&pieces[j].core)
                    .copied()
                    .collect();
                let hull = convex_hull(&pts);
                let added = area(&hull) - area(&pieces[i].core) - area(&pieces[j].core);
                if best.as_ref().is_none_or(|b| added < b.0) {
                    best = Some((added, i, j, hull));
                }
            }
        }
        let Some((_, i, j, hull)) = best else { break };
        let r = pieces[i].r.max(pieces[j].r);
        pieces.swap_remove(j);
        pieces[i] = Piece { core: hull, r };
    }
    Body {
        pieces,
        reach: body.reach,
    }
}

/// The distinct outlines of an instance's objects, each a *family*: objects
/// of one family share positions' layers.
#[derive(Clone, Debug)]
pub(crate) struct Families {
    /// Each family's outline.
    pub(crate) shapes: Vec<Shape>,
    /// Each family's body: its exact pieces, or for an outline of more than
    /// [`MAX_PIECES`] convex pieces, hulls of groups of them (see
    /// [`coarsened`]).
    pub(crate) bodies: Vec<Body>,
    /// Each family's pieces as polygons that contain them (a disc as the
    /// polygon of `sides` sides round it), in its own frame.
    pub(crate) polygons: Vec<Vec<Vec<Point>>>,
    /// Each object's family.
    pub(crate) of_object: Vec<usize>,
}

impl Families {
    /// The families of `inst`'s objects, discs drawn with `sides` sides.
    pub(crate) fn new(inst: &Instance, sides: usize) -> Self {
        let mut shapes: Vec<Shape> = Vec::new();
        let mut of_object = Vec::with_capacity(inst.n());
        for i in 0..inst.n() {
            let s = inst.shape_of(i);
            let f = match shapes.iter().position(|t| *t == s) {
                Some(f) => f,
                None => {
                    shapes.push(s);
                    shapes.len() - 1
                }
            };
            of_object.push(f);
        }
        let bodies: Vec<Body> = shapes
            .iter()
            .map(|s| coarsened(s.body(), MAX_PIECES))
            .collect();
        let polygons = bodies
            .iter()
            .map(|b| {
                b.pieces
                    .iter()
                    .map(|p| match p.core.as_slice() {
                        [c] => crate::geometry::disc::circumscribed_polygon(*c, p.r, sides),
                        core => core.to_vec(),
                    })
                    .collect()
            })
            .collect();
        Families {
            shapes,
            bodies,
            polygons,
            of_object,
        }
    }

    /// The canonical angle of family `f` at `theta`: within `[0, period)` of
    /// its symmetry (0 for a disc).
    pub(crate) fn canonical(&self, f: usize, theta: f64) -> f64 {
        match self.shapes[f].symmetry() {
            None => 0.0,
            Some(period) => {
                let t = theta.rem_euclid(period);
                // Angles a hair below a full period are the period's start.
                if period - t <= 1e-9 * std::f64::consts::TAU {
                    0.0
                } else {
                    t
                }
            }
        }
    }

    /// Whether angles `a` and `b` give family `f` one outline.
    pub(crate) fn same_class(&self, f: usize, a: f64, b: f64) -> bool {
        crate::instance::same_angle(&self.shapes[f], a, b)
    }
}

/// What moves in one layer of objects of any shape, and what stands on each
/// position, for the exact tests.
#[derive(Clone, Debug)]
pub(crate) struct ShapedLayer {
    /// The instance's families.
    pub(crate) families: Arc<Families>,
    /// The moving family and its angle.
    pub(crate) family: usize,
    pub(crate) angle: f64,
    /// The mover's pieces at that angle (reference point at the origin).
    pub(crate) moving: Vec<Piece>,
    /// The mover's polygons at that angle (containing its pieces).
    pub(crate) moving_polygons: Vec<Vec<Point>>,
    /// The distance from the mover's reference point to its farthest point.
    pub(crate) reach: f64,
    /// Each position's family and angle.
    pub(crate) family_of: Vec<usize>,
    pub(crate) angle_of: Vec<f64>,
    /// Each position's body, placed.
    pub(crate) placed: Vec<Vec<Piece>>,
    /// The distance from each position's centre to the nearest and the
    /// farthest point of its polygon `D(p)` (0 for the nearest, unknown).
    pub(crate) spans: Vec<(f64, f64)>,
    /// Whether each position's polygon is convex.
    pub(crate) convex: Vec<bool>,
    /// The walls.
    pub(crate) walls: WallPieces,
    /// The workspace's scale (the largest object's reach), for tolerances.
    pub(crate) scale: f64,
}

impl ShapedLayer {
    /// The layer of family `family` at `angle`, over positions with these
    /// families, poses and the families' bodies.
    pub(crate) fn new(
        inst: &Instance,
        families: &Arc<Families>,
        (family, angle): (usize, f64),
        positions: &[(usize, Pose)],
    ) -> Self {
        let turn = |pieces: &[Piece]| -> Vec<Piece> {
            pieces
                .iter()
                .map(|p| p.placed(&Pose::new(Point::new(0.0, 0.0), angle)))
                .collect()
        };
        let moving = turn(&families.bodies[family].pieces);
        let moving_polygons = families.polygons[family]
            .iter()
            .map(|poly| poly.iter().map(|&v| rotate(v, angle)).collect())
            .collect();
        let mut layer = ShapedLayer {
            families: families.clone(),
            family,
            angle,
            moving,
            moving_polygons,
            reach: families.bodies[family].reach,
            family_of: Vec::new(),
            angle_of: Vec::new(),
            placed: Vec::new(),
            spans: Vec::new(),
            convex: Vec::new(),
            walls: WallPieces::new(inst.workspace.ring(), &inst.obstacles),
            scale: inst.radius,
        };
        for &(f, pose) in positions {
            layer.place(f, pose);
        }
        layer
    }

    /// Adds a position of family `f` at `pose` (its span and convexity are
    /// the caller's to add).
    pub(crate) fn place(&mut self, f: usize, pose: Pose) {
        self.family_of.push(f);
        self.angle_of.push(pose.theta);
        self.placed.push(self.families.bodies[f].placed(&pose));
    }

    /// Adds position `p` of `from` (this layer in a graph grown further) as
    /// it is there (see [`Space::push_copy`]).
    ///
    /// [`Space::push_copy`]: super::Space::push_copy
    pub(crate) fn copy_position(&mut self, from: &ShapedLayer, p: usize) {
        self.family_of.push(from.family_of[p]);
        self.angle_of.push(from.angle_of[p]);
        self.placed.push(from.placed[p].clone());
        self.spans.push(from.spans[p]);
        self.convex.push(from.convex[p]);
    }

    /// The polygons (containing the pieces) of position `p`'s body.
    pub(crate) fn polygons_at(&self, p: usize, at: Point) -> Vec<Vec<Point>> {
        let theta = self.angle_of[p];
        self.families.polygons[self.family_of[p]]
            .iter()
            .map(|poly| poly.iter().map(|&v| rotate(v, theta).plus(at)).collect())
            .collect()
    }

    /// Whether position `p` holds a body of this layer's class: its walks
    /// begin and end here.
    pub(crate) fn is_own(&self, p: usize) -> bool {
        self.family_of[p] == self.family
            && self
                .families
                .same_class(self.family, self.angle_of[p], self.angle)
    }

    /// Whether positions `p` and `q` hold one family at angles of one class.
    pub(crate) fn same_class(&self, p: usize, q: usize) -> bool {
        self.family_of[p] == self.family_of[q]
            && self
                .families
                .same_class(self.family_of[p], self.angle_of[p], self.angle_of[q])
    }

    /// The tolerance the planners keep: `BODY_SAFETY` of the scale.
    pub(crate) fn safety(&self) -> f64 {
        BODY_SAFETY * self.scale
    }

    /// The mover's pieces with its reference point at `at`.
    pub(crate) fn mover_at(&self, at: Point) -> Vec<Piece> {
        self.moving
            .iter()
            .map(|p| p.placed(&Pose::new(at, 0.0)))
            .collect()
    }

    /// Whether the mover slides from `a` to `b` clear of the walls and of
    /// the bodies on `others`, with the planners' safety.
    pub(crate) fn slide_clear(
        &self,
        a: Point,
        b: Point,
        others: impl IntoIterator<Item = usize>,
    ) -> bool {
        let sweep = crate::geometry::clearance::swept(&self.mover_at(a), b.minus(a));
        let safety = self.safety();
        if self.walls.hit(&sweep, -safety).is_some() {
            return false;
        }
        others
            .into_iter()
            .all(|q| pieces_gap(&sweep, &self.placed[q], safety + 1e-300) >= safety)
    }

    /// The positions among `candidates` whose bodies the mover turning about
    /// `q` from `from` to `to` would meet, and whether the walls let it turn
    /// at all (`None`: they do not).
    pub(crate) fn turn_meets(
        &self,
        q: Point,
        (from, to): (f64, f64),
        candidates: impl IntoIterator<Item = usize>,
    ) -> Option<Vec<usize>> {
        let body = &self.families.bodies[self.family];
        let safety = self.safety();
        let walls = self.walls.all();
        if turn_hit(&body.pieces, body.reach, q, (from, to), &[&walls], -safety).is_some() {
            return None;
        }
        let out = candidates
            .into_iter()
            .filter(|&p| {
                turn_hit(
                    &body.pieces,
                    body.reach,
                    q,
                    (from, to),
                    &[&self.placed[p]],
                    -safety,
                )
                .is_some()
            })
            .collect();
        Some(out)
    }

    /// Whether the bodies of positions `p` and `q` overlap (by more than the
    /// checker's tolerance).
    pub(crate) fn bodies_overlap(&self, p: usize, q: usize, reach_p: f64, reach_q: f64) -> bool {
        pieces_gap(&self.placed[p], &self.placed[q], 0.0) < -body_tolerance(reach_p, reach_q)
    }
}

/// Moves each edge of a convex counter-clockwise polygon outwards by `d`:
/// the polygon then contains every point within `d` of the original.
fn grown(poly: &[Point], d: f64) -> Vec<Point> {
    let m = poly.len();
    if m < 3 || d <= 0.0 {
        return poly.to_vec();
    }
    let normal = |i: usize| {
        let e = poly[(i + 1) % m].minus(poly[i]);
        let len = e.norm();
        Point::new(e.y / len, -e.x / len)
    };
    (0..m)
        .map(|i| {
            let (n0, n1) = (normal((i + m - 1) % m), normal(i));
            let s = 1.0 + n0.dot(n1);
            // Where the two moved edges meet (a very sharp corner, at most
            // a bounded distance out).
            let k = if s > 1e-6 { d / s } else { d / 1e-6 };
            poly[i].plus(n0.plus(n1).scale(k))
        })
        .collect()
}

/// The convex hull of `{a - b : a in at_rest, b in moving}` grown by `margin`:
/// where the mover's reference point may not go while the piece at rest
/// stands there.
fn sum_hull(at_rest: &[Point], moving: &[Point], margin: f64) -> Vec<Point> {
    let pts: Vec<Point> = at_rest
        .iter()
        .flat_map(|&a| moving.iter().map(move |&b| a.minus(b)))
        .collect();
    let hull = convex_hull(&pts);
    grown(&hull, margin)
}

/// `D(p)` for a body whose pieces at rest are `at_rest` (placed polygons)
/// and a mover of polygons `moving`, grown by `margin`, on the grid: one
/// ring (the outer boundary of the union of the pieces' sums; a hole in it
/// could only hold a mover interlocked with the body), and whether it is
/// convex.
pub(crate) fn obstacle_ring(
    grid: &Grid,
    at_rest: &[Vec<Point>],
    moving: &[Vec<Point>],
    margin: f64,
) -> (IntRing, bool) {
    let hulls: Vec<Vec<Point>> = at_rest
        .iter()
        .flat_map(|a| moving.iter().map(move |m| sum_hull(a, m, margin)))
        .collect();
    if hulls.len() == 1 {
        return (grid.ring(&hulls[0]), true);
    }
    let shapes: Vec<IntShape> = hulls.iter().map(|h| vec![grid.ring(h)]).collect();
    let union = overlay::union(&shapes);
    match union.as_slice() {
        [one] if !one.is_empty() => {
            let mut ring = one[0].clone();
            if overlay::ring_area2(&ring) < 0 {
                ring.reverse();
            }
            (ring, false)
        }
        // Rounding split the union (or emptied it): the hull of every piece
        // contains it.
        _ => {
            let all: Vec<Point> = hulls.into_iter().flatten().collect();
            (grid.ring(&convex_hull(&all)), true)
        }
    }
}

/// The free space of a mover of polygons `moving` (its pieces' polygons at
/// its angle, the reference point at the origin) and inner point `inner`:
/// the reference points where it lies inside the workspace and clear of the
/// obstacles, each edge and obstacle piece grown by `margin`.
pub(crate) fn free_space(
    inst: &Instance,
    grid: &Grid,
    moving: &[Vec<Point>],
    inner: Point,
    margin: f64,
) -> Vec<IntShape> {
    let ring = inst.workspace.ring();
    // The mover's inner point inside the workspace ...
    let shifted: Vec<Point> = ring.iter().map(|v| v.minus(inner)).collect();
    let subject = vec![vec![grid.ring(&shifted)]];
    // ... and no edge nor obstacle across it.
    let mut clip: Vec<IntShape> = Vec::new();
    for (a, b) in ring_edges(&ring) {
        for m in moving {
            clip.push(vec![grid.ring(&sum_hull(&[a, b], m, margin))]);
        }
    }
    for o in &inst.obstacles {
        for piece in crate::geometry::shape::convex_pieces(o) {
            for m in moving {
                clip.push(vec![grid.ring(&sum_hull(&piece, m, margin))]);
            }
        }
    }
    overlay::difference(&subject, &clip)
}

/// The distances from `c` to the nearest and farthest points of an integer
/// ring, in plane units (the nearest: 0, not looked for).
pub(crate) fn ring_span(grid: &Grid, ring: &[overlay::IntPoint<i32>], c: Point) -> (f64, f64) {
    let far = ring
        .iter()
        .map(|&v| grid.to_point(v).dist(c))
        .fold(0.0, f64::max);
    (0.0, far)
}
