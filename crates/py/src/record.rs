//! Rerun recordings (`Scene.run(rrd=...)`, `World.record(path)`) through the viewer crate;
//! without the `rerun` feature they are refused with a message.

use crate::errors;
use pyo3::prelude::*;
use sandhopper_scene::scene::LoadedScene;
use std::path::Path;

#[cfg(feature = "rerun")]
pub use sandhopper_viz::RerunRecorder as Rec;

/// Stands in for the recorder in a build without the `rerun` feature (never made).
#[cfg(not(feature = "rerun"))]
#[derive(Debug)]
pub struct Rec;

#[cfg(not(feature = "rerun"))]
impl sandhopper_sim::recorder::Recorder for Rec {
    fn begin(&mut self, _: f64, _: &[sandhopper_sim::recorder::BodyInfo]) {}
    fn snapshot(&mut self, _: &sandhopper_sim::recorder::Snapshot<'_>) {}
}

/// A recorder writing `path` (an `.rrd` file, renamed into place when closed).
#[cfg(feature = "rerun")]
pub fn open(ls: &LoadedScene, path: &Path) -> PyResult<Rec> {
    let name = if ls.scene.scene.name.is_empty() {
        ls.path.display().to_string()
    } else {
        ls.scene.scene.name.clone()
    };
    Rec::new(&name, sandhopper_viz::Sink::File(path.to_path_buf()), None)
        .map_err(|e| errors::input(format!("rrd {}: {}", path.display(), errors::message(&e))))
}

#[cfg(not(feature = "rerun"))]
pub fn open(_: &LoadedScene, path: &Path) -> PyResult<Rec> {
    Err(errors::input(format!(
        "rrd {}: this build of sandhopper has no Rerun support (the `rerun` feature is off)",
        path.display()
    )))
}

/// Close a recording (the file appears complete).
#[cfg(feature = "rerun")]
pub fn close(r: Rec) -> PyResult<()> {
    r.close().map_err(|e| errors::other(&e))
}

#[cfg(not(feature = "rerun"))]
pub fn close(_: Rec) -> PyResult<()> {
    Ok(())
}
