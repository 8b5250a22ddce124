//! Which regions are adjacent (share boundary of positive length), and an
//! index of the regions by place for locating many points at once.

use super::decompose::Region;
use super::graph::RegionId;
use super::space::Space;
use crate::geometry::overlay::IntPoint;
use rustc_hash::FxHashMap;

/// The regions by the cells of a uniform grid that their bounding boxes
/// meet, for locating many points at once: the regions that may hold a
/// point are those of its cell, in increasing id (the order a scan of every
/// region has).
pub(super) struct RegionIndex {
    lo: IntPoint<i32>,
    cell: i64,
    columns: i64,
    /// Cell `c` lists `ids[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    ids: Vec<RegionId>,
}

impl RegionIndex {
    /// At most this many cells along the longer side of the regions'
    /// bounding box: a region spanning the whole table is listed in at most
    /// this many squared.
    const MAX_SIDE: i64 = 512;

    /// About two cells a side per region's square root, so that a small
    /// graph builds a small grid and a large one cells of few regions.
    pub(super) fn new(regions: &[Region]) -> Self {
        let live = || {
            regions
                .iter()
                .enumerate()
                .filter(|(_, r)| !r.shape.is_empty())
        };
        let mut lo = IntPoint::new(i32::MAX, i32::MAX);
        let mut hi = IntPoint::new(i32::MIN, i32::MIN);
        for (_, r) in live() {
            lo = IntPoint::new(lo.x.min(r.lo.x), lo.y.min(r.lo.y));
            hi = IntPoint::new(hi.x.max(r.hi.x), hi.y.max(r.hi.y));
        }
        let extent = (hi.x as i64 - lo.x as i64)
            .max(hi.y as i64 - lo.y as i64)
            .max(1);
        let side = ((2.0 * (live().count() as f64).sqrt()).ceil() as i64).clamp(1, Self::MAX_SIDE);
        let cell = (extent / side + 1).max(1);
        let columns = extent / cell + 1;
        let mut index = RegionIndex {
            lo,
            cell,
            columns,
            starts: vec![0; (columns * columns) as usize + 1],
            ids: Vec::new(),
        };
        let span = |index: &RegionIndex, r: &Region| {
            let (a, b) = (index.key(r.lo), index.key(r.hi));
            (a.1..=b.1).flat_map(move |cy| (a.0..=b.0).map(move |cx| (cy * columns + cx) as usize))
        };
        for (_, r) in live() {
            for c in span(&index, r) {
                index.starts[c + 1] += 1;
            }
        }
        for c in 1..index.starts.len() {
            index.starts[c] += index.starts[c - 1];
        }
        let mut fill = index.starts.clone();
        index.ids = vec![0; *index.starts.last().unwrap_or(&0) as usize];
        for (i, r) in live() {
            for c in span(&index, r).collect::<Vec<_>>() {
                index.ids[fill[c] as usize] = i as RegionId;
                fill[c] += 1;
            }
        }
        index
    }

    fn key(&self, p: IntPoint<i32>) -> (i64, i64) {
        let at = |v: i32, lo: i32| ((v as i64 - lo as i64) / self.cell).clamp(0, self.columns - 1);
        (at(p.x, self.lo.x), at(p.y, self.lo.y))
    }

    /// The regions whose bounding boxes may hold `p`, in increasing id.
    pub(super) fn candidates(&self, p: IntPoint<i32>) -> impl Iterator<Item = RegionId> + '_ {
        let inside = p.x >= self.lo.x && p.y >= self.lo.y;
        let (cx, cy) = self.key(p);
        let list: &[RegionId] = if inside && self.starts.len() > 1 {
            let c = (cy * self.columns + cx) as usize;
            &self.ids[self.starts[c] as usize..self.starts[c + 1] as usize]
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
pub(super) fn shared_segment_adjacency(space: &Space, regions: &[Region]) -> Vec<Vec<RegionId>> {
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
/// `min_shared * r`, each pair once (smaller id first), among the pairs with
/// at least one region that `wanted` names.
///
/// Boundaries of regions that come from separate boolean operations need not
/// share vertices exactly, so shared pieces are found geometrically:
/// anti-parallel edges of two regions lying within two grid steps of each other,
/// with the length of their overlap summed per pair.
pub(super) fn adjacent_pairs(
    space: &Space,
    regions: &[Region],
    ids: &[RegionId],
    wanted: impl Fn(RegionId) -> bool,
) -> Vec<(RegionId, RegionId)> {
    struct Edge {
        region: RegionId,
        /// Whether `wanted` names the edge's region.
        wanted: bool,
        a: IntPoint<i32>,
        b: IntPoint<i32>,
        /// Cell range of the edge's bounding box.
        cells: (i32, i32, i32, i32),
    }
    let mut edges: Vec<Edge> = Vec::new();
    let (mut lo, mut hi) = (
        IntPoint::new(i32::MAX, i32::MAX),
        IntPoint::new(i32::MIN, i32::MIN),
    );
    for &i in ids {
        let r = &regions[i as usize];
        if r.shape.is_empty() {
            continue;
        }
        lo = IntPoint::new(lo.x.min(r.lo.x), lo.y.min(r.lo.y));
        hi = IntPoint::new(hi.x.max(r.hi.x), hi.y.max(r.hi.y));
        let named = wanted(i);
        for ring in &r.shape {
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                if a != b {
                    edges.push(Edge {
                        region: i,
                        wanted: named,
                        a,
                        b,
                        cells: (0, 0, 0, 0),
                    });
                }
            }
        }
    }
    // Cells of half the mover's radius, or smaller where the edges are dense
    // (a long body's reach spans many short edges): about four edges a cell
    // on average, so that each cell's pairs stay few. Pairs do not depend on
    // the cell size (each is counted in the lowest cell the two share).
    let spread = (hi.x as f64 - lo.x as f64).max(1.0) * (hi.y as f64 - lo.y as f64).max(1.0);
    let dense = (4.0 * spread / edges.len().max(1) as f64).sqrt();
    let cell = (space.radius / space.grid.step() * 0.5)
        .min(dense)
        .max(64.0);
    let to_cell = |v: i32| (v as f64 / cell).floor() as i32;
    for e in &mut edges {
        let (a, b) = (e.a, e.b);
        e.cells = (
            to_cell(a.x.min(b.x)),
            to_cell(a.x.max(b.x)),
            to_cell(a.y.min(b.y)),
            to_cell(a.y.max(b.y)),
        );
    }
    // Only pairs with a wanted edge count: wanted edges fill the cells, and
    // the others join only the cells a wanted edge is in, apart from them.
    let mut buckets: FxHashMap<(i32, i32), (Vec<u32>, Vec<u32>)> = Default::default();
    for pass_wanted in [true, false] {
        for (e_idx, e) in edges.iter().enumerate() {
            if e.wanted != pass_wanted {
                continue;
            }
            let (cx0, cx1, cy0, cy1) = e.cells;
            for cx in cx0..=cx1 {
                for cy in cy0..=cy1 {
                    if pass_wanted {
                        buckets.entry((cx, cy)).or_default().0.push(e_idx as u32);
                    } else if let Some(b) = buckets.get_mut(&(cx, cy)) {
                        b.1.push(e_idx as u32);
                    }
                }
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
    // Edges along each other (within the tolerance) have boxes that come
    // within it of each other.
    let apart = |e: &Edge, f: &Edge| {
        e.a.x.max(e.b.x) + 3 < f.a.x.min(f.b.x) || e.a.y.max(e.b.y) + 3 < f.a.y.min(f.b.y)
    };
    for (&(cx, cy), (wanted_here, others_here)) in &buckets {
        for (i, &ei) in wanted_here.iter().enumerate() {
            let e = &edges[ei as usize];
            for &ej in wanted_here[i + 1..].iter().chain(others_here) {
                let f = &edges[ej as usize];
                if e.region == f.region || apart(e, f) || apart(f, e) {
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
