//! A generated stepper written by `write_obj` (what `sandhopper mesh` does) and loaded back as
//! `shape = "mesh"` runs the same hop; an open sheet is refused with a pointer to
//! `open_surface = "thin-shell"`, and accepted with it.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::mesh_io::write_obj;
use sandhopper_scene::scene;
use sandhopper_sim::run::{self, RunOptions, Summary};
use sandhopper_sim::world;
use std::path::Path;

const HOPPER: &str = r#"
[scene]
name = "shape_export"
[medium]
law = "rft"
[body]
mass_kg = 0.074
[stepper]
mass_kg = 0.016
initial_sinkage_m = 0.001
[hopper]
spring_stiffness_n_per_m = 1025.0
damping_n_s_per_m = 0.87
precompression_m = 0.037
natural_length_m = 0.08
"#;

fn run_scene(text: &str, path: &Path, sets: &[String]) -> Summary {
    let ls = scene::parse(text, path, sets).unwrap();
    let r = run::run(&ls, RunOptions::default()).unwrap();
    assert!(r.error.is_none() && r.summary.complete, "{:?}", r.summary);
    r.summary
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn exported_mesh_runs_the_same_hop() {
    let dir = tempfile::tempdir().unwrap();
    let scene_path = dir.path().join("hop.toml");
    for (shape, slope) in [("cone", "90"), ("shell", "60"), ("prongs", "90")] {
        let sets = vec![
            format!("stepper.shape={shape}"),
            format!("stepper.slope_deg={slope}"),
        ];
        let ls = scene::parse(HOPPER, &scene_path, &sets).unwrap();
        let (mesh, _, given) = world::stepper_own_mesh(&ls).unwrap();
        assert!(given.is_none());
        let file = format!("{shape}.obj");
        write_obj(&dir.path().join(&file), &mesh).unwrap();
        let a = run_scene(HOPPER, &scene_path, &sets);
        let mut mesh_sets = sets.clone();
        mesh_sets.push("stepper.shape=mesh".into());
        mesh_sets.push(format!("stepper.mesh_file={file}"));
        let b = run_scene(HOPPER, &scene_path, &mesh_sets);
        let worst = [
            rel(a.max_body_rise_m, b.max_body_rise_m),
            rel(a.max_sinkage_m, b.max_sinkage_m),
            (a.horizontal_displacement_m - b.horizontal_displacement_m).abs() / a.max_body_rise_m,
            rel(a.end_time_s, b.end_time_s),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        eprintln!(
            "{shape} at slope {slope}: rise {} m (shape) vs {} m (exported mesh), largest relative difference {worst:e}, steps {} vs {}",
            a.max_body_rise_m, b.max_body_rise_m, a.steps, b.steps
        );
        assert!(worst <= 1e-9 && a.steps == b.steps, "{a:?}\n{b:?}");
    }
}

/// A flat 60 x 40 mm sheet, one-sided, 4 x 4 squares.
fn write_sheet(path: &Path) {
    let (a, b, n) = (0.06, 0.04, 4usize);
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                a * i as f64 / n as f64 - a / 2.0,
                b * j as f64 / n as f64 - b / 2.0,
            );
            s.push_str(&format!("v {x:?} {y:?} 0.0\n"));
        }
    }
    let id = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            s.push_str(&format!(
                "f {} {} {}\n",
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1)
            ));
            s.push_str(&format!(
                "f {} {} {}\n",
                id(i, j),
                id(i + 1, j + 1),
                id(i, j + 1)
            ));
        }
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn open_sheet_is_refused_then_thickened_on_request() {
    let dir = tempfile::tempdir().unwrap();
    let scene_path = dir.path().join("hop.toml");
    write_sheet(&dir.path().join("sheet.obj"));
    let mut sets = vec![
        "stepper.shape=mesh".to_string(),
        "stepper.mesh_file=sheet.obj".to_string(),
    ];
    let ls = scene::parse(HOPPER, &scene_path, &sets).unwrap();
    let msg = world::build(&ls).unwrap_err().to_string();
    assert!(
        msg.contains("bounds no solid") && msg.contains("stepper.open_surface = \"thin-shell\""),
        "{msg}"
    );
    sets.push("stepper.open_surface=thin-shell".into());
    sets.push("stepper.shell_thickness_m=0.003".into());
    let ls = scene::parse(HOPPER, &scene_path, &sets).unwrap();
    let (w, notes) = world::build(&ls).unwrap();
    assert!(notes.iter().any(|n| n.contains("thickened")), "{notes:?}");
    // The shell is the 60 x 40 x 3 mm box: its inertia at 16 g, about its centre.
    let m = 0.016;
    let want = [
        m * (0.04f64.powi(2) + 0.003f64.powi(2)) / 12.0,
        m * (0.06f64.powi(2) + 0.003f64.powi(2)) / 12.0,
        m * (0.06f64.powi(2) + 0.04f64.powi(2)) / 12.0,
    ];
    let st = &w.bodies[0];
    for k in 0..3 {
        assert!(
            rel(st.inertia_kg_m2[k][k], want[k]) < 1e-9,
            "{:?} vs {want:?}",
            st.inertia_kg_m2
        );
        assert!(st.local_com_m[k].abs() < 1e-12);
    }
    // Both sides feel the sand: the shell hops like the plate of the same size.
    let a = run_scene(HOPPER, &scene_path, &sets);
    let plate = run_scene(
        HOPPER,
        &scene_path,
        &[
            "stepper.height_m=0.06".into(),
            "stepper.width_m=0.04".into(),
            "stepper.thickness_m=0.003".into(),
        ],
    );
    let d = rel(a.max_body_rise_m, plate.max_body_rise_m);
    eprintln!(
        "thin shell of a 60 x 40 mm sheet: rise {} m, plate 60 x 40 x 3 mm: {} m ({d:e})",
        a.max_body_rise_m, plate.max_body_rise_m
    );
    assert!(d < 1e-9, "{a:?}\n{plate:?}");
}
