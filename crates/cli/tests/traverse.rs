//! `sandhopper run` on a traverse: bad traverse input exits 2 naming the key, and on a pipe
//! (not a terminal) no progress bar is drawn.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/traverse_flat.toml")
}

#[test]
fn bad_traverse_input_exits_2_naming_the_key() {
    for (set, key) in [
        ("traverse.hops=0", "traverse.hops"),
        ("traverse.hops=2.5", "hops"),
        ("traverse.rearm_time_s=-1", "traverse.rearm_time_s"),
        (
            "traverse.attitude_max_torque_n_m=nan",
            "traverse.attitude_max_torque_n_m",
        ),
        ("traverse.colour=1", "colour"),
        ("stop.at=apex", "stop.at"),
    ] {
        let out = Command::new(BIN)
            .args(["run", scene().to_str().unwrap(), "--set", set])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(key), "{set}: {err}");
        assert!(out.stdout.is_empty(), "{set}: printed a result");
    }
}

/// One hop, on a pipe: the summary and the hop table, and nothing of a progress bar on stderr.
#[test]
fn no_progress_bar_on_a_pipe() {
    let out = Command::new(BIN)
        .args(["run", scene().to_str().unwrap(), "--set", "traverse.hops=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stdout.contains("hops done"), "{stdout}");
    assert!(stdout.contains("total distance"), "{stdout}");
    assert!(!stderr.contains("hop 1/1"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}
