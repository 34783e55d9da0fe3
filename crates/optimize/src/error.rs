//! The errors of `optimize` and `compare`: [`OptimizeError`], each naming the flag, file, key
//! or evaluation it is about.

use sandhopper_sweep::SweepError;
use std::path::PathBuf;
use thiserror::Error;

/// Errors of an optimisation or a comparison.
#[derive(Debug, Error)]
pub enum OptimizeError {
    /// A flag's value (`--param`, `--objective`, `--constraint`, `--budget`, ...).
    #[error("{flag} {spec}: {reason}")]
    Flag {
        flag: &'static str,
        spec: String,
        reason: String,
    },
    /// No evaluation met the constraints (or gave the metric) within the budget.
    #[error("{flag}: {reason}")]
    Infeasible { flag: &'static str, reason: String },
    /// A stepper file of `compare`: unreadable, not TOML, no `[stepper]`, a bad key or value.
    #[error("--stepper {}: {reason}", path.display())]
    Stepper { path: PathBuf, reason: String },
    /// The scene, an override, a case that does not load, the sweep machinery.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// An evaluation whose scene cannot be built at some parameter values.
    #[error("evaluation {assignment}: {message}")]
    Case { assignment: String, message: String },
    /// The output directory holds another optimisation.
    #[error("--out {}: {reason}", dir.display())]
    Resume { dir: PathBuf, reason: String },
    /// A journal line that does not read back.
    #[error("{}:{line}: {reason}", path.display())]
    Corrupt {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    /// An output file or figure.
    #[error("{what} {}: {reason}", path.display())]
    Output {
        what: &'static str,
        path: PathBuf,
        reason: String,
    },
    /// The optimiser itself (a usage error of the crate).
    #[error("optimiser: {reason}")]
    Optimiser { reason: String },
}

impl OptimizeError {
    /// Whether the error is the user's input: exit code 2.
    pub fn is_input(&self) -> bool {
        match self {
            OptimizeError::Flag { .. }
            | OptimizeError::Infeasible { .. }
            | OptimizeError::Stepper { .. }
            | OptimizeError::Case { .. }
            | OptimizeError::Resume { .. }
            | OptimizeError::Corrupt { .. } => true,
            OptimizeError::Sweep(e) => e.is_input(),
            OptimizeError::Output { .. } | OptimizeError::Optimiser { .. } => false,
        }
    }

    /// Whether a case went numerically wrong where every case was needed: exit code 3.
    pub fn is_numerical(&self) -> bool {
        matches!(self, OptimizeError::Sweep(e) if e.is_numerical())
    }

    pub(crate) fn flag(flag: &'static str, spec: &str, reason: impl Into<String>) -> OptimizeError {
        OptimizeError::Flag {
            flag,
            spec: spec.to_string(),
            reason: reason.into(),
        }
    }
}
