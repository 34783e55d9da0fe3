//! `[robot]` URDF robots against the same bodies written as `[[body]]`s and against closed
//! forms: a box on sand (free, and on a damped guide), a two-link pendulum's first mode.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::{load_general, parse_general};
use sandhopper_sim::assembly::{GeneralRun, state};
use std::path::Path;

const ZETA: f64 = 2.0;
const G: f64 = 9.81;

/// A scene `scene.toml` beside `robot.urdf` in a fresh directory, loaded and built.
fn robot_run(dir: &Path, urdf: &str, scene: &str) -> GeneralRun {
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    let lg = load_general(&path, &[]).expect("scene");
    GeneralRun::new(&lg).expect("world")
}

fn run_of(text: &str) -> GeneralRun {
    let lg = parse_general(text, Path::new("t.toml"), &[]).expect("scene");
    GeneralRun::new(&lg).expect("world")
}

fn run_to(r: &mut GeneralRun, t_s: f64) {
    while t_s - r.t_s > 1e-12 {
        let dt = r.step_size().min(t_s - r.t_s);
        r.step(dt);
    }
}

/// The box of `general_world.rs` (0.1 x 0.1 x 0.05 m, 1 kg) with the inertia of a uniform
/// box, `m (b^2 + c^2) / 12` and so on.
const INERTIA: [f64; 3] = [
    (0.01 + 0.0025) / 12.0,
    (0.01 + 0.0025) / 12.0,
    (0.01 + 0.01) / 12.0,
];

fn box_link(name: &str) -> String {
    format!(
        r#"  <link name="{name}">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.05"/></geometry></visual>
    <collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
  </link>
"#,
        INERTIA[0], INERTIA[1], INERTIA[2]
    )
}

fn body_box(extra: &str) -> String {
    format!(
        r#"
[medium]
law = "rft"
zeta = {ZETA}

[[body]]
name = "box"
shape = "box"
size_m = [0.1, 0.1, 0.05]
mass_kg = 1.0
center_of_mass_m = [0, 0, 0]
inertia_kg_m2 = [{}, {}, {}]
position_m = [0, 0, 0.025]
{extra}
"#,
        INERTIA[0], INERTIA[1], INERTIA[2]
    )
}

/// One box link on a floating base, released with its face at the surface: the same facets,
/// mass and pose as the `[[body]]` box, so the same run to 1e-9 m; both sink to
/// `d = 2 m g / (zeta 1e6 A)` (the sand's work `k d^2 / 2` equals the weight's `m g d`;
/// quasi-static RFT does not push back), within 0.5 %.
#[test]
fn a_floating_urdf_box_sinks_as_the_same_body() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = format!("<robot name=\"b\">\n{}</robot>\n", box_link("box"));
    let scene = format!(
        "[medium]\nlaw = \"rft\"\nzeta = {ZETA}\n\n[robot]\nurdf = \"robot.urdf\"\nposition_m = [0, 0, 0.025]\n"
    );
    let mut a = robot_run(dir.path(), &urdf, &scene);
    let mut b = run_of(&body_box(""));
    assert_eq!(a.world.parts[0].mesh, b.world.parts[0].mesh);
    run_to(&mut a, 0.3);
    run_to(&mut b, 0.3);
    let (da, db) = (a.sand_load(0).depth_m, b.sand_load(0).depth_m);
    assert!((da - db).abs() < 1e-9, "{da} vs {db}");
    let za = state::com(&a.world, &a.world.parts[0]);
    let zb = state::com(&b.world, &b.world.parts[0]);
    assert!((za - zb).length() < 1e-9, "{za:?} vs {zb:?}");
    let want = 2.0 * G / (ZETA * 1e6 * 0.01);
    assert!((da - want).abs() < 5e-3 * want, "{da} vs {want}");
}

/// The box link on a prismatic guide from a fixed base link (no `<inertial>`: a fixed base
/// needs none) with `dynamics damping = 2000` N s/m: lowered slowly (time constant
/// `c / (zeta 1e6 A) = 0.1 s`), it comes to rest where the sand carries its weight,
/// `z = m g / (zeta 1e6 A)` within 0.5 %, as the same box on a `[[joint]]` guide to 1e-9 m.
#[test]
fn a_guided_urdf_box_settles_at_the_closed_form_depth() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = format!(
        r#"<robot name="guided">
  <link name="base"/>
{}  <joint name="guide" type="prismatic">
    <parent link="base"/><child link="box"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/>
    <dynamics damping="2000"/>
  </joint>
</robot>
"#,
        box_link("box")
    );
    let scene = format!(
        "[medium]\nlaw = \"rft\"\nzeta = {ZETA}\n\n[robot]\nurdf = \"robot.urdf\"\nfixed_base = true\n"
    );
    let mut a = robot_run(dir.path(), &urdf, &scene);
    let mut b = run_of(&body_box(
        r#"
[[joint]]
name = "guide"
kind = "prismatic"
parent = "world"
child = "box"
anchor_m = [0, 0, 0.025]
axis = [0, 0, 1]
limits = [-1, 1]
damping = 2000
"#,
    ));
    run_to(&mut a, 1.0);
    run_to(&mut b, 1.0);
    // Parts: the base (fixed), then the box.
    let (da, db) = (a.sand_load(1).depth_m, b.sand_load(0).depth_m);
    assert!((da - db).abs() < 1e-9, "{da} vs {db}");
    let want = G / (ZETA * 1e6 * 0.01);
    assert!((da - want).abs() < 5e-3 * want, "{da} vs {want}");
    assert!((a.sand_load(1).force_n[2] - G).abs() < 5e-3 * G);
}

/// Two links hanging from a fixed base on two continuous joints about `y`, each a bob of mass
/// `m_i` (inertia `I_i` about its centre) at `c_i` below its joint, the second joint `l1`
/// below the first. For small angles (absolute angles `phi`) the motion is
/// `M phi'' + K phi = 0` with
/// `M = [[I1 + m1 c1^2 + m2 l1^2, m2 l1 c2], [m2 l1 c2, I2 + m2 c2^2]]`,
/// `K = g diag(m1 c1 + m2 l1, m2 c2)`; the first mode `omega^2` is the smaller root of
/// `det(K - omega^2 M) = 0`, its shape `phi2 / phi1 = (K11 - omega^2 M11) / (omega^2 M12)`.
/// Started from rest in that shape (the base turned by `phi1`, the second joint's origin by
/// `phi2 - phi1`: both zero joint positions), the pendulum swings in that mode alone: its
/// period over ten swings is `2 pi / omega` within 1e-4 (amplitude 0.01 rad: the finite-angle
/// shift is of order `phi^2 / 16`), and the energy at each pass through the bottom is the
/// first's within 1e-6 of the swing's energy.
#[test]
fn a_two_link_urdf_pendulum_swings_in_its_first_mode() {
    let (m1, c1, i1, l1) = (1.0f64, 0.2f64, 2e-4f64, 0.2f64);
    let (m2, c2, i2) = (0.5f64, 0.15f64, 1e-4f64);
    let mm = [
        [i1 + m1 * c1 * c1 + m2 * l1 * l1, m2 * l1 * c2],
        [m2 * l1 * c2, i2 + m2 * c2 * c2],
    ];
    let k = [G * (m1 * c1 + m2 * l1), G * m2 * c2];
    let a = mm[0][0] * mm[1][1] - mm[0][1] * mm[0][1];
    let b = -(k[0] * mm[1][1] + k[1] * mm[0][0]);
    let c = k[0] * k[1];
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let shape = (k[0] - w2 * mm[0][0]) / (w2 * mm[0][1]);
    let amp = 0.01f64;
    let (phi1, phi2) = (amp, amp * shape);
    let want = 2.0 * std::f64::consts::PI / w2.sqrt();
    let urdf = format!(
        r#"<robot name="double">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0 0 -{c1}"/><mass value="{m1}"/>
      <inertia ixx="{i1}" ixy="0" ixz="0" iyy="{i1}" iyz="0" izz="{i1}"/></inertial>
  </link>
  <link name="lower">
    <inertial><origin xyz="0 0 -{c2}"/><mass value="{m2}"/>
      <inertia ixx="{i2}" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{i2}"/></inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 -{l1}" rpy="0 {rel} 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
"#,
        rel = phi2 - phi1
    );
    let scene = format!(
        "[robot]\nurdf = \"robot.urdf\"\nfixed_base = true\nposition_m = [0, 0, 1]\nrotation_deg = [0, {}, 0]\n\n[solver]\ndt_flight_s = 2.5e-5\n",
        phi1.to_degrees()
    );
    let dir = tempfile::tempdir().unwrap();
    let mut r = robot_run(dir.path(), &urdf, &scene);
    assert_eq!(r.world.parts.len(), 3);
    // Energy of the swing: kinetic plus gravitational above the hanging rest.
    let rest = [1.0 - c1, 1.0 - l1 - c2];
    let masses = [m1, m2];
    let energy = |r: &GeneralRun| {
        let pot: f64 = (0..2)
            .map(|k| masses[k] * G * (state::com(&r.world, &r.world.parts[k + 1]).z - rest[k]))
            .sum();
        state::kinetic_j(&r.world) + pot
    };
    let x_upper = |r: &GeneralRun| state::com(&r.world, &r.world.parts[1]).x;
    let e_start = energy(&r);
    let mut crossings = Vec::new();
    let mut bottom = Vec::new();
    let (mut t_prev, mut x_prev, mut e_prev) = (r.t_s, x_upper(&r), e_start);
    while crossings.len() < 21 {
        r.step(r.step_size());
        let (x, e) = (x_upper(&r), energy(&r));
        if (x_prev > 0.0) != (x > 0.0) {
            let f = x_prev / (x_prev - x);
            crossings.push(t_prev + (r.t_s - t_prev) * f);
            bottom.push(e_prev + (e - e_prev) * f);
        }
        (t_prev, x_prev, e_prev) = (r.t_s, x, e);
        assert!(r.t_s < 30.0, "no swings");
    }
    let period = (crossings[20] - crossings[0]) / 10.0;
    assert!(
        (period - want).abs() < 1e-4 * want,
        "period {period} want {want}"
    );
    // Pass to pass (symplectic Euler keeps the energy within about `omega dt / 2` inside a
    // swing, so passes are compared with passes, as in `general_world.rs`).
    let e0 = bottom[0];
    assert!((e0 - e_start).abs() < 1e-3 * e_start, "{e0} vs {e_start}");
    for e in &bottom {
        assert!(
            (e - e0).abs() < 1e-6 * e0,
            "{} of the swing's energy",
            (e - e0) / e0
        );
    }
}

/// `cube_hopper_urdf.toml` is `cube_hopper.toml` read from a URDF: the same cube mesh, masses,
/// inertias (the wheel's of the 32-gon prism, written by `tools/make_robots.py`) and drive,
/// the wheel's frame turned (its axis `y` in the link frame instead of the disk's `z`
/// turned onto `y`): the mass properties agree to 1e-16 relative, not to the bit. The tip
/// over an edge through the sand amplifies round-off: the cube's mass changed by 1e-15
/// relative in `cube_hopper.toml` alone moves its final position by 1.1e-8 m (measured
/// 2026-12-22), and the edge-on rule of the sand laws (a face within 1e-12 of edge-on is
/// loaded when it faces down: docs/physics/edge-on.md) is one more switch that round-off can
/// flip as the cube rocks on its edge. The runs agree within 1e-5 m of the cube's 0.1 m
/// travel (1e-4 of it; 1.3e-6 m measured), its
/// turn within 1e-4 rad (`1 - |q . q'| < 1e-9`), the wheel's angle and the drive's work within
/// 1e-5 relative.
#[test]
fn the_urdf_cube_hopper_is_the_cube_hopper() {
    use sandhopper_sim::assembly::{GeneralOptions, run_general};
    let run = |name: &str| {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes")
            .join(name);
        let lg = load_general(&path, &[]).expect("scene");
        run_general(&lg, GeneralOptions::default()).expect("run")
    };
    let (a, b) = (run("cube_hopper_urdf.toml"), run("cube_hopper.toml"));
    let (ca, cb) = (&a.summary.bodies["cube"], &b.summary.bodies["cube"]);
    for k in 0..3 {
        assert!(
            (ca.position_m[k] - cb.position_m[k]).abs() < 1e-5,
            "{:?} vs {:?}",
            ca.position_m,
            cb.position_m
        );
    }
    // The same turn (q and -q alike).
    let dot: f64 = (0..4)
        .map(|k| ca.rotation_quat[k] * cb.rotation_quat[k])
        .sum();
    assert!(
        1.0 - dot.abs() < 1e-9,
        "{:?} vs {:?}",
        ca.rotation_quat,
        cb.rotation_quat
    );
    let (ja, jb) = (&a.summary.joints["axle"], &b.summary.joints["axle"]);
    assert!(
        (ja.position - jb.position).abs() < 1e-5 * jb.position.abs().max(1.0),
        "{} vs {}",
        ja.position,
        jb.position
    );
    let (ea, eb) = (a.summary.energy.drive_in_j, b.summary.energy.drive_in_j);
    assert!(eb > 0.0 && (ea - eb).abs() < 1e-5 * eb, "{ea} vs {eb}");
    // And it tips over as the original does: one side length along -x.
    assert!((ca.position_m[0] + 0.1).abs() < 0.02, "{:?}", ca.position_m);
}
