//! The seed paper's reduced two-mass vertical hopper (Sakamoto et al., Eqs. 3–11) as a hybrid
//! automaton, integrated by [`crate::dopri5`] with every mode switch located as an event.
//!
//! ## Quantities
//!
//! | quantity | symbol | unit | convention |
//! |---|---|---|---|
//! | body height | `zb` | m | `+` up; the sand surface is `z = 0` |
//! | stepper height | `zj` | m | of the stepper's lowest point; in the sand when `zj < 0` |
//! | velocities | `vb`, `vj` | m/s | `+` up |
//! | spring deflection | `zb - zj` | m | zero at natural length, `< 0` compressed |
//! | sand force | `F` | N | on the stepper, `+` up ([`crate::sand`]) |
//! | lumped mass | `M = Mb + mj` | kg | after the lock |
//! | energies | `*_j` | J | see [`EnergyBooks`] |
//!
//! Initial state (at rest): `zj = -z0`, `zb = zj - d`.
//!
//! ## Equations
//!
//! Spring phase (paper Eqs. 3 and 4, with Eq. 5 / Eq. 9 for `F`):
//!
//! ```text
//! Mb (zb'' + g) + cs (zb' - zj') + ks (zb - zj) = 0
//! mj (zj'' + g) - cs (zb' - zj') - ks (zb - zj) = F
//! ```
//!
//! When the spring reaches its natural length (`zb - zj` rises through 0) it is locked: body and
//! stepper become one body of mass `M` with velocity `(Mb vb + mj vj) / M` (momentum conserved;
//! the kinetic energy lost is booked in [`EnergyBooks::lock_loss_j`]). From then on
//! `M z'' = -M g + F(zj)`, which is the paper's Eqs. 10 and 11 once the stepper is out of the
//! sand (`F = 0`, Eq. 9), while a stepper still in the sand keeps feeling `F`. With `d = 0` the
//! hopper is locked from `t = 0`. The run ends at the apex of the locked body (its velocity
//! falls through 0) or at [`SolverOptions::t_max_s`].
//!
//! ## Modes and events
//!
//! | mode | state that moves | events |
//! |---|---|---|
//! | spring, stepper moving | `zb, vb, zj, vj` | lock; `zj = 0`; resistive: `vj = 0` (stick check) |
//! | spring, stepper stuck (resistive) | `zb, vb` | lock; load leaves `[F_min, F_max]` (slip) |
//! | locked, moving | `z, v` | apex (`v` falls through 0); `zj = 0`; resistive: `v` rises through 0 |
//! | locked, stuck (resistive) | nothing | load `M g` leaves `[F_min, F_max]` (never: it is constant) |
//!
//! Stick rule (resistive law): a stepper at rest in the sand stays at rest while the force
//! needed to hold it, the *load* `L` (`mj g - cs (vb - vj) - ks (zb - zj)` in the spring phase,
//! `M g` when locked), lies strictly inside `[F_min, F_max]`; otherwise it slides in the direction
//! of the net load. In the stuck spring mode only the body moves; the sand then supplies the
//! reaction `L` and does no work. While moving, the sliding direction (sinking or rising
//! branch of the resistive law) is a property of the mode, not re-read from the sign of `vj` at
//! every stage, so the right-hand side is smooth within a mode and a velocity reversal is always
//! an event; crossings of `zj = 0` are events for the same reason. After an event the state is
//! snapped onto the switching surface (`zj = 0`, `vj = 0`) before the restart. The paper law has
//! no stick: its stepper is always "moving" and its sand force ignores the direction.
//!
//! The monitoring events (`vb` falling through 0 in the spring phase, `vj` rising through 0 for
//! the paper law) are not mode switches; they make the maxima of the rise and of the sinkage
//! exact rather than step-sampled.
//!
//! The energy books `damper_j = ∫ cs (vb - vj)^2 dt` and `sand_work_j = ∫ F vj dt` are extra ODE
//! states under the same error control.

use crate::dopri5::{
    self, DenseStep, Direction, Dopri5Error, Dopri5Options, Event, Observer, Stop,
};
use crate::params::{HopperParams, ParamError};
pub use crate::result::{
    EndReason, EnergyBooks, HistoryRow, HopResult, LockInfo, RunStats, SolverOptions,
};
use crate::sand::{Branch, SandContact, SandLaw};
use thiserror::Error;

/// Errors of [`simulate`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    #[error(transparent)]
    Params(#[from] ParamError),
    #[error("invalid solver option: {reason}")]
    Options { reason: String },
    #[error("integrator: {0}")]
    Integrator(#[from] Dopri5Error),
    #[error("more than {limit} mode switches before t = {t_s} s")]
    TooManySwitches { limit: usize, t_s: f64 },
    #[error("mode switching without progress in time at t = {t_s} s")]
    Zeno { t_s: f64 },
}

const ZB: usize = 0;
const VB: usize = 1;
const ZJ: usize = 2;
const VJ: usize = 3;
const DAMP: usize = 4;
const SAND: usize = 5;
const N: usize = 6;
type State = [f64; N];

const MAX_MODE_SWITCHES: usize = 2_000_000;
const MAX_STALLED_SWITCHES: usize = 1000;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Spring,
    Locked,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StepperMode {
    /// Moving (or in the air); for the resistive law the sand force is that of the branch,
    /// fixed for the whole mode (the mode ends by an event when `vj` passes through zero).
    Moving(Branch),
    /// At rest in the sand, held by the static reaction.
    Stuck,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Mode {
    phase: Phase,
    stepper: StepperMode,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EvKind {
    Lock,
    Surface,
    StepperStops,
    SlipDown,
    SlipUp,
    Apex,
    MonitorDeepest,
    MonitorBodyTop,
}

#[derive(Debug, Clone, Copy)]
struct Model {
    law: SandLaw,
    sand: SandContact,
    g: f64,
    mb: f64,
    mj: f64,
    m: f64,
    ks: f64,
    cs: f64,
}

impl Model {
    fn new(p: &HopperParams, law: SandLaw) -> Model {
        Model {
            law,
            sand: SandContact::new(p),
            g: p.g_m_per_s2,
            mb: p.body_mass_kg,
            mj: p.stepper_mass_kg,
            m: p.body_mass_kg + p.stepper_mass_kg,
            ks: p.spring_stiffness_n_per_m,
            cs: p.damping_n_s_per_m,
        }
    }

    /// The force the sand must supply to hold the stepper (or the locked body) at zero
    /// acceleration.
    fn load_n(&self, phase: Phase, y: &State) -> f64 {
        match phase {
            Phase::Spring => {
                self.mj * self.g - self.cs * (y[VB] - y[VJ]) - self.ks * (y[ZB] - y[ZJ])
            }
            Phase::Locked => self.m * self.g,
        }
    }

    /// The sand force actually acting in `mode` (the reaction while stuck).
    fn sand_force_n(&self, mode: Mode, y: &State) -> f64 {
        match mode.stepper {
            StepperMode::Moving(b) => self.sand.branch_force_n(self.law, y[ZJ], b),
            StepperMode::Stuck => self.load_n(mode.phase, y),
        }
    }

    fn rhs(&self, mode: Mode, y: &State) -> State {
        let g = self.g;
        match (mode.phase, mode.stepper) {
            (Phase::Spring, StepperMode::Moving(b)) => {
                let f = self.sand.branch_force_n(self.law, y[ZJ], b);
                let rel = y[VB] - y[VJ];
                let spring_damper = self.cs * rel + self.ks * (y[ZB] - y[ZJ]);
                [
                    y[VB],
                    -g - spring_damper / self.mb,
                    y[VJ],
                    -g + (spring_damper + f) / self.mj,
                    self.cs * rel * rel,
                    f * y[VJ],
                ]
            }
            (Phase::Spring, StepperMode::Stuck) => {
                let rel = y[VB];
                let spring_damper = self.cs * rel + self.ks * (y[ZB] - y[ZJ]);
                [
                    y[VB],
                    -g - spring_damper / self.mb,
                    0.0,
                    0.0,
                    self.cs * rel * rel,
                    0.0,
                ]
            }
            (Phase::Locked, StepperMode::Moving(b)) => {
                let f = self.sand.branch_force_n(self.law, y[ZJ], b);
                let a = -g + f / self.m;
                [y[VB], a, y[VJ], a, 0.0, f * y[VJ]]
            }
            (Phase::Locked, StepperMode::Stuck) => [0.0; N],
        }
    }

    /// Mode of the stepper after a switch, from its velocity, or (at rest) the stick rule.
    fn decide(&self, phase: Phase, y: &State) -> StepperMode {
        if self.law == SandLaw::Paper {
            return StepperMode::Moving(Branch::Down);
        }
        let v = y[VJ];
        if v < 0.0 {
            return StepperMode::Moving(Branch::Down);
        }
        if v > 0.0 {
            return StepperMode::Moving(Branch::Up);
        }
        let load = self.load_n(phase, y);
        let lo = self.sand.max_down_n(y[ZJ]);
        let hi = self.sand.max_up_n(y[ZJ]);
        if lo < load && load < hi {
            StepperMode::Stuck
        } else if load >= hi {
            StepperMode::Moving(Branch::Down)
        } else {
            StepperMode::Moving(Branch::Up)
        }
    }

    fn events(&self, mode: Mode) -> (Vec<EvKind>, Vec<Event<'static, N>>) {
        use Direction::{Either, Falling, Rising};
        let mut kinds = Vec::new();
        let mut evs = Vec::new();
        let mut push = |k: EvKind, e: Event<'static, N>| {
            kinds.push(k);
            evs.push(e);
        };
        let resistive = self.law == SandLaw::Resistive;
        let (m, phase) = (*self, mode.phase);
        match (mode.phase, mode.stepper) {
            (Phase::Spring, StepperMode::Moving(_)) => {
                push(
                    EvKind::Lock,
                    Event::terminal(Rising, |_, y: &State| y[ZB] - y[ZJ]),
                );
                push(
                    EvKind::Surface,
                    Event::terminal(Either, |_, y: &State| y[ZJ]),
                );
                if resistive {
                    push(
                        EvKind::StepperStops,
                        Event::terminal(Either, |_, y: &State| y[VJ]),
                    );
                } else {
                    push(
                        EvKind::MonitorDeepest,
                        Event::monitor(Rising, |_, y: &State| y[VJ]),
                    );
                }
                push(
                    EvKind::MonitorBodyTop,
                    Event::monitor(Falling, |_, y: &State| y[VB]),
                );
            }
            (_, StepperMode::Stuck) => {
                if phase == Phase::Spring {
                    push(
                        EvKind::Lock,
                        Event::terminal(Rising, |_, y: &State| y[ZB] - y[ZJ]),
                    );
                    push(
                        EvKind::MonitorBodyTop,
                        Event::monitor(Falling, |_, y: &State| y[VB]),
                    );
                }
                push(
                    EvKind::SlipDown,
                    Event::terminal(Falling, move |_, y: &State| {
                        m.sand.max_up_n(y[ZJ]) - m.load_n(phase, y)
                    }),
                );
                push(
                    EvKind::SlipUp,
                    Event::terminal(Falling, move |_, y: &State| {
                        m.load_n(phase, y) - m.sand.max_down_n(y[ZJ])
                    }),
                );
            }
            (Phase::Locked, StepperMode::Moving(_)) => {
                push(EvKind::Apex, Event::terminal(Falling, |_, y: &State| y[VB]));
                push(
                    EvKind::Surface,
                    Event::terminal(Either, |_, y: &State| y[ZJ]),
                );
                if resistive {
                    push(
                        EvKind::StepperStops,
                        Event::terminal(Rising, |_, y: &State| y[VJ]),
                    );
                } else {
                    push(
                        EvKind::MonitorDeepest,
                        Event::monitor(Rising, |_, y: &State| y[VJ]),
                    );
                }
            }
        }
        (kinds, evs)
    }
}

/// Running maxima and the history.
#[derive(Debug)]
struct Tracker {
    zb0: f64,
    max_rise: f64,
    t_max_rise: f64,
    max_depth: f64,
    history: Option<Vec<HistoryRow>>,
    dt: f64,
    next_k: u64,
}

impl Tracker {
    fn point(&mut self, t: f64, y: &State) {
        let rise = y[ZB] - self.zb0;
        if rise > self.max_rise {
            self.max_rise = rise;
            self.t_max_rise = t;
        }
        self.max_depth = self.max_depth.max(SandContact::depth_m(y[ZJ]));
    }

    fn row(&mut self, model: &Model, mode: Mode, t: f64, y: &State) {
        if let Some(h) = self.history.as_mut() {
            h.push(HistoryRow {
                t_s: t,
                body_z_m: y[ZB],
                stepper_z_m: y[ZJ],
                body_v_m_per_s: y[VB],
                stepper_v_m_per_s: y[VJ],
                spring_deflection_m: y[ZB] - y[ZJ],
                sand_force_n: model.sand_force_n(mode, y),
                locked: mode.phase == Phase::Locked,
                stuck: mode.stepper == StepperMode::Stuck,
            });
        }
    }
}

struct StepObserver<'a> {
    model: &'a Model,
    mode: Mode,
    tracker: &'a mut Tracker,
}

impl Observer<N> for StepObserver<'_> {
    fn step(&mut self, dense: &DenseStep<N>) {
        let y1 = dense.eval(dense.t1_s);
        self.tracker.point(dense.t1_s, &y1);
        if self.tracker.history.is_some() {
            loop {
                let tk = self.tracker.next_k as f64 * self.tracker.dt;
                if tk > dense.t1_s {
                    break;
                }
                if tk >= dense.t0_s {
                    let yk = dense.eval(tk);
                    self.tracker.row(self.model, self.mode, tk, &yk);
                }
                self.tracker.next_k += 1;
            }
        }
    }

    fn event(&mut self, _index: usize, t_s: f64, y: &State) {
        self.tracker.point(t_s, y);
        self.tracker.row(self.model, self.mode, t_s, y);
    }
}

fn check_options(o: &SolverOptions) -> Result<(), SimError> {
    let bad = |reason: &str| {
        Err(SimError::Options {
            reason: reason.to_string(),
        })
    };
    if !(o.rtol.is_finite() && o.rtol > 0.0) {
        return bad("rtol must be finite and > 0");
    }
    if !(o.atol.is_finite() && o.atol >= 0.0) {
        return bad("atol must be finite and >= 0");
    }
    if !(o.t_max_s.is_finite() && o.t_max_s > 0.0) {
        return bad("t_max_s must be finite and > 0");
    }
    if o.record_history && !(o.history_dt_s.is_finite() && o.history_dt_s > 0.0) {
        return bad("history_dt_s must be finite and > 0");
    }
    Ok(())
}

/// Lock the spring: momentum-conserving perfectly plastic merge of body and stepper.
fn lock(model: &Model, t: f64, y: &mut State) -> LockInfo {
    let (vb, vj) = (y[VB], y[VJ]);
    let v = (model.mb * vb + model.mj * vj) / model.m;
    let ke_before = 0.5 * model.mb * vb * vb + 0.5 * model.mj * vj * vj;
    let ke_after = 0.5 * model.m * v * v;
    y[VB] = v;
    y[VJ] = v;
    LockInfo {
        time_s: t,
        body_velocity_m_per_s: vb,
        stepper_velocity_m_per_s: vj,
        velocity_m_per_s: v,
        loss_j: (ke_before - ke_after).max(0.0),
    }
}

/// Simulate one vertical hop of the paper's two-mass hopper from rest until the apex of the
/// locked body (or `t_max_s`).
pub fn simulate(
    p: &HopperParams,
    law: SandLaw,
    opts: &SolverOptions,
) -> Result<HopResult, SimError> {
    p.validate()?;
    check_options(opts)?;
    let model = Model::new(p, law);
    let zj0 = -p.initial_sinkage_m;
    let zb0 = zj0 - p.precompression_m;
    let mut y: State = [zb0, 0.0, zj0, 0.0, 0.0, 0.0];
    let mut t = 0.0;
    let mut tracker = Tracker {
        zb0,
        max_rise: 0.0,
        t_max_rise: 0.0,
        max_depth: SandContact::depth_m(zj0),
        history: opts.record_history.then(Vec::new),
        dt: opts.history_dt_s,
        next_k: 0,
    };
    let mut lock_info = None;
    let mut phase = Phase::Spring;
    if p.precompression_m == 0.0 {
        phase = Phase::Locked;
        lock_info = Some(lock(&model, 0.0, &mut y));
    }
    let mut mode = Mode {
        phase,
        stepper: model.decide(phase, &y),
    };
    let dopts = Dopri5Options {
        rtol: opts.rtol,
        atol: opts.atol,
        ..Dopri5Options::default()
    };
    let mut stats = RunStats::default();
    let mut stalled = 0usize;
    let mut t_last_switch = f64::NEG_INFINITY;
    let end = loop {
        let (kinds, events) = model.events(mode);
        let mut obs = StepObserver {
            model: &model,
            mode,
            tracker: &mut tracker,
        };
        let sol = dopri5::solve(
            |_, y: &State| model.rhs(mode, y),
            t,
            y,
            opts.t_max_s,
            &events,
            &dopts,
            &mut obs,
        )?;
        stats.accepted_steps += sol.stats.accepted_steps;
        stats.rejected_steps += sol.stats.rejected_steps;
        stats.rhs_evals += sol.stats.rhs_evals;
        t = sol.t_s;
        y = sol.y;
        tracker.point(t, &y);
        let index = match sol.stop {
            Stop::End => {
                if tracker
                    .history
                    .as_ref()
                    .and_then(|h| h.last())
                    .is_some_and(|last| last.t_s < t)
                {
                    tracker.row(&model, mode, t, &y);
                }
                break EndReason::TimeLimit;
            }
            Stop::Event { index } => index,
        };
        stats.mode_switches += 1;
        if stats.mode_switches > MAX_MODE_SWITCHES {
            return Err(SimError::TooManySwitches {
                limit: MAX_MODE_SWITCHES,
                t_s: t,
            });
        }
        if t - t_last_switch <= 1e-12 {
            stalled += 1;
            if stalled > MAX_STALLED_SWITCHES {
                return Err(SimError::Zeno { t_s: t });
            }
        } else {
            stalled = 0;
        }
        t_last_switch = t;
        match kinds.get(index).copied() {
            Some(EvKind::Apex) => {
                // The apex is where the locked body's velocity is zero.
                y[VB] = 0.0;
                y[VJ] = 0.0;
                tracker.row(&model, mode, t, &y);
                break EndReason::Apex;
            }
            Some(EvKind::Lock) => {
                lock_info = Some(lock(&model, t, &mut y));
                mode.phase = Phase::Locked;
                mode.stepper = model.decide(Phase::Locked, &y);
            }
            Some(EvKind::Surface) => {
                y[ZJ] = 0.0;
                if mode.phase == Phase::Locked {
                    y[ZB] = y[ZJ] + (sol.y[ZB] - sol.y[ZJ]);
                }
                mode.stepper = model.decide(mode.phase, &y);
            }
            Some(EvKind::StepperStops) => {
                y[VJ] = 0.0;
                if mode.phase == Phase::Locked {
                    y[VB] = 0.0;
                }
                mode.stepper = model.decide(mode.phase, &y);
            }
            Some(EvKind::SlipDown) => mode.stepper = StepperMode::Moving(Branch::Down),
            Some(EvKind::SlipUp) => mode.stepper = StepperMode::Moving(Branch::Up),
            Some(EvKind::MonitorDeepest | EvKind::MonitorBodyTop) | None => {}
        }
        tracker.row(&model, mode, t, &y);
        if t >= opts.t_max_s {
            break EndReason::TimeLimit;
        }
    };

    let defl = y[ZB] - y[ZJ];
    let spring_j = 0.5 * model.ks * p.precompression_m * p.precompression_m;
    let spring_end_j = 0.5 * model.ks * defl * defl;
    let kinetic_j = 0.5 * model.mb * y[VB] * y[VB] + 0.5 * model.mj * y[VJ] * y[VJ];
    let potential_j = model.mb * model.g * (y[ZB] - zb0) + model.mj * model.g * (y[ZJ] - zj0);
    let lock_loss_j = lock_info.map_or(0.0, |l: LockInfo| l.loss_j);
    let damper_j = y[DAMP];
    let sand_work_j = y[SAND];
    let residual_j =
        (kinetic_j + potential_j + spring_end_j) - spring_j + damper_j + lock_loss_j - sand_work_j;
    let mut history = tracker.history.take();
    if let Some(h) = history.as_mut() {
        h.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    }
    Ok(HopResult {
        max_body_rise_m: tracker.max_rise,
        apex_time_s: tracker.t_max_rise,
        release_time_s: lock_info.map(|l| l.time_s),
        lock: lock_info,
        max_sinkage_m: tracker.max_depth,
        end,
        end_time_s: t,
        energy: EnergyBooks {
            spring_j,
            spring_end_j,
            kinetic_j,
            potential_j,
            damper_j,
            sand_work_j,
            lock_loss_j,
            residual_j,
        },
        history,
        stats,
    })
}
