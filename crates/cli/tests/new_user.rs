//! What a new user meets first with `sandhopper run`, `check` and `paper`: a drop's rise as
//! its history shows it, outputs never overwritten unasked, a closed pipe that ends quietly,
//! a viewer that is not there, an output path that cannot be written, huge jobs, starts beyond
//! the run's limits, and a printed summary that says what the scene's kind of run is about.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
        .display()
        .to_string()
}

fn sandhopper(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .expect("start sandhopper")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The values of one column of a history.csv.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

/// A drop: the foot starts 0.5 m above the sand and the spring fires in the air. Momentum is
/// zero at t = 0, so until the landing the centre of mass of the two bodies only falls; the
/// body rises above it by at most its share of the spring's stroke, `mj d / (Mb + mj)` =
/// 0.016 * 0.037 / 0.090 = 6.58 mm. The summary's rise is that of the history (its highest
/// sampled body height, within what sampling misses), not an extrapolation through the lock.
#[test]
fn a_drop_reports_the_rise_its_history_shows() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = sandhopper(
        tmp.path(),
        &[
            "run",
            &scene("paper_vertical.toml"),
            "--set",
            "stepper.initial_sinkage_m=-0.5",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rise = s["max_body_rise_m"].as_f64().unwrap();
    let csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let z = column(&csv, "body_z_m");
    let sampled = z.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b)) - z[0];
    let bound = 0.016 * 0.037 / (0.074 + 0.016);
    assert!(
        rise >= sampled - 1e-12,
        "rise {rise} below the history's {sampled}"
    );
    assert!(rise <= bound + 1e-6, "rise {rise} beyond {bound}");
    assert!(
        sampled > 0.5 * bound,
        "the body rose {sampled} m in the history"
    );
}

/// `run --out DIR` over an earlier run's outputs is refused (exit 2, naming `--force`) and
/// leaves them as they were; with `--force` it replaces them.
#[test]
fn run_out_keeps_an_earlier_run_unless_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let out_s = out.to_str().unwrap();
    let s = scene("resting_stepper.toml");
    let first = sandhopper(tmp.path(), &["run", &s, "--out", out_s]);
    assert_eq!(first.status.code(), Some(0), "{}", text(&first.stderr));
    let before = std::fs::read(out.join("summary.json")).unwrap();
    let again = sandhopper(
        tmp.path(),
        &["run", &s, "--out", out_s, "--set", "stop.t_max_s=0.1"],
    );
    let err = text(&again.stderr);
    assert_eq!(again.status.code(), Some(2), "{err}");
    assert!(
        err.contains("holds the outputs of an earlier run") && err.contains("--force"),
        "{err}"
    );
    assert!(again.stdout.is_empty());
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), before);
    let forced = sandhopper(
        tmp.path(),
        &[
            "run",
            &s,
            "--out",
            out_s,
            "--set",
            "stop.t_max_s=0.1",
            "--force",
        ],
    );
    assert_eq!(forced.status.code(), Some(0), "{}", text(&forced.stderr));
    let after: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        (after["end_time_s"].as_f64().unwrap() - 0.1).abs() < 1e-9,
        "{after}"
    );
}

/// A stdout whose reader has gone before the first line: every command ends at once, quietly
/// (no panic, no message) with code 0.
#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    let tmp = tempfile::tempdir().unwrap();
    let vertical = scene("paper_vertical.toml");
    let mesh = tmp.path().join("foot.obj");
    let commands: Vec<Vec<&str>> = vec![
        vec!["paper"],
        vec!["paper", "--json"],
        vec!["check", &vertical],
        vec!["alpha", "--beta-deg", "30", "--gamma-deg", "-45"],
        vec!["alpha", "--beta-deg", "30", "--gamma-deg", "-45", "--json"],
        vec!["run", &vertical],
        vec!["run", &vertical, "--json"],
        vec!["mesh", &vertical, "--out", mesh.to_str().unwrap()],
        vec!["--help"],
    ];
    for args in &commands {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(BIN)
            .current_dir(tmp.path())
            .args(args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
    }
}

/// `--connect` to an address where no viewer listens gives up after a few seconds, naming the
/// address, instead of waiting for ever; nothing is written.
#[cfg(feature = "rerun")]
#[test]
fn connect_without_a_viewer_times_out_naming_the_address() {
    let tmp = tempfile::tempdir().unwrap();
    let url = "rerun+http://127.0.0.1:1/proxy";
    let mut child = Command::new(BIN)
        .current_dir(tmp.path())
        .args(["run", &scene("paper_vertical.toml"), "--connect", url])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("--connect {url} still waiting after 60 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let o = child.wait_with_output().unwrap();
    let err = text(&o.stderr);
    assert_ne!(o.status.code(), Some(0), "{err}");
    assert!(err.contains(url), "{err}");
    assert!(err.contains("no Rerun viewer answered"), "{err}");
    assert!(o.stdout.is_empty(), "{}", text(&o.stdout));
}

/// `--rrd` naming a directory, or a file in a directory that does not exist, is refused before
/// the run (no step, no `.part` file); an existing recording is kept unless `--force`.
#[cfg(feature = "rerun")]
#[test]
fn rrd_paths_are_checked_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("a_dir.rrd")).unwrap();
    std::fs::write(tmp.path().join("old.rrd"), b"an earlier recording").unwrap();
    let s = scene("paper_vertical.toml");
    for (path, words) in [
        ("a_dir.rrd", "is a directory"),
        ("no/such/dir/run.rrd", "does not exist"),
        ("old.rrd", "--force"),
    ] {
        let t0 = Instant::now();
        let o = sandhopper(tmp.path(), &["run", &s, "--rrd", path]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{path}: {err}");
        assert!(err.contains(words) && err.contains(path), "{path}: {err}");
        assert!(!err.contains("steps"), "{path}: the run started: {err}");
        assert!(t0.elapsed() < Duration::from_secs(20));
    }
    let mut left: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["a_dir.rrd", "old.rrd"]);
    assert_eq!(
        std::fs::read(tmp.path().join("old.rrd")).unwrap(),
        b"an earlier recording"
    );
}

/// The printed summary of a drag is its forces over the window: the mean drag of the buried
/// plate is the closed form of its leading face, `0.185e6 zeta w d^2` = 0.185e6 * 2 * 0.08 *
/// 0.05^2 = 74.0 N (physics.md section 1), plus its bottom edge (b x w at depth d, edge-on and
/// facing down, so loaded at `alpha_x(0, 0)` = C11 + C01 + CM11 = 0.136 of the generic set,
/// docs/physics/edge-on.md): 1e6 zeta b w d * 0.136 = 2e6 * 0.001 * 0.08 * 0.05 * 0.136 =
/// 1.088 N; no force across the motion under `rft`, and no hop lines (apex, energy books)
/// that mean nothing for a drag.
#[test]
fn a_drag_prints_its_forces_not_a_hop() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sandhopper(tmp.path(), &["run", &scene("lateral_drag.toml")]);
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let value = |label: &str| -> f64 {
        let line = out
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("no `{label}` in:\n{out}"));
        line[label.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let drag = value("mean drag force");
    let expected = 0.185e6 * 2.0 * 0.08 * 0.05f64.powi(2) + 2e6 * 0.001 * 0.08 * 0.05 * 0.136;
    assert!((drag - expected).abs() < 1e-3 * expected, "{drag}\n{out}");
    assert!(value("mean side force").abs() < 1e-9, "{out}");
    assert!(out.contains("averaged over              [0, 0.2"), "{out}");
    for absent in ["apex", "energy books", "max body rise"] {
        assert!(!out.contains(absent), "`{absent}` in:\n{out}");
    }
}

/// A traverse prints its hop table and totals that follow from it: the summed distance is the
/// sum of the table's column, the highest rise its largest entry; no first-hop apex lines.
#[test]
fn a_traverse_prints_totals_of_its_hop_table() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sandhopper(tmp.path(), &["run", &scene("traverse_flat.toml")]);
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let mut rises = Vec::new();
    let mut distances = Vec::new();
    for l in out.lines() {
        let cols: Vec<&str> = l.split_whitespace().collect();
        if cols.len() >= 6 && cols[0].parse::<usize>().is_ok() {
            rises.push(cols[1].parse::<f64>().unwrap());
            distances.push(cols[2].parse::<f64>().unwrap());
        }
    }
    assert!(rises.len() >= 2, "{out}");
    let field = |label: &str| -> f64 {
        let line = out.lines().find(|l| l.starts_with(label)).unwrap();
        line[label.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    // The table rounds to 1e-4 m per entry.
    let summed: f64 = distances.iter().sum();
    let n = distances.len() as f64;
    assert!((field("hop distances, summed") - summed).abs() <= 0.5e-4 * n + 1e-9);
    let highest = rises.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    assert!((field("highest hop rise") - highest).abs() <= 0.5e-4 + 1e-9);
    assert_eq!(field("hops") as usize, rises.len());
    for absent in ["max body rise", "apex time", "body tilt at apex"] {
        assert!(!out.contains(absent), "`{absent}` in:\n{out}");
    }
}

/// The reduced model's parameters beyond their ranges are input (exit 2, naming the key and
/// its range) before anything runs: `zeta` 1e308, a stepper of 1e-12 kg, and a precompression
/// of 1e6 m (within its range it would launch the body beyond the run's 300 m/s).
#[test]
fn paper_parameters_beyond_their_ranges_are_input() {
    let tmp = tempfile::tempdir().unwrap();
    for (args, words) in [
        (
            &["paper", "--zeta", "1e308"][..],
            &["--zeta", "[0, 1e6]"][..],
        ),
        (
            &["paper", "--set", "mj=1e-12"],
            &["stepper_mass", "[1e-4, 1000] kg"],
        ),
        (
            &["paper", "--set", "d=1e6"],
            &["initial_spring_compression", "[0, 1] m"],
        ),
        (
            &["paper", "--set", "d=1", "--set", "ks=1e7"],
            &["300 m/s", "lower d or ks"],
        ),
    ] {
        let o = sandhopper(tmp.path(), args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        for w in words {
            assert!(err.contains(w), "{args:?}: no `{w}` in {err}");
        }
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

/// `check` prints the whole run's estimate, and says when `run` will ask for `--yes`.
#[test]
fn check_prints_the_runs_estimate() {
    let tmp = tempfile::tempdir().unwrap();
    let s = scene("paper_vertical.toml");
    let o = sandhopper(tmp.path(), &["check", &s]);
    let out = text(&o.stdout);
    assert!(out.contains("estimate of the run: about "), "{out}");
    assert!(!out.contains("--yes"), "{out}");
    let o = sandhopper(
        tmp.path(),
        &[
            "check",
            &s,
            "--set",
            "solver.dt_contact_s=1e-8",
            "--set",
            "solver.dt_flight_s=1e-8",
            "--set",
            "stop.at=\"time\"",
            "--set",
            "stop.t_max_s=1e4",
        ],
    );
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        out.contains("1.00e12 steps") && out.contains("--yes"),
        "{out}"
    );
}

/// A heightfield node beyond the run's distance (1e308 m, finite) is input, refused before the
/// run with the file, line and column, not a blow-up at the first step.
#[test]
fn a_heightfield_node_beyond_the_runs_distance_is_input() {
    let tmp = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let csv = std::fs::read_to_string(src.join("terrain/bumps.csv")).unwrap();
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    let last = lines.len() - 1;
    let mut cols: Vec<String> = lines[last].split(',').map(str::to_string).collect();
    cols[0] = "1e308".into();
    lines[last] = cols.join(",");
    std::fs::create_dir(tmp.path().join("terrain")).unwrap();
    std::fs::write(
        tmp.path().join("terrain/bumps.csv"),
        lines.join("\n") + "\n",
    )
    .unwrap();
    std::fs::copy(src.join("bumpy_hop.toml"), tmp.path().join("bumpy.toml")).unwrap();
    for cmd in ["check", "run"] {
        let o = sandhopper(tmp.path(), &[cmd, "bumpy.toml"]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains(&format!("line {}, column 1", last + 1))
                && err.contains("1e308")
                && err.contains("[-10000, 10000] m"),
            "{cmd}: {err}"
        );
    }
}
