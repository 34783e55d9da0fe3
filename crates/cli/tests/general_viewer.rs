//! `sandhopper run SCENE --rrd FILE` on a general scene: the recording is written whole (the
//! summary unchanged by it), and a bad `--rrd` is refused with exit 2 before the run. What the
//! recording holds is checked in `crates/viz/tests/general_rrd.rs`.

#![allow(clippy::unwrap_used, clippy::expect_used)]
#![cfg(feature = "rerun")]

use std::path::PathBuf;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}"))
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).arg("run").args(args).output().unwrap()
}

#[test]
fn a_general_scene_is_recorded_and_its_summary_is_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("drop.rrd");
    let s = scene("drop_box.toml");
    let s = s.to_str().unwrap();
    let plain = run(&[s, "--json"]);
    assert!(
        plain.status.success(),
        "{}",
        String::from_utf8_lossy(&plain.stderr)
    );
    let rec = run(&[s, "--json", "--rrd", rrd.to_str().unwrap()]);
    assert!(
        rec.status.success(),
        "{}",
        String::from_utf8_lossy(&rec.stderr)
    );
    assert_eq!(
        plain.stdout, rec.stdout,
        "recording does not change the run"
    );
    let bytes = std::fs::read(&rrd).unwrap();
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
    assert!(!dir.path().join("drop.rrd.part").exists());

    // An earlier recording is kept without --force; a missing directory is refused.
    let again = run(&[s, "--rrd", rrd.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert_eq!(std::fs::read(&rrd).unwrap(), bytes);
    let missing = dir.path().join("no/such/dir/x.rrd");
    let bad = run(&[s, "--rrd", missing.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("does not exist"));
}
