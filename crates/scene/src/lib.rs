//! # sandhopper-scene: what a run simulates, as people write it
//!
//! Input formats only: no rigid-body engine, no viewer. The simulation crate takes a
//! [`scene::LoadedScene`] from here and builds its world from it.
//!
//! | module | what |
//! |---|---|
//! | [`scene`] | TOML scenes: every key declared once ([`scene::schema`]), `--set` overrides, validation with file, key and allowed range; the same scenes in code ([`scene::SceneBuilder`], [`scene::GeneralBuilder`]) |
//! | [`mesh_io`] | STL/OBJ import with topology checks, mass properties, thin shells of open surfaces, writers |
//! | [`shapes`] | the stepper's shape library: closed meshes from the scene's keys |
//! | [`heightfield_io`] | `[terrain]` resolved into the free surface: hillside, heightfield from CSV or 16-bit PNG |
//!
//! World frame: `+z` up, sand below `medium.surface_z_m`; SI units throughout; degrees only
//! in the keys people type (`*_deg`).

pub mod heightfield_io;
pub mod mesh_io;
pub mod scene;
pub mod shapes;

use std::path::PathBuf;
use thiserror::Error;

/// Errors in a scene, an override or a mesh: the user's input (exit code 2 in the CLI).
#[derive(Debug, Error)]
pub enum SceneError {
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
    #[error("{}: `{key}` = `{}`: {reason}", scene.display(), file.display())]
    Terrain {
        scene: PathBuf,
        key: String,
        file: PathBuf,
        reason: String,
    },
    /// A `[robot]`'s URDF: the element (and its line when known) and why it is refused.
    #[error(
        "{}{}: <{element}>: {reason} (robot.urdf of {})",
        urdf.display(),
        line.map(|l| format!(":{l}")).unwrap_or_default(),
        scene.display()
    )]
    Urdf {
        scene: PathBuf,
        urdf: PathBuf,
        line: Option<usize>,
        element: String,
        reason: String,
    },
    #[error("{}: stepper.mesh_file: {source}", scene.display())]
    Mesh {
        scene: PathBuf,
        #[source]
        source: Box<mesh_io::MeshError>,
    },
}
