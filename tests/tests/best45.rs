//! The claim of README "Designing a foot", re-run: the shipped foot `scenes/steppers/best45.toml`
//! beats the paper's plate (`scenes/steppers/paper_plate.toml`) in rise at phi = 45 deg by at
//! least 20 % under `rft`, with the same stepper mass and a footprint no larger than the
//! plate's, in both readings of "footprint": the shadow at 45 deg (the sweep metric
//! `footprint_area_m2`) and the foot's own plan (the same at 90 deg).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_e2e::{repo_root, scene_path};
use sandhopper_scene::scene::{self, LoadedScene};
use sandhopper_sim::footprint::stepper_footprint_area_m2;
use sandhopper_sim::run::{RunOptions, run};

/// A stepper file's `[stepper]` keys as `--set stepper.KEY=VALUE` overrides (the file holds
/// `key = value` lines, strings quoted).
fn stepper_sets(name: &str) -> Vec<String> {
    let path = repo_root().join("scenes/steppers").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut in_stepper = false;
    let mut sets = Vec::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            in_stepper = line == "[stepper]";
        } else if in_stepper && !line.is_empty() && !line.starts_with('#') {
            let (k, v) = line.split_once('=').unwrap();
            sets.push(format!(
                "stepper.{}={}",
                k.trim(),
                v.trim().trim_matches('"')
            ));
        }
    }
    assert!(!sets.is_empty(), "{}: no [stepper] keys", path.display());
    sets
}

fn scene_of(stepper: &str, extra: &[&str]) -> LoadedScene {
    let mut sets = stepper_sets(stepper);
    sets.extend(extra.iter().map(|s| s.to_string()));
    scene::load(&scene_path("paper_vertical.toml"), &sets).unwrap()
}

fn rise(ls: &LoadedScene) -> f64 {
    let r = run(ls, RunOptions::default()).unwrap();
    assert!(r.error.is_none(), "{:?}", r.error);
    assert!(r.summary.complete);
    r.summary.max_body_rise_m
}

#[test]
fn best45_beats_the_plate_at_45_deg_within_its_footprint() {
    let at45 = ["stepper.slope_deg=45", "medium.law=rft"];
    let plate = scene_of("paper_plate.toml", &at45);
    let best = scene_of("best45.toml", &at45);
    assert_eq!(plate.scene.stepper.mass_kg, 0.016);
    assert_eq!(best.scene.stepper.mass_kg, plate.scene.stepper.mass_kg);

    let (fp, fb) = (
        stepper_footprint_area_m2(&plate).unwrap(),
        stepper_footprint_area_m2(&best).unwrap(),
    );
    assert!(
        fb <= fp,
        "footprint at 45 deg: {fb} m^2 against the plate's {fp}"
    );
    let plan = ["stepper.slope_deg=90"];
    let (pp, pb) = (
        stepper_footprint_area_m2(&scene_of("paper_plate.toml", &plan)).unwrap(),
        stepper_footprint_area_m2(&scene_of("best45.toml", &plan)).unwrap(),
    );
    assert!(
        pb <= pp * (1.0 + 1e-12),
        "plan: {pb} m^2 against the plate's {pp}"
    );

    let (rp, rb) = (rise(&plate), rise(&best));
    eprintln!(
        "rise at 45 deg (rft): plate {rp} m, best45 {rb} m ({:.2}x)",
        rb / rp
    );
    assert!(rb >= 1.2 * rp, "best45 {rb} m against the plate's {rp} m");
}
