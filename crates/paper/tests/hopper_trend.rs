//! The hop height against the stepper's slope angle, compared with the paper's experiment
//! (Table 2) and its simulated trend (Fig. 11).
//!
//! A smaller slope `phi` tilts the stepper towards vertical: the sand stiffness per depth
//! `K alpha_z = zeta 1e6 sin(phi) h0 w alpha_z(90 deg - phi, +-90 deg)` falls (by 8x from 90 to
//! 25 deg), the stepper sinks deeper before the spring has pushed the body off, and more of the
//! spring's energy is lost in the damper and the lock (and, for the resistive law, in the sand).
//!
//! The paper law is elastic, so what is lost at the lock depends on the stepper's rebound
//! velocity at that instant: between 75 and 90 deg the rise is flat (75 deg is higher by
//! 0.3 %, because the stepper rebounds faster at the lock there), below 75 deg it falls
//! steadily, as in the paper's Fig. 11. Measured heights (Table 2) fall from 90 to 25 deg; the
//! 20 deg outlier is, per the authors, sand on the stepper and partial burial, which the lumped
//! model cannot represent.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_paper::{HopperParams, SandLaw, SolverOptions, experiment_table2, simulate};

fn rise(law: SandLaw, phi: f64) -> f64 {
    let p = HopperParams::table1().with_slope_deg(phi).unwrap();
    simulate(&p, law, &SolverOptions::default())
        .unwrap()
        .max_body_rise_m
}

#[test]
fn paper_law_rise_falls_with_slope() {
    let slopes = [25.0, 30.0, 45.0, 60.0, 75.0, 90.0];
    let r: Vec<f64> = slopes
        .iter()
        .map(|&phi| rise(SandLaw::Paper, phi))
        .collect();
    // Strictly increasing from 25 to 75 deg.
    for i in 0..4 {
        assert!(
            r[i] < r[i + 1],
            "phi {} -> {}: {r:?}",
            slopes[i],
            slopes[i + 1]
        );
    }
    // Flat at the top: 75 and 90 deg agree to 0.5 %, both above 60 deg.
    assert!((r[4] - r[5]).abs() < 5e-3 * r[5], "{r:?}");
    assert!(r[3] < r[5]);
    // And the overall drop is large.
    assert!(r[0] < 0.7 * r[5]);
}

#[test]
fn resistive_law_rise_falls_with_slope() {
    let slopes = [20.0, 25.0, 30.0, 45.0, 60.0, 75.0, 90.0];
    let r: Vec<f64> = slopes
        .iter()
        .map(|&phi| rise(SandLaw::Resistive, phi))
        .collect();
    for i in 0..slopes.len() - 1 {
        assert!(
            r[i] < r[i + 1],
            "phi {} -> {}: {r:?}",
            slopes[i],
            slopes[i + 1]
        );
    }
}

/// Prints the comparison with Table 2 (`cargo test -p sandhopper-paper --release --test
/// hopper_trend -- --nocapture`) and checks the broad agreement: the paper law within 10 % of
/// the measured mean from 45 to 90 deg, the resistive law below every measured mean (it takes
/// energy out through the sand that the elastic reading gives back).
#[test]
fn table2_comparison() {
    println!("phi_deg  measured_m (sd)    paper_law_m  resistive_m");
    for m in experiment_table2() {
        let paper = rise(SandLaw::Paper, m.slope_deg);
        let resistive = rise(SandLaw::Resistive, m.slope_deg);
        println!(
            "{:>5.0}    {:.3} ({:.4})    {paper:.4}       {resistive:.4}",
            m.slope_deg, m.mean_m, m.sd_m
        );
        if m.slope_deg >= 45.0 {
            assert!(
                ((paper - m.mean_m) / m.mean_m).abs() < 0.10,
                "phi={}",
                m.slope_deg
            );
        }
        assert!(resistive < m.mean_m - m.sd_m, "phi={}", m.slope_deg);
    }
}
