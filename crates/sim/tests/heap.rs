//! Sand heaped over the stepper (docs/validation/twenty-degrees.md, the seed paper's Fig. 12):
//! a heightfield whose flat top `H` covers the plate's footprint adds `H` of overburden to
//! every facet under it, because depth is vertical under the local surface
//! (docs/physics/terrain.md). With the plate where it is on the flat bed (`initial_sinkage_m`
//! `z0 + H` below the heap's top), the run is the flat-bed run of the plate buried `z0 + H`,
//! shifted up by `H`: the same rise and sinkage to round-off, the plate at the same place as on
//! the flat bed at `z0`, and a different run from that one (the heap is felt).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::{go, load_text};
use sandhopper_sim::run::RunResult;
use std::path::Path;

const Z0_M: f64 = 0.001;
const HEAP_M: f64 = 0.005;
const CELL_M: f64 = 0.001;

/// A heap of `h` with a flat top over `|x| <= hx`, `|y| <= hy`, falling to 0 over `edge` (a
/// cosine), on a `n x n` grid of `CELL_M` centred on the origin (as tools/make_heap.py).
fn heap_csv(h: f64, hx: f64, hy: f64, edge: f64, n: usize) -> String {
    let o = -0.5 * (n - 1) as f64 * CELL_M;
    (0..n)
        .map(|j| {
            (0..n)
                .map(|i| {
                    let (x, y) = (o + i as f64 * CELL_M, o + j as f64 * CELL_M);
                    let d = (x.abs() - hx).max(0.0).hypot((y.abs() - hy).max(0.0));
                    let z = if d >= edge {
                        0.0
                    } else {
                        h * 0.5 * (1.0 + (std::f64::consts::PI * d / edge).cos())
                    };
                    format!("{z:?}")
                })
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn heap_over_the_plate_is_overburden() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml"),
    )
    .unwrap();
    let slope = 20.0f64;
    // The footprint of the 6 cm x 8 cm x 4 mm plate tilted by beta = 70 deg, plus 2 mm.
    let beta = (90.0 - slope).to_radians();
    let hx = 0.03 * beta.cos() + 0.002 * beta.sin() + 0.002;
    std::fs::write(
        dir.path().join("heap.csv"),
        heap_csv(HEAP_M, hx, 0.042, 0.003, 241),
    )
    .unwrap();
    let set = |s: &[String]| {
        let mut v = vec![format!("stepper.slope_deg={slope}")];
        v.extend_from_slice(s);
        v
    };
    let deep = format!("stepper.initial_sinkage_m={}", Z0_M + HEAP_M);
    let flat = go(&load_text(&base, dir.path(), &set(&[])));
    let buried = go(&load_text(
        &base,
        dir.path(),
        &set(std::slice::from_ref(&deep)),
    ));
    let heaped = go(&load_text(
        &base,
        dir.path(),
        &set(&[
            "terrain.heightfield_file=heap.csv".into(),
            format!("terrain.cell_size_m={CELL_M}"),
            deep.clone(),
        ]),
    ));
    // The plate starts where it does on the flat bed, `z0 + H` under the heap's top.
    let (f0, h0) = (&flat.history[0], &heaped.history[0]);
    assert!((h0.stepper_com_m[2] - f0.stepper_com_m[2]).abs() < 1e-12);
    assert!((h0.stepper_depth_m - (Z0_M + HEAP_M)).abs() < 1e-12);
    // The heaped run is the buried run.
    let (a, b) = (&heaped.summary, &buried.summary);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs().max(1e-3);
    assert!(
        close(a.max_body_rise_m, b.max_body_rise_m),
        "{} {}",
        a.max_body_rise_m,
        b.max_body_rise_m
    );
    assert!(close(a.max_sinkage_m, b.max_sinkage_m));
    // And the heap is felt: the first step's sand force on the plate, and the rise, differ
    // from the flat bed's.
    let fz = |r: &RunResult| r.history[1].sand_force_n[2];
    assert!(
        fz(&heaped) > 1.5 * fz(&flat),
        "{} vs {}",
        fz(&heaped),
        fz(&flat)
    );
    assert!(a.max_body_rise_m > flat.summary.max_body_rise_m);
}
