//! The lock as a momentum-conserving impulse, and energy books that close.
//!
//! When the spring reaches natural length the body and the stepper lock into one rigid hopper:
//! a perfectly inelastic collision along the spring axis. Realised at once as an impulse
//! `P = mu v_rel` (`mu` the pair's effective mass along the axis), it conserves momentum, removes
//! the relative velocity and loses exactly `mu v_rel^2 / 2`, whatever the sand is doing to the
//! stepper at that instant. Two consequences are checked here:
//!
//! * **Continuity.** The outcome of a hop is a continuous function of the medium: for the tilted
//!   free hop (`oblique_hop`) nine values of `medium.zeta` within 1e-14 of 2.0 (a relative
//!   change of 5e-15, so the rise may change by about that much times its sensitivity, far
//!   below 0.05 %) give the same rise within 0.05 %. (When the lock was left to the joint limit
//!   one or two steps later, a stepper at rest inside the law's regularisation ramp made the
//!   rise jump by 0.75 % between neighbouring floating-point values of `zeta`.)
//! * **Energy conservation.** Every joule of the spring's `ks d^2 / 2` ends up as kinetic or
//!   potential energy, in the damper (with the implicit integrator's own loss), in the lock
//!   (`mu v_rel^2 / 2` plus what the spring held past natural length) or as work of the sand, so
//!   the books' residual is zero up to the time discretisation of gravity and rotation. It must
//!   be within 0.5 % of the spring energy at every Table 2 angle (Sakamoto et al., Table 2: 20,
//!   25, 30, 45, 60, 75 and 90 deg) for both the per-facet `rft` law and the paper's lumped
//!   elastic law (its Eq. 5).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::shipped_summary;
use sandhopper_sim::run::Summary;

fn run_scene(name: &str, sets: &[String]) -> Summary {
    shipped_summary(name, sets)
}

#[test]
fn oblique_hop_is_continuous_in_zeta() {
    let rises: Vec<(f64, f64)> = (-4..=4)
        .map(|k| {
            let zeta = 2.0 + f64::from(k) * 2.5e-15;
            let s = run_scene("oblique_hop.toml", &[format!("medium.zeta={zeta:?}")]);
            (zeta, s.max_body_rise_m)
        })
        .collect();
    let lo = rises.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let hi = rises.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
    eprintln!("zeta, rise: {rises:?}");
    assert!(lo > 0.1, "{rises:?}");
    assert!(
        (hi - lo) / lo < 5e-4,
        "spread {} of {lo}: {rises:?}",
        (hi - lo) / lo
    );
    // The nine values are distinct numbers.
    assert!(rises.windows(2).all(|w| w[0].0 < w[1].0));
}

#[test]
fn energy_books_close_at_every_table2_angle_for_both_laws() {
    let mut worst: f64 = 0.0;
    for law in ["rft", "paper"] {
        for slope in [20.0, 25.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
            let s = run_scene(
                "paper_vertical.toml",
                &[
                    format!("medium.law={law}"),
                    format!("stepper.slope_deg={slope}"),
                ],
            );
            let e = s.energy;
            let spring = 0.5 * 1025.0 * 0.037f64.powi(2);
            assert!((e.spring_j - spring).abs() < 1e-9 * spring, "{e:?}");
            let rel = e.residual_j / e.spring_j;
            eprintln!(
                "{law} {slope} deg: residual {:+.4} % of the spring energy",
                100.0 * rel
            );
            assert!(s.release_time_s.is_some(), "{law} {slope}: no lock");
            assert!(e.lock_loss_j > 0.0, "{law} {slope}: {e:?}");
            assert!(
                rel.abs() < 5e-3,
                "{law} {slope} deg: residual {rel} of {e:?}"
            );
            worst = worst.max(rel.abs());
        }
    }
    eprintln!("worst residual {:.4} %", 100.0 * worst);
}
