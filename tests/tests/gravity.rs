//! Gravity scales the medium (docs/physics/gravity-scaling.md).
//!
//! * RFT's stress is proportional to `rho g` (3D-RFT's `xi_n = rho_c g f(mu)`, Agarwal et al.
//!   2023; Slonaker et al. 2017): the drag on the shipped `lateral_drag` plate at `g'` is its
//!   Earth value, `0.185e6 zeta w d^2` plus the bottom edge's share = 75.088 N, times `g' / 9.81`. Switched off
//!   (`medium.scale_with_gravity = false`) it is 75.088 N at any gravity, and at 9.81 the switch
//!   changes nothing.
//! * The scaling law: with the geometry and the masses kept, the spring stiffness scaled as
//!   `g` (`k L / (M g)` fixed), the damping as `sqrt(g)` (`c / (M sqrt(g / L))` fixed), the
//!   medium as `g` (automatic) and the steps and times as `sqrt(1 / g)`, the hop at `g'` is the
//!   hop at `g` slowed by `sqrt(g / g')`: the same rise, the apex time times `sqrt(g / g')`.
//!   The discrete model is similar step by step (rapier's symplectic Euler, the implicit
//!   spring-damper and sand motors, the step choice and the lock all keep their dimensionless
//!   numbers), so the match is to round-off and to the coupling's fixed rest speed (1e-5 m/s),
//!   far inside the 1 % asked of a gravity scaling: checked to 1e-5 in the rise and 1e-6 in the time.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::shipped_summary;
use sandhopper_sim::run::Summary;

const EARTH: f64 = 9.81;

fn run_scene(name: &str, sets: &[String]) -> Summary {
    let s = shipped_summary(name, sets);
    assert!(s.complete);
    s
}

fn sets(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// `0.185e6 zeta w d^2` for the shipped plate's leading face (w 0.08 m, d 0.05 m, zeta 2),
/// plus its bottom edge (b 0.001 m x w at depth d, edge-on and facing down, loaded at
/// `alpha_x(0, 0)` = 0.136 of the generic set: `1e6 zeta b w d * 0.136`,
/// docs/physics/edge-on.md), N.
fn earth_drag_n() -> f64 {
    0.185e6 * 2.0 * 0.08 * 0.05 * 0.05 + 1e6 * 2.0 * 0.001 * 0.08 * 0.05 * 0.136
}

fn drag_at(g: f64, extra: &[&str]) -> f64 {
    let mut s = sets(extra);
    s.push(format!("world.gravity_m_per_s2={g}"));
    run_scene("lateral_drag.toml", &s)
        .mean_drag_force_n
        .expect("a drag run")
}

/// On the Moon the drag is 75.088 * 1.62 / 9.81 = 12.40 N (within 1 %).
#[test]
fn lunar_drag_scales_with_gravity() {
    let moon = drag_at(1.62, &[]);
    let want = earth_drag_n() * 1.62 / EARTH;
    assert!((want - 12.40).abs() < 0.01, "{want}");
    assert!((moon - want).abs() < 0.01 * want, "{moon} vs {want}");
    // Twice the reference gravity of the medium halves the factor.
    let moon_ref = drag_at(1.62, &["medium.reference_gravity_m_per_s2=19.62"]);
    assert!((moon_ref - want / 2.0).abs() < 0.01 * want, "{moon_ref}");
}

/// Off, the drag is the unscaled 75.088 N at the Moon's gravity; at 9.81 the switch changes no bit.
#[test]
fn switching_the_scaling_off() {
    let off = drag_at(1.62, &["medium.scale_with_gravity=false"]);
    assert!(
        (off - earth_drag_n()).abs() < 0.01 * earth_drag_n(),
        "{off}"
    );
    for law in ["rft", "rft3d", "dynamic-rft", "paper"] {
        let law = format!("medium.law=\"{law}\"");
        let on = run_scene("paper_vertical.toml", &sets(&[&law]));
        let off = run_scene(
            "paper_vertical.toml",
            &sets(&[&law, "medium.scale_with_gravity=false"]),
        );
        assert_eq!(
            serde_json::to_string(&on).unwrap(),
            serde_json::to_string(&off).unwrap(),
            "{law}"
        );
    }
}

/// The paper's hopper at `g` with everything that carries gravity scaled to it.
fn scaled_hop(g: f64, law: &[&str]) -> Summary {
    let s = g / EARTH;
    let mut v = sets(law);
    v.extend([
        format!("world.gravity_m_per_s2={g}"),
        format!("hopper.spring_stiffness_n_per_m={:?}", 1025.0 * s),
        format!("hopper.damping_n_s_per_m={:?}", 0.87 * s.sqrt()),
        // dt_flight_s scales by itself (the flight step is dt_flight_s sqrt(9.81 / g)).
        format!("solver.dt_contact_s={:?}", 1e-5 / s.sqrt()),
        format!("stop.t_max_s={:?}", 3.0 / s.sqrt()),
    ]);
    run_scene("paper_vertical.toml", &v)
}

fn check_scaling_law(law: &[&str]) {
    let earth = scaled_hop(EARTH, law);
    assert!(
        earth.max_body_rise_m > 0.1,
        "{law:?}: {}",
        earth.max_body_rise_m
    );
    let t0 = earth.apex_time_s.expect("apex");
    for g in [3.71, 1.62, 0.0057] {
        let h = scaled_hop(g, law);
        let rise = h.max_body_rise_m / earth.max_body_rise_m - 1.0;
        let slow = h.apex_time_s.expect("apex") / (t0 * (EARTH / g).sqrt()) - 1.0;
        assert!(rise.abs() < 1e-5, "{law:?} at {g}: rise off by {rise:e}");
        // The apex time is refined ballistically inside its step (`t + v_z / g`), so it carries
        // the trajectory's own differences (the coupling's rest speed, 1e-5 m/s, is not scaled
        // with `g`: dynamic-rft differs by 7e-8), not only the scaled steps' sum.
        assert!(
            slow.abs() < 1e-6,
            "{law:?} at {g}: apex time off by {slow:e}"
        );
        let sink = h.max_sinkage_m / earth.max_sinkage_m - 1.0;
        assert!(sink.abs() < 1e-5, "{law:?} at {g}: sinkage off by {sink:e}");
        assert_eq!(h.steps, earth.steps, "{law:?} at {g}: the same steps");
    }
}

#[test]
fn scaling_law_rft() {
    check_scaling_law(&["medium.law=\"rft\""]);
}

#[test]
fn scaling_law_rft3d() {
    check_scaling_law(&["medium.law=\"rft3d\""]);
    // From the medium's properties, `xi_n = rho_c g f(mu)` takes the world's gravity.
    check_scaling_law(&["medium.law=\"rft3d\"", "medium.internal_friction=0.4"]);
}

/// The inertial term `lambda rho (v.n)^2` is not scaled: speeds go as `sqrt(g)`, so it scales
/// as `g` by itself.
#[test]
fn scaling_law_dynamic_rft() {
    check_scaling_law(&["medium.law=\"dynamic-rft\""]);
}

/// The same hopper unchanged: on the Moon the sand gives a fifth of Earth's push, and with the
/// scaling off it hops as on Earth up to the lower gravity: a ballistic flight from almost the
/// same launch speed rises about `9.81 / 1.62` times higher.
#[test]
fn unchanged_hopper_on_the_moon() {
    let earth = run_scene("paper_vertical.toml", &[]);
    let moon = run_scene("moon_hop.toml", &[]);
    // Weaker sand: the stepper sinks deeper.
    assert!(moon.max_sinkage_m > 2.0 * earth.max_sinkage_m);
    let strong = run_scene("moon_hop.toml", &sets(&["medium.scale_with_gravity=false"]));
    let ratio = strong.max_body_rise_m / earth.max_body_rise_m;
    assert!((ratio / (EARTH / 1.62) - 1.0).abs() < 0.05, "{ratio}");
}
