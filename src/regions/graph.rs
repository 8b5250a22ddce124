//! The region graph `G_A` (paper Sec. IV): regions as nodes, an edge where two
//! regions share a boundary piece of positive length, and walks that avoid the
//! regions touching forbidden positions.

use super::adjacency::{RegionIndex, adjacent_pairs, shared_segment_adjacency};
use super::decompose::{Interrupt, Region, Split, decompose, split_region};
use super::space::{RegionSettings, Space};
use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::overlay::{self, IntPoint};
use crate::instance::{Instance, PositionId};
use rustc_hash::FxHashSet;

/// Index of a region in [`RegionGraph::regions`].
pub(crate) type RegionId = u32;

/// The region graph of an instance's positions.
#[derive(Clone, Debug)]
pub struct RegionGraph {
    /// The conservative geometry the regions were cut from, one layer per
    /// radius of a moving disc (one for discs of one size): the positions,
    /// their centres and the grid are the same in every layer.
    pub(crate) layers: Vec<Space>,
    /// The regions of every layer (each region knows its layer); no edge
    /// joins two layers.
    pub(crate) regions: Vec<Region>,
    /// Neighbours of each region, sorted.
    pub(crate) adjacency: Vec<Vec<RegionId>>,
    /// The region holding each position's anchor (`None`: not in the free space,
    /// or a spot given up, see [`RegionGraph::retire`]).
    pub(crate) position_region: Vec<Option<RegionId>>,
    /// A position added to some layers only ([`RegionGraph::add_kind_in`]),
    /// with the layers it has yet to cut; `None` when every position is in
    /// every layer.
    partial: Option<(PositionId, Vec<bool>)>,
}

/// A walk on the region graph and the positions it interferes with.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Walk {
    /// The regions visited, first holding the source anchor, last the target's.
    pub(crate) regions: Vec<RegionId>,
    /// Union of the regions' interference sets: the paper's `I(W)`.
    pub(crate) interference: PosSet,
}

impl RegionGraph {
    /// Builds the region graph of the instance's starts, goals and buffers.
    ///
    /// # Examples
    /// ```
    /// use rearrange::instance::Instance;
    /// use rearrange::regions::{RegionGraph, RegionSettings};
    /// let inst = Instance::from_json(r#"{"radius": 1, "workspace": {"width": 8, "height": 4},
    ///     "starts": [[2, 2]], "goals": [[6, 2]]}"#).unwrap();
    /// let g = RegionGraph::build(&inst, RegionSettings::default());
    /// // Inside the start's disc only, inside both, inside the goal's only, and
    /// // the free space above and below the two discs' overlap: the same
    /// // regions as the literal Alg. 1 gives.
    /// assert_eq!(g.len(), 5);
    /// assert_eq!(RegionGraph::build_by_splits(&inst, RegionSettings::default()).len(), 5);
    /// ```
    pub fn build(inst: &Instance, settings: RegionSettings) -> Self {
        Self::of_instance(inst, settings, super::Bound::Inner, &()).expect("never interrupted")
    }

    /// The region graph of the instance's positions, one layer per radius of
    /// an object, on the given side of the true geometry; `None` when
    /// interrupted.
    pub(crate) fn of_instance(
        inst: &Instance,
        settings: RegionSettings,
        bound: super::Bound,
        interrupt: &dyn Interrupt,
    ) -> Option<Self> {
        if inst.is_shaped() {
            // Objects of any shape have an inner decomposition only.
            if bound == super::Bound::Outer {
                return None;
            }
            let layers = super::shaped::body_layers(inst, settings, interrupt)?;
            let mut g = Self::build_layers(layers, interrupt)?;
            g.add_turns(&[], interrupt)?;
            return Some(g);
        }
        let centres = inst.positions();
        let radii = super::position_radii(inst, centres.len());
        Self::build_layers(
            super::layers(inst, &centres, &radii, settings, bound),
            interrupt,
        )
    }

    /// Builds the region graph of several layers of one set of positions
    /// (one per radius of a moving disc, see [`Space::layer`]): each
    /// decomposed on its own, their regions side by side; `None` when
    /// interrupted.
    pub(crate) fn build_layers(mut layers: Vec<Space>, interrupt: &dyn Interrupt) -> Option<Self> {
        let mut regions = Vec::new();
        let mut adjacency = Vec::new();
        for (k, space) in layers.iter_mut().enumerate() {
            space.layer = k;
            let own = decompose(space, interrupt)?;
            if interrupt.should_stop() {
                return None;
            }
            let offset = regions.len() as RegionId;
            adjacency.extend(
                shared_segment_adjacency(space, &own)
                    .into_iter()
                    .map(|v| v.into_iter().map(|r| r + offset).collect::<Vec<_>>()),
            );
            regions.extend(own);
        }
        Some(Self::from_parts(layers, regions, adjacency))
    }

    /// The graph of `regions` with their adjacency, positions located.
    fn from_parts(layers: Vec<Space>, regions: Vec<Region>, adjacency: Vec<Vec<RegionId>>) -> Self {
        let mut g = RegionGraph {
            layers,
            regions,
            adjacency,
            position_region: Vec::new(),
            partial: None,
        };
        let index = RegionIndex::new(&g.regions);
        g.position_region = (0..g.space().num_positions())
            .map(|p| {
                let k = g.layer_index(p);
                let space = &g.layers[k];
                if !space.is_own(p) {
                    return None;
                }
                let ip = space.grid.to_int(space.anchors[p]);
                index.candidates(ip).find(|&i| g.region_holds(i, k, ip))
            })
            .collect();
        g
    }

    /// Whether region `i` lies in layer `layer` and holds the grid point `ip`.
    pub(super) fn region_holds(&self, i: RegionId, layer: usize, ip: IntPoint<i32>) -> bool {
        let r = &self.regions[i as usize];
        r.layer == layer && r.bbox_meets(ip, ip) && overlay::shape_contains(&r.shape, ip)
    }

    /// The first layer: the positions, their centres and the grid, the same
    /// in every layer (the layer of the instance's radius when all discs
    /// have one size).
    pub(crate) fn space(&self) -> &Space {
        &self.layers[0]
    }

    /// The layer in which the disc at position `p` moves (the one of its
    /// radius).
    pub(crate) fn layer_of(&self, p: PositionId) -> &Space {
        &self.layers[self.layer_index(p)]
    }

    /// The index of [`RegionGraph::layer_of`].
    pub(crate) fn layer_index(&self, p: PositionId) -> usize {
        if self.layers[0].shaped.is_some() {
            return self.own_layer(p).unwrap_or(0);
        }
        let r = self.layers[0].radii[p];
        self.layers.iter().position(|l| l.radius == r).unwrap_or(0)
    }

    /// The layer whose class position `p`'s body has (bodies only; `None`
    /// for discs, or a body of a class no layer has).
    pub(crate) fn own_layer(&self, p: PositionId) -> Option<usize> {
        self.layers
            .iter()
            .position(|l| l.shaped.as_ref().is_some_and(|sh| sh.is_own(p)))
    }

    /// The region of position `p`'s anchor in its own layer, if any.
    fn locate_position(&self, p: PositionId) -> Option<RegionId> {
        let k = self.layer_index(p);
        let space = &self.layers[k];
        if !space.is_own(p) {
            return None;
        }
        self.locate_in(k, space.anchors[p])
    }

    /// The region graph of the instance's positions built by the paper's
    /// literal Alg. 1 (every region split by every disc, then into connected
    /// pieces) with adjacency found by geometry: the reference that
    /// [`RegionGraph::build`]'s one sweep is tested against, and slower.
    pub fn build_by_splits(inst: &Instance, settings: RegionSettings) -> Self {
        let centres = inst.positions();
        let radii = super::position_radii(inst, centres.len());
        Self::by_splits_layers(super::layers(
            inst,
            &centres,
            &radii,
            settings,
            super::Bound::Inner,
        ))
    }

    /// [`RegionGraph::build_by_splits`] on prepared layers, each split on its own.
    pub(super) fn by_splits_layers(mut layers: Vec<Space>) -> Self {
        let mut regions = Vec::new();
        for (k, space) in layers.iter_mut().enumerate() {
            space.layer = k;
            regions.extend(
                super::decompose::decompose_by_splits(space, &()).expect("never interrupted"),
            );
        }
        let mut adjacency = vec![Vec::new(); regions.len()];
        for (k, space) in layers.iter().enumerate() {
            let ids: Vec<RegionId> = (0..regions.len() as RegionId)
                .filter(|&r| regions[r as usize].layer == k)
                .collect();
            for (a, b) in adjacent_pairs(space, &regions, &ids, |_| true) {
                adjacency[a as usize].push(b);
                adjacency[b as usize].push(a);
            }
        }
        for v in &mut adjacency {
            v.sort_unstable();
        }
        Self::from_parts(layers, regions, adjacency)
    }

    /// Adds a position at `centre` (e.g. a buffer spot a planner chose) and
    /// updates the regions its disc cuts, their adjacency and the positions they
    /// held, without rebuilding the rest. Returns the new position's id. The
    /// result has the same regions as a graph built with the position from the
    /// start (up to slivers below the minimum area and region order).
    ///
    /// A region that the disc cuts into slivers only keeps its id with no shape
    /// and no neighbour. The position holds a disc of the instance's radius
    /// (the largest, with discs of several sizes).
    ///
    /// # Complexity
    /// One boolean operation per region whose bounding box meets the disc's,
    /// then adjacency among the cut regions and their former neighbours.
    pub fn add_position(&mut self, centre: Point) -> PositionId {
        let r = self.space().radius;
        self.add_position_touching(centre, r).0
    }

    /// [`RegionGraph::add_position`] for a disc of radius `radius` (one an
    /// object has), also returning the regions the new position's disc
    /// covers now (cut or not), in every layer: the walks through them are
    /// the ones that cross the new position.
    pub(crate) fn add_position_touching(
        &mut self,
        centre: Point,
        radius: f64,
    ) -> (PositionId, Vec<RegionId>) {
        self.add_with(|l| l.push_position(centre, radius))
    }

    /// [`RegionGraph::add_position_touching`] for a body of family `family`
    /// at `pose`, in a graph of bodies: also the turn nodes its body meets
    /// are among the regions returned, and turns are added at it.
    pub(crate) fn add_body_touching(
        &mut self,
        family: usize,
        pose: crate::geometry::shape::Pose,
    ) -> (PositionId, Vec<RegionId>) {
        self.add_with(|l| l.push_body(family, pose))
    }

    /// Adds a position holding `kind` at `at` (see
    /// [`RegionGraph::add_position_touching`]).
    pub(crate) fn add_kind_touching(
        &mut self,
        at: Point,
        kind: super::Kind,
    ) -> (PositionId, Vec<RegionId>) {
        match kind {
            super::Kind::Disc(r) => self.add_position_touching(at, r),
            super::Kind::Body { family, angle } => {
                self.add_body_touching(family, crate::geometry::shape::Pose::new(at, angle))
            }
        }
    }

    /// Adds the position that `push` adds to each layer.
    fn add_with(
        &mut self,
        push: impl FnMut(&mut Space) -> PositionId,
    ) -> (PositionId, Vec<RegionId>) {
        let p = self.push_everywhere(push);
        let every = vec![true; self.layers.len()];
        let covered = self.cut_in(p, &every, true);
        (p, covered)
    }

    /// Pushes a position to every layer's space (the same id in each).
    fn push_everywhere(&mut self, mut push: impl FnMut(&mut Space) -> PositionId) -> PositionId {
        debug_assert!(self.partial.is_none(), "a position is still partly added");
        let added: Vec<PositionId> = self.layers.iter_mut().map(&mut push).collect();
        let p = added[0];
        debug_assert!(added.iter().all(|&q| q == p));
        p
    }

    /// Adds a body of `kind` at `at` to the regions of the layers of the
    /// families that `movers` (layers) belong to only, and to the spaces of
    /// every layer: a spot tried for a few objects, before it is kept
    /// ([`RegionGraph::complete`], which cuts the other layers) or given up
    /// ([`RegionGraph::retire`]). Until then only walks of those families
    /// may be asked for, and no other position may be added. Returns the
    /// position and the regions it covers in those layers; on discs (no
    /// families) the position is added whole, as by
    /// [`RegionGraph::add_kind_touching`].
    pub(crate) fn add_kind_in(
        &mut self,
        at: Point,
        kind: super::Kind,
        movers: &[usize],
    ) -> (PositionId, Vec<RegionId>) {
        let super::Kind::Body { family, angle } = kind else {
            return self.add_kind_touching(at, kind);
        };
        let pose = crate::geometry::shape::Pose::new(at, angle);
        let p = self.push_everywhere(|l| l.push_body(family, pose));
        let families: Vec<Option<usize>> = movers
            .iter()
            .map(|&k| self.layers[k].mover_family())
            .chain([Some(family)])
            .collect();
        let now: Vec<bool> = self
            .layers
            .iter()
            .map(|l| families.contains(&l.mover_family()))
            .collect();
        let covered = self.cut_in(p, &now, true);
        let later: Vec<bool> = now.iter().map(|&c| !c).collect();
        if later.iter().any(|&c| c) {
            self.partial = Some((p, later));
        }
        (p, covered)
    }

    /// This graph as it would be had only the positions it added since
    /// `base` (the graph it grew from by added positions) that `keep` names
    /// been cut into it: `base` with each later position pushed again, cut
    /// into every layer when kept and otherwise given no region (as a spot
    /// given up), so that every position keeps its id. The regions that the
    /// other spots cut, and the empty ones their cuts left, are gone; the
    /// turns about the anchors of the spots left out stay (a move made on
    /// this graph may turn there: without them, its walk would be gone).
    /// `None` when `interrupt` says stop (re-cutting the spots kept may take
    /// seconds on a table of shapes).
    pub(crate) fn regrown(
        &self,
        base: &RegionGraph,
        keep: impl Fn(PositionId) -> bool,
        interrupt: &dyn Interrupt,
    ) -> Option<Self> {
        debug_assert!(self.is_whole() && base.is_whole());
        let mut out = base.clone();
        let space = self.space();
        for p in base.space().num_positions()..space.num_positions() {
            if interrupt.should_stop() {
                return None;
            }
            let (at, kind) = (space.centres[p], space.kind_of(p));
            if keep(p) {
                out.add_kind_touching(at, kind);
            } else {
                // A spot left out keeps its polygons, copied from this graph.
                debug_assert_eq!(out.layers.len(), self.layers.len());
                for (l, from) in out.layers.iter_mut().zip(&self.layers) {
                    l.push_copy(from, p);
                }
                out.position_region.push(None);
            }
        }
        let turns = |g: &RegionGraph| -> Vec<(u64, u64, usize, usize)> {
            g.regions
                .iter()
                .filter_map(|r| r.turn.as_ref())
                .map(|t| (t.at.x.to_bits(), t.at.y.to_bits(), t.layers[0], t.layers[1]))
                .collect()
        };
        let had: FxHashSet<_> = turns(&out).into_iter().collect();
        let lost: Vec<(Point, usize, usize)> = turns(self)
            .into_iter()
            .filter(|t| !had.contains(t))
            .map(|(x, y, la, lb)| (Point::new(f64::from_bits(x), f64::from_bits(y)), la, lb))
            .collect();
        for t in out.add_turns_about(&lost, interrupt)? {
            // The spots left out never hold an object.
            let t = t as usize;
            let kept: PosSet = out.regions[t]
                .interference
                .iter()
                .filter(|&p| out.position_region[p].is_some())
                .collect();
            out.regions[t].interference = kept;
        }
        Some(out)
    }

    /// Cuts the partly added position `p` into the layers it has yet to cut
    /// (see [`RegionGraph::add_kind_in`]); returns the regions it covers
    /// there. Nothing to do for a position added whole.
    pub(crate) fn complete(&mut self, p: PositionId) -> Vec<RegionId> {
        match self.partial.take() {
            Some((q, later)) if q == p => self.cut_in(p, &later, false),
            other => {
                self.partial = other;
                Vec::new()
            }
        }
    }

    /// Gives up the partly added position `p`: no object may stand there
    /// (it has no region, as a position outside the free space), so the
    /// layers it never cut need not know it. A position added whole stays
    /// as it is.
    pub(crate) fn retire(&mut self, p: PositionId) {
        if let Some((q, _)) = &self.partial
            && *q == p
        {
            self.partial = None;
            self.position_region[p] = None;
        }
    }

    /// Whether every position is cut into every layer (no position is
    /// partly added).
    pub(crate) fn is_whole(&self) -> bool {
        self.partial.is_none()
    }

    /// Cuts position `p`, pushed to every layer's space, into the regions
    /// of the layers `mask` names; `first`: the first cut of `p`, which
    /// locates its region and adds the turns at it. Returns the regions
    /// (and turn nodes) it covers there.
    fn cut_in(&mut self, p: PositionId, mask: &[bool], first: bool) -> Vec<RegionId> {
        let mut changed: Vec<RegionId> = Vec::new();
        let mut split: Vec<RegionId> = Vec::new();
        let mut covered: Vec<RegionId> = Vec::new();
        // The box of `p`'s polygon in each layer cut: most regions lie
        // outside it, and are passed over before any test.
        let boxes: Vec<Option<(IntPoint<i32>, IntPoint<i32>)>> = self
            .layers
            .iter()
            .zip(mask)
            .map(|(l, &cut)| cut.then(|| overlay::ring_bbox(&l.discs[p])))
            .collect();
        for id in 0..self.regions.len() {
            let k = self.regions[id].layer;
            let Some((lo, hi)) = boxes[k] else { continue };
            if !self.regions[id].bbox_meets(lo, hi) {
                continue;
            }
            let layer = &self.layers[k];
            match split_region(&self.regions[id], p, layer) {
                Split::Outside => {}
                Split::Inside => {
                    self.regions[id].interference.insert(p);
                    covered.push(id as RegionId);
                }
                Split::Pieces(pieces) => {
                    split.push(id as RegionId);
                    let mut pieces = pieces.into_iter();
                    match pieces.next() {
                        Some(first) => {
                            self.regions[id] = first;
                            changed.push(id as RegionId);
                        }
                        None => {
                            let r = &mut self.regions[id];
                            r.shape.clear();
                            r.area = 0.0;
                        }
                    }
                    for piece in pieces {
                        changed.push(self.regions.len() as RegionId);
                        self.regions.push(piece);
                        self.adjacency.push(Vec::new());
                    }
                }
            }
        }
        // Edges of the cut regions are found again, against the pieces and the
        // cut regions' former neighbours; every other edge stays.
        let fresh: FxHashSet<RegionId> = changed
            .iter()
            .copied()
            .chain(split.iter().copied())
            .collect();
        let mut near: FxHashSet<RegionId> = fresh.clone();
        for &s in &split {
            for &b in &self.adjacency[s as usize] {
                near.insert(b);
            }
        }
        let mut ids: Vec<RegionId> = near.iter().copied().collect();
        ids.sort_unstable();
        for &a in &ids {
            if fresh.contains(&a) {
                self.adjacency[a as usize].clear();
            } else if self.regions[a as usize].turn.is_none() {
                self.adjacency[a as usize].retain(|b| !fresh.contains(b));
            }
            // A turn node keeps its ends: `update_turns` joins it again to
            // the pieces that hold its pivot.
        }
        for (k, layer) in self.layers.iter().enumerate() {
            if !mask[k] {
                continue;
            }
            let live: Vec<RegionId> = ids
                .iter()
                .copied()
                .filter(|&a| {
                    let r = &self.regions[a as usize];
                    r.layer == k && !r.shape.is_empty()
                })
                .collect();
            let pairs = adjacent_pairs(layer, &self.regions, &live, |a| fresh.contains(&a));
            for (a, b) in pairs {
                self.adjacency[a as usize].push(b);
                self.adjacency[b as usize].push(a);
            }
        }
        for &a in &ids {
            self.adjacency[a as usize].sort_unstable();
        }
        // Positions whose region was cut lie in one of the pieces now.
        let split: FxHashSet<RegionId> = split.into_iter().collect();
        for q in 0..self.position_region.len() {
            if let Some(r) = self.position_region[q]
                && split.contains(&r)
            {
                let layer = self.regions[r as usize].layer;
                let anchor = self.layers[layer].anchors[q];
                self.position_region[q] = self.locate_among(anchor, layer, &changed);
            }
        }
        if first {
            let at = self.locate_position(p);
            self.position_region.push(at);
        }
        if self.layers[0].shaped.is_some() {
            covered.extend(self.update_turns(p, &split, &changed, mask, first));
        }
        covered.extend(split.iter().copied());
        covered.extend(
            changed
                .iter()
                .copied()
                .filter(|&r| self.regions[r as usize].interference.contains(p)),
        );
        covered.sort_unstable();
        covered.dedup();
        covered
    }

    /// The region of `layer` among `ids` containing a point, if any.
    pub(super) fn locate_among(
        &self,
        p: Point,
        layer: usize,
        ids: &[RegionId],
    ) -> Option<RegionId> {
        let ip = self.space().grid.to_int(p);
        ids.iter()
            .copied()
            .find(|&i| self.region_holds(i, layer, ip))
    }

    /// The region of `layer` containing a point, if any.
    pub(crate) fn locate_in(&self, layer: usize, p: Point) -> Option<RegionId> {
        let ip = self.space().grid.to_int(p);
        (0..self.regions.len() as RegionId).find(|&i| self.region_holds(i, layer, ip))
    }

    /// An exact path for a disc moving from position `from` to position `to`
    /// while the positions `occupied` hold other discs: a polyline of its
    /// centre, from the one position's centre to the other's, that keeps `2r`
    /// from every occupied centre and `r` from the walls (checked exactly);
    /// `None` when the free space does not join them. Positions are numbered
    /// as in the instance: starts `0..n`, goals `n..2n`, buffers after.
    ///
    /// # Examples
    /// ```
    /// use rearrange::instance::Instance;
    /// use rearrange::regions::{RegionGraph, RegionSettings};
    /// let inst = Instance::from_json(r#"{"radius": 1, "workspace": {"width": 10, "height": 8},
    ///     "starts": [[2, 4], [5, 4]], "goals": [[8, 4], [5, 4]]}"#).unwrap();
    /// let g = RegionGraph::build(&inst, RegionSettings::default());
    /// // Object 0 goes round object 1, which stands in the middle; straight
    /// // when object 1 is not there.
    /// assert!(g.path(0, 2, &[1]).unwrap().len() > 2);
    /// assert_eq!(g.path(0, 2, &[]).unwrap().len(), 2);
    /// ```
    pub fn path(
        &self,
        from: PositionId,
        to: PositionId,
        occupied: &[PositionId],
    ) -> Option<Vec<Point>> {
        let occupied: PosSet = occupied.iter().copied().collect();
        self.route_points(from, to, &occupied).ok()
    }

    /// Number of regions.
    pub fn len(&self) -> usize {
        self.regions.len()
    }

    /// Whether there are no regions (no free space at all).
    pub fn is_empty(&self) -> bool {
        self.regions.is_empty()
    }

    /// A point strictly inside region `r` (the centroid of its largest triangle),
    /// `None` for a region with no area left.
    pub(crate) fn interior_point(&self, r: RegionId) -> Option<Point> {
        let shape = &self.regions[r as usize].shape;
        if shape.is_empty() {
            return None;
        }
        let (x3, y3) = super::interior::interior_point3(shape)?;
        let step = self.space().grid.step();
        let origin = self.space().grid.to_point(IntPoint::new(0, 0));
        Some(Point::new(
            origin.x + x3 as f64 / 3.0 * step,
            origin.y + y3 as f64 / 3.0 * step,
        ))
    }

    /// Up to `max` points strictly inside region `r`, at least `spacing` apart:
    /// centroids of the triangles of its triangulation, largest first, so that
    /// a region reaching into a pocket or a corner offers a point there too.
    pub(crate) fn interior_points(&self, r: RegionId, max: usize, spacing: f64) -> Vec<Point> {
        let shape = &self.regions[r as usize].shape;
        if shape.is_empty() {
            return Vec::new();
        }
        let step = self.space().grid.step();
        let origin = self.space().grid.to_point(IntPoint::new(0, 0));
        let mut out: Vec<Point> = Vec::new();
        for (x3, y3) in super::interior::triangle_centroids3(shape) {
            if out.len() >= max {
                break;
            }
            let p = Point::new(
                origin.x + x3 as f64 / 3.0 * step,
                origin.y + y3 as f64 / 3.0 * step,
            );
            if out.iter().all(|q| q.dist(p) >= spacing) {
                out.push(p);
            }
        }
        out
    }
}
