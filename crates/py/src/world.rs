//! `World`: a scene's world stepped from Python, one pass of the run pipeline at a time
//! (`sandhopper_sim::run::Run::advance`), so that stepping to the end gives the summary of
//! `Scene.run` and `sandhopper run`. A controller reads the bodies' state and acts through the
//! drive (`sandhopper_sim::run::drive`): external wrenches and the spring motor's target.
//!
//! Conventions: world `+z` up, SI units; a body's position is its centre of mass, its rotation
//! `world_from_body` as a quaternion `[x, y, z, w]`; the sand's force and torque (about the
//! centre of mass) are those of the last step; depth is positive below the surface.

use crate::errors;
use crate::scene::{Scene, Signals, history_array, summary_json};
use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rapier3d_f64::glamx::DVec3;
use sandhopper_sim::output::history_columns;
use sandhopper_sim::recorder::{BodyInfo, Recorder};
use sandhopper_sim::run::lock::spring_state;
use sandhopper_sim::run::{self, Run, RunLabel, RunOptions, StopReason};
use sandhopper_sim::world::com_of;
use std::ops::ControlFlow;
use std::path::PathBuf;

/// A stepped run of a scene.
#[pyclass(module = "sandhopper._native")]
#[derive(Debug)]
pub struct World {
    scene: Scene,
    notes: Vec<String>,
    law: &'static str,
    history: bool,
    run: Run,
    stopped: Option<StopReason>,
    recorder: Option<crate::record::Rec>,
}

impl World {
    fn start(scene: &Scene, history: bool) -> PyResult<World> {
        let (w, notes) = scene.build()?;
        let coupling = run::coupling_of(&w);
        let law = coupling.law_name();
        let mut opts = RunOptions {
            record_history: history,
            ..Default::default()
        };
        let run = Run::start(w, coupling, &mut opts)
            .ok_or_else(|| PyRuntimeError::new_err("the world lacks the scene's bodies (a bug)"))?;
        Ok(World {
            scene: scene.clone(),
            notes,
            law,
            history,
            run,
            stopped: None,
            recorder: None,
        })
    }

    fn body_index(&self, body: &Bound<'_, PyAny>) -> PyResult<usize> {
        let names: Vec<&str> = self.run.w.bodies.iter().map(|b| b.role.name()).collect();
        let k = if let Ok(i) = body.extract::<usize>() {
            i
        } else if let Ok(name) = body.extract::<String>() {
            names.iter().position(|n| *n == name).ok_or_else(|| {
                errors::input(format!("body `{name}`: allowed: {}", names.join(", ")))
            })?
        } else {
            return Err(errors::input(format!(
                "body: a name ({}) or an index",
                names.join(", ")
            )));
        };
        if k >= names.len() {
            return Err(errors::input(format!(
                "body {k}: allowed: 0 to {} ({})",
                names.len() - 1,
                names.join(", ")
            )));
        }
        Ok(k)
    }

    fn label(&self) -> RunLabel<'_> {
        RunLabel {
            scene: &self.scene.loaded.scene.scene.name,
            law: self.law,
            notes: &self.notes,
        }
    }

    fn end_recording(&mut self) -> PyResult<()> {
        if let Some(mut r) = self.recorder.take() {
            r.end();
            crate::record::close(r)?;
        }
        Ok(())
    }
}

#[pymethods]
impl World {
    /// A world of `scene` at t = 0; with `history`, sample the time series as a run does.
    #[new]
    #[pyo3(signature = (scene, history = false))]
    fn py_new(scene: &Scene, history: bool) -> PyResult<World> {
        World::start(scene, history)
    }

    /// Step the pipeline `n` times (each one rapier step, of the size the run would choose).
    /// Returns False once the run has stopped (the stop rule, or a numerical error).
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<bool> {
        if self.stopped.is_some() {
            return Ok(false);
        }
        let run = &mut self.run;
        let rec = &mut self.recorder;
        let mut signals = Signals::default();
        let stopped = py.detach(|| {
            for i in 1..=n {
                let r = rec.as_mut().map(|r| r as &mut dyn Recorder);
                if let ControlFlow::Break(reason) = run.advance(r) {
                    return Some(reason);
                }
                if signals.check(i) {
                    return None;
                }
            }
            None
        });
        if let Some(e) = signals.raised {
            // The world keeps the steps taken; stepping on continues from there.
            return Err(e);
        }
        if let Some(reason) = stopped {
            self.stopped = Some(reason);
            self.end_recording()?;
        }
        Ok(self.stopped.is_none())
    }

    /// Back to t = 0 (the scene's initial state; drive and recording cleared).
    fn reset(&mut self) -> PyResult<()> {
        self.end_recording()?;
        *self = World::start(&self.scene, self.history)?;
        Ok(())
    }

    /// Record the rest of the run for Rerun into `path` (an `.rrd` file, complete once the run
    /// stops, the world is reset or `stop_recording` is called).
    fn record(&mut self, path: PathBuf) -> PyResult<()> {
        self.end_recording()?;
        let mut r = crate::record::open(&self.scene.loaded, &path)?;
        let w = &self.run.w;
        let infos: Vec<BodyInfo> = w
            .bodies
            .iter()
            .map(|b| BodyInfo {
                name: b.role.name().to_string(),
                vertices: b.mesh.vertices.clone(),
                triangles: b.mesh.triangles.clone(),
            })
            .collect();
        r.begin(w.inputs.surface_z_m, &infos);
        self.recorder = Some(r);
        Ok(())
    }

    /// Close the recording started by `record`.
    fn stop_recording(&mut self) -> PyResult<()> {
        self.end_recording()
    }

    /// Whether the run has stopped.
    #[getter]
    fn done(&self) -> bool {
        self.stopped.is_some()
    }

    /// Why the run stopped (`None` while it runs).
    #[getter]
    fn stop_reason(&self) -> Option<&'static str> {
        self.stopped.map(StopReason::as_str)
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.run.clock.t_s
    }

    /// Rapier steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.run.clock.step
    }

    /// The bodies' names, stepper first.
    #[getter]
    fn bodies(&self) -> Vec<&'static str> {
        self.run.w.bodies.iter().map(|b| b.role.name()).collect()
    }

    /// The state of a body (name or index): pose, velocity, sand wrench of the last step,
    /// depth, the external wrench held on it.
    fn state<'py>(
        &self,
        py: Python<'py>,
        body: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let k = self.body_index(body)?;
        let b = &self.run.w.bodies[k];
        let rb = self
            .run
            .w
            .phys
            .bodies
            .get(b.handle)
            .ok_or_else(|| PyRuntimeError::new_err("body missing from the world (a bug)"))?;
        let v3 = |v: DVec3| vec![v.x, v.y, v.z];
        let q = rb.rotation();
        let load = self.run.loads.get(k).cloned().unwrap_or_default();
        let (f, t) = self.run.external_wrench(k);
        let d = PyDict::new(py);
        d.set_item("name", b.role.name())?;
        d.set_item("position_m", v3(com_of(rb)).into_pyarray(py))?;
        d.set_item("origin_m", v3(rb.translation()).into_pyarray(py))?;
        d.set_item("rotation_xyzw", vec![q.x, q.y, q.z, q.w].into_pyarray(py))?;
        d.set_item("velocity_m_per_s", v3(rb.linvel()).into_pyarray(py))?;
        d.set_item(
            "angular_velocity_rad_per_s",
            v3(rb.angvel()).into_pyarray(py),
        )?;
        d.set_item("sand_force_n", load.force_n.to_vec().into_pyarray(py))?;
        d.set_item("sand_torque_n_m", load.torque_n_m.to_vec().into_pyarray(py))?;
        d.set_item("depth_m", load.depth_m)?;
        d.set_item("in_sand", load.in_sand)?;
        d.set_item("mass_kg", b.mass_kg)?;
        d.set_item("external_force_n", f.to_vec().into_pyarray(py))?;
        d.set_item("external_torque_n_m", t.to_vec().into_pyarray(py))?;
        Ok(d)
    }

    /// The spring: deflection `x` (m, < 0 compressed), its rate, the motor's target, whether
    /// it is locked; `None` without a spring.
    fn spring<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let (Some(s), Some(ss)) = (&self.run.w.spring, spring_state(&self.run.w)) else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("deflection_m", ss.deflection_m)?;
        d.set_item("rate_m_per_s", ss.rel_velocity_m_per_s)?;
        d.set_item("target_m", s.target_m)?;
        d.set_item("stiffness_n_per_m", s.stiffness_n_per_m)?;
        d.set_item("damping_n_s_per_m", s.damping_n_s_per_m)?;
        d.set_item("locked", s.locked)?;
        Ok(Some(d))
    }

    /// Hold `force` (N) and `torque` (N m), world axes, at the centre of mass of `body` from
    /// the next step on; zeros remove it. Its work is booked (`energy.drive_work_j`).
    #[pyo3(signature = (body, force, torque = [0.0; 3]))]
    fn apply_wrench(
        &mut self,
        body: &Bound<'_, PyAny>,
        force: [f64; 3],
        torque: [f64; 3],
    ) -> PyResult<()> {
        let k = self.body_index(body)?;
        self.run
            .set_external_wrench(k, force, torque)
            .map_err(|e| errors::input(e.to_string()))
    }

    /// Move the spring motor's target deflection to `x0_m` (rest length = natural length +
    /// `x0_m`); the change of the spring's energy is booked as the drive's work.
    fn set_spring_target(&mut self, x0_m: f64) -> PyResult<()> {
        self.run
            .set_spring_target(x0_m)
            .map_err(|e| errors::input(e.to_string()))
    }

    /// The energy books now (JSON; the Python layer returns a dict).
    fn energy_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.run.books.now).map_err(|e| errors::other(&e))
    }

    /// The summary (JSON) once the run has stopped: the same as `Scene.run`'s.
    fn summary_json(&self) -> PyResult<String> {
        let reason = self.stopped.ok_or_else(|| {
            PyRuntimeError::new_err("the run has not stopped yet: step on until `done`")
        })?;
        summary_json(&self.run.summary(&self.label(), reason))
    }

    /// The message of the numerical error that stopped the run, if any.
    fn error_message(&self) -> Option<String> {
        self.run.error().map(|e| errors::message(e))
    }

    /// The history sampled so far (with `history=True`): names and `(columns, rows)` values.
    fn history_raw<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Vec<&'static str>, Bound<'py, PyArray2<f64>>)> {
        Ok((history_columns(), history_array(py, self.run.history())?))
    }

    fn __repr__(&self) -> String {
        format!(
            "World({:?}, t={:.6} s, {} steps{})",
            self.scene.loaded.scene.scene.name,
            self.run.clock.t_s,
            self.run.clock.step,
            self.stopped
                .map(|r| format!(", stopped: {r}"))
                .unwrap_or_default()
        )
    }
}
