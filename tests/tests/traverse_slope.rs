//! Hop after hop on a hillside (`scenes/traverse_slope.toml`, 15 deg, the goal heading
//! straight uphill) and on a heightfield too small for the way the hopper goes: the books close
//! over the whole traverse, each landing is found where the hillside is, the hopper climbs as
//! the hillside does, and leaving a heightfield's extent ends the traverse cleanly.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::{run_shipped, shipped_summary};
use sandhopper_sim::run::{StopReason, Summary};

fn run_slope(sets: &[&str]) -> Summary {
    shipped_summary("traverse_slope.toml", sets)
}

/// Up the hillside, as on flat sand: every joule put in is accounted for over the whole
/// traverse (residual within 0.5 % of the energy put in), now with the potential energy the
/// climb stores. Each hop is ballistic between leaving the sand and touching the hillside: from
/// its apex (launch height plus rise) and its landing height, the fall takes
/// `sqrt(2 (z_apex - z_land) / g)`, so the flight time puts the body's height where it left the
/// sand; that must lie between the launch and the launch plus the spring's stroke and the
/// stepper's way out of the sand (an uphill landing found late, under the hillside, or early,
/// above it, would put it outside). And a re-armed hopper at rest sits at the same height above
/// the local surface wherever it is: from launch to launch the body climbs `tan(15 deg)` times
/// its horizontal travel, within the spread of its resting depth and lean (1 cm).
#[test]
fn books_close_and_the_hopper_climbs() {
    let s = run_slope(&[]);
    let t = s.traverse.as_ref().expect("traverse summary");
    assert_eq!(s.stop_reason, StopReason::HopsDone);
    assert_eq!(t.hops.len(), 5);
    assert!(!t.stuck);
    let e = &s.energy;
    let e_in = e.energy_in_j();
    let rel = e.residual_j / e_in;
    eprintln!("energy in {e_in} J, residual {} J ({rel:e})", e.residual_j);
    assert!(rel.abs() < 5e-3, "residual {rel:e} of the energy put in");
    let g = 9.81;
    let stroke = 0.037;
    for h in &t.hops {
        assert!(h.flight_time_s > 0.2, "{h:?}");
        let z_apex = h.launch_m[2] + h.rise_m;
        let fall = (2.0 * (z_apex - h.landing_m[2]) / g).sqrt();
        let ascent = h.flight_time_s - fall;
        let z_leave = z_apex - 0.5 * g * ascent * ascent;
        let up = z_leave - h.launch_m[2];
        assert!(
            up > 0.0 && up < stroke + 2.0 * h.max_sinkage_m,
            "left the sand {up} m above its launch: {h:?}"
        );
    }
    // Launch to launch, both re-armed at rest after a landing (the scene's own start is 15 mm
    // deep, a re-armed hopper about 20 mm).
    let (from, last) = (&t.hops[1], t.hops.last().unwrap());
    let dx = last.launch_m[0] - from.launch_m[0];
    let dz = last.launch_m[2] - from.launch_m[2];
    let want = 15f64.to_radians().tan() * dx;
    eprintln!("climbed {dz} m over {dx} m (hillside: {want} m)");
    assert!(dx > 0.5, "{dx}");
    assert!((dz - want).abs() < 0.01, "{dz} vs {want}");
    // The heading controller keeps it on its line up the hill.
    assert!(last.landing_m[1].abs() < 0.05 * dx, "{last:?}");
}

/// Going down the same hillside with the same hopper it lands on the plate's uphill edge first,
/// which turns the axis further forward: it falls over on the first landing, stopped as
/// `toppled` with that hop recorded, the books still closed.
#[test]
fn downhill_with_the_uphill_lean_topples() {
    let s = run_slope(&["terrain.downhill_azimuth_deg=0", "traverse.hops=3"]);
    let t = s.traverse.as_ref().unwrap();
    assert_eq!(s.stop_reason, StopReason::Toppled);
    assert_eq!(t.hops.len(), 1);
    assert!(t.hops[0].flight_time_s > 0.2, "{:?}", t.hops[0]);
    // It landed downhill of its launch.
    assert!(t.hops[0].landing_m[2] < t.hops[0].launch_m[2]);
    let rel = s.energy.residual_j / s.energy.energy_in_j();
    assert!(rel.abs() < 5e-3, "{rel:e}");
}

/// `scenes/terrain/bumps.csv` covers 0.8 m x 0.8 m around the start; the flat traverse's hops
/// go further than 0.4 m along `+x`. Once a body's bounding box leaves the grid the surface under
/// it is unknown: the traverse stops there, `left the terrain`, a complete result (no error),
/// with the hops before it recorded and the books closed.
#[test]
fn leaving_the_heightfield_stops_the_traverse_cleanly() {
    let r = run_shipped(
        "traverse_flat.toml",
        &[
            "terrain.heightfield_file=terrain/bumps.csv",
            "terrain.cell_size_m=0.02",
            "traverse.hops=10",
        ],
    );
    assert!(r.error.is_none(), "{:?}", r.error);
    let s = r.summary;
    assert_eq!(s.stop_reason, StopReason::LeftTerrain);
    assert!(s.complete);
    let t = s.traverse.as_ref().unwrap();
    assert!(!t.hops.is_empty() && t.hops.len() < 10, "{}", t.hops.len());
    // The body's box (half-size 0.05 m) reached the grid's edge at x = 0.4 m.
    assert!(t.total_distance_m > 0.3, "{}", t.total_distance_m);
    let rel = s.energy.residual_j / s.energy.energy_in_j();
    assert!(rel.abs() < 5e-3, "{rel:e}");
}
