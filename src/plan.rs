//! Plans, their JSON form (see `INTERFACE.md`), and the plan checker.
//!
//! The checker replays a plan with exact distances on the instance alone; it
//! shares no code with the region decomposition or the planners.

use crate::geometry::{
    CONTACT_TOLERANCE, Point, point_in_ring, point_segment_distance, segment_ring_distance,
};
use crate::instance::Instance;
use serde::{Deserialize, Serialize};
use std::fmt;

/// What a planner concluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A valid plan is attached.
    Solved,
    /// Proved: no plan moves each object at most once.
    NotMonotone,
    /// Proved: no plan exists at all.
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
    /// `time_s`, `regions` and planner-specific figures.
    #[serde(default)]
    pub stats: serde_json::Map<String, serde_json::Value>,
}

impl Plan {
    /// The JSON text of the plan.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("plan serialises")
    }

    /// Parses a plan.
    ///
    /// # Errors
    /// The JSON error, as text.
    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| format!("invalid plan JSON: {e}"))
    }

    /// Number of objects moved to a buffer at least once: actions beyond one per moved object.
    pub fn buffers_used(&self) -> usize {
        let mut moved = std::collections::BTreeSet::new();
        for a in &self.actions {
            moved.insert(a.object);
        }
        self.actions.len() - moved.len()
    }
}

/// Why a plan is invalid.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckError {
    /// Index of the first bad action, `None` for a defect of the plan as a whole.
    pub action: Option<usize>,
    /// What is wrong.
    pub reason: String,
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.action {
            Some(i) => write!(f, "action {i}: {}", self.reason),
            None => f.write_str(&self.reason),
        }
    }
}

impl std::error::Error for CheckError {}

/// Replays `plan` on `inst` under the rules of `INTERFACE.md`.
///
/// A `solved` plan must bring every object to its goal with moves along which
/// the moving disc stays inside the workspace, outside every obstacle, and at
/// least `2r` from every other disc (touching allowed; distances are compared
/// with the relative tolerance [`CONTACT_TOLERANCE`]). Any other status must
/// carry no actions.
///
/// # Errors
/// The first bad action and why, or a defect of the plan as a whole.
pub fn check(inst: &Instance, plan: &Plan) -> Result<(), CheckError> {
    let whole = |reason: String| CheckError {
        action: None,
        reason,
    };
    if plan.status != Status::Solved {
        if !plan.actions.is_empty() {
            return Err(whole(format!(
                "status {} but {} actions",
                plan.status,
                plan.actions.len()
            )));
        }
        return Ok(());
    }
    let r = inst.radius;
    let same = |a: Point, b: Point| a.dist(b) <= r * CONTACT_TOLERANCE;
    let mut at: Vec<Point> = inst.starts.clone();
    let ring = inst.workspace.ring();
    for (k, act) in plan.actions.iter().enumerate() {
        let bad = |reason: String| CheckError {
            action: Some(k),
            reason,
        };
        if act.object >= inst.n() {
            return Err(bad(format!(
                "object {} does not exist ({} objects)",
                act.object,
                inst.n()
            )));
        }
        let o = act.object;
        if act.path.is_empty() {
            return Err(bad(format!("object {o}: empty path")));
        }
        if let Some(i) = act.path.iter().position(|p| !p.is_finite()) {
            return Err(bad(format!("object {o}: path point {i} is not finite")));
        }
        if !same(act.path[0], at[o]) {
            return Err(bad(format!(
                "object {o}: path starts at ({}, {}) but the object is at ({}, {})",
                act.path[0].x, act.path[0].y, at[o].x, at[o].y
            )));
        }
        let segments: Vec<(Point, Point)> = if act.path.len() == 1 {
            vec![(act.path[0], act.path[0])]
        } else {
            act.path.windows(2).map(|w| (w[0], w[1])).collect()
        };
        for (s, &(a, b)) in segments.iter().enumerate() {
            if let Some(reason) = segment_fault(inst, &ring, &at, o, a, b) {
                return Err(bad(format!("object {o}, segment {s}: {reason}")));
            }
        }
        at[o] = *act.path.last().unwrap();
    }
    for (i, (&p, &g)) in at.iter().zip(&inst.goals).enumerate() {
        if !same(p, g) {
            return Err(whole(format!(
                "unfinished: object {i} ends at ({}, {}), its goal is ({}, {})",
                p.x, p.y, g.x, g.y
            )));
        }
    }
    Ok(())
}

fn segment_fault(
    inst: &Instance,
    ring: &[Point],
    at: &[Point],
    o: usize,
    a: Point,
    b: Point,
) -> Option<String> {
    let r = inst.radius;
    let rmin = r * (1.0 - CONTACT_TOLERANCE);
    if !point_in_ring(a, ring) || !point_in_ring(b, ring) {
        return Some("leaves the workspace".into());
    }
    let dw = segment_ring_distance(a, b, ring);
    if dw < rmin {
        return Some(format!(
            "comes within {dw} of the workspace boundary (radius {r})"
        ));
    }
    for (k, obs) in inst.obstacles.iter().enumerate() {
        if point_in_ring(a, obs) {
            return Some(format!("enters obstacle {k}"));
        }
        let d = segment_ring_distance(a, b, obs);
        if d < rmin {
            return Some(format!("comes within {d} of obstacle {k} (radius {r})"));
        }
    }
    let dmin = 2.0 * r * (1.0 - CONTACT_TOLERANCE);
    for (j, &q) in at.iter().enumerate() {
        if j != o {
            let d = point_segment_distance(q, a, b);
            if d < dmin {
                return Some(format!(
                    "collides with object {j}: centres {d} apart, less than 2r = {}",
                    2.0 * r
                ));
            }
        }
    }
    None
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
            stats: Default::default(),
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
    fn rejects_collision_wall_wrong_start_and_unfinished() {
        let collide = plan(vec![(0, vec![[2.0, 2.0], [8.0, 2.0]])]);
        let e = check(&inst(), &collide).unwrap_err();
        assert_eq!(e.action, Some(0));
        assert!(e.reason.contains("collides with object 1"), "{e}");

        let wall = plan(vec![(1, vec![[5.0, 2.0], [5.0, 3.5]])]);
        assert!(
            check(&inst(), &wall)
                .unwrap_err()
                .reason
                .contains("workspace boundary")
        );

        let wrong = plan(vec![(0, vec![[2.5, 2.0], [2.0, 2.0]])]);
        assert!(
            check(&inst(), &wrong)
                .unwrap_err()
                .reason
                .contains("path starts at")
        );

        let unfinished = plan(vec![]);
        let e = check(&inst(), &unfinished).unwrap_err();
        assert_eq!(e.action, None);
        assert!(e.reason.contains("unfinished: object 0"));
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
    fn json_round_trip() {
        let p = plan(vec![(0, vec![[2.0, 2.0], [8.0, 2.0]])]);
        assert_eq!(Plan::from_json(&p.to_json()).unwrap(), p);
    }
}
