//! The rules an instance must keep (see `docs/FORMAT.md`), each broken rule
//! named with its culprit.

use super::{Instance, InstanceError, PositionKind, Workspace};
use crate::geometry::clearance::{self, WallHit, WallPieces};
use crate::geometry::shape::{Body, Shape, pieces_gap};
use crate::geometry::{Point, RingDefect, check_simple_ring};

impl Instance {
    /// Checks every rule of `docs/FORMAT.md`.
    ///
    /// # Errors
    /// The first defect found, naming the object, field or position at fault.
    pub fn validate(&self) -> Result<(), InstanceError> {
        // Each radius before the largest: a bad one is named, not the
        // largest it spoiled.
        for (i, &r) in self.radii.iter().enumerate() {
            finite_positive(&format!("radii[{i}]"), r)?;
        }
        finite_positive("radius", self.radius)?;
        match &self.workspace {
            Workspace::Rect { width, height } => {
                finite_positive("workspace.width", *width)?;
                finite_positive("workspace.height", *height)?;
            }
            Workspace::Polygon(p) => simple("workspace", p)?,
        }
        for (k, o) in self.obstacles.iter().enumerate() {
            simple(&format!("obstacle {k}"), o)?;
        }
        if self.starts.len() != self.goals.len() {
            return Err(InstanceError::LengthMismatch {
                starts: self.starts.len(),
                goals: self.goals.len(),
            });
        }
        if self.is_shaped() {
            return self.validate_shapes();
        }
        if !self.radii.is_empty() && self.radii.len() != self.starts.len() {
            return Err(InstanceError::RadiiLength {
                radii: self.radii.len(),
                objects: self.starts.len(),
            });
        }
        let lists = [
            (PositionKind::Start, &self.starts),
            (PositionKind::Goal, &self.goals),
            (PositionKind::Buffer, &self.buffers),
        ];
        let smallest = self.smallest_radius();
        for (kind, list) in lists {
            for (i, &p) in list.iter().enumerate() {
                if !p.is_finite() {
                    return Err(InstanceError::NonFinite {
                        field: format!("{kind} {i}"),
                    });
                }
                // A buffer is a spot for any object that fits there: it must
                // hold the smallest.
                let r = match kind {
                    PositionKind::Buffer => smallest,
                    _ => self.radius_of(i),
                };
                self.check_disc_placement(kind, i, p, r)?;
            }
        }
        let radii: Vec<f64> = (0..self.n()).map(|i| self.radius_of(i)).collect();
        for (kind, list) in [
            (PositionKind::Start, &self.starts),
            (PositionKind::Goal, &self.goals),
        ] {
            if let Some((a, b)) = clearance::first_colliding_pair(list, &radii) {
                return Err(InstanceError::Overlap {
                    kind,
                    a,
                    b,
                    d: list[a].dist(list[b]),
                    two_r: radii[a] + radii[b],
                    equal: radii[a] == radii[b],
                });
            }
        }
        Ok(())
    }

    /// The rules of objects of any shape: one valid outline per object, an
    /// angle per pose, every start and goal inside the workspace and clear of
    /// the obstacles and of the others, every buffer's point inside and clear
    /// of the obstacles.
    fn validate_shapes(&self) -> Result<(), InstanceError> {
        let n = self.n();
        let sh = &self.shapes;
        if sh.outlines.len() != n {
            return Err(InstanceError::ShapesLength {
                what: "shapes".into(),
                given: sh.outlines.len(),
                objects: n,
            });
        }
        for (what, angles, count) in [
            ("angles of `starts`", &sh.start_angles, n),
            ("angles of `goals`", &sh.goal_angles, n),
            ("angles of `buffers`", &sh.buffer_angles, self.buffers.len()),
        ] {
            if !angles.is_empty() && angles.len() != count {
                return Err(InstanceError::ShapesLength {
                    what: what.into(),
                    given: angles.len(),
                    objects: count,
                });
            }
            if let Some(i) = angles.iter().position(|a| !a.is_finite()) {
                return Err(InstanceError::NonFinite {
                    field: format!("{what} [{i}]"),
                });
            }
        }
        for (object, shape) in sh.outlines.iter().enumerate() {
            check_shape(object, shape)?;
        }
        let walls = WallPieces::new(self.workspace.ring(), &self.obstacles);
        let bodies: Vec<Body> = sh.outlines.iter().map(Shape::body).collect();
        for (kind, list) in [
            (PositionKind::Start, &self.starts),
            (PositionKind::Goal, &self.goals),
        ] {
            let mut placed = Vec::with_capacity(n);
            for (i, &p) in list.iter().enumerate() {
                if !p.is_finite() {
                    return Err(InstanceError::NonFinite {
                        field: format!("{kind} {i}"),
                    });
                }
                let pose = match kind {
                    PositionKind::Start => self.start_pose(i),
                    _ => self.goal_pose(i),
                };
                let pieces = bodies[i].placed(&pose);
                let tol = clearance::body_tolerance(bodies[i].reach, 0.0);
                match walls.hit(&pieces, tol) {
                    None => {}
                    Some(
                        WallHit::NearObstacle { obstacle, .. } | WallHit::InObstacle { obstacle },
                    ) => {
                        return Err(InstanceError::InsideObstacle {
                            kind,
                            index: i,
                            point: p,
                            obstacle,
                        });
                    }
                    Some(_) => {
                        return Err(InstanceError::ShapeOutsideWorkspace {
                            kind,
                            index: i,
                            pose,
                        });
                    }
                }
                placed.push(pieces);
            }
            let circles: Vec<(Point, f64)> = list
                .iter()
                .zip(&bodies)
                .map(|(&c, b)| (c, b.reach))
                .collect();
            let mut pairs = clearance::overlapping_pairs(&circles, &circles);
            pairs.retain(|&(a, b)| a < b);
            pairs.sort_unstable();
            for (a, b) in pairs {
                let tol = clearance::body_tolerance(bodies[a].reach, bodies[b].reach);
                let g = pieces_gap(&placed[a], &placed[b], f64::INFINITY);
                if g < -tol {
                    return Err(InstanceError::ShapesOverlap {
                        kind,
                        a,
                        b,
                        depth: -g,
                    });
                }
            }
        }
        for (i, &p) in self.buffers.iter().enumerate() {
            if !p.is_finite() {
                return Err(InstanceError::NonFinite {
                    field: format!("buffer {i}"),
                });
            }
            // A buffer is a spot any object may try: its point must lie in
            // the free part of the workspace.
            self.check_disc_placement(PositionKind::Buffer, i, p, 0.0)?;
        }
        Ok(())
    }

    fn check_disc_placement(
        &self,
        kind: PositionKind,
        index: usize,
        p: Point,
        radius: f64,
    ) -> Result<(), InstanceError> {
        match clearance::segment_wall_hit(&self.workspace.ring(), &self.obstacles, p, p, radius) {
            None => Ok(()),
            Some(WallHit::Outside | WallHit::NearWall { .. }) => {
                Err(InstanceError::OutsideWorkspace {
                    kind,
                    index,
                    point: p,
                    radius,
                })
            }
            Some(WallHit::InObstacle { obstacle } | WallHit::NearObstacle { obstacle, .. }) => {
                Err(InstanceError::InsideObstacle {
                    kind,
                    index,
                    point: p,
                    obstacle,
                })
            }
        }
    }
}

pub(super) fn finite_positive(field: &str, value: f64) -> Result<(), InstanceError> {
    if !value.is_finite() {
        return Err(InstanceError::NonFinite {
            field: field.into(),
        });
    }
    if value <= 0.0 {
        return Err(InstanceError::NotPositive {
            field: field.into(),
            value,
        });
    }
    Ok(())
}

fn simple(which: &str, ring: &[Point]) -> Result<(), InstanceError> {
    check_simple_ring(ring).map_err(|d| match d {
        RingDefect::NonFinite(i) => InstanceError::NonFinite {
            field: format!("{which} vertex {i}"),
        },
        RingDefect::Degenerate => InstanceError::BadPolygon {
            which: which.into(),
            defect: "fewer than three distinct vertices or zero area".into(),
        },
        RingDefect::SelfIntersecting(i, j) => InstanceError::BadPolygon {
            which: which.into(),
            defect: format!("edges starting at vertices {i} and {j} intersect"),
        },
    })
}

/// Whether object `object`'s outline is a usable shape: finite positive
/// sizes, a simple polygon.
pub(crate) fn check_shape(object: usize, shape: &Shape) -> Result<(), InstanceError> {
    let bad = |defect: String| Err(InstanceError::BadShape { object, defect });
    let sizes: Vec<f64> = match shape {
        Shape::Disc(r) => vec![*r],
        Shape::Ellipse(ab) | Shape::Rectangle(ab) => ab.to_vec(),
        Shape::Polygon(ring) => {
            return match check_simple_ring(ring) {
                Ok(()) => Ok(()),
                Err(RingDefect::NonFinite(i)) => {
                    bad(format!("has a vertex {i} that is not finite"))
                }
                Err(RingDefect::Degenerate) => {
                    bad("has fewer than three distinct vertices or zero area".into())
                }
                Err(RingDefect::SelfIntersecting(i, j)) => bad(format!(
                    "is not a simple polygon: edges starting at vertices {i} and {j} intersect"
                )),
            };
        }
    };
    match sizes.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        Some(x) => bad(format!("has a size {x}: sizes must be finite and positive")),
        None => Ok(()),
    }
}
