//! General scenes (`[[body]]`, `[[joint]]`, `[[drive]]`): loading, `--set` by name, and the
//! bad inputs, each refused with a message that names the entry and the key.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::SceneError;
use sandhopper_scene::scene::assembly::{DriveMode, JointKind, PartKind, PartShape};
use sandhopper_scene::scene::{StopAt, is_general, parse, parse_general};
use std::path::Path;

const ARM: &str = r#"
[[body]]
name = "base"
kind = "fixed"
position_m = [0, 0, 0.3]

[[body]]
name = "foot"
shape = "plate"
mass_kg = 0.05
position_m = [0.2, 0, 0.3]

[[joint]]
name = "hip"
kind = "revolute"
parent = "base"
child = "foot"
anchor_m = [0, 0, 0.3]
axis = [0, 2, 0]
stiffness = 100

[[drive]]
joint = "hip"
mode = "velocity"
target = 1.0
max_force = 3
"#;

fn general(
    text: &str,
    sets: &[&str],
) -> Result<sandhopper_scene::scene::LoadedGeneral, SceneError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    parse_general(text, Path::new("arm.toml"), &sets)
}

fn refused(text: &str, sets: &[&str]) -> String {
    general(text, sets).expect_err("refused").to_string()
}

#[test]
fn a_general_scene_loads_with_its_defaults() {
    assert!(is_general(ARM));
    assert!(!is_general("[stepper]\nmass_kg = 1\n"));
    let g = general(ARM, &[]).unwrap().scene;
    assert_eq!(g.body.len(), 2);
    assert_eq!(g.body[0].kind, PartKind::Fixed);
    assert_eq!(g.body[1].shape, PartShape::Plate);
    assert!(g.body[1].sand);
    assert_eq!(g.joint[0].kind, JointKind::Revolute);
    assert_eq!(g.drive[0].mode, DriveMode::Velocity);
    // A general scene runs to t_max unless it says otherwise.
    assert_eq!(g.stop.at, StopAt::Time);
    // The hopper's loader points to the general one.
    let e = parse(ARM, Path::new("arm.toml"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("general scene"), "{e}");
}

#[test]
fn set_reaches_entries_by_name() {
    let g = general(
        ARM,
        &[
            "body.foot.mass_kg=0.02",
            "joint.hip.stiffness=800",
            "drive.hip.target=2.5",
            "solver.dt_contact_s=2e-5",
        ],
    )
    .unwrap()
    .scene;
    assert_eq!(g.body[1].mass_kg, Some(0.02));
    assert_eq!(g.joint[0].stiffness, 800.0);
    assert_eq!(g.drive[0].target, Some(2.5));
    assert_eq!(g.solver.dt_contact_s, 2e-5);
    let e = refused(ARM, &["body.leg.mass_kg=1"]);
    assert!(
        e.contains("no [[body]] named `leg`") && e.contains("base, foot"),
        "{e}"
    );
    let e = refused(ARM, &["body.foot.mass=1"]);
    assert!(e.contains("unknown key `mass`"), "{e}");
    let e = refused(ARM, &["body.foot.mass_kg=-1"]);
    assert!(e.contains("body.foot.mass_kg"), "{e}");
}

#[test]
fn a_joint_whose_body_does_not_exist_is_refused() {
    let e = refused(&ARM.replace("child = \"foot\"", "child = \"leg\""), &[]);
    assert!(
        e.contains("joint.hip.child") && e.contains("base, foot"),
        "{e}"
    );
    let e = refused(
        &ARM.replace("parent = \"base\"", "parent = \"ground\""),
        &[],
    );
    assert!(
        e.contains("joint.hip.parent") && e.contains("\"world\""),
        "{e}"
    );
}

#[test]
fn two_bodies_with_one_name_are_refused() {
    let e = refused(&ARM.replace("name = \"base\"", "name = \"foot\""), &[]);
    assert!(e.contains("body.foot.name") && e.contains("twice"), "{e}");
}

#[test]
fn a_cycle_of_joints_is_refused() {
    let text = format!(
        "{ARM}\n[[joint]]\nname = \"knee\"\nkind = \"fixed\"\nparent = \"world\"\nchild = \"foot\"\n"
    );
    // base is fixed (part of the world): world - foot closes world - base - foot.
    let e = refused(&text, &[]);
    assert!(e.contains("joint.knee.child") && e.contains("cycle"), "{e}");
}

#[test]
fn an_axis_of_zero_length_is_refused() {
    let e = refused(&ARM.replace("axis = [0, 2, 0]", "axis = [0, 0, 0]"), &[]);
    assert!(
        e.contains("joint.hip.axis") && e.contains("non-zero"),
        "{e}"
    );
}

#[test]
fn a_kinematic_body_with_a_drive_is_refused() {
    let text = ARM.replace(
        "mass_kg = 0.05",
        "mass_kg = 0.05\nkind = \"kinematic\"\nvelocity_m_per_s = [0.01, 0, 0]",
    );
    let e = refused(&text, &[]);
    assert!(
        e.contains("drive.hip.joint") && e.contains("kinematic"),
        "{e}"
    );
}

#[test]
fn other_bad_entries_name_their_key() {
    let e = refused(&ARM.replace("mass_kg = 0.05", ""), &[]);
    assert!(e.contains("body.foot.mass_kg"), "{e}");
    let e = refused(&ARM.replace("target = 1.0", ""), &[]);
    assert!(e.contains("drive.hip.target"), "{e}");
    let e = refused(&ARM.replace("joint = \"hip\"", "joint = \"knee\""), &[]);
    assert!(e.contains("drive.knee.joint"), "{e}");
    let e = refused(&format!("{ARM}\n[stepper]\nmass_kg = 1\n"), &[]);
    assert!(e.contains("`stepper`"), "{e}");
    let e = refused(
        &ARM.replace(
            "shape = \"plate\"",
            "shape = \"shell\"\nradius_m = 0.001\nthickness_m = 0.002",
        ),
        &[],
    );
    assert!(e.contains("body.foot."), "{e}");
    let e = refused(ARM, &["stop.at=\"apex\""]);
    assert!(e.contains("stop.at"), "{e}");
}

/// The library shape's keys are `[[body]]` keys written flat in the entry, reached by `--set
/// body.NAME.key`, and a misspelt one is refused naming the entry, the key and what is allowed.
#[test]
fn shape_keys_are_body_keys_and_a_misspelt_one_names_the_entry() {
    let shell = ARM.replace(
        "shape = \"plate\"",
        "shape = \"shell\"\nradius_m = 0.05\nopening = \"down\"",
    );
    let g = general(&shell, &["body.foot.arc_deg=170", "body.foot.segments=12"])
        .unwrap()
        .scene;
    let foot = &g.body[1].geometry;
    assert_eq!(
        (foot.radius_m, foot.arc_deg, foot.segments),
        (0.05, 170.0, 12)
    );
    assert_eq!(foot.opening, sandhopper_scene::scene::Opening::Down);
    // The keys it does not set keep the declared defaults, the same as the stepper's.
    let stepper = parse("[stepper]\nmass_kg = 1\n", Path::new("s.toml"), &[])
        .unwrap()
        .scene
        .stepper;
    assert_eq!(foot.width_m, stepper.geometry.width_m);
    assert_eq!(foot.prong_count, stepper.geometry.prong_count);

    // In the file: the line and column of the key, the entry by name, the allowed keys.
    let e = refused(&shell.replace("radius_m = 0.05", "radius_mm = 0.05"), &[]);
    assert!(e.contains("unknown key `body.foot.radius_mm`"), "{e}");
    assert!(
        e.contains("allowed in [[body]]:") && e.contains("radius_m"),
        "{e}"
    );
    let line = shell.lines().position(|l| l == "radius_m = 0.05").unwrap() + 1;
    assert!(e.starts_with(&format!("arm.toml:{line}:1: ")), "{e}");
    // A value of the wrong type names the entry's key and what it allows.
    let e = refused(&shell.replace("radius_m = 0.05", "radius_m = \"big\""), &[]);
    assert!(
        e.contains("`body.foot.radius_m`: invalid type")
            && e.contains("allowed: a finite number > 0"),
        "{e}"
    );
    // An entry without a name is named by its place.
    let e = refused(
        &ARM.replace("name = \"base\"\n", "")
            .replace("kind = \"fixed\"", "kind = \"fixed\"\nprong_tip = 0"),
        &[],
    );
    assert!(e.contains("unknown key `body.#1.prong_tip`"), "{e}");
    // By --set: the key is checked against the same declaration.
    let e = refused(&shell, &["body.foot.prong_tipm=0.1"]);
    assert!(
        e.contains("unknown key `prong_tipm`") && e.contains("prong_tip_m"),
        "{e}"
    );
    // A value out of the shared declaration's range is named as the body's key.
    let e = refused(&shell, &["body.foot.segments=2"]);
    assert!(
        e.contains("body.foot.segments") && e.contains("[3, 4096]"),
        "{e}"
    );
}
