//! Plug-ins: mechanisms, controllers and trackers called by the pipeline at named stages
//! ([`Run::advance_with`](super::Run::advance_with), the table of the module docs).
//!
//! A plug-in is one type implementing [`Plugin`]; every hook has a default that does nothing,
//! so it implements only the stages it acts in. The run holds them in a registration list
//! ([`Plugins`]), built once when the run starts (from the scene: [`Plugins::of_scene`]) and
//! extended from outside with [`super::Run::register`]; each stage calls them in that order.
//! A controller that adds forces books their work (at [`Plugin::book`], through
//! [`Books::book_drive_work`]) so that the energy books and the guard still hold, and says so in
//! [`Plugin::drives`] (the flight-lag correction assumes a ballistic step).
//!
//! | hook | stage | may |
//! |---|---|---|
//! | [`Plugin::override_step`] | 1, choose the step | set the step in place of the world's held-step doubling |
//! | [`Plugin::choose_step`] | 1, choose the step | shorten the step |
//! | [`Plugin::stop_rule`] | 3, check stop | stand for `stop.at` (the run's stop rule) |
//! | [`Plugin::before_sand`] | 4, before the sand | read the state at `t` |
//! | [`Plugin::actuate`] | 4b, the actuators | add forces and torques for the step |
//! | [`Plugin::after_rapier`] | 6, after rapier and the sand's read | read the loads of the step |
//! | [`Plugin::book`] | 7, book the flows | book its work |
//! | [`Plugin::gates_lock`] | 8, decide the lock | keep the lock watch waiting |
//! | [`Plugin::decide_lock`] | 8, decide the lock | lock the spring (its loss booked) |
//! | [`Plugin::restart`] | 10, track, when the run starts over | restart its watch |
//! | [`Plugin::holds`] | 8, decide the lock; 10, track | hold the lock watch, the tracker and a traverse back |
//! | [`Plugin::track_held`] | 10, track, while it holds | release: the tracker and the lock watch restart |
//! | [`Plugin::track_cycle`], [`Plugin::hops_mut`] | 10, track, after the tracker (not while a plug-in holds) | follow a hop cycle, record hops, enter its phases ([`super::cycle`]) |
//! | [`Plugin::track_hops`] | 10, track, after a hop cycle | amend the last hop; change the terrain; stop as numerical |
//! | [`Plugin::track`] | 10, track | observe; stop the run |
//! | [`Plugin::summarize`], [`Plugin::finish`] | the summary, the result | add to them |
//!
//! The traverse ([`super::traverse`], `[traverse]`) is the one hop cycle: its rest step at 1, its
//! stop rule at 3, its attitude torque and re-arm drive at 4b (after the drive's), their work at
//! 7, no lock watch while re-arming at 8, its cycle at 10, its summary.

use super::books::Books;
use super::clock::{Clock, RunResult};
use super::crater::Footprints;
use super::drive::Drive;
use super::hold::Hold;
use super::lock::{LockEvent, LockWatch};
use super::step_size::StepChoice;
use super::summary::{SettleHold, StopReason, Summary};
use crate::SimError;
use crate::coupling::SandLoad;
use crate::foot_loads::FootLoads;
use crate::recorder::{HopRecord, Recorder};
use crate::world::SimWorld;
use std::ops::ControlFlow;

/// A mechanism, controller or tracker of a run (module docs).
pub trait Plugin: std::fmt::Debug + std::any::Any + Send + Sync {
    /// Its name, for messages.
    fn name(&self) -> &'static str;
    /// Whether it applies forces in the coming step (then the step is not ballistic).
    fn drives(&self) -> bool {
        false
    }
    /// Stage 1: a step of its own for the world's `choice` (`None`: the world's, doubled while
    /// the sand held every body at rest); the first plug-in that sets one wins.
    fn override_step(&self, _w: &SimWorld, _choice: StepChoice) -> Option<f64> {
        None
    }
    /// Stage 1: the step chosen so far; shorten it if needed.
    fn choose_step(&self, _w: &SimWorld, _clock: Clock, _choice: &mut StepChoice) {}
    /// Stage 3: `Some(verdict)` when it stands for the scene's `stop.at` (then the tracker's
    /// rule is not asked): the first plug-in that does wins.
    fn stop_rule(&self, _w: &SimWorld, _clock: Clock) -> Option<Option<StopReason>> {
        None
    }
    /// Stage 4: the state at `t`, before the sand's forces of the step.
    fn before_sand(&mut self, _w: &SimWorld) {}
    /// Stage 4b: forces and torques for the step from `t` to `t + dt_s` (rapier's user forces,
    /// after the sand's and the drive's).
    fn actuate(&mut self, _w: &mut SimWorld, _clock: Clock, _dt_s: f64) {}
    /// Stage 6: the state at `t + dt_s` and the loads of the step.
    fn after_rapier(&mut self, _w: &SimWorld, _loads: &[SandLoad], _clock: Clock, _dt_s: f64) {}
    /// Stage 7: book the work it did in the step.
    fn book(&mut self, _w: &SimWorld, _books: &mut Books, _dt_s: f64) {}
    /// Stage 8: whether the lock watch waits this step (a re-arm compresses the spring).
    fn gates_lock(&self) -> bool {
        false
    }
    /// Stage 8: decide the lock after the step (not while a plug-in gates it or holds); an event's
    /// loss is booked and its time is the release time.
    fn decide_lock(&mut self, _w: &mut SimWorld, _clock: Clock, _dt_s: f64) -> Option<LockEvent> {
        None
    }
    /// Stage 10: the run starts over from the state now (a hold's release, a traverse's hop).
    fn restart(&mut self, _w: &SimWorld) {}
    /// Stages 8 and 10: whether it holds the run back (then no lock watch at 8, and the
    /// tracker and a traverse wait at 10).
    fn holds(&self) -> bool {
        false
    }
    /// Stage 10 while it holds the run back: `Some(depth)` releases it, and the tracker and the
    /// lock watch restart from the state now (the stepper `depth` deep).
    fn track_held(&mut self, _w: &mut SimWorld, _clock: Clock) -> Option<f64> {
        None
    }
    /// Stage 10, after the tracker and not while a plug-in holds: follow a hop cycle (`None`:
    /// the bodies are gone; `Some(Some(_))`: it entered a phase). `left_terrain`: the tracker
    /// saw a body leave the heightfield.
    fn track_cycle(
        &mut self,
        _w: &mut SimWorld,
        _books: &mut Books,
        _clock: Clock,
        _loads: &[SandLoad],
        _left_terrain: bool,
    ) -> Option<Option<Entered>> {
        Some(None)
    }
    /// The hops a hop cycle recorded so far (`None`: it is none).
    fn hops_mut(&mut self) -> Option<&mut Vec<HopRecord>> {
        None
    }
    /// Stage 10, after a hop cycle: the hops it recorded so far (the last one may be
    /// amended) and the recorder. An error (a bug) ends the run as numerical.
    fn track_hops(
        &mut self,
        _w: &mut SimWorld,
        _loads: &[SandLoad],
        _hops: &mut [HopRecord],
        _clock: Clock,
        _recorder: Option<&mut (dyn Recorder + '_)>,
    ) -> Result<(), SimError> {
        Ok(())
    }
    /// Stage 10: observe the step's end; `Break` stops the run there.
    fn track(
        &mut self,
        _w: &SimWorld,
        _loads: &[SandLoad],
        _clock: Clock,
    ) -> ControlFlow<StopReason> {
        ControlFlow::Continue(())
    }
    /// Add to the summary (of the world and its books now).
    fn summarize(&self, _w: &SimWorld, _books: &Books, _summary: &mut Summary) {}
    /// Add to the result when the run ends.
    fn finish(self: Box<Self>, _result: &mut RunResult) {}
}

/// The phase a hop cycle entered at stage 10 ([`Plugin::track_cycle`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entered {
    /// Its name, for the progress.
    pub name: &'static str,
    /// A hop starts: the other plug-ins restart.
    pub hop_starts: bool,
    /// The last hop was recorded: it is told to the recorder.
    pub recorded: bool,
    /// The hops planned.
    pub planned: usize,
}

/// The registration list of a run, called in order at each stage.
#[derive(Debug, Default)]
pub struct Plugins(pub Vec<Box<dyn Plugin>>);

impl Plugins {
    /// The plug-ins a scene asks for (one line each).
    /// Called once, before the run's books and tracker open (a hold changes the spring); the
    /// traverse, whose first hop's energy is the books' spring at t = 0, is registered once they
    /// open ([`super::Run::start`]).
    pub fn of_scene(w: &mut SimWorld, foot_loads: bool) -> Plugins {
        let mut p = Plugins::default();
        p.0.push(Box::new(Drive::new(w.bodies.len())));
        if let Some(h) = w
            .inputs
            .settle_before_fire_max_s
            .and_then(|s| Hold::start(w, s))
        {
            p.0.push(Box::new(h));
        }
        p.0.push(Box::new(LockWatch::new(w)));
        if let Some(f) = Footprints::start(w) {
            p.0.push(Box::new(f));
        }
        if foot_loads && let Some(f) = FootLoads::new(w) {
            p.0.push(Box::new(f));
        }
        p
    }

    pub fn drives(&self) -> bool {
        self.0.iter().any(|p| p.drives())
    }

    pub fn holds(&self) -> bool {
        self.0.iter().any(|p| p.holds())
    }

    /// The first registered plug-in of type `T` (the drive, for the run's commands).
    pub fn get<T: Plugin>(&self) -> Option<&T> {
        self.0
            .iter()
            .find_map(|p| (p.as_ref() as &dyn std::any::Any).downcast_ref::<T>())
    }

    /// The first registered plug-in of type `T`, to change it.
    pub fn get_mut<T: Plugin>(&mut self) -> Option<&mut T> {
        self.0
            .iter_mut()
            .find_map(|p| (p.as_mut() as &mut dyn std::any::Any).downcast_mut::<T>())
    }
}

/// The drive as a plug-in: its wrenches at 4b, their work at 7.
impl Plugin for Drive {
    fn name(&self) -> &'static str {
        "drive"
    }
    fn drives(&self) -> bool {
        self.is_active()
    }
    fn actuate(&mut self, w: &mut SimWorld, _clock: Clock, _dt_s: f64) {
        if self.is_active() {
            self.apply(w);
        }
    }
    fn book(&mut self, w: &SimWorld, books: &mut Books, dt_s: f64) {
        if self.is_active() {
            let work = self.work_j(w, dt_s);
            books.book_drive_work(w, work);
        }
    }
}

/// Settle before firing (`hopper.settle_before_fire`) as a plug-in: it holds the run back
/// until the release.
impl Plugin for Hold {
    fn name(&self) -> &'static str {
        "settle before fire"
    }
    fn holds(&self) -> bool {
        self.holding()
    }
    fn track_held(&mut self, w: &mut SimWorld, clock: Clock) -> Option<f64> {
        let settle = w.inputs.stop.settle_speed_m_per_s;
        self.observe(w, clock.t_s, settle).then_some(self.depth_m)
    }
    fn summarize(&self, _w: &SimWorld, _books: &Books, summary: &mut Summary) {
        if let Some(released_s) = self.released_s {
            summary.settle_hold = Some(SettleHold {
                released_s,
                at_rest: self.at_rest,
                depth_m: self.depth_m,
            });
        }
    }
}

/// The lock watch as a plug-in: it decides the lock at 8 and starts over with the run.
impl Plugin for LockWatch {
    fn name(&self) -> &'static str {
        "lock watch"
    }
    fn decide_lock(&mut self, w: &mut SimWorld, clock: Clock, dt_s: f64) -> Option<LockEvent> {
        self.decide(w, clock.t_s, dt_s)
    }
    fn restart(&mut self, w: &SimWorld) {
        *self = LockWatch::new(w);
    }
}

/// Footprints that persist between hops (`terrain.footprints`) as a plug-in: the bodies pressed
/// onto the carried grid after each step of a traverse, a recorded hop's crater dug.
impl Plugin for Footprints {
    fn name(&self) -> &'static str {
        "footprints"
    }
    fn track_hops(
        &mut self,
        w: &mut SimWorld,
        loads: &[SandLoad],
        hops: &mut [HopRecord],
        clock: Clock,
        recorder: Option<&mut (dyn Recorder + '_)>,
    ) -> Result<(), SimError> {
        self.after_step(w, loads, hops, clock.t_s, recorder)
    }
}

/// The loads on the foot (`output.foot_loads`) as a plug-in.
impl Plugin for FootLoads {
    fn name(&self) -> &'static str {
        "foot loads"
    }
    fn before_sand(&mut self, w: &SimWorld) {
        self.before(w);
    }
    fn after_rapier(&mut self, w: &SimWorld, loads: &[SandLoad], clock: Clock, dt_s: f64) {
        if let Some(l) = loads.first() {
            self.after(w, l, clock.t_s, dt_s);
        }
    }
    fn summarize(&self, _w: &SimWorld, _books: &Books, summary: &mut Summary) {
        let (pressure, force, moment) = self.peaks();
        summary.peak_pressure_pa = Some(pressure);
        summary.peak_mount_force_n = Some(force);
        summary.peak_mount_moment_n_m = Some(moment);
    }
    fn finish(self: Box<Self>, result: &mut RunResult) {
        result.foot_loads = Some(FootLoads::finish(*self));
    }
}
