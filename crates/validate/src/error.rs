//! The errors of validation: [`ValidateError`].

use std::path::PathBuf;
use thiserror::Error;

/// Errors of a validation case.
#[derive(Debug, Error)]
pub enum ValidateError {
    /// A case's data file: missing, unreadable, a column missing, a cell not a number.
    #[error("{}: {reason}", path.display())]
    Data { path: PathBuf, reason: String },
    /// A case's scene that does not load or does not run.
    #[error("case {case}: {source}")]
    Sim {
        case: String,
        #[source]
        source: Box<sandhopper_sim::SimError>,
    },
    /// A case's scene that does not load.
    #[error("case {case}: {source}")]
    Scene {
        case: String,
        #[source]
        source: Box<sandhopper_scene::SceneError>,
    },
    /// `--case NAME` that names no case.
    #[error("--case {name:?}: no such case (allowed: {allowed})")]
    UnknownCase { name: String, allowed: String },
}
