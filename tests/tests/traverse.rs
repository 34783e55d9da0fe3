//! Hop after hop (`[traverse]`) on the shipped `traverse_flat` scene: the books close over the
//! whole traverse, vertical hops go nowhere and repeat, the distance grows with the number of
//! hops, a hop that cannot leave the sand is reported stuck, and bad traverse keys are refused.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::{scene_path, shipped_summary};
use sandhopper_scene::scene;
use sandhopper_sim::run::{StopReason, Summary};

fn run_flat(sets: &[&str]) -> Summary {
    shipped_summary("traverse_flat.toml", sets)
}

/// Every joule put in (the spring's `ks d^2 / 2` at t = 0, then each re-arm drive's and the
/// attitude actuator's positive work) ends up as kinetic or potential energy, in the damper,
/// the locks, the sand or back in the actuators: over the five hops the residual is within
/// 0.5 % of the energy put in. Each re-arm puts in about the spring's `ks d^2 / 2` = 0.70 J
/// less the body's descent `mb g d cos(10 deg)` = 0.026 J (the body is lowered onto the
/// stepper), plus up to a fifth more from the attitude actuator turning the hopper in flight
/// (measured 0 to 0.08 J per hop).
#[test]
fn books_close_over_the_traverse() {
    let s = run_flat(&[]);
    let t = s.traverse.as_ref().expect("traverse summary");
    assert_eq!(s.stop_reason, StopReason::HopsDone);
    assert_eq!(t.hops.len(), 5);
    assert!(!t.stuck);
    let e = &s.energy;
    let e_in = e.energy_in_j();
    let rel = e.residual_j / e_in;
    eprintln!("energy in {e_in} J, residual {} J ({rel:e})", e.residual_j);
    assert!(rel.abs() < 5e-3, "residual {rel:e} of the energy put in");
    let spring = 0.5 * 1025.0 * 0.037f64.powi(2);
    // The first hop's: the spring's, plus what the attitude actuator put in during its flight.
    let h0 = t.hops[0].energy_in_j;
    assert!(h0 >= spring && h0 < 1.05 * spring, "{h0} vs {spring}");
    let lowered = 0.074 * 9.81 * 0.037 * 10f64.to_radians().cos();
    for h in &t.hops[1..] {
        let want = spring - lowered;
        assert!(
            h.energy_in_j > 0.97 * want && h.energy_in_j < 1.2 * want,
            "{} vs {want}",
            h.energy_in_j
        );
    }
    // The hops' energies add up to what the books put in.
    let sum: f64 = t.hops.iter().map(|h| h.energy_in_j).sum();
    assert!((sum - e_in).abs() < 1e-9 * e_in, "{sum} vs {e_in}");
    // Every hop leans 10 deg towards +x: each goes forward, and the traverse stays near its
    // line (the heading controller).
    for h in &t.hops {
        assert!(h.distance_m > 0.05 && h.flight_time_s > 0.2, "{h:?}");
        assert!(h.landing_m[0] > h.launch_m[0], "{h:?}");
    }
    let last = t.hops.last().unwrap();
    assert!(
        last.landing_m[1].abs() < 0.05 * last.landing_m[0],
        "{last:?}"
    );
    let cot = t.cost_of_transport.unwrap();
    let want = e_in / (0.09 * 9.81 * t.total_distance_m);
    assert!((cot - want).abs() < 1e-12 * want);
}

/// With the vertical guide and no tilt nothing pushes sideways: every hop lands where it
/// launched. RFT holds no memory of earlier loading, so once the stepper starts from the
/// depth a landing leaves it at, the hops repeat: from the second on (the first starts 1 mm
/// deep, the others about 9 mm deep, where the sand is stiffer and takes less of the spring's
/// energy) the rises agree within 5 %. They are not equal to round-off because each re-arm
/// starts from a stepper that is not quite at rest (settling is cut at `settle_max_s`, and the
/// resting stepper creeps in this coupling): measured spread 2.8 %.
#[test]
fn vertical_hops_repeat_in_place() {
    let s = run_flat(&[
        "hopper.guide=vertical",
        "hopper.launch_tilt_deg=0",
        "traverse.hops=4",
    ]);
    let t = s.traverse.as_ref().unwrap();
    assert_eq!(t.hops.len(), 4);
    assert_eq!(t.total_distance_m, 0.0);
    assert!(t.cost_of_transport.is_none());
    for h in &t.hops {
        assert_eq!(h.distance_m, 0.0, "{h:?}");
    }
    let rises: Vec<f64> = t.hops.iter().map(|h| h.rise_m).collect();
    eprintln!("rises {rises:?}");
    assert!(rises[1] > rises[0], "{rises:?}");
    let lo = rises[1..].iter().copied().fold(f64::INFINITY, f64::min);
    let hi = rises[1..].iter().copied().fold(0.0, f64::max);
    assert!((hi - lo) / lo < 0.05, "{rises:?}");
}

/// Hops are made one after the other: the first two hops of a four-hop traverse are those of
/// a two-hop traverse, bit for bit, and the distance grows with the number of hops.
#[test]
fn distance_grows_with_the_number_of_hops() {
    let two = run_flat(&["traverse.hops=2"]);
    let four = run_flat(&["traverse.hops=4"]);
    let (t2, t4) = (two.traverse.unwrap(), four.traverse.unwrap());
    assert_eq!(t2.hops[..], t4.hops[..2]);
    assert!(
        t4.total_distance_m > t2.total_distance_m + 0.1,
        "{} vs {}",
        t4.total_distance_m,
        t2.total_distance_m
    );
    let one = run_flat(&["traverse.hops=1"]).traverse.unwrap();
    assert!(t2.total_distance_m > one.total_distance_m);
    // `max_distance_m` stops the traverse after the hop that reaches it.
    let d = run_flat(&[&format!(
        "traverse.max_distance_m={}",
        t2.total_distance_m * 0.99
    )]);
    assert_eq!(d.stop_reason, StopReason::DistanceReached);
    assert_eq!(d.traverse.unwrap().hops.len(), 2);
}

/// A stepper started 3 cm deep cannot pull out: the spring locks, the hopper never leaves the
/// sand, and the traverse stops after that hop, stuck.
#[test]
fn a_hop_that_cannot_leave_the_sand_is_stuck() {
    let s = run_flat(&["stepper.initial_sinkage_m=0.03"]);
    let t = s.traverse.as_ref().unwrap();
    assert_eq!(s.stop_reason, StopReason::Stuck);
    assert!(t.stuck);
    assert_eq!(t.hops.len(), 1);
    assert_eq!(t.hops[0].flight_time_s, 0.0);
    assert!(t.hops[0].landing_time_s.is_none());
}

/// Leaning 30 deg, the hopper lands with so much forward momentum on a foot so far behind its
/// body that it falls over on the first landing: the traverse stops, toppled, with that hop
/// recorded (it flew and landed) and not stuck.
#[test]
fn a_hopper_that_falls_over_is_reported_toppled() {
    let s = run_flat(&["hopper.launch_tilt_deg=30", "traverse.hops=3"]);
    let t = s.traverse.as_ref().unwrap();
    assert_eq!(s.stop_reason, StopReason::Toppled);
    assert!(!t.stuck);
    assert_eq!(t.hops.len(), 1);
    assert!(t.hops[0].flight_time_s > 0.1, "{:?}", t.hops[0]);
    assert!(s.complete);
}

/// Traverse keys are checked like every key: out of range, or the traverse without what it
/// needs, is refused naming the key.
#[test]
fn bad_traverse_keys_are_refused() {
    let path = scene_path("traverse_flat.toml");
    for (set, key) in [
        ("traverse.hops=0", "traverse.hops"),
        ("traverse.rearm_time_s=0", "traverse.rearm_time_s"),
        ("traverse.topple_tilt_deg=0", "traverse.topple_tilt_deg"),
        ("traverse.dt_rest_s=1", "traverse.dt_rest_s"),
        ("stop.at=apex", "stop.at"),
    ] {
        let e = scene::load(&path, &[set.to_string()]).unwrap_err();
        assert!(e.to_string().contains(key), "{set}: {e}");
    }
}
