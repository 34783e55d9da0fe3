//! The shipped hexapod (`scenes/hexapod_walk.toml`) walking its alternating-tripod gait on
//! sand: it goes forward by a good part of its feet's sweep, its energy books close within
//! 0.5 % of the energy put in, and its mean speed at the scene's step is within 5 % of the same gait
//! at a quarter of the step (run in CI).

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
fn books_close_within_half_a_percent() {
    let e = walk(&[]).summary.energy;
    assert!(
        e.residual_j.abs() < 0.005 * e.energy_in_j,
        "residual {} J of {} J put in",
        e.residual_j,
        e.energy_in_j
    );
}

#[test]
fn mean_speed_converges_in_the_step() {
    let lg = load_general(&scene(), &[]).expect("scene");
    let solver = &lg.scene.solver;
    assert_eq!(solver.dt_contact_s, solver.dt_flight_s, "one step");
    let coarse = walk(&[]).summary.locomotion.expect("walk");
    let dt = solver.dt_contact_s / 4.0;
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

/// The measurements' step: `DT` (s) as both steps, or the scene's.
fn step_sets() -> Vec<String> {
    std::env::var("DT")
        .map(|dt| {
            vec![
                format!("solver.dt_contact_s={dt}"),
                format!("solver.dt_flight_s={dt}"),
            ]
        })
        .unwrap_or_default()
}

/// The measurements' further overrides: `SETS="key=value key=value"`.
fn extra_sets() -> Vec<String> {
    std::env::var("SETS")
        .map(|s| s.split_whitespace().map(String::from).collect())
        .unwrap_or_default()
}

/// A measurement, not a check: the walk at the step `DT` (s; default the scene's), with its
/// wall time, books and walking summary (`DT=1e-4 cargo test --release -p sandhopper-sim
/// --test hexapod_walk measure_walk -- --ignored --nocapture`).
#[test]
#[ignore = "a measurement"]
fn measure_walk() {
    let t0 = std::time::Instant::now();
    let mut sets = step_sets();
    sets.extend(extra_sets());
    let r = walk(&sets);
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

/// A measurement, not a check: the books' residual at the step `DT` (default the scene's) split by
/// where it comes from, step by step (`DT=1e-4 cargo test --release -p sandhopper-sim --test hexapod_walk
/// books_by_term -- --ignored --nocapture`). With `T0`, `I0` the start of a step's twists and
/// world inertias: `rotation` is the kinetic energy the turn of the inertia adds at fixed
/// angular velocity, `gravity` the gravitational energy change against gravity's impulse
/// times the mean velocity, and `constraints` the kinetic energy change at fixed inertia less
/// gravity's, the sand's and the motors' books (what the joints' constraints did).
#[test]
#[ignore = "a measurement"]
fn books_by_term() {
    use rapier3d_f64::glamx::{DMat3, DVec3};
    use sandhopper_scene::scene::assembly::PartKind;
    use sandhopper_sim::assembly::GeneralRun;
    let mut sets = step_sets();
    sets.extend(extra_sets());
    let lg = load_general(&scene(), &sets).expect("scene");
    let mut run = GeneralRun::new(&lg).unwrap();
    let g = 9.81;
    type Snap = Vec<(f64, DVec3, DVec3, DMat3, f64)>;
    let snap = |run: &GeneralRun| -> Snap {
        let w = &run.world;
        w.parts
            .iter()
            .filter(|p| p.kind == PartKind::Dynamic)
            .map(|p| {
                let rb = w.world.phys.bodies.get(p.handle).unwrap();
                let r = DMat3::from_quat(*rb.rotation());
                let i = p.mass.inertia_about_com_kg_m2;
                let ib = DMat3::from_cols(DVec3::from(i[0]), DVec3::from(i[1]), DVec3::from(i[2]));
                let c = rb.position() * DVec3::from(p.mass.center_of_mass_m);
                (
                    p.mass.mass_kg,
                    rb.linvel(),
                    rb.angvel(),
                    r * ib * r.transpose(),
                    c.z,
                )
            })
            .collect()
    };
    {
        let w = &run.world;
        for p in w.parts.iter().filter(|p| p.kind == PartKind::Dynamic) {
            let rb = w.world.phys.bodies.get(p.handle).unwrap();
            eprintln!(
                "{}: mass {} (rapier {}), gyroscopic {}",
                p.name,
                p.mass.mass_kg,
                rb.mass(),
                rb.gyroscopic_forces_enabled()
            );
        }
    }
    let (mut rot, mut grav, mut cons) = (0.0, 0.0, 0.0);
    let mut next_print = 0.5;
    while run.t_s < 3.5 - 1e-12 {
        let h = run.step_size().min(3.5 - run.t_s);
        let s0 = snap(&run);
        let b0 = run.books();
        run.step(h);
        let s1 = snap(&run);
        let b1 = run.books();
        let mut t_vel = 0.0;
        let mut w_grav = 0.0;
        for (a, b) in s0.iter().zip(&s1) {
            let (m, v0, w0, i0, _) = *a;
            let (_, v1, w1, _, _) = *b;
            t_vel += 0.5 * m * (v1.length_squared() - v0.length_squared())
                + 0.5 * (w1.dot(i0 * w1) - w0.dot(i0 * w0));
            w_grav -= m * g * h * 0.5 * (v0.z + v1.z);
        }
        let dk = b1.kinetic_j - b0.kinetic_j;
        let dv = b1.potential_j - b0.potential_j;
        let other = (b1.sand_work_j - b0.sand_work_j)
            + (b1.drive_work_j - b0.drive_work_j)
            + (b1.spring_work_j - b0.spring_work_j);
        rot += dk - t_vel;
        grav += dv + w_grav;
        cons += t_vel - w_grav - other;
        if run.t_s + 1e-12 >= next_print {
            next_print += 0.5;
            eprintln!(
                "t {:.2}: residual {:+.5} J (rotation {:+.5}, gravity {:+.5}, constraints {:+.5}); in {:.4} J, sand {:+.4}, drives {:+.4}, springs {:+.4}",
                run.t_s,
                b1.residual_j,
                rot,
                grav,
                cons,
                b1.energy_in_j,
                b1.sand_work_j,
                b1.drive_work_j,
                b1.spring_work_j
            );
        }
    }
}
