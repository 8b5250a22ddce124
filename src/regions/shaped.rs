//! The layers of the region graph for objects of any shape: one per *class*
//! (a family's outline at an angle, up to its symmetry) that a start or a
//! goal has. A layer is the free space of the class's reference point among
//! the bodies at rest on every position: the workspace shrunk by the mover,
//! less the obstacles grown by it, cut by each position's polygon `D(p)`
//! (the Minkowski sum of the body at rest and the mover turned back, grown by
//! a margin). Every polygon contains what it stands for, so that a way in the
//! regions is a true way; the planners' exact tests then decide.

use super::bodies::{self, Families, ShapedLayer};
use super::space::{ANCHOR_REACH, Bound, RegionSettings, Space, sides};
use crate::geometry::Point;
use crate::geometry::clearance::Walls;
use crate::geometry::overlay::Grid;
use crate::geometry::shape::{Pose, rotate};
use crate::geometry::stand::Stand;
use crate::instance::{Instance, PositionId, first_buffer_id};
use std::sync::Arc;

/// Grid steps a point must keep outside a body's polygon to count as
/// outside it (the polygon's corners lie on the grid, within a step of
/// where they were computed).
const OUTSIDE_BAND_STEPS: f64 = 4.0;

/// The instance's positions as bodies: each start and goal its object's
/// family and pose; an instance buffer, a spot of the smallest family (by
/// reach), at its pose.
pub(crate) fn body_positions(inst: &Instance, families: &Families) -> Vec<(usize, Pose)> {
    let n = inst.n();
    let smallest = (0..families.shapes.len())
        .min_by(|&a, &b| {
            families.bodies[a]
                .reach
                .total_cmp(&families.bodies[b].reach)
        })
        .unwrap_or(0);
    (0..inst.num_positions())
        .map(|p| {
            let family = if p < first_buffer_id(n) {
                families.of_object[p % n]
            } else {
                smallest
            };
            (family, inst.pose(p))
        })
        .collect()
}

/// The classes of the starts' and goals' bodies, in order of first
/// appearance: each a family and the canonical angle of its outline.
pub(crate) fn classes(
    families: &Families,
    positions: &[(usize, Pose)],
    n: usize,
) -> Vec<(usize, f64)> {
    let mut out: Vec<(usize, f64)> = Vec::new();
    for &(f, pose) in positions.iter().take(2 * n) {
        if !out
            .iter()
            .any(|&(g, a)| g == f && families.same_class(f, a, pose.theta))
        {
            out.push((f, families.canonical(f, pose.theta)));
        }
    }
    out
}

/// One inner layer per class of the instance's bodies (see the module doc);
/// `None` when interrupted.
pub(crate) fn body_layers(
    inst: &Instance,
    settings: RegionSettings,
    interrupt: &dyn super::Interrupt,
) -> Option<Vec<Space>> {
    let families = Arc::new(Families::new(inst, sides(settings)));
    let positions = body_positions(inst, &families);
    let mut layers = Vec::new();
    for (k, class) in classes(&families, &positions, inst.n())
        .into_iter()
        .enumerate()
    {
        if interrupt.should_stop() {
            return None;
        }
        let mut space = Space::body_layer(inst, &families, class, &positions, settings);
        space.layer = k;
        layers.push(space);
    }
    Some(layers)
}

/// What a position holds, as the planners add positions: a disc of a
/// radius, or a body of a family at an angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    Disc(f64),
    Body { family: usize, angle: f64 },
}

/// The graph of bodies over `positions` (each a family and a pose; the
/// instance's first, in its order), turn nodes added (at the positions, at
/// open spots and about the `pivots`, each for a family); `None` when
/// interrupted.
pub(crate) fn graph_of_bodies(
    inst: &Instance,
    settings: RegionSettings,
    positions: &[(usize, Pose)],
    pivots: &[(usize, Point)],
    interrupt: &dyn super::Interrupt,
) -> Option<super::RegionGraph> {
    let families = Arc::new(Families::new(inst, sides(settings)));
    let mut layers = Vec::new();
    for class in classes(&families, positions, inst.n()) {
        if interrupt.should_stop() {
            return None;
        }
        layers.push(Space::body_layer(
            inst, &families, class, positions, settings,
        ));
    }
    let mut g = super::RegionGraph::build_layers(layers, interrupt)?;
    g.add_turns(pivots, interrupt)?;
    Some(g)
}

impl Space {
    /// What position `p` holds.
    pub(crate) fn kind_of(&self, p: PositionId) -> Kind {
        match &self.shaped {
            None => Kind::Disc(self.radii[p]),
            Some(sh) => Kind::Body {
                family: sh.family_of[p],
                angle: sh.angle_of[p],
            },
        }
    }

    /// The family of the bodies that move in this layer (`None` for discs).
    pub(crate) fn mover_family(&self) -> Option<usize> {
        self.shaped.as_ref().map(|sh| sh.family)
    }

    /// What moves in this layer.
    pub(crate) fn mover_kind(&self) -> Kind {
        match &self.shaped {
            None => Kind::Disc(self.radius),
            Some(sh) => Kind::Body {
                family: sh.family,
                angle: sh.angle,
            },
        }
    }

    /// Whether positions `p` and `q` hold objects of one size (discs) or of
    /// one family (bodies): an object stands only on positions of its own.
    pub(crate) fn same_kind(&self, p: PositionId, q: PositionId) -> bool {
        match &self.shaped {
            None => self.radii[p] == self.radii[q],
            Some(sh) => sh.family_of[p] == sh.family_of[q],
        }
    }

    /// Whether the objects on positions `p` and `q` overlap.
    pub(crate) fn overlap(&self, p: PositionId, q: PositionId) -> bool {
        match &self.shaped {
            None => crate::geometry::clearance::discs_overlap(
                self.centres[p],
                self.radii[p],
                self.centres[q],
                self.radii[q],
            ),
            Some(_) => self.bodies_overlap(p, q),
        }
    }

    /// The inner layer of `class` over bodies at `positions` (see the module
    /// doc).
    pub(crate) fn body_layer(
        inst: &Instance,
        families: &Arc<Families>,
        class: (usize, f64),
        positions: &[(usize, Pose)],
        settings: RegionSettings,
    ) -> Self {
        let ring = inst.workspace.ring();
        let (lo, hi) = crate::geometry::bbox(&ring);
        let unit = inst.radius;
        let pad = Point::new(3.0 * unit, 3.0 * unit);
        let grid = Grid::new(lo.minus(pad), hi.plus(pad), unit);
        let shaped = ShapedLayer::new(inst, families, class, &[]);
        let reach = shaped.reach;
        let margin = (settings.margin * reach).max(16.0 * grid.step());
        let inner = rotate(
            crate::geometry::shape::inner_point(&families.bodies[class.0].pieces),
            class.1,
        );
        let free = bodies::free_space(inst, &grid, &shaped.moving_polygons, inner, margin);
        let mut space = Space {
            radius: reach,
            radii: Vec::new(),
            grid,
            settings,
            bound: Bound::Inner,
            margin,
            free,
            centres: Vec::new(),
            discs: Vec::new(),
            anchors: Vec::new(),
            walls: Walls::new(ring, &inst.obstacles),
            n: inst.n(),
            disc_radii: Vec::new(),
            disc_radius: 0.0,
            pad: margin,
            largest: inst.radius,
            layer: 0,
            shaped: Some(Box::new(shaped)),
        };
        for &(f, pose) in positions {
            space.place_body(f, pose);
        }
        let near =
            crate::geometry::PointGrid::new(space.centres.iter().copied(), space.anchor_reach());
        space.anchors = (0..space.centres.len())
            .map(|p| space.body_anchor(p, near.near(space.centres[p])))
            .collect();
        space
    }

    /// Adds the polygon of a body of family `f` at `pose` (no anchor).
    pub(super) fn place_body(&mut self, f: usize, pose: Pose) {
        let sh = self.shaped.as_mut().expect("a layer of bodies");
        sh.place(f, pose);
        let p = sh.family_of.len() - 1;
        let at_rest = sh.polygons_at(p, pose.at);
        let (ring, convex) =
            bodies::obstacle_ring(&self.grid, &at_rest, &sh.moving_polygons, self.margin);
        let span = bodies::ring_span(&self.grid, &ring, pose.at);
        sh.spans.push(span);
        sh.convex.push(convex);
        self.centres.push(pose.at);
        self.radii.push(
            self.shaped
                .as_ref()
                .map_or(0.0, |sh| sh.families.bodies[f].reach),
        );
        self.disc_radii.push(span.1);
        self.disc_radius = self.disc_radius.max(span.1);
        self.discs.push(ring);
    }

    /// Adds a position holding a body of family `f` at `pose`, with its
    /// polygon and anchor; returns its id (as [`Space::push_position`]).
    pub(crate) fn push_body(&mut self, f: usize, pose: Pose) -> PositionId {
        self.place_body(f, pose);
        let p = self.centres.len() - 1;
        let anchor = self.body_anchor(p, 0..p);
        self.anchors.push(anchor);
        p
    }

    /// Whether `a` lies outside position `q`'s polygon by a band of a few
    /// grid steps.
    pub(super) fn outside_body_polygon(&self, a: Point, q: PositionId) -> bool {
        let ring = self.grid.points(&self.discs[q]);
        let band = OUTSIDE_BAND_STEPS * self.grid.step();
        !crate::geometry::point_in_ring(a, &ring)
            && crate::geometry::point_ring_distance(a, &ring) > band
    }

    /// Whether the bodies at positions `p` and `q` overlap (by more than the
    /// checker's tolerance).
    pub(crate) fn bodies_overlap(&self, p: PositionId, q: PositionId) -> bool {
        let sh = self.shaped.as_ref().expect("a layer of bodies");
        sh.bodies_overlap(p, q, self.radii[p], self.radii[q])
    }

    /// Whether this layer's mover slides from `a` to `b` clear of the walls
    /// and of the bodies on `occupied`, with the planners' safety: the exact
    /// test of every slide a planner makes.
    pub(crate) fn body_slide_clear(
        &self,
        a: Point,
        b: Point,
        occupied: impl IntoIterator<Item = PositionId>,
    ) -> bool {
        let sh = self.shaped.as_ref().expect("a layer of bodies");
        let reach = sh.reach + self.disc_radius;
        let near = crate::geometry::clearance::NearSegment::new(a, b, reach);
        sh.slide_clear(
            a,
            b,
            occupied
                .into_iter()
                .filter(|&q| near.near_within(self.centres[q], reach)),
        )
    }

    /// The anchor of a body's position (as [`Space::anchor`] for discs):
    /// its centre when that lies in the free space and outside the polygon
    /// of every body it does not truly overlap; otherwise a point near it
    /// that does, reached by an exact slide clear of those bodies; the
    /// centre when there is none, or for a body of another class.
    pub(super) fn body_anchor(
        &self,
        p: PositionId,
        candidates: impl Iterator<Item = PositionId>,
    ) -> Point {
        let c = self.centres[p];
        if !self.is_own(p) {
            return c;
        }
        let sh = self.shaped.as_ref().expect("a layer of bodies");
        let reach = self.anchor_reach();
        let near: Vec<PositionId> = candidates
            .filter(|&q| q != p && self.centres[q].dist(c) < reach)
            .filter(|&q| !self.bodies_overlap(p, q))
            .collect();
        let good = |a: Point| {
            self.in_free_space(a) && near.iter().all(|&q| self.outside_body_polygon(a, q))
        };
        if good(c) {
            return c;
        }
        let mut t = 8.0 * self.grid.step().max(self.margin * 0.25);
        let limit = ANCHOR_REACH * sh.reach;
        while t < limit {
            for j in 0..64 {
                let ang = std::f64::consts::TAU * j as f64 / 64.0;
                let a = c.plus(Point::new(t * ang.cos(), t * ang.sin()));
                if good(a) && sh.slide_clear(c, a, near.iter().copied()) {
                    return a;
                }
            }
            t *= 2.0;
        }
        c
    }

    /// What stands on position `p` (its disc, or its body).
    pub(crate) fn stand(&self, p: PositionId) -> Stand {
        match &self.shaped {
            None => Stand::Disc(self.centres[p], self.radii[p]),
            Some(sh) => Stand::Body {
                at: self.centres[p],
                reach: self.radii[p],
                pieces: sh.placed[p].clone(),
            },
        }
    }

    /// This layer's mover standing at `at` (a disc of its radius, or its
    /// body at its class's angle).
    pub(crate) fn mover_stand(&self, at: Point) -> Stand {
        match &self.shaped {
            None => Stand::Disc(at, self.radius),
            Some(sh) => Stand::Body {
                at,
                reach: sh.reach,
                pieces: sh.mover_at(at),
            },
        }
    }
}
