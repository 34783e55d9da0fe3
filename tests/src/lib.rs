//! End-to-end tests of sandhopper live in `tests/`; this library only locates the repository.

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
