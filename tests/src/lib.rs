//! End-to-end tests of sandhopper live in `tests/`; this library only locates the repository.

use std::path::PathBuf;

/// The repository root (where `scenes/` is).
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// A shipped scene by file name.
pub fn scene_path(name: &str) -> PathBuf {
    repo_root().join("scenes").join(name)
}
