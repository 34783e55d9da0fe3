//! # sandhopper-sim: rapier3d (f64) bodies in RFT sand
//!
//! Rapier integrates the rigid bodies and joints; before every rapier step a force hook
//! ([`coupling`]) evaluates the sand law on every RFT-active body and hands rapier the result.
//!
//! | module | what |
//! |---|---|
//! | [`inputs`] | the scene resolved once: angles in radians, the stress law built, step sizes, stop rule |
//! | [`assembly`] | the general world: any number of bodies, joints and drives, each sand body coupled as the stepper |
//! | [`world`] | building the rapier world from the inputs: bodies, spring joint, guide, sand joints |
//! | [`coupling`] | the RFT force hook: explicit elastic law, implicit resistive law |
//! | [`run`] | the step as a pipeline of named stages (step size, sand, rapier, books, sampling, lock, stop and guard), the summary |
//! | [`cost`] | what a run will cost, estimated before it is built: facets, memory, kernel time per step |
//! | [`energy`] | the energy books |
//! | [`foot_loads`], [`foot_loads_files`] | loads on the foot (`output.foot_loads`): per-facet pressure and impulses, the mount's force and moment; their PLY and CSV files |
//! | [`footprint`] | the stepper's footprint: its shadow on the hopper frame's horizontal plane at the slope |
//! | [`history`] | one row of the time series |
//! | [`output`] | CSV/JSON outputs written atomically |
//! | [`recorder`] | the interface a viewer implements to watch a run |
//! | [`terrain_mesh`] | the free surface (hillside, heightfield) as a mesh for viewers |
//!
//! Modules point one way: `inputs <- world <- coupling <- run`, and `energy <- history <-
//! recorder <- run`; `output` reads `history` and `run`'s summary.
//!
//! World frame: `+z` up, sand below the free surface (`[terrain]`: flat at `medium.surface_z_m`
//! by default; depth measured vertically); SI units throughout.

pub mod assembly;
pub mod cells;
pub mod cost;
pub mod coupling;
pub mod elastoplastic;
pub mod energy;
pub mod foot_loads;
pub mod foot_loads_files;
pub mod footprint;
pub mod history;
pub mod inputs;
pub mod mass;
pub mod output;
pub mod recorder;
pub mod run;
pub mod terrain_mesh;
pub mod world;

pub use sandhopper_scene::SceneError;

use std::path::PathBuf;
use thiserror::Error;

/// Errors of the simulation crate.
#[derive(Debug, Error)]
pub enum SimError {
    /// A scene, an override or a mesh the user gave (see [`SceneError`]).
    #[error(transparent)]
    Scene(#[from] SceneError),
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
    /// The caller asked the run to end ([`recorder::Progress::interrupted`]).
    #[error("the run was interrupted at t = {t_s:.6} s")]
    Interrupted { t_s: f64 },
}

impl SimError {
    /// Whether the error is the user's input (a scene, a flag, a mesh): exit code 2.
    pub fn is_input(&self) -> bool {
        matches!(self, SimError::Scene(_))
    }
    /// Whether the run blew up numerically: exit code 3.
    pub fn is_numerical(&self) -> bool {
        matches!(self, SimError::Numerical { .. })
    }
}
