//! The loader against hand-made files: what it reads, writes and rejects.

use super::*;
use crate::geometry::shape::Shape;

const OK: &str = r#"{"radius": 1, "workspace": {"width": 10, "height": 8},
    "starts": [[2, 2], [5, 2]], "goals": [[2, 6], [5, 6]]}"#;

#[test]
fn trlb_files_make_one_instance() {
    let dir = std::env::temp_dir().join(format!("rearrange-trlb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = |name: &str, pts: &str, count: usize| {
        let p = dir.join(name);
        std::fs::write(
            &p,
            format!(
                r#"{{"Object_Radius": 10.0, "Object_Shape": "disc", "Workspace_Density": 0.1,
                "Workspace_Height": 100, "Workspace_Width": 100,
                "number_of_objects": {count}, "point_list": {pts}}}"#
            ),
        )
        .unwrap();
        p
    };
    let a = file("a.json", "[[20, 20], [60, 60]]", 2);
    let b = file("b.json", "[[60, 20], [20, 60]]", 2);
    let inst = Instance::load_trlb(&a, &b).unwrap();
    assert_eq!(inst.n(), 2);
    assert_eq!(inst.radius, 10.0);
    assert_eq!(inst.goals[1], Point::new(20.0, 60.0));
    let bad = file("c.json", "[[60, 20], [20, 60]]", 3);
    let e = Instance::load_trlb(&a, &bad).unwrap_err().to_string();
    assert!(e.contains("number_of_objects"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn round_trip() {
    let inst = Instance::from_json(OK).unwrap();
    assert_eq!(inst.n(), 2);
    assert_eq!(Instance::from_json(&inst.to_json()).unwrap(), inst);
    assert!((inst.density() - 2.0 * std::f64::consts::PI / 80.0).abs() < 1e-12);
}

fn err(text: &str) -> String {
    Instance::from_json(text).unwrap_err().to_string()
}

#[test]
fn rejects_with_the_culprit_named() {
    assert!(err("{").contains("invalid instance JSON"));
    assert!(err(&OK.replace("\"radius\": 1,", "")).contains("radius"));
    assert!(err(&OK.replace("\"radius\"", "\"radius\": 1, \"radios\"")).contains("radios"));
    assert!(
        err(&OK.replace("\"radius\": 1", "\"radius\": -1")).contains("radius must be positive")
    );
    assert!(err(&OK.replace("[5, 6]]", "[5, 6], [8, 6]]")).contains("2 starts but 3 goals"));
    assert!(err(&OK.replace("[5, 2]", "[9.5, 2]")).contains("start 1"));
    assert!(err(&OK.replace("[5, 2]", "[3, 2]")).contains("starts of objects 0 and 1 overlap"));
    let bow = OK.replace(
        r#"{"width": 10, "height": 8}"#,
        r#"{"polygon": [[0,0],[10,10],[10,0],[0,10]]}"#,
    );
    assert!(err(&bow).contains("workspace is not a simple polygon"));
    let obst = OK.replace(
        "\"starts\"",
        "\"obstacles\": [[[4,5],[6,5],[6,7],[4,7]]], \"starts\"",
    );
    assert!(err(&obst).contains("goal 1 at (5, 6) overlaps obstacle 0"));
}

#[test]
fn discs_of_different_sizes_are_read_checked_and_written() {
    let two = r#"{"workspace": {"width": 10, "height": 8}, "radii": [1, 0.5],
        "starts": [[2, 2], [3.6, 2]], "goals": [[2, 6], [5, 6]]}"#;
    let inst = Instance::from_json(two).unwrap();
    assert_eq!((inst.radius, inst.radius_of(1)), (1.0, 0.5));
    assert_eq!(Instance::from_json(&inst.to_json()).unwrap(), inst);
    let area = std::f64::consts::PI * (1.0 + 0.25) / 80.0;
    assert!((inst.density() - area).abs() < 1e-12);
    // Centres 1.6 apart: clear of each other with radii 1 and 0.5,
    // overlapping with 1 and 1.
    assert!(
        err(&two.replace("[1, 0.5]", "[1, 1]")).contains("less than 2r = 2"),
        "{}",
        err(&two.replace("[1, 0.5]", "[1, 1]"))
    );
    let e = err(&two.replace("[1, 0.5]", "[1, 0.7]"));
    assert!(
        e.contains("starts of objects 0 and 1 overlap") && e.contains("sum of their radii"),
        "{e}"
    );
    assert!(err(&two.replace("[1, 0.5]", "[1]")).contains("1 radii for 2 objects"));
    assert!(err(&two.replace("[1, 0.5]", "[1, -0.5]")).contains("radii[1] must be positive"));
    let empty =
        r#"{"workspace": {"width": 4, "height": 4}, "radii": [], "starts": [], "goals": []}"#;
    assert!(err(empty).contains("`radii` is empty"), "{}", err(empty));
    // Each disc fits by its own radius: the small one may stand 0.5 from a wall.
    let wall = two.replace("[5, 6]]", "[9.5, 6]]");
    assert!(Instance::from_json(&wall).is_ok());
    let big = two.replace("[2, 6], [5, 6]", "[9.5, 6], [5, 6]");
    assert!(err(&big).contains("goal 0 at (9.5, 6) is not inside the workspace"));
    // One radius repeated is the uniform instance.
    let same = Instance::from_json(&OK.replace("\"radius\": 1,", "\"radii\": [1, 1],")).unwrap();
    assert_eq!(same, Instance::from_json(OK).unwrap());
}

#[test]
fn touching_discs_are_accepted() {
    let t = OK.replace("[5, 2]", "[4, 2]").replace("[2, 2]", "[1, 2]");
    assert!(Instance::from_json(&t).is_ok());
}

#[test]
fn many_objects_load_without_a_cap() {
    let n = 600;
    let pts: Vec<String> = (0..n).map(|i| format!("[{}, 1]", 1 + 2 * i)).collect();
    let text = format!(
        r#"{{"radius": 1, "workspace": {{"width": {}, "height": 2}}, "starts": [{}], "goals": [{}]}}"#,
        2 * n + 2,
        pts.join(","),
        pts.join(",")
    );
    let inst = Instance::from_json(&text).unwrap();
    assert_eq!(inst.num_positions(), 2 * n);
}

#[test]
fn hetetoro_files_read_discs_octagons_rectangles_and_named_outlines() {
    let dir = std::env::temp_dir().join(format!("rearrange-hetetoro-{}", std::process::id()));
    let shapes = dir.join("shapes");
    std::fs::create_dir_all(&shapes).unwrap();
    // A self-touching outline (vertex 2 lies on edge 4-5): cleaned.
    std::fs::write(
        shapes.join("bar.json"),
        r#"{"center": [0, 0], "radius": 1, "points": [[-0.4, -0.1], [0.4, -0.1], [0.4, 0.1], [-0.4, 0.1]]}"#,
    )
    .unwrap();
    let file = dir.join("0_4_0.10.json");
    std::fs::write(
        &file,
        r#"{"Workspace_Width": 100, "Workspace_Height": 100, "Workspace_Density": 0.1,
            "number_of_objects": 4, "object_list": [
            {"Object_Shape": "disc", "Object_Length": 10, "Object_Width": 10,
             "initial_pose": [10, 10, 1.0], "goal_pose": [90, 90, 2.0]},
            {"Object_Shape": "disc", "Object_Length": 20, "Object_Width": 10,
             "initial_pose": [30, 10, 0.5], "goal_pose": [70, 90, 0]},
            {"Object_Shape": "cuboid", "Object_Length": 20, "Object_Width": 4,
             "initial_pose": [50, 50, 0], "goal_pose": [50, 20, 1.5707963267948966]},
            {"Object_Shape": "bar", "Object_Length": 10, "Object_Width": 20,
             "initial_pose": [20, 80, 0], "goal_pose": [80, 20, 3]}]}"#,
    )
    .unwrap();
    let inst = Instance::load(&file).unwrap();
    assert!(inst.is_shaped());
    let c = (std::f64::consts::PI / 8.0).cos();
    assert_eq!(inst.shapes.outlines[0], Shape::Disc(c * 5.0));
    assert!(matches!(&inst.shapes.outlines[1], Shape::Polygon(p) if p.len() == 8));
    assert_eq!(inst.shapes.outlines[2], Shape::Rectangle([20.0, 4.0]));
    // Scaled by the larger of length and width: 16 x 4.
    let Shape::Polygon(bar) = &inst.shapes.outlines[3] else {
        panic!("a polygon");
    };
    assert!(
        (crate::geometry::bbox(bar).1.x - 8.0).abs() < 1e-9,
        "{bar:?}"
    );
    assert_eq!(inst.goal_pose(3).theta, 3.0);
    assert_eq!(Instance::from_json(&inst.to_json()).unwrap(), inst);
    // Two objects on one spot: refused, naming the pair.
    let overlapping = std::fs::read_to_string(&file)
        .unwrap()
        .replace("[30, 10, 0.5]", "[14, 10, 0.5]");
    std::fs::write(&file, overlapping).unwrap();
    let e = Instance::load(&file).unwrap_err().to_string();
    assert!(e.contains("starts of objects 0 and 1 overlap"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shapes_are_read_checked_and_written() {
    let text = r#"{"workspace": {"width": 10, "height": 6},
        "shapes": [{"rectangle": [2, 1]}, {"ellipse": [1, 0.5]}, {"polygon": [[0, 0], [1, 0], [0, 1]]}],
        "starts": [[2, 2, 0.5], [5, 2], [8, 2]], "goals": [[2, 4], [5, 4, 1], [8, 4]]}"#;
    let inst = Instance::from_json(text).unwrap();
    assert_eq!(inst.n(), 3);
    assert_eq!(inst.start_pose(0).theta, 0.5);
    assert_eq!(Instance::from_json(&inst.to_json()).unwrap(), inst);
    let area = 2.0 + std::f64::consts::PI * 0.5 + 0.5;
    assert!((inst.density() - area / 60.0).abs() < 1e-12);
    let err = |t: &str| Instance::from_json(t).unwrap_err().to_string();
    assert!(err(&text.replace("[2, 1]", "[2, -1]")).contains("shape of object 0"));
    assert!(
        err(&text.replace(
            "[[0, 0], [1, 0], [0, 1]]",
            "[[0, 0], [1, 1], [1, 0], [0, 1]]"
        ))
        .contains("shape of object 2 is not a simple polygon")
    );
    assert!(err(&text.replace("[5, 2]", "[2.5, 2]")).contains("starts of objects 0 and 1 overlap"));
    assert!(err(&text.replace("[8, 2]", "[9.5, 2]")).contains("start 2"));
    assert!(
        err(&text.replace("\"workspace\"", "\"radius\": 1, \"workspace\"")).contains("not both")
    );
    assert!(err(&text.replace("[2, 4]", "[2, 4, 0, 1]")).contains("goal 0 has 4 numbers"));
    // Discs given as shapes are discs.
    let discs = Instance::from_json(
        r#"{"workspace": {"width": 10, "height": 6}, "shapes": [{"disc": 1}, {"disc": 0.5}],
            "starts": [[2, 2, 1], [5, 2]], "goals": [[2, 4], [5, 4]]}"#,
    )
    .unwrap();
    assert!(!discs.is_shaped());
    assert_eq!(discs.radii, vec![1.0, 0.5]);
}
