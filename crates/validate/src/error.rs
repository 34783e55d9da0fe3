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
    /// A case's fit (`plate-insertion`) that fails.
    #[error("case {case}: {source}")]
    Fit {
        case: String,
        #[source]
        source: Box<sandhopper_fit::FitError>,
    },
    /// A case's batch of runs (a sweep) that fails.
    #[error("case {case}: {source}")]
    Sweep {
        case: String,
        #[source]
        source: Box<sandhopper_sweep::SweepError>,
    },
    /// A user case file (`validation/*/case.toml`): unreadable, a key missing or wrong.
    #[error("{}: {reason}", path.display())]
    CaseFile { path: PathBuf, reason: String },
    /// A case whose run gave something it cannot compare (no history column, no point in range).
    #[error("case {case}: {reason}")]
    Compare { case: String, reason: String },
    /// The report or a figure that cannot be written.
    #[error("{}: {reason}", path.display())]
    Output { path: PathBuf, reason: String },
}
