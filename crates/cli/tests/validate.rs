//! `sandhopper validate` through the binary: `--list`, an unknown `--case` (exit 2, naming the
//! allowed ones), `--out` refusing an earlier report without `--force`, `--json` headlines, and
//! a case outside its tolerance exiting 1.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn validate(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("validate")
        .arg("--root")
        .arg(root())
        .args(args)
        .output()
        .expect("run sandhopper")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn list_and_unknown_case() {
    let o = validate(&["--list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    for c in [
        "plate-insertion",
        "footpad",
        "li2013-identities",
        "table2",
        "plate-push",
    ] {
        assert!(s.contains(c), "{c} not listed:\n{s}");
    }
    let o = validate(&["--case", "nope"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nope") && stderr(&o).contains("footpad"));
}

#[test]
fn out_refuses_an_earlier_report_and_json_has_headlines() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rep");
    let out_s = out.to_str().unwrap();
    let args = [
        "--fast",
        "--case",
        "li2013-identities",
        "--out",
        out_s,
        "--json",
    ];
    let o = validate(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let js: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let h = &js["cases"][0]["headlines"][0];
    // alpha_z(0, 90 deg) = 1 (physics.md section 1): within the published decimals.
    assert!(h["rms"].as_f64().unwrap() <= 5e-4, "{h}");
    assert!(out.join("report.md").exists() && out.join("report.json").exists());
    let o = validate(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(validate(&forced).status.success());
}

#[test]
fn a_broken_tolerance_exits_1() {
    // A user case whose tolerance no run can keep: a plate pushed into sand whose zeta is
    // ten times the calibrated one, against the five trials.
    let dir = tempfile::tempdir().unwrap();
    let r = dir.path();
    std::fs::create_dir_all(r.join("scenes")).unwrap();
    std::fs::create_dir_all(r.join("validation/stiff")).unwrap();
    let src = root().join("validation");
    let scene = std::fs::read_to_string(src.join("plate_push/plate_push.toml")).unwrap();
    std::fs::write(r.join("validation/stiff/plate_push.toml"), scene).unwrap();
    std::fs::copy(
        src.join("plate_insertion/force_depth.csv"),
        r.join("validation/stiff/force_depth.csv"),
    )
    .unwrap();
    std::fs::write(
        r.join("validation/stiff/case.toml"),
        "[case]\nname = \"stiff\"\nscene = \"plate_push.toml\"\ndata = \"force_depth.csv\"\n\
         sets = [\"medium.zeta=11.24\"]\n[[compare]]\nquantity = \"force_depth_n\"\nunit = \"N\"\n\
         history_x = \"plate.depth_m\"\nhistory_y = \"plate.sand_fz_n\"\ndata_x = \"depth_m\"\n\
         data_y = \"force_n\"\ntolerance = 3.2\n",
    )
    .unwrap();
    let o = Command::new(BIN)
        .args(["validate", "--case", "stiff", "--json", "--root"])
        .arg(r)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let js: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Ten times too stiff: the RMS is about nine times the mean force of the trials.
    assert!(js["cases"][0]["headlines"][0]["rms"].as_f64().unwrap() > 100.0);
    assert!(stderr(&o).contains("tolerance"), "{}", stderr(&o));
}

#[test]
fn readme_table_is_the_committed_report() {
    // README's "How far to trust it" table is tools/validation_table.py's from
    // validation/report/report.json; regenerate both with `sandhopper validate --out
    // validation/report --force` and `python3 tools/validation_table.py`.
    let out = Command::new("python3")
        .arg(root().join("tools/validation_table.py"))
        .arg("--check")
        .output()
        .expect("python3 (needed for tools/validation_table.py)");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
