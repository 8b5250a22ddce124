//! Plans, their JSON form (see `docs/FORMAT.md`), and the plan checker
//! ([`check`]).
//!
//! The checker replays a plan with exact distances on the instance alone,
//! under the collision model's one clearance rule
//! (module `geometry::clearance`); it shares no code with the region
//! decomposition or the planners' searches. The test suite replays every plan
//! it checks a second time with geometry of its own.

use crate::geometry::Point;
use crate::geometry::shape::Pose;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt;

mod bodies;
mod check;
#[cfg(test)]
mod tests;

pub use check::{CheckError, Fault, check, check_shape};

/// What a planner concluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A valid plan is attached.
    Solved,
    /// Proved: no plan moves each object at most once.
    NotMonotone,
    /// Proved: no plan exists at all (an object whose start and goal the
    /// workspace and obstacles alone keep apart; see
    /// `planners::Context::infeasibility`).
    Infeasible,
    /// The planner's own finite search space ran out, without proof.
    Exhausted,
    /// The time limit was reached.
    Timeout,
}

impl Status {
    /// The name used in files and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::NotMonotone => "not_monotone",
            Status::Infeasible => "infeasible",
            Status::Exhausted => "exhausted",
            Status::Timeout => "timeout",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One transfer: an object carried along a path of poses (the polyline of its
/// reference point, with its angle at each point).
///
/// Between two consecutive poses the object either slides (the point moves,
/// the angle stays) or turns in place (the angle changes, through every value
/// between the two, the point stays). In files each pose is `[x, y]` or `[x,
/// y, theta]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ActionJson", into = "ActionJson")]
pub struct Action {
    /// The object moved.
    pub object: usize,
    /// Its reference point's polyline: first point where it stands, last
    /// where it is put.
    pub path: Vec<Point>,
    /// The angle at each point of `path` (radians; empty: all 0, as for
    /// discs, whose angle never matters).
    pub angles: Vec<f64>,
}

impl Action {
    /// A move along `path` with the angle 0 throughout (a disc's).
    pub fn sliding(object: usize, path: Vec<Point>) -> Self {
        Action {
            object,
            path,
            angles: Vec::new(),
        }
    }

    /// The angle at point `k` of the path.
    pub fn angle(&self, k: usize) -> f64 {
        self.angles.get(k).copied().unwrap_or(0.0)
    }

    /// The pose at point `k` of the path.
    pub fn pose(&self, k: usize) -> Pose {
        Pose::new(self.path[k], self.angle(k))
    }

    /// The path walked backwards.
    pub fn reversed(mut self) -> Self {
        self.path.reverse();
        self.angles.reverse();
        self
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActionJson {
    object: usize,
    path: Vec<Vec<f64>>,
}

impl TryFrom<ActionJson> for Action {
    type Error = String;

    fn try_from(a: ActionJson) -> Result<Self, String> {
        let mut path = Vec::with_capacity(a.path.len());
        let mut angles = Vec::with_capacity(a.path.len());
        for (k, p) in a.path.iter().enumerate() {
            match p.as_slice() {
                [x, y] => {
                    path.push(Point::new(*x, *y));
                    angles.push(0.0);
                }
                [x, y, t] => {
                    path.push(Point::new(*x, *y));
                    angles.push(*t);
                }
                _ => {
                    return Err(format!(
                        "point {k} of a path of object {} has {} numbers: a pose is [x, y] or [x, y, theta]",
                        a.object,
                        p.len()
                    ));
                }
            }
        }
        if angles.iter().all(|&t| t == 0.0) {
            angles.clear();
        }
        Ok(Action {
            object: a.object,
            path,
            angles,
        })
    }
}

impl From<Action> for ActionJson {
    fn from(a: Action) -> Self {
        let path = a
            .path
            .iter()
            .enumerate()
            .map(|(k, p)| match a.angles.get(k).copied().unwrap_or(0.0) {
                0.0 => vec![p.x, p.y],
                t => vec![p.x, p.y, t],
            })
            .collect();
        ActionJson {
            object: a.object,
            path,
        }
    }
}

/// What a run reports: the figures every planner has, typed, and the planner's
/// own figures by name.
///
/// In the plan file all of them sit in one `stats` object, keys in
/// alphabetical order, absent ones left out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Wall-clock seconds of the whole run, region graph included (left out of
    /// `--stable` plan files).
    pub time_s: Option<f64>,
    /// Regions of the region graph the planner searched.
    pub regions: Option<usize>,
    /// Candidate buffer positions the planner could park objects on.
    pub candidate_buffers: Option<usize>,
    /// Search nodes (arrangements or states) the planner created.
    pub nodes: Option<u64>,
    /// Actions of the plan, when solved.
    pub actions: Option<usize>,
    /// Moves to a buffer, when solved (see [`Plan::buffers_used`]).
    pub buffers: Option<usize>,
    /// For planners that keep improving a plan: seconds to the first plan, and
    /// to the plan returned.
    pub first_plan_s: Option<f64>,
    /// See [`Stats::first_plan_s`].
    pub final_plan_s: Option<f64>,
    /// A lower bound on the actions of every plan, the overhand one (see
    /// `planners::bounds`): a plan with this many actions is optimal.
    pub lower_bound: Option<usize>,
    /// The in-plane lower bound, at least [`Stats::lower_bound`]: it adds the
    /// orderings and the objects that must step aside that the discs' ways
    /// prove.
    pub plane_lower_bound: Option<usize>,
    /// Why the planner stopped without a plan or a proof, when it says (for
    /// `infeasible` and `not_monotone`, the proof in words).
    pub reason: Option<String>,
    /// With `infeasible`: the objects that make the instance impossible (a
    /// locked object away from its goal, a goal over a locked object, an
    /// object whose goal its start cannot reach).
    pub culprits: Option<Vec<usize>>,
    /// The settings of the run: the planner's and those of the geometry it used.
    pub config: Option<Value>,
    /// The version of `rearrange` that made the plan.
    pub version: Option<String>,
    /// Planner-specific figures.
    pub extra: BTreeMap<String, Value>,
}

impl Stats {
    fn to_map(&self) -> BTreeMap<String, Value> {
        let mut m = self.extra.clone();
        let mut put = |k: &str, v: Option<Value>| {
            if let Some(v) = v {
                m.insert(k.into(), v);
            }
        };
        put("time_s", self.time_s.map(Value::from));
        put("regions", self.regions.map(Value::from));
        put("candidate_buffers", self.candidate_buffers.map(Value::from));
        put("nodes", self.nodes.map(Value::from));
        put("actions", self.actions.map(Value::from));
        put("buffers", self.buffers.map(Value::from));
        put("lower_bound", self.lower_bound.map(Value::from));
        put("plane_lower_bound", self.plane_lower_bound.map(Value::from));
        put("first_plan_s", self.first_plan_s.map(Value::from));
        put("final_plan_s", self.final_plan_s.map(Value::from));
        put("reason", self.reason.clone().map(Value::from));
        put("culprits", self.culprits.clone().map(Value::from));
        put("config", self.config.clone());
        put("version", self.version.clone().map(Value::from));
        m
    }

    fn from_map(mut m: BTreeMap<String, Value>) -> Result<Self, String> {
        fn take<T: serde::de::DeserializeOwned>(
            m: &mut BTreeMap<String, Value>,
            k: &str,
        ) -> Result<Option<T>, String> {
            m.remove(k)
                .map(|v| serde_json::from_value(v).map_err(|e| format!("stats.{k}: {e}")))
                .transpose()
        }
        Ok(Stats {
            time_s: take(&mut m, "time_s")?,
            regions: take(&mut m, "regions")?,
            candidate_buffers: take(&mut m, "candidate_buffers")?,
            nodes: take(&mut m, "nodes")?,
            actions: take(&mut m, "actions")?,
            buffers: take(&mut m, "buffers")?,
            lower_bound: take(&mut m, "lower_bound")?,
            plane_lower_bound: take(&mut m, "plane_lower_bound")?,
            first_plan_s: take(&mut m, "first_plan_s")?,
            final_plan_s: take(&mut m, "final_plan_s")?,
            reason: take(&mut m, "reason")?,
            culprits: take(&mut m, "culprits")?,
            config: m.remove("config"),
            version: take(&mut m, "version")?,
            extra: m,
        })
    }
}

impl Serialize for Stats {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_map().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Stats {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let m = BTreeMap::<String, Value>::deserialize(d)?;
        Stats::from_map(m).map_err(serde::de::Error::custom)
    }
}

/// A planner's answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// The outcome.
    pub status: Status,
    /// Registry name of the planner that made it.
    pub planner: String,
    /// The transfers, in order; empty unless solved.
    #[serde(default)]
    pub actions: Vec<Action>,
    /// What the run reports.
    #[serde(default)]
    pub stats: Stats,
}

/// Why a plan file was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// Not valid JSON, a missing or unknown field, or a value of the wrong type.
    #[error("invalid plan JSON: {0}")]
    Json(String),
}

impl Plan {
    /// The JSON text of the plan.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("plan serialises")
    }

    /// Parses a plan.
    ///
    /// # Errors
    /// [`PlanError::Json`] naming what is malformed.
    pub fn from_json(text: &str) -> Result<Self, PlanError> {
        serde_json::from_str(text).map_err(|e| PlanError::Json(e.to_string()))
    }

    /// Moves to a buffer: actions that put an object down somewhere other than
    /// where it ends, that is every action but each object's last (an object
    /// parked twice counts two).
    pub fn buffers_used(&self) -> usize {
        let mut moved = std::collections::BTreeSet::new();
        for a in &self.actions {
            moved.insert(a.object);
        }
        self.actions.len() - moved.len()
    }
}
