//! Region decomposition, the paper's Alg. 1: the free space of a disc centre split
//! into connected regions of equal interference set.
//!
//! Two implementations give the same regions:
//!
//! - [`decompose`], the one the region graph uses: the free space sliced by
//!   every disc polygon in one overlay (a sweep over all segments at once), each
//!   face then labelled with the discs that contain it. This departs from the
//!   paper's literal loop for speed (one boolean operation instead of one per
//!   disc and region) and gives the same faces;
//! - [`decompose_by_splits`], the paper's loop: every region split by every disc
//!   in turn (only regions whose bounding box meets the disc's, which gives the
//!   same regions: a region outside the disc's box cannot meet the disc). Its
//!   step, [`split_region`], also adds one position to a built graph.
//!
//! # Complexity
//! [`decompose`]: one overlay of the `O(m k)` segments of `m` polygons of `k`
//! sides (`O(N log N)` in the segments and crossings `N`), then one exact
//! point test per face and nearby disc. [`decompose_by_splits`]: one boolean
//! operation per (disc, region whose box meets the disc's).

use super::interior::{
    boundary_distance3, ear_point3, inside_convex3, inside_ring3, interior_point3,
};
use super::space::Space;
use crate::bitset::PosSet;
use crate::geometry::overlay::{self, IntPoint, IntShape};

/// One region: a connected piece of free space whose points all overlap the same positions.
#[derive(Clone, Debug)]
pub(crate) struct Region {
    /// Outer ring then holes, on the grid of the [`Space`].
    pub(crate) shape: IntShape,
    /// The positions whose disc `D(p)` covers the region: the paper's `I(r)`.
    pub(crate) interference: PosSet,
    /// Bounding box, lower corner.
    pub(crate) lo: IntPoint<i32>,
    /// Bounding box, upper corner.
    pub(crate) hi: IntPoint<i32>,
    /// Area in plane units.
    pub(crate) area: f64,
    /// The layer of the region graph the region belongs to (its [`Space`]'s).
    pub(crate) layer: usize,
    /// For a turn node of objects of any shape (a region with no shape):
    /// where and how the object turns, from this region's layer to another.
    pub(crate) turn: Option<super::turns::Turn>,
}

impl Region {
    pub(crate) fn new(shape: IntShape, interference: PosSet, space: &Space) -> Self {
        let (lo, hi) = overlay::shape_bbox(&shape);
        let step = space.grid.step();
        let area = overlay::shape_area2(&shape) as f64 * 0.5 * step * step;
        Region {
            shape,
            interference,
            lo,
            hi,
            area,
            layer: space.layer,
            turn: None,
        }
    }

    /// Whether the bounding boxes of the region and of `(lo, hi)` meet.
    pub(crate) fn bbox_meets(&self, lo: IntPoint<i32>, hi: IntPoint<i32>) -> bool {
        self.lo.x <= hi.x && lo.x <= self.hi.x && self.lo.y <= hi.y && lo.y <= self.hi.y
    }
}

/// Checks a deadline during long computations.
pub(crate) trait Interrupt {
    /// Whether the computation should stop now.
    fn should_stop(&self) -> bool;
}

impl Interrupt for () {
    fn should_stop(&self) -> bool {
        false
    }
}

/// What one disc does to one region.
pub(crate) enum Split {
    /// The disc misses the region.
    Outside,
    /// The region lies inside the disc: only its interference set grows.
    Inside,
    /// The disc cuts the region into these pieces (slivers dropped; possibly none).
    Pieces(Vec<Region>),
}

/// Splits region `r` by the disc polygon of position `p` (the step of Alg. 1).
pub(crate) fn split_region(r: &Region, p: usize, space: &Space) -> Split {
    let disc = &space.discs[p];
    let (lo, hi) = overlay::ring_bbox(disc);
    if !r.bbox_meets(lo, hi) {
        return Split::Outside;
    }
    // The plain test knows the regular polygons of discs only.
    if space.shaped.is_none()
        && let Some(split) = plain_split(r, disc, lo, hi)
    {
        return split;
    }
    // A body's polygon is convex for a convex outline: decided exactly
    // without a boolean operation where nothing touches.
    if space.shaped.is_some()
        && let Some(split) = convex_split(r, disc)
    {
        return split;
    }
    let (inside, outside) = overlay::split(&r.shape, disc);
    if inside.is_empty() {
        return Split::Outside;
    }
    if outside.is_empty() && inside.len() == 1 {
        return Split::Inside;
    }
    let min_area = space.settings.min_area * space.radius * space.radius;
    let with_p = r.interference.with(p);
    let mut pieces: Vec<Region> = inside
        .into_iter()
        .map(|s| Region::new(s, with_p.clone(), space))
        .collect();
    pieces.extend(
        outside
            .into_iter()
            .map(|s| Region::new(s, r.interference.clone(), space)),
    );
    pieces.retain(|x| x.area >= min_area);
    Split::Pieces(pieces)
}

/// The split of region `r` by the convex polygon `disc` (bounding box
/// `lo..hi`) when it is decided without a boolean operation, exactly:
/// [`Split::Inside`] when every vertex of the region's outer ring lies in the
/// closed polygon (which is convex, so it holds the whole ring), and
/// [`Split::Outside`] when no edge of the region comes within the circle
/// round the polygon and a vertex of the polygon lies outside the region (the
/// polygon, meeting no edge, is then outside altogether). `None`: the
/// boolean operation decides.
fn plain_split(
    r: &Region,
    disc: &[IntPoint<i32>],
    lo: IntPoint<i32>,
    hi: IntPoint<i32>,
) -> Option<Split> {
    // A region cut to slivers keeps its id with no shape: the boolean
    // operation finds nothing inside it.
    let outer = r.shape.first()?;
    let k = disc.len();
    let (cx, cy) = (
        0.5 * (lo.x as f64 + hi.x as f64),
        0.5 * (lo.y as f64 + hi.y as f64),
    );
    // The polygon is a disc's: regular round its centre, the middle of its
    // bounding box (up to the grid's rounding). It lies within `far_r` of
    // that centre and, convex round it, holds the disc of radius `near_r`
    // (the least distance to the lines of its edges); four grid steps spare
    // for the rounding of these floating-point distances.
    let (mut out_sq, mut in_sq) = (0.0f64, f64::INFINITY);
    for i in 0..k {
        let (a, b) = (disc[i], disc[(i + 1) % k]);
        let (ax, ay) = (a.x as f64 - cx, a.y as f64 - cy);
        out_sq = out_sq.max(ax * ax + ay * ay);
        let (ex, ey) = (b.x as f64 - a.x as f64, b.y as f64 - a.y as f64);
        let len_sq = ex * ex + ey * ey;
        if len_sq > 0.0 {
            let cross = ey * ax - ex * ay;
            in_sq = in_sq.min(cross * cross / len_sq);
        }
    }
    let far_r = out_sq.sqrt() + 4.0;
    let near_r = in_sq.sqrt() - 4.0;
    let ccw = overlay::ring_area2(disc) > 0;
    let in_disc = |v: &IntPoint<i32>| {
        let (dx, dy) = (v.x as f64 - cx, v.y as f64 - cy);
        let d_sq = dx * dx + dy * dy;
        if near_r > 0.0 && d_sq < near_r * near_r {
            return true;
        }
        if d_sq > far_r * far_r {
            return false;
        }
        (0..k).all(|i| {
            let (a, b) = (disc[i], disc[(i + 1) % k]);
            let cross = overlay::orient(a, b, *v);
            if ccw { cross >= 0 } else { cross <= 0 }
        })
    };
    if outer.iter().all(in_disc) {
        return Some(Split::Inside);
    }
    let c = crate::geometry::Point::new(cx, cy);
    let far_sq = far_r * far_r;
    let far = r.shape.iter().all(|ring| {
        let n = ring.len();
        (0..n).all(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let pa = crate::geometry::Point::new(a.x as f64, a.y as f64);
            let pb = crate::geometry::Point::new(b.x as f64, b.y as f64);
            crate::geometry::point_segment_distance_sq(c, pa, pb) > far_sq
        })
    });
    (far && !overlay::shape_contains(&r.shape, disc[0])).then_some(Split::Outside)
}

/// The split of region `r` by `ring` when the ring is convex and the answer
/// needs no boolean operation, exactly (integer orientation tests):
/// [`Split::Inside`] when every vertex of the region's outer ring lies in the
/// closed polygon; [`Split::Outside`] when no edge of the region meets the
/// polygon's boundary (not even touching), no vertex of the region lies in
/// it and a vertex of the polygon lies outside the region. `None` otherwise
/// (a ring that is not convex, a cut, a touch): the boolean operation decides.
fn convex_split(r: &Region, ring: &[IntPoint<i32>]) -> Option<Split> {
    let outer = r.shape.first()?;
    let k = ring.len();
    if k < 3 {
        return None;
    }
    let sign: i64 = if overlay::ring_area2(ring) > 0 { 1 } else { -1 };
    let convex =
        (0..k).all(|i| sign * overlay::orient(ring[i], ring[(i + 1) % k], ring[(i + 2) % k]) >= 0);
    if !convex {
        return None;
    }
    let inside = |v: IntPoint<i32>| {
        (0..k).all(|i| sign * overlay::orient(ring[i], ring[(i + 1) % k], v) >= 0)
    };
    if outer.iter().all(|&v| inside(v)) {
        return Some(Split::Inside);
    }
    for contour in &r.shape {
        let n = contour.len();
        for i in 0..n {
            let (a, b) = (contour[i], contour[(i + 1) % n]);
            if inside(a) {
                return None;
            }
            if (0..k).any(|j| overlay::segments_meet(a, b, ring[j], ring[(j + 1) % k])) {
                return None;
            }
        }
    }
    (!overlay::shape_contains(&r.shape, ring[0])).then_some(Split::Outside)
}

/// Alg. 1 as the paper writes it: every region split by the disc of every
/// position in turn. Returns `None` when `interrupt` asks to stop.
pub(crate) fn decompose_by_splits(space: &Space, interrupt: &dyn Interrupt) -> Option<Vec<Region>> {
    let min_area = space.settings.min_area * space.radius * space.radius;
    let mut regions: Vec<Region> = space
        .free
        .iter()
        .map(|s| Region::new(s.clone(), PosSet::new(), space))
        .filter(|r| r.area >= min_area)
        .collect();
    let mut seen_centres: rustc_hash::FxHashMap<(u64, u64, u64), usize> = Default::default();
    for p in 0..space.num_positions() {
        if interrupt.should_stop() {
            return None;
        }
        // A position at exactly the same place as an earlier one (one object's goal on
        // another's start) covers exactly the same regions: label them, split nothing.
        let key = space.polygon_key(p);
        if let Some(&q) = seen_centres.get(&key) {
            for r in &mut regions {
                if r.interference.contains(q) {
                    r.interference.insert(p);
                }
            }
            continue;
        }
        seen_centres.insert(key, p);
        let mut next: Vec<Region> = Vec::with_capacity(regions.len() + 8);
        for mut r in regions.drain(..) {
            match split_region(&r, p, space) {
                Split::Outside => next.push(r),
                Split::Inside => {
                    r.interference.insert(p);
                    next.push(r);
                }
                Split::Pieces(pieces) => next.extend(pieces),
            }
        }
        regions = next;
    }
    Some(regions)
}

/// Alg. 1 in one sweep: the free space sliced by every disc polygon at once
/// (one overlay), each face then labelled with the discs that contain it.
/// Returns `None` when `interrupt` asks to stop.
pub(crate) fn decompose(space: &Space, interrupt: &dyn Interrupt) -> Option<Vec<Region>> {
    use i_overlay::core::fill_rule::FillRule;
    use i_overlay::string::overlay::StringOverlay;
    use i_overlay::string::rule::StringRule;
    let min_area = space.settings.min_area * space.radius * space.radius;
    let capacity: usize = space.free.iter().flatten().map(Vec::len).sum::<usize>()
        + space.discs.iter().map(Vec::len).sum::<usize>();
    let mut ov: StringOverlay<i32> = StringOverlay::new(capacity);
    ov.add_shape_source(&space.free);
    let mut seen: rustc_hash::FxHashSet<(u64, u64, u64)> = Default::default();
    for (p, disc) in space.discs.iter().enumerate() {
        if seen.insert(space.polygon_key(p)) {
            ov.add_string_contour(disc);
        }
    }
    if interrupt.should_stop() {
        return None;
    }
    // Collinear points are kept so that neighbouring faces share their
    // boundary segments exactly (see `graph::shared_segment_adjacency`).
    let options = i_overlay::core::overlay::IntOverlayOptions {
        preserve_output_collinear: true,
        ..Default::default()
    };
    let faces = match ov.build_graph_view(FillRule::NonZero) {
        Some(g) => g.extract_shapes_custom(StringRule::Slice, options),
        None => Vec::new(),
    };
    if interrupt.should_stop() {
        return None;
    }
    // Discs by grid cell of their bounding box, for the labelling.
    let cell = (4.0 * space.disc_radius / space.grid.step()).max(1.0);
    let key = |x: i32, y: i32| {
        (
            (x as f64 / cell).floor() as i64,
            (y as f64 / cell).floor() as i64,
        )
    };
    let mut buckets: rustc_hash::FxHashMap<(i64, i64), Vec<usize>> = Default::default();
    for (p, disc) in space.discs.iter().enumerate() {
        let (lo, hi) = overlay::ring_bbox(disc);
        let (a, b) = (key(lo.x, lo.y), key(hi.x, hi.y));
        for i in a.0..=b.0 {
            for j in a.1..=b.1 {
                buckets.entry((i, j)).or_default().push(p);
            }
        }
    }
    // Where a point (three times, on the grid) lies against the polygon of disc
    // `p`: the polygon lies between the disc's inradius and circumradius, so
    // the distance to the centre decides away from that annulus; inside it the
    // exact test decides, or `Unsure` when `careful` and the point is within
    // the slice's rounding of the boundary.
    let spans: Vec<(f64, f64)> = (0..space.num_positions())
        .map(|p| {
            let (near, far) = space.polygon_radii(p);
            (
                3.0 * near / space.grid.step(),
                3.0 * far / space.grid.step(),
            )
        })
        .collect();
    let centres3: Vec<(f64, f64)> = space
        .centres
        .iter()
        .map(|&c| {
            let g = space.grid.to_int(c);
            (3.0 * g.x as f64, 3.0 * g.y as f64)
        })
        .collect();
    let side = |p: usize, s: (i64, i64), careful: bool| -> Side {
        let (cx, cy) = centres3[p];
        let (r_in, r_out) = spans[p];
        let d = (s.0 as f64 - cx).hypot(s.1 as f64 - cy);
        // Grid rounding of the polygon's vertices moves them by under a step.
        let slack = 3.0 * 2.0 + LABEL_CLEARANCE;
        if d < r_in - slack {
            return Side::In;
        }
        if d > r_out + slack {
            return Side::Out;
        }
        let ring = &space.discs[p];
        if careful && boundary_distance3(ring, s) <= LABEL_CLEARANCE {
            return Side::Unsure;
        }
        let inside = if space.polygon_convex(p) {
            inside_convex3(ring, s)
        } else {
            inside_ring3(ring, s)
        };
        if inside { Side::In } else { Side::Out }
    };
    let mut regions = Vec::with_capacity(faces.len());
    for (k, face) in faces.into_iter().enumerate() {
        if k % INTERRUPT_STRIDE == INTERRUPT_STRIDE - 1 && interrupt.should_stop() {
            return None;
        }
        let area2 = overlay::shape_area2(&face);
        if (area2 as f64) * 0.5 * space.grid.step().powi(2) < min_area {
            continue;
        }
        let candidates = |s: (i64, i64)| {
            buckets
                .get(&key((s.0 / 3) as i32, (s.1 / 3) as i32))
                .map(Vec::as_slice)
                .unwrap_or(&[])
        };
        // A cheap interior point first; the centroid of the largest triangle
        // when that one lies too close to a disc's boundary to be told apart
        // from the rounding of the slice.
        let clear = |s: (i64, i64)| {
            candidates(s)
                .iter()
                .all(|&p| side(p, s, true) != Side::Unsure)
        };
        let s = match ear_point3(&face) {
            Some(s) if clear(s) => s,
            _ => match interior_point3(&face) {
                Some(s) => s,
                None => continue,
            },
        };
        let mut set = PosSet::new();
        for &p in candidates(s) {
            if side(p, s, false) == Side::In {
                set.insert(p);
            }
        }
        regions.push(Region::new(face, set, space));
    }
    Some(regions)
}

/// Faces labelled between two reads of the interrupt: each costs microseconds.
const INTERRUPT_STRIDE: usize = 64;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    In,
    Out,
    Unsure,
}

/// Grid steps (times three) a labelling point must keep from every disc's
/// boundary: the slice rounds each crossing to the grid, so a face's boundary
/// may stray from a disc's polygon by a step.
const LABEL_CLEARANCE: f64 = 3.0 * 4.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateSpec, generate};

    /// The spaces and regions of three generated tables of discs (densities
    /// 0.2 to 0.35), from `seed` on.
    fn tables(seed: u64) -> Vec<(Space, Vec<Region>)> {
        [(8, 0.2), (12, 0.3), (20, 0.35)]
            .into_iter()
            .enumerate()
            .map(|(k, (n, d))| {
                let inst = generate(&GenerateSpec {
                    objects: n,
                    density: d,
                    seed: seed + k as u64,
                    workspace_width: None,
                    sizes: Vec::new(),
                    shapes: Vec::new(),
                })
                .unwrap();
                let space = crate::regions::testing::space(&inst, Default::default());
                let regions = decompose(&space, &()).unwrap();
                (space, regions)
            })
            .collect()
    }

    /// Requires the boolean operation to agree with a verdict `split` on
    /// region `r` cut by `ring`; counts the verdict in `inside` or `outside`.
    fn agrees(
        r: &Region,
        ring: &[IntPoint<i32>],
        split: Split,
        inside: &mut usize,
        outside: &mut usize,
    ) {
        let (ins, outs) = overlay::split(&r.shape, ring);
        match split {
            Split::Inside => {
                *inside += 1;
                assert!(outs.is_empty() && ins.len() == 1);
            }
            Split::Outside => {
                *outside += 1;
                assert!(ins.is_empty());
            }
            Split::Pieces(_) => unreachable!(),
        }
    }

    /// Where the plain test decides, the boolean operation agrees: on every
    /// region of generated tables, against the disc of every position.
    #[test]
    fn the_plain_split_agrees_with_the_boolean_operation() {
        let (mut decided, mut inside, mut outside) = (0, 0, 0);
        for (space, regions) in tables(7) {
            for r in &regions {
                for disc in &space.discs {
                    let (lo, hi) = overlay::ring_bbox(disc);
                    if !r.bbox_meets(lo, hi) {
                        continue;
                    }
                    let Some(split) = plain_split(r, disc, lo, hi) else {
                        continue;
                    };
                    decided += 1;
                    agrees(r, disc, split, &mut inside, &mut outside);
                }
            }
        }
        assert!(
            inside > 50 && outside > 50,
            "{decided}: {inside} in, {outside} out"
        );
    }

    /// Where the convex test decides, the boolean operation agrees: on every
    /// region of generated tables, against the polygon of every position and
    /// against long thin rectangles at every angle through each of them (the
    /// polygons of sticks), and it decides most of them.
    #[test]
    fn the_convex_split_agrees_with_the_boolean_operation() {
        let (mut tried, mut inside, mut outside) = (0, 0, 0);
        for (space, regions) in tables(17) {
            let mut cutters: Vec<Vec<IntPoint<i32>>> = space.discs.clone();
            for (j, disc) in space.discs.iter().enumerate() {
                let (lo, hi) = overlay::ring_bbox(disc);
                let (cx, cy) = (
                    (lo.x as f64 + hi.x as f64) / 2.0,
                    (lo.y as f64 + hi.y as f64) / 2.0,
                );
                let (half_l, half_w) = ((hi.x - lo.x) as f64 * 1.5, (hi.x - lo.x) as f64 * 0.2);
                let t = 0.7 * j as f64;
                let (c, s) = (t.cos(), t.sin());
                let mut ring: Vec<IntPoint<i32>> =
                    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                        .iter()
                        .map(|&(u, v)| {
                            let (x, y) = (u * half_l, v * half_w);
                            IntPoint::new(
                                (cx + c * x - s * y).round() as i32,
                                (cy + s * x + c * y).round() as i32,
                            )
                        })
                        .collect();
                if j % 2 == 1 {
                    ring.reverse(); // either orientation
                }
                cutters.push(ring);
            }
            // A ring that is not convex is left to the boolean operation.
            let notch = {
                let (lo, hi) = overlay::ring_bbox(&space.discs[0]);
                let m = IntPoint::new((lo.x + hi.x) / 2, (lo.y + hi.y) / 2);
                vec![
                    lo,
                    IntPoint::new(hi.x, lo.y),
                    m,
                    IntPoint::new(hi.x, hi.y),
                    IntPoint::new(lo.x, hi.y),
                ]
            };
            for r in regions.iter().filter(|r| !r.shape.is_empty()) {
                assert!(convex_split(r, &notch).is_none());
                for ring in &cutters {
                    let (lo, hi) = overlay::ring_bbox(ring);
                    if !r.bbox_meets(lo, hi) {
                        continue;
                    }
                    tried += 1;
                    let Some(split) = convex_split(r, ring) else {
                        continue;
                    };
                    agrees(r, ring, split, &mut inside, &mut outside);
                }
            }
        }
        assert!(
            inside > 50 && outside > 50 && inside + outside > tried / 3,
            "{tried}: {inside} in, {outside} out"
        );
    }
}
