//! The general world's physics against closed forms and conservation laws: a box settling on
//! RFT sand, a pendulum's period and energy, a velocity drive, a torque drive's angular
//! momentum.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::parse_general;
use sandhopper_sim::assembly::{GeneralRun, state};
use std::path::Path;

fn run_of(text: &str, sets: &[&str]) -> GeneralRun {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let lg = parse_general(text, Path::new("t.toml"), &sets).expect("scene");
    GeneralRun::new(&lg).expect("world")
}

/// Run to `t_s` with the run's own step choice.
fn run_to(r: &mut GeneralRun, t_s: f64) {
    while t_s - r.t_s > 1e-12 {
        let dt = r.step_size().min(t_s - r.t_s);
        r.step(dt);
    }
}

/// `rft` (Li et al. 2013, generic set): a horizontal face pushed down at depth `z` feels
/// `zeta * 1e6 * z` N/m^2 (zeta in N/cm^3; `medium.zeta`'s calibration); the box's four side
/// walls move along their own plane (`n . v = 0`), are not leading elements and feel nothing:
/// their share is 0. At `g = g_ref` the stress is not rescaled.
const ZETA: f64 = 2.0;
const G: f64 = 9.81;

fn box_scene(extra: &str) -> String {
    format!(
        r#"
[medium]
law = "rft"
zeta = {ZETA}

[[body]]
name = "box"
size_m = [0.1, 0.1, 0.05]
mass_kg = 1.0
position_m = [0, 0, 0.025]
{extra}
"#
    )
}

/// Lowered on an overdamped vertical guide (damper `c = 2000` N s/m against the sand's
/// stiffness `k = zeta 1e6 A = 2e4` N/m, time constant `c / k = 0.1 s`), the box comes to rest
/// where the sand carries its weight: `z = m g / (zeta 1e6 A)`, within 0.5 %.
#[test]
fn a_box_settles_where_its_weight_equals_the_sand_force() {
    let text = box_scene(
        r#"
[[joint]]
name = "guide"
kind = "prismatic"
parent = "world"
child = "box"
anchor_m = [0, 0, 0.025]
axis = [0, 0, 1]
damping = 2000
"#,
    );
    let mut r = run_of(&text, &[]);
    run_to(&mut r, 1.0);
    let area = 0.1 * 0.1;
    let want = 1.0 * G / (ZETA * 1e6 * area);
    let depth = -(r.world.parts[0].mass.center_of_mass_m[2]
        + state::com(&r.world, &r.world.parts[0]).z
        - 0.025);
    let load = r.sand_load(0);
    assert!(load.in_sand);
    assert!(
        (load.depth_m - want).abs() < 5e-3 * want,
        "depth {} want {want}",
        load.depth_m
    );
    assert!((depth - want).abs() < 5e-3 * want, "{depth}");
    // At rest the sand carries the weight.
    assert!((load.force_n[2] - G).abs() < 5e-3 * G, "{:?}", load.force_n);
    let b = r.books();
    assert!(b.residual_j.abs() < 5e-3 * b.energy_in_j, "{b:?}");
}

/// Released from rest with its face at the surface, the free box sinks until the sand's work
/// `k d^2 / 2` equals the weight's `m g d`: `d = 2 m g / k`, twice the static depth, and stays
/// there (quasi-static RFT does not push back).
#[test]
fn a_free_box_released_at_the_surface_sinks_to_twice_the_static_depth() {
    let mut r = run_of(&box_scene(""), &[]);
    run_to(&mut r, 0.3);
    let k = ZETA * 1e6 * 0.01;
    let want = 2.0 * G / k;
    let load = r.sand_load(0);
    assert!(
        (load.depth_m - want).abs() < 5e-3 * want,
        "{} vs {want}",
        load.depth_m
    );
    let b = r.books();
    assert!(b.residual_j.abs() < 5e-3 * b.energy_in_j, "{b:?}");
}

/// A sphere (radius 2 cm, 1 kg, no sand) on a massless arm `l = 0.2` m from a pivot about
/// `y`, started at the bottom swinging towards `+x` with the amplitude `theta0 = 0.01` rad (its
/// angular velocity that of the arm, so the joint takes no impulse at the start).
fn pendulum() -> String {
    let (l, theta0, m, r) = (0.2f64, 0.01f64, 1.0f64, 0.02f64);
    let i = 0.4 * m * r * r + m * l * l;
    let w = (2.0 * m * G * l * (1.0 - theta0.cos()) / i).sqrt();
    format!(
        r#"
[[body]]
name = "bob"
shape = "sphere"
radius_m = {r}
segments = 32
mass_kg = {m}
sand = false
position_m = [0, 0, 0.8]
velocity_m_per_s = [{v}, 0, 0]
angular_velocity_rad_per_s = [0, {wy}, 0]

[[joint]]
name = "pivot"
kind = "revolute"
parent = "world"
child = "bob"
anchor_m = [0, 0, 1.0]
axis = [0, 1, 0]

[solver]
dt_flight_s = 2.5e-5
"#,
        v = w * l,
        wy = -w
    )
}

/// The small-angle period `2 pi sqrt(I / (m g l))`, `I = I_c + m l^2` with the sphere mesh's
/// own `I_c` (times the finite-amplitude factor `1 + theta0^2 / 16`), measured over ten swings
/// from the passes through the bottom, within 1e-4; the energy at each pass equals the
/// first's within 1e-6 (symplectic Euler keeps the energy within about `omega dt / 2` inside a
/// swing; from pass to pass it drifts by about `8e-4 dt / s` of the energy per swing, first
/// order in the step: 4e-7 over ten swings at the 2.5e-5 s step here); the books close.
#[test]
fn a_pendulum_keeps_its_period_and_its_energy() {
    let mut r = run_of(&pendulum(), &[]);
    let (l, theta0, m) = (0.2f64, 0.01f64, 1.0);
    let p = &r.world.parts[0];
    let i = p.mass.inertia_about_com_kg_m2[1][1] + m * l * l;
    let want =
        2.0 * std::f64::consts::PI * (i / (m * G * l)).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    // The swing's energy: kinetic plus gravitational above the bottom of the swing.
    let energy = |r: &GeneralRun| {
        let z = state::com(&r.world, &r.world.parts[0]).z;
        state::kinetic_j(&r.world) + m * G * (z - 0.8)
    };
    let mut crossings = Vec::new();
    let mut bottom_energy = Vec::new();
    let (mut t_prev, mut a_prev, mut e_prev) = (0.0, 0.0, energy(&r));
    r.step(r.step_size());
    while crossings.len() < 21 {
        let (a, e) = (r.joint_state(0).0, energy(&r));
        if a_prev != 0.0 && (a_prev > 0.0) != (a > 0.0) {
            // Both at the crossing, linear between the two steps around it.
            let f = a_prev / (a_prev - a);
            crossings.push(t_prev + (r.t_s - t_prev) * f);
            bottom_energy.push(e_prev + (e - e_prev) * f);
        }
        (t_prev, a_prev, e_prev) = (r.t_s, a, e);
        r.step(r.step_size());
        assert!(r.t_s < 30.0, "no swings");
    }
    let period = (crossings[20] - crossings[0]) / 10.0;
    assert!(
        (period - want).abs() < 1e-4 * want,
        "period {period} want {want}"
    );
    let e0 = bottom_energy[0];
    for e in &bottom_energy {
        assert!(
            (e - e0).abs() < 1e-6 * e0.abs(),
            "{} of the energy",
            (e - e0) / e0
        );
    }
    let b = r.books();
    assert!(b.residual_j.abs() < 1e-6 * b.energy_in_j, "{b:?}");
}

/// A wheel on a revolute joint driven at 2.5 rad/s with at most 0.01 N m: it spins up at
/// `tau / I` and then holds the target.
#[test]
fn a_velocity_drive_reaches_its_target() {
    let text = r#"
[[body]]
name = "wheel"
shape = "disk"
radius_m = 0.05
thickness_m = 0.01
mass_kg = 0.5
sand = false
position_m = [0, 0, 1]

[[joint]]
name = "axle"
kind = "revolute"
parent = "world"
child = "wheel"
anchor_m = [0, 0, 1]
axis = [0, 0, 1]

[[drive]]
joint = "axle"
mode = "velocity"
target = 2.5
max_force = 0.01
"#;
    let mut r = run_of(text, &[]);
    let izz = r.world.parts[0].mass.inertia_about_com_kg_m2[2][2];
    let t_reach = 2.5 * izz / 0.01;
    run_to(&mut r, 0.5 * t_reach);
    let (_, w) = r.joint_state(0);
    let want = 0.01 * r.t_s / izz;
    assert!((w - want).abs() < 1e-6 * want, "{w} vs {want}");
    run_to(&mut r, 2.0 * t_reach);
    let (_, w) = r.joint_state(0);
    assert!((w - 2.5).abs() < 1e-9, "{w}");
    let b = r.books();
    let kinetic = 0.5 * izz * 2.5 * 2.5;
    assert!((b.kinetic_j - kinetic).abs() < 1e-6 * kinetic);
    assert!(b.residual_j.abs() < 5e-3 * b.energy_in_j, "{b:?}");
}

/// A cube with a wheel at its centre, no gravity, no sand: a torque drive between them spins
/// them apart (`omega = tau t / I` each way) and the total angular momentum stays zero within
/// 1e-9 of the wheel's.
#[test]
fn a_torque_drive_on_a_free_body_conserves_angular_momentum() {
    let text = r#"
[world]
gravity_m_per_s2 = 0

[[body]]
name = "cube"
size_m = [0.1, 0.1, 0.1]
mass_kg = 1.0
sand = false
position_m = [0, 0, 1]

[[body]]
name = "wheel"
shape = "disk"
radius_m = 0.04
thickness_m = 0.01
mass_kg = 0.2
sand = false
position_m = [0, 0, 1]

[[joint]]
name = "axle"
kind = "revolute"
parent = "cube"
child = "wheel"
anchor_m = [0, 0, 1]
axis = [0, 0, 1]

[[drive]]
joint = "axle"
mode = "torque"
target = 0.01

[solver]
dt_flight_s = 1e-6
"#;
    let mut r = run_of(text, &[]);
    run_to(&mut r, 1.0);
    let l = state::angular_momentum(&r.world);
    let iw = r.world.parts[1].mass.inertia_about_com_kg_m2[2][2];
    let ic = r.world.parts[0].mass.inertia_about_com_kg_m2[2][2];
    let lw = 0.01 * r.t_s;
    assert!(l.length() < 1e-9 * lw, "L = {l:?}");
    let (_, rel) = r.joint_state(0);
    let want = lw / iw + lw / ic;
    assert!((rel - want).abs() < 1e-9 * want, "{rel} vs {want}");
    let b = r.books();
    assert!(b.residual_j.abs() < 1e-6 * b.energy_in_j, "{b:?}");
}
