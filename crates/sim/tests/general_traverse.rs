//! Hop after hop in the general syntax: `scenes/traverse_flat_general.toml` (two `[[body]]`, the
//! prismatic `spring` joint tilted 10 deg with its spring and lock, `[traverse]` naming it) is
//! `scenes/traverse_flat.toml`: the same world through the same stages, so the same hops.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{go, shipped_path};
use sandhopper_scene::scene::{self, load_general};
use sandhopper_sim::assembly::{GeneralOptions, run_general};
use sandhopper_sim::run::hop::HopRecord;

/// The numbers of a hop record, named.
fn numbers(h: &HopRecord) -> Vec<(&'static str, f64)> {
    let mut v = vec![
        ("rise_m", h.rise_m),
        ("distance_m", h.distance_m),
        ("max_sinkage_m", h.max_sinkage_m),
        ("flight_time_s", h.flight_time_s),
        ("energy_in_j", h.energy_in_j),
        ("launch_time_s", h.launch_time_s),
        ("landing_time_s", h.landing_time_s.unwrap_or(f64::NAN)),
    ];
    for k in 0..3 {
        v.push(("launch_m", h.launch_m[k]));
        v.push(("landing_m", h.landing_m[k]));
        v.push(("landing_spot_m", h.landing_spot_m[k]));
    }
    v
}

/// Every hop record of the general-syntax traverse equals the hopper scene's to 1e-9 relative
/// (of the larger of the value and the record's scale: a coordinate near 0 is compared with the
/// hop's length): the general scene lowers to the same `[stepper]`, `[body]`, `[hopper]` and
/// `[traverse]`, its launch tilt `rotation_deg` `[0, 10, 0]` to `hopper.launch_tilt_deg = 10`,
/// and the body's position is the one whose distance along the axis plus `rest` is the
/// natural length 0.08 m to the last bit, so the two runs do the same arithmetic (they agree
/// bit for bit; the tolerance only states the claim).
#[test]
fn the_general_syntax_traverse_hops_as_the_hopper_scene() {
    let ls = scene::load(&shipped_path("traverse_flat.toml"), &[]).unwrap();
    let built_in = go(&ls).summary;
    let lg = load_general(&shipped_path("traverse_flat_general.toml"), &[]).unwrap();
    let general = run_general(&lg, GeneralOptions::default()).unwrap().summary;
    let hop = general.hop.as_ref().expect("the hopper's summary");
    let (a, b) = (
        built_in.traverse.as_ref().unwrap(),
        hop.traverse.as_ref().unwrap(),
    );
    eprintln!(
        "built-in: {} hops, {} m, stop {:?}; general: {} hops, {} m, stop {:?}",
        a.hops.len(),
        a.total_distance_m,
        built_in.stop_reason,
        b.hops.len(),
        b.total_distance_m,
        hop.stop_reason
    );
    assert_eq!(a.hops.len(), 5, "the scene's five hops");
    assert_eq!(a.hops.len(), b.hops.len());
    assert_eq!(built_in.stop_reason, hop.stop_reason);
    let mut identical = true;
    for (k, (x, y)) in a.hops.iter().zip(&b.hops).enumerate() {
        let scale = x.distance_m.abs().max(x.rise_m.abs());
        for ((name, u), (_, v)) in numbers(x).into_iter().zip(numbers(y)) {
            identical &= u.to_bits() == v.to_bits();
            let tol = 1e-9 * u.abs().max(scale);
            assert!((u - v).abs() <= tol, "hop {k} {name}: {u} vs {v}");
        }
    }
    let d = (a.total_distance_m - b.total_distance_m).abs();
    assert!(d <= 1e-9 * a.total_distance_m, "{d}");
    assert_eq!(built_in.steps, hop.steps, "the same steps");
    eprintln!("hop records bit for bit: {identical}");
    // The general books of the run are the hopper's, and close; the traverse's actuators (the
    // re-arm drive, the attitude actuator) are its drives: each of the 4 re-arms puts back at
    // least the spring's `ks d^2 / 2` less the body's descent `mb g d` (the most its weight
    // gives along the axis).
    let e = &general.energy;
    let h = &hop.energy;
    assert_eq!(e.drive_in_j, h.actuator_in_j.unwrap());
    assert_eq!(e.energy_in_j, h.energy_in_j());
    let (ks, d, mb) = (1025.0, 0.037, 0.074);
    let per_rearm = 0.5 * ks * d * d - mb * 9.81 * d;
    assert!(e.drive_in_j > 4.0 * per_rearm, "{e:?}");
    assert!(e.residual_j.abs() < 5e-3 * e.energy_in_j, "{e:?}");
}

/// `traverse.joint` must name the joint with `lock_at_rest`, and a traverse needs the hopper
/// mechanism: each refused naming its key.
#[test]
fn a_traverse_without_its_hopper_mechanism_is_refused_naming_the_key() {
    let path = shipped_path("traverse_flat_general.toml");
    let err = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let lg = load_general(&path, &sets).unwrap();
        sandhopper_sim::assembly::build_general(&lg)
            .unwrap_err()
            .to_string()
    };
    let e = err(&["traverse.joint=\"hip\""]);
    assert!(e.contains("traverse.joint") && e.contains("spring"), "{e}");
    // The body off the joint's axis is no hopper.
    let e = err(&["body.body.position_m=[0.0, 0.0, 0.043]"]);
    assert!(e.contains("body.body.position_m"), "{e}");
    // A tilt on a vertical guide.
    let e = err(&[
        "body.stepper.locked_axes=\"translation-xy-rotation\"",
        "body.body.locked_axes=\"translation-xy-rotation\"",
    ]);
    assert!(e.contains("body.stepper.locked_axes"), "{e}");
    // Without `traverse.joint` (in a general scene it is required).
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("joint = \"spring\"\nhops", "hops");
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("scene.toml");
    std::fs::write(&p, text).unwrap();
    let lg = load_general(&p, &[]).unwrap();
    let e = sandhopper_sim::assembly::build_general(&lg)
        .unwrap_err()
        .to_string();
    assert!(e.contains("traverse.joint"), "{e}");
    // And a hopper scene has none.
    let e = scene::load(
        &shipped_path("traverse_flat.toml"),
        &["traverse.joint=\"spring\"".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("traverse.joint"), "{e}");
}
