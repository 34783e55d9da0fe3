//! `sandhopper mesh`: the exported stepper runs the same hop as the shape (the JSON summaries
//! agree), a bad `--out` exits 2 without writing, and `output.foot_loads` writes its files.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml")
}

fn run_json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn exported_wedge_runs_the_same_hop() {
    let dir = tempfile::tempdir().unwrap();
    let foot = dir.path().join("foot.obj");
    let sc = scene();
    let sc = sc.to_str().unwrap();
    let out = Command::new(BIN)
        .args(["mesh", sc, "--set", "stepper.shape=wedge", "--out"])
        .arg(&foot)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shape = run_json(&["run", sc, "--set", "stepper.shape=wedge", "--json"]);
    let file = format!("stepper.mesh_file={}", foot.display());
    let mesh = run_json(&[
        "run",
        sc,
        "--set",
        "stepper.shape=mesh",
        "--set",
        &file,
        "--json",
    ]);
    for key in ["max_body_rise_m", "max_sinkage_m", "steps", "energy"] {
        assert_eq!(shape[key], mesh[key], "{key}");
    }
}

#[test]
fn bad_out_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("foot.ply");
    let out = Command::new(BIN)
        .args(["mesh", scene().to_str().unwrap(), "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains(".obj or .stl"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn foot_loads_write_their_files_and_summary_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(BIN)
        .args([
            "run",
            scene().to_str().unwrap(),
            "--set",
            "output.foot_loads=true",
            "--json",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "peak_pressure_pa",
        "peak_mount_force_n",
        "peak_mount_moment_n_m",
    ] {
        assert!(s[key].as_f64().is_some_and(|v| v >= 0.0), "{key}: {s}");
    }
    assert!(s["peak_mount_force_n"].as_f64().unwrap() > 30.0, "{s}");
    for f in [
        "foot_loads.ply",
        "foot_loads.csv",
        "mount.csv",
        "summary.json",
    ] {
        assert!(dir.path().join(f).is_file(), "{f}");
    }
    // Without the key the summary has none of them (the goldens stay as they were).
    let plain = run_json(&["run", scene().to_str().unwrap(), "--json"]);
    assert!(plain.get("peak_pressure_pa").is_none());
}

#[test]
fn an_existing_out_file_is_replaced_only_with_force() {
    let dir = tempfile::tempdir().unwrap();
    let foot = dir.path().join("foot.obj");
    std::fs::write(&foot, "kept\n").unwrap();
    let mesh = |extra: &[&str]| {
        Command::new(BIN)
            .args(["mesh", scene().to_str().unwrap(), "--out"])
            .arg(&foot)
            .args(extra)
            .output()
            .unwrap()
    };
    let out = mesh(&[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&foot).unwrap(), "kept\n");
    let out = mesh(&["--force"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::read_to_string(&foot).unwrap().starts_with("# "));
}
