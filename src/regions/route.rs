//! Exact routes of objects of any shape: slides of the reference point, each
//! within one layer (one class of the object's outline), joined by turns in
//! place where the walk passes a turn node. Every slide and turn is checked
//! by the planners' exact tests (stricter than the checker's) before a route
//! is returned.
//!
//! The cheapest route that works is taken: the straight slide (with a turn at
//! the start or at the end when the classes differ); a route found before for
//! the same ends, while it stays clear; else each piece of a walk of the
//! region graph, from one turn to the next, as the shortest path inside that
//! piece's regions and the allowed regions around them, or inside the layer's
//! whole conservative free space left by the occupied positions.

use super::graph::{RegionGraph, RegionId};
use super::path::{RealizeError, around_walk, free_left, shortest_path};
use super::space::Space;
use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::overlay::{self, IntShape};
use crate::geometry::stand::Stand;
use crate::instance::PositionId;

/// A route: the reference point's polyline and the angle at each point
/// (empty for discs, whose angle never matters). Consecutive points either
/// differ in place (a slide) or in angle (a turn), never both.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Route {
    pub(crate) points: Vec<Point>,
    pub(crate) angles: Vec<f64>,
}

impl Route {
    /// A disc's route along `points`.
    pub(crate) fn sliding(points: Vec<Point>) -> Self {
        Route {
            points,
            angles: Vec::new(),
        }
    }

    /// Appends a pose, dropping a repeat of the last one.
    fn push(&mut self, p: Point, angle: f64) {
        if self.points.last() == Some(&p) && self.angles.last() == Some(&angle) {
            return;
        }
        self.points.push(p);
        self.angles.push(angle);
    }
}

/// The route of the body at position `from` to position `to` while the
/// positions in `occupied` hold other bodies, trying `kept` (a route between
/// the same ends found before) when the straight one is not clear.
///
/// # Errors
/// [`RealizeError`] when the region graph has no walk or its pieces give no
/// path that passes the exact tests.
pub(crate) fn realize_bodies(
    graph: &RegionGraph,
    from: PositionId,
    to: PositionId,
    occupied: &PosSet,
    kept: Option<&Route>,
) -> Result<Route, RealizeError> {
    let la = graph.layer_index(from);
    let lb = graph.layer_index(to);
    let space = &graph.layers[la];
    let sh = space.shaped.as_ref().expect("a graph of bodies");
    let src = space.centres[from];
    let theta = sh.angle_of[from];
    if from == to {
        return Ok(Route {
            points: vec![src, src],
            angles: vec![theta, theta],
        });
    }
    for route in straight_routes(graph, (from, la), (to, lb)) {
        if route_clear(graph, la, &route, occupied) {
            return Ok(route);
        }
    }
    if let Some(route) = kept.filter(|r| route_clear(graph, la, r, occupied)) {
        return Ok(route.clone());
    }
    let walk = graph
        .walk(from, to, occupied)
        .ok_or(RealizeError::Disconnected(from, to))?;
    let route = along_walk(graph, from, to, &walk.regions, occupied)?;
    if route_clear(graph, la, &route, occupied) {
        Ok(route)
    } else {
        Err(RealizeError::Unverified(from, to))
    }
}

/// The straight routes from `from` (in layer `la`) to `to` (in `lb`): one
/// slide when the classes agree; else a turn at the start then the slide,
/// or the slide then a turn at the end (the shorter turn first).
fn straight_routes(
    graph: &RegionGraph,
    (from, la): (PositionId, usize),
    (to, lb): (PositionId, usize),
) -> Vec<Route> {
    let space = &graph.layers[la];
    let sh = space.shaped.as_ref().expect("a graph of bodies");
    let (src, dst) = (space.centres[from], space.centres[to]);
    let theta = sh.angle_of[from];
    if la == lb {
        return vec![Route {
            points: vec![src, dst],
            angles: vec![theta, theta],
        }];
    }
    let f = sh.family;
    let goal = sh.angle_of[to];
    let mut out = Vec::new();
    for end in sh.families.shapes[f].turn_targets(theta, goal) {
        out.push(Route {
            points: vec![src, src, dst],
            angles: vec![theta, end, end],
        });
        out.push(Route {
            points: vec![src, dst, dst],
            angles: vec![theta, theta, end],
        });
    }
    out
}

/// Whether every step of `route` (starting in layer `layer`'s class) passes
/// the planners' exact tests against the bodies on `occupied`: slides in
/// the layer of the class they keep, turns against the walls and the bodies
/// near the pivot.
pub(crate) fn route_clear(
    graph: &RegionGraph,
    layer: usize,
    route: &Route,
    occupied: &PosSet,
) -> bool {
    let family = family_of(graph, layer);
    let mut at = layer;
    for w in 0..route.points.len().saturating_sub(1) {
        let (a, b) = (route.points[w], route.points[w + 1]);
        let (ta, tb) = (route.angles[w], route.angles[w + 1]);
        let space = &graph.layers[at];
        let sh = space.shaped.as_ref().expect("a graph of bodies");
        if ta == tb {
            if a != b && !space.body_slide_clear(a, b, occupied.iter()) {
                return false;
            }
            continue;
        }
        if a != b {
            return false;
        }
        let reach = sh.reach + space.disc_radius;
        let near = occupied
            .iter()
            .filter(|&q| space.centres[q].dist(a) <= reach);
        match sh.turn_meets(a, (ta, tb), near) {
            Some(m) if m.is_empty() => {}
            _ => return false,
        }
        match graph.class_layer(family, tb) {
            Some(l) => at = l,
            None => return false,
        }
    }
    true
}

/// What a body sweeps along `route` (starting in layer `layer`), as objects
/// at rest to test others against: each slide exactly (the body's pieces
/// swept along it), each turn as the disc of the body's reach about its
/// pivot (more than the turn sweeps).
pub(crate) fn route_sweep(graph: &RegionGraph, layer: usize, route: &Route) -> Vec<Stand> {
    let family = family_of(graph, layer);
    let mut at = layer;
    let mut sweep = Vec::new();
    for w in 0..route.points.len().saturating_sub(1) {
        let (a, b) = (route.points[w], route.points[w + 1]);
        let (ta, tb) = (route.angles[w], route.angles[w + 1]);
        let sh = graph.layers[at].shaped.as_ref().expect("a graph of bodies");
        if ta == tb {
            if a != b {
                let d = b.minus(a);
                sweep.push(Stand::Body {
                    at: a.plus(d.scale(0.5)),
                    reach: sh.reach + 0.5 * a.dist(b),
                    pieces: sh.mover_at(a).iter().map(|p| p.swept(d)).collect(),
                });
            }
            continue;
        }
        sweep.push(Stand::Disc(a, sh.reach));
        match graph.class_layer(family, tb) {
            Some(l) => at = l,
            None => break,
        }
    }
    sweep
}

/// The family whose class layer `layer` is.
fn family_of(graph: &RegionGraph, layer: usize) -> usize {
    graph.layers[layer]
        .shaped
        .as_ref()
        .expect("a graph of bodies")
        .family
}

/// The route along a walk: its pieces between turn nodes, each a path in its
/// layer, joined by the turns.
fn along_walk(
    graph: &RegionGraph,
    from: PositionId,
    to: PositionId,
    regions: &[RegionId],
    occupied: &PosSet,
) -> Result<Route, RealizeError> {
    let la = graph.layer_index(from);
    let space = &graph.layers[la];
    let sh = space.shaped.as_ref().expect("a graph of bodies");
    let mut theta = sh.angle_of[from];
    let mut route = Route::default();
    route.push(space.centres[from], theta);
    let mut layer = la;
    let mut here = space.anchors[from];
    let mut piece: Vec<RegionId> = Vec::new();
    for &r in regions {
        let region = &graph.regions[r as usize];
        match &region.turn {
            None => piece.push(r),
            Some(turn) => {
                let path = piece_path(graph, layer, &piece, (here, turn.at), occupied)
                    .ok_or(RealizeError::Disconnected(from, to))?;
                for p in path {
                    route.push(p, theta);
                }
                theta += turn.delta_from(layer);
                route.push(turn.at, theta);
                layer = turn.other(layer);
                here = turn.at;
                piece.clear();
            }
        }
    }
    let target = graph.layers[layer].anchors[to];
    let path = piece_path(graph, layer, &piece, (here, target), occupied)
        .ok_or(RealizeError::Disconnected(from, to))?;
    for p in path {
        route.push(p, theta);
    }
    route.push(graph.layers[layer].centres[to], theta);
    Ok(route)
}

/// A path from `a` to `b` in layer `layer`: straight when clear; else the
/// shortest inside `piece` (regions of a walk) and the allowed regions
/// around them; else inside the layer's free space left by `occupied`.
fn piece_path(
    graph: &RegionGraph,
    layer: usize,
    piece: &[RegionId],
    (a, b): (Point, Point),
    occupied: &PosSet,
) -> Option<Vec<Point>> {
    let space = &graph.layers[layer];
    let clear = |path: &[Point]| {
        path.windows(2)
            .all(|w| space.body_slide_clear(w[0], w[1], occupied.iter()))
    };
    let straight = vec![a, b];
    if a == b || clear(&straight) {
        return Some(straight);
    }
    let room = around_walk(graph, piece, |r: RegionId| {
        let region = &graph.regions[r as usize];
        region.turn.is_none() && region.layer == layer && !region.interference.intersects(occupied)
    });
    if let Some(path) = path_in(space, &room, a, b).filter(|p| clear(p)) {
        return Some(path);
    }
    path_in(space, &free_left(space, occupied), a, b).filter(|p| clear(p))
}

/// The shortest path from `a` to `b` inside the piece of `shapes` that holds
/// both, if any.
fn path_in(space: &Space, shapes: &[IntShape], a: Point, b: Point) -> Option<Vec<Point>> {
    let (ia, ib) = (space.grid.to_int(a), space.grid.to_int(b));
    let piece = shapes.iter().find(|s| overlay::shape_contains(s, ia))?;
    if !overlay::shape_contains(piece, ib) {
        return None;
    }
    shortest_path(space, piece, a, b)
}

impl RegionGraph {
    /// The exact polyline of the object at `from` to `to` (of its
    /// reference point, whatever it turns on the way) while `occupied` hold
    /// others: [`super::realize`] for discs, [`realize_bodies`] for bodies.
    ///
    /// # Errors
    /// As those.
    pub(crate) fn route_points(
        &self,
        from: PositionId,
        to: PositionId,
        occupied: &PosSet,
    ) -> Result<Vec<Point>, RealizeError> {
        if self.space().shaped.is_some() {
            realize_bodies(self, from, to, occupied, None).map(|r| r.points)
        } else {
            super::realize(self, from, to, occupied)
        }
    }

    /// The layer of family `family`'s class at angle `theta`, if any.
    pub(crate) fn class_layer(&self, family: usize, theta: f64) -> Option<usize> {
        self.layers.iter().position(|l| {
            l.shaped.as_ref().is_some_and(|sh| {
                sh.family == family && sh.families.same_class(family, sh.angle, theta)
            })
        })
    }
}
