//! The tests' own judge of plans of objects of any shape, which knows
//! nothing of the crate's geometry: each outline as a polygon inside it (an
//! ellipse by points on it, so that an overlap of the judge's polygons is an
//! overlap of the true shapes), placed at poses a fine step apart along each
//! slide and each turn, tested against the others at rest, the walls and the
//! obstacles.

use rearrange::geometry::Point;
use rearrange::geometry::shape::{Pose, Shape};
use rearrange::instance::{Instance, Workspace};
use rearrange::plan::{Plan, Status};
use std::f64::consts::TAU;

/// The outline of `shape` in its own frame as a polygon inside it.
pub fn outline(shape: &Shape) -> Vec<Point> {
    let round = |a: f64, b: f64| -> Vec<Point> {
        (0..48)
            .map(|k| {
                let t = TAU * k as f64 / 48.0;
                Point::new(a * t.cos(), b * t.sin())
            })
            .collect()
    };
    match shape {
        Shape::Disc(r) => round(*r, *r),
        Shape::Ellipse([a, b]) => round(*a, *b),
        Shape::Rectangle([w, h]) => {
            let (x, y) = (w / 2.0, h / 2.0);
            vec![
                Point::new(-x, -y),
                Point::new(x, -y),
                Point::new(x, y),
                Point::new(-x, y),
            ]
        }
        Shape::Polygon(ring) => ring.clone(),
    }
}

pub fn placed(ring: &[Point], at: Point, theta: f64) -> Vec<Point> {
    let (s, c) = theta.sin_cos();
    ring.iter()
        .map(|p| Point::new(at.x + c * p.x - s * p.y, at.y + s * p.x + c * p.y))
        .collect()
}

pub fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Whether the interiors of two simple polygons overlap by more than `eps`:
/// two edges cross with every end more than `eps` off the other's line, or a
/// vertex lies inside the other more than `eps` from its boundary.
pub fn overlap(a: &[Point], b: &[Point], eps: f64) -> bool {
    let edges = |r: &[Point]| -> Vec<(Point, Point)> {
        (0..r.len()).map(|k| (r[k], r[(k + 1) % r.len()])).collect()
    };
    let side =
        |p: Point, (u, v): (Point, Point)| cross(u, v, p) / super::distance(u, v).max(1e-300);
    for e in edges(a) {
        for f in edges(b) {
            let (s1, s2) = (side(f.0, e), side(f.1, e));
            let (s3, s4) = (side(e.0, f), side(e.1, f));
            if s1 * s2 < 0.0
                && s3 * s4 < 0.0
                && s1.abs().min(s2.abs()) > eps
                && s3.abs().min(s4.abs()) > eps
            {
                return true;
            }
        }
    }
    let deep = |p: Point, r: &[Point]| {
        super::point_in_ring(p, r) && super::point_ring_distance(p, r) > eps
    };
    a.iter().any(|&p| deep(p, b)) || b.iter().any(|&p| deep(p, a))
}

/// Whether `ring` stays in the workspace and out of the obstacles (`eps`
/// of slack).
pub fn inside(inst: &Instance, ring: &[Point], eps: f64) -> bool {
    let within = match &inst.workspace {
        Workspace::Rect { width, height } => ring
            .iter()
            .all(|p| p.x >= -eps && p.y >= -eps && p.x <= width + eps && p.y <= height + eps),
        Workspace::Polygon(w) => ring
            .iter()
            .all(|&p| super::point_in_ring(p, w) || super::point_ring_distance(p, w) <= eps),
    };
    within && inst.obstacles.iter().all(|o| !overlap(ring, o, eps))
}

/// Replays a solved plan with this file's geometry: each action starts where
/// its object stands, changes either the position or the angle between two
/// consecutive poses, and at poses a fine step apart keeps the object in the
/// workspace and clear of every other object; every object ends at its goal
/// (its angle up to the outline's symmetry).
pub fn judge(inst: &Instance, plan: &Plan) -> Result<(), String> {
    assert_eq!(plan.status, Status::Solved);
    let n = inst.n();
    let rings: Vec<Vec<Point>> = (0..n).map(|i| outline(&inst.shape_of(i))).collect();
    let scale = (0..n).map(|i| inst.shape_of(i).reach()).fold(0.0, f64::max);
    let eps = 1e-7 * scale;
    let mut at: Vec<Pose> = (0..n).map(|i| inst.start_pose(i)).collect();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        let first = act.pose(0);
        if super::distance(first.at, at[o].at) > 1e-9 * scale
            || !same_angle(&inst.shape_of(o), first.theta, at[o].theta)
        {
            return Err(format!(
                "action {k}: object {o} does not start where it stands"
            ));
        }
        let reach = inst.shape_of(o).reach();
        // The others at rest, each with its centre and reach (a pose farther
        // than the two reaches cannot meet it).
        let others: Vec<(Point, f64, Vec<Point>)> = (0..n)
            .filter(|&j| j != o)
            .map(|j| {
                let r = inst.shape_of(j).reach();
                (
                    at[j].at,
                    reach + r,
                    placed(&rings[j], at[j].at, at[j].theta),
                )
            })
            .collect();
        for s in 0..act.path.len().saturating_sub(1) {
            let (p, q) = (act.pose(s), act.pose(s + 1));
            let (slide, turn) = (super::distance(p.at, q.at), (q.theta - p.theta).abs());
            if slide > 1e-12 * scale && turn > 1e-12 {
                return Err(format!("action {k}: object {o} slides and turns at once"));
            }
            let steps =
                ((slide / (0.01 * reach)).max(turn / 0.005).ceil() as usize).clamp(1, 20_000);
            for t in 0..=steps {
                let f = t as f64 / steps as f64;
                let c = Point::new(
                    p.at.x + f * (q.at.x - p.at.x),
                    p.at.y + f * (q.at.y - p.at.y),
                );
                let ring = placed(&rings[o], c, p.theta + f * (q.theta - p.theta));
                if !inside(inst, &ring, eps) {
                    return Err(format!(
                        "action {k}: object {o} leaves the workspace at {c:?}"
                    ));
                }
                if others
                    .iter()
                    .any(|(x, d, r)| super::distance(c, *x) < *d && overlap(&ring, r, eps))
                {
                    return Err(format!("action {k}: object {o} meets another at {c:?}"));
                }
            }
        }
        at[o] = act.pose(act.path.len() - 1);
    }
    for (i, now) in at.iter().enumerate() {
        let g = inst.goal_pose(i);
        if super::distance(now.at, g.at) > 1e-9 * scale
            || !same_angle(&inst.shape_of(i), now.theta, g.theta)
        {
            return Err(format!("object {i} does not end at its goal"));
        }
    }
    Ok(())
}

pub fn same_angle(shape: &Shape, a: f64, b: f64) -> bool {
    let Some(period) = shape.symmetry() else {
        return true;
    };
    let d = (a - b).rem_euclid(period);
    d.min(period - d) < 1e-9
}
