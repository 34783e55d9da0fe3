//! `[robot]`: a URDF lowered into bodies and joints (frames, inertia, meshes, caps), and each
//! broken or unsupported file refused with the element and its line.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{LoadedGeneral, load_general};
use std::path::Path;

const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 1.5707963267948966"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.02"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><box size="0.02 0.02 0.2"/></geometry></collision>
    <collision><origin xyz="0 0 -0.2"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="foot">
    <inertial><mass value="0.5"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><geometry><cylinder radius="0.02" length="0.01"/></geometry></collision>
  </link>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="3"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="knee" type="prismatic">
    <parent link="upper"/><child link="foot"/>
    <origin xyz="0 0 -0.3" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="50" velocity="1"/>
  </joint>
</robot>
"#;

const SCENE: &str = r#"
[robot]
urdf = "arm.urdf"
position_m = [1, 0, 0]
fixed_base = true

[[drive]]
joint = "hip"
mode = "velocity"
target = 10
max_force = 100
damping = 1
"#;

fn load(urdf: &str, scene: &str, sets: &[&str]) -> Result<LoadedGeneral, SceneError> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arm.urdf"), urdf).unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_general(&path, &sets)
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12)
}

/// Frames at zero joint position: the hip's anchor is the robot's position plus the hip's
/// origin, the knee's 0.3 m below it and its axis `z` of a frame rolled by 90 degrees about
/// `x`, so the world's `-y`; the inertia turned by its `rpy` (a quarter turn about `z` swaps
/// `Ixx` and `Iyy`); a fixed base without `<inertial>`; two collisions merged into one mesh.
#[test]
fn a_urdf_lowers_into_bodies_and_joints() {
    let lg = load(ARM, SCENE, &[]).unwrap();
    let sc = &lg.scene;
    let names: Vec<&str> = sc.body.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["base", "upper", "foot"]);
    assert_eq!(format!("{:?}", sc.body[0].kind), "Fixed");
    let hip = &sc.joint[0];
    assert!(close(hip.anchor_m, [1.0, 0.0, 0.5]), "{:?}", hip.anchor_m);
    assert!(close(hip.axis, [0.0, 1.0, 0.0]));
    assert_eq!(hip.limits, Some([-1.0, 1.0]));
    assert_eq!(hip.damping, 0.1);
    let knee = &sc.joint[1];
    assert!(close(knee.anchor_m, [1.0, 0.0, 0.2]), "{:?}", knee.anchor_m);
    assert!(close(knee.axis, [0.0, -1.0, 0.0]), "{:?}", knee.axis);
    let upper = &sc.body[1];
    assert_eq!(upper.mass_kg, Some(2.0));
    assert!(close(upper.center_of_mass_m.unwrap(), [0.0, 0.0, -0.1]));
    let i = upper.inertia_kg_m2.as_ref().unwrap();
    assert!(
        (i[0] - 0.03).abs() < 1e-15 && (i[4] - 0.01).abs() < 1e-15 && (i[8] - 0.02).abs() < 1e-15,
        "{i:?}"
    );
    let foot = &sc.body[2];
    assert!(
        (foot.rotation_deg[0] - 90.0).abs() < 1e-12,
        "{:?}",
        foot.rotation_deg
    );
    let model = lg.robot.as_ref().unwrap();
    let box_and_sphere = model.meshes["upper"].triangles.len();
    assert!(box_and_sphere > 6 * 32, "{box_and_sphere}");
    assert!(model.meshes["base"].triangles.is_empty());
    // The mesh sits in the link frame: the sphere's bottom at -0.23 m.
    let low = model.meshes["upper"]
        .vertices
        .iter()
        .fold(f64::INFINITY, |m, v| m.min(v[2]));
    assert!((low + 0.23).abs() < 1e-12, "{low}");
    // Caps: the hip's effort 5 N m and velocity 3 rad/s.
    let d = &sc.drive[0];
    assert_eq!((d.max_force, d.target), (Some(5.0), Some(3.0)));
    assert_eq!(model.notes.len(), 2, "{:?}", model.notes);
}

/// `--set robot.key` reaches the section; a prefix renames bodies and joints.
#[test]
fn robot_keys_are_set_by_name() {
    let scene = SCENE.replace("joint = \"hip\"", "joint = \"r_hip\"");
    let lg = load(
        ARM,
        &scene,
        &["robot.prefix=r_", "robot.sand_links=[\"foot\"]"],
    )
    .unwrap();
    assert_eq!(lg.scene.body[1].name, "r_upper");
    assert_eq!(lg.scene.joint[0].parent, "r_base");
    assert!(!lg.scene.body[1].sand && lg.scene.body[2].sand);
    let e = load(ARM, SCENE, &["robot.sand_links=[\"toe\"]"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot.sand_links") && e.contains("foot"), "{e}");
}

/// The message of a URDF that is refused: it names the element and its line.
fn refused(urdf: &str) -> String {
    let e = load(urdf, SCENE, &[]).unwrap_err();
    assert!(matches!(e, SceneError::Urdf { .. }), "{e:?}");
    e.to_string()
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn a_missing_mesh_is_refused_with_its_line() {
    let u = ARM.replace(
        r#"<cylinder radius="0.02" length="0.01"/>"#,
        r#"<mesh filename="meshes/foot.stl" scale="0.001 0.001 0.001"/>"#,
    );
    let e = refused(&u);
    let line = line_of(&u, "meshes/foot.stl");
    assert!(e.contains(&format!("arm.urdf:{line}:")), "{e}");
    assert!(
        e.contains("meshes/foot.stl") && e.contains("not found"),
        "{e}"
    );
    let u = ARM.replace(
        r#"<cylinder radius="0.02" length="0.01"/>"#,
        r#"<mesh filename="package://arm_pkg/foot.stl"/>"#,
    );
    assert!(refused(&u).contains("package_dirs"));
}

#[test]
fn an_unknown_joint_type_is_refused_with_its_line() {
    let u = ARM.replace(r#"type="prismatic""#, r#"type="slider""#);
    let e = refused(&u);
    assert!(e.contains(&format!(":{}:", line_of(&u, "slider"))), "{e}");
    assert!(
        e.contains("knee") && e.contains("unknown joint type"),
        "{e}"
    );
    let u = ARM.replace(r#"type="prismatic""#, r#"type="floating""#);
    assert!(refused(&u).contains("unsupported joint type"));
}

#[test]
fn a_joint_to_a_missing_link_is_refused() {
    let u = ARM.replace(r#"<parent link="upper"/>"#, r#"<parent link="thigh"/>"#);
    let e = refused(&u);
    assert!(e.contains("knee") && e.contains("\"thigh\""), "{e}");
    assert!(
        e.contains(&format!(":{}:", line_of(&u, "name=\"knee\""))),
        "{e}"
    );
}

#[test]
fn a_cycle_of_joints_is_refused() {
    // base -> upper -> foot -> base: every link has a parent, none is the root.
    let u = ARM.replace(
        "</robot>",
        r#"  <joint name="loop" type="fixed"><parent link="foot"/><child link="base"/></joint>
</robot>"#,
    );
    assert!(refused(&u).contains("cycle"));
    // A second parent for one link closes a loop too.
    let u = ARM.replace(
        "</robot>",
        r#"  <joint name="brace" type="fixed"><parent link="base"/><child link="foot"/></joint>
</robot>"#,
    );
    let e = refused(&u);
    assert!(e.contains("brace") && e.contains("loop"), "{e}");
}

#[test]
fn two_links_of_one_name_are_refused() {
    let u = ARM.replace(r#"<link name="foot">"#, r#"<link name="upper">"#);
    let e = refused(&u);
    assert!(e.contains("second link") && e.contains("upper"), "{e}");
    assert!(
        e.contains(&format!(
            ":{}:",
            line_of(&u, "<inertial><mass value=\"0.5\"") - 1
        )),
        "{e}"
    );
}

#[test]
fn a_moving_link_without_inertial_is_refused() {
    let u = ARM.replace(
        r#"<inertial><mass value="0.5"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>"#,
        "",
    );
    let e = refused(&u);
    assert!(
        e.contains("foot") && e.contains("no <inertial>") && e.contains("knee"),
        "{e}"
    );
    // The floating base needs one too; as a fixed base it does not.
    let e = load(
        ARM,
        &SCENE.replace("fixed_base = true", "fixed_base = false"),
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("floating base"), "{e}");
}

#[test]
fn unsupported_elements_are_refused_and_transmissions_ignored() {
    let u = ARM.replace("<dynamics damping=\"0.1\"/>", "<mimic joint=\"knee\"/>");
    let e = refused(&u);
    assert!(
        e.contains("<mimic>") && e.contains(&format!(":{}:", line_of(&u, "mimic"))),
        "{e}"
    );
    let u = ARM.replace("damping=\"0.1\"", "damping=\"0.1\" friction=\"0.5\"");
    assert!(refused(&u).contains("friction"));
    let u = ARM.replace(
        "</robot>",
        "<transmission name=\"t\"><type>x</type><joint name=\"hip\"/></transmission>\n</robot>",
    );
    let lg = load(&u, SCENE, &[]).unwrap();
    let notes = &lg.robot.unwrap().notes;
    assert!(
        notes.iter().any(|n| n.contains("transmission")),
        "{notes:?}"
    );
}

/// The lowering needs the URDF's directory: a path relative to the scene.
#[test]
fn a_missing_urdf_names_the_key() {
    let e = load_general(Path::new("/nonexistent/scene.toml"), &[]).unwrap_err();
    assert!(matches!(e, SceneError::SceneRead { .. }));
    let e = load(ARM, &SCENE.replace("arm.urdf", "leg.urdf"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot.urdf") && e.contains("leg.urdf"), "{e}");
}
