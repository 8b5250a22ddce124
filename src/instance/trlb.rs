//! The public TRLB arrangement files: a start file and a goal file make one
//! instance.

use super::json::points;
use super::{Instance, InstanceError, Workspace};
use serde::Deserialize;
use std::path::Path;

/// A TRLB arrangement file; its other fields (`Workspace_Density`) follow from
/// these and are not read.
#[derive(Deserialize)]
struct TrlbJson {
    #[serde(rename = "Object_Radius")]
    object_radius: f64,
    #[serde(rename = "Object_Shape", default)]
    object_shape: Option<String>,
    #[serde(rename = "Workspace_Height")]
    workspace_height: f64,
    #[serde(rename = "Workspace_Width")]
    workspace_width: f64,
    #[serde(rename = "number_of_objects", default)]
    number_of_objects: Option<usize>,
    #[serde(rename = "point_list")]
    point_list: Vec<[f64; 2]>,
}

impl Instance {
    /// Builds an instance from two TRLB arrangement files: object `i` starts at
    /// `point_list[i]` of the first and ends at `point_list[i]` of the second.
    ///
    /// # Errors
    /// I/O and JSON failures, files that disagree on radius, workspace or object
    /// count, and everything [`Instance::validate`] rejects.
    pub fn load_trlb(start: &Path, goal: &Path) -> Result<Self, InstanceError> {
        let read = |p: &Path| -> Result<TrlbJson, InstanceError> {
            let text = std::fs::read_to_string(p).map_err(|source| InstanceError::Io {
                path: p.display().to_string(),
                source,
            })?;
            serde_json::from_str(&text)
                .map_err(|e| InstanceError::Json(format!("{}: {e}", p.display())))
        };
        let (s, g) = (read(start)?, read(goal)?);
        for (f, a) in [(start, &s), (goal, &g)] {
            if let Some(shape) = a.object_shape.as_deref()
                && !matches!(shape, "disc" | "disk")
            {
                return Err(InstanceError::Json(format!(
                    "{}: Object_Shape is {shape:?}; only discs are supported",
                    f.display()
                )));
            }
            if a.number_of_objects.is_some_and(|k| k != a.point_list.len()) {
                return Err(InstanceError::Json(format!(
                    "{}: number_of_objects is {} but point_list holds {} points",
                    f.display(),
                    a.number_of_objects.unwrap_or(0),
                    a.point_list.len()
                )));
            }
        }
        if s.object_radius != g.object_radius {
            return Err(InstanceError::TrlbMismatch("Object_Radius".into()));
        }
        if s.workspace_width != g.workspace_width || s.workspace_height != g.workspace_height {
            return Err(InstanceError::TrlbMismatch("the workspace size".into()));
        }
        if s.point_list.len() != g.point_list.len() {
            return Err(InstanceError::TrlbMismatch("the number of objects".into()));
        }
        let inst = Instance {
            radius: s.object_radius,
            radii: Vec::new(),
            workspace: Workspace::Rect {
                width: s.workspace_width,
                height: s.workspace_height,
            },
            obstacles: Vec::new(),
            starts: points(&s.point_list),
            goals: points(&g.point_list),
            buffers: Vec::new(),
            shapes: Default::default(),
        };
        inst.validate()?;
        Ok(inst)
    }
}
