//! Python bindings of `rearrange`: instances, the planners, plans, the checker
//! and the pictures, as the native module `rearrange._rearrange` (the Python
//! package `rearrange` re-exports it).
//!
//! Planners run on a thread of their own with the GIL released; the calling
//! thread wakes every few milliseconds to let Python handle signals, and a
//! `KeyboardInterrupt` stops the planner (as at its deadline) before it is
//! raised. Errors are Python exceptions; no panic crosses the boundary.

use numpy::{PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rearrange::generate::{GenerateSpec, Kind, generate_kind};
use rearrange::geometry::Point;
use rearrange::geometry::shape::Shape;
use rearrange::plan::{Plan as CorePlan, check as core_check};
use rearrange::planners::{self, Context, Limits, options};
use rearrange::regions::{RegionGraph, RegionSettings};
use rearrange::render::{RenderOptions, render};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

create_exception!(
    rearrange,
    InstanceError,
    PyValueError,
    "An instance was rejected: the message names the object, field or position at fault."
);
create_exception!(
    rearrange,
    PlanError,
    PyValueError,
    "A plan file could not be read."
);
create_exception!(
    rearrange,
    InvalidPlanError,
    PyValueError,
    "A plan breaks the rules: the message says which action and why."
);

/// How often the waiting thread lets Python handle signals.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// `(n, 2)` array of points.
fn points<'py>(py: Python<'py>, pts: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = pts.iter().map(|p| vec![p.x, p.y]).collect();
    if rows.is_empty() {
        return PyArray2::zeros(py, [0, 2], false);
    }
    PyArray2::from_vec2(py, &rows).expect("rows of two")
}

/// A value Python's `json` can write: numpy arrays and scalars through `tolist`.
fn jsonable<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    if let Ok(d) = obj.cast::<PyDict>() {
        let out = PyDict::new(py);
        for (k, v) in d.iter() {
            out.set_item(k, jsonable(&v)?)?;
        }
        return Ok(out.into_any());
    }
    if obj.hasattr("tolist")? {
        return obj.call_method0("tolist");
    }
    if let Ok(l) = obj.cast::<PyList>() {
        let items: PyResult<Vec<_>> = l.iter().map(|v| jsonable(&v)).collect();
        return Ok(PyList::new(py, items?)?.into_any());
    }
    if obj.is_instance_of::<pyo3::types::PyTuple>() {
        let items: PyResult<Vec<_>> = obj.try_iter()?.map(|v| jsonable(&v?)).collect();
        return Ok(PyList::new(py, items?)?.into_any());
    }
    Ok(obj.clone())
}

/// A rejected instance as a Python exception: `OSError` (its subclass by
/// the error number, e.g. `FileNotFoundError`) when the file could not be
/// read, `InstanceError` otherwise.
fn instance_error(e: rearrange::instance::InstanceError) -> PyErr {
    match e {
        rearrange::instance::InstanceError::Io { path, source } => {
            let errno = source.raw_os_error().unwrap_or(0);
            PyOSError::new_err((errno, source.to_string(), path))
        }
        e => InstanceError::new_err(e.to_string()),
    }
}

/// A rearrangement instance: a workspace, discs of one radius (or each of
/// its own, `radii`), each with a start and a goal, optional obstacles and
/// buffers. Validated on creation.
#[pyclass(module = "rearrange", frozen)]
#[derive(Clone)]
struct Instance {
    inner: Arc<rearrange::instance::Instance>,
}

#[pymethods]
impl Instance {
    /// An instance from its fields, as in the JSON format: `workspace` a dict
    /// (`width` and `height`, or `polygon`), points as lists or numpy arrays,
    /// and `radius` or `radii` (one radius per object, for discs of
    /// different sizes), or `shapes` (one outline per object: `{"disc": r}`,
    /// `{"ellipse": [a, b]}`, `{"rectangle": [w, h]}` or `{"polygon": [...]}`),
    /// whose starts and goals may be poses `[x, y, theta]`.
    #[new]
    #[pyo3(signature = (workspace, starts, goals, radius = None, radii = None, obstacles = None, buffers = None, shapes = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        workspace: &Bound<'_, PyAny>,
        starts: &Bound<'_, PyAny>,
        goals: &Bound<'_, PyAny>,
        radius: Option<f64>,
        radii: Option<&Bound<'_, PyAny>>,
        obstacles: Option<&Bound<'_, PyAny>>,
        buffers: Option<&Bound<'_, PyAny>>,
        shapes: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = PyDict::new(py);
        d.set_item("workspace", workspace)?;
        d.set_item("starts", starts)?;
        d.set_item("goals", goals)?;
        if let Some(r) = radius {
            d.set_item("radius", r)?;
        }
        for (key, value) in [
            ("radii", radii),
            ("obstacles", obstacles),
            ("buffers", buffers),
            ("shapes", shapes),
        ] {
            if let Some(v) = value {
                d.set_item(key, v)?;
            }
        }
        Self::from_dict(py, &d)
    }

    /// An instance from its JSON text (the format of `docs/FORMAT.md`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let inner = rearrange::instance::Instance::from_json(text).map_err(instance_error)?;
        Ok(Instance {
            inner: Arc::new(inner),
        })
    }

    /// An instance from a dict of the JSON format (lists or numpy arrays).
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let json = py.import("json")?;
        let text: String = json
            .call_method1("dumps", (jsonable(d.as_any())?,))?
            .extract()?;
        Self::from_json(&text)
    }

    /// An instance from a JSON file.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        let inner = rearrange::instance::Instance::load(&path).map_err(instance_error)?;
        Ok(Instance {
            inner: Arc::new(inner),
        })
    }

    /// An instance from two TRLB arrangement files: object `i` starts at the
    /// first's `point_list[i]` and ends at the second's.
    #[staticmethod]
    fn from_trlb(start: std::path::PathBuf, goal: std::path::PathBuf) -> PyResult<Self> {
        let inner =
            rearrange::instance::Instance::load_trlb(&start, &goal).map_err(instance_error)?;
        Ok(Instance {
            inner: Arc::new(inner),
        })
    }

    /// A seeded instance in a square workspace (see `rearrange.generate`).
    #[staticmethod]
    #[pyo3(signature = (objects, density, seed = 0, kind = "any", workspace_width = None, sizes = None, mix = None, shapes = None))]
    #[allow(clippy::too_many_arguments)]
    fn generate(
        py: Python<'_>,
        objects: usize,
        density: f64,
        seed: u64,
        kind: &str,
        workspace_width: Option<f64>,
        sizes: Option<Vec<f64>>,
        mix: Option<Vec<f64>>,
        shapes: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        generate(
            py,
            objects,
            density,
            seed,
            kind,
            workspace_width,
            sizes,
            mix,
            shapes,
        )
    }

    /// The discs' radius (the largest, when they differ).
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }

    /// Each object's radius, shape (n,).
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let inst = &self.inner;
        PyArray1::from_vec(py, (0..inst.n()).map(|i| inst.radius_of(i)).collect())
    }

    /// Number of objects.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }

    /// The paper's density: `n pi r^2 / area`.
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }

    /// Each object's outline as in the JSON format (a list of dicts), or
    /// `None` for discs (`radius` and `radii` describe them).
    #[getter]
    fn shapes(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let inst = &self.inner;
        if !inst.is_shaped() {
            return Ok(None);
        }
        let outlines: Vec<_> = (0..inst.n()).map(|i| inst.shape_of(i)).collect();
        let text = serde_json::to_string(&outlines).expect("shapes are JSON");
        Ok(Some(
            py.import("json")?.call_method1("loads", (text,))?.unbind(),
        ))
    }

    /// The angle of each start (radians; zeros for discs), shape (n,).
    #[getter]
    fn start_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let inst = &self.inner;
        PyArray1::from_vec(
            py,
            (0..inst.n()).map(|i| inst.start_pose(i).theta).collect(),
        )
    }

    /// The angle of each goal (radians; zeros for discs), shape (n,).
    #[getter]
    fn goal_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let inst = &self.inner;
        PyArray1::from_vec(py, (0..inst.n()).map(|i| inst.goal_pose(i).theta).collect())
    }

    /// Start centres, an `(n, 2)` array.
    #[getter]
    fn starts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.inner.starts)
    }

    /// Goal centres, an `(n, 2)` array.
    #[getter]
    fn goals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.inner.goals)
    }

    /// The instance's own buffer spots, a `(b, 2)` array.
    #[getter]
    fn buffers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.inner.buffers)
    }

    /// The obstacles, each a `(k, 2)` array of vertices.
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.inner.obstacles.iter().map(|o| points(py, o)).collect()
    }

    /// The workspace boundary, a `(k, 2)` array of vertices (counter-clockwise).
    #[getter]
    fn workspace<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.inner.workspace.ring())
    }

    /// The JSON text of the instance.
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// The instance as an SVG picture (shown by notebooks).
    fn _repr_svg_(&self) -> String {
        render(&self.inner, &RenderOptions::default())
    }

    fn __repr__(&self) -> String {
        let inst = &self.inner;
        let size = if inst.radii.is_empty() {
            format!("radius {}", inst.radius)
        } else {
            let smallest = inst.radii.iter().copied().fold(f64::INFINITY, f64::min);
            format!("radii {smallest} to {}", inst.radius)
        };
        format!(
            "Instance({} objects, {size}, density {:.3})",
            inst.n(),
            inst.density()
        )
    }
}

/// One transfer: an object carried along the polyline of its centre.
#[pyclass(module = "rearrange", frozen)]
struct Action {
    #[pyo3(get)]
    object: usize,
    path: Vec<Point>,
    angles: Vec<f64>,
}

#[pymethods]
impl Action {
    /// The centre's polyline, a `(k, 2)` array: first point where the object
    /// stands, last where it is put down.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, &self.path)
    }

    /// The object's angle at each point of `path` (radians; zeros for a
    /// disc), a `(k,)` array: between two points it either slides or turns.
    #[getter]
    fn angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.angles.clone())
    }

    fn __repr__(&self) -> String {
        format!("Action(object {}, {} points)", self.object, self.path.len())
    }
}

/// A planner's answer: a status, the actions when solved, figures of the run.
#[pyclass(module = "rearrange", frozen)]
struct Plan {
    inner: CorePlan,
    instance: Option<Arc<rearrange::instance::Instance>>,
}

#[pymethods]
impl Plan {
    /// A plan from its JSON text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let inner = CorePlan::from_json(text).map_err(|e| PlanError::new_err(e.to_string()))?;
        Ok(Plan {
            inner,
            instance: None,
        })
    }

    /// `solved`, `not_monotone`, `infeasible`, `exhausted` or `timeout`.
    #[getter]
    fn status(&self) -> &'static str {
        self.inner.status.as_str()
    }

    /// Whether the plan is solved.
    #[getter]
    fn solved(&self) -> bool {
        self.inner.status == rearrange::plan::Status::Solved
    }

    /// The planner that made it.
    #[getter]
    fn planner(&self) -> String {
        self.inner.planner.clone()
    }

    /// The actions, in order.
    #[getter]
    fn actions(&self) -> Vec<Action> {
        self.inner
            .actions
            .iter()
            .map(|a| Action {
                object: a.object,
                path: a.path.clone(),
                angles: (0..a.path.len()).map(|k| a.angle(k)).collect(),
            })
            .collect()
    }

    /// Moves to a buffer: actions that put an object down somewhere other than
    /// where it ends, that is every action but each object's last (an object
    /// parked twice counts two).
    #[getter]
    fn buffers_used(&self) -> usize {
        self.inner.buffers_used()
    }

    /// The figures of the run (`time_s`, `lower_bound`, ...), as a dict.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.inner.stats).expect("stats serialise");
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The JSON text of the plan (the format `rearrange check` reads).
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// Replays the plan on `instance`; raises `InvalidPlanError` naming the
    /// first bad action and why.
    fn check(&self, instance: &Instance) -> PyResult<()> {
        check(instance, self)
    }

    /// The plan drawn on its instance (when it came from `solve`), for notebooks.
    fn _repr_svg_(&self) -> Option<String> {
        let inst = self.instance.as_ref()?;
        Some(render(
            inst,
            &RenderOptions {
                plan: Some(&self.inner),
                ..Default::default()
            },
        ))
    }

    fn __len__(&self) -> usize {
        self.inner.actions.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan({} by {}, {} actions, {} buffers)",
            self.inner.status,
            self.inner.planner,
            self.inner.actions.len(),
            self.inner.buffers_used()
        )
    }
}

/// Plans with `planner` within `time_limit` seconds (`None`: no limit) and at
/// most `max_nodes` search nodes; with `keep_improving`, an anytime planner
/// (`lazy`) improves its plan until the limit instead of returning once
/// further search has stopped paying. The GIL is released meanwhile; Ctrl-C
/// stops the planner and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(
    signature = (instance, planner = None, time_limit = Some(60.0), seed = 0, max_nodes = None, keep_improving = false),
    text_signature = "(instance, planner=None, time_limit=60.0, seed=0, max_nodes=None, keep_improving=False)"
)]
fn solve(
    py: Python<'_>,
    instance: &Instance,
    planner: Option<&str>,
    time_limit: Option<f64>,
    seed: u64,
    max_nodes: Option<u64>,
    keep_improving: bool,
) -> PyResult<Plan> {
    let name = planner.unwrap_or(planners::default_name()).to_string();
    planners::by_name(&name).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let time_limit = time_limit
        .map(options::time_limit)
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("time_limit {e}")))?;
    let max_nodes = max_nodes
        .map(|n| options::node_budget(n.into()))
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("max_nodes {e}")))?;
    let inst = instance.inner.clone();
    let stop = Arc::new(AtomicBool::new(false));
    // The worker puts the plan here and wakes the waiting thread.
    let slot: Arc<(Mutex<Option<CorePlan>>, Condvar)> = Arc::new(Default::default());
    let worker = {
        let (inst, stop, slot) = (inst.clone(), stop.clone(), slot.clone());
        std::thread::spawn(move || {
            let _guard = planners::stop_when(stop);
            let p = planners::by_name(&name).expect("checked above");
            let limits = Limits::new(time_limit, max_nodes, keep_improving);
            let ctx = Context::new(&inst, seed);
            let plan = planners::solve(p.as_ref(), &ctx, &limits);
            *slot.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(plan);
            slot.1.notify_all();
        })
    };
    loop {
        let done = py.detach(|| {
            let guard = slot.0.lock().unwrap_or_else(|e| e.into_inner());
            let (mut guard, _) = slot
                .1
                .wait_timeout_while(guard, SIGNAL_POLL, |p| p.is_none())
                .unwrap_or_else(|e| e.into_inner());
            guard.take()
        });
        if let Some(plan) = done {
            let _ = py.detach(|| worker.join());
            return Ok(Plan {
                inner: plan,
                instance: Some(inst),
            });
        }
        if worker.is_finished() {
            let joined = py.detach(|| worker.join());
            if let Some(plan) = slot.0.lock().unwrap_or_else(|e| e.into_inner()).take() {
                return Ok(Plan {
                    inner: plan,
                    instance: Some(inst),
                });
            }
            // Finished without a plan: it panicked.
            let why = match joined {
                Err(p) => p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default(),
                Ok(()) => String::new(),
            };
            return Err(PyRuntimeError::new_err(format!(
                "the planner stopped unexpectedly: {why}"
            )));
        }
        if let Err(e) = py.check_signals() {
            stop.store(true, Ordering::Relaxed);
            let _ = py.detach(|| worker.join());
            return Err(e);
        }
    }
}

/// Replays `plan` on `instance`; raises `InvalidPlanError` naming the first bad
/// action and why.
#[pyfunction]
fn check(instance: &Instance, plan: &Plan) -> PyResult<()> {
    core_check(&instance.inner, &plan.inner).map_err(|e| InvalidPlanError::new_err(e.to_string()))
}

/// The registered planners, the default first, each with what it promises:
/// `monotone` (moves each object at most once; `not_monotone` is a proof),
/// `complete` (always decides), `uses_buffers`, `optimal`.
#[pyfunction(name = "planners")]
fn planners_info(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    planners::registry()
        .iter()
        .map(|p| {
            let d = PyDict::new(py);
            d.set_item("name", p.name())?;
            d.set_item("default", p.name() == planners::default_name())?;
            for (flag, value) in p.specs().flags() {
                d.set_item(flag, value)?;
            }
            Ok(d)
        })
        .collect()
}

/// A seeded instance in a square workspace: `objects` discs at the paper's
/// `density`; `kind` is `any`, `monotone` or `non-monotone` (seeds from `seed`
/// on are tried until DFS_DP classifies one so); `workspace_width` fixes the
/// square's side (the radius then follows), by default the radius is 1;
/// `sizes` asks for discs of several radii (e.g. `[1, 1.5]`), `shapes` for
/// objects of any shape (each as the command line writes it, `"rect:2x1"`,
/// or as the JSON format, `{"rectangle": [2, 1]}`; each start and goal angle
/// drawn at random), `mix` for their shares of the objects (default: equal).
#[pyfunction]
#[pyo3(signature = (objects, density, seed = 0, kind = "any", workspace_width = None, sizes = None, mix = None, shapes = None))]
#[allow(clippy::too_many_arguments)]
fn generate(
    py: Python<'_>,
    objects: usize,
    density: f64,
    seed: u64,
    kind: &str,
    workspace_width: Option<f64>,
    sizes: Option<Vec<f64>>,
    mix: Option<Vec<f64>>,
    shapes: Option<&Bound<'_, PyAny>>,
) -> PyResult<Instance> {
    let Some(kind) = Kind::from_name(kind) else {
        return Err(InstanceError::new_err(format!(
            "kind must be 'any', 'monotone' or 'non-monotone', got {kind:?}"
        )));
    };
    let outlines = match shapes {
        Some(list) => generator_shapes(py, list)?,
        None => Vec::new(),
    };
    let (sizes, shapes) = options::object_mix(
        &sizes.unwrap_or_default(),
        &outlines,
        &mix.unwrap_or_default(),
    )
    .map_err(|e| InstanceError::new_err(format!("mix {e}")))?;
    let spec = GenerateSpec {
        objects,
        density,
        seed,
        workspace_width,
        sizes,
        shapes,
    };
    let made = py.detach(|| generate_kind(&spec, kind));
    match made {
        Ok((inner, _)) => Ok(Instance {
            inner: Arc::new(inner),
        }),
        Err(e) => Err(InstanceError::new_err(e.to_string())),
    }
}

/// The generator's outlines: each a string as the command line's `--shapes`
/// writes it or a dict of the JSON format.
fn generator_shapes(py: Python<'_>, list: &Bound<'_, PyAny>) -> PyResult<Vec<Shape>> {
    let json = py.import("json")?;
    let mut out = Vec::new();
    for (k, item) in list.try_iter()?.enumerate() {
        let item = item?;
        let shape = if let Ok(text) = item.extract::<String>() {
            options::shape(&text).map_err(|e| InstanceError::new_err(e.to_string()))?
        } else {
            let text: String = json.call_method1("dumps", (jsonable(&item)?,))?.extract()?;
            serde_json::from_str::<Shape>(&text).map_err(|e| {
                InstanceError::new_err(format!("shape {k} of the mix cannot be read: {e}"))
            })?
        };
        out.push(shape);
    }
    Ok(out)
}

/// The instance (and optionally its regions and a plan) as an SVG picture; an
/// invalid plan has its first bad action marked. The GIL is released while it
/// is drawn.
#[pyfunction]
#[pyo3(signature = (instance, plan = None, regions = false))]
fn render_svg(py: Python<'_>, instance: &Instance, plan: Option<&Plan>, regions: bool) -> String {
    let (inst, plan) = (&*instance.inner, plan.map(|p| &p.inner));
    py.detach(|| {
        let graph = regions.then(|| RegionGraph::build(inst, RegionSettings::default()));
        let bad = plan.and_then(|p| core_check(inst, p).err());
        render(
            inst,
            &RenderOptions {
                regions: graph.as_ref(),
                plan,
                bad_action: bad.and_then(|e| e.action),
            },
        )
    })
}

/// A self-contained HTML page that plays the plan move by move; the GIL is
/// released while it is made.
#[pyfunction]
fn viewer_html(py: Python<'_>, instance: &Instance, plan: &Plan) -> String {
    let (inst, plan) = (&*instance.inner, &plan.inner);
    py.detach(|| rearrange::viewer::viewer_html(inst, plan))
}

/// The native module.
#[pymodule]
fn _rearrange(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Instance>()?;
    m.add_class::<Plan>()?;
    m.add_class::<Action>()?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(planners_info, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(render_svg, m)?)?;
    m.add_function(wrap_pyfunction!(viewer_html, m)?)?;
    m.add("InstanceError", m.py().get_type::<InstanceError>())?;
    m.add("PlanError", m.py().get_type::<PlanError>())?;
    m.add("InvalidPlanError", m.py().get_type::<InvalidPlanError>())?;
    m.add("DEFAULT_PLANNER", planners::default_name())?;
    Ok(())
}
