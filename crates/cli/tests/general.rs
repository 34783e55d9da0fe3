//! `sandhopper run` on general scenes (`[[body]]`, `[[joint]]`, `[[drive]]`): the JSON
//! summary's `bodies` and `joints`, `history.csv`'s columns by name, `--set` by name, and the
//! bad inputs, each exiting 2 with a message that names the key.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).arg("run").args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_json_summary_has_bodies_and_joints_by_name() {
    let p = scene("drop_box.toml");
    let o = run(&[p.to_str().unwrap(), "--json", "--set", "stop.t_max_s=0.1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let b = &s["bodies"]["box"];
    for k in [
        "position_m",
        "rotation_quat",
        "velocity_m_per_s",
        "max_rise_m",
        "max_sinkage_m",
        "mean_sand_force_n",
        "mean_sand_torque_n_m",
    ] {
        assert!(!b[k].is_null(), "bodies.box.{k} missing: {b}");
    }
    assert_eq!(b["rotation_quat"].as_array().unwrap().len(), 4);
    assert!(s["joints"].as_object().unwrap().is_empty());
    assert_eq!(s["end_time_s"].as_f64().unwrap(), 0.1);

    let p = scene("pendulum_plow.toml");
    let o = run(&[p.to_str().unwrap(), "--json", "--set", "stop.t_max_s=0.05"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let j = &s["joints"]["arm"];
    for k in ["position", "velocity", "peak_force"] {
        assert!(j[k].is_f64(), "joints.arm.{k} missing: {j}");
    }
    // Released from rest, the arm swings down: its angle grows towards the bottom (+y axis).
    assert!(j["position"].as_f64().unwrap() > 0.0, "{j}");
}

#[test]
fn history_has_a_column_per_body_and_joint() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = scene("cube_hopper.toml");
    let o = run(&[
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "stop.t_max_s=0.02",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let h = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let header: Vec<&str> = h.lines().next().unwrap().split(',').collect();
    for c in [
        "t_s",
        "cube.z_m",
        "wheel.qw",
        "cube.sand_fz_n",
        "axle.position",
        "axle.velocity",
        "residual_j",
    ] {
        assert!(header.contains(&c), "no column {c}: {header:?}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["bodies"]["wheel"].is_object());
}

#[test]
fn set_reaches_a_body_by_name() {
    let p = scene("drop_box.toml");
    let sink = |sets: &[&str]| {
        let mut a = vec![p.to_str().unwrap(), "--json", "--set", "stop.t_max_s=0.2"];
        for s in sets {
            a.extend(["--set", s]);
        }
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        s["bodies"]["box"]["max_sinkage_m"].as_f64().unwrap()
    };
    // Twice the mass sinks deeper (the static depth doubles).
    assert!(sink(&["body.box.mass_kg=2"]) > 1.2 * sink(&[]));
}

/// A scene file in `dir` with `text`; runs it and returns the failure's stderr (exit 2).
fn refused(dir: &Path, text: &str) -> String {
    let f = dir.join("bad.toml");
    std::fs::write(&f, text).unwrap();
    let o = run(&[f.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout {} stderr {}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
    stderr(&o)
}

const TWO: &str = r#"
[[body]]
name = "cube"
mass_kg = 1
position_m = [0, 0, 0.5]

[[body]]
name = "wheel"
shape = "disk"
mass_kg = 0.1
sand = false
position_m = [0, 0, 0.5]

[[joint]]
name = "axle"
kind = "revolute"
parent = "cube"
child = "wheel"
anchor_m = [0, 0, 0.5]
axis = [0, 1, 0]

[[drive]]
joint = "axle"
mode = "torque"
target = 0.1

[stop]
t_max_s = 0.01
"#;

#[test]
fn bad_general_scenes_exit_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The scene itself runs.
    let f = d.join("ok.toml");
    std::fs::write(&f, TWO).unwrap();
    let o = run(&[f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A joint whose body does not exist.
    let e = refused(d, &TWO.replace("child = \"wheel\"", "child = \"rotor\""));
    assert!(
        e.contains("joint.axle.child") && e.contains("cube, wheel"),
        "{e}"
    );
    // Two bodies with one name.
    let e = refused(d, &TWO.replace("name = \"wheel\"", "name = \"cube\""));
    assert!(e.contains("body.cube.name"), "{e}");
    // A cycle of joints.
    let e = refused(
        d,
        &format!(
            "{TWO}\n[[joint]]\nname = \"back\"\nkind = \"fixed\"\nparent = \"wheel\"\nchild = \"cube\"\n"
        ),
    );
    assert!(e.contains("joint.back.child") && e.contains("cycle"), "{e}");
    // An axis of zero length.
    let e = refused(d, &TWO.replace("axis = [0, 1, 0]", "axis = [0, 0, 0]"));
    assert!(e.contains("joint.axle.axis"), "{e}");
    // A kinematic body with a drive.
    let e = refused(
        d,
        &TWO.replace("mass_kg = 0.1", "mass_kg = 0.1\nkind = \"kinematic\""),
    );
    assert!(
        e.contains("drive.axle.joint") && e.contains("kinematic"),
        "{e}"
    );
    // A missing target file.
    let e = refused(
        d,
        &TWO.replace("target = 0.1", "target_file = \"nowhere.csv\""),
    );
    assert!(e.contains("drive.axle.target_file"), "{e}");
    // A --set naming no body.
    let o = run(&[f.to_str().unwrap(), "--set", "body.rotor.mass_kg=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no [[body]] named `rotor`"),
        "{}",
        stderr(&o)
    );
}

/// `check` on a general scene builds it and lists what it built: each body with its facets and
/// its mass (the shipped box is 1 kg, its volume 0.1 x 0.1 x 0.05 m^3), each joint; a bad
/// value exits 2 naming the entry's key.
#[test]
fn check_lists_the_bodies_and_joints_it_built() {
    let p = scene("drop_box.toml");
    let o = Command::new(BIN).arg("check").arg(&p).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("valid, a general scene of 1 bodies"), "{out}");
    let line = out.lines().find(|l| l.starts_with("body box:")).unwrap();
    assert!(line.contains("mass 1 kg"), "{line}");
    let volume: f64 = line
        .split("volume ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((volume - 0.1 * 0.1 * 0.05).abs() < 1e-12, "{line}");

    let p = scene("pendulum_plow.toml");
    let o = Command::new(BIN).arg("check").arg(&p).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("joint "));

    let o = Command::new(BIN)
        .arg("check")
        .arg(scene("drop_box.toml"))
        .args(["--set", "body.box.mass_kg=-1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("body.box.mass_kg"), "{}", stderr(&o));
}
