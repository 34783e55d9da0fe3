//! The shipped hexapod (`scenes/hexapod_walk.toml`) walking its alternating-tripod gait on
//! sand: it goes forward by a good part of its feet's sweep (run in CI). Two checks are
//! `#[ignore]`d because they do not hold at any step CI can afford (BENCHMARKS.md, the
//! hexapod): the energy books within 1 % of the energy put in, and the mean speed within 5 %
//! of the same gait at a quarter of the step.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::load_general;
use sandhopper_sim::assembly::{GeneralOptions, GeneralResult, run_general};
use std::path::PathBuf;

fn scene() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/hexapod_walk.toml")
}

fn walk(overrides: &[String]) -> GeneralResult {
    let lg = load_general(&scene(), overrides).expect("scene");
    run_general(&lg, GeneralOptions::default()).expect("run")
}

/// The gait of `tools/make_robots.py`: each foot swept 0.35 rad each way about its hip's
/// vertical axis at `COXA + LEG_OUT` = 0.08 m from it, once a cycle of 1 s; the walk counts
/// from 0.5 s to the end of the scene's 3.5 s, three cycles.
const SWEEP_RAD: f64 = 0.35;
const REACH_M: f64 = 0.08;
const CYCLES: f64 = 3.0;

/// How far the body goes in three cycles when no foot slips: each of a cycle's two stances
/// (tripod a, then tripod b) carries it by the chord of the foot's arc, `2 r sin(a)`.
fn no_slip_m() -> f64 {
    CYCLES * 2.0 * 2.0 * REACH_M * SWEEP_RAD.sin()
}

#[test]
fn walks_forward_within_its_stride() {
    let r = walk(&[]);
    let s = &r.summary;
    let l = s.locomotion.expect("the walking summary");
    let stride = no_slip_m();
    // Forward by more than a quarter of the no-slip stride (a gait that does not walk drifts
    // by millimetres, an order below), and not beyond the stride itself (the feet cannot carry
    // the body farther than they sweep; 10 % for the body's sway).
    assert!(
        l.distance_m > 0.25 * stride && l.distance_m < 1.1 * stride,
        "distance {} m, no-slip stride {stride} m",
        l.distance_m
    );
    assert!((l.mean_speed_m_per_s - l.distance_m / 3.0).abs() < 1e-12);
    // The cost of transport: the drives' positive work over m g d, positive; the feet's
    // sinkage positive and below the foot's lift in swing (else the swing would plough).
    let cot = l.cost_of_transport.expect("it went forward");
    let m = l.walker_mass_kg;
    assert!((m - (1.2 + 6.0 * 0.09)).abs() < 1e-9, "mass {m}");
    assert!(
        (cot - l.drive_in_after_start_j / (m * 9.81 * l.distance_m)).abs() < 1e-9 * cot,
        "cost of transport {cot}"
    );
    assert!(cot > 0.0);
    assert!(
        l.mean_foot_sinkage_m > 0.0 && l.mean_foot_sinkage_m < 0.02,
        "sinkage {}",
        l.mean_foot_sinkage_m
    );
}

#[test]
#[ignore = "the books close to 19 % at the scene's step, 3 % at 3.1e-5 s (BENCHMARKS.md)"]
fn books_close_within_one_percent() {
    let e = walk(&[]).summary.energy;
    assert!(
        e.residual_j.abs() < 0.01 * e.energy_in_j,
        "residual {} J of {} J put in",
        e.residual_j,
        e.energy_in_j
    );
}

#[test]
#[ignore = "the mean speed still moves by tens of per cent a halving of the step (BENCHMARKS.md)"]
fn mean_speed_converges_in_the_step() {
    let coarse = walk(&[]).summary.locomotion.expect("walk");
    let dt = 2.5e-4 / 4.0;
    let fine = walk(&[
        format!("solver.dt_contact_s={dt}"),
        format!("solver.dt_flight_s={dt}"),
    ])
    .summary
    .locomotion
    .expect("walk");
    let rel =
        (coarse.mean_speed_m_per_s - fine.mean_speed_m_per_s).abs() / fine.mean_speed_m_per_s.abs();
    assert!(
        rel < 0.05,
        "mean speed {} at the scene's step, {} at a quarter of it",
        coarse.mean_speed_m_per_s,
        fine.mean_speed_m_per_s
    );
}

/// A measurement, not a check: the walk at the step `DT` (s; default the scene's), with its
/// wall time, books and walking summary (`DT=1e-4 cargo test --release -p sandhopper-sim
/// --test hexapod_walk measure_walk -- --ignored --nocapture`).
#[test]
#[ignore = "a measurement"]
fn measure_walk() {
    let dt: f64 = std::env::var("DT").map_or(2.5e-4, |s| s.parse().unwrap());
    let t0 = std::time::Instant::now();
    let r = walk(&[
        format!("solver.dt_contact_s={dt}"),
        format!("solver.dt_flight_s={dt}"),
    ]);
    eprintln!("wall {:?}", t0.elapsed());
    eprintln!(
        "{}",
        serde_json::to_string_pretty(&r.summary.energy).unwrap()
    );
    eprintln!("{:?}", r.summary.locomotion);
}

#[test]
fn locomotion_names_must_be_bodies_and_are_reachable_with_set() {
    let err = load_general(&scene(), &["locomotion.base=nope".to_string()])
        .expect_err("an unknown base")
        .to_string();
    assert!(
        err.contains("locomotion.base") && err.contains("nope") && err.contains("lf_leg"),
        "{err}"
    );
    let err = load_general(&scene(), &["locomotion.forward=[0, 0, 1]".to_string()])
        .expect_err("a vertical forward")
        .to_string();
    assert!(err.contains("locomotion.forward"), "{err}");
    let err = load_general(&scene(), &["locomotion.pace=1".to_string()])
        .expect_err("an unknown key")
        .to_string();
    assert!(err.contains("from_s"), "{err}");
    // Every key of [locomotion] is reachable with --set.
    let lg = load_general(&scene(), &["locomotion.from_s=100".to_string()]).expect("scene");
    assert_eq!(lg.scene.locomotion.as_ref().map(|l| l.from_s), Some(100.0));
}
