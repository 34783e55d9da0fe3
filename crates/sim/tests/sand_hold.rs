//! The holding rule of the resistive coupling (`solver.sand_hold`,
//! `crates/sim/src/coupling/mod.rs`; docs/physics/terrain.md, section 6).
//!
//! * `at-rest` on the 15 deg hillside traverse: every hop, at every initial sinkage of the
//!   table and under both resistive laws, lands uphill of its launch by the ballistic range of
//!   a launch along the hopper's lean with the hop's own rise (within 25 %): the launch follows
//!   the lean, continuously in the sinkage, and the books close within 0.5 % of the energy put
//!   in;
//! * a body at rest takes the same branch under either rule: the resting stepper and the
//!   guided Table 2 hop (one free axis) are the same run bit for bit.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::shipped_path;
use sandhopper_scene::scene;
use sandhopper_sim::coupling::Switches;
use sandhopper_sim::run::summary::{RunLabel, Summary};
use sandhopper_sim::run::{Run, RunOptions, coupling_of};
use sandhopper_sim::world;
use std::ops::ControlFlow;

/// A shipped scene with `sets`, run to its end: the summary and the coupling's switching count.
fn run_counting(name: &str, sets: &[String]) -> (Summary, Switches) {
    let ls = scene::load(&shipped_path(name), sets).unwrap();
    let (w, notes) = world::build(&ls).unwrap();
    let c = coupling_of(&w);
    let mut run = Run::start(w, c, &mut RunOptions::default()).unwrap();
    let reason = loop {
        if let ControlFlow::Break(r) = run.advance(None) {
            break r;
        }
    };
    assert!(run.error().is_none(), "{:?}", run.error());
    let sw = run.coupling().switches();
    let label = RunLabel {
        scene: &ls.scene.scene.name,
        law: run.coupling().law_name(),
        notes: &notes,
    };
    (run.summary(&label, reason), sw)
}

fn sets(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// A launch along an axis leaning `theta` from the vertical (downhill to uphill) whose centre
/// of mass rises `h` lands, on a plane rising at `alpha` along the lean, `4 h tan(theta)
/// (1 - tan(theta) tan(alpha))` further along: with `v_z = sqrt(2 g h)`,
/// `v_x = v_z tan(theta)`, the flight `z = v_z t - g t^2 / 2` meets `z = x tan(alpha)` at
/// `t = 2 (v_z - v_x tan(alpha)) / g`.
fn ballistic_range_m(h: f64, theta: f64, alpha: f64) -> f64 {
    4.0 * h * theta.tan() * (1.0 - theta.tan() * alpha.tan())
}

#[test]
fn at_rest_hillside_traverse_goes_uphill_at_every_sinkage() {
    let (theta, alpha) = (15f64.to_radians(), 15f64.to_radians());
    for law in ["rft", "rft3d"] {
        for sinkage in [0.010, 0.015, 0.020, 0.025] {
            let s = sets(&[
                "solver.sand_hold=at-rest",
                &format!("medium.law={law}"),
                &format!("stepper.initial_sinkage_m={sinkage}"),
                "traverse.hops=3",
            ]);
            let (sum, _) = run_counting("traverse_slope.toml", &s);
            let hops = &sum.traverse.as_ref().expect("a traverse").hops;
            assert_eq!(hops.len(), 3, "{law} {sinkage}");
            for (k, hop) in hops.iter().enumerate() {
                let dx = hop.landing_m[0] - hop.launch_m[0];
                let want = ballistic_range_m(hop.rise_m, theta, alpha);
                assert!(
                    (dx - want).abs() < 0.25 * want,
                    "{law} at {sinkage} m, hop {k}: {dx} m against {want} m (rise {} m)",
                    hop.rise_m
                );
            }
            let e = &sum.energy;
            assert!(
                e.residual_j.abs() < 5e-3 * e.energy_in_j(),
                "{law} at {sinkage} m: {e:?}"
            );
        }
    }
}

/// A body at rest on all six axes is held at its probe resistances under either rule, and a
/// body with one free axis has no other axis to hold: the resting stepper (its tests: held
/// with no drift) and the vertical Table 2 hop are the same runs bit for bit.
#[test]
fn a_body_at_rest_and_a_guided_hop_are_the_same_under_both_rules() {
    for name in ["resting_stepper.toml", "paper_vertical.toml"] {
        let (a, sa) = run_counting(name, &sets(&["solver.sand_hold=per-axis"]));
        let (b, sb) = run_counting(name, &sets(&["solver.sand_hold=at-rest"]));
        assert_eq!(a, b, "{name}");
        assert_eq!(sa, sb, "{name}");
        assert!(sa.sand_steps > 0, "{name}");
    }
}

/// Measurement, not a check: `SANDHOLD_SCENE=traverse_slope.toml
/// SANDHOLD_SETS="solver.sand_hold=at-rest;medium.law=rft3d" cargo test --release -p
/// sandhopper-sim --test sand_hold -- --ignored --nocapture measure` prints the switching
/// count (per axis), the books and each hop's travel along `+x`.
#[test]
#[ignore = "a measurement"]
fn measure() {
    let name = std::env::var("SANDHOLD_SCENE").unwrap_or("traverse_slope.toml".into());
    let sets: Vec<String> = std::env::var("SANDHOLD_SETS")
        .unwrap_or_default()
        .split(';')
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect();
    let (s, sw) = run_counting(&name, &sets);
    let e = &s.energy;
    println!(
        "{name} {sets:?}: switches {} {:?} in {} body-steps in sand; residual {} J of {} J, sand {} J, rise {} m",
        sw.changes,
        sw.by_axis,
        sw.sand_steps,
        e.residual_j,
        e.energy_in_j(),
        e.sand_work_j,
        s.max_body_rise_m
    );
    for hop in s.traverse.iter().flat_map(|t| &t.hops) {
        let dx = hop.landing_m[0] - hop.launch_m[0];
        println!("  hop dx {dx:.3} m, rise {:.3} m", hop.rise_m);
    }
}
