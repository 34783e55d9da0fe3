//! A large stepper: `check` and `run` say what it will cost before they build it, and the count
//! they give is the mesh they build.

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml")
}

/// A 600 x 600 plate has 4 (600 * 600 + 600 + 600) = 1 444 800 facets (six faces of quads,
/// two triangles each): above the one-million threshold, so the estimate comes first, on
/// stderr, and the built stepper has exactly the facets it names.
#[test]
fn check_estimates_a_large_plate_before_building_it() {
    let out = Command::new(BIN)
        .arg("check")
        .arg(scene())
        .args(["--set", "stepper.subdivisions=[600,600]"])
        .output()
        .expect("run sandhopper");
    assert!(out.status.success(), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        err.contains("note: large stepper: 1444800 stepper facets: about 312 MB of memory"),
        "{err}"
    );
    assert!(stdout.contains("stepper  1444800 facets"), "{stdout}");
    assert!(
        stdout.contains("estimate: 1444800 stepper facets"),
        "{stdout}"
    );
}

/// The shipped plate (16 x 12) is small: no note, and `check` still gives its estimate.
#[test]
fn a_small_plate_gets_no_note() {
    let out = Command::new(BIN)
        .arg("check")
        .arg(scene())
        .output()
        .expect("run sandhopper");
    assert!(out.status.success(), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("large stepper"), "{err}");
    // 4 (16 * 12 + 12 + 16) = 880 facets.
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("estimate: 880 stepper facets"), "{stdout}");
}
