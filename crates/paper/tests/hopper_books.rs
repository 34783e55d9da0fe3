//! Energy books, sign of the sand's work, and convergence of the hopper simulation.
//!
//! * Energy conservation: the run starts at rest with `ks d^2 / 2` in the spring; at the end
//!   `KE + PE + spring energy + damper loss + lock loss - sand work` must equal it. The damper
//!   and sand books are ODE states under the same error control, the lock loss is exact, so the
//!   residual is integration error only (required below `1e-6` of the budget).
//! * The resistive law only resists: the sand's power `F vj` is never positive, so its total
//!   work is not either.
//! * Convergence: tightening `rtol` by 100x moves the hop height by less than `1e-4` of itself.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use sandhopper_paper::{
    HopperParams, SandContact, SandLaw, SolverOptions, experiment_table2, simulate,
};

const SLOPES_DEG: [f64; 7] = [20.0, 25.0, 30.0, 45.0, 60.0, 75.0, 90.0];

#[test]
fn energy_books_balance_for_both_laws_and_all_slopes() {
    for law in SandLaw::ALL {
        for phi in SLOPES_DEG {
            let p = HopperParams::table1().with_slope_deg(phi).unwrap();
            let r = simulate(&p, law, &SolverOptions::default()).unwrap();
            let e = r.energy;
            assert!((e.spring_j - 0.5 * 1025.0 * 0.037 * 0.037).abs() < 1e-15);
            assert!(
                e.residual_j.abs() < 1e-6 * e.spring_j,
                "{law} phi={phi}: residual {} J",
                e.residual_j
            );
            assert!(e.damper_j > 0.0 && e.lock_loss_j >= 0.0);
            // At the apex everything left is potential energy (the spring is locked at 0): the
            // body rose by the hop height, the stepper by `d` less.
            assert!(e.kinetic_j < 1e-12 && e.spring_end_j < 1e-12);
            let (m, g) = (p.body_mass_kg + p.stepper_mass_kg, p.g_m_per_s2);
            let pe = m * g * r.max_body_rise_m - p.stepper_mass_kg * g * p.precompression_m;
            assert!(
                (e.potential_j - pe).abs() < 1e-9 * e.spring_j,
                "{law} phi={phi}"
            );
        }
    }
}

#[test]
fn resistive_sand_never_returns_energy() {
    for phi in SLOPES_DEG {
        let p = HopperParams::table1().with_slope_deg(phi).unwrap();
        let r = simulate(
            &p,
            SandLaw::Resistive,
            &SolverOptions {
                record_history: true,
                ..SolverOptions::default()
            },
        )
        .unwrap();
        assert!(r.energy.sand_work_j < 0.0, "phi={phi}");
        let h = r.history.unwrap();
        assert!(h.len() > 100);
        assert!(
            h.windows(2).all(|w| w[0].t_s <= w[1].t_s),
            "history out of order"
        );
        for row in &h {
            let power = row.sand_force_n * row.stepper_v_m_per_s;
            assert!(power <= 0.0, "phi={phi} t={}: F vj = {power} W", row.t_s);
            if row.stepper_z_m > 0.0 {
                assert_eq!(row.sand_force_n, 0.0);
            }
        }
    }
}

#[test]
fn paper_law_is_elastic_in_the_sand() {
    // Eq. 5 read literally depends on depth only: F = K alpha_down s is a spring of stiffness
    // K alpha_down, so the sand's work over the run is the elastic energy it held at the start
    // (the stepper starts at depth z0) minus what it holds at the end (zero once the stepper
    // is out at the apex): K alpha_down z0^2 / 2, whatever the losses elsewhere.
    for phi in SLOPES_DEG {
        let p = HopperParams::table1().with_slope_deg(phi).unwrap();
        let sand = SandContact::new(&p);
        let r = simulate(&p, SandLaw::Paper, &SolverOptions::default()).unwrap();
        let stored_at_start = 0.5 * sand.k_n_per_m * sand.alpha_down * 0.001 * 0.001;
        assert!(
            (r.energy.sand_work_j - stored_at_start).abs() < 1e-6 * r.energy.spring_j,
            "phi={phi}: {} vs {stored_at_start}",
            r.energy.sand_work_j
        );
    }
}

fn rise(law: SandLaw, phi: f64, rtol: f64) -> f64 {
    let p = HopperParams::table1().with_slope_deg(phi).unwrap();
    simulate(
        &p,
        law,
        &SolverOptions {
            rtol,
            atol: rtol * 1e-2,
            ..SolverOptions::default()
        },
    )
    .unwrap()
    .max_body_rise_m
}

#[test]
fn rise_converges_with_tolerance() {
    for law in SandLaw::ALL {
        for m in experiment_table2() {
            let coarse = rise(law, m.slope_deg, 1e-8);
            let fine = rise(law, m.slope_deg, 1e-10);
            assert!(
                ((coarse - fine) / fine).abs() < 1e-4,
                "{law} phi={}: {coarse} vs {fine}",
                m.slope_deg
            );
        }
    }
}

#[test]
fn invalid_inputs_are_errors() {
    let mut p = HopperParams::table1();
    p.body_mass_kg = -1.0;
    assert!(simulate(&p, SandLaw::Paper, &SolverOptions::default()).is_err());
    let p = HopperParams::table1();
    for o in [
        SolverOptions {
            rtol: 0.0,
            ..SolverOptions::default()
        },
        SolverOptions {
            t_max_s: f64::NAN,
            ..SolverOptions::default()
        },
        SolverOptions {
            record_history: true,
            history_dt_s: 0.0,
            ..SolverOptions::default()
        },
    ] {
        assert!(simulate(&p, SandLaw::Resistive, &o).is_err());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Energy balances and the resistive sand only takes energy, over a box of parameters.
    #[test]
    fn books_balance_over_parameter_box(
        phi in 15.0f64..=90.0,
        zeta in 0.5f64..10.0,
        cs in 0.0f64..2.0,
        z0 in 0.0f64..0.02,
        d in 0.005f64..0.05,
        resistive in any::<bool>(),
    ) {
        let mut p = HopperParams::table1();
        p.set("phi", phi).unwrap();
        p.set("zeta", zeta).unwrap();
        p.set("cs", cs).unwrap();
        p.set("z0", z0).unwrap();
        p.set("d", d).unwrap();
        let law = if resistive { SandLaw::Resistive } else { SandLaw::Paper };
        let opts = SolverOptions { t_max_s: 2.0, record_history: true, ..SolverOptions::default() };
        let r = simulate(&p, law, &opts).unwrap();
        let e = r.energy;
        prop_assert!(e.residual_j.abs() < 1e-6 * e.spring_j, "residual {}", e.residual_j);
        prop_assert!(r.max_body_rise_m >= 0.0 && r.max_sinkage_m >= z0);
        if resistive {
            prop_assert!(e.sand_work_j <= 0.0);
            for row in r.history.iter().flatten() {
                let power = row.sand_force_n * row.stepper_v_m_per_s;
                prop_assert!(power <= 0.0, "t={} F vj = {} W", row.t_s, power);
            }
        }
    }
}
