//! Shared by the simulation's integration tests: the shipped scenes, scene text loaded from a
//! file, and a run with its history that must end without an error.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::{self, LoadedScene};
use sandhopper_sim::run::{RunOptions, RunResult, run};
use std::path::{Path, PathBuf};

/// The path of a shipped scene (`scenes/NAME`).
pub fn shipped_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

/// The text of a shipped scene.
pub fn shipped(name: &str) -> String {
    std::fs::read_to_string(shipped_path(name)).unwrap()
}

/// Scene text written to `dir/scene.toml` and loaded from there (so that the files it names
/// are found beside it), with `--set` overrides.
pub fn load_text(text: &str, dir: &Path, sets: &[String]) -> LoadedScene {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    scene::load(&path, sets).unwrap()
}

/// A run with its history; it must end without an error.
pub fn go(ls: &LoadedScene) -> RunResult {
    let r = run(
        ls,
        RunOptions {
            record_history: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    assert!(r.error.is_none(), "{:?}", r.error);
    r
}
