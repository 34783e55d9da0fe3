//! A run as a pipeline of named stages, like rapier's `PhysicsPipeline::step`.
//!
//! [`Run::advance`] moves a run by one rapier step, calling the stages in this order, each in
//! its own module and on its own data:
//!
//! | # | stage | module | reads | writes |
//! |---|---|---|---|---|
//! | 1 | choose the step | [`step_size`] | poses, velocities, spring | `dt` |
//! | 2 | sample | [`sample`] | state at `t`, last loads, books | history row, recorder snapshot |
//! | 3 | check stop and guard | [`stop`] | tracker, last guard verdict | stop reason |
//! | 4 | apply the sand | [`sand`] | poses, velocities | user forces, sand-joint caps |
//! | 4b | apply the drive | [`drive`] (a plug-in) | the controller's wrenches | user forces (a plain run: none) |
//! | 5 | step rapier | [`sand::step_rapier`] (a flight step: [`sand::correct_flight_lag`]; `solver.spring_at_start_pose`: [`sand::spring_at_start_pose`] first) | everything | poses, velocities, `t += dt` |
//! | 6 | read the sand | [`sand`] | motor impulses | loads of the step |
//! | 7 | book the flows | [`books`] | loads, spring, drive | sand work, damper, drive work |
//! | 8 | decide the lock | [`lock`] (a plug-in, `decide_lock`) | spring | the inelastic exchange, lock joint, lock loss, release time |
//! | 9 | book the state | [`books`] | state | kinetic, potential, spring, residual |
//! | 10 | track | [`track`] | state, loads | rise, apex, landing, settling, drag |
//! | 11 | guard | [`stop::guard`] | state, books | an error for the next check |
//!
//! Plug-ins ([`plugin`]: mechanisms, controllers, trackers; one type implementing
//! [`plugin::Plugin`] each, in a registration list built once, [`plugin::Plugins::of_scene`],
//! extended with [`Run::register`]) are called in their order at named points: at 1 a step of
//! their own (`override_step`, in place of the held step) and after the world's choice
//! (`choose_step`), at 3 a stop rule in place of `stop.at` (`stop_rule`) and a stop a plug-in
//! asked for at the last 10, before the sand at 4 (`before_sand`), after the drive at 4b
//! (`actuate`; a plug-in that `drives` turns off the flight-lag correction at 5), after the
//! read at 6 (`after_rapier`), after the world's flows at 7 (`book`), at 8 (`gates_lock`: no
//! lock watch this step), after the tracker at 10 (a hop cycle, `cycle.rs`: `track_cycle`, then
//! the others' `track_hops`; then `track`), and in the summary and the result (`summarize`,
//! `finish`). The drive ([`drive`], first), the hold ([`hold`]), the lock watch ([`lock`]:
//! `decide_lock` at 8, `restart` when the run starts over at 10), the footprints ([`crater`]),
//! the loads on the foot (`output.foot_loads`) and the traverse are six.
//!
//! With `[traverse]` ([`traverse`], a plug-in registered once the books open) the hop cycle
//! runs beside them: the rest step at 1 while the hopper is at rest, its own end at 3, the
//! attitude torque and the re-arm drive's target at 4b, their work booked at 7, no lock watch
//! while re-arming at 8, the cycle at 10. With `terrain.footprints` ([`crater`], a plug-in:
//! `track_hops`, after the cycle at 10) the bodies in the sand are pressed onto the carried
//! grid, and when the cycle has recorded a hop its crater is dug there (the world's terrain
//! replaced before the next step).
//!
//! With `hopper.settle_before_fire` ([`hold`], a plug-in) the spring is held at its
//! precompression until the hopper rests in the sand: while a plug-in `holds`, the lock watch
//! (8) and the tracker (10) wait, and its `track_held` at 10 says the release, from which they
//! restart on the settled state.
//!
//! The scene is resolved once ([`crate::inputs::PhysicsInputs`], held by the world): stages
//! read SI values and radians, never the scene's degrees. [`summary`] turns the final state into
//! the [`Summary`].

pub mod attitude;
pub mod books;
pub mod clock;
pub mod crater;
mod cycle;
pub mod drive;
pub mod hold;
pub mod hop;
pub mod lock;
pub mod plugin;
pub mod rearm;
pub mod sample;
pub mod sand;
pub mod step_size;
pub mod stop;
pub mod summary;
pub mod track;
pub mod traverse;

pub use crate::energy::EnergyBooks;
pub use crate::history::HistoryRow;
pub use crate::world::com_of;
pub use clock::{Clock, RunResult};
pub use summary::{StopReason, Summary, TraverseSummary};

use crate::SimError;
use crate::coupling::{Coupling, SandLoad, deepest_vertex_depth_m};
use crate::recorder::{BodyInfo, Progress, Recorder};
use crate::world::{self, SimWorld};
use books::Books;
use plugin::{Plugin, Plugins};
use sample::Sampler;
use sandhopper_scene::scene::LoadedScene;
use std::ops::ControlFlow;
pub use summary::RunLabel;
use track::Tracker;
use traverse::Traverse;

/// Options of a run.
pub struct RunOptions<'a> {
    pub record_history: bool,
    pub recorder: Option<&'a mut dyn Recorder>,
    /// Snapshot interval near the sand and in flight, s.
    pub frame_dt_contact_s: f64,
    pub frame_dt_flight_s: f64,
    /// A traverse's progress (phases and hops).
    pub progress: Option<&'a mut dyn Progress>,
}

impl std::fmt::Debug for RunOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("record_history", &self.record_history)
            .field("recorder", &self.recorder.is_some())
            .finish()
    }
}

impl Default for RunOptions<'_> {
    fn default() -> Self {
        RunOptions {
            record_history: false,
            recorder: None,
            frame_dt_contact_s: 5e-4,
            frame_dt_flight_s: 1e-2,
            progress: None,
        }
    }
}

/// Run a loaded scene.
pub fn run(ls: &LoadedScene, opts: RunOptions<'_>) -> Result<RunResult, SimError> {
    let (w, notes) = world::build(ls)?;
    run_built(ls, w, &notes, opts)
}

/// Run a world already built from `ls` by [`world::build`] (with its import `notes`), so that a
/// caller who validated the scene by building it does not build it twice. A start beyond the
/// run's limits is refused as input ([`stop::check_start`]).
pub fn run_built(
    ls: &LoadedScene,
    w: SimWorld,
    notes: &[String],
    mut opts: RunOptions<'_>,
) -> Result<RunResult, SimError> {
    stop::check_start(&w, ls)?;
    let coupling = coupling_of(&w);
    let label = RunLabel {
        scene: &ls.scene.scene.name,
        law: coupling.law_name(),
        notes,
    };
    let foot_loads = ls.scene.output.foot_loads;
    let Some(mut run) = Run::start_with(w, coupling, &mut opts, foot_loads) else {
        let why = StopReason::BodiesMissing;
        return Ok(RunResult {
            summary: Summary::failed(label.scene, label.law, notes, why),
            history: Vec::new(),
            foot_loads: None,
            error: Some(SimError::Numerical {
                t_s: 0.0,
                body: "world".into(),
                quantity: why.as_str().into(),
                hint: "report this scene as a bug".into(),
            }),
        });
    };
    let reason = loop {
        if let ControlFlow::Break(reason) =
            run.advance_with(opts.recorder.as_deref_mut(), opts.progress.as_deref_mut())
        {
            break reason;
        }
        if let Some(p) = opts.progress.as_deref_mut() {
            p.step(run.clock.t_s, run.clock.step);
            if p.interrupted() {
                if let Some(r) = opts.recorder.as_deref_mut() {
                    r.end();
                }
                return Err(SimError::Interrupted { t_s: run.clock.t_s });
            }
        }
    };
    if let (Some(p), Some(tr)) = (opts.progress.as_deref_mut(), run.plugin::<Traverse>()) {
        p.phase(tr.hops.len(), tr.cfg.hops, "done", tr.hops.last());
    }
    let result = run.finish(&label, reason);
    if let Some(r) = opts.recorder.as_deref_mut() {
        if let Some(f) = &result.foot_loads {
            r.foot_loads(f);
        }
        r.end();
    }
    Ok(result)
}

/// The force hook of a world, as [`run_built`] builds it (for a world stepped from outside:
/// [`Run::start`] with it, then [`Run::advance`] until it breaks, is [`run_built`]).
pub fn coupling_of(w: &SimWorld) -> Coupling {
    Coupling::new(w.inputs.law.clone(), w.bodies.len())
        .with_holding_law(w.inputs.holding_law.clone())
        .with_recoverable_fraction(w.inputs.recoverable_fraction)
        .with_hold(w.inputs.sand_hold)
}

/// A run in progress: the world, the hook and each stage's state.
#[derive(Debug)]
pub struct Run {
    pub w: SimWorld,
    coupling: Coupling,
    pub clock: Clock,
    pub books: Books,
    sampler: Sampler,
    pub tracker: Tracker,
    /// What the sand did over the last step.
    pub loads: Vec<SandLoad>,
    /// The guard's verdict on the last step (stops the run at the next check).
    error: Option<SimError>,
    /// The plug-ins, called in order at their stages ([`plugin`]; the loads on the foot,
    /// `output.foot_loads`, are one).
    plugins: Plugins,
    /// A plug-in's verdict at the last track (stops the run at the next check).
    plugin_stop: Option<StopReason>,
    /// The last step, when it left every body held at rest by the sand (the next may double).
    held_dt_s: Option<f64>,
}

impl Run {
    /// The force hook (its elasto-plastic state, for tests and viewers).
    pub fn coupling(&self) -> &Coupling {
        &self.coupling
    }

    /// Open the books and the tracker at t = 0 and tell the recorder the bodies. `None` if the
    /// world lacks its bodies.
    pub fn start(w: SimWorld, coupling: Coupling, opts: &mut RunOptions<'_>) -> Option<Run> {
        Run::start_with(w, coupling, opts, false)
    }

    /// [`Run::start`], with the loads on the foot when `foot_loads`.
    fn start_with(
        mut w: SimWorld,
        coupling: Coupling,
        opts: &mut RunOptions<'_>,
        foot_loads: bool,
    ) -> Option<Run> {
        let mut plugins = Plugins::of_scene(&mut w, foot_loads);
        let n = w.bodies.len();
        let mut loads = vec![SandLoad::default(); n];
        // Depth at t = 0 for the first row.
        let depth0 = w
            .phys
            .bodies
            .get(w.bodies.first()?.handle)
            .map(|rb| deepest_vertex_depth_m(rb, &w.bodies[0], &w.inputs.terrain));
        if let Some(d) = depth0 {
            loads[0].depth_m = d;
        }
        let tracker = Tracker::start(&w, depth0)?;
        let books = Books::open(&w);
        if w.inputs.traverse.is_some() {
            plugins.0.push(Box::new(Traverse::start(&w, &books)?));
        }
        if let Some(r) = opts.recorder.as_deref_mut() {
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
            // A hillside is drawn over a patch of a metre or four body sizes around the start.
            let reach = w
                .bodies
                .iter()
                .map(|b| b.facets.radius_m())
                .fold(0.0f64, f64::max);
            let start = tracker.start_com_m;
            let patch = crate::terrain_mesh::terrain_mesh(
                &w.inputs.terrain,
                [start.x, start.y],
                (4.0 * reach).max(1.0),
            );
            match (patch, w.inputs.footprints.is_some()) {
                (Some(m), false) => r.terrain(&m),
                (Some(m), true) => r.terrain_update(&m),
                (None, _) => {}
            }
        }
        let sampler = Sampler::new(
            opts.record_history,
            [opts.frame_dt_contact_s, opts.frame_dt_flight_s],
            n,
        );
        Some(Run {
            w,
            coupling,
            clock: Clock { t_s: 0.0, step: 0 },
            books,
            sampler,
            tracker,
            loads,
            error: None,
            plugins,
            plugin_stop: None,
            held_dt_s: None,
        })
    }

    /// One pass of the pipeline (the table of the module docs): sample the state at `t`, stop
    /// if due, else step on to `t + dt`.
    pub fn advance(
        &mut self,
        recorder: Option<&mut (dyn Recorder + '_)>,
    ) -> ControlFlow<StopReason> {
        self.advance_with(recorder, None)
    }

    /// [`Run::advance`], telling `progress` a traverse's phases.
    pub fn advance_with(
        &mut self,
        mut recorder: Option<&mut (dyn Recorder + '_)>,
        progress: Option<&mut (dyn Progress + '_)>,
    ) -> ControlFlow<StopReason> {
        // 1. Choose the step (a plug-in's own, e.g. a traverse's rest step, else the held step).
        let mut choice = step_size::choose(&self.w);
        let own = (self.plugins.0.iter()).find_map(|p| p.override_step(&self.w, choice));
        if let Some(dt) = own {
            choice.dt_s = dt;
        } else if let Some(prev) = self.held_dt_s {
            choice.dt_s = step_size::held_step_s(&self.w, choice, prev, self.clock.t_s);
        }
        for p in &self.plugins.0 {
            p.choose_step(&self.w, self.clock, &mut choice);
        }
        // 2. Sample.
        let drawn = self.sampler.sample(
            &self.w,
            (self.clock.t_s, self.clock.step),
            choice,
            &self.loads,
            &self.books.now,
            recorder.as_deref_mut(),
        );
        // 3. Check stop (the guard's verdict first).
        if self.error.is_some() {
            return ControlFlow::Break(StopReason::NumericalError);
        }
        if let Some(reason) = self.plugin_stop {
            return ControlFlow::Break(reason);
        }
        let rule = (self.plugins.0.iter()).find_map(|p| p.stop_rule(&self.w, self.clock));
        let verdict =
            rule.unwrap_or_else(|| stop::check(&self.w.inputs.stop, self.clock.t_s, &self.tracker));
        if let Some(reason) = verdict {
            return ControlFlow::Break(reason);
        }
        // 4.-6. Apply the sand, step rapier, read the sand.
        let dt = choice.dt_s;
        for p in &mut self.plugins.0 {
            p.before_sand(&self.w);
        }
        sand::apply(
            &mut self.coupling,
            &mut self.w,
            dt,
            drawn.then_some(&mut self.sampler.facet_loads),
        );
        // 4b. Apply the actuators (the drive's wrenches, then the others', e.g. a traverse's).
        let forced = self.plugins.drives();
        for p in &mut self.plugins.0 {
            p.actuate(&mut self.w, self.clock, dt);
        }
        if self.w.inputs.steps.spring_at_start_pose {
            sand::spring_at_start_pose(&mut self.w, dt);
        }
        sand::step_rapier(&mut self.w, dt);
        if !choice.near && !forced {
            sand::correct_flight_lag(&mut self.w, dt);
        }
        self.clock.t_s += dt;
        self.clock.step += 1;
        self.loads = sand::read(&mut self.coupling, &self.w, dt);
        let quiet = !forced && self.w.spring.as_ref().is_none_or(|s| s.locked);
        self.held_dt_s = (quiet && self.coupling.held(&self.w, dt)).then_some(dt);
        for p in &mut self.plugins.0 {
            p.after_rapier(&self.w, &self.loads, self.clock, dt);
        }
        // 7. Book the flows.
        self.books.book_flows(&self.w, &self.loads);
        for p in &mut self.plugins.0 {
            p.book(&self.w, &mut self.books, dt);
        }
        // 8. Decide the lock (not while a plug-in gates it, e.g. a re-arm compresses the spring).
        let gated = self.plugins.0.iter().any(|p| p.gates_lock());
        let holding = self.plugins.holds();
        if !gated && !holding {
            for p in &mut self.plugins.0 {
                if let Some(ev) = p.decide_lock(&mut self.w, self.clock, dt) {
                    self.books.book_lock_loss(ev.loss_j);
                    self.tracker.release_time_s.get_or_insert(ev.t_s);
                }
            }
        }
        // 9. Book the state.
        self.books.book_state(&self.w);
        // 10. Track.
        let settle = self.w.inputs.stop.settle_speed_m_per_s;
        let (t, step) = (self.clock.t_s, self.clock.step);
        if holding {
            let clock = self.clock;
            let released = (self.plugins.0.iter_mut())
                .filter(|p| p.holds())
                .find_map(|p| p.track_held(&mut self.w, clock));
            if let Some(depth) = released {
                let Some(tracker) = Tracker::start(&self.w, Some(depth)) else {
                    return ControlFlow::Break(StopReason::BodiesMissing);
                };
                self.tracker = tracker;
                for p in &mut self.plugins.0 {
                    p.restart(&self.w);
                }
            }
        } else if self
            .tracker
            .observe(&self.w, t, step, dt, &self.loads, settle)
            .is_none()
        {
            return ControlFlow::Break(StopReason::BodiesMissing);
        }
        if !holding && let ControlFlow::Break(r) = self.follow_cycle(recorder, progress) {
            return ControlFlow::Break(r);
        }
        for p in &mut self.plugins.0 {
            if let ControlFlow::Break(reason) = p.track(&self.w, &self.loads, self.clock) {
                self.plugin_stop.get_or_insert(reason);
            }
        }
        // 11. Guard (the lock is realised in its own step, so the books close at once).
        let verdict = stop::guard(&self.w, t, &self.books.now, self.books.scale_j, &self.loads);
        self.error = self.error.take().or(verdict);
        ControlFlow::Continue(())
    }

    /// Hold an external force and torque (world, at the centre of mass) on body `k` (stepper
    /// first) from the next step on; zeros remove it. Its work is booked ([`drive`]).
    pub fn set_external_wrench(
        &mut self,
        k: usize,
        force_n: [f64; 3],
        torque_n_m: [f64; 3],
    ) -> Result<(), drive::DriveError> {
        self.held_dt_s = None;
        let w = &self.w;
        let drive = self.plugins.get_mut::<drive::Drive>();
        drive
            .ok_or(drive::DriveError::NoDrive)?
            .set_wrench(w, k, force_n, torque_n_m)
    }

    /// The external force and torque held on body `k` (zeros when none).
    pub fn external_wrench(&self, k: usize) -> ([f64; 3], [f64; 3]) {
        self.plugins
            .get::<drive::Drive>()
            .map_or_else(Default::default, |d| d.wrench(k))
    }

    /// Move the spring motor's target deflection to `x0_m` (rest length `L + x0_m`; `x < 0`
    /// compressed) from the next step on; the change of the spring's energy is booked as the
    /// drive's work.
    pub fn set_spring_target(&mut self, x0_m: f64) -> Result<(), drive::DriveError> {
        self.held_dt_s = None;
        let x = lock::spring_state(&self.w).map_or(0.0, |s| s.deflection_m);
        let work = drive::set_spring_target(&mut self.w, x0_m, x)?;
        self.books.book_drive_work(&self.w, work);
        self.books.book_state(&self.w);
        Ok(())
    }

    /// The summary of the run as it stands, stopped for `reason` (what [`Run::finish`] returns,
    /// without ending the run).
    pub fn summary(&self, label: &RunLabel<'_>, reason: StopReason) -> Summary {
        let complete = self.error.is_none() && reason != StopReason::BodiesMissing;
        let mut summary = summary::summarize(
            label,
            &self.w,
            &self.tracker,
            &self.books.now,
            (reason, complete),
            (self.clock.t_s, self.clock.step),
        );
        for p in &self.plugins.0 {
            p.summarize(&self.w, &self.books, &mut summary);
        }
        summary
    }

    /// The history sampled so far (empty unless the run records it).
    pub fn history(&self) -> &[HistoryRow] {
        &self.sampler.history
    }

    /// The guard's verdict on the last step (`None`: the run is sound).
    pub fn error(&self) -> Option<&SimError> {
        self.error.as_ref()
    }

    /// The result of a run that stopped for `reason`.
    pub fn finish(self, label: &RunLabel<'_>, reason: StopReason) -> RunResult {
        let summary = self.summary(label, reason);
        let mut result = RunResult {
            summary,
            history: self.sampler.history,
            error: self.error,
            foot_loads: None,
        };
        for p in self.plugins.0 {
            p.finish(&mut result);
        }
        result
    }

    /// The first registered plug-in of type `T` (the footprints, the hold, ...).
    pub fn plugin<T: Plugin>(&self) -> Option<&T> {
        self.plugins.get::<T>()
    }

    /// Register a plug-in ([`plugin`]): called at its stages from the next pass on, after the
    /// scene's own.
    pub fn register(&mut self, p: Box<dyn Plugin>) {
        self.held_dt_s = None;
        self.plugins.0.push(p);
    }
}

#[cfg(test)]
pub(crate) mod test_support;

#[cfg(test)]
mod tests {
    use super::test_support::PAPER_VERTICAL;
    use super::{RunOptions, run};
    use crate::SimError;
    use crate::recorder::{HopRecord, Progress};
    use sandhopper_scene::scene;
    use std::path::Path;

    /// Asks the run to end once it has taken `after` steps.
    struct StopAfter {
        after: u64,
        steps: u64,
    }

    impl Progress for StopAfter {
        fn phase(&mut self, _: usize, _: usize, _: &str, _: Option<&HopRecord>) {}
        fn step(&mut self, _: f64, steps: u64) {
            self.steps = steps;
        }
        fn interrupted(&mut self) -> bool {
            self.steps >= self.after
        }
    }

    #[test]
    fn a_progress_that_says_interrupted_ends_the_run_there() {
        let ls = scene::parse(PAPER_VERTICAL, Path::new("test.toml"), &[]).expect("scene");
        let mut p = StopAfter {
            after: 25,
            steps: 0,
        };
        let opts = RunOptions {
            progress: Some(&mut p),
            ..Default::default()
        };
        match run(&ls, opts) {
            Err(SimError::Interrupted { t_s }) => assert!(t_s > 0.0),
            other => panic!("expected an interrupted run, got {other:?}"),
        }
        assert_eq!(p.steps, 25);
    }
}
