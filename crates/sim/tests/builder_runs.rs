//! A scene put together in code (`SceneBuilder`, `GeneralBuilder`) runs exactly as the file
//! that describes it: the same summary and history, bit for bit.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::assembly::Part;
use sandhopper_scene::scene::{
    Body, GeneralBuilder, Hopper, LawName, Medium, SceneBuilder, SetValue, Stop, load, load_general,
};
use sandhopper_sim::assembly::{GeneralOptions, run_general};
use sandhopper_sim::run::{RunOptions, run};
use std::path::PathBuf;

fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

/// The seed paper's vertical hop (Table 1, `scenes/paper_vertical.toml`) to its apex.
#[test]
fn the_paper_hop_built_in_code_runs_as_its_file() {
    let path = scene_path("paper_vertical.toml");
    let medium = Medium {
        law: LawName::parse("rft").unwrap(),
        zeta: 2.0,
        ..Medium::default()
    };
    let mut body = Body::with_mass(0.074).unwrap();
    body.size_m = [0.10, 0.10, 0.04];
    let mut hopper = Hopper::new(1025.0, 0.037).unwrap();
    hopper.damping_n_s_per_m = 0.87;
    hopper.natural_length_m = 0.08;
    let built = SceneBuilder::with_stepper_mass(0.016)
        .unwrap()
        .name("paper_vertical")
        .set(
            "scene.description",
            "Spring hopper with a horizontal flat stepper (Table 1), vertical hop to the apex.",
        )
        .unwrap()
        .medium(medium)
        .body(body)
        .hopper(hopper)
        .set(
            "stepper.subdivisions",
            SetValue::List(vec![SetValue::Int(16), SetValue::Int(12)]),
        )
        .unwrap()
        .set("stepper.initial_sinkage_m", 0.001)
        .unwrap()
        .stop(Stop::default())
        .build(&path)
        .unwrap();
    let from_file = load(&path, &[]).unwrap();
    assert_eq!(built.scene, from_file.scene);
    let opts = || RunOptions {
        record_history: true,
        ..Default::default()
    };
    let a = run(&built, opts()).unwrap();
    let b = run(&from_file, opts()).unwrap();
    assert!(a.error.is_none() && b.error.is_none());
    assert_eq!(
        serde_json::to_string(&a.summary).unwrap(),
        serde_json::to_string(&b.summary).unwrap()
    );
    assert_eq!(format!("{:?}", a.history), format!("{:?}", b.history));
    assert!(a.history.len() > 100);
}

/// The dropped box (`scenes/drop_box.toml`) to its `t_max_s`.
#[test]
fn the_drop_box_built_in_code_runs_as_its_file() {
    let path = scene_path("drop_box.toml");
    let mut box_ = Part::named("box").unwrap();
    box_.mass_kg = Some(1.0);
    box_.position_m = [0.0, 0.0, 0.035];
    let built = GeneralBuilder::new()
        .name("drop_box")
        .set(
            "scene.description",
            "a 1 kg box dropped face down from 1 cm onto rft sand",
        )
        .unwrap()
        .set("medium.law", "rft")
        .unwrap()
        .body(box_)
        .set("body.box.size_m", [0.1, 0.1, 0.05])
        .unwrap()
        .set("stop.t_max_s", 0.3)
        .unwrap()
        .build(&path)
        .unwrap();
    let from_file = load_general(&path, &[]).unwrap();
    assert_eq!(built.scene, from_file.scene);
    let opts = || GeneralOptions {
        record_history: true,
    };
    let a = run_general(&built, opts()).unwrap();
    let b = run_general(&from_file, opts()).unwrap();
    assert_eq!(
        serde_json::to_string(&a.summary).unwrap(),
        serde_json::to_string(&b.summary).unwrap()
    );
    assert_eq!(format!("{:?}", a.rows), format!("{:?}", b.rows));
    assert!(!a.rows.is_empty());
}
