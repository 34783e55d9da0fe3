//! `sandhopper fit` through the binary: every kind of bad input exits with code 2 and a
//! message naming the flag, key or column; a reduced-model fit of Table 2 prints a JSON
//! report with every field, and `--out` writes `fit.json` and the figure.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml")
}

fn fit(extra: &[&str]) -> Output {
    Command::new(BIN)
        .arg("fit")
        .arg(scene())
        .args(extra)
        .output()
        .expect("run sandhopper")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bad_input_exits_2_naming_the_thing() {
    let dir = tempfile::tempdir().unwrap();
    let no_sd = dir.path().join("no_sd.csv");
    std::fs::write(
        &no_sd,
        "stepper_angle_deg,hop_height_mean_m\n90,0.6\n45,0.5\n",
    )
    .unwrap();
    let no_sd = no_sd.to_str().unwrap();
    let twice = dir.path().join("twice.csv");
    std::fs::write(
        &twice,
        "stepper_angle_deg,hop_height_mean_m,hop_height_sd_m,hop_height_mean_m\n90,0.6,0.01,0.7\n45,0.5,0.01,0.4\n",
    )
    .unwrap();
    let twice = twice.to_str().unwrap();
    let twice_want = ["--data", twice, "`hop_height_mean_m` is named twice"];
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (vec!["--fit", "medium.nope=1:2"], &["--fit", "medium.nope"]),
        (vec!["--fit", "nosection.zeta=1:2"], &["--fit", "nosection"]),
        (vec!["--fit", "medium.zeta=5:1"], &["--fit", "inverted"]),
        (vec!["--fit", "medium.zeta=2:2"], &["--fit", "inverted"]),
        (
            vec!["--fit", "medium.law=0:1"],
            &["--fit", "medium.law", "not a real number"],
        ),
        (
            vec!["--fit", "solver.iterations=1:4"],
            &["--fit", "solver.iterations", "whole number"],
        ),
        (
            vec!["--fit", "stepper.slope_deg=0:90"],
            &["--fit", "matched key"],
        ),
        (
            vec!["--fit", "stepper.mass_kg=-1:1"],
            &["--fit", "stepper.mass_kg", "LO"],
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--data", "/nonexistent/x.csv"],
            &["--data", "/nonexistent/x.csv"],
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--data", twice],
            &twice_want,
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--jobs", "0"],
            &["--jobs", "at least 1"],
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--data", no_sd],
            &["--sd", "hop_height_sd_m"],
        ),
        (
            vec![
                "--fit",
                "medium.zeta=1:3",
                "--measure",
                "height=max_body_rise_m",
            ],
            &["--measure", "`height`"],
        ),
        (
            vec![
                "--fit",
                "medium.zeta=1:3",
                "--measure",
                "hop_height_mean_m=stop_reason",
            ],
            &["--measure", "stop_reason"],
        ),
        (
            vec![
                "--fit",
                "medium.zeta=1:3",
                "--match",
                "angle=stepper.slope_deg",
            ],
            &["--match", "`angle`"],
        ),
        (
            vec![
                "--fit",
                "medium.zeta=1:3",
                "--match",
                "stepper_angle_deg=stepper.nope",
            ],
            &["--match", "stepper.nope"],
        ),
        (
            vec![
                "--fit",
                "medium.zeta=1:3",
                "--exclude",
                "90,75,60,45,30,25,20",
            ],
            &["--exclude", "no rows"],
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--exclude", "33"],
            &["--exclude", "33"],
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--set", "medium.law=granite"],
            &["--set", "medium.law"],
        ),
        (
            vec!["--fit", "medium.zeta=1:3", "--plot", "fig.jpg"],
            &["--plot", "fig.jpg"],
        ),
    ];
    for (args, want) in &cases {
        let mut a = args.clone();
        a.extend(["--engine", "reduced"]);
        let o = fit(&a);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        for w in *want {
            assert!(e.contains(w), "{args:?}: `{w}` not in: {e}");
        }
    }
    // The data file itself may be fine with --unweighted.
    let o = fit(&[
        "--fit",
        "medium.zeta=1:3",
        "--data",
        no_sd,
        "--unweighted",
        "--engine",
        "reduced",
        "--no-loo",
        "--max-evals",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn json_report_has_every_field_and_out_writes_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit");
    let plot = dir.path().join("fig.png");
    let o = fit(&[
        "--fit",
        "medium.zeta=0.5:600",
        "--exclude",
        "20",
        "--engine",
        "reduced",
        "--json",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--max-evals",
        "40",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("best weighted rms"),
        "progress on stderr"
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for f in [
        "parameters",
        "uncertainty",
        "rms_m",
        "rms_all_m",
        "loo_rms_m",
        "rows",
        "set",
        "evaluations",
        "max_abs_difference_m",
        "max_abs_difference_all_m",
        "loo_max_abs_difference_m",
        "weighted_rms_m",
        "cases_run",
        "converged",
        "termination",
        "loo",
        "infeasible",
        "bounds",
        "start",
    ] {
        assert!(v.get(f).is_some(), "no `{f}` in {v}");
    }
    let zeta = v["parameters"]["medium.zeta"].as_f64().unwrap();
    assert!((0.5..=600.0).contains(&zeta));
    assert!(v["uncertainty"]["medium.zeta"].as_f64().unwrap() >= 0.0);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 7);
    for r in rows {
        for f in ["match", "measured", "predicted", "used"] {
            assert!(r.get(f).is_some(), "row without `{f}`: {r}");
        }
    }
    let unused: Vec<&serde_json::Value> = rows.iter().filter(|r| r["used"] == false).collect();
    assert_eq!(unused.len(), 1);
    assert_eq!(unused[0]["match"], 20.0);
    // rms_m is over the six rows used, rms_all_m over all seven.
    let d =
        |r: &serde_json::Value| r["predicted"].as_f64().unwrap() - r["measured"].as_f64().unwrap();
    let rms = |rs: &[&serde_json::Value]| {
        (rs.iter().map(|r| d(r).powi(2)).sum::<f64>() / rs.len() as f64).sqrt()
    };
    let used: Vec<&serde_json::Value> = rows.iter().filter(|r| r["used"] == true).collect();
    let all: Vec<&serde_json::Value> = rows.iter().collect();
    assert!((v["rms_m"].as_f64().unwrap() - rms(&used)).abs() < 1e-12);
    assert!((v["rms_all_m"].as_f64().unwrap() - rms(&all)).abs() < 1e-12);
    // (serde_json parses floats to within an ulp; the `set` text is the exact value.)
    let set = v["set"][0].as_str().unwrap();
    let set_zeta: f64 = set.strip_prefix("medium.zeta=").unwrap().parse().unwrap();
    assert!(
        (set_zeta - zeta).abs() <= 4.0 * f64::EPSILON * zeta,
        "{set}"
    );
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    assert_eq!(file, v);
    assert!(std::fs::metadata(out.join("fit.png")).unwrap().len() > 1000);
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    // The printed `set` reproduces the fitted model: the 90-degree row through a one-case
    // sweep of the reduced engine with those `--set` strings.
    let o = Command::new(BIN)
        .args([
            "sweep",
            scene().to_str().unwrap(),
            "--engine",
            "reduced",
            "--vary",
            "stepper.slope_deg=90",
            "--json",
            "--out",
        ])
        .arg(dir.path().join("sw"))
        .args(["--set", v["set"][0].as_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let sw: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let case = &sw["cases"][0];
    let rise = case
        .get("max_body_rise_m")
        .or_else(|| case["metrics"].get("max_body_rise_m"))
        .and_then(|x| x.as_f64())
        .unwrap();
    assert_eq!(rise, rows[0]["predicted"].as_f64().unwrap());
}

/// The console report speaks plain text: the progress says which RMS it is (the fit's
/// objective, weighted by 1/sd^2) and the report gives both, each named; the match column's
/// header is whole; the optimiser's termination is a sentence, not Rust debug text.
#[test]
fn console_report_names_each_rms_in_plain_text() {
    let o = fit(&[
        "--fit",
        "medium.zeta=0.5:600",
        "--exclude",
        "20",
        "--engine",
        "reduced",
        "--set",
        "medium.law=paper",
        "--no-loo",
        "--max-evals",
        "40",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (out, err) = (String::from_utf8_lossy(&o.stdout), stderr(&o));
    assert!(err.contains("best weighted rms"), "{err}");
    for text in [&out as &str, &err] {
        assert!(!text.contains('{') && !text.contains("Converged"), "{text}");
        assert!(!text.contains("ftol") && !text.contains("xtol:"), "{text}");
    }
    assert!(
        out.lines()
            .any(|l| l.trim_start().starts_with("stepper_angle_deg ")),
        "the match column's whole name heads the rows: {out}"
    );
    assert!(out.contains("weighted rms"), "{out}");
    assert!(out.contains("unweighted"), "{out}");
}
