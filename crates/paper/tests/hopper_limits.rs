//! The hopper model in limits where its outcome has a closed form.
//!
//! * **Rigid ground**: with the paper law, `z0 = 0`, no damping and `zeta -> infinity` the
//!   stepper cannot move, so the body is launched by the spring alone:
//!   `Mb vb^2 / 2 = ks d^2 / 2 - Mb g d`; the lock merges body and stepper with
//!   `v = Mb vb / (Mb + mj)` (loss `Mb mj vb^2 / (2 (Mb + mj))`) and the body then rises
//!   `d + v^2 / (2 g)` above its start (0.6654 m for Table 1).
//! * **Stuck stepper**: with the resistive law and a stepper buried deep enough that the spring
//!   force `ks d + mj g` stays below the sand's holding force `K alpha_down z0`, the stepper
//!   does not move during the spring phase (exactly the rigid-ground launch, at any `zeta`), and
//!   after the lock the rising branch pulls with `K |alpha_up| s`, which costs
//!   `K |alpha_up| z0^2 / 2` of work on the way out: rise `d + v^2 / (2 g) - K |alpha_up| z0^2 /
//!   (2 M g)`.
//! * **No pre-compression**: nothing pushes, so nothing hops.
//! * **Settling**: a locked assembly whose weight exceeds the holding force at `z0` sinks with
//!   `F = K alpha_down s`, comes to rest where the work balances,
//!   `M g (s1 - z0) = K alpha_down (s1^2 - z0^2) / 2`, i.e. `s1 = 2 M g / (K alpha_down) - z0`,
//!   and sticks there.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_paper::{EndReason, HopperParams, SandContact, SandLaw, SolverOptions, simulate};

struct Launch {
    vb: f64,
    v: f64,
    loss: f64,
    rise: f64,
}

/// The rigid-ground launch of `p` (stepper held fixed, no damping).
fn rigid_launch(p: &HopperParams) -> Launch {
    let (mb, mj, ks, d, g) = (
        p.body_mass_kg,
        p.stepper_mass_kg,
        p.spring_stiffness_n_per_m,
        p.precompression_m,
        p.g_m_per_s2,
    );
    let vb = ((ks * d * d - 2.0 * mb * g * d) / mb).sqrt();
    let m = mb + mj;
    let v = mb * vb / m;
    Launch {
        vb,
        v,
        loss: 0.5 * mb * mj / m * vb * vb,
        rise: d + v * v / (2.0 * g),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn stiff_sand_limit_is_the_rigid_ground_launch() {
    let mut p = HopperParams::table1();
    p.set("z0", 0.0).unwrap();
    p.set("cs", 0.0).unwrap();
    let exact = rigid_launch(&p);
    // Table 1 numbers by hand: vb = 4.2704 m/s, v = 3.5112 m/s, rise = 0.6654 m.
    assert!((exact.rise - 0.6654).abs() < 1e-4);
    let opts = SolverOptions {
        rtol: 1e-9,
        atol: 1e-13,
        ..SolverOptions::default()
    };
    let mut errors = Vec::new();
    for zeta in [1e4, 1e5, 1e6] {
        p.set("zeta", zeta).unwrap();
        let r = simulate(&p, SandLaw::Paper, &opts).unwrap();
        assert_eq!(r.end, EndReason::Apex);
        let lock = r.lock.unwrap();
        // The lock conserves momentum and books the plastic loss of the relative velocity.
        let (mb, mj) = (p.body_mass_kg, p.stepper_mass_kg);
        let m = mb + mj;
        let (vb, vj) = (lock.body_velocity_m_per_s, lock.stepper_velocity_m_per_s);
        assert!(rel(lock.velocity_m_per_s, (mb * vb + mj * vj) / m) < 1e-14);
        assert!(rel(lock.loss_j, 0.5 * mb * mj / m * (vb - vj).powi(2)) < 1e-9);
        // Against the rigid-ground closed form.
        assert!(rel(vb, exact.vb) < 1e-5, "zeta={zeta}: vb={vb}");
        assert!(
            vj.abs() < 0.05,
            "zeta={zeta}: stepper still moving at {vj} m/s"
        );
        assert!(rel(lock.loss_j, exact.loss) < 1e-2);
        errors.push((zeta, rel(r.max_body_rise_m, exact.rise)));
        if zeta == 1e6 {
            assert!(rel(lock.velocity_m_per_s, exact.v) < 1e-3);
            assert!(rel(lock.loss_j, exact.loss) < 1e-3);
        }
    }
    assert!(
        errors[0].1 > errors[1].1 && errors[1].1 > errors[2].1,
        "error does not shrink with zeta: {errors:?}"
    );
    assert!(errors[2].1 < 1e-3, "{errors:?}");
}

#[test]
fn stuck_stepper_launch_and_resistive_extraction() {
    let mut p = HopperParams::table1();
    p.set("z0", 0.01).unwrap();
    p.set("cs", 0.0).unwrap();
    let sand = SandContact::new(&p);
    let (k, down, up) = (sand.k_n_per_m, sand.alpha_down, sand.alpha_up);
    let z0 = p.initial_sinkage_m;
    // Premise: the spring can never pull the stepper out (96 N > 38.08 N for Table 1).
    let push = p.spring_stiffness_n_per_m * p.precompression_m + p.stepper_mass_kg * p.g_m_per_s2;
    assert!(push < k * down * z0);
    let m = p.body_mass_kg + p.stepper_mass_kg;
    let g = p.g_m_per_s2;
    let exact = rigid_launch(&p);
    let extraction_work = 0.5 * k * up.abs() * z0 * z0;
    let rise = exact.rise - extraction_work / (m * g);
    let opts = SolverOptions {
        record_history: true,
        ..SolverOptions::default()
    };
    let r = simulate(&p, SandLaw::Resistive, &opts).unwrap();
    let lock = r.lock.unwrap();
    assert_eq!(lock.stepper_velocity_m_per_s, 0.0);
    assert!(rel(lock.body_velocity_m_per_s, exact.vb) < 1e-9);
    assert!(rel(lock.velocity_m_per_s, exact.v) < 1e-9);
    assert!(rel(lock.loss_j, exact.loss) < 1e-9);
    assert!(
        rel(r.max_body_rise_m, rise) < 1e-8,
        "{} vs {rise}",
        r.max_body_rise_m
    );
    // Energy books in closed form: no damper, the sand only takes the extraction work.
    assert_eq!(r.energy.damper_j, 0.0);
    assert!(rel(-r.energy.sand_work_j, extraction_work) < 1e-8);
    assert_eq!(r.max_sinkage_m, z0);
    // The stepper is held exactly at -z0 until the lock.
    let h = r.history.unwrap();
    let release = r.release_time_s.unwrap();
    for row in h.iter().filter(|row| row.t_s < release) {
        assert!(row.stuck && !row.locked);
        assert_eq!(row.stepper_z_m, -z0);
        assert_eq!(row.stepper_v_m_per_s, 0.0);
    }
}

#[test]
fn zero_precompression_resistive_does_not_hop() {
    for z0 in [0.0, 0.001, 0.02] {
        let mut p = HopperParams::table1();
        p.set("d", 0.0).unwrap();
        p.set("z0", z0).unwrap();
        let r = simulate(
            &p,
            SandLaw::Resistive,
            &SolverOptions {
                t_max_s: 1.0,
                ..SolverOptions::default()
            },
        )
        .unwrap();
        assert!(r.max_body_rise_m <= 1e-12, "z0={z0}: {}", r.max_body_rise_m);
        assert_eq!(r.release_time_s, Some(0.0));
        assert!(r.energy.residual_j.abs() < 1e-12);
    }
}

#[test]
fn zero_precompression_paper_law_at_equilibrium_does_not_hop() {
    let mut p = HopperParams::table1();
    p.set("d", 0.0).unwrap();
    let sand = SandContact::new(&p);
    let m = p.body_mass_kg + p.stepper_mass_kg;
    let z_eq = m * p.g_m_per_s2 / (sand.k_n_per_m * sand.alpha_down);
    p.set("z0", z_eq).unwrap();
    let r = simulate(
        &p,
        SandLaw::Paper,
        &SolverOptions {
            t_max_s: 1.0,
            ..SolverOptions::default()
        },
    )
    .unwrap();
    assert!(r.max_body_rise_m < 1e-12, "{}", r.max_body_rise_m);
    assert!((r.max_sinkage_m - z_eq).abs() < 1e-12);
}

#[test]
fn locked_assembly_at_rest_stays_at_rest() {
    // Weight M g = 0.883 N, holding force at 1 cm K alpha_down z0 = 96 N.
    let mut p = HopperParams::table1();
    p.set("d", 0.0).unwrap();
    p.set("z0", 0.01).unwrap();
    let r = simulate(
        &p,
        SandLaw::Resistive,
        &SolverOptions {
            t_max_s: 1.0,
            record_history: true,
            ..SolverOptions::default()
        },
    )
    .unwrap();
    assert_eq!(r.end, EndReason::TimeLimit);
    assert_eq!(r.end_time_s, 1.0);
    assert_eq!(r.max_body_rise_m, 0.0);
    let h = r.history.unwrap();
    assert!(h.len() > 10_000);
    let m = p.body_mass_kg + p.stepper_mass_kg;
    for row in &h {
        assert!(row.stuck && row.locked);
        assert_eq!(row.stepper_z_m, -0.01);
        assert_eq!(row.body_z_m, -0.01);
        assert_eq!((row.body_v_m_per_s, row.stepper_v_m_per_s), (0.0, 0.0));
        // The sand carries the weight.
        assert!((row.sand_force_n - m * p.g_m_per_s2).abs() < 1e-12);
    }
    assert_eq!(r.energy.sand_work_j, 0.0);
}

#[test]
fn heavy_assembly_sinks_to_closed_form_depth_and_sticks() {
    let mut p = HopperParams::table1();
    p.set("d", 0.0).unwrap();
    p.set("Mb", 2.0).unwrap();
    p.set("z0", 0.001).unwrap();
    let sand = SandContact::new(&p);
    let m = p.body_mass_kg + p.stepper_mass_kg;
    let ka = sand.k_n_per_m * sand.alpha_down;
    let z0 = p.initial_sinkage_m;
    // Premise: the weight (19.8 N) exceeds the holding force at z0 (9.6 N).
    assert!(m * p.g_m_per_s2 > ka * z0);
    let s1 = 2.0 * m * p.g_m_per_s2 / ka - z0;
    let r = simulate(
        &p,
        SandLaw::Resistive,
        &SolverOptions {
            t_max_s: 1.0,
            record_history: true,
            ..SolverOptions::default()
        },
    )
    .unwrap();
    assert_eq!(r.end, EndReason::TimeLimit);
    assert!(
        rel(r.max_sinkage_m, s1) < 1e-9,
        "{} vs {s1}",
        r.max_sinkage_m
    );
    let last = r.history.as_ref().and_then(|h| h.last().copied()).unwrap();
    assert!(last.stuck && rel(-last.stepper_z_m, s1) < 1e-9);
    assert_eq!(r.max_body_rise_m, 0.0);
    // All the potential energy released went into the sand.
    assert!(rel(-r.energy.sand_work_j, m * p.g_m_per_s2 * (s1 - z0)) < 1e-9);
}
