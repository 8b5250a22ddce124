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
            .map(|(object, p)| Action::sliding(object, p.into_iter().map(Point::from).collect()))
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

/// Two sticks 4 long and 1 wide in a room 12 x 6: stick 1 lies across the
/// middle (x 5.5 to 6.5, y 1 to 5); stick 0 lies along the bottom left.
fn sticks() -> Instance {
    Instance::from_json(
        r#"{"workspace": {"width": 12, "height": 6},
            "shapes": [{"rectangle": [4, 1]}, {"rectangle": [4, 1]}],
            "starts": [[3, 0.5], [6, 3, 1.5707963267948966]],
            "goals": [[9, 0.5, 3.141592653589793], [6, 3, 1.5707963267948966]]}"#,
    )
    .unwrap()
}

fn posed(actions: Vec<(usize, Vec<[f64; 3]>)>) -> Plan {
    let mut p = plan(vec![]);
    p.actions = actions
        .into_iter()
        .map(|(object, poses)| Action {
            object,
            path: poses.iter().map(|q| Point::new(q[0], q[1])).collect(),
            angles: poses.iter().map(|q| q[2]).collect(),
        })
        .collect();
    p
}

#[test]
fn objects_of_any_shape_slide_and_turn_one_at_a_time() {
    use std::f64::consts::{FRAC_PI_2, PI};
    let inst = sticks();
    assert!(inst.is_shaped());
    // Stick 1 turns flat out of the way? No: it stands; stick 0 cannot pass
    // under it (stick 1 reaches down to y 1, stick 0 is 1 wide at y 0 to 1:
    // they touch, which is allowed), so a straight slide along the floor is
    // valid; the goal's angle is half a turn, the same outline.
    let slide = posed(vec![(0, vec![[3.0, 0.5, 0.0], [9.0, 0.5, 0.0]])]);
    assert_eq!(check(&inst, &slide), Ok(()));
    // A hair higher it runs into stick 1.
    let high = posed(vec![(
        0,
        vec![
            [3.0, 0.5, 0.0],
            [3.0, 0.51, 0.0],
            [9.0, 0.51, 0.0],
            [9.0, 0.5, 0.0],
        ],
    )]);
    let e = check(&inst, &high).unwrap_err();
    assert!(
        matches!(
            e.fault,
            Fault::Overlaps {
                object: 0,
                other: 1,
                ..
            }
        ),
        "{e}"
    );
    // Sliding and turning in one step is not a move.
    let both = posed(vec![(0, vec![[3.0, 0.5, 0.0], [9.0, 0.5, 0.1]])]);
    let e = check(&inst, &both).unwrap_err();
    assert!(
        matches!(e.fault, Fault::SlideAndTurn { object: 0, .. }),
        "{e}"
    );
    // Turning in place where it lies: its ends sweep through the floor.
    let turn = posed(vec![(0, vec![[3.0, 0.5, 0.0], [3.0, 0.5, 0.5]])]);
    let e = check(&inst, &turn).unwrap_err();
    assert!(matches!(e.fault, Fault::HitsWall { object: 0, .. }), "{e}");
    // Up in the open it turns freely; a turn of a quarter past stick 1 hits it.
    let open = posed(vec![(
        0,
        vec![
            [3.0, 0.5, 0.0],
            [3.0, 0.5, 0.0],
            [3.0, 2.5, 0.0],
            [3.0, 2.5, FRAC_PI_2],
            [3.0, 2.5, PI],
            [3.0, 0.5, PI],
            [9.0, 0.5, PI],
        ],
    )]);
    assert_eq!(check(&inst, &open), Ok(()));
    // Stick 1 turning flat about its centre sweeps a disc 2.06 in radius:
    // clear of stick 0 (whose nearest corner is 2.24 away), and with stick 1
    // set 0.8 lower (its centre 1.56 from that corner) through stick 0.
    let flat = posed(vec![(1, vec![[6.0, 3.0, FRAC_PI_2], [6.0, 3.0, 0.0]])]);
    assert!(matches!(
        check(&inst, &flat).unwrap_err().fault,
        Fault::Unfinished { .. }
    ));
    let mut low = inst.clone();
    low.starts[1] = Point::new(6.0, 2.2);
    low.goals[1] = Point::new(6.0, 2.2);
    low.validate().unwrap();
    let flat = posed(vec![(1, vec![[6.0, 2.2, FRAC_PI_2], [6.0, 2.2, 0.0]])]);
    let e = check(&low, &flat).unwrap_err();
    assert!(
        matches!(
            e.fault,
            Fault::Overlaps {
                object: 1,
                other: 0,
                ..
            }
        ),
        "{e}"
    );
    // Round trip of the poses.
    assert_eq!(Plan::from_json(&open.to_json()).unwrap(), open);
    assert!(open.to_json().contains("3.14159"));
}
