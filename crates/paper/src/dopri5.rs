//! A Dormand–Prince 5(4) integrator with dense output and event location, for small hybrid
//! systems.
//!
//! ## Why a hand-written integrator
//!
//! The seed paper's hopper is a hybrid automaton: spring phase, lock, stick and slip of the
//! stepper in the sand, entering and leaving the sand. Each switch must be located exactly and
//! the integration restarted from the switched state, with error control on both sides. The
//! state is tiny (4–7 components), so a fixed-size `[f64; N]` integrator of ~500 lines is the
//! simplest thing that does all of this. `ode_solvers` (a port of Hairer's DOPRI5/DOP853) has
//! no event location: its `solout` callback can only stop the integration at the end of a step,
//! not find the time of a sign change. `diffsol` does have root finding, but it is a heavy
//! dependency built for large, stiff, implicit systems (linear-algebra backends, Jacobians);
//! neither is worth it for a 6-state explicit problem.
//!
//! ## Method
//!
//! * The Dormand–Prince 5(4) pair (Dormand & Prince 1980) with the FSAL property: the seventh
//!   stage of an accepted step is the first stage of the next (6 new right-hand-side calls per
//!   step).
//! * Error norm and step-size control as in Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4 and
//!   their code `DOPRI5`: `err = sqrt(mean((e_i / sc_i)^2))`, `sc_i = atol + rtol *
//!   max(|y0_i|, |y1_i|)`, the new step `h * min(10, max(0.2, 0.9 * err^-0.17 * err_old^0.04))`
//!   (Lund stabilisation, `beta = 0.04`), no growth right after a rejection; Hairer's `hinit`
//!   for the first step.
//! * Dense output with Hairer's 4th-order continuous extension (`CONTD5`):
//!   `y(t0 + th h) = r1 + th (r2 + (1-th) (r3 + th (r4 + (1-th) r5)))`.
//! * Events: scalar functions `g(t, y)`. After each accepted step the sign of each `g` at the
//!   step's end is compared with its sign at the start; a change (in the requested
//!   [`Direction`]) is located on the dense output by Brent's bracketing method to
//!   [`Dopri5Options::event_tol_s`] (1e-13 s by default). A **terminal** event ends the solve: the
//!   integrator returns the event time and the state there (computed by one more DOPRI5 step
//!   from the start of the step to the event time, so it carries the 5th-order solution, not the
//!   dense interpolant). **Non-terminal** events are handed to the [`Observer`] and the
//!   integration goes on. A function that is exactly zero at the start of a solve is armed only
//!   once it becomes nonzero, so a caller that restarts on a switching surface (and snaps the
//!   state onto it) does not see the same event again.
//!
//! A double sign change within one step is not seen; keep [`Dopri5Options::h_max_s`] below the
//! shortest time between two zeros of an event function if that matters.

use std::fmt;
use thiserror::Error;

/// Errors of the integrator.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Dopri5Error {
    #[error("invalid integrator option: {reason}")]
    InvalidOptions { reason: String },
    #[error("step size underflow at t = {t_s} s (h = {h_s} s)")]
    StepSizeTooSmall { t_s: f64, h_s: f64 },
    #[error("more than {max_steps} steps before t = {t_s} s")]
    TooManySteps { max_steps: usize, t_s: f64 },
    #[error("the right-hand side or the state is not finite at t = {t_s} s")]
    NonFinite { t_s: f64 },
}

/// Options of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance (per component).
    pub rtol: f64,
    /// Absolute tolerance (per component, in the component's unit).
    pub atol: f64,
    /// First step size; `None` for Hairer's automatic estimate.
    pub h_init_s: Option<f64>,
    /// Largest step size; `None` for the whole interval.
    pub h_max_s: Option<f64>,
    /// Largest number of steps (accepted + rejected) per call of [`solve`].
    pub max_steps: usize,
    /// Width of the time bracket to which an event is located.
    pub event_tol_s: f64,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Dopri5Options {
            rtol: 1e-8,
            atol: 1e-10,
            h_init_s: None,
            h_max_s: None,
            max_steps: 10_000_000,
            event_tol_s: 1e-13,
        }
    }
}

/// Which sign changes of an event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either way.
    Either,
}

/// A boxed event function `g(t_s, y)`.
pub type EventFn<'a, const N: usize> = Box<dyn Fn(f64, &[f64; N]) -> f64 + 'a>;

/// A scalar event function `g(t, y)` whose zeros are located.
pub struct Event<'a, const N: usize> {
    /// The function; its sign changes are the events.
    pub g: EventFn<'a, N>,
    /// Which sign changes count.
    pub direction: Direction,
    /// `true`: stop the solve at this event; `false`: report it to the observer and go on.
    pub terminal: bool,
}

impl<'a, const N: usize> Event<'a, N> {
    /// A terminal event.
    pub fn terminal(direction: Direction, g: impl Fn(f64, &[f64; N]) -> f64 + 'a) -> Self {
        Event {
            g: Box::new(g),
            direction,
            terminal: true,
        }
    }
    /// A non-terminal (monitoring) event.
    pub fn monitor(direction: Direction, g: impl Fn(f64, &[f64; N]) -> f64 + 'a) -> Self {
        Event {
            g: Box::new(g),
            direction,
            terminal: false,
        }
    }
}

impl<const N: usize> fmt::Debug for Event<'_, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// The continuous extension of one accepted step, valid on `[t0_s, t1_s]` (`t1_s` is cut back
/// to the event time on the step that ends at a terminal event).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    pub t0_s: f64,
    pub t1_s: f64,
    h_s: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// The interpolated state at `t_s` (4th order, continuous across steps).
    pub fn eval(&self, t_s: f64) -> [f64; N] {
        let th = (t_s - self.t0_s) / self.h_s;
        let th1 = 1.0 - th;
        let mut y = [0.0; N];
        for (i, yi) in y.iter_mut().enumerate() {
            let r = &self.r;
            *yi = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
        }
        y
    }
}

/// Receives the solution as it is computed.
pub trait Observer<const N: usize> {
    /// After every accepted step, with its dense output (on the last step only up to the
    /// terminal event).
    fn step(&mut self, _dense: &DenseStep<N>) {}
    /// At every located non-terminal event (in time order, before the `step` call of the step
    /// that contains it).
    fn event(&mut self, _index: usize, _t_s: f64, _y: &[f64; N]) {}
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;
impl<const N: usize> Observer<N> for NoObserver {}

/// Why [`solve`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The end time was reached.
    End,
    /// A terminal event fired: its index in the event slice.
    Event { index: usize },
}

/// Counters of one [`solve`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub rhs_evals: usize,
}

/// The result of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<const N: usize> {
    /// Final time (the end time or the event time).
    pub t_s: f64,
    /// State at `t_s`.
    pub y: [f64; N],
    pub stop: Stop,
    /// The step size the controller would take next (a good first step for a restart in the
    /// same regime).
    pub h_next_s: f64,
    pub stats: Stats,
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order weights minus 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's DOPRI5 defaults).
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2; // smallest ratio h_new / h
const FAC_MAX: f64 = 10.0; // largest ratio h_new / h
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;

/// `y + h * sum(a_k * k_k)`.
#[inline]
fn combo<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = 0.0;
        for (a, k) in terms {
            s += a * k[i];
        }
        *o += h * s;
    }
    out
}

fn all_finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// One trial step: the 5th-order solution `y1` and the seven stages (`k[6] = f(t + h, y1)`).
struct Trial<const N: usize> {
    y1: [f64; N],
    k: [[f64; N]; 7],
}

fn trial_step<const N: usize, F>(f: &mut F, t: f64, y: &[f64; N], k1: &[f64; N], h: f64) -> Trial<N>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let k2 = f(t + C2 * h, &combo(y, h, &[(A21, k1)]));
    let k3 = f(t + C3 * h, &combo(y, h, &[(A31, k1), (A32, &k2)]));
    let k4 = f(
        t + C4 * h,
        &combo(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    );
    let k5 = f(
        t + C5 * h,
        &combo(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    );
    let k6 = f(
        t + h,
        &combo(
            y,
            h,
            &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ),
    );
    let y1 = combo(
        y,
        h,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = f(t + h, &y1);
    Trial {
        y1,
        k: [*k1, k2, k3, k4, k5, k6, k7],
    }
}

fn error_norm<const N: usize>(y0: &[f64; N], tr: &Trial<N>, h: f64, opts: &Dopri5Options) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let k = &tr.k;
    let mut sum = 0.0;
    for i in 0..N {
        let e = h
            * (E1 * k[0][i]
                + E3 * k[2][i]
                + E4 * k[3][i]
                + E5 * k[4][i]
                + E6 * k[5][i]
                + E7 * k[6][i]);
        let sc = opts.atol + opts.rtol * y0[i].abs().max(tr.y1[i].abs());
        sum += (e / sc) * (e / sc);
    }
    (sum / N as f64).sqrt()
}

fn dense_of<const N: usize>(t0: f64, y0: &[f64; N], tr: &Trial<N>, h: f64) -> DenseStep<N> {
    let k = &tr.k;
    let mut r = [[0.0; N]; 5];
    for i in 0..N {
        let ydiff = tr.y1[i] - y0[i];
        let bspl = h * k[0][i] - ydiff;
        r[0][i] = y0[i];
        r[1][i] = ydiff;
        r[2][i] = bspl;
        r[3][i] = ydiff - h * k[6][i] - bspl;
        r[4][i] = h
            * (D1 * k[0][i]
                + D3 * k[2][i]
                + D4 * k[3][i]
                + D5 * k[4][i]
                + D6 * k[5][i]
                + D7 * k[6][i]);
    }
    DenseStep {
        t0_s: t0,
        t1_s: t0 + h,
        h_s: h,
        r,
    }
}

/// Hairer's initial step estimate (`HINIT` of `DOPRI5`), for a positive direction.
fn initial_step<const N: usize, F>(
    f: &mut F,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    h_max: f64,
    opts: &Dopri5Options,
) -> f64
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let n = N.max(1) as f64;
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = opts.atol + opts.rtol * y0[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (y0[i] / sk).powi(2);
    }
    let (dnf, dny) = ((dnf / n).sqrt(), (dny / n).sqrt());
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = h.min(h_max);
    let y1 = combo(y0, h, &[(1.0, f0)]);
    let f1 = f(t0 + h, &y1);
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = opts.atol + opts.rtol * y0[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = (der2 / n).sqrt() / h;
    let der12 = der2.abs().max(dnf);
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(0.2)
    };
    (100.0 * h).min(h1).min(h_max)
}

fn sign(v: f64) -> i8 {
    if v > 0.0 {
        1
    } else if v < 0.0 {
        -1
    } else {
        0
    }
}

/// Integrate `y' = f(t, y)` from `(t0_s, y0)` towards `t_end_s > t0_s`, stopping early at the
/// first terminal event.
///
/// `f` returns the derivative; `events` are checked after every accepted step; `observer` sees
/// every accepted step and every non-terminal event.
pub fn solve<const N: usize, F>(
    mut f: F,
    t0_s: f64,
    y0: [f64; N],
    t_end_s: f64,
    events: &[Event<'_, N>],
    opts: &Dopri5Options,
    observer: &mut dyn Observer<N>,
) -> Result<Solution<N>, Dopri5Error>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let bad = |reason: &str| {
        Err(Dopri5Error::InvalidOptions {
            reason: reason.to_string(),
        })
    };
    if !(opts.rtol.is_finite() && opts.rtol > 0.0 && opts.atol.is_finite() && opts.atol >= 0.0) {
        return bad("rtol must be finite and > 0, atol finite and >= 0");
    }
    if !(opts.event_tol_s.is_finite() && opts.event_tol_s > 0.0) {
        return bad("event_tol_s must be finite and > 0");
    }
    if !(t0_s.is_finite() && t_end_s.is_finite() && t_end_s >= t0_s) {
        return bad("times must be finite with t_end_s >= t0_s");
    }
    if !all_finite(&y0) {
        return Err(Dopri5Error::NonFinite { t_s: t0_s });
    }
    let mut stats = Stats::default();
    let span = t_end_s - t0_s;
    let h_max = opts.h_max_s.unwrap_or(span).min(span).abs();
    let mut t = t0_s;
    let mut y = y0;
    let mut g_prev: Vec<f64> = events.iter().map(|e| (e.g)(t, &y)).collect();
    if span == 0.0 {
        return Ok(Solution {
            t_s: t,
            y,
            stop: Stop::End,
            h_next_s: 0.0,
            stats,
        });
    }
    let mut k1 = f(t, &y);
    stats.rhs_evals += 1;
    if !all_finite(&k1) {
        return Err(Dopri5Error::NonFinite { t_s: t });
    }
    let mut h = match opts.h_init_s {
        Some(h0) if h0.is_finite() && h0 > 0.0 => h0.min(h_max),
        Some(_) => return bad("h_init_s must be finite and > 0"),
        None => {
            stats.rhs_evals += 1;
            initial_step(&mut f, t, &y, &k1, h_max, opts)
        }
    };
    let mut fac_old: f64 = 1e-4;
    let mut last_rejected = false;
    let mut hits: Vec<(f64, usize)> = Vec::with_capacity(events.len());
    loop {
        if stats.accepted_steps + stats.rejected_steps >= opts.max_steps {
            return Err(Dopri5Error::TooManySteps {
                max_steps: opts.max_steps,
                t_s: t,
            });
        }
        let mut last = false;
        if t + 1.01 * h >= t_end_s {
            h = t_end_s - t;
            last = true;
        }
        if h <= 10.0 * f64::EPSILON * t.abs().max(1e-300) {
            return Err(Dopri5Error::StepSizeTooSmall { t_s: t, h_s: h });
        }
        let tr = trial_step(&mut f, t, &y, &k1, h);
        stats.rhs_evals += 6;
        let err = error_norm(&y, &tr, h, opts);
        if !err.is_finite() || !all_finite(&tr.y1) {
            // Treat as a strong rejection.
            stats.rejected_steps += 1;
            h *= FAC_MIN;
            last_rejected = true;
            continue;
        }
        let fac11 = err.powf(EXPO1);
        let fac = (fac11 / fac_old.powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        let mut h_new = h / fac;
        if err > 1.0 {
            stats.rejected_steps += 1;
            h /= (fac11 / SAFE).min(1.0 / FAC_MIN);
            last_rejected = true;
            continue;
        }
        // Accepted.
        stats.accepted_steps += 1;
        fac_old = err.max(1e-4);
        if last_rejected {
            h_new = h_new.min(h);
        }
        last_rejected = false;
        h_new = h_new.min(h_max);
        let t1 = if last { t_end_s } else { t + h };
        let mut dense = dense_of(t, &y, &tr, h);
        dense.t1_s = t1;

        // Events.
        hits.clear();
        let mut g_new: Vec<f64> = Vec::with_capacity(events.len());
        for (i, ev) in events.iter().enumerate() {
            let gn = (ev.g)(t1, &tr.y1);
            g_new.push(gn);
            let sp = sign(g_prev[i]);
            let sn = sign(gn);
            if sp == 0 || sn == sp {
                continue;
            }
            let ok = match ev.direction {
                Direction::Rising => sp < 0,
                Direction::Falling => sp > 0,
                Direction::Either => true,
            };
            if !ok {
                continue;
            }
            let te = if sn == 0 {
                t1
            } else {
                let mut gt = |tt: f64| (ev.g)(tt, &dense.eval(tt));
                crate::brent::brent(&mut gt, t, t1, g_prev[i], gn, opts.event_tol_s).clamp(t, t1)
            };
            hits.push((te, i));
        }
        hits.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let first_terminal = hits.iter().copied().find(|&(_, i)| events[i].terminal);
        for &(te, i) in &hits {
            if let Some((tt, _)) = first_terminal
                && te > tt
            {
                break;
            }
            if !events[i].terminal {
                observer.event(i, te, &dense.eval(te));
            }
        }
        if let Some((te, index)) = first_terminal {
            dense.t1_s = te;
            observer.step(&dense);
            let he = te - t;
            let ye = if he <= 0.0 {
                y
            } else if te >= t1 {
                tr.y1
            } else {
                stats.rhs_evals += 6;
                trial_step(&mut f, t, &y, &k1, he).y1
            };
            return Ok(Solution {
                t_s: te,
                y: ye,
                stop: Stop::Event { index },
                h_next_s: h_new,
                stats,
            });
        }
        observer.step(&dense);
        // A function that was zero stays unarmed until it is nonzero: simply carry the new
        // values over (a zero carried over is skipped by the `sp == 0` test above).
        g_prev.copy_from_slice(&g_new);
        t = t1;
        y = tr.y1;
        k1 = tr.k[6];
        if last {
            return Ok(Solution {
                t_s: t,
                y,
                stop: Stop::End,
                h_next_s: h_new,
                stats,
            });
        }
        h = h_new;
    }
}
