//! `sandhopper check` and `run` on `[robot]` scenes: the URDF's links and joints listed, and
//! each broken URDF (missing mesh, unknown joint type, a joint to a missing link, a cycle, two
//! links of one name, a moving link without inertial, an unsupported element) exiting 2 with
//! a message naming the element and its line.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

fn cmd(sub: &str, args: &[&str]) -> Output {
    Command::new(BIN).arg(sub).args(args).output().unwrap()
}

#[test]
fn check_lists_the_links_and_joints() {
    let p = scene("cube_hopper_urdf.toml");
    let o = cmd("check", &[p.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("robot cube_hopper"), "{out}");
    assert!(
        out.contains("link cube (line ") && out.contains("sand yes"),
        "{out}"
    );
    assert!(
        out.contains("link wheel (line ") && out.contains("sand no"),
        "{out}"
    );
    assert!(
        out.contains("urdf joint axle (line ") && out.contains("continuous"),
        "{out}"
    );
    assert!(out.contains("note: <transmission"), "{out}");
    assert!(
        out.contains("body cube:") && out.contains("joint axle: revolute, cube -> wheel"),
        "{out}"
    );
}

/// The shipped URDF with one change, in a scene beside it; `run` exits 2 with a message
/// holding every one of `want`.
fn broken(change: (&str, &str), want: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scene("robots/cube_hopper/cube_hopper.urdf")).unwrap();
    assert!(text.contains(change.0), "{}", change.0);
    let text = text.replacen(change.0, change.1, 1);
    std::fs::write(dir.path().join("r.urdf"), &text).unwrap();
    let s = dir.path().join("s.toml");
    std::fs::write(&s, "[robot]\nurdf = \"r.urdf\"\n\n[stop]\nt_max_s = 0.01\n").unwrap();
    for sub in ["run", "check"] {
        let o = cmd(sub, &[s.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{sub}: {err}");
        for w in want {
            assert!(err.contains(w), "{sub}: `{w}` not in: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_missing_mesh_exits_2() {
    broken(
        (
            r#"<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>"#,
            r#"<collision><geometry><mesh filename="cube.stl"/></geometry></collision>"#,
        ),
        &["r.urdf:", "cube.stl", "not found"],
    );
}

#[test]
fn an_unknown_joint_type_exits_2() {
    broken(
        (r#"type="continuous""#, r#"type="hinge""#),
        &["axle", "unknown joint type", "hinge"],
    );
}

#[test]
fn a_joint_to_a_missing_link_exits_2() {
    broken(
        (r#"<parent link="cube"/>"#, r#"<parent link="body"/>"#),
        &["axle", "\"body\"", "not a link"],
    );
}

#[test]
fn a_cycle_exits_2() {
    broken(
        (
            "</robot>",
            "  <joint name=\"back\" type=\"fixed\"><parent link=\"wheel\"/><child link=\"cube\"/></joint>\n</robot>",
        ),
        &["cycle"],
    );
}

#[test]
fn two_links_of_one_name_exit_2() {
    broken(
        (r#"<link name="wheel">"#, r#"<link name="cube">"#),
        &["second link", "cube"],
    );
}

#[test]
fn a_moving_link_without_inertial_exits_2() {
    broken(
        (r#"<mass value="0.2"/>"#, r#"<mass value="0.0"/>"#),
        &["wheel", "mass"],
    );
    let text = std::fs::read_to_string(scene("robots/cube_hopper/cube_hopper.urdf")).unwrap();
    let start = text.find("<link name=\"wheel\">").unwrap();
    let inertial = &text[start..];
    let a = inertial.find("<inertial>").unwrap();
    let b = inertial.find("</inertial>").unwrap() + "</inertial>".len();
    broken((&inertial[a..b], ""), &["wheel", "no <inertial>", "axle"]);
}

#[test]
fn an_unsupported_element_exits_2() {
    broken(
        (
            r#"<axis xyz="0 1 0"/>"#,
            r#"<axis xyz="0 1 0"/><mimic joint="x"/>"#,
        ),
        &["<mimic>", "not supported"],
    );
}
