//! The instance file (JSON): reading, checking and writing it.

use super::{Instance, InstanceError, Workspace};
use crate::geometry::Point;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    workspace: WorkspaceJson,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    obstacles: Vec<Vec<[f64; 2]>>,
    starts: Vec<[f64; 2]>,
    goals: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    buffers: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radii: Option<Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    width: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    height: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    polygon: Option<Vec<[f64; 2]>>,
}

pub(super) fn points(v: &[[f64; 2]]) -> Vec<Point> {
    v.iter().map(|&p| Point::from(p)).collect()
}

pub(super) fn ccw(mut ring: Vec<Point>) -> Vec<Point> {
    if crate::geometry::ring_signed_area2(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

impl Instance {
    /// Parses and validates an instance from its JSON text.
    ///
    /// # Errors
    /// Every defect listed in `docs/FORMAT.md`, as an [`InstanceError`] naming the culprit.
    pub fn from_json(text: &str) -> Result<Self, InstanceError> {
        let raw: InstanceJson =
            serde_json::from_str(text).map_err(|e| InstanceError::Json(e.to_string()))?;
        let workspace = match (
            raw.workspace.width,
            raw.workspace.height,
            raw.workspace.polygon,
        ) {
            (Some(width), Some(height), None) => Workspace::Rect { width, height },
            (None, None, Some(p)) => Workspace::Polygon(ccw(points(&p))),
            _ => return Err(InstanceError::WorkspaceForm),
        };
        let (radius, radii) = match (raw.radius, raw.radii) {
            (None, None) => return Err(InstanceError::Json("missing field `radius`".into())),
            (None, Some(radii)) if radii.is_empty() => {
                return Err(InstanceError::Json(
                    "`radii` is empty and `radius` is missing: give `radius`, or one radius per object"
                        .into(),
                ));
            }
            (Some(r), None) => (r, Vec::new()),
            (given, Some(radii)) => {
                if let Some(r) = given {
                    super::validate::finite_positive("radius", r)?;
                }
                // `validate` checks each of `radii` before this largest.
                let largest = radii.iter().copied().fold(0.0, f64::max);
                (largest, radii)
            }
        };
        let mut inst = Instance {
            radius,
            radii,
            workspace,
            obstacles: raw.obstacles.iter().map(|o| ccw(points(o))).collect(),
            starts: points(&raw.starts),
            goals: points(&raw.goals),
            buffers: points(&raw.buffers),
        };
        if inst.radii.len() == inst.starts.len() && inst.radii.iter().all(|&r| r == inst.radius) {
            inst.radii.clear();
        }
        inst.validate()?;
        Ok(inst)
    }

    /// Reads an instance file.
    ///
    /// # Errors
    /// I/O failures and everything [`Instance::from_json`] rejects.
    pub fn load(path: &Path) -> Result<Self, InstanceError> {
        let text = std::fs::read_to_string(path).map_err(|source| InstanceError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_json(&text)
    }

    /// The JSON text of the instance (the format [`Instance::from_json`] reads).
    pub fn to_json(&self) -> String {
        let arr = |v: &[Point]| v.iter().map(|&p| p.into()).collect::<Vec<[f64; 2]>>();
        let workspace = match &self.workspace {
            Workspace::Rect { width, height } => WorkspaceJson {
                width: Some(*width),
                height: Some(*height),
                polygon: None,
            },
            Workspace::Polygon(p) => WorkspaceJson {
                width: None,
                height: None,
                polygon: Some(arr(p)),
            },
        };
        let raw = InstanceJson {
            radius: Some(self.radius),
            radii: (!self.radii.is_empty()).then(|| self.radii.clone()),
            workspace,
            obstacles: self.obstacles.iter().map(|o| arr(o)).collect(),
            starts: arr(&self.starts),
            goals: arr(&self.goals),
            buffers: arr(&self.buffers),
        };
        serde_json::to_string_pretty(&raw).expect("instance serialises")
    }
}
