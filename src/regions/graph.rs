//! The region graph `G_A` (paper Sec. IV): regions as nodes, an edge where two
//! regions share a boundary piece of positive length, and walks that avoid the
//! regions touching forbidden positions.

use super::decompose::{Interrupt, Region, Split, decompose, split_region};
use super::space::{RegionSettings, Space};
use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::overlay::{self, IntPoint};
use crate::instance::{Instance, PositionId};
use crate::search::{Bfs, best_first};
use rustc_hash::{FxHashMap, FxHashSet};
use std::collections::VecDeque;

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
    /// The region holding each position's anchor (`None`: not in the free space).
    pub(crate) position_region: Vec<Option<RegionId>>,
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
        let centres = inst.positions();
        let radii = super::position_radii(inst, centres.len());
        Self::build_layers(
            super::layers(inst, &centres, &radii, settings, bound),
            interrupt,
        )
    }

    /// Builds the region graph of a prepared [`Space`]; `None` when interrupted.
    ///
    /// # Complexity
    /// One overlay of every disc polygon with the free space (see
    /// [`decompose`]), then linear in the regions' boundary segments.
    #[cfg(test)]
    pub(crate) fn build_interruptible(space: &Space, interrupt: &dyn Interrupt) -> Option<Self> {
        Self::build_layers(vec![space.clone()], interrupt)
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
    fn region_holds(&self, i: RegionId, layer: usize, ip: IntPoint<i32>) -> bool {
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
    fn layer_index(&self, p: PositionId) -> usize {
        let r = self.layers[0].radii[p];
        self.layers.iter().position(|l| l.radius == r).unwrap_or(0)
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

    /// [`RegionGraph::build_by_splits`] on a prepared [`Space`].
    #[cfg(test)]
    pub(crate) fn by_splits(space: &Space) -> Self {
        Self::by_splits_layers(vec![space.clone()])
    }

    /// [`RegionGraph::build_by_splits`] on prepared layers, each split on its own.
    fn by_splits_layers(mut layers: Vec<Space>) -> Self {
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
            for (a, b) in adjacent_pairs(space, &regions, &ids, |_, _| true) {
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
        let added: Vec<PositionId> = self
            .layers
            .iter_mut()
            .map(|l| l.push_position(centre, radius))
            .collect();
        let p = added[0];
        debug_assert!(added.iter().all(|&q| q == p));
        let mut changed: Vec<RegionId> = Vec::new();
        let mut split: Vec<RegionId> = Vec::new();
        let mut covered: Vec<RegionId> = Vec::new();
        for id in 0..self.regions.len() {
            let layer = &self.layers[self.regions[id].layer];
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
            } else {
                self.adjacency[a as usize].retain(|b| !fresh.contains(b));
            }
        }
        for (k, layer) in self.layers.iter().enumerate() {
            let live: Vec<RegionId> = ids
                .iter()
                .copied()
                .filter(|&a| {
                    let r = &self.regions[a as usize];
                    r.layer == k && !r.shape.is_empty()
                })
                .collect();
            let pairs = adjacent_pairs(layer, &self.regions, &live, |a, b| {
                fresh.contains(&a) || fresh.contains(&b)
            });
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
        for q in 0..p {
            if let Some(r) = self.position_region[q]
                && split.contains(&r)
            {
                let layer = self.regions[r as usize].layer;
                let anchor = self.layers[layer].anchors[q];
                self.position_region[q] = self.locate_among(anchor, layer, &changed);
            }
        }
        let at = self.locate_position(p);
        self.position_region.push(at);
        covered.extend(split.iter().copied());
        covered.extend(
            changed
                .iter()
                .copied()
                .filter(|&r| self.regions[r as usize].interference.contains(p)),
        );
        covered.sort_unstable();
        covered.dedup();
        (p, covered)
    }

    /// The region of `layer` among `ids` containing a point, if any.
    fn locate_among(&self, p: Point, layer: usize, ids: &[RegionId]) -> Option<RegionId> {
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
        super::path::realize(self, from, to, &occupied).ok()
    }

    /// Number of regions.
    pub fn len(&self) -> usize {
        self.regions.len()
    }

    /// Whether there are no regions (no free space at all).
    pub fn is_empty(&self) -> bool {
        self.regions.is_empty()
    }

    /// A walk from the region of position `from` to the region of position `to`
    /// through regions that overlap no `forbidden` position; among such walks, one
    /// that prefers regions with small interference sets, so that the walk's
    /// interference set tends to be small. `None` when no walk exists.
    ///
    /// # Complexity
    /// O(R log R) for R regions.
    pub(crate) fn walk(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
    ) -> Option<Walk> {
        self.walk_or_separation(from, to, forbidden).ok()
    }

    /// [`RegionGraph::walk`], or when there is none, a part of `forbidden`
    /// that alone keeps `from` and `to` apart (see [`RegionGraph::separation`]).
    pub(crate) fn walk_or_separation(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
    ) -> Result<Walk, PosSet> {
        // Most walks a search asks for do not exist: a flood from both ends,
        // which stops when the smaller side is exhausted, says so for less
        // than the cheapest walk's search through the whole component.
        if let Some(apart) = self.separation(from, to, forbidden) {
            return Err(apart);
        }
        // The cost of entering a region = 1 + size of its interference set.
        self.cheapest_walk(from, to, forbidden, |_, nb| {
            1 + self.regions[nb as usize].interference.len() as u64
        })
        .ok_or_else(|| forbidden.clone())
    }

    /// Dijkstra from the region of `from` to the region of `to` through regions
    /// that overlap no `forbidden` position, where entering region `nb` from
    /// region `r` costs `step(Some(r), nb)` and starting in region `s` costs
    /// `step(None, s)`. `None` when no walk exists.
    fn cheapest_walk(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        step: impl Fn(Option<RegionId>, RegionId) -> u64,
    ) -> Option<Walk> {
        let s = self.position_region[from]?;
        let t = self.position_region[to]?;
        let allowed = |r: RegionId| !self.regions[r as usize].interference.intersects(forbidden);
        if !allowed(s) || !allowed(t) {
            return None;
        }
        let found = best_first(
            self.regions.len(),
            s as usize,
            step(None, s),
            Some(t as usize),
            |_| 0,
            |_| (),
            |r, d, relax| {
                for &nb in &self.adjacency[r] {
                    if allowed(nb) {
                        relax.offer(nb as usize, d + step(Some(r as RegionId), nb));
                    }
                }
            },
        );
        if !found.reached(t as usize) {
            return None;
        }
        let regions: Vec<RegionId> = found
            .path_to(t as usize)
            .into_iter()
            .map(|r| r as RegionId)
            .collect();
        let mut interference = PosSet::new();
        for &r in &regions {
            interference.union_with(&self.regions[r as usize].interference);
        }
        Some(Walk {
            regions,
            interference,
        })
    }

    /// A walk from `from` to `to` avoiding `forbidden` that approximately minimises
    /// the number of positions outside `ignore` it interferes with (a minimum
    /// constraint removal path, as fmRS needs): [`RegionGraph::min_weight_walk`]
    /// with weight one for each such position.
    pub(crate) fn min_constraint_walk(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        ignore: &PosSet,
    ) -> Option<Walk> {
        let weight = |q: PositionId| u64::from(!ignore.contains(q));
        self.min_weight_walk(from, to, forbidden, &weight)
    }

    /// A walk from `from` to `to` avoiding `forbidden` that approximately
    /// minimises the summed `weight` of the positions it interferes with (each
    /// counted once along a run of regions that keep it): Dijkstra where entering
    /// a region costs the weights of the positions it adds to those of the region
    /// it is entered from, plus one per region so that shorter walks win ties. A
    /// planner clearing a way for one object weighs the positions other objects
    /// stand on by what moving them costs.
    ///
    /// # Complexity
    /// O(R log R) for R regions.
    pub(crate) fn min_weight_walk(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        weight: &dyn Fn(PositionId) -> u64,
    ) -> Option<Walk> {
        // One region step weighs far less than any position: no walk has this
        // many regions.
        const STEP: u64 = 1;
        const UNIT: u64 = 1 << 24;
        self.cheapest_walk(from, to, forbidden, |r, nb| {
            let entered = &self.regions[nb as usize].interference;
            match r {
                None => entered.iter().map(weight).sum::<u64>() * UNIT,
                Some(r) => {
                    let left = &self.regions[r as usize].interference;
                    STEP + entered.iter_minus(left).map(weight).sum::<u64>() * UNIT
                }
            }
        })
    }

    /// The regions reachable from the region of position `from` through regions
    /// that overlap no `forbidden` position (none when `from`'s own does).
    pub(crate) fn reachable_regions(&self, from: PositionId, forbidden: &PosSet) -> Vec<RegionId> {
        let Some(s) = self.position_region[from] else {
            return Vec::new();
        };
        let allowed = |r: RegionId| !self.regions[r as usize].interference.intersects(forbidden);
        if !allowed(s) {
            return Vec::new();
        }
        let mut bfs = Bfs::new(self.regions.len());
        bfs.run([s as usize], |r, frontier| {
            for &nb in &self.adjacency[r] {
                if !frontier.reached(nb as usize) && allowed(nb) {
                    frontier.reach(nb as usize);
                }
            }
            true
        })
        .to_vec()
    }

    /// A point strictly inside region `r` (the centroid of its largest triangle),
    /// `None` for a region with no area left.
    pub(crate) fn interior_point(&self, r: RegionId) -> Option<Point> {
        let shape = &self.regions[r as usize].shape;
        if shape.is_empty() {
            return None;
        }
        let (x3, y3) = super::decompose::interior_point3(shape)?;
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
        for (x3, y3) in super::decompose::triangle_centroids3(shape) {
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

    /// Whether some walk joins the regions of positions `from` and `to`
    /// through regions that overlap no `forbidden` position (see
    /// [`RegionGraph::separation`]).
    pub(crate) fn connected(&self, from: PositionId, to: PositionId, forbidden: &PosSet) -> bool {
        self.separation(from, to, forbidden).is_none()
    }

    /// `None` when some walk joins the regions of positions `from` and `to`
    /// through regions that overlap no `forbidden` position; otherwise a part
    /// of `forbidden` that keeps them apart by itself, so that every superset
    /// of it does too: for each region next to the shut-in side, one forbidden
    /// position it overlaps (the region stays closed while that position is
    /// forbidden, and the side cannot grow past it).
    ///
    /// Two floods, one from each end, grow a region at a time in turn until
    /// they meet (a walk) or one has nothing left to grow into: cheaper than
    /// [`RegionGraph::walk`], and when one end is shut in, than a flood from
    /// the other end.
    pub(crate) fn separation(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
    ) -> Option<PosSet> {
        let (Some(s), Some(t)) = (self.position_region[from], self.position_region[to]) else {
            return Some(PosSet::new());
        };
        let interference = |r: RegionId| &self.regions[r as usize].interference;
        // One forbidden position of each closed region, the lowest not yet taken.
        let apart = |closed: &[RegionId]| {
            let mut set = PosSet::new();
            for &r in closed {
                if !interference(r).intersects(&set)
                    && let Some(q) = interference(r).iter().find(|&q| forbidden.contains(q))
                {
                    set.insert(q);
                }
            }
            set
        };
        for end in [s, t] {
            if interference(end).intersects(forbidden) {
                return Some(apart(&[end]));
            }
        }
        if s == t {
            return None;
        }
        // Per region: 0 unseen, 1 reached from `s`, 2 from `t`, 3 closed.
        let mut mark = vec![0u8; self.regions.len()];
        mark[s as usize] = 1;
        mark[t as usize] = 2;
        let mut queues = [VecDeque::from([s]), VecDeque::from([t])];
        // The closed regions each side has met.
        let mut closed: [Vec<RegionId>; 2] = Default::default();
        let mut side = 0;
        loop {
            let own = side as u8 + 1;
            let Some(r) = queues[side].pop_front() else {
                return Some(apart(&closed[side]));
            };
            for &nb in &self.adjacency[r as usize] {
                match mark[nb as usize] {
                    0 if !interference(nb).intersects(forbidden) => {
                        mark[nb as usize] = own;
                        queues[side].push_back(nb);
                    }
                    0 | 3 => {
                        mark[nb as usize] = 3;
                        closed[side].push(nb);
                    }
                    m if m == 3 - own => return None,
                    _ => {}
                }
            }
            side = 1 - side;
        }
    }
}

/// The regions by the cells of a uniform grid that their bounding boxes
/// meet, for locating many points at once: the regions that may hold a
/// point are those of its cell, in increasing id (the order a scan of every
/// region has).
struct RegionIndex {
    lo: IntPoint<i32>,
    cell: i64,
    columns: i64,
    cells: Vec<Vec<RegionId>>,
}

impl RegionIndex {
    /// Cells along the longer side of the regions' bounding box: a region
    /// spanning the whole table is listed in at most this many squared.
    const SIDE: i64 = 512;

    fn new(regions: &[Region]) -> Self {
        let mut lo = IntPoint::new(i32::MAX, i32::MAX);
        let mut hi = IntPoint::new(i32::MIN, i32::MIN);
        for r in regions.iter().filter(|r| !r.shape.is_empty()) {
            lo = IntPoint::new(lo.x.min(r.lo.x), lo.y.min(r.lo.y));
            hi = IntPoint::new(hi.x.max(r.hi.x), hi.y.max(r.hi.y));
        }
        let extent = (hi.x as i64 - lo.x as i64)
            .max(hi.y as i64 - lo.y as i64)
            .max(1);
        let cell = (extent / Self::SIDE + 1).max(1);
        let columns = extent / cell + 1;
        let mut index = RegionIndex {
            lo,
            cell,
            columns,
            cells: vec![Vec::new(); (columns * columns) as usize],
        };
        for (i, r) in regions.iter().enumerate() {
            if r.shape.is_empty() {
                continue;
            }
            let (a, b) = (index.key(r.lo), index.key(r.hi));
            for cy in a.1..=b.1 {
                for cx in a.0..=b.0 {
                    index.cells[(cy * columns + cx) as usize].push(i as RegionId);
                }
            }
        }
        index
    }

    fn key(&self, p: IntPoint<i32>) -> (i64, i64) {
        let at = |v: i32, lo: i32| ((v as i64 - lo as i64) / self.cell).clamp(0, self.columns - 1);
        (at(p.x, self.lo.x), at(p.y, self.lo.y))
    }

    /// The regions whose bounding boxes may hold `p`, in increasing id.
    fn candidates(&self, p: IntPoint<i32>) -> impl Iterator<Item = RegionId> + '_ {
        let inside = p.x >= self.lo.x && p.y >= self.lo.y;
        let (cx, cy) = self.key(p);
        let list: &[RegionId] = if inside && !self.cells.is_empty() {
            &self.cells[(cy * self.columns + cx) as usize]
        } else {
            &[]
        };
        list.iter().copied()
    }
}

/// Region pairs that share boundary of length at least `min_shared * r`, for
/// regions cut from one slice of the free space: neighbouring faces of one
/// planar subdivision have the same boundary segments, walked in opposite
/// directions, so shared pieces are found by exact segment keys.
fn shared_segment_adjacency(space: &Space, regions: &[Region]) -> Vec<Vec<RegionId>> {
    let mut owner: FxHashMap<(IntPoint<i32>, IntPoint<i32>), RegionId> = Default::default();
    let mut shared: FxHashMap<(RegionId, RegionId), f64> = Default::default();
    for (i, r) in regions.iter().enumerate() {
        for ring in &r.shape {
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                if a == b {
                    continue;
                }
                // The neighbour walks the segment the other way.
                if let Some(j) = owner.remove(&(b, a)) {
                    if j != i as RegionId {
                        let len = (b.x as f64 - a.x as f64).hypot(b.y as f64 - a.y as f64);
                        let key = (j.min(i as RegionId), j.max(i as RegionId));
                        *shared.entry(key).or_default() += len;
                    }
                } else {
                    owner.insert((a, b), i as RegionId);
                }
            }
        }
    }
    let min_len = min_shared_steps(space);
    let mut adj = vec![Vec::new(); regions.len()];
    for ((a, b), l) in shared {
        if l >= min_len {
            adj[a as usize].push(b);
            adj[b as usize].push(a);
        }
    }
    for v in &mut adj {
        v.sort_unstable();
    }
    adj
}

/// Pairs among the regions `ids` that share boundary of length at least
/// `min_shared * r`, each pair once (smaller id first).
///
/// Boundaries of regions that come from separate boolean operations need not
/// share vertices exactly, so shared pieces are found geometrically:
/// anti-parallel edges of two regions lying within two grid steps of each other,
/// with the length of their overlap summed per pair.
fn adjacent_pairs(
    space: &Space,
    regions: &[Region],
    ids: &[RegionId],
    wanted: impl Fn(RegionId, RegionId) -> bool,
) -> Vec<(RegionId, RegionId)> {
    struct Edge {
        region: RegionId,
        a: IntPoint<i32>,
        b: IntPoint<i32>,
        /// Cell range of the edge's bounding box.
        cells: (i32, i32, i32, i32),
    }
    let cell = (space.radius / space.grid.step() * 0.5).max(64.0);
    let to_cell = |v: i32| (v as f64 / cell).floor() as i32;
    let mut edges: Vec<Edge> = Vec::new();
    for &i in ids {
        for ring in &regions[i as usize].shape {
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                if a != b {
                    let cells = (
                        to_cell(a.x.min(b.x)),
                        to_cell(a.x.max(b.x)),
                        to_cell(a.y.min(b.y)),
                        to_cell(a.y.max(b.y)),
                    );
                    edges.push(Edge {
                        region: i,
                        a,
                        b,
                        cells,
                    });
                }
            }
        }
    }
    let mut buckets: FxHashMap<(i32, i32), Vec<u32>> = Default::default();
    for (e_idx, e) in edges.iter().enumerate() {
        let (cx0, cx1, cy0, cy1) = e.cells;
        for cx in cx0..=cx1 {
            for cy in cy0..=cy1 {
                buckets.entry((cx, cy)).or_default().push(e_idx as u32);
            }
        }
    }
    let tol = 2.0_f64;
    let overlap = |e: &Edge, f: &Edge| -> f64 {
        let (dx, dy) = ((e.b.x - e.a.x) as f64, (e.b.y - e.a.y) as f64);
        let (fx, fy) = ((f.b.x - f.a.x) as f64, (f.b.y - f.a.y) as f64);
        if dx * fx + dy * fy >= 0.0 {
            return 0.0;
        }
        let len = (dx * dx + dy * dy).sqrt();
        let flen = (fx * fx + fy * fy).sqrt();
        // Project the shorter onto the longer.
        let (base, other, blen) = if len >= flen {
            (e, f, len)
        } else {
            (f, e, flen)
        };
        let (bx, by) = (base.a.x as f64, base.a.y as f64);
        let (ux, uy) = (
            (base.b.x - base.a.x) as f64 / blen,
            (base.b.y - base.a.y) as f64 / blen,
        );
        let off = |p: IntPoint<i32>| {
            let (px, py) = (p.x as f64 - bx, p.y as f64 - by);
            (px * ux + py * uy, (py * ux - px * uy).abs())
        };
        let (t0, d0) = off(other.a);
        let (t1, d1) = off(other.b);
        if d0 > tol || d1 > tol {
            return 0.0;
        }
        let (lo, hi) = (t0.min(t1).max(0.0), t0.max(t1).min(blen));
        (hi - lo).max(0.0)
    };
    let mut shared: FxHashMap<(RegionId, RegionId), f64> = Default::default();
    for (&(cx, cy), list) in &buckets {
        for (i, &ei) in list.iter().enumerate() {
            for &ej in &list[i + 1..] {
                let (e, f) = (&edges[ei as usize], &edges[ej as usize]);
                if e.region == f.region || !wanted(e.region, f.region) {
                    continue;
                }
                // Two edges meet in several cells when both span them: count
                // the pair in the lowest cell the two share only.
                if (e.cells.0.max(f.cells.0), e.cells.2.max(f.cells.2)) != (cx, cy) {
                    continue;
                }
                let l = overlap(e, f);
                if l > 0.0 {
                    let pk = (e.region.min(f.region), e.region.max(f.region));
                    *shared.entry(pk).or_default() += l;
                }
            }
        }
    }
    let min_len = min_shared_steps(space);
    let mut pairs: Vec<(RegionId, RegionId)> = shared
        .into_iter()
        .filter(|&(_, l)| l >= min_len)
        .map(|(k, _)| k)
        .collect();
    pairs.sort_unstable();
    pairs
}

/// The shortest shared boundary, in grid steps, that makes two regions
/// adjacent: on the outer side any boundary of positive length does.
fn min_shared_steps(space: &Space) -> f64 {
    match space.bound {
        super::Bound::Inner => {
            (space.settings.min_shared * space.radius / space.grid.step()).max(8.0)
        }
        super::Bound::Outer => f64::MIN_POSITIVE,
    }
}
