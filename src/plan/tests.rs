//! The plan format and the checker against hand-made plans.

use super::*;
use crate::instance::Instance;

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
