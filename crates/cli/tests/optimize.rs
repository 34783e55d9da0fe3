//! `sandhopper optimize` through the binary: a constrained optimum with a closed form (the
//! lateral drag of a buried plate), the same bits on one and two threads, resume from the
//! journal (also after a killed run), the Pareto front of two objectives, and every kind of
//! bad input exiting with code 2 and a message naming the flag.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}"))
}

fn optimize(scene_name: &str, extra: &[&str]) -> Output {
    Command::new(BIN)
        .arg("optimize")
        .arg(scene(scene_name))
        .args(extra)
        .output()
        .expect("run sandhopper")
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The reduced model's hop at 45 deg over plate width and height: fast, smooth.
const REDUCED: &[&str] = &[
    "--engine",
    "reduced",
    "--set",
    "stepper.slope_deg=45",
    "--param",
    "stepper.width_m=0.04:0.12",
    "--param",
    "stepper.height_m=0.03:0.09",
    "--objective",
    "max_body_rise_m",
    "--json",
];

/// The mean drag of a thin buried plate dragged sideways is `0.185e6 zeta w d^2` on its
/// leading face (physics.md section 1; `lateral_drag.toml`: w = 0.08 m, d = 0.05 m) plus
/// `1e6 zeta b w d alpha_x(0, 0)` on its bottom edge (b = 0.001 m, edge-on and facing down,
/// `alpha_x(0, 0)` = 0.136: docs/physics/edge-on.md), linear in zeta. Minimising the drag
/// subject to `drag >= 50 N` over zeta puts the optimum on the constraint, at
/// `zeta = 50 / (0.185e6 w d^2 + 1e6 b w d 0.136)`.
#[test]
fn constrained_drag_optimum_is_the_closed_form() {
    let o = optimize(
        "lateral_drag.toml",
        &[
            "--param",
            "medium.zeta=0.5:5",
            "--objective",
            "mean_drag_force_n",
            "--minimize",
            "--constraint",
            "mean_drag_force_n>=50",
            "--budget",
            "60",
            "--json",
        ],
    );
    let r = json(&o);
    let zeta = r["best"]["medium.zeta"].as_f64().unwrap();
    let want = 50.0 / (0.185e6 * 0.08 * 0.05 * 0.05 + 1e6 * 0.001 * 0.08 * 0.05 * 0.136);
    assert!((zeta - want).abs() < 1e-3 * want, "zeta {zeta} vs {want}");
    let drag = r["objective"].as_f64().unwrap();
    assert!((50.0..50.1).contains(&drag), "drag {drag}");
    assert!(r["evaluations"].as_u64().unwrap() <= 60);
    assert!(r.get("front").is_none());
}

/// One thread or two: the same report, the same evaluations file, bit for bit.
#[test]
fn same_bits_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for j in ["1", "2"] {
        let d = dir.path().join(j);
        let mut a = REDUCED.to_vec();
        a.extend([
            "--budget",
            "60",
            "--seed",
            "3",
            "-j",
            j,
            "--out",
            d.to_str().unwrap(),
        ]);
        let r = json(&optimize("paper_vertical.toml", &a));
        outs.push((r, std::fs::read(d.join("evaluations.csv")).unwrap()));
        assert!(d.join("search.png").is_file());
    }
    assert_eq!(outs[0], outs[1]);
    let r = &outs[0].0;
    assert!(r["evaluations"].as_u64().unwrap() <= 60);
    // The widest plate hops highest in the reduced model at 45 deg (more area, less sinkage).
    assert_eq!(r["best"]["stepper.width_m"].as_f64().unwrap(), 0.12);
}

/// Rerunning the same command resumes: nothing is evaluated again, the result is the same;
/// after a killed run (journal cut mid-line), only the missing evaluations run.
#[test]
fn rerun_resumes_from_the_journal() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("o");
    let mut a = REDUCED.to_vec();
    a.extend(["--budget", "40", "--out", d.to_str().unwrap()]);
    let first = json(&optimize("paper_vertical.toml", &a));
    let n = first["evaluations"].as_u64().unwrap();
    assert_eq!(first["resumed"], 0);
    let csv = std::fs::read(d.join("evaluations.csv")).unwrap();
    let second = json(&optimize("paper_vertical.toml", &a));
    assert_eq!(second["resumed"].as_u64().unwrap(), n);
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("resumed");
        v
    };
    assert_eq!(strip(first.clone()), strip(second));
    // A killed run: keep 10 whole lines and half of the 11th.
    let journal = d.join("evaluations.jsonl");
    let text = std::fs::read_to_string(&journal).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cut: String = lines[..10].iter().map(|l| format!("{l}\n")).collect();
    cut.push_str(&lines[10][..lines[10].len() / 2]);
    std::fs::write(&journal, cut).unwrap();
    let third = json(&optimize("paper_vertical.toml", &a));
    assert_eq!(third["resumed"].as_u64().unwrap(), 10);
    assert_eq!(strip(first), strip(third));
    assert_eq!(std::fs::read(d.join("evaluations.csv")).unwrap(), csv);
    assert_eq!(
        std::fs::read_to_string(&journal).unwrap().lines().count() as u64,
        n
    );
    // Another command in the same directory is refused.
    let mut b = REDUCED.to_vec();
    b.extend([
        "--budget",
        "40",
        "--seed",
        "9",
        "--out",
        d.to_str().unwrap(),
    ]);
    let o = optimize("paper_vertical.toml", &b);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--out") && e.contains("seed"), "{e}");
}

/// Two objectives: the front is reported, non-dominated, sorted by the first objective.
#[test]
fn two_objectives_give_a_front() {
    let r = json(&optimize(
        "paper_vertical.toml",
        &[
            "--engine",
            "reduced",
            "--set",
            "stepper.slope_deg=45",
            "--param",
            "stepper.width_m=0.04:0.12",
            "--param",
            "hopper.precompression_m=0.02:0.037",
            "--objective",
            "max_body_rise_m",
            "--objective",
            "energy_spring_j:min",
            "--budget",
            "80",
            "--json",
        ],
    ));
    let front = r["front"].as_array().unwrap();
    assert!(front.len() >= 3, "{front:?}");
    let pts: Vec<(f64, f64)> = front
        .iter()
        .map(|f| {
            (
                f["objectives"]["max_body_rise_m"].as_f64().unwrap(),
                f["objectives"]["energy_spring_j"].as_f64().unwrap(),
            )
        })
        .collect();
    // Costs: -rise and spring energy; non-dominated pairs trade one for the other.
    for (i, a) in pts.iter().enumerate() {
        for b in &pts[i + 1..] {
            assert!(b.0 < a.0 && b.1 < a.1, "{a:?} {b:?}");
        }
    }
    assert!(r["objective"]["max_body_rise_m"].is_number());
}

#[test]
fn bad_input_exits_2_naming_the_flag() {
    let base = [
        "--engine",
        "reduced",
        "--set",
        "stepper.slope_deg=45",
        "--budget",
        "12",
    ];
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            vec![
                "--param",
                "stepper.width_m=0.12:0.04",
                "--objective",
                "max_body_rise_m",
            ],
            &["--param", "inverted"],
        ),
        (
            vec![
                "--param",
                "stepper.shape=0:1",
                "--objective",
                "max_body_rise_m",
            ],
            &["--param", "not a real number"],
        ),
        (
            vec![
                "--param",
                "stepper.nope=0:1",
                "--objective",
                "max_body_rise_m",
            ],
            &["--param", "unknown key", "allowed in [stepper]"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=a:1",
                "--objective",
                "max_body_rise_m",
            ],
            &["--param", "LO `a`"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "rise",
            ],
            &["--objective", "allowed: max_body_rise_m"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "max_body_rise_m",
                "--constraint",
                "sinkage<=0.1",
            ],
            &["--constraint", "not a numeric metric"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "max_body_rise_m",
                "--constraint",
                "apex_time_s<=-0.1",
            ],
            &["--constraint", "impossible", "by its definition"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "max_body_rise_m",
                "--constraint",
                "max_sinkage_m<=0.01",
                "--constraint",
                "max_sinkage_m>=0.02",
            ],
            &["--constraint", "impossible together"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "max_body_rise_m",
                "--constraint",
                "max_body_rise_m>=10",
            ],
            &["--constraint", "impossible within the budget", "none of 12"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "horizontal_displacement_m",
            ],
            &[
                "--objective",
                "no evaluation of",
                "horizontal_displacement_m",
            ],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=-1:0.12",
                "--objective",
                "max_body_rise_m",
            ],
            &["--param", "at LO = -1"],
        ),
        (
            vec![
                "--param",
                "stepper.width_m=0.04:0.12",
                "--objective",
                "max_body_rise_m",
                "--budget",
                "0",
            ],
            &["--budget"],
        ),
    ];
    for (args, want) in cases {
        let mut a = base.to_vec();
        a.extend(args.iter());
        let o = optimize("paper_vertical.toml", &a);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        for w in want {
            assert!(e.contains(w), "{args:?}: want `{w}` in: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
    }
}

/// The journal is keyed on the scene's content, not its path: the same scene reached as
/// `./s.toml` resumes every evaluation, an edited zeta (the file changed under the same name)
/// is refused as another optimisation, naming the scene's content.
#[test]
fn journal_is_keyed_on_the_scene_content() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scene("paper_vertical.toml")).unwrap();
    std::fs::write(dir.path().join("s.toml"), &text).unwrap();
    let run = |scene: &str| {
        let mut a = REDUCED.to_vec();
        a.extend(["--budget", "12", "--out", "o"]);
        Command::new(BIN)
            .current_dir(dir.path())
            .args(["optimize", scene])
            .args(&a)
            .output()
            .unwrap()
    };
    let first = json(&run("s.toml"));
    let n = first["evaluations"].as_u64().unwrap();
    let again = json(&run("./s.toml"));
    assert_eq!(again["resumed"].as_u64().unwrap(), n, "another spelling");
    let edited = text.replace("zeta = 2.0", "zeta = 4.0");
    assert_ne!(edited, text);
    std::fs::write(dir.path().join("s.toml"), &edited).unwrap();
    let o = run("s.toml");
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("scene's content"), "{e}");
}
