//! End-to-end tests of sandhopper live in `tests/`; this library locates the repository and
//! runs its shipped scenes.

use sandhopper_scene::scene;
use sandhopper_sim::run::{RunOptions, RunResult, Summary, run};
use std::path::PathBuf;

/// The repository root (where `scenes/` is): the parent of this package's folder, as cargo
/// tells the running test (so that a build cache shared between clones at other paths cannot
/// point the tests at another clone), else as it was at compile time.
pub fn repo_root() -> PathBuf {
    std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .filter(|p| p.join("../scenes").is_dir())
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// A shipped scene by file name.
pub fn scene_path(name: &str) -> PathBuf {
    repo_root().join("scenes").join(name)
}

/// A shipped scene with `--set` overrides, run with the default options. Panics (the test
/// fails) when the scene does not load or the run cannot start.
pub fn run_shipped<S: AsRef<str>>(name: &str, sets: &[S]) -> RunResult {
    let sets: Vec<String> = sets.iter().map(|s| s.as_ref().to_owned()).collect();
    let ls = scene::load(&scene_path(name), &sets).unwrap_or_else(|e| panic!("{name}: {e}"));
    run(&ls, RunOptions::default()).unwrap_or_else(|e| panic!("{name} {sets:?}: {e}"))
}

/// The summary of [`run_shipped`], whose run must end without an error.
pub fn shipped_summary<S: AsRef<str> + std::fmt::Debug>(name: &str, sets: &[S]) -> Summary {
    let r = run_shipped(name, sets);
    assert!(r.error.is_none(), "{name} {sets:?}: {:?}", r.error);
    r.summary
}
