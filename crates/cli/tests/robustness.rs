//! Bad input, blow-ups and lost work: the `sandhopper` binary on broken scenes, flags and
//! meshes (exit 2, one message naming file, line and column, key and what is allowed, no output
//! written), on runs that blow up (exit 3, outputs written and marked incomplete), and on a run
//! killed mid-way (no truncated file).
//!
//! The table [`cases`] drives most of it: each row is a scene (inline TOML, an edit of [`BASE`],
//! a file under `tests/data/scenes/`, or a shipped scene), extra arguments, the exit code, and
//! words that must appear in stderr. Every row runs through `sandhopper check` and/or
//! `sandhopper run --out DIR`. `@` in the words stands for `scene.toml:LINE:` where LINE is the
//! line of the row's `line_of` text in the scene written for the row.
//!
//! To read every message: `SANDHOPPER_SHOW_MESSAGES=1 cargo test --release -p sandhopper --test
//! robustness broken -- --nocapture`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

mod robustness {
    pub mod input_rows;
    pub mod scene_rows;
    pub mod table;
}
use robustness::table::{BASE, BLOW_UP, Case, Cmds, Src};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

/// Every row of the table.
fn cases() -> Vec<Case> {
    let mut rows = robustness::scene_rows::scene_rows();
    rows.extend(robustness::input_rows::input_rows());
    rows
}

/// Run the binary in `dir` with `args`.
fn sandhopper(dir: &Path, args: &[&str], threads: Option<usize>) -> Output {
    let mut c = Command::new(BIN);
    c.current_dir(dir).args(args);
    if let Some(n) = threads {
        c.env("RAYON_NUM_THREADS", n.to_string());
    }
    match c.output() {
        Ok(o) => o,
        Err(e) => panic!("cannot start {BIN}: {e}"),
    }
}

/// The scene argument for a row (files written into `dir`), and the scene text if known.
fn prepare(src: Src, dir: &Path) -> (Option<String>, Option<String>) {
    let write = |text: &[u8]| {
        std::fs::write(dir.join("scene.toml"), text).unwrap();
        Some("scene.toml".to_string())
    };
    match src {
        Src::Inline(t) => (write(t.as_bytes()), Some(t.to_string())),
        Src::Edit(find, replace) => {
            assert!(BASE.contains(find), "BASE has no `{find}`");
            let t = BASE.replacen(find, replace, 1);
            (write(t.as_bytes()), Some(t))
        }
        Src::Bytes(b) => (write(b), None),
        Src::Data(rel) => (Some(data(rel).display().to_string()), None),
        Src::Shipped(name) => {
            std::fs::write(dir.join("scene.toml"), "not a scene directory\n").unwrap();
            (
                Some(workspace().join("scenes").join(name).display().to_string()),
                None,
            )
        }
        Src::Missing => (Some("no_such_scene.toml".into()), None),
        Src::Directory => {
            std::fs::create_dir_all(dir.join("a_dir.toml")).unwrap();
            (Some("a_dir.toml".into()), None)
        }
        Src::NoScene => (None, None),
    }
}

/// Every line has the header's number of columns, and the file ends with a newline.
fn assert_csv_well_formed(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(
        text.ends_with('\n'),
        "{} does not end with a newline",
        path.display()
    );
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let n = header.split(',').count();
    assert!(n > 10, "header of {}: {header}", path.display());
    let mut rows = 0;
    for (i, l) in lines.enumerate() {
        assert_eq!(
            l.split(',').count(),
            n,
            "line {} of {}: {l}",
            i + 2,
            path.display()
        );
        for v in l.split(',') {
            assert!(
                v.parse::<f64>().is_ok(),
                "line {} of {}: `{v}`",
                i + 2,
                path.display()
            );
        }
        rows += 1;
    }
    rows
}

fn summary(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn run_case(c: &Case, cmd: &str) -> Result<(), String> {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (scene, text) = prepare(c.src, dir);
    let mut args: Vec<String> = vec![cmd.to_string()];
    args.extend(scene);
    args.extend(c.args.iter().map(|s| s.to_string()));
    let out_dir = dir.join("out").join("run");
    if cmd == "run" && !c.args.contains(&"--out") {
        args.push("--out".into());
        args.push(out_dir.display().to_string());
    }
    let argv: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = sandhopper(dir, &argv, None);
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    let ctx = format!(
        "`sandhopper {}`\nstderr:\n{stderr}\nstdout:\n{stdout}",
        argv.join(" ")
    );
    let code = o.status.code();
    if std::env::var_os("SANDHOPPER_SHOW_MESSAGES").is_some() {
        eprintln!("[{}] {cmd} -> {code:?}\n{stderr}", c.name);
    }
    if code != Some(c.code) {
        return Err(format!("exit {code:?}, expected {}: {ctx}", c.code));
    }
    if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
        return Err(format!("panic: {ctx}"));
    }
    for w in c.words {
        let w = if *w == "@" {
            let text = text.as_deref().ok_or("`@` needs scene text")?;
            let marker = c.line_of.ok_or("`@` needs line_of")?;
            let line = text
                .lines()
                .position(|l| l.contains(marker))
                .ok_or_else(|| format!("`{marker}` is not in the scene"))?
                + 1;
            format!("scene.toml:{line}:")
        } else {
            (*w).to_string()
        };
        if !stderr.contains(&w) {
            return Err(format!("stderr lacks `{w}`: {ctx}"));
        }
    }
    let clap = matches!(c.src, Src::NoScene) || c.args.contains(&"--bogus");
    match c.code {
        2 if !clap => {
            let lines: Vec<&str> = stderr.lines().collect();
            if lines.len() != 1 || !lines[0].starts_with("error: ") {
                return Err(format!("not one `error:` line: {ctx}"));
            }
            if !stdout.is_empty() {
                return Err(format!("output on stdout: {ctx}"));
            }
            if dir.join("out").exists() {
                return Err(format!("an output directory was created: {ctx}"));
            }
        }
        3 => {
            let errors = stderr.lines().filter(|l| l.starts_with("error: ")).count();
            if errors != 1 {
                return Err(format!("{errors} `error:` lines: {ctx}"));
            }
            let s = summary(&out_dir.join("summary.json"));
            if s["complete"] != serde_json::Value::Bool(false) {
                return Err(format!("summary.json not marked incomplete: {s}"));
            }
            if s["stop_reason"] != "numerical error" {
                return Err(format!("stop_reason: {s}"));
            }
            let rows = assert_csv_well_formed(&out_dir.join("history.csv"));
            if rows < 1 {
                return Err(format!("history.csv has no rows: {ctx}"));
            }
        }
        0 if cmd == "run" => {
            let s = summary(&out_dir.join("summary.json"));
            if s["complete"] != serde_json::Value::Bool(true) {
                return Err(format!("summary.json not complete: {s}"));
            }
            assert_csv_well_formed(&out_dir.join("history.csv"));
        }
        _ => {}
    }
    Ok(())
}

#[test]
fn broken_scenes_flags_and_meshes() {
    let cases = cases();
    let mut failures = Vec::new();
    let mut runs = 0;
    for c in &cases {
        let cmds: &[&str] = match c.cmds {
            Cmds::Both => &["check", "run"],
            Cmds::Check => &["check"],
            Cmds::Run => &["run"],
        };
        for cmd in cmds {
            runs += 1;
            if let Err(e) = run_case(c, cmd) {
                failures.push(format!("[{}] {cmd}: {e}", c.name));
            }
        }
    }
    assert!(runs > 150, "{runs} runs");
    assert!(
        failures.is_empty(),
        "{} of {runs} failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn check_prints_bodies_facets_and_mass_properties() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = workspace().join("scenes/mesh_foot.toml");
    let o = sandhopper(tmp.path(), &["check", &scene.display().to_string()], None);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    for w in [
        "mesh_foot.toml (mesh_foot): valid",
        "law rft",
        "wedge_foot.stl",
        "bodies 2",
        "stepper  304 facets, 154 vertices, mass 0.016 kg",
        "body     32 facets",
        "mass 0.074 kg",
        "inertia about the centre of mass (kg m^2)",
        "spring   ks 1025 N/m",
    ] {
        assert!(out.contains(w), "no `{w}` in:\n{out}");
    }
    // A lone plate: one body, its facet count from the subdivisions.
    let scene = workspace().join("scenes/resting_stepper.toml");
    let o = sandhopper(tmp.path(), &["check", &scene.display().to_string()], None);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("bodies 1"), "{out}");
    assert!(!out.contains("spring"), "{out}");
    // The import fixed a face: a note on stdout, exit 0.
    let o = sandhopper(
        tmp.path(),
        &[
            "check",
            &data("scenes/mesh_flipped_face.toml").display().to_string(),
        ],
        None,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("note: flipped"), "{out}");
    assert!(out.contains("stepper  12 facets, 8 vertices"), "{out}");
    // A warning goes to stderr and does not fail.
    let o = sandhopper(
        tmp.path(),
        &[
            "check",
            &data("scenes/mesh_cube_in_mm.toml").display().to_string(),
        ],
        None,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(out.contains("valid"), "{out}");
    assert!(err.starts_with("warning: "), "{err}");
    assert!(err.contains("20 x 20 x 20 m"), "{err}");
}

#[test]
fn blow_up_keeps_the_history_up_to_the_error() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let scene = workspace().join("scenes/paper_vertical.toml");
    let mut args = vec![
        "run".to_string(),
        scene.display().to_string(),
        "--out".into(),
        out.display().to_string(),
        "--json".into(),
    ];
    args.extend(BLOW_UP.iter().map(|s| s.to_string()));
    let argv: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = sandhopper(tmp.path(), &argv, None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap_or_default();
    // Time, body, quantity, hint, where the outputs are.
    for w in [
        "t = 0.001000 s",
        ": stepper: ",
        "speed",
        "Hint: reduce solver.dt_contact_s",
        "history.csv",
        "summary.json",
    ] {
        assert!(line.contains(w), "no `{w}` in `{line}`");
    }
    let s = summary(&out.join("summary.json"));
    assert_eq!(s["complete"], false);
    assert_eq!(s["stop_reason"], "numerical error");
    // The summary on stdout is the one in the file.
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(printed, s);
    let rows = assert_csv_well_formed(&out.join("history.csv"));
    assert!(rows >= 2, "{rows} rows: t = 0 and the step that went wrong");
    let text = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let last = text.lines().last().unwrap_or_default();
    assert!(last.starts_with("0.001,"), "last row: {last}");
    assert_eq!(s["end_time_s"], 0.001);
}

/// Files in `dir` apart from the temporary names `write_atomic` uses.
fn outputs_are_complete(dir: &Path) -> Vec<String> {
    let mut names = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return names;
    };
    for e in entries {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        match name.as_str() {
            "history.csv" => {
                assert_csv_well_formed(&dir.join(&name));
            }
            "summary.json" => {
                let s = summary(&dir.join(&name));
                assert!(s["complete"].is_boolean(), "{s}");
                // summary.json is written last: the history beside it is complete too.
                assert!(dir.join("history.csv").exists());
            }
            n if sandhopper_temp_name(n) => {}
            other => panic!("unexpected file `{other}` in {}", dir.display()),
        }
        names.push(name);
    }
    names.sort();
    names
}

/// `.NAME.tmp-PID-N`, the only thing a kill during a write can leave (hidden).
fn sandhopper_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

fn kill_after(args: &[&str], dir: &Path, after: Duration) -> bool {
    let mut child = Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while t0.elapsed() < after {
        if let Ok(Some(_)) = child.try_wait() {
            return false; // finished before the kill
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
    true
}

#[test]
fn killed_run_leaves_no_truncated_output() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = workspace().join("scenes/paper_vertical.toml");
    let scene = scene.display().to_string();
    let long = ["--set", "stop.at=time", "--set", "stop.t_max_s=5"];

    // Into an empty directory: nothing, or complete files.
    let out = tmp.path().join("fresh");
    let out_s = out.display().to_string();
    let mut args = vec!["run", scene.as_str(), "--out", out_s.as_str()];
    args.extend(long);
    for after_ms in [300, 150] {
        let killed = kill_after(&args, tmp.path(), Duration::from_millis(after_ms));
        assert!(
            killed,
            "the 5 s run finished within {after_ms} ms; make it longer"
        );
        let names = outputs_are_complete(&out);
        assert!(
            names.iter().all(|n| sandhopper_temp_name(n)),
            "a killed run wrote {names:?}"
        );
    }

    // Over the outputs of an earlier run (replaced only with --force): they stay whole.
    let out = tmp.path().join("earlier");
    let out_s = out.display().to_string();
    let o = sandhopper(
        tmp.path(),
        &["run", scene.as_str(), "--out", out_s.as_str()],
        None,
    );
    assert_eq!(o.status.code(), Some(0));
    let before = std::fs::read(out.join("history.csv")).unwrap();
    let mut args = vec!["run", scene.as_str(), "--out", out_s.as_str(), "--force"];
    args.extend(long);
    assert!(kill_after(&args, tmp.path(), Duration::from_millis(300)));
    let names = outputs_are_complete(&out);
    assert!(names.contains(&"history.csv".to_string()), "{names:?}");
    assert!(names.contains(&"summary.json".to_string()), "{names:?}");
    assert_eq!(std::fs::read(out.join("history.csv")).unwrap(), before);
}

#[cfg(feature = "rerun")]
#[test]
fn broken_scene_writes_no_recording() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sandhopper(
        tmp.path(),
        &[
            "run",
            &data("scenes/mesh_open_box.toml").display().to_string(),
            "--rrd",
            "run.rrd",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}
