//! `scenes/paper_calibrated.toml` keeps what its header says: run at the Table 2 angles, it is
//! as close to the measured rises (the paper's Table 2, read from `scenes/data/`) as the fit
//! reported, and far closer than the uncalibrated per-facet law.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::{repo_root, scene_path};
use sandhopper_scene::scene;
use sandhopper_sim::run::{RunOptions, run};

/// (slope deg, measured mean rise m) from the shipped Table 2.
fn table2() -> Vec<(f64, f64)> {
    let text =
        std::fs::read_to_string(repo_root().join("scenes/data/sakamoto_table2_hop_height.csv"))
            .unwrap();
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| c.trim() == name).unwrap();
    let (a, h) = (col("stepper_angle_deg"), col("hop_height_mean_m"));
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[a].trim().parse().unwrap(), v[h].trim().parse().unwrap())
        })
        .collect()
}

fn rms_over(name: &str, rows: &[(f64, f64)]) -> f64 {
    let sq: f64 = rows
        .iter()
        .map(|&(phi, measured)| {
            let ls = scene::load(&scene_path(name), &[format!("stepper.slope_deg={phi}")]).unwrap();
            let r = run(&ls, RunOptions::default()).unwrap();
            assert!(r.error.is_none(), "{name} at {phi} deg: {:?}", r.error);
            (r.summary.max_body_rise_m - measured).powi(2)
        })
        .sum();
    (sq / rows.len() as f64).sqrt()
}

#[test]
fn calibrated_scene_is_as_close_to_table2_as_its_fit_said() {
    let rows = table2();
    assert_eq!(rows.len(), 7, "Table 2 has seven angles");
    let fitted: Vec<(f64, f64)> = rows.iter().copied().filter(|r| r.0 >= 25.0).collect();
    let calibrated = rms_over("paper_calibrated.toml", &fitted);
    let plain = rms_over("paper_vertical.toml", &fitted);
    // The header's claim: RMS 0.074 m over 25-90 deg (values rounded to 4 digits in the scene).
    assert!(
        (calibrated - 0.074).abs() < 0.002,
        "RMS over 25-90 deg {calibrated} m"
    );
    // The uncalibrated per-facet law misses by 0.40 m (physics.md section 5).
    assert!(plain > 0.3, "uncalibrated RMS {plain} m");
    // Still short of the calibration target (RMS <= 0.030 m): the scene says so, and so does
    // this test.
    assert!(calibrated > 0.030);
}
