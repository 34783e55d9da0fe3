//! `sandhopper compare` through the binary: the shipped paper-plate stepper file reproduces
//! the scene's own runs at every Table 2 angle, bit for bit; bad stepper files exit 2 naming
//! the file and the key or section; a stepper file's mesh is found beside the stepper file; a
//! comparison whose cases fail does not exit 0.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn path(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p)
}

fn compare(steppers: &[PathBuf], extra: &[&str]) -> Output {
    let mut c = Command::new(BIN);
    c.arg("compare").arg(path("scenes/paper_vertical.toml"));
    for s in steppers {
        c.arg("--stepper").arg(s);
    }
    c.args(extra).output().expect("run sandhopper")
}

#[test]
fn paper_plate_file_reproduces_the_scene_and_the_wide_plate_differs() {
    let dir = tempfile::tempdir().unwrap();
    let fig = dir.path().join("cmp.png");
    let o = compare(
        &[
            path("scenes/steppers/paper_plate.toml"),
            path("scenes/steppers/wide_thin_plate.toml"),
        ],
        &[
            "--json",
            "--plot",
            fig.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(fig.is_file());
    let csv = std::fs::read_to_string(dir.path().join("compare.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 14);
    let cols: Vec<&str> = c["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        &cols[..3],
        [
            "max_body_rise_m",
            "max_sinkage_m",
            "horizontal_displacement_m"
        ]
    );
    let rows = c["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 14);
    for r in &rows[..7] {
        let phi = r["slope_deg"].as_f64().unwrap();
        let run = Command::new(BIN)
            .arg("run")
            .arg(path("scenes/paper_vertical.toml"))
            .args(["--set", &format!("stepper.slope_deg={phi}"), "--json"])
            .output()
            .unwrap();
        let s: Value = serde_json::from_slice(&run.stdout).unwrap();
        let rise = r["values"][0].as_f64().unwrap();
        assert_eq!(Some(rise), s["max_body_rise_m"].as_f64(), "phi {phi}");
    }
    // The wide plate is another foot: its rise differs at some angle.
    assert!(
        (0..7).any(|i| rows[i]["values"][0] != rows[i + 7]["values"][0]),
        "the two steppers gave the same rises"
    );
}

#[test]
fn bad_stepper_files_exit_2_naming_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let cases: Vec<(PathBuf, &[&str])> = vec![
        (
            write("none.toml", "[medium]\nzeta = 2.0\n"),
            &["none.toml", "no [stepper] table"],
        ),
        (
            write("key.toml", "[stepper]\nwidht_m = 0.1\n"),
            &["key.toml", "widht_m", "allowed"],
        ),
        (
            write("value.toml", "[stepper]\nwidth_m = -0.1\n"),
            &["value.toml", "width_m"],
        ),
        (
            write("syntax.toml", "[stepper\nwidth_m = 0.1\n"),
            &["syntax.toml"],
        ),
        (
            write("slope.toml", "[stepper]\nslope_deg = 30.0\n"),
            &["slope.toml", "slope_deg"],
        ),
        (
            dir.path().join("missing.toml"),
            &["missing.toml", "cannot read"],
        ),
        (
            write(
                "medium.toml",
                "[stepper]\nwidth_m = 0.1\n[medium]\nzeta = 9.0\n",
            ),
            &["medium.toml", "[medium]", "only a [stepper] section"],
        ),
        (
            write(
                "scene.toml",
                "[stepper]\nwidth_m = 0.1\n[hopper]\nprecompression_m = 0.03\n",
            ),
            &["scene.toml", "[hopper]"],
        ),
        (
            write("toplevel.toml", "zeta = 9.0\n[stepper]\nwidth_m = 0.1\n"),
            &["toplevel.toml", "`zeta`"],
        ),
    ];
    for (file, want) in cases {
        let o = compare(std::slice::from_ref(&file), &[]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {e}", file.display());
        for w in want {
            assert!(e.contains(w), "{}: want `{w}` in {e}", file.display());
        }
    }
}

/// A stepper file's relative `mesh_file` is the stepper file's own (here in another directory
/// than the scene); the same file naming a mesh that is nowhere fails every case, and the
/// comparison then exits 2 (the mesh is the user's input), saying so.
#[test]
fn mesh_beside_the_stepper_file_and_failed_cases_are_not_success() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        path("scenes/meshes/wedge_foot.stl"),
        dir.path().join("foot.stl"),
    )
    .unwrap();
    let good = dir.path().join("mesh_foot.toml");
    std::fs::write(
        &good,
        "[stepper]\nshape = \"mesh\"\nmesh_file = \"foot.stl\"\nmass_kg = 0.016\n",
    )
    .unwrap();
    let fast = ["--set", "solver.dt_contact_s=1e-4", "--json"];
    let o = compare(std::slice::from_ref(&good), &fast);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = c["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 7);
    assert!(rows.iter().all(|r| r["failure"].is_null()), "{c}");

    let bad = dir.path().join("lost_mesh.toml");
    std::fs::write(
        &bad,
        "[stepper]\nshape = \"mesh\"\nmesh_file = \"nowhere.stl\"\nmass_kg = 0.016\n",
    )
    .unwrap();
    let o = compare(std::slice::from_ref(&bad), &fast);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("every case failed (7 of 7)"), "{e}");
    let c: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        c["rows"].as_array().unwrap().iter().all(|r| r["failure"]
            .as_str()
            .is_some_and(|f| f.contains("nowhere.stl"))),
        "{c}"
    );
}
