//! Plans, their JSON form (see `docs/FORMAT.md`), and the plan checker.
//!
//! The checker replays a plan with exact distances on the instance alone,
//! under the collision model's one clearance rule
//! (module `geometry::clearance`); it shares no code with the region
//! decomposition or the planners' searches. The test suite replays every plan
//! it checks a second time with geometry of its own.

use crate::geometry::Point;
use crate::geometry::clearance::{self, WallHit};
use crate::instance::Instance;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt;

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

/// One transfer: an object carried along the polyline of its centre.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Action {
    /// The object moved.
    pub object: usize,
    /// Its centre's polyline: first point where it stands, last where it is put.
    pub path: Vec<Point>,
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

/// What is wrong with one action of a plan, or with the plan as a whole.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Fault {
    /// A plan that is not `solved` carries actions.
    ActionsWithoutPlan {
        /// The plan's status.
        status: Status,
        /// How many actions it carries.
        actions: usize,
    },
    /// The action moves an object the instance does not have.
    NoSuchObject {
        /// The object named.
        object: usize,
        /// Objects in the instance.
        objects: usize,
    },
    /// The action's path has no point.
    EmptyPath {
        /// The object.
        object: usize,
    },
    /// A path point is NaN or infinite.
    NonFinite {
        /// The object.
        object: usize,
        /// Index of the point.
        point: usize,
    },
    /// The path does not start where the object stands.
    WrongStart {
        /// The object.
        object: usize,
        /// First point of the path.
        path_start: Point,
        /// Where the object stands.
        at: Point,
    },
    /// A segment leaves the workspace.
    LeavesWorkspace {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
    },
    /// A segment comes closer than `r` to the workspace boundary.
    NearWall {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// Smallest distance of the centre to the boundary.
        distance: f64,
        /// The disc radius.
        radius: f64,
    },
    /// A segment starts inside an obstacle.
    EntersObstacle {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// The obstacle.
        obstacle: usize,
    },
    /// A segment comes closer than `r` to an obstacle.
    NearObstacle {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// The obstacle.
        obstacle: usize,
        /// Smallest distance of the centre to the obstacle.
        distance: f64,
        /// The disc radius.
        radius: f64,
    },
    /// A segment brings the disc closer than the sum of the radii (`2r`
    /// when equal) to another disc.
    Collides {
        /// The object.
        object: usize,
        /// Index of the segment.
        segment: usize,
        /// The object hit.
        other: usize,
        /// Smallest distance between the centres.
        distance: f64,
        /// The sum of the two discs' radii.
        two_r: f64,
    },
    /// After the last action an object is not at its goal.
    Unfinished {
        /// The object.
        object: usize,
        /// Where it ends.
        at: Point,
        /// Its goal.
        goal: Point,
    },
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fault::ActionsWithoutPlan { status, actions } => {
                write!(f, "status {status} but {actions} actions")
            }
            Fault::NoSuchObject { object, objects } => {
                write!(f, "object {object} does not exist ({objects} objects)")
            }
            Fault::EmptyPath { object } => write!(f, "object {object}: empty path"),
            Fault::NonFinite { object, point } => {
                write!(f, "object {object}: path point {point} is not finite")
            }
            Fault::WrongStart {
                object,
                path_start: p,
                at,
            } => write!(
                f,
                "object {object}: path starts at ({}, {}) but the object is at ({}, {})",
                p.x, p.y, at.x, at.y
            ),
            Fault::LeavesWorkspace { object, segment } => {
                write!(
                    f,
                    "object {object}, segment {segment}: leaves the workspace"
                )
            }
            Fault::NearWall {
                object,
                segment,
                distance,
                radius,
            } => write!(
                f,
                "object {object}, segment {segment}: comes within {distance} of the workspace boundary (radius {radius})"
            ),
            Fault::EntersObstacle {
                object,
                segment,
                obstacle,
            } => write!(
                f,
                "object {object}, segment {segment}: enters obstacle {obstacle}"
            ),
            Fault::NearObstacle {
                object,
                segment,
                obstacle,
                distance,
                radius,
            } => write!(
                f,
                "object {object}, segment {segment}: comes within {distance} of obstacle {obstacle} (radius {radius})"
            ),
            Fault::Collides {
                object,
                segment,
                other,
                distance,
                two_r,
            } => write!(
                f,
                "object {object}, segment {segment}: collides with object {other}: centres {distance} apart, less than the sum of their radii, {two_r}"
            ),
            Fault::Unfinished { object, at, goal } => write!(
                f,
                "unfinished: object {object} ends at ({}, {}), its goal is ({}, {})",
                at.x, at.y, goal.x, goal.y
            ),
        }
    }
}

/// Why a plan is invalid.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckError {
    /// Index of the first bad action, `None` for a defect of the plan as a whole.
    pub action: Option<usize>,
    /// What is wrong.
    pub fault: Fault,
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.action {
            Some(i) => write!(f, "action {i}: {}", self.fault),
            None => write!(f, "{}", self.fault),
        }
    }
}

impl std::error::Error for CheckError {}

/// Checks the shape of a plan against an instance: every action names an
/// existing object and has a path of finite points. What drawing and playing a
/// plan needs; [`check`] tests this and the geometry.
///
/// # Errors
/// The first action whose shape is wrong.
pub fn check_shape(inst: &Instance, plan: &Plan) -> Result<(), CheckError> {
    for (k, act) in plan.actions.iter().enumerate() {
        let bad = |fault| {
            Err(CheckError {
                action: Some(k),
                fault,
            })
        };
        let object = act.object;
        if object >= inst.n() {
            return bad(Fault::NoSuchObject {
                object,
                objects: inst.n(),
            });
        }
        if act.path.is_empty() {
            return bad(Fault::EmptyPath { object });
        }
        if let Some(point) = act.path.iter().position(|p| !p.is_finite()) {
            return bad(Fault::NonFinite { object, point });
        }
    }
    Ok(())
}

/// Replays `plan` on `inst` under the rules of the plan format.
///
/// A `solved` plan must bring every object to its goal with moves along which
/// the moving disc stays inside the workspace, outside every obstacle, and at
/// least `2r` from every other disc (touching allowed; distances are compared
/// with a relative tolerance of `1e-9` that only absorbs rounding). Any other status must
/// carry no actions.
///
/// # Errors
/// The first bad action and why, or a defect of the plan as a whole.
pub fn check(inst: &Instance, plan: &Plan) -> Result<(), CheckError> {
    let whole = |fault| CheckError {
        action: None,
        fault,
    };
    if plan.status != Status::Solved {
        if !plan.actions.is_empty() {
            return Err(whole(Fault::ActionsWithoutPlan {
                status: plan.status,
                actions: plan.actions.len(),
            }));
        }
        return Ok(());
    }
    check_shape(inst, plan)?;
    let same = |a: Point, b: Point| inst.same_place(a, b);
    let mut at: Vec<Point> = inst.starts.clone();
    let ring = inst.workspace.ring();
    for (k, act) in plan.actions.iter().enumerate() {
        let o = act.object;
        if !same(act.path[0], at[o]) {
            return Err(CheckError {
                action: Some(k),
                fault: Fault::WrongStart {
                    object: o,
                    path_start: act.path[0],
                    at: at[o],
                },
            });
        }
        let segments: Vec<(Point, Point)> = if act.path.len() == 1 {
            vec![(act.path[0], act.path[0])]
        } else {
            act.path.windows(2).map(|w| (w[0], w[1])).collect()
        };
        for (s, &(a, b)) in segments.iter().enumerate() {
            if let Some(fault) = segment_fault(inst, &ring, &at, o, s, a, b) {
                return Err(CheckError {
                    action: Some(k),
                    fault,
                });
            }
        }
        at[o] = *act.path.last().unwrap();
    }
    for (i, (&p, &g)) in at.iter().zip(&inst.goals).enumerate() {
        if !same(p, g) {
            return Err(whole(Fault::Unfinished {
                object: i,
                at: p,
                goal: g,
            }));
        }
    }
    Ok(())
}

/// What is wrong with object `object` sliding from `a` to `b` (segment
/// `segment` of its action) while the others stand at `at`, by the exact
/// form of the clearance rule.
fn segment_fault(
    inst: &Instance,
    ring: &[Point],
    at: &[Point],
    object: usize,
    segment: usize,
    a: Point,
    b: Point,
) -> Option<Fault> {
    let radius = inst.radius_of(object);
    if let Some(hit) = clearance::segment_wall_hit(ring, &inst.obstacles, a, b, radius) {
        return Some(match hit {
            WallHit::Outside => Fault::LeavesWorkspace { object, segment },
            WallHit::NearWall { distance } => Fault::NearWall {
                object,
                segment,
                distance,
                radius,
            },
            WallHit::InObstacle { obstacle } => Fault::EntersObstacle {
                object,
                segment,
                obstacle,
            },
            WallHit::NearObstacle { obstacle, distance } => Fault::NearObstacle {
                object,
                segment,
                obstacle,
                distance,
                radius,
            },
        });
    }
    let others = at
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != object)
        .map(|(j, &q)| (j, q, inst.radius_of(j)));
    clearance::segment_disc_hit(a, b, radius, others).map(|(other, distance)| Fault::Collides {
        object,
        segment,
        other,
        distance,
        two_r: radius + inst.radius_of(other),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inst() -> Instance {
        Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 10, "height": 4},
            "starts": [[2, 2], [5, 2]], "goals": [[8, 2], [5, 2]]}"#,
        )
        .unwrap()
    }

    fn plan(actions: Vec<(usize, Vec<[f64; 2]>)>) -> Plan {
        Plan {
            status: Status::Solved,
            planner: "test".into(),
            actions: actions
                .into_iter()
                .map(|(object, p)| Action {
                    object,
                    path: p.into_iter().map(Point::from).collect(),
                })
                .collect(),
            stats: Stats::default(),
        }
    }

    #[test]
    fn accepts_a_valid_plan() {
        // Object 0 goes around object 1 (which never moves) over the top: too tight
        // (height 4, needs 2 + 2 + 1), so the valid plan moves 1 aside first.
        let p = plan(vec![
            (1, vec![[5.0, 2.0], [5.0, 3.0]]),
            (0, vec![[2.0, 2.0], [3.0, 1.0], [8.0, 1.0], [8.0, 2.0]]),
            (1, vec![[5.0, 3.0], [5.0, 2.0]]),
        ]);
        assert_eq!(check(&inst(), &p), Ok(()));
        assert_eq!(p.buffers_used(), 1);
    }

    #[test]
    fn each_disc_keeps_its_own_radius_from_walls_and_the_sum_from_others() {
        // A gap 1.2 wide in a wall: a disc of radius 0.5 passes it, one of
        // radius 1 does not; and 1.6 between centres is clear for radii 1 and
        // 0.5 but not for two of radius 1.
        let inst = Instance::from_json(
            r#"{"workspace": {"width": 12, "height": 6}, "radii": [0.5, 1.0],
                "obstacles": [[[5.5, 0], [6.5, 0], [6.5, 2.4], [5.5, 2.4]],
                              [[5.5, 3.6], [6.5, 3.6], [6.5, 6], [5.5, 6]]],
                "starts": [[2, 3], [2, 1.2]], "goals": [[10, 3], [2, 1.2]]}"#,
        )
        .unwrap();
        let small = plan(vec![(0, vec![[2.0, 3.0], [10.0, 3.0]])]);
        assert_eq!(check(&inst, &small), Ok(()));
        let mut big = inst.clone();
        big.starts.swap(0, 1);
        big.goals = vec![[2.0, 3.0].into(), [10.0, 3.0].into()];
        let squeezed = plan(vec![(1, vec![[2.0, 3.0], [10.0, 3.0]])]);
        let e = check(&big, &squeezed).unwrap_err();
        assert!(
            matches!(e.fault, Fault::NearObstacle { object: 1, radius, .. } if radius == 1.0),
            "{e}"
        );
        let brush = plan(vec![(
            0,
            vec![[2.0, 3.0], [3.6, 3.0], [3.6, 1.2], [3.6, 3.0], [10.0, 3.0]],
        )]);
        assert_eq!(check(&inst, &brush), Ok(()));
        let close = plan(vec![(0, vec![[2.0, 3.0], [3.4, 3.0], [3.4, 1.2]])]);
        let e = check(&inst, &close).unwrap_err();
        assert!(e.to_string().contains("sum of their radii, 1.5"), "{e}");
    }

    #[test]
    fn rejects_collision_wall_wrong_start_and_unfinished() {
        let collide = plan(vec![(0, vec![[2.0, 2.0], [8.0, 2.0]])]);
        let e = check(&inst(), &collide).unwrap_err();
        assert_eq!(e.action, Some(0));
        assert!(e.to_string().contains("collides with object 1"), "{e}");

        let wall = plan(vec![(1, vec![[5.0, 2.0], [5.0, 3.5]])]);
        let e = check(&inst(), &wall).unwrap_err();
        assert!(matches!(e.fault, Fault::NearWall { object: 1, .. }), "{e}");
        assert!(e.to_string().contains("workspace boundary"), "{e}");

        let wrong = plan(vec![(0, vec![[2.5, 2.0], [2.0, 2.0]])]);
        let e = check(&inst(), &wrong).unwrap_err();
        assert!(
            matches!(e.fault, Fault::WrongStart { object: 0, .. }),
            "{e}"
        );

        let unfinished = plan(vec![]);
        let e = check(&inst(), &unfinished).unwrap_err();
        assert_eq!(e.action, None);
        assert!(e.to_string().contains("unfinished: object 0"));
    }

    #[test]
    fn unsolved_plans_carry_no_actions() {
        let mut p = plan(vec![(0, vec![[2.0, 2.0]])]);
        p.status = Status::Timeout;
        assert!(check(&inst(), &p).is_err());
        p.actions.clear();
        assert!(check(&inst(), &p).is_ok());
    }

    #[test]
    fn json_round_trip_keeps_typed_and_planner_figures() {
        let mut p = plan(vec![(0, vec![[2.0, 2.0], [8.0, 2.0]])]);
        p.stats.time_s = Some(0.5);
        p.stats.nodes = Some(12);
        p.stats.extra.insert("expansions".into(), 3.into());
        let text = p.to_json();
        assert_eq!(Plan::from_json(&text).unwrap(), p);
        // One flat object, keys in alphabetical order.
        let e = text.find("\"expansions\"").unwrap();
        let n = text.find("\"nodes\"").unwrap();
        let t = text.find("\"time_s\"").unwrap();
        assert!(e < n && n < t, "{text}");
        let bad = text.replace("\"nodes\": 12", "\"nodes\": \"many\"");
        assert!(matches!(Plan::from_json(&bad), Err(PlanError::Json(m)) if m.contains("nodes")));
    }

    #[test]
    fn shape_faults_are_found_before_geometry() {
        let p = plan(vec![(7, vec![[2.0, 2.0]])]);
        let e = check_shape(&inst(), &p).unwrap_err();
        assert_eq!(
            e.fault,
            Fault::NoSuchObject {
                object: 7,
                objects: 2
            }
        );
        let p = plan(vec![(0, vec![])]);
        assert_eq!(
            check_shape(&inst(), &p).unwrap_err().fault,
            Fault::EmptyPath { object: 0 }
        );
    }
}
