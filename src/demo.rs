//! The main job on a built-in instance (`rearrange demo`): generate a
//! non-monotone instance, solve it with the default planner, check the plan,
//! and write the instance, the plan, a picture and a step-by-step viewer.

use crate::generate::{GenerateError, GenerateSpec, Kind, generate_kind};
use crate::instance::Instance;
use crate::output::write_atomic;
use crate::plan::{CheckError, Plan, check};
use crate::planners::{self, Context, Limits};
use crate::render::{RenderOptions, render};
use crate::viewer::viewer_html;
use std::path::{Path, PathBuf};

/// The built-in instance: 16 objects at the paper's non-monotone density 0.225.
pub(crate) const DEMO_OBJECTS: usize = 16;
/// Density of the built-in instance.
pub(crate) const DEMO_DENSITY: f64 = 0.225;
/// The planner's budget for the plan.
const SOLVE_SECONDS: f64 = 60.0;

/// Why the demo could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemoError {
    /// No non-monotone instance was generated.
    #[error("{0}")]
    Generate(#[from] GenerateError),
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// What the demo made.
pub struct DemoReport {
    /// The instance solved.
    pub instance: Instance,
    /// The seed that generated it.
    pub seed: u64,
    /// The default planner's plan.
    pub plan: Plan,
    /// The checker's verdict on the plan.
    pub valid: Result<(), CheckError>,
    /// The files written, each with what it is.
    pub files: Vec<(&'static str, PathBuf)>,
}

/// Runs the demo from `seed` on, writing its files into `dir` (created if needed).
///
/// # Errors
/// No non-monotone instance within the seeds tried, or a file that cannot be written.
pub fn demo(dir: &Path, seed: u64) -> Result<DemoReport, DemoError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| DemoError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let spec = GenerateSpec {
        objects: DEMO_OBJECTS,
        density: DEMO_DENSITY,
        seed,
        workspace_width: None,
        sizes: Vec::new(),
        shapes: Vec::new(),
    };
    let (instance, used) = generate_kind(&spec, Kind::NonMonotone)?;
    let planner = planners::by_name(planners::default_name()).expect("default planner");
    let ctx = Context::new(&instance, used);
    let plan = planners::solve(
        planner.as_ref(),
        &ctx,
        &Limits::with_time(Some(SOLVE_SECONDS)),
    );
    let valid = check(&instance, &plan);
    let svg = render(
        &instance,
        &RenderOptions {
            regions: None,
            plan: Some(&plan),
            bad_action: valid.as_ref().err().and_then(|e| e.action),
        },
    );
    let outputs = [
        ("instance", "instance.json", instance.to_json()),
        ("plan", "plan.json", plan.to_json()),
        ("picture", "plan.svg", svg),
        (
            "viewer (open in a browser)",
            "viewer.html",
            viewer_html(&instance, &plan),
        ),
    ];
    let mut files = Vec::new();
    for (what, name, text) in outputs {
        let path = dir.join(name);
        write_atomic(&path, &text).map_err(io(&path))?;
        files.push((what, path));
    }
    Ok(DemoReport {
        instance,
        seed: used,
        plan,
        valid,
        files,
    })
}
