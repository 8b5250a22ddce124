//! The rules an instance must keep (see `docs/FORMAT.md`), each broken rule
//! named with its culprit.

use super::{Instance, InstanceError, PositionKind, Workspace};
use crate::geometry::clearance::{self, WallHit};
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
