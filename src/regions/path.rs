//! Exact paths: a polyline for the moving centre, checked with exact
//! distances (not with the polygons that found it).
//!
//! The cheapest way that works is taken: the straight segment when it keeps
//! clear of every occupied disc and wall; else a detour round the discs near
//! it (the shortest path over the corners of polygons drawn round them, each
//! leg checked exactly); else the shortest path inside the regions of a walk
//! of the region graph and the allowed regions around them (they lie in the
//! conservative free space left by the occupied positions, so a path inside
//! them is clear); else the shortest path in the whole conservative free space
//! left by the occupied positions. The first two are distance tests; the third
//! a union of a few region polygons; only the last subtracts every occupied
//! disc from the free space.

use super::graph::RegionGraph;
use super::space::Space;
use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::clearance::End;
use crate::geometry::overlay::{self, IntPoint, IntShape};
use crate::instance::PositionId;
use crate::search::{OrdF64, best_first};
use i_triangle::int::triangulatable::IntTriangulatable;
use std::cmp::Reverse;

/// Why no exact path could be produced.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub(crate) enum RealizeError {
    /// The source or target anchor is not in the free space left by the occupied positions.
    #[error("position {0} is not in the free space")]
    Blocked(PositionId),
    /// The two anchors lie in different connected pieces of the free space.
    #[error("positions {0} and {1} are not connected")]
    Disconnected(PositionId, PositionId),
    /// A polyline was found but failed the exact check (a rounding defect).
    #[error("the path found from {0} to {1} fails the exact clearance check")]
    Unverified(PositionId, PositionId),
    /// The caller's deadline passed before every move had its path.
    #[error("the time limit passed before every move had an exact path")]
    Interrupted,
}

/// A polyline for a disc moving from position `from` to position `to` of
/// `graph` while the positions in `occupied` hold other discs (see the module
/// doc for how it is found). The polyline starts exactly at the centre of
/// `from`, ends exactly at the centre of `to`, and keeps at least `2r` from
/// every occupied centre and `r` from every wall, checked exactly.
///
/// # Errors
/// [`RealizeError`] when the free space does not join the two positions.
pub(crate) fn realize(
    graph: &RegionGraph,
    from: PositionId,
    to: PositionId,
    occupied: &PosSet,
) -> Result<Vec<Point>, RealizeError> {
    realize_trying(graph, from, to, occupied, None)
}

/// [`realize`] that, when the straight segment is not clear, first tries
/// `kept` (a polyline from `from` to `to` found before, for other discs): it
/// is returned when each of its segments passes the exact test of the straight
/// segment against the discs in `occupied`.
///
/// # Errors
/// As [`realize`].
pub(crate) fn realize_trying(
    graph: &RegionGraph,
    from: PositionId,
    to: PositionId,
    occupied: &PosSet,
    kept: Option<&[Point]>,
) -> Result<Vec<Point>, RealizeError> {
    let space = graph.layer_of(from);
    let (src, dst) = (space.centres[from], space.centres[to]);
    if from == to || src == dst {
        return Ok(vec![src, dst]);
    }
    let others: Vec<(Point, f64)> = occupied.iter().map(|q| space.disc_at(q)).collect();
    if space.segment_clear(src, dst, others.iter().copied()) {
        return Ok(vec![src, dst]);
    }
    if let Some(path) = kept.filter(|path| {
        path.windows(2)
            .all(|leg| space.segment_clear(leg[0], leg[1], others.iter().copied()))
    }) {
        return Ok(path.to_vec());
    }
    if let Some(path) = detour(space, src, dst, &others) {
        return Ok(path);
    }
    if let Some(walk) = graph.walk(from, to, occupied)
        && let Some(path) = path_along(graph, &walk.regions, occupied, from, to, &others)
    {
        return Ok(path);
    }
    realize_in(space, from, to, occupied, &others)
}

/// Corners of the polygon drawn round each disc for a detour: the polygon
/// reaches 15% beyond the disc, a detour 2% longer than with 8 corners on
/// tables of 500 objects, found in two thirds of the time.
const DETOUR_SIDES: usize = 6;
/// How much farther than `2r` the detour polygons' sides keep from a disc's
/// centre, relative to `2r`: rounding may bring a corner that close but never
/// into the disc.
const DETOUR_MARGIN: f64 = 1e-6;
/// Most discs a detour goes round (rounds of growth included); past them the
/// region graph decides. On the 500-object table of the README no detour
/// needs more than 120 (60 sent 44 of its 500 moves to the region graph, with
/// paths 9% longer in all and twice the corners, and took a third more time).
const DETOUR_DISCS: usize = 120;
/// Most rounds of growth of a detour's set of discs.
const DETOUR_ROUNDS: usize = 12;

/// A short path from `src` to `dst` round the occupied discs: the shortest
/// path (A*) over the corners of polygons circumscribing a disc of radius
/// `(r + r_j) (1 + DETOUR_MARGIN)` round each of a set of discs `j`, first those in the way of the
/// straight segment; when a leg of that path meets another disc, that disc
/// joins the set and the search runs again. Each leg is checked against the
/// set and the walls while searching, and against every occupied disc at the
/// end. `None` when the set grows too large or no such path exists (the walls
/// or a crowd in the way).
fn detour(space: &Space, src: Point, dst: Point, others: &[(Point, f64)]) -> Option<Vec<Point>> {
    let reach = |rj: f64| (space.radius + rj) * (1.0 + DETOUR_MARGIN);
    let widest = others.iter().map(|o| reach(o.1)).fold(0.0, f64::max);
    let in_way = |a: Point, b: Point| -> Vec<usize> {
        let segment = crate::geometry::clearance::NearSegment::new(a, b, widest);
        (0..others.len())
            .filter(|&k| segment.near_within(others[k].0, reach(others[k].1)))
            .collect()
    };
    let mut set: Vec<usize> = in_way(src, dst);
    for _ in 0..DETOUR_ROUNDS {
        if set.is_empty() || set.len() > DETOUR_DISCS {
            return None;
        }
        let discs: Vec<(Point, f64)> = set.iter().map(|&k| others[k]).collect();
        let path = shortest_round(space, src, dst, &discs)?;
        let mut met: Vec<usize> = path
            .windows(2)
            .flat_map(|w| in_way(w[0], w[1]))
            .filter(|k| !set.contains(k))
            .collect();
        if met.is_empty() {
            return Some(path);
        }
        met.sort_unstable();
        met.dedup();
        set.extend(met);
    }
    None
}

/// The shortest path from `src` to `dst` over the corners of the detour
/// polygons round `discs` (each disc's centre and radius), every leg clear
/// of `discs` and the walls.
fn shortest_round(
    space: &Space,
    src: Point,
    dst: Point,
    discs: &[(Point, f64)],
) -> Option<Vec<Point>> {
    // Each corner's place among the walls is found once: legs between the
    // same corners are tried many times.
    let clear = |a: End, b: End| space.leg_clear(a, b, discs.iter().copied());
    let reach = |rj: f64| (space.radius + rj) * (1.0 + DETOUR_MARGIN);
    let polygons: Vec<Vec<Point>> = discs
        .iter()
        .map(|&(c, rj)| crate::geometry::disc::circumscribed_polygon(c, reach(rj), DETOUR_SIDES))
        .collect();
    let mut nodes = vec![space.end(src), space.end(dst)];
    nodes.extend(
        polygons
            .iter()
            .flatten()
            .map(|&v| space.end(v))
            .filter(|&v| clear(v, v)),
    );
    // Where a disc stands near a wall, the way between them hugs the wall: a
    // corner `r` from the wall, level with the disc, and where the disc's
    // polygon crosses the line `r` from the wall, the crossing (the corner
    // beyond the line is out of reach; the crossing, on the polygon's side,
    // keeps the leg to it outside the disc).
    let r = space.radius * (1.0 + DETOUR_MARGIN);
    for wall in &space.walls.rings {
        for (a, b) in crate::geometry::ring_edges(wall) {
            let along = b.minus(a);
            let len = along.dot(along).sqrt();
            if len == 0.0 {
                continue;
            }
            let (u, normal) = (
                along.scale(1.0 / len),
                Point::new(-along.y / len, along.x / len),
            );
            for (&(c, rj), corners) in discs.iter().zip(&polygons) {
                let t = c.minus(a).dot(u);
                if !(0.0..=len).contains(&t)
                    || crate::geometry::point_segment_distance(c, a, b) > reach(rj) + 2.0 * r
                {
                    continue;
                }
                let foot = a.plus(u.scale(t));
                nodes.extend(
                    [foot.plus(normal.scale(r)), foot.minus(normal.scale(r))]
                        .into_iter()
                        .map(|v| space.end(v))
                        .filter(|&v| clear(v, v)),
                );
                let side = if c.minus(a).dot(normal) >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                let beyond = |p: Point| side * p.minus(a).dot(normal) - r;
                nodes.extend(
                    crate::geometry::ring_edges(corners)
                        .filter_map(|(p, q)| {
                            let (dp, dq) = (beyond(p), beyond(q));
                            ((dp < 0.0) != (dq < 0.0))
                                .then(|| p.plus(q.minus(p).scale(dp / (dp - dq))))
                        })
                        .map(|v| space.end(v))
                        .filter(|&v| clear(v, v)),
                );
            }
        }
    }
    // A* over the corners, a leg checked only when it would shorten the way
    // to the corner it reaches (most legs never would). (Checking legs only
    // as they leave the queue instead pushes every leg of every corner taken:
    // the same paths, with 8% more instructions in all on the 30-object bench
    // table.)
    let m = nodes.len();
    let at = |v: usize| nodes[v].point();
    // Lengths as plain square roots: no overflow can happen at a table's
    // scale, and `hypot` costs several times more in this loop.
    let length = |p: Point, q: Point| {
        let d = p.minus(q);
        (d.x * d.x + d.y * d.y).sqrt()
    };
    let h: Vec<f64> = (0..m).map(|v| length(at(v), dst)).collect();
    let found = best_first(
        m,
        0,
        OrdF64(0.0),
        Some(1),
        |v| OrdF64(h[v]),
        |_| (),
        |v, g, relax| {
            for w in 1..m {
                let gw = OrdF64(g.0 + length(at(v), at(w)));
                if relax.improves(w, gw) && clear(nodes[v], nodes[w]) {
                    relax.offer(w, gw);
                }
            }
        },
    );
    if !found.expanded(1) {
        return None;
    }
    Some(found.path_to(1).into_iter().map(at).collect())
}

/// The shortest path inside the union of the walk's `regions` and the regions
/// next to them that overlap no `occupied` position, if it passes the exact
/// check.
/// The layer's free space less the polygons of the positions `occupied`.
pub(super) fn free_left(space: &Space, occupied: &PosSet) -> Vec<IntShape> {
    let clip: Vec<IntShape> = occupied
        .iter()
        .map(|q| vec![space.discs[q].clone()])
        .collect();
    if clip.is_empty() {
        space.free.clone()
    } else {
        overlay::difference(&space.free, &clip)
    }
}

/// The union of `regions` (a walk's) and of their neighbours that
/// `allowed` keeps: the room a path along the walk may use.
pub(super) fn around_walk(
    graph: &RegionGraph,
    regions: &[super::graph::RegionId],
    allowed: impl Fn(super::graph::RegionId) -> bool,
) -> Vec<IntShape> {
    let mut ids: Vec<super::graph::RegionId> = regions.to_vec();
    for &r in regions {
        ids.extend(
            graph.adjacency[r as usize]
                .iter()
                .copied()
                .filter(|&nb| allowed(nb)),
        );
    }
    ids.sort_unstable();
    ids.dedup();
    let shapes: Vec<IntShape> = ids
        .iter()
        .flat_map(|&r| graph.regions[r as usize].shape.iter().cloned())
        .map(|ring| vec![ring])
        .collect();
    overlay::union(&shapes)
}

fn path_along(
    graph: &RegionGraph,
    regions: &[super::graph::RegionId],
    occupied: &PosSet,
    from: PositionId,
    to: PositionId,
    others: &[(Point, f64)],
) -> Option<Vec<Point>> {
    let space = graph.layer_of(from);
    let union = around_walk(graph, regions, |r| {
        !graph.regions[r as usize].interference.intersects(occupied)
    });
    let piece = union
        .iter()
        .find(|s| overlay::shape_contains(s, space.grid.to_int(space.anchors[from])))?;
    if !overlay::shape_contains(piece, space.grid.to_int(space.anchors[to])) {
        return None;
    }
    let middle = shortest_path(space, piece, space.anchors[from], space.anchors[to])?;
    verified(space, from, to, middle, others).ok()
}

/// The shortest path in the conservative free space left by `occupied`
/// (the last resort of [`realize`]; a planner that decides what to move out
/// of a path's way takes this path, which hugs the other discs). It is looked
/// for first in a window round the two positions ([`WINDOW_PADS`]), whose
/// free space costs a boolean operation over the few discs in it rather than
/// over every occupied one, and in the whole free space when the window does
/// not join them: the path then stays near the straight segment even where
/// a shorter one would go round a far cluster.
pub(crate) fn realize_in(
    space: &Space,
    from: PositionId,
    to: PositionId,
    occupied: &PosSet,
    others: &[(Point, f64)],
) -> Result<Vec<Point>, RealizeError> {
    let (src, dst) = (space.centres[from], space.centres[to]);
    if from == to || src == dst {
        return Ok(vec![src, dst]);
    }
    let (a_src, a_dst) = (space.anchors[from], space.anchors[to]);
    let (is, it) = (space.grid.to_int(a_src), space.grid.to_int(a_dst));
    for pad in WINDOW_PADS {
        let reach = pad * space.blocking_reach_of(space.radius);
        let lo = space.grid.to_int(Point::new(
            a_src.x.min(a_dst.x) - reach,
            a_src.y.min(a_dst.y) - reach,
        ));
        let hi = space.grid.to_int(Point::new(
            a_src.x.max(a_dst.x) + reach,
            a_src.y.max(a_dst.y) + reach,
        ));
        let free = free_in_window(space, occupied, lo, hi);
        if let Some(piece) = free.iter().find(|s| overlay::shape_contains(s, is))
            && overlay::shape_contains(piece, it)
            && let Some(middle) = shortest_path(space, piece, a_src, a_dst)
        {
            return verified(space, from, to, middle, others);
        }
    }
    let free = free_left(space, occupied);
    let piece = free
        .iter()
        .find(|s| overlay::shape_contains(s, is))
        .ok_or(RealizeError::Blocked(from))?;
    if !overlay::shape_contains(piece, it) {
        return Err(if free.iter().any(|s| overlay::shape_contains(s, it)) {
            RealizeError::Disconnected(from, to)
        } else {
            RealizeError::Blocked(to)
        });
    }
    let middle =
        shortest_path(space, piece, a_src, a_dst).ok_or(RealizeError::Disconnected(from, to))?;
    verified(space, from, to, middle, others)
}

/// The windows [`realize_in`] tries before the whole free space: the box
/// of the two anchors widened by these many reaches of a blocking disc
/// (centre distance at which it touches the mover).
const WINDOW_PADS: [f64; 2] = [2.0, 6.0];

/// The free space left by `occupied` inside the box `lo`..`hi` (grid
/// coordinates): the layer's free space cut to the box, less the polygons of
/// the occupied positions whose boxes meet it.
fn free_in_window(
    space: &Space,
    occupied: &PosSet,
    lo: IntPoint<i32>,
    hi: IntPoint<i32>,
) -> Vec<IntShape> {
    let window: IntShape = vec![vec![
        IntPoint::new(lo.x, lo.y),
        IntPoint::new(hi.x, lo.y),
        IntPoint::new(hi.x, hi.y),
        IntPoint::new(lo.x, hi.y),
    ]];
    let inside = overlay::intersection(&space.free, &[window]);
    let clip: Vec<IntShape> = occupied
        .iter()
        .filter(|&q| {
            let (a, b) = overlay::ring_bbox(&space.discs[q]);
            a.x <= hi.x && b.x >= lo.x && a.y <= hi.y && b.y >= lo.y
        })
        .map(|q| vec![space.discs[q].clone()])
        .collect();
    if clip.is_empty() {
        inside
    } else {
        overlay::difference(&inside, &clip)
    }
}

/// The polyline from `from`'s centre through `middle` (anchor to anchor) to
/// `to`'s centre, if every segment passes the exact check.
fn verified(
    space: &Space,
    from: PositionId,
    to: PositionId,
    middle: Vec<Point>,
    others: &[(Point, f64)],
) -> Result<Vec<Point>, RealizeError> {
    let (src, dst) = (space.centres[from], space.centres[to]);
    let mut path = Vec::with_capacity(middle.len() + 2);
    path.push(src);
    for p in middle {
        if path.last() != Some(&p) {
            path.push(p);
        }
    }
    if path.last() != Some(&dst) {
        path.push(dst);
    }
    if path
        .windows(2)
        .all(|w| space.segment_clear(w[0], w[1], others.iter().copied()))
    {
        Ok(path)
    } else {
        Err(RealizeError::Unverified(from, to))
    }
}

/// The shortest path from `a` to `b` inside `piece` (a polygon with holes):
/// triangulate, find a triangle corridor with A*, pull the string through it.
pub(super) fn shortest_path(
    space: &Space,
    piece: &IntShape,
    a: Point,
    b: Point,
) -> Option<Vec<Point>> {
    let tri = piece.triangulate();
    let pts: Vec<IntPoint<i32>> = tri.points().clone();
    let idx: Vec<usize> = tri.triangle_indices::<usize>();
    let nbr = tri.triangle_neighbors();
    let m = idx.len() / 3;
    let corner = |t: usize, k: usize| pts[idx[3 * t + k]];
    let (ia, ib) = (space.grid.to_int(a), space.grid.to_int(b));
    let contains = |t: usize, p: IntPoint<i32>| {
        let o = |u: IntPoint<i32>, v: IntPoint<i32>| overlay::orient(u, v, p);
        let (x, y, z) = (corner(t, 0), corner(t, 1), corner(t, 2));
        let (d0, d1, d2) = (o(x, y), o(y, z), o(z, x));
        (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0)
    };
    let ta = (0..m).find(|&t| contains(t, ia))?;
    let tb = (0..m).find(|&t| contains(t, ib))?;
    let centroids: Vec<Point> = (0..m)
        .map(|t| {
            let (x, y, z) = (
                space.grid.to_point(corner(t, 0)),
                space.grid.to_point(corner(t, 1)),
                space.grid.to_point(corner(t, 2)),
            );
            x.plus(y).plus(z).scale(1.0 / 3.0)
        })
        .collect();
    let centroid = |t: usize| centroids[t];
    // A* over triangles, edge cost = distance between centroids; of two
    // triangles as promising, the later one first.
    let found = best_first(
        m,
        ta,
        OrdF64(0.0),
        Some(tb),
        |t| OrdF64(centroid(t).dist(b)),
        Reverse,
        |t, g, relax| {
            for &nb in &nbr[t] {
                if nb < m {
                    relax.offer(nb, OrdF64(g.0 + centroid(t).dist(centroid(nb))));
                }
            }
        },
    );
    if !found.reached(tb) {
        return None;
    }
    let chain = found.path_to(tb);
    // Portals (left, right) seen when walking from one triangle into the next.
    let mut portals: Vec<(Point, Point)> = vec![(a, a)];
    for w in chain.windows(2) {
        let (t, u) = (w[0], w[1]);
        let shared: Vec<usize> = (0..3)
            .map(|k| idx[3 * t + k])
            .filter(|v| (0..3).any(|k| idx[3 * u + k] == *v))
            .collect();
        if shared.len() != 2 {
            return None;
        }
        let (p, q) = (
            space.grid.to_point(pts[shared[0]]),
            space.grid.to_point(pts[shared[1]]),
        );
        let c = centroid(t);
        let mid = p.plus(q).scale(0.5);
        let dir = mid.minus(c);
        if dir.cross(p.minus(c)) > 0.0 {
            portals.push((p, q));
        } else {
            portals.push((q, p));
        }
    }
    portals.push((b, b));
    Some(funnel(&portals))
}

/// The string-pulling ("simple stupid funnel") algorithm over portals given as
/// (left, right) pairs, the first and last being the degenerate start and end.
fn funnel(portals: &[(Point, Point)]) -> Vec<Point> {
    // cross((b - a), (c - a)) > 0 when c is to the left of a -> b.
    let area = |a: Point, b: Point, c: Point| b.minus(a).cross(c.minus(a));
    let mut path = vec![portals[0].0];
    let (mut apex, mut left, mut right) = (portals[0].0, portals[0].0, portals[0].1);
    let (mut left_i, mut right_i) = (0usize, 0usize);
    let mut i = 1;
    while i < portals.len() {
        let (l, r) = portals[i];
        // Tighten the right side: r must not be left of the left side.
        if area(apex, right, r) >= 0.0 {
            if apex == right || area(apex, left, r) < 0.0 {
                right = r;
                right_i = i;
            } else {
                path.push(left);
                apex = left;
                right = apex;
                right_i = left_i;
                i = left_i + 1;
                continue;
            }
        }
        if area(apex, left, l) <= 0.0 {
            if apex == left || area(apex, right, l) > 0.0 {
                left = l;
                left_i = i;
            } else {
                path.push(right);
                apex = right;
                left = apex;
                left_i = right_i;
                i = right_i + 1;
                continue;
            }
        }
        i += 1;
    }
    let end = portals[portals.len() - 1].0;
    if path.last() != Some(&end) {
        path.push(end);
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc at rest leaves a band narrower than its detour polygon's
    /// corner between itself and the top wall: the detour finds the band
    /// through the corners where the polygon crosses the line `r` from the
    /// wall, with no region graph.
    #[test]
    fn a_detour_passes_between_a_disc_and_a_wall() {
        let inst = crate::instance::Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 10, "height": 5},
            "starts": [[2.6, 2.6], [5, 1.8]], "goals": [[7.4, 2.6], [5, 1.8]]}"#,
        )
        .unwrap();
        let graph = RegionGraph::build(&inst, Default::default());
        let space = graph.space();
        let blocker = [(inst.starts[1], 1.0)];
        let path = detour(space, inst.starts[0], inst.goals[0], &blocker).expect("a detour");
        assert!(
            path.windows(2)
                .all(|w| space.segment_clear(w[0], w[1], [(inst.starts[1], 1.0)])),
            "{path:?}"
        );
        assert!(
            path.iter().any(|p| p.y >= 3.8),
            "not above the disc: {path:?}"
        );
    }

    #[test]
    fn funnel_goes_around_a_corner() {
        // An L-shaped corridor: start bottom-left going right, then up.
        // Portals (left, right) along the way; the path must bend at the inner corner (2, 1).
        let p = |x: f64, y: f64| Point::new(x, y);
        let portals = vec![
            (p(0.5, 0.5), p(0.5, 0.5)),
            (p(1.0, 1.0), p(1.0, 0.0)),
            (p(2.0, 1.0), p(2.0, 0.0)),
            (p(2.0, 1.0), p(3.0, 0.0)),
            (p(2.0, 1.0), p(3.0, 1.0)),
            (p(2.0, 2.0), p(3.0, 2.0)),
            (p(2.5, 3.0), p(2.5, 3.0)),
        ];
        let path = funnel(&portals);
        assert_eq!(path, vec![p(0.5, 0.5), p(2.0, 1.0), p(2.5, 3.0)]);
    }
}
