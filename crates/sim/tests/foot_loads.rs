//! Loads on the foot: conservation (the facets' impulses add up to the sand's impulse on the
//! stepper), the mount at rest (it carries the body's weight), and that asking for them
//! changes nothing in the run.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene;
use sandhopper_sim::coupling::Coupling;
use sandhopper_sim::foot_loads::FootLoads;
use sandhopper_sim::foot_loads_files::{facets_csv, mount_csv, ply};
use sandhopper_sim::run::{self, Run, RunOptions};
use sandhopper_sim::world;
use std::ops::ControlFlow;
use std::path::Path;

const HOPPER: &str = r#"
[scene]
name = "foot_loads"
[medium]
law = "rft"
[body]
mass_kg = 0.074
[stepper]
mass_kg = 0.016
subdivisions = [8, 6]
initial_sinkage_m = 0.001
[hopper]
spring_stiffness_n_per_m = 1025.0
damping_n_s_per_m = 0.87
precompression_m = 0.037
natural_length_m = 0.08
[output]
foot_loads = true
"#;

/// Run `text` step by step, summing the sand's applied force times dt on the stepper.
fn run_summing(
    text: &str,
    sets: &[String],
) -> (sandhopper_sim::foot_loads::FootLoadsResult, [f64; 3], f64) {
    let ls = scene::parse(text, Path::new("t.toml"), sets).unwrap();
    let (w, _) = world::build(&ls).unwrap();
    let coupling = Coupling::new(w.inputs.law.clone(), w.bodies.len());
    let mut opts = RunOptions::default();
    let mut r = Run::start(w, coupling, &mut opts).unwrap();
    r.register(Box::new(FootLoads::new(&r.w).unwrap()));
    let mut sum = [0.0; 3];
    let mut abs_z = 0.0;
    let mut t = r.clock.t_s;
    loop {
        if let ControlFlow::Break(_) = r.advance(None) {
            break;
        }
        let dt = r.clock.t_s - t;
        t = r.clock.t_s;
        for k in 0..3 {
            sum[k] += r.loads[0].force_n[k] * dt;
        }
        abs_z += r.loads[0].force_n[2].abs() * dt;
    }
    let label = run::RunLabel {
        scene: "foot",
        law: "rft",
        notes: &[],
    };
    let result = r.finish(&label, run::StopReason::TimeLimit);
    (result.foot_loads.unwrap(), sum, abs_z)
}

#[test]
fn facet_impulses_add_up_to_the_sand_impulse() {
    for slope in ["90", "60"] {
        let (f, sum, abs_z) = run_summing(HOPPER, &[format!("stepper.slope_deg={slope}")]);
        let jz: f64 = f.facets.impulse_n_s.iter().map(|i| i[2]).sum();
        let e = (jz - sum[2]).abs() / sum[2].abs();
        eprintln!(
            "slope {slope}: sum of facet impulses (z) {jz} N s, integral of the sand force {} N s, relative difference {e:e}",
            sum[2]
        );
        assert!(sum[2] > 0.0 && e < 1e-9, "{jz} vs {sum:?}");
        if slope == "90" {
            // A horizontal plate moving straight up and down: only its bottom (pushed into the
            // sand) or its top (pulled out) is loaded, normally, so the normal impulse adds
            // up to the integral of |F_z|.
            let jn: f64 = f.facets.normal_impulse_n_s.iter().sum();
            let js: f64 = f.facets.shear_impulse_n_s.iter().sum();
            assert!((jn - abs_z).abs() < 1e-9 * abs_z, "{jn} vs {abs_z}");
            assert!(js < 1e-9 * jn, "shear {js}");
            let pmax = f.peak_pressure_pa;
            assert!(pmax > 0.0, "{pmax}");
            // Launch: the mount carries the compressed spring's push, k_s d = 37.9 N, down
            // (the spring has barely extended after one step).
            let first = f.mount[0];
            let push = 1025.0 * 0.037;
            eprintln!(
                "first step: mount force {:?} N, k_s d = {push} N",
                first.force_n
            );
            assert!((first.force_n[2] + push).abs() < 2e-3 * push, "{first:?}");
            assert!((f.peak_mount_force_n - first.force_n[2].abs()).abs() < 2e-3 * push);
        }
    }
}

/// The hopper standing still in the sand: the spring's precompression `d = M_b g / k_s`
/// holds the body, the sand holds both. The mount then carries the body's weight down,
/// `F_m = (0, 0, -M_b g)`, and no moment.
#[test]
fn mount_at_rest_carries_the_body_weight() {
    let mb = 0.074;
    let g = 9.81;
    let ks = 1025.0;
    let sets = vec![
        format!("hopper.precompression_m={:?}", mb * g / ks),
        "hopper.lock_at_natural_length=false".into(),
        "stepper.initial_sinkage_m=0.005".into(),
        "stop.at=time".into(),
        "stop.t_max_s=0.02".into(),
    ];
    let (f, _, _) = run_summing(HOPPER, &sets);
    let want = -mb * g;
    let last = f.mount.last().unwrap();
    eprintln!(
        "at rest: mount force {:?} N (body weight {want} N), moment {:?} N m",
        last.force_n, last.moment_n_m
    );
    for s in f.mount.iter().skip(10) {
        assert!((s.force_n[2] - want).abs() < 1e-6 * mb * g, "{s:?}");
        assert!(
            s.force_n[0].abs() < 1e-9 && s.force_n[1].abs() < 1e-9,
            "{s:?}"
        );
        assert!(s.moment_n_m.iter().all(|m| m.abs() < 1e-9), "{s:?}");
    }
}

#[test]
fn asking_for_loads_changes_nothing_in_the_run() {
    let on = scene::parse(
        HOPPER,
        Path::new("t.toml"),
        &["stepper.slope_deg=45".into()],
    )
    .unwrap();
    let off = scene::parse(
        HOPPER,
        Path::new("t.toml"),
        &[
            "stepper.slope_deg=45".into(),
            "output.foot_loads=false".into(),
        ],
    )
    .unwrap();
    let a = run::run(&on, RunOptions::default()).unwrap();
    let b = run::run(&off, RunOptions::default()).unwrap();
    assert!(b.foot_loads.is_none() && b.summary.peak_pressure_pa.is_none());
    let f = a.foot_loads.as_ref().unwrap();
    assert_eq!(
        a.summary.max_body_rise_m.to_bits(),
        b.summary.max_body_rise_m.to_bits()
    );
    assert_eq!(a.summary.steps, b.summary.steps);
    assert_eq!(a.summary.energy, b.summary.energy);
    assert_eq!(a.summary.peak_mount_force_n, Some(f.peak_mount_force_n));
    // The files: one PLY face and one CSV row per facet, one mount row per step.
    let n = f.triangles.len();
    let p = ply(f);
    assert!(p.starts_with("ply\nformat ascii 1.0\n") && p.contains(&format!("element face {n}\n")));
    assert_eq!(
        p.lines().count(),
        p.lines().position(|l| l == "end_header").unwrap() + 1 + f.vertices.len() + n
    );
    assert_eq!(facets_csv(f).lines().count(), n + 1);
    assert_eq!(mount_csv(f).lines().count() as u64, a.summary.steps + 1);
}
