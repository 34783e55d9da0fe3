//! `Scene`: a scene file with its `--set` overrides, checked as `sandhopper check` checks it,
//! and its run to the stop condition (`sandhopper run`).

use crate::errors;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use sandhopper_scene::scene::{self, LoadedScene};
use sandhopper_sim::history::HistoryRow;
use sandhopper_sim::output::{history_columns, history_values};
use sandhopper_sim::run::{self, RunOptions, Summary};
use sandhopper_sim::world::{self, SimWorld};
use std::path::{Path, PathBuf};

/// Load a scene and build its world, which imports and checks its meshes: every input error
/// surfaces here, with the command line's message (`crates/cli/src/cmd_check.rs`).
pub fn load_and_build(
    path: &Path,
    sets: &[String],
) -> PyResult<(LoadedScene, SimWorld, Vec<String>)> {
    let ls = scene::load(path, sets).map_err(|e| errors::scene(&e))?;
    let mesh_sets: Vec<&str> = sets
        .iter()
        .map(String::as_str)
        .filter(|s| {
            let key = s.split_once('=').map_or(*s, |(k, _)| k).trim();
            matches!(
                key,
                "stepper.shape" | "stepper.mesh_file" | "stepper.mesh_scale"
            )
        })
        .collect();
    match world::build(&ls) {
        Ok((w, notes)) => Ok((ls, w, notes)),
        Err(e) if mesh_sets.is_empty() => Err(errors::sim(&e)),
        Err(e) => Err(errors::input(format!(
            "--set {}: {}",
            mesh_sets.join(" --set "),
            errors::message(&e)
        ))),
    }
}

/// A checked scene: its file, its overrides (`key=value`), the values they give.
#[pyclass(module = "sandhopper._native", frozen)]
#[derive(Debug, Clone)]
pub struct Scene {
    pub path: PathBuf,
    pub sets: Vec<String>,
    pub loaded: LoadedScene,
}

impl Scene {
    /// A fresh world of the scene, with its import notes.
    pub fn build(&self) -> PyResult<(SimWorld, Vec<String>)> {
        let (_, w, notes) = load_and_build(&self.path, &self.sets)?;
        Ok((w, notes))
    }
}

/// Steps between two looks at Python's signals during a run (a step costs 10-200 us, a look
/// about 1 us: Ctrl-C is seen within a few ms).
pub const SIGNAL_EVERY_STEPS: u64 = 64;

/// Runs Python's signal handlers every [`SIGNAL_EVERY_STEPS`] steps of a run (the GIL taken
/// for that moment); the exception a handler raises (`KeyboardInterrupt` for Ctrl-C) ends the
/// run and is raised by the call that ran it.
#[derive(Debug, Default)]
pub struct Signals {
    pub raised: Option<PyErr>,
}

impl Signals {
    /// Whether a signal handler raised (looked at every [`SIGNAL_EVERY_STEPS`] steps).
    pub fn check(&mut self, steps: u64) -> bool {
        if self.raised.is_none() && steps.is_multiple_of(SIGNAL_EVERY_STEPS) {
            self.raised = Python::attach(|py| py.check_signals().err());
        }
        self.raised.is_some()
    }
}

impl sandhopper_sim::recorder::Progress for Signals {
    fn phase(
        &mut self,
        _: usize,
        _: usize,
        _: &str,
        _: Option<&sandhopper_sim::recorder::HopRecord>,
    ) {
    }

    fn step(&mut self, _: f64, steps: u64) {
        self.check(steps);
    }

    fn interrupted(&mut self) -> bool {
        self.raised.is_some()
    }
}

/// The summary as JSON (the text of `run --json`).
pub fn summary_json(s: &Summary) -> PyResult<String> {
    serde_json::to_string(s).map_err(|e| errors::other(&e))
}

/// The history as one `(columns, rows)` array, each row of [`history_columns`] contiguous.
pub fn history_array<'py>(
    py: Python<'py>,
    rows: &[HistoryRow],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let nc = history_columns().len();
    let mut flat = vec![0.0; nc * rows.len()];
    for (i, r) in rows.iter().enumerate() {
        for (c, v) in history_values(r).into_iter().enumerate() {
            flat[c * rows.len() + i] = v;
        }
    }
    flat.into_pyarray(py).reshape([nc, rows.len()])
}

/// What the Python layer turns into a `RunResult`: the summary (JSON), the history columns
/// and their names, and the message of a run that went numerically wrong.
pub type RawResult<'py> = (
    String,
    Vec<&'static str>,
    Bound<'py, PyArray2<f64>>,
    Option<String>,
);

#[pymethods]
impl Scene {
    /// Load `path` with overrides `key=value` (the strings of `--set`), check it and its meshes.
    #[staticmethod]
    #[pyo3(signature = (path, sets = Vec::new()))]
    fn load(path: PathBuf, sets: Vec<String>) -> PyResult<Scene> {
        let (loaded, _, _) = load_and_build(&path, &sets)?;
        Ok(Scene { path, sets, loaded })
    }

    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    #[getter]
    fn sets(&self) -> Vec<String> {
        self.sets.clone()
    }

    #[getter]
    fn name(&self) -> String {
        self.loaded.scene.scene.name.clone()
    }

    #[getter]
    fn law(&self) -> &'static str {
        self.loaded.scene.medium.law.name()
    }

    /// The same scene with more overrides (later ones win).
    fn with_sets(&self, sets: Vec<String>) -> PyResult<Scene> {
        let mut all = self.sets.clone();
        all.extend(sets);
        Scene::load(self.path.clone(), all)
    }

    /// Run to the stop condition; with `rrd`, record it for Rerun. Returns the raw result.
    #[pyo3(signature = (rrd = None))]
    fn run_raw<'py>(&self, py: Python<'py>, rrd: Option<PathBuf>) -> PyResult<RawResult<'py>> {
        let (ls, w, notes) = load_and_build(&self.path, &self.sets)?;
        let mut recorder = match &rrd {
            Some(p) => Some(crate::record::open(&ls, p)?),
            None => None,
        };
        let mut signals = Signals::default();
        let result = py.detach(|| {
            run::run_built(
                &ls,
                w,
                &notes,
                RunOptions {
                    record_history: true,
                    recorder: recorder
                        .as_mut()
                        .map(|r| r as &mut dyn sandhopper_sim::recorder::Recorder),
                    progress: Some(&mut signals),
                    ..Default::default()
                },
            )
        });
        if let Some(r) = recorder {
            crate::record::close(r)?;
        }
        if let Some(e) = signals.raised {
            return Err(e);
        }
        let result = result.map_err(|e| errors::sim(&e))?;
        Ok((
            summary_json(&result.summary)?,
            history_columns(),
            history_array(py, &result.history)?,
            result.error.map(|e| errors::message(&e)),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, sets={:?})",
            self.path.display().to_string(),
            self.sets
        )
    }
}
