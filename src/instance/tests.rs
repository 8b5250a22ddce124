//! The loader against hand-made files: what it reads, writes and rejects.

use super::*;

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
