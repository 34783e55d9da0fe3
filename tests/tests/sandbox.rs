//! The 3-D sandbox against independent solutions and physical limits.
//!
//! * With the paper's lumped law the 3-D run (rapier bodies, prismatic spring joint, lock,
//!   force hook) must reproduce the reduced two-mass model integrated by an adaptive
//!   Dormand-Prince solver with exact event location, within 1 % in maximum body rise.
//! * With per-facet RFT and a thin horizontal plate, the facets see the same stress as the
//!   lumped resistive law (alpha_z(0, +-pi/2) times depth), so the rises agree within 3 %.
//! * Halving the step changes the rise by less than 0.5 % (first-order convergence).
//! * The energy books close to 0.5 % of the spring's energy.
//! * A hop tilted by +t mirrors one tilted by -t.
//! * A buried vertical plate dragged sideways feels `0.185e6 zeta w d^2`.
//! * A stepper resting under its own weight does not move.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::shipped_summary;
use sandhopper_paper::{HopperParams, SandLaw, SolverOptions, simulate};
use sandhopper_sim::run::Summary;

fn run_scene(name: &str, sets: &[&str]) -> Summary {
    shipped_summary(name, sets)
}

fn reduced(slope_deg: f64, law: SandLaw, thickness: Option<f64>) -> f64 {
    let mut p = HopperParams::table1().with_slope_deg(slope_deg).unwrap();
    if let Some(b) = thickness {
        p.set("b", b).unwrap();
    }
    simulate(&p, law, &SolverOptions::default())
        .unwrap()
        .max_body_rise_m
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn paper_law_matches_reduced_model() {
    for slope in [90.0, 45.0, 25.0] {
        let s = run_scene(
            "paper_vertical.toml",
            &["medium.law=paper", &format!("stepper.slope_deg={slope}")],
        );
        let r = reduced(slope, SandLaw::Paper, None);
        eprintln!("slope {slope}: 3-D {} reduced {r}", s.max_body_rise_m);
        assert!(
            rel(s.max_body_rise_m, r) < 0.01,
            "slope {slope}: {} vs {r}",
            s.max_body_rise_m
        );
    }
}

#[test]
fn thin_horizontal_plate_matches_resistive_model() {
    let s = run_scene(
        "paper_vertical.toml",
        &["medium.law=rft", "stepper.thickness_m=0.0005"],
    );
    let r = reduced(90.0, SandLaw::Resistive, Some(0.0005));
    eprintln!("3-D rft {} reduced resistive {r}", s.max_body_rise_m);
    assert!(
        rel(s.max_body_rise_m, r) < 0.03,
        "{} vs {r}",
        s.max_body_rise_m
    );
}

#[test]
fn halving_the_step_changes_little() {
    for law in ["paper", "rft"] {
        let a = run_scene("paper_vertical.toml", &[&format!("medium.law={law}")]);
        let b = run_scene(
            "paper_vertical.toml",
            &[
                &format!("medium.law={law}"),
                "solver.dt_contact_s=5e-6",
                "solver.dt_flight_s=1e-4",
            ],
        );
        eprintln!("{law}: {} vs {}", a.max_body_rise_m, b.max_body_rise_m);
        assert!(rel(a.max_body_rise_m, b.max_body_rise_m) < 0.005);
    }
}

#[test]
fn energy_books_close() {
    for law in ["paper", "rft"] {
        let s = run_scene("paper_vertical.toml", &[&format!("medium.law={law}")]);
        let e = s.energy;
        eprintln!("{law}: {e:?}");
        assert!(e.residual_j.abs() < 0.005 * e.spring_j, "{law}: {e:?}");
        if law == "rft" {
            assert!(e.sand_work_j < 0.0);
        }
        assert!(e.damper_j > 0.0 && e.lock_loss_j > 0.0);
    }
}

#[test]
fn tilted_hops_mirror() {
    let a = run_scene("oblique_hop.toml", &["hopper.launch_tilt_deg=15"]);
    let b = run_scene("oblique_hop.toml", &["hopper.launch_tilt_deg=-15"]);
    eprintln!(
        "{:?} {:?}",
        a.horizontal_displacement_xy_m, b.horizontal_displacement_xy_m
    );
    assert!(a.horizontal_displacement_m > 0.05, "{a:?}");
    eprintln!(
        "tilt {} {}, rise {} {}",
        a.body_tilt_at_apex_deg, b.body_tilt_at_apex_deg, a.max_body_rise_m, b.max_body_rise_m
    );
    // The mirror image is exact in the equations; the stick/slip decisions of the implicit
    // sand resistance amplify round-off (rapier does not compute the two worlds in mirrored
    // order), which leaves a few tenths of a percent.
    let scale = a.horizontal_displacement_m;
    assert!(
        (a.horizontal_displacement_xy_m[0] + b.horizontal_displacement_xy_m[0]).abs()
            < 1e-2 * scale
    );
    assert!(a.horizontal_displacement_xy_m[1].abs() < 5e-3 * scale);
    assert!(b.horizontal_displacement_xy_m[1].abs() < 5e-3 * scale);
    assert!(rel(a.body_tilt_at_apex_deg, b.body_tilt_at_apex_deg) < 1e-2);
    assert!(
        a.body_axis_at_apex[0] * b.body_axis_at_apex[0] < 0.0,
        "tilts lean the same way"
    );
    assert!(rel(a.max_body_rise_m, b.max_body_rise_m) < 1e-2);
}

#[test]
fn lateral_drag_closed_form() {
    let s = run_scene("lateral_drag.toml", &[]);
    let (zeta, w, d) = (2.0, 0.08, 0.05);
    // The leading face, plus the bottom edge (b = 0.001 m, edge-on and facing down, loaded at
    // alpha_x(0, 0) = 0.136: docs/physics/edge-on.md).
    let expected = 0.185e6 * zeta * w * d * d + 1e6 * zeta * 0.001 * w * d * 0.136;
    let got = s.mean_drag_force_n.unwrap();
    eprintln!("drag {got} vs {expected}");
    assert!(rel(got, expected) < 0.02, "{got} vs {expected}");
}

#[test]
fn resting_stepper_stays_put() {
    let s = run_scene("resting_stepper.toml", &[]);
    // It may settle by the first step's free fall (g dt^2 ~ 1e-9 m) and no more.
    assert!(
        s.max_sinkage_m - 0.005 < 1e-8,
        "sank to {}",
        s.max_sinkage_m
    );
    assert!(s.horizontal_displacement_m < 1e-9);
    assert!(s.body_tilt_at_apex_deg < 1e-6);
    assert!(s.energy.kinetic_j < 1e-15);
}
