//! The shipped general scenes (`scenes/drop_box.toml`, `pendulum_plow.toml`,
//! `cube_hopper.toml`): each one's energy books close within 0.5 % of the energy put in, and
//! each does what its header says.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::load_general;
use sandhopper_sim::assembly::{GeneralOptions, GeneralResult, run_general};
use std::path::PathBuf;

fn run_scene(name: &str) -> GeneralResult {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    let lg = load_general(&path, &[]).expect("scene");
    run_general(&lg, GeneralOptions::default()).expect("run")
}

fn books_close(r: &GeneralResult) {
    let e = r.summary.energy;
    assert!(e.energy_in_j > 0.0, "{e:?}");
    assert!(
        e.residual_j.abs() < 5e-3 * e.energy_in_j,
        "residual {:.3e} J of {:.3e} J put in ({:.3} %): {e:?}",
        e.residual_j,
        e.energy_in_j,
        100.0 * e.residual_j / e.energy_in_j
    );
}

/// The dropped box stops at `d = z_s + sqrt(z_s^2 + 2 z_s h)` below the surface (the sand's
/// work equals the weight's; the scene's header), within 0.5 %, at rest.
#[test]
fn drop_box_stops_where_the_sand_took_its_fall() {
    let r = run_scene("drop_box.toml");
    books_close(&r);
    let (m, g, k, h) = (1.0f64, 9.81f64, 2.0 * 1e6 * 0.01, 0.01f64);
    let zs = m * g / k;
    let want = zs + (zs * zs + 2.0 * zs * h).sqrt();
    let b = &r.summary.bodies["box"];
    assert!(
        (b.max_sinkage_m - want).abs() < 5e-3 * want,
        "{} vs {want}",
        b.max_sinkage_m
    );
    assert!(
        b.velocity_m_per_s.iter().all(|v| v.abs() < 1e-4),
        "{:?}",
        b.velocity_m_per_s
    );
    // The sand lost what the fall gave: the weight's work m g (h + d).
    let released = m * g * (h + want);
    assert!((-r.summary.energy.sand_work_j - released).abs() < 5e-3 * released);
}

/// The plow's swing through the sand loses energy to the sand and nowhere else.
#[test]
fn pendulum_plow_is_braked_by_the_sand() {
    let r = run_scene("pendulum_plow.toml");
    books_close(&r);
    let e = r.summary.energy;
    assert!(e.sand_work_j < -0.5 * e.energy_in_j, "{e:?}");
    let arm = &r.summary.joints["arm"];
    assert!(arm.peak_force > 0.2 * 9.81, "{arm:?}");
    assert!(r.summary.bodies["plow"].max_sinkage_m > 0.01);
}

/// The cube tips over an edge onto its side: its top face turns to face sideways (body `z`
/// within 60 deg of horizontal) and the cube moves one side length (0.1 m) along `-x`.
#[test]
fn cube_hopper_tips_over() {
    let r = run_scene("cube_hopper.toml");
    books_close(&r);
    let q = r.summary.bodies["cube"].rotation_quat;
    // The body z axis's world z component: 1 - 2 (qx^2 + qy^2).
    let up = 1.0 - 2.0 * (q[0] * q[0] + q[1] * q[1]);
    assert!(
        up.abs() < 0.5,
        "the cube's top is not on its side ({up}), q = {q:?}"
    );
    let x = r.summary.bodies["cube"].position_m[0];
    assert!((x + 0.1).abs() < 0.02, "{x}");
    assert!(r.summary.energy.drive_in_j > 0.0);
}
