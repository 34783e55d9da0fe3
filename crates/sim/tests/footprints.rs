//! Footprints that persist (`terrain.footprints`, docs/physics/terrain.md section 5), on the
//! shipped traverses:
//!
//! * with footprints on, a traverse's first hop (nothing dug yet) is the plane's run: bit for
//!   bit on the flat bed (the carried grid of one height is that plane), within 1e-6 relative on
//!   the hillside (the grid samples the plane at its nodes; a plane is bilinear);
//! * a vertical hop's crater is as deep as the stepper sank (within the press tolerance and the
//!   tilt across a cell), its floor is the stepper's bottom, the rim stands outside the plate,
//!   and the grid's volume is unchanged (the displaced sand is all in the rim);
//! * the next hop starts in the crater (the stepper's bottom on the new surface) and, with no
//!   sand above its foot to hold the launch, sinks deeper and rises less than from the
//!   undisturbed bed.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::{go, shipped_path};
use sandhopper_scene::scene::{self, LoadedScene};
use sandhopper_sim::coupling::lowest_z;
use sandhopper_sim::run::crater::Footprints;
use sandhopper_sim::run::traverse::Traverse;
use sandhopper_sim::run::{Run, RunOptions, RunResult, StopReason, coupling_of, run};
use sandhopper_sim::world;
use std::ops::ControlFlow;

fn load(name: &str, sets: &[&str]) -> LoadedScene {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scene::load(&shipped_path(name), &sets).unwrap()
}

/// Footprints on a small grid (a half-metre square of 5 mm cells).
const ON: [&str; 3] = [
    "terrain.footprints=true",
    "terrain.footprint_half_size_m=0.5",
    "terrain.footprint_cell_m=0.005",
];

fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(extra).copied().collect()
}

/// One hop of `traverse_flat`: footprints on are the flat bed bit for bit (the crater is dug
/// when the hop is recorded, after everything the hop reports).
#[test]
fn first_hop_on_the_flat_bed_is_the_plane_bit_for_bit() {
    let off = go(&load("traverse_flat.toml", &["traverse.hops=1"]));
    let on = go(&load(
        "traverse_flat.toml",
        &with(&ON, &["traverse.hops=1"]),
    ));
    assert_eq!(on.history, off.history);
    let mut s = on.summary.clone();
    let t = s.traverse.as_mut().unwrap();
    assert!(t.hops[0].crater_depth_m.unwrap() > 0.0);
    t.hops[0].crater_depth_m = None;
    assert_eq!(s, off.summary);
}

/// One hop of `traverse_slope` (15 deg hillside): footprints on carry the hillside as a grid of
/// its heights, the same run within 1e-6 relative.
#[test]
fn first_hop_on_the_hillside_is_the_plane_within_1e6() {
    let off = go(&load("traverse_slope.toml", &["traverse.hops=1"]));
    let on = go(&load(
        "traverse_slope.toml",
        &with(&ON, &["traverse.hops=1"]),
    ));
    let (a, b) = (&off.summary, &on.summary);
    assert_eq!(a.stop_reason, b.stop_reason);
    let (ha, hb) = (
        &a.traverse.as_ref().unwrap().hops[0],
        &b.traverse.as_ref().unwrap().hops[0],
    );
    let close = |x: f64, y: f64, scale: f64, what: &str| {
        let e = (x - y).abs() / scale;
        assert!(e < 1e-6, "{what}: {x} vs {y} ({e:.2e})");
        e
    };
    let mut worst = 0.0f64;
    worst = worst.max(close(ha.rise_m, hb.rise_m, ha.rise_m, "rise"));
    worst = worst.max(close(
        ha.distance_m,
        hb.distance_m,
        ha.distance_m,
        "distance",
    ));
    worst = worst.max(close(
        ha.max_sinkage_m,
        hb.max_sinkage_m,
        ha.max_sinkage_m,
        "sinkage",
    ));
    // The run ends when the settled hopper is found at rest: a threshold crossing, which a
    // round-off difference may move by a step of the rest phase, but not by more.
    let dt_rest = load("traverse_slope.toml", &[])
        .scene
        .traverse
        .as_ref()
        .unwrap()
        .dt_rest_s;
    let dt_end = (a.end_time_s - b.end_time_s).abs();
    assert!(
        dt_end <= dt_rest + 1e-12,
        "end time: {} vs {}",
        a.end_time_s,
        b.end_time_s
    );
    // Along the history to touchdown (after it, the resting hopper's creep amplifies round-off
    // to about 1e-6 of the rise along its settling, which the hop's numbers above absorb).
    let touchdown = ha.landing_time_s.unwrap();
    let mut worst_path = 0.0f64;
    for (r, s) in off.history.iter().zip(&on.history) {
        if r.t_s > touchdown {
            break;
        }
        for k in 0..3 {
            let e = (r.body_com_m[k] - s.body_com_m[k]).abs() / ha.rise_m;
            worst_path = worst_path.max(e);
        }
        let e = (r.stepper_depth_m - s.stepper_depth_m).abs() / ha.rise_m;
        worst_path = worst_path.max(e);
    }
    // The tolerance for a heightfield standing for a plane: 1e-6 relative.
    assert!(worst_path < 1e-6, "{worst_path:.2e}");
    eprintln!("hillside vs its carried grid, path to touchdown: {worst_path:.3e}");
    eprintln!("hillside vs its carried grid, first hop: largest relative difference {worst:.3e}");
    assert!(hb.crater_depth_m.unwrap() > 0.0);
}

/// Vertical hops (no lean) on the flat bed, footprints on: after each hop, the crater.
#[test]
fn a_vertical_hop_digs_its_crater_and_the_next_starts_in_it() {
    let ls = load(
        "traverse_flat.toml",
        &with(&ON, &["traverse.hops=2", "hopper.launch_tilt_deg=0"]),
    );
    let (w, _) = world::build(&ls).unwrap();
    let c = w.inputs.footprints.as_ref().unwrap().grid.cell_m();
    let start: Vec<f64> = w
        .inputs
        .footprints
        .as_ref()
        .unwrap()
        .grid
        .heights_m()
        .to_vec();
    let z0 = ls.scene.medium.surface_z_m;
    let coupling = coupling_of(&w);
    let mut opts = RunOptions::default();
    let mut r = Run::start(w, coupling, &mut opts).unwrap();
    let mut checked = 0;
    let reason = loop {
        if let ControlFlow::Break(why) = r.advance(None) {
            break why;
        }
        let fp = r.plugin::<Footprints>().unwrap();
        if fp.dug == checked {
            continue;
        }
        checked = fp.dug;
        let hop = *r.plugin::<Traverse>().unwrap().hops.last().unwrap();
        let field = fp.field();
        let [nx, ny] = field.nodes();
        let o = field.origin_m();
        // Volume: the grid's heights sum to what they did at the start (round-off).
        let (mut net, mut removed) = (0.0f64, 0.0f64);
        for (h, h0) in field.heights_m().iter().zip(&start) {
            net += h - h0;
            removed += (h0 - h).max(0.0);
        }
        assert!(removed > 0.0);
        assert!(net.abs() < 1e-10 * removed, "net {net} of {removed}");
        // The crater is as deep as the stepper went (its deepest vertex below the surface the
        // hop started from), to within the press tolerance and a 1 deg tilt across a cell.
        let depth = hop.crater_depth_m.unwrap();
        let bound = 1e-6 + c * 1f64.to_radians().tan();
        assert!(
            (depth - hop.max_sinkage_m).abs() < bound,
            "hop {checked}: crater {depth} m, sinkage {} m",
            hop.max_sinkage_m
        );
        // The stepper rests on the crater's floor: the new surface under its centre is its
        // bottom (it has not moved since it was pressed, within the press tolerance).
        let b = &r.w.bodies[0];
        let rb = r.w.phys.bodies.get(b.handle).unwrap();
        let com = rb.position() * rapier3d_f64::glamx::DVec3::from(b.local_com_m);
        let floor = r.w.inputs.terrain.height_m(com.x, com.y);
        let bottom = lowest_z(rb, b);
        assert!(
            (floor - bottom).abs() < 1e-5,
            "hop {checked}: floor {floor}, stepper bottom {bottom}"
        );
        // Outside the plate (more than a cell beyond its 6 x 8 cm outline, about its centre)
        // nothing was lowered below the first surface; just beyond it the rim stands above.
        let mut rim_max = f64::NEG_INFINITY;
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (o[0] + i as f64 * c - com.x, o[1] + j as f64 * c - com.y);
                let out = x.abs() > 0.03 + 1.01 * c || y.abs() > 0.04 + 1.01 * c;
                if out && checked == 1 {
                    assert!(field.node_m(i, j) >= z0, "lowered at ({x}, {y})");
                }
                if out && x.abs() < 0.03 + 3.0 * c && y.abs() < 0.04 + 3.0 * c {
                    rim_max = rim_max.max(field.node_m(i, j) - z0);
                }
            }
        }
        assert!(
            rim_max > 0.2 * depth,
            "rim {rim_max} m by a crater {depth} m deep"
        );
    };
    assert_eq!(reason, StopReason::HopsDone);
    assert_eq!(checked, 2);
}

/// Two vertical hops, footprints off and on: the first is the same; the second, launched from
/// the crater (no sand above the foot: the launch's push meets no resistance until the foot has
/// sunk anew), goes deeper in absolute terms and rises less.
#[test]
fn a_hop_from_its_crater_sinks_deeper_and_rises_less() {
    let sets = ["traverse.hops=2", "hopper.launch_tilt_deg=0"];
    let off = go(&load("traverse_flat.toml", &sets));
    let on = go(&load("traverse_flat.toml", &with(&ON, &sets)));
    let hops = |r: &RunResult| r.summary.traverse.as_ref().unwrap().hops.clone();
    let (a, b) = (hops(&off), hops(&on));
    assert_eq!(a[0].rise_m, b[0].rise_m);
    assert!(
        b[1].rise_m < a[1].rise_m,
        "{} vs {}",
        b[1].rise_m,
        a[1].rise_m
    );
    // Absolute depth: the flat bed's surface is at 0; with the crater the second hop's
    // sinkage is counted from the crater floor, one crater depth lower.
    let crater = b[0].crater_depth_m.unwrap();
    assert!(b[1].max_sinkage_m + crater > a[1].max_sinkage_m);
}

/// A viewer is told the surface at the start and after each hop's crater (as an update, so it
/// draws it on the timeline), and the last surface has the crater and its rim.
#[test]
fn the_recorder_gets_the_surface_after_each_crater() {
    use sandhopper_sim::recorder::{BodyInfo, Recorder, Snapshot};
    use sandhopper_sim::terrain_mesh::TerrainMesh;
    #[derive(Default)]
    struct Surfaces {
        fixed: usize,
        updates: Vec<TerrainMesh>,
    }
    impl Recorder for Surfaces {
        fn begin(&mut self, _surface_z_m: f64, _bodies: &[BodyInfo]) {}
        fn snapshot(&mut self, _snapshot: &Snapshot<'_>) {}
        fn terrain(&mut self, _mesh: &TerrainMesh) {
            self.fixed += 1;
        }
        fn terrain_update(&mut self, mesh: &TerrainMesh) {
            self.updates.push(mesh.clone());
        }
    }
    let ls = load(
        "traverse_flat.toml",
        &with(&ON, &["traverse.hops=2", "hopper.launch_tilt_deg=0"]),
    );
    let mut rec = Surfaces::default();
    let r = run(
        &ls,
        RunOptions {
            recorder: Some(&mut rec),
            ..RunOptions::default()
        },
    )
    .unwrap();
    assert!(r.error.is_none());
    assert_eq!(rec.fixed, 0);
    assert_eq!(rec.updates.len(), 3);
    let z = |m: &TerrainMesh| {
        m.vertices
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v[2]), b.max(v[2]))
            })
    };
    assert_eq!(z(&rec.updates[0]), (0.0, 0.0));
    let (lo, hi) = z(&rec.updates[2]);
    assert!(lo < -0.005 && hi > 0.002, "{lo} {hi}");
}

/// A traverse that outgrows the carried grid ends cleanly, `left the terrain`, with the hops it
/// made recorded (the 5-hop `traverse_flat` goes about 1.3 m; the grid here is 0.3 m a side).
#[test]
fn a_traverse_that_leaves_the_grid_stops_cleanly() {
    let r = go(&load(
        "traverse_flat.toml",
        &[
            "terrain.footprints=true",
            "terrain.footprint_half_size_m=0.3",
        ],
    ));
    assert_eq!(r.summary.stop_reason, StopReason::LeftTerrain);
    assert!(r.summary.complete);
    let hops = &r.summary.traverse.as_ref().unwrap().hops;
    assert!(!hops.is_empty() && hops.len() < 5, "{} hops", hops.len());
    assert!(hops[0].crater_depth_m.unwrap() > 0.0);
}
