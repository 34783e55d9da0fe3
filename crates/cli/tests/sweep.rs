//! `sandhopper sweep` / `sweep-merge` / `paper --engine 3d` through the binary: results are in
//! case order and byte-identical whatever the thread count, after a kill and `--resume`, and
//! after sharding and merging; bad keys are input errors (exit code 2).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml")
}

/// Six cases (3 slopes x 2 zetas) on a coarse plate.
fn sweep_args(dt_contact: &str) -> Vec<String> {
    [
        "sweep",
        scene().to_str().unwrap(),
        "--vary",
        "stepper.slope_deg=70:90:10",
        "--vary",
        "medium.zeta=2,4",
        "--set",
        &format!("solver.dt_contact_s={dt_contact}"),
        "--set",
        "stepper.subdivisions=[4,3]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn run(args: &[String], extra: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .args(extra)
        .output()
        .expect("run sandhopper")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn sweep_into(dir: &Path, dt: &str, extra: &[&str]) {
    let mut e = vec!["--out", dir.to_str().unwrap()];
    e.extend_from_slice(extra);
    ok(&run(&sweep_args(dt), &e));
}

#[test]
fn results_identical_for_one_and_two_jobs() {
    let t = tempfile::tempdir().unwrap();
    let (a, b) = (t.path().join("j1"), t.path().join("j2"));
    sweep_into(&a, "5e-5", &["--jobs", "1"]);
    sweep_into(&b, "5e-5", &["--jobs", "2"]);
    let csv = read(&a.join("results.csv"));
    assert_eq!(csv, read(&b.join("results.csv")));
    assert_eq!(read(&a.join("results.json")), read(&b.join("results.json")));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 7, "{csv}");
    assert!(lines[0].starts_with("case,stepper.slope_deg,medium.zeta,max_body_rise_m,"));
    assert!(lines[0].ends_with(
        ",mean_drag_force_n,total_distance_m,cost_of_transport,footprint_area_m2,\
             peak_pressure_pa,peak_mount_force_n,peak_mount_moment_n_m,complete,stop_reason"
    ));
    // Case order: first key slowest.
    assert!(lines[1].starts_with("0,70,2,"));
    assert!(lines[2].starts_with("1,70,4,"));
    assert!(lines[6].starts_with("5,90,4,"));
    assert!(
        lines[1..].iter().all(|l| l.ends_with(",true,apex")),
        "{csv}"
    );
    // The JSON carries the same rows.
    let v: serde_json::Value = serde_json::from_str(&read(&a.join("results.json"))).unwrap();
    assert_eq!(v["cases"].as_array().unwrap().len(), 6);
    assert_eq!(v["cases"][5]["stepper.slope_deg"], 90);
    assert_eq!(v["cases"][5]["medium.zeta"], 4);
}

#[test]
fn killed_and_resumed_sweep_equals_uninterrupted() {
    let t = tempfile::tempdir().unwrap();
    let (full, cut) = (t.path().join("full"), t.path().join("cut"));
    // Fine steps so that a case takes long enough to be killed in the middle of the sweep.
    let dt = "2e-6";
    sweep_into(&full, dt, &["--jobs", "2"]);

    let mut child = Command::new(BIN)
        .args(sweep_args(dt))
        .args(["--out", cut.to_str().unwrap(), "--jobs", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let cases = cut.join("cases.jsonl");
    let t0 = Instant::now();
    loop {
        let n = std::fs::read_to_string(&cases).map_or(0, |s| s.lines().count());
        if n >= 2 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before two cases were recorded"
        );
        assert!(t0.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "the sweep finished before it could be killed"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    let done = read(&cases).lines().count();
    assert!((2..6).contains(&done), "{done} cases recorded at the kill");

    sweep_into(&cut, dt, &["--jobs", "2", "--resume"]);
    assert_eq!(
        read(&full.join("results.csv")),
        read(&cut.join("results.csv"))
    );
    assert_eq!(
        read(&full.join("results.json")),
        read(&cut.join("results.json"))
    );
    assert_eq!(read(&cases).lines().count(), 6);

    // Resuming with another sweep is refused.
    let o = run(
        &sweep_args(dt),
        &[
            "--out",
            cut.to_str().unwrap(),
            "--resume",
            "--vary",
            "hopper.damping_n_s_per_m=0,1",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweep"));
}

#[test]
fn merged_shards_equal_unsharded_sweep() {
    let t = tempfile::tempdir().unwrap();
    let p = |n: &str| t.path().join(n);
    sweep_into(&p("all"), "5e-5", &[]);
    sweep_into(&p("s0"), "5e-5", &["--shard", "0/2"]);
    sweep_into(&p("s1"), "5e-5", &["--shard", "1/2"]);
    assert_eq!(read(&p("s0").join("results.csv")).lines().count(), 4);

    // One shard alone is incomplete.
    let o = Command::new(BIN)
        .args(["sweep-merge", p("s0").to_str().unwrap(), "--out"])
        .arg(p("bad"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    // The same shard twice is refused.
    let o = Command::new(BIN)
        .args(["sweep-merge"])
        .args([p("s0"), p("s0"), p("s1")])
        .arg("--out")
        .arg(p("bad"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));

    let o = Command::new(BIN)
        .args(["sweep-merge"])
        .args([p("s1"), p("s0")])
        .arg("--out")
        .arg(p("merged"))
        .output()
        .unwrap();
    ok(&o);
    assert_eq!(
        read(&p("all").join("results.csv")),
        read(&p("merged").join("results.csv"))
    );
    assert_eq!(
        read(&p("all").join("results.json")),
        read(&p("merged").join("results.json"))
    );
}

#[test]
fn bad_vary_key_is_an_input_error() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let o = Command::new(BIN)
        .args(["sweep", scene().to_str().unwrap()])
        .args(["--vary", "stepper.slope_dg=20:90:5", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("stepper.slope_dg"), "{err}");
    assert!(!out.exists(), "nothing may be written for a bad sweep");
    // A value out of range in one case fails before any case runs.
    let o = Command::new(BIN)
        .args(["sweep", scene().to_str().unwrap()])
        .args(["--vary", "stepper.slope_deg=80:100:10", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("stepper.slope_deg"));
    assert!(!out.exists());
}

#[test]
fn paper_engine_3d_matches_reduced_model_with_paper_law() {
    let o = Command::new(BIN)
        .args([
            "paper", "--engine", "3d", "--law", "paper", "--json", "--scene",
        ])
        .arg(scene())
        .output()
        .unwrap();
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["engine"], "3d");
    assert_eq!(v["law_3d"], "paper");
    assert_eq!(v["law_reduced"], "paper");
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 7);
    for c in cases {
        let (r3, rr) = (
            c["rise_3d_m"].as_f64().unwrap(),
            c["rise_reduced_m"].as_f64().unwrap(),
        );
        assert!(c["complete_3d"].as_bool().unwrap(), "{c}");
        assert!(
            (r3 - rr).abs() < 0.02 * rr,
            "slope {}: {r3} vs {rr}",
            c["slope_deg"]
        );
        assert!(c["experiment_mean_m"].as_f64().unwrap() > 0.0);
    }
}
