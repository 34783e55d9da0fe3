//! # sandhopper-sim: rapier3d (f64) bodies in RFT sand
//!
//! Rapier integrates the rigid bodies and joints; before every rapier step a force hook
//! ([`coupling`]) evaluates the sand law on every RFT-active body and hands rapier the result.
//!
//! | module | what |
//! |---|---|
//! | [`scene`] | TOML scenes, `--set` overrides, validation |
//! | [`mesh_io`] | STL/OBJ import with topology checks, mass properties |
//! | [`world`] | building the rapier world from a scene: bodies, spring joint, guide |
//! | [`coupling`] | the RFT force hook: explicit elastic law, implicit resistive law |
//! | [`run`] | the step loop, step-size choice, energy books, stop conditions, summary |
//! | [`output`] | CSV/JSON outputs written atomically |
//! | [`recorder`] | the interface a viewer implements to watch a run |
//!
//! World frame: `+z` up, sand below `medium.surface_z_m`; SI units throughout.

pub mod coupling;
pub mod mesh_io;
pub mod output;
pub mod recorder;
pub mod run;
pub mod scene;
pub mod sweep;
pub mod world;

use std::path::PathBuf;
use thiserror::Error;

/// Errors of the simulation crate.
#[derive(Debug, Error)]
pub enum SimError {
    #[error("cannot read scene `{}`: {reason}", path.display())]
    SceneRead { path: PathBuf, reason: String },
    #[error("{}:{line}:{column}: {reason}", path.display())]
    SceneSyntax {
        path: PathBuf,
        line: usize,
        column: usize,
        reason: String,
    },
    #[error("{}: `{key}` = {value} is not allowed; expected {allowed}", path.display())]
    SceneValue {
        path: PathBuf,
        key: String,
        value: String,
        allowed: String,
    },
    #[error("--set {spec}: {reason}")]
    Override { spec: String, reason: String },
    #[error("{}: stepper.mesh_file: {source}", scene.display())]
    Mesh {
        scene: PathBuf,
        #[source]
        source: Box<mesh_io::MeshError>,
    },
    #[error(
        "the run went wrong at t = {t_s:.6} s: {body}: {quantity}. Hint: {hint}. Outputs up to this point are written and marked incomplete"
    )]
    Numerical {
        t_s: f64,
        body: String,
        quantity: String,
        hint: String,
    },
    #[error("cannot write `{}`: {reason}", path.display())]
    Output { path: PathBuf, reason: String },
}

impl SimError {
    /// Whether the error is the user's input (a scene, a flag, a mesh): exit code 2.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            SimError::SceneRead { .. }
                | SimError::SceneSyntax { .. }
                | SimError::SceneValue { .. }
                | SimError::Override { .. }
                | SimError::Mesh { .. }
        )
    }
    /// Whether the run blew up numerically: exit code 3.
    pub fn is_numerical(&self) -> bool {
        matches!(self, SimError::Numerical { .. })
    }
}
