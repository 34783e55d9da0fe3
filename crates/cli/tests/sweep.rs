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

    let log = t.path().join("cut.log");
    let mut child = Command::new(BIN)
        .args(sweep_args(dt))
        .args(["--out", cut.to_str().unwrap(), "--jobs", "1"])
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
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
    // An unfinished sweep has no result files: nothing looks complete.
    for f in ["results.csv", "results.json"] {
        assert!(!cut.join(f).exists(), "{f} of an unfinished sweep");
    }
    // What the sweep printed when it started continues it.
    let printed = read(&log);
    let resume = printed
        .lines()
        .find_map(|l| l.strip_prefix("if interrupted (Ctrl-C), continue with: "))
        .unwrap_or_else(|| panic!("no resume command in: {printed}"));
    assert!(resume.ends_with(" --resume"), "{resume}");
    let o = Command::new("sh").args(["-c", resume]).output().unwrap();
    ok(&o);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains(&format!("{done} of 6 cases already done")),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // Resuming a finished sweep runs nothing and writes the same files.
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

/// The reduced engine's 3-case sweep, into `out` in `cwd`, with `extra` flags.
fn reduced(cwd: &Path, scene: &str, extra: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(cwd)
        .args(["sweep", scene, "--engine", "reduced"])
        .args(["--vary", "stepper.slope_deg=30,60,90"])
        .args(extra)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `--resume` is keyed on the scene's content: the same file as `./edit.toml` resumes; the
/// file edited under its name (zeta), or another folder's file of the same name, is refused as
/// a different sweep, so that no results mix two scenes.
#[test]
fn resume_is_keyed_on_the_scene_content_not_its_path() {
    let t = tempfile::tempdir().unwrap();
    let (a, b) = (t.path().join("a"), t.path().join("b"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    let text = read(&scene());
    let edited = text.replace("zeta = 2.0", "zeta = 4.0");
    assert_ne!(edited, text, "the scene sets zeta = 2.0");
    std::fs::write(a.join("edit.toml"), &text).unwrap();
    std::fs::write(b.join("edit.toml"), &edited).unwrap();
    ok(&reduced(&a, "edit.toml", &["--out", "sw"]));
    let csv = read(&a.join("sw/results.csv"));
    let o = reduced(&a, "./edit.toml", &["--out", "sw", "--resume"]);
    ok(&o);
    assert!(
        stderr(&o).contains("3 of 3 cases already done"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&a.join("sw/results.csv")), csv);
    // Another folder's edit.toml, another zeta.
    let o = reduced(&b, "edit.toml", &["--out", "../a/sw", "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("different sweep"), "{}", stderr(&o));
    assert!(stderr(&o).contains("scene's content"), "{}", stderr(&o));
    // The same file, edited.
    std::fs::write(a.join("edit.toml"), &edited).unwrap();
    let o = reduced(&a, "edit.toml", &["--out", "sw", "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("scene's content"), "{}", stderr(&o));
    assert_eq!(read(&a.join("sw/results.csv")), csv, "untouched");
}

/// Without `--out` the directory depends on what makes the sweep different: the README's
/// gravity sweep with and without `--engine reduced` writes two directories, each named on
/// stderr; the same sweep again says to add --resume, and --resume finds its directory.
#[test]
fn default_directory_depends_on_the_sweep() {
    let t = tempfile::tempdir().unwrap();
    let scene = scene();
    let gravity = |extra: &[&str]| {
        Command::new(BIN)
            .current_dir(t.path())
            .arg("sweep")
            .arg(&scene)
            .args(["--vary", "world.gravity_m_per_s2=9.81,3.71,1.62,0.0057"])
            .args(["--set", "stepper.subdivisions=[4,3]"])
            .args(extra)
            .output()
            .unwrap()
    };
    let three_d = gravity(&[]);
    ok(&three_d);
    let reduced = gravity(&["--engine", "reduced"]);
    ok(&reduced);
    let dirs: Vec<String> = std::fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(dirs.len(), 2, "{dirs:?}");
    for d in &dirs {
        assert!(d.starts_with("sweep-paper_vertical-"), "{d}");
        assert!(t.path().join(d).join("results.csv").is_file());
        assert!(
            stderr(&three_d).contains(d.as_str()) || stderr(&reduced).contains(d.as_str()),
            "{d} is not named"
        );
    }
    let again = gravity(&["--engine", "reduced"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        stderr(&again).contains("add --resume"),
        "{}",
        stderr(&again)
    );
    let resumed = gravity(&["--engine", "reduced", "--resume"]);
    ok(&resumed);
    assert!(stderr(&resumed).contains("4 of 4 cases already done"));
}

/// `--jobs 0` is refused by every command that takes it; a huge `--jobs` runs on no more
/// workers than cores and cases (it once started that many threads).
#[test]
fn jobs_zero_is_refused_and_huge_jobs_are_capped() {
    let t = tempfile::tempdir().unwrap();
    let s = scene();
    let s = s.to_str().unwrap();
    for args in [
        vec!["sweep", s, "--vary", "medium.zeta=1,2", "--jobs", "0"],
        vec!["fit", s, "--fit", "medium.zeta=1:3", "--jobs", "0"],
        vec![
            "optimize",
            s,
            "--param",
            "medium.zeta=1:3",
            "--objective",
            "max_body_rise_m",
            "--jobs",
            "0",
        ],
        vec!["compare", s, "--stepper", "x.toml", "--jobs", "0"],
        vec!["paper", "--engine", "3d", "--jobs", "0"],
    ] {
        let o = Command::new(BIN)
            .current_dir(t.path())
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("at least 1"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
    let t0 = Instant::now();
    let o = reduced(t.path(), s, &["--jobs", "99999999999", "--out", "huge"]);
    ok(&o);
    let cores = std::thread::available_parallelism().unwrap().get();
    let want = format!("3 cases on {} worker", cores.min(3));
    assert!(
        stderr(&o).contains(&want),
        "want `{want}` in {}",
        stderr(&o)
    );
    assert!(t0.elapsed() < Duration::from_secs(60), "{:?}", t0.elapsed());
}

/// A million-case sweep prints its size and estimate and stops, before loading the cases,
/// unless given --yes; nothing is written.
#[test]
fn a_million_cases_wait_for_yes() {
    let t = tempfile::tempdir().unwrap();
    let t0 = Instant::now();
    let o = Command::new(BIN)
        .current_dir(t.path())
        .arg("sweep")
        .arg(scene())
        .args(["--vary", "medium.zeta=1:1000:1"])
        .args(["--vary", "hopper.damping_n_s_per_m=0:0.999:0.001"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("1000000 cases on"), "{e}");
    assert!(e.contains("--yes"), "{e}");
    assert!(t0.elapsed() < Duration::from_secs(20), "{:?}", t0.elapsed());
    assert_eq!(
        std::fs::read_dir(t.path()).unwrap().count(),
        0,
        "nothing written"
    );
}

/// The console table shows the metrics of the scene's kind of run: a traverse its distance and
/// cost of transport, a drag its mean force, a hop its rise.
#[test]
fn console_table_shows_the_metrics_of_the_run_kind() {
    let t = tempfile::tempdir().unwrap();
    let table = |scene: &str, extra: &[&str]| {
        let o = Command::new(BIN)
            .current_dir(t.path())
            .arg("sweep")
            .arg(
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("../../scenes")
                    .join(scene),
            )
            .args(extra)
            .output()
            .unwrap();
        ok(&o);
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let traverse = table(
        "traverse_flat.toml",
        &[
            "--vary",
            "hopper.launch_tilt_deg=10",
            "--set",
            "traverse.hops=1",
        ],
    );
    let head = traverse.lines().next().unwrap();
    assert!(
        head.contains("distance m") && head.contains("cost of transp."),
        "{traverse}"
    );
    assert!(!head.contains("rise m"), "{traverse}");
    let row = traverse.lines().nth(1).unwrap();
    assert!(
        !row.contains(" - "),
        "a traverse has a distance and a cost: {traverse}"
    );
    let drag = table("lateral_drag.toml", &["--vary", "medium.zeta=2"]);
    let head = drag.lines().next().unwrap();
    assert!(
        head.contains("drag force N") && !head.contains("rise m"),
        "{drag}"
    );
    let hop = table(
        "paper_vertical.toml",
        &["--vary", "medium.zeta=2", "--engine", "reduced"],
    );
    assert!(hop.lines().next().unwrap().contains("rise m"), "{hop}");
}

/// Ctrl-C (SIGINT) in the middle of a sweep: the sweep says how to continue after the signal,
/// ends with the signal's status (128 + 2), leaves no result files, and the command it printed
/// continues it to the end.
#[test]
fn ctrl_c_says_how_to_continue() {
    let t = tempfile::tempdir().unwrap();
    let cut = t.path().join("cut");
    let log = t.path().join("cut.log");
    let mut child = Command::new(BIN)
        .args(sweep_args("2e-6"))
        .args(["--out", cut.to_str().unwrap(), "--jobs", "1"])
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let cases = cut.join("cases.jsonl");
    let t0 = Instant::now();
    while std::fs::read_to_string(&cases).map_or(0, |s| s.lines().count()) < 1 {
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended early");
        assert!(t0.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = child.id().to_string();
    let k = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(k.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    for f in ["results.csv", "results.json"] {
        assert!(!cut.join(f).exists(), "{f} of an interrupted sweep");
    }
    let printed = read(&log);
    let resume = printed
        .lines()
        .find_map(|l| {
            l.strip_prefix(
                "interrupted: the finished cases are kept in the journal; continue with: ",
            )
        })
        .unwrap_or_else(|| panic!("no hint after the interruption in: {printed}"));
    assert!(resume.ends_with(" --resume"), "{resume}");
    let o = Command::new("sh").args(["-c", resume]).output().unwrap();
    ok(&o);
    assert_eq!(read(&cases).lines().count(), 6);
    assert!(cut.join("results.csv").exists());
}
