//! The seed paper's hopper written in the general syntax (`scenes/paper_hopper_general.toml`:
//! two `[[body]]`, a prismatic `[[joint]]` with its spring and `lock_at_rest`) is the built-in
//! hopper (`scenes/paper_vertical.toml`): the same world through the same stages, so the same
//! hop. And the general keys it needs (`sinkage_m`, `slope_deg`, `locked_axes`) on their own.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_rises_match, shipped_path};
use sandhopper_scene::scene::load_general;
use sandhopper_sim::assembly::{GeneralOptions, build_general, run_general};

/// At every Table 2 angle and for each of `rft`, `rft3d` and `paper`, the general-syntax
/// hopper rises as high as the built-in one, to 1e-9 relative (the same arithmetic up to the
/// natural length `L = 0.043 + 0.037` m the general scene implies, a round-off from the
/// built-in's 0.08 m).
#[test]
fn the_general_syntax_hopper_rises_as_the_built_in_at_every_table2_angle() {
    assert_rises_match(
        "paper_hopper_general.toml",
        "body.stepper.slope_deg",
        1e-9,
        |p| assert!(p.same_steps),
    );
}

/// The general-syntax hopper's report names its parts: the body's centre of mass rose (to its
/// highest sampled state, at most the tracker's ballistically refined apex), the joint ends
/// locked at its rest (the spring's precompression).
#[test]
fn the_general_hopper_reports_its_parts_and_its_locked_joint() {
    let lg = load_general(&shipped_path("paper_hopper_general.toml"), &[]).unwrap();
    let r = run_general(&lg, GeneralOptions::default()).unwrap();
    let s = &r.summary;
    let hop = s.hop.as_ref().unwrap();
    let body = &s.bodies["body"];
    assert!(body.max_rise_m > 0.0 && body.max_rise_m <= hop.max_body_rise_m + 1e-12);
    assert!((body.max_rise_m - hop.max_body_rise_m).abs() < 1e-3 * hop.max_body_rise_m);
    let j = &s.joints["spring"];
    // Locked within one contact step's travel of its rest, 0.037 m.
    assert!((j.position - 0.037).abs() < 1e-4, "{j:?}");
    assert!(j.velocity.abs() < 1e-9, "{j:?}");
    // The hopper's books close.
    let e = &hop.energy;
    assert!(e.residual_j.abs() < 5e-3 * e.energy_in_j(), "{e:?}");
}

/// `sinkage_m` places a body's deepest vertex that far below the flat surface, and moves the
/// body jointed to it by the same amount; `slope_deg` turns a plate about its `y` axis: a
/// plate `w` long and `t` thick at 45 deg spans `(w + t) / sqrt 2` vertically.
#[test]
fn sinkage_places_the_deepest_vertex_and_carries_the_jointed_body() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"
[medium]
law = "rft"
[[body]]
name = "plate"
shape = "plate"
mass_kg = 0.016
width_m = 0.08
height_m = 0.06
thickness_m = 0.004
slope_deg = 45.0
sinkage_m = 0.002
position_m = [0.0, 0.0, 0.5]
[[body]]
name = "box"
mass_kg = 0.1
position_m = [0.0, 0.0, 0.6]
[[joint]]
name = "j"
kind = "fixed"
parent = "plate"
child = "box"
anchor_m = [0.0, 0.0, 0.55]
[stop]
t_max_s = 0.01
"#;
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let lg = load_general(&path, &[]).unwrap();
    let gw = build_general(&lg).unwrap();
    let pose = |k: usize| {
        *gw.world
            .phys
            .bodies
            .get(gw.parts[k].handle)
            .unwrap()
            .position()
    };
    let (p0, p1) = (pose(0), pose(1));
    let zs: Vec<f64> = gw.parts[0]
        .mesh
        .vertices
        .iter()
        .map(|v| (p0 * rapier3d_f64::glamx::DVec3::from_array(*v)).z)
        .collect();
    let lo = zs.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert!((lo + 0.002).abs() < 1e-15, "deepest vertex at {lo}");
    // The plate's height (0.06 m, along x) and thickness turned by 45 deg about y.
    let span = (0.06 + 0.004) / 2f64.sqrt();
    assert!((hi - lo - span).abs() < 1e-12, "span {} vs {span}", hi - lo);
    // The box moved with it: 0.1 m above the plate's origin, as in the scene.
    let dz = p1.translation.z - p0.translation.z;
    assert!((dz - 0.1).abs() < 1e-12, "{dz}");
}

/// `locked_axes = "translation-xy-rotation"` holds a body on its vertical line with its
/// orientation: a tilted box falling into the sand, which pushes a free one sideways and turns
/// it, moves along `z` only.
#[test]
fn a_guided_body_moves_along_z_only() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"
[medium]
law = "rft"
[[body]]
name = "box"
mass_kg = 0.5
size_m = [0.05, 0.05, 0.05]
position_m = [0.0, 0.0, 0.05]
rotation_deg = [0.0, 30.0, 0.0]
velocity_m_per_s = [0.0, 0.0, -0.5]
locked_axes = "translation-xy-rotation"
[stop]
t_max_s = 0.1
"#;
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let free = load_general(&path, &["body.box.locked_axes=\"none\"".into()]).unwrap();
    let free = run_general(&free, GeneralOptions::default()).unwrap();
    let q0 = rapier3d_f64::glamx::DQuat::from_rotation_y(30f64.to_radians());
    let turn = |b: &sandhopper_sim::assembly::report::BodyReport| {
        rapier3d_f64::glamx::DQuat::from_array(b.rotation_quat).angle_between(q0)
    };
    let b = &free.summary.bodies["box"];
    // Free, the tilted box is turned by the sand (its lower edge meets it first).
    assert!(turn(b) > 1e-2, "{b:?}");
    let lg = load_general(&path, &[]).unwrap();
    let r = run_general(&lg, GeneralOptions::default()).unwrap();
    let b = &r.summary.bodies["box"];
    assert!(
        b.position_m[0].abs() < 1e-12 && b.position_m[1].abs() < 1e-12,
        "{b:?}"
    );
    assert!(turn(b) < 1e-12, "{b:?}");
    assert!(b.max_sinkage_m > 0.0, "{b:?}");
}

/// A spring lock where the hopper mechanism is not (a third body) with `stop.at = "apex"`
/// (the hop tracker's: the lock on any other prismatic joint runs to `time` or `settle`,
/// `crates/sim/tests/joint_lock.rs`) is refused, naming the key.
#[test]
fn a_spring_lock_outside_the_hopper_mechanism_is_refused() {
    let extra = r#"
[[body]]
name = "third"
mass_kg = 0.01
position_m = [0.0, 0.0, 0.5]
"#;
    let text = std::fs::read_to_string(shipped_path("paper_hopper_general.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, format!("{text}{extra}")).unwrap();
    let lg = load_general(&path, &[]).unwrap();
    let e = build_general(&lg).unwrap_err().to_string();
    assert!(e.contains("joint.spring.lock_at_rest"), "{e}");
    // And on a revolute joint, by the scene's checks.
    let e = load_general(
        &shipped_path("paper_hopper_general.toml"),
        &["joint.spring.kind=\"revolute\"".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("lock_at_rest"), "{e}");
}

/// Stepped from outside (`GeneralRun::step`, as a controller does), the general-syntax hopper
/// locks its spring at `rest` with no relative velocity left, and its books close (the lock's
/// loss, `mu v_rel^2 / 2`, booked as the mechanism's work).
#[test]
fn stepped_from_outside_the_general_hopper_locks_and_its_books_close() {
    let lg = load_general(&shipped_path("paper_hopper_general.toml"), &[]).unwrap();
    let mut r = sandhopper_sim::assembly::GeneralRun::new(&lg).unwrap();
    let z = r.columns().iter().position(|c| c == "body.z_m").unwrap();
    let z0 = r.row()[z];
    while r.t_s < 0.1 {
        let dt = r.step_size();
        r.step(dt);
    }
    let (x, v) = r.joint_state(0);
    assert!((x - 0.037).abs() < 1e-4, "{x}");
    assert!(v.abs() < 1e-9, "{v}");
    let e = r.books();
    assert!(e.residual_j.abs() < 5e-3 * e.energy_in_j, "{e:?}");
    // Flying: the body rose well above its start.
    assert!(r.row()[z] > z0 + 0.05, "{} from {z0}", r.row()[z]);
}
