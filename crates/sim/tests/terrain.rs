//! Whole runs on terrain (docs/physics/terrain.md):
//!
//! * the flat defaults of `[terrain]` (slope 0 at any azimuth) and a constant heightfield give
//!   today's flat-bed run bit for bit (history and summary);
//! * a heightfield sampling the hillside of `slope_deg` at its nodes gives the hillside's run
//!   within 1e-6 relative (a plane is bilinear: only round-off differs);
//! * the initial sinkage is measured vertically below the local surface.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::{go, shipped};
use sandhopper_rft::terrain::Plane;
use sandhopper_scene::scene::LoadedScene;
use std::path::Path;

fn load(text: &str, dir: &Path) -> LoadedScene {
    common::load_text(text, dir, &[])
}

/// The heights of `plane` minus `surface_z_m` at the nodes of an `n x n` grid of cell `c`
/// centred on the origin, as CSV (shortest round-trip decimal form of each number).
fn plane_csv(plane: &Plane, surface_z_m: f64, n: usize, c: f64) -> String {
    let o = -0.5 * (n - 1) as f64 * c;
    (0..n)
        .map(|j| {
            (0..n)
                .map(|i| {
                    let (x, y) = (o + i as f64 * c, o + j as f64 * c);
                    format!("{:?}", plane.height_m(x, y) - surface_z_m)
                })
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `oblique_hop` (free, tilted launch, to its apex) with a flat `[terrain]` written out:
/// slope 0 at an azimuth, and a constant heightfield of zeros, both give the run of the scene
/// without the section, bit for bit.
#[test]
fn flat_terrain_is_todays_bed_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let base = shipped("oblique_hop.toml");
    let want = go(&load(&base, dir.path()));
    let sloped0 = format!("{base}\n[terrain]\nslope_deg = 0.0\ndownhill_azimuth_deg = 37.0\n");
    let got = go(&load(&sloped0, dir.path()));
    assert_eq!(got.history, want.history);
    assert_eq!(got.summary, want.summary);
    let zeros = vec![vec!["0.0"; 31].join(","); 31].join("\n");
    std::fs::write(dir.path().join("flat.csv"), zeros).unwrap();
    let field = format!("{base}\n[terrain]\nheightfield_file = \"flat.csv\"\ncell_size_m = 0.04\n");
    let got = go(&load(&field, dir.path()));
    assert_eq!(got.history, want.history);
    assert_eq!(got.summary, want.summary);
}

/// `slope_hop` (15 deg hillside, plate on it, free, to landing) and the same hillside as a
/// 61 x 61 heightfield of 2 cm cells: the same run within 1e-6 relative in every summary
/// number and along the whole history.
#[test]
fn heightfield_of_the_hillside_is_the_hillside() {
    let dir = tempfile::tempdir().unwrap();
    let hill_text = shipped("slope_hop.toml");
    let hill = go(&load(&hill_text, dir.path()));
    let plane = Plane::hillside(0.0, 15f64.to_radians(), 0.0);
    std::fs::write(
        dir.path().join("hill.csv"),
        plane_csv(&plane, 0.0, 61, 0.02),
    )
    .unwrap();
    let field_text = hill_text.replace(
        "slope_deg = 15.0\ndownhill_azimuth_deg = 0.0\n",
        "heightfield_file = \"hill.csv\"\ncell_size_m = 0.02\n",
    );
    assert_ne!(field_text, hill_text);
    let field = go(&load(&field_text, dir.path()));
    let (a, b) = (&hill.summary, &field.summary);
    assert_eq!(a.stop_reason, b.stop_reason);
    let close = |x: f64, y: f64, what: &str, scale: f64| {
        let e = (x - y).abs() / scale;
        assert!(e < 1e-6, "{what}: {x} vs {y} ({e:.2e} of {scale})");
        e
    };
    let mut worst: f64 = 0.0;
    worst = worst.max(close(
        a.max_body_rise_m,
        b.max_body_rise_m,
        "rise",
        a.max_body_rise_m,
    ));
    worst = worst.max(close(
        a.horizontal_displacement_m,
        b.horizontal_displacement_m,
        "horizontal displacement",
        a.horizontal_displacement_m,
    ));
    worst = worst.max(close(
        a.max_sinkage_m,
        b.max_sinkage_m,
        "sinkage",
        a.max_sinkage_m,
    ));
    worst = worst.max(close(a.end_time_s, b.end_time_s, "end time", a.end_time_s));
    assert_eq!(hill.history.len(), field.history.len());
    let scale_z = a.max_body_rise_m;
    for (r, s) in hill.history.iter().zip(&field.history) {
        for k in 0..3 {
            worst = worst.max(close(r.body_com_m[k], s.body_com_m[k], "body com", scale_z));
        }
        worst = worst.max(close(
            r.stepper_depth_m,
            s.stepper_depth_m,
            "depth",
            scale_z,
        ));
    }
    eprintln!("hillside vs its heightfield: largest relative difference {worst:.3e}");
    // The hop is a real one: it rose and landed downhill (towards +x).
    assert!(a.max_body_rise_m > 0.05, "{a:?}");
    assert!(a.horizontal_displacement_xy_m[0] > 0.0, "{a:?}");
}

/// On the hillside the stepper starts with its deepest vertex `initial_sinkage_m` vertically
/// below the local surface: the history's first depth.
#[test]
fn initial_sinkage_is_below_the_local_surface() {
    let dir = tempfile::tempdir().unwrap();
    let text = shipped("slope_hop.toml").replace(
        "at = \"landing\"\nt_max_s = 3.0",
        "at = \"time\"\nt_max_s = 1e-5",
    );
    let r = go(&load(&text, dir.path()));
    let d0 = r.history[0].stepper_depth_m;
    assert!((d0 - 0.001).abs() < 1e-12, "{d0}");
}
