//! The conservative geometry of one instance on the integer grid: the free
//! space of a disc centre, the polygon `D(p)` of every position, and each
//! position's anchor (the point where walks and paths of that position start).

use super::bodies::ShapedLayer;
use crate::geometry::clearance::{End, Walls, discs_overlap};
use crate::geometry::disc::{circumscribed_polygon, inscribed_polygon, overshoot, undershoot};
use crate::geometry::overlay::{self, Grid, IntRing, IntShape};
use crate::geometry::{Point, convex_hull, ring_edges};
use crate::instance::{Instance, PositionId, Workspace};

/// Settings of the decomposition. Every length is relative to the radius `r`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RegionSettings {
    /// Sides of the polygon that stands for each disc. The polygon circumscribes
    /// the disc, so more sides lose less free space (the `k`-gon reaches
    /// `1/cos(pi/k) - 1` beyond the circle: 0.12% at 64) and cost more time.
    pub segments: usize,
    /// Extra clearance added to every disc and wall, relative to `r`, so that
    /// grid rounding never brings a path closer than `2r` to a disc or `r` to a wall.
    /// At least 16 grid steps are used whatever this says.
    pub margin: f64,
    /// Regions smaller than this (relative to `r^2`) are rounding slivers and dropped.
    pub min_area: f64,
    /// Boundary pieces shorter than this (relative to `r`) do not make two
    /// regions adjacent: regions meeting at a point (or nearly) are not joined.
    pub min_shared: f64,
    /// The floor of proofs, relative to `2r`: a monotone search that fails is
    /// checked on the outer decomposition, with more sides while the two
    /// disagree, until the passages they could disagree about are narrower than
    /// this; past it the instance is undecided (`exhausted`).
    pub proof_tolerance: f64,
}

/// Most sides the refinement of proofs goes to, whatever the tolerance asks:
/// the decomposition's cost grows with them.
const MAX_PROOF_SIDES: usize = 16_384;
/// The first outer check of a proof uses this many times fewer sides than the
/// inner decomposition (16 for the default 64).
const COARSE_FACTOR: usize = 4;

impl RegionSettings {
    /// The sides of each refinement level of a proof: these settings' own,
    /// then four times as many per level, up to the first whose disagreement
    /// band (the inner polygons' overshoot and margin plus the outer ones'
    /// undershoot) is below [`RegionSettings::proof_tolerance`].
    pub(crate) fn proof_levels(&self) -> Vec<usize> {
        let band = |k: usize| overshoot(k) + undershoot(k) + self.margin / 2.0;
        let mut k = sides(*self);
        let mut out = vec![k];
        while band(k) > self.proof_tolerance && k < MAX_PROOF_SIDES {
            k *= 4;
            out.push(k);
        }
        out
    }

    /// Sides of the coarse outer decomposition that the first outer check of
    /// a proof (and the in-plane lower bound) uses.
    pub(crate) fn coarse_proof_segments(&self) -> usize {
        (sides(*self) / COARSE_FACTOR).max(MIN_SIDES)
    }
}

impl Default for RegionSettings {
    fn default() -> Self {
        RegionSettings {
            segments: 64,
            margin: 1e-5,
            min_area: 1e-8,
            min_shared: 1e-5,
            proof_tolerance: 1e-5,
        }
    }
}

/// Which side of the true geometry a decomposition stays on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub(crate) enum Bound {
    /// Polygons containing the discs and a free space inside the true one:
    /// every walk is a real way (for plans).
    Inner,
    /// Polygons inside the discs and a free space containing the true one:
    /// where it has no walk, no real way exists (for proofs).
    Outer,
}

/// Grid steps the outer decomposition keeps inside the discs and outside the
/// free space, so that rounding its polygons to the grid never crosses the
/// true boundary.
const OUTER_STEPS: f64 = 4.0;

/// Fewest sides a disc polygon is given whatever the settings say: below it
/// the polygons' overshoot (or undershoot) grows past a tenth of the radius.
pub(crate) const MIN_SIDES: usize = 8;

/// Grid steps of rounding between a disc polygon as built and as it lies on
/// the grid, allowed for when a point must stay clear of a polygon.
pub(super) const ROUNDING_STEPS: f64 = 4.0;

/// Sides of the disc polygons under `settings`.
pub(super) fn sides(settings: RegionSettings) -> usize {
    settings.segments.max(MIN_SIDES)
}

/// How far (relative to `r`) an anchor may lie from its position: enough to
/// leave the polygons of tangent neighbours (whose overshoot is far smaller),
/// small enough that the short straight move to the anchor stays clear of every
/// disc that does not already touch the position.
pub(super) const ANCHOR_REACH: f64 = 0.35;

/// The conservative geometry of an instance, shared by the decomposition and the path realiser.
#[derive(Clone, Debug)]
pub(crate) struct Space {
    /// The radius of the disc that moves in this space (one layer of the
    /// region graph per radius of an object).
    pub(crate) radius: f64,
    /// The radius of the disc at each position (its object's).
    pub(crate) radii: Vec<f64>,
    /// The grid every polygon lives on.
    pub(crate) grid: Grid,
    /// The settings used.
    pub(crate) settings: RegionSettings,
    /// Which side of the true geometry this decomposition stays on.
    pub(crate) bound: Bound,
    /// Clearance margin actually used, in plane units.
    pub(crate) margin: f64,
    /// Free space of a disc centre: the workspace shrunk by `r` minus obstacles grown by `r`.
    pub(crate) free: Vec<IntShape>,
    /// Centre of each position.
    pub(crate) centres: Vec<Point>,
    /// `D(p)` of each position: for the inner bound a polygon containing the
    /// open disc of radius `r + r_p` (`2r` for equal discs), where the moving
    /// disc's centre may not go while `p` is occupied; for the outer one a
    /// polygon inside it.
    pub(crate) discs: Vec<IntRing>,
    /// Where walks and paths of each position begin: the position itself, or a
    /// point very close to it where the decomposition sees it free.
    pub(crate) anchors: Vec<Point>,
    /// The workspace boundary and the obstacles, for exact clearance checks.
    pub(crate) walls: Walls,
    /// Number of objects (positions `0..n` are starts, `n..2n` goals).
    pub(crate) n: usize,
    /// The radius each position's polygon is built on: for the inner bound
    /// its inradius, `r + r_p` plus the margin; for the outer one its
    /// circumradius, `r + r_p` less a few grid steps.
    pub(crate) disc_radii: Vec<f64>,
    /// The largest of [`Space::disc_radii`] (or of what a position of the
    /// largest radius would get).
    pub(crate) disc_radius: f64,
    /// What the polygon radius adds to (inner) or takes from (outer) `r + r_p`.
    pub(super) pad: f64,
    /// The largest radius of a disc at rest (the instance's).
    pub(super) largest: f64,
    /// This space's index among the layers of its region graph.
    pub(crate) layer: usize,
    /// For objects of any shape: what moves in this layer and what stands
    /// on each position (`None`: discs, as every field above says).
    pub(crate) shaped: Option<Box<ShapedLayer>>,
}

impl Space {
    /// The geometry for a moving disc of radius `moving` among discs of
    /// radius `radii[p]` at `centres[p]`: one layer of a region graph of
    /// discs of different sizes. Positions whose radius is not `moving` are
    /// obstacles only (their anchors are their centres, never used).
    pub(crate) fn layer(
        inst: &Instance,
        centres: &[Point],
        radii: &[f64],
        moving: f64,
        settings: RegionSettings,
        bound: Bound,
    ) -> Self {
        debug_assert_eq!(centres.len(), radii.len());
        let r = moving;
        let ring = inst.workspace.ring();
        let (lo, hi) = crate::geometry::bbox(&ring);
        // One grid for every layer: the instance's (largest) radius sets it.
        let unit = inst.radius;
        let pad = Point::new(3.0 * unit, 3.0 * unit);
        let grid = Grid::new(lo.minus(pad), hi.plus(pad), unit);
        let k = sides(settings);
        // The outer side may drop nothing: no sliver (it holds true free
        // space) and no short shared boundary (a true way may cross it).
        let settings = match bound {
            Bound::Inner => settings,
            Bound::Outer => RegionSettings {
                min_area: 0.0,
                min_shared: 0.0,
                ..settings
            },
        };
        let (margin, free, pad) = match bound {
            Bound::Inner => {
                let margin = (settings.margin * r).max(16.0 * grid.step());
                let free = free_space(inst, &grid, r + margin, k, Bound::Inner);
                (margin, free, margin)
            }
            Bound::Outer => {
                let inside = OUTER_STEPS * grid.step();
                let free = free_space(inst, &grid, r - inside, k, Bound::Outer);
                (0.0, free, -inside)
            }
        };
        let disc_radii: Vec<f64> = radii.iter().map(|&rp| (r + rp) + pad).collect();
        let largest = radii.iter().copied().fold(inst.radius, f64::max);
        let disc_radius = (r + largest) + pad;
        let discs = centres
            .iter()
            .zip(&disc_radii)
            .map(|(&c, &d)| grid.ring(&disc_polygon(bound, c, d, k)))
            .collect();
        let walls = Walls::new(ring, &inst.obstacles);
        let mut space = Space {
            radius: r,
            radii: radii.to_vec(),
            grid,
            settings,
            bound,
            margin,
            free,
            centres: centres.to_vec(),
            discs,
            anchors: Vec::new(),
            walls,
            n: inst.n(),
            disc_radii,
            disc_radius,
            pad,
            largest,
            layer: 0,
            shaped: None,
        };
        // Anchors keep clear of the positions within `anchor_reach`: a grid
        // finds them, for tables of tens of thousands of positions.
        let near = crate::geometry::PointGrid::new(centres.iter().copied(), space.anchor_reach());
        space.anchors = (0..centres.len())
            .map(|p| space.anchor(p, near.near(centres[p])))
            .collect();
        space
    }

    /// The radii between which the polygon of a disc built on `radius`
    /// lies (around its centre).
    fn polygon_span(&self, radius: f64) -> (f64, f64) {
        let k = self.sides();
        match self.bound {
            Bound::Inner => (radius, radius * (1.0 + overshoot(k))),
            Bound::Outer => (radius * (1.0 - undershoot(k)), radius),
        }
    }

    /// The radii between which position `p`'s polygon lies (around its centre).
    pub(crate) fn polygon_radii(&self, p: PositionId) -> (f64, f64) {
        match &self.shaped {
            Some(sh) => sh.spans[p],
            None => self.polygon_span(self.disc_radii[p]),
        }
    }

    /// A key that two positions share when their polygons are the same (one
    /// place, one disc, or one body at one angle): the decomposition adds
    /// each polygon once.
    pub(crate) fn polygon_key(&self, p: PositionId) -> (u64, u64, u64) {
        let c = self.centres[p];
        let third = match &self.shaped {
            Some(sh) => (sh.family_of[p] as u64) << 52 ^ sh.angle_of[p].to_bits(),
            None => self.disc_radii[p].to_bits(),
        };
        (c.x.to_bits(), c.y.to_bits(), third)
    }

    /// Whether position `p`'s polygon is convex (a disc's always is).
    pub(crate) fn polygon_convex(&self, p: PositionId) -> bool {
        self.shaped.as_ref().is_none_or(|sh| sh.convex[p])
    }

    /// Whether position `p` holds a disc of the radius that moves in this
    /// space (its walks and paths begin and end in this layer).
    pub(crate) fn is_own(&self, p: PositionId) -> bool {
        match &self.shaped {
            Some(sh) => sh.is_own(p),
            None => self.radii[p] == self.radius,
        }
    }

    /// The other discs, as [`Space::segment_clear`] takes them: each
    /// position's centre and radius.
    pub(crate) fn disc_at(&self, p: PositionId) -> (Point, f64) {
        (self.centres[p], self.radii[p])
    }

    /// Whether object `i`'s start is its goal (the checker's test, see
    /// [`Instance::stays`]).
    pub(crate) fn stays(&self, i: usize) -> bool {
        let goal = crate::instance::goal_id(self.n, i);
        crate::geometry::clearance::same_place(self.centres[i], self.centres[goal], self.largest)
            && self.shaped.as_ref().is_none_or(|sh| sh.same_class(i, goal))
    }

    /// Number of positions.
    pub(crate) fn num_positions(&self) -> usize {
        self.centres.len()
    }

    /// Adds a position at `centre` with its polygon and anchor; returns its id.
    /// The anchors of earlier positions are kept (they were chosen clear of
    /// every position that does not touch them, and a new position meant to be
    /// occupied is placed clear of those it does not touch).
    pub(crate) fn push_position(&mut self, centre: Point, radius: f64) -> PositionId {
        self.place_disc(centre, radius);
        let p = self.centres.len() - 1;
        let anchor = self.anchor(p, 0..p);
        self.anchors.push(anchor);
        p
    }

    /// Pushes the centre, radius and polygon of a disc position (not its
    /// anchor).
    fn place_disc(&mut self, centre: Point, radius: f64) {
        debug_assert!(radius <= self.largest);
        debug_assert!(self.shaped.is_none(), "a position of a body: push_body");
        let k = self.sides();
        self.centres.push(centre);
        self.radii.push(radius);
        let d = (self.radius + radius) + self.pad;
        self.disc_radii.push(d);
        self.discs
            .push(self.grid.ring(&disc_polygon(self.bound, centre, d, k)));
    }

    /// Adds position `p` of `from`, this layer's space in a graph grown
    /// further from the same one, as a position no object will stand on (a
    /// spot given up, see [`RegionGraph::regrown`]): its polygon copied from
    /// there (on a table of shapes, a Minkowski sum per layer that would
    /// otherwise be made again for every spot a run gave up), its anchor its
    /// centre, not moved off the polygons of the positions before it (which
    /// costs a test against each). Returns its id.
    ///
    /// [`RegionGraph::regrown`]: super::RegionGraph::regrown
    pub(crate) fn push_copy(&mut self, from: &Space, p: PositionId) -> PositionId {
        debug_assert_eq!(self.centres.len(), p, "positions pushed in order");
        self.centres.push(from.centres[p]);
        self.radii.push(from.radii[p]);
        self.disc_radii.push(from.disc_radii[p]);
        self.discs.push(from.discs[p].clone());
        self.anchors.push(from.centres[p]);
        if let (Some(sh), Some(src)) = (self.shaped.as_mut(), from.shaped.as_ref()) {
            sh.copy_position(src, p);
            self.disc_radius = self.disc_radius.max(from.disc_radii[p]);
        }
        p
    }

    /// Whether a disc centred at `p` is strictly outside the polygon `D(q)`, with a
    /// safety band of a few grid steps, tested exactly against the polygon's edges.
    pub(crate) fn outside_disc_polygon(&self, p: Point, q: PositionId) -> bool {
        if self.shaped.is_some() {
            return self.outside_body_polygon(p, q);
        }
        let k = self.sides();
        let d = p.minus(self.centres[q]);
        let band = self.disc_radii[q] + 4.0 * self.grid.step();
        (0..k).any(|j| {
            let a = 2.0 * std::f64::consts::PI * j as f64 / k as f64;
            d.x * a.cos() + d.y * a.sin() > band
        })
    }

    /// Sides of the disc polygons.
    pub(crate) fn sides(&self) -> usize {
        sides(self.settings)
    }

    /// How far from a position's centre its polygon may reach, rounding
    /// included: a point farther than this from a path is the centre of a disc
    /// whose polygon leaves the path free.
    pub(crate) fn blocking_reach(&self) -> f64 {
        if self.shaped.is_some() {
            return self.disc_radius + ROUNDING_STEPS * self.grid.step();
        }
        self.polygon_span(self.disc_radius).1 + ROUNDING_STEPS * self.grid.step()
    }

    /// [`Space::blocking_reach`] of a disc of radius `radius` (at most the
    /// largest).
    pub(crate) fn blocking_reach_of(&self, radius: f64) -> f64 {
        if self.shaped.is_some() {
            // Bodies of every family: the farthest any position's polygon
            // reaches.
            return self.blocking_reach();
        }
        self.polygon_span((self.radius + radius) + self.pad).1 + ROUNDING_STEPS * self.grid.step()
    }

    /// Whether the grid point of `p` lies in the conservative free space.
    pub(crate) fn in_free_space(&self, p: Point) -> bool {
        let ip = self.grid.to_int(p);
        self.free.iter().any(|s| overlay::shape_contains(s, ip))
    }

    /// The exact validity of a straight move of a disc of this space's
    /// radius from `a` to `b` with respect to the walls and to `others`
    /// (each disc's centre and radius).
    pub(crate) fn segment_clear(
        &self,
        a: Point,
        b: Point,
        others: impl IntoIterator<Item = (Point, f64)>,
    ) -> bool {
        self.leg_clear(self.end(a), self.end(b), others)
    }

    /// What [`Space::segment_clear`] needs to know of one end of a segment
    /// and its walls, found once for a search that tries many segments
    /// between the same points.
    pub(crate) fn end(&self, p: Point) -> End {
        self.walls.end(p, self.radius)
    }

    /// [`Space::segment_clear`] from `a` to `b`, their walls' part found by
    /// [`Space::end`]: the planners' form of the clearance rule.
    pub(crate) fn leg_clear(
        &self,
        a: End,
        b: End,
        others: impl IntoIterator<Item = (Point, f64)>,
    ) -> bool {
        self.walls
            .leg_clear(a, b, self.radius, self.largest, others)
    }

    /// How far from a position the positions lie that its anchor must keep
    /// clear of.
    pub(super) fn anchor_reach(&self) -> f64 {
        2.0 * self.disc_radius + self.radius
    }

    /// The anchor of position `p`: `p` itself when it lies strictly inside the
    /// conservative free space and outside the polygon of every position whose disc
    /// it does not truly overlap; otherwise a point very close to `p` that does, joined
    /// to `p` by a straight move that is valid in exact geometry whatever other positions
    /// are occupied. Touching discs and discs touching a wall get anchors this way; a
    /// position with no such point (e.g. a disc pinched between two touching discs)
    /// keeps itself as anchor and is then treated as blocked by its neighbours
    /// (the outer decomposition, which needs no anchors, settles proofs there).
    /// The candidates are positions that may lie near `p` (every position
    /// within [`Space::anchor_reach`] of it among them).
    fn anchor(&self, p: PositionId, candidates: impl Iterator<Item = PositionId>) -> Point {
        if self.shaped.is_some() {
            return self.body_anchor(p, candidates);
        }
        let c = self.centres[p];
        if self.bound == Bound::Outer || !self.is_own(p) {
            // Polygons inside the discs leave every centre outside the polygons
            // of the positions it does not overlap.
            return c;
        }
        let r = self.radius;
        let reach = self.anchor_reach();
        let rp = self.radii[p];
        let near: Vec<PositionId> = candidates
            .filter(|&q| q != p && self.centres[q].dist(c) < reach)
            .filter(|&q| !discs_overlap(self.centres[q], self.radii[q], c, rp))
            .collect();
        let good = |a: Point| {
            self.in_free_space(a) && near.iter().all(|&q| self.outside_disc_polygon(a, q))
        };
        if good(c) {
            return c;
        }
        let mut t = 8.0 * self.grid.step().max(self.margin * 0.25);
        while t < ANCHOR_REACH * r {
            for j in 0..64 {
                let ang = std::f64::consts::TAU * j as f64 / 64.0;
                let a = c.plus(Point::new(t * ang.cos(), t * ang.sin()));
                if good(a) && self.segment_clear(c, a, near.iter().map(|&q| self.disc_at(q))) {
                    return a;
                }
            }
            t *= 2.0;
        }
        c
    }
}

/// One layer per radius of an object (see [`Space::layer`]), largest first,
/// over the positions at `centres` of radii `radii`, on the given side.
pub(crate) fn layers(
    inst: &Instance,
    centres: &[Point],
    radii: &[f64],
    settings: RegionSettings,
    bound: Bound,
) -> Vec<Space> {
    inst.object_radii()
        .into_iter()
        .enumerate()
        .map(|(k, moving)| {
            let mut space = Space::layer(inst, centres, radii, moving, settings, bound);
            space.layer = k;
            space
        })
        .collect()
}

/// The radius of the disc at each of the first `count` positions of `inst`
/// (its starts, goals and buffers, then planner-chosen buffers): its
/// object's for a start or a goal, the smallest object's for a buffer (the
/// loader checks that it holds that one).
pub(crate) fn position_radii(inst: &Instance, count: usize) -> Vec<f64> {
    let n = inst.n();
    (0..count)
        .map(|p| {
            if p < 2 * n {
                inst.radius_of(p % n)
            } else {
                inst.smallest_radius()
            }
        })
        .collect()
}

/// The polygon of a disc of radius `d` round `c` on the given side: it
/// circumscribes the circle for [`Bound::Inner`], is inscribed for
/// [`Bound::Outer`].
fn disc_polygon(bound: Bound, c: Point, d: f64, k: usize) -> Vec<Point> {
    match bound {
        Bound::Inner => circumscribed_polygon(c, d, k),
        Bound::Outer => inscribed_polygon(c, d, k),
    }
}

/// The free space of a centre: `W ⊖ K` minus `O ⊕ K` for every obstacle `O`,
/// where `K` is the `k`-gon of radius `clearance` circumscribing the disc for
/// the inner bound (so the result lies inside the true free space `W ⊖ disc(r)`
/// minus `O ⊕ disc(r)`) or inscribed in it for the outer one (so it contains
/// the true free space).
fn free_space(
    inst: &Instance,
    grid: &Grid,
    clearance: f64,
    k: usize,
    bound: Bound,
) -> Vec<IntShape> {
    let kgon = match bound {
        Bound::Inner => circumscribed_polygon(Point::new(0.0, 0.0), clearance, k),
        Bound::Outer => inscribed_polygon(Point::new(0.0, 0.0), clearance, k),
    };
    let sweep = |a: Point, b: Point| -> IntShape {
        let pts: Vec<Point> = kgon.iter().flat_map(|v| [a.plus(*v), b.plus(*v)]).collect();
        vec![grid.ring(&convex_hull(&pts))]
    };
    let mut subject: Vec<IntShape> = Vec::new();
    let mut clip: Vec<IntShape> = Vec::new();
    match &inst.workspace {
        Workspace::Rect { width, height } => {
            let (w, h) = (*width, *height);
            if w > 2.0 * clearance && h > 2.0 * clearance {
                let c = clearance;
                subject.push(vec![grid.ring(&[
                    Point::new(c, c),
                    Point::new(w - c, c),
                    Point::new(w - c, h - c),
                    Point::new(c, h - c),
                ])]);
            }
        }
        Workspace::Polygon(ring) => {
            subject.push(vec![grid.ring(ring)]);
            for (a, b) in ring_edges(ring) {
                clip.push(sweep(a, b));
            }
        }
    }
    for o in &inst.obstacles {
        clip.push(vec![grid.ring(o)]);
        for (a, b) in ring_edges(o) {
            clip.push(sweep(a, b));
        }
    }
    if subject.is_empty() {
        return Vec::new();
    }
    overlay::difference(&subject, &clip)
}
