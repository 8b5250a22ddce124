//! Walks on the region graph: the cheapest walk avoiding forbidden
//! positions (by several costs), the regions reachable, and a proof of
//! separation when no walk exists.

use super::graph::{RegionGraph, RegionId, Walk};
use crate::bitset::PosSet;
use crate::instance::PositionId;
use crate::search::{Bfs, best_first};
use std::collections::VecDeque;

/// In [`RegionGraph::min_weight_walk`], a region step weighs far less than
/// any position: no walk has this many regions.
const REGION_STEP: u64 = 1;
/// The cost of one unit of a position's weight there.
const WEIGHT_UNIT: u64 = 1 << 24;

/// The interference set of every region of a graph as a list of its
/// positions, one list after another (for
/// [`RegionGraph::min_weight_walk_sparse`]); it speaks of the graph as it
/// was made from, and is made again after the graph changes.
pub(crate) struct SparseInterference {
    /// Where each region's list starts in `items`, and where the last ends.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl SparseInterference {
    /// The lists of `graph`'s regions.
    pub(crate) fn of_graph(graph: &RegionGraph) -> Self {
        let mut start = Vec::with_capacity(graph.regions.len() + 1);
        let mut items = Vec::new();
        start.push(0);
        for r in &graph.regions {
            items.extend(r.interference.iter().map(|q| q as u32));
            start.push(items.len() as u32);
        }
        SparseInterference { start, items }
    }

    fn of(&self, r: RegionId) -> &[u32] {
        let r = r as usize;
        &self.items[self.start[r] as usize..self.start[r + 1] as usize]
    }
}

impl RegionGraph {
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
        self.cheapest_walk_towards(from, to, forbidden, step, |_| 0)
    }

    /// [`RegionGraph::cheapest_walk`] as A*: `estimate(r)` is a lower bound
    /// on the cost of any walk on from region `r` to the goal's, with
    /// `estimate(r) <= step(Some(r), nb) + estimate(nb)` for every step
    /// (consistent), so that the walk found costs as little as Dijkstra's.
    fn cheapest_walk_towards(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        step: impl Fn(Option<RegionId>, RegionId) -> u64,
        estimate: impl Fn(RegionId) -> u64,
    ) -> Option<Walk> {
        let s = self.position_region[from]?;
        let t = self.position_region[to]?;
        // With nothing forbidden (a way's search) no region is read for the
        // test: a cache miss per step on a table of a thousand objects.
        let open = forbidden.is_empty();
        let allowed =
            |r: RegionId| open || !self.regions[r as usize].interference.intersects(forbidden);
        if !allowed(s) || !allowed(t) {
            return None;
        }
        let found = best_first(
            self.regions.len(),
            s as usize,
            step(None, s),
            Some(t as usize),
            |r| estimate(r as RegionId),
            |_| (),
            |r, d, relax| {
                for &nb in &self.adjacency[r] {
                    // A step costs at least nothing: a neighbour already
                    // expanded, or reached as cheaply, is spared its tests.
                    if relax.improves(nb as usize, d) && allowed(nb) {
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
    /// stand on by what moving them costs. It runs as A*: every position of the
    /// goal's region that a region does not overlap is entered on the way on
    /// from there, so their weights are a consistent estimate (on the 200-object
    /// tables of density 0.3 it expands about a third fewer regions, with walks
    /// as cheap).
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
        let set = |r: RegionId| &self.regions[r as usize].interference;
        let none = PosSet::new();
        self.weighted_walk(from, to, forbidden, |a, b| {
            set(a).sum_minus(b.map_or(&none, set), weight)
        })
    }

    /// [`RegionGraph::min_weight_walk`] reading the interference sets from
    /// `sparse` (made from this graph as it is now): the same walk. On a
    /// table of a thousand objects a set spans tens of words, most of them
    /// zero, and a list of its few positions is read in one cache line.
    pub(crate) fn min_weight_walk_sparse(
        &self,
        sparse: &SparseInterference,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        weight: &dyn Fn(PositionId) -> u64,
    ) -> Option<Walk> {
        debug_assert_eq!(sparse.start.len(), self.regions.len() + 1);
        self.weighted_walk(from, to, forbidden, |a, b| {
            let minus = b.map_or(&[][..], |b| sparse.of(b));
            sparse
                .of(a)
                .iter()
                .filter(|q| !minus.contains(q))
                .map(|&q| weight(q as PositionId))
                .sum()
        })
    }

    /// The search of [`RegionGraph::min_weight_walk`], `added(a, b)` being
    /// the summed weight of the positions of region `a`'s interference set
    /// not in region `b`'s (all of them for `None`).
    fn weighted_walk(
        &self,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        added: impl Fn(RegionId, Option<RegionId>) -> u64,
    ) -> Option<Walk> {
        // Every position around the goal that a region does not overlap is
        // entered, and weighed, on the way from there.
        let goal = self.position_region[to];
        let estimate = |r: RegionId| goal.map_or(0, |t| added(t, Some(r)) * WEIGHT_UNIT);
        self.cheapest_walk_towards(
            from,
            to,
            forbidden,
            |r, nb| match r {
                None => added(nb, None) * WEIGHT_UNIT,
                Some(r) => REGION_STEP + added(nb, Some(r)) * WEIGHT_UNIT,
            },
            estimate,
        )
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
