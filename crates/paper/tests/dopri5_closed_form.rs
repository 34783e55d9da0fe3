//! The Dormand–Prince 5(4) integrator against problems with closed-form solutions.
//!
//! * harmonic oscillator `x'' = -w^2 x`: after ten periods the state returns to its start, the
//!   energy `(v^2 + w^2 x^2) / 2` is conserved, and the zeros of `x` (located as events on the
//!   dense output) fall at `(pi/2 + k pi) / w`;
//! * exponential decay `y' = -lambda y`: `y(t) = exp(-lambda t)` at the end and on the dense
//!   output in between;
//! * a body falling from height `h`: the terminal event `z = 0` is at `sqrt(2 h / g)` (the
//!   solution is a quadratic, which DOPRI5 and its dense output reproduce exactly, so the only
//!   error is the root finder's);
//! * bookkeeping: FSAL costs 6 right-hand-side calls per step, a function that starts at zero
//!   does not fire at the start, direction filters.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use sandhopper_paper::dopri5::{
    DenseStep, Direction, Dopri5Error, Dopri5Options, Event, NoObserver, Observer, Stop, solve,
};
use std::f64::consts::PI;

fn tight() -> Dopri5Options {
    Dopri5Options {
        rtol: 1e-11,
        atol: 1e-13,
        ..Dopri5Options::default()
    }
}

#[derive(Default)]
struct Recorder {
    events: Vec<(usize, f64, [f64; 2])>,
    steps: Vec<DenseStep<2>>,
}

impl Observer<2> for Recorder {
    fn step(&mut self, dense: &DenseStep<2>) {
        self.steps.push(*dense);
    }
    fn event(&mut self, index: usize, t_s: f64, y: &[f64; 2]) {
        self.events.push((index, t_s, *y));
    }
}

#[test]
fn harmonic_oscillator_period_energy_and_phase() {
    let w = 2.0;
    let periods = 10.0;
    let t_end = periods * 2.0 * PI / w;
    let events = [Event::monitor(Direction::Either, |_, y: &[f64; 2]| y[0])];
    let mut rec = Recorder::default();
    let sol = solve(
        |_, y: &[f64; 2]| [y[1], -w * w * y[0]],
        0.0,
        [1.0, 0.0],
        t_end,
        &events,
        &tight(),
        &mut rec,
    )
    .unwrap();
    assert_eq!(sol.stop, Stop::End);
    assert_eq!(sol.t_s, t_end);
    assert!((sol.y[0] - 1.0).abs() < 1e-8, "x = {}", sol.y[0]);
    assert!(sol.y[1].abs() < 1e-8 * w, "v = {}", sol.y[1]);
    // Energy on every step end and on the dense output at mid-step.
    let e0 = 0.5 * w * w;
    for s in &rec.steps {
        for t in [0.5 * (s.t0_s + s.t1_s), s.t1_s] {
            let y = s.eval(t);
            let e = 0.5 * (y[1] * y[1] + w * w * y[0] * y[0]);
            assert!(
                (e - e0).abs() < 1e-8 * e0,
                "energy drift {} at t={t}",
                e - e0
            );
        }
    }
    // Zeros of cos(w t): 2 per period, at (pi/2 + k pi) / w.
    assert_eq!(rec.events.len(), 2 * periods as usize);
    for (k, (_, t, y)) in rec.events.iter().enumerate() {
        let exact = (PI / 2.0 + k as f64 * PI) / w;
        assert!((t - exact).abs() < 1e-9, "zero {k}: {t} vs {exact}");
        assert!(y[0].abs() < 1e-9);
    }
}

#[test]
fn direction_filters_and_terminal_events() {
    // x = cos t: falling zero at pi/2, rising zero at 3 pi/2.
    let f = |_: f64, y: &[f64; 2]| [y[1], -y[0]];
    let rising = [Event::terminal(Direction::Rising, |_, y: &[f64; 2]| y[0])];
    let sol = solve(f, 0.0, [1.0, 0.0], 10.0, &rising, &tight(), &mut NoObserver).unwrap();
    assert_eq!(sol.stop, Stop::Event { index: 0 });
    assert!((sol.t_s - 1.5 * PI).abs() < 1e-10, "{}", sol.t_s);
    // At the event the state is the 5th-order step solution: x ~ 0, v = -sin(3pi/2) = 1.
    assert!(sol.y[0].abs() < 1e-10 && (sol.y[1] - 1.0).abs() < 1e-9);
    let falling = [
        Event::monitor(Direction::Rising, |_, y: &[f64; 2]| y[1]),
        Event::terminal(Direction::Falling, |_, y: &[f64; 2]| y[0]),
    ];
    let mut rec = Recorder::default();
    let sol = solve(f, 0.0, [1.0, 0.0], 10.0, &falling, &tight(), &mut rec).unwrap();
    assert_eq!(sol.stop, Stop::Event { index: 1 });
    assert!((sol.t_s - 0.5 * PI).abs() < 1e-10);
    // v = -sin t starts at 0: not armed at t = 0, and it does not rise before pi/2.
    assert!(rec.events.is_empty());
    // The last dense step is cut at the event.
    assert_eq!(rec.steps.last().map(|s| s.t1_s), Some(sol.t_s));
}

#[test]
fn exponential_decay_end_and_dense_output() {
    let lambda = 3.0;
    let mut rec = Recorder::default();
    let sol = solve(
        |_, y: &[f64; 2]| [-lambda * y[0], -y[1]],
        0.0,
        [1.0, 2.0],
        4.0,
        &[],
        &Dopri5Options {
            rtol: 1e-10,
            atol: 1e-14,
            ..Dopri5Options::default()
        },
        &mut rec,
    )
    .unwrap();
    let exact = (-lambda * 4.0_f64).exp();
    assert!(((sol.y[0] - exact) / exact).abs() < 1e-8, "{}", sol.y[0]);
    assert!(((sol.y[1] - 2.0 * (-4.0_f64).exp()) / sol.y[1]).abs() < 1e-8);
    for s in &rec.steps {
        for th in [0.1, 0.37, 0.5, 0.81] {
            let t = s.t0_s + th * (s.t1_s - s.t0_s);
            let e = (-lambda * t).exp();
            let y = s.eval(t);
            assert!(
                ((y[0] - e) / e).abs() < 1e-8,
                "dense at t={t}: {} vs {e}",
                y[0]
            );
        }
    }
    // FSAL: 6 new evaluations per step, plus the first stage and Hairer's initial-step probe.
    let st = sol.stats;
    assert_eq!(
        st.rhs_evals,
        6 * (st.accepted_steps + st.rejected_steps) + 2
    );
}

/// Global error falls with the tolerance (5th-order local solution).
#[test]
fn error_falls_with_tolerance() {
    let err = |rtol: f64| {
        let sol = solve(
            |_, y: &[f64; 2]| [y[1], -y[0]],
            0.0,
            [1.0, 0.0],
            20.0,
            &[],
            &Dopri5Options {
                rtol,
                atol: rtol * 1e-2,
                ..Dopri5Options::default()
            },
            &mut NoObserver,
        )
        .unwrap();
        ((sol.y[0] - 20.0_f64.cos()).powi(2) + (sol.y[1] + 20.0_f64.sin()).powi(2)).sqrt()
    };
    let (e4, e7, e10) = (err(1e-4), err(1e-7), err(1e-10));
    assert!(e4 > 30.0 * e7 && e7 > 30.0 * e10, "{e4} {e7} {e10}");
    assert!(e10 < 1e-8);
}

fn falling_body_hit(h: f64, g: f64, rtol: f64) -> (f64, [f64; 2]) {
    let events = [Event::terminal(Direction::Falling, |_, y: &[f64; 2]| y[0])];
    let sol = solve(
        |_, y: &[f64; 2]| [y[1], -g],
        0.0,
        [h, 0.0],
        1e3,
        &events,
        &Dopri5Options {
            rtol,
            atol: rtol * 1e-3,
            ..Dopri5Options::default()
        },
        &mut NoObserver,
    )
    .unwrap();
    assert_eq!(sol.stop, Stop::Event { index: 0 });
    (sol.t_s, sol.y)
}

#[test]
fn falling_body_hits_ground_at_sqrt_2h_over_g() {
    let (h, g) = (2.0, 9.81);
    let (t, y) = falling_body_hit(h, g, 1e-8);
    let exact = (2.0 * h / g).sqrt();
    assert!((t - exact).abs() < 1e-10, "{t} vs {exact}");
    assert!(y[0].abs() < 1e-12);
    assert!((y[1] + g * exact).abs() < 1e-9);
}

#[test]
fn zero_at_start_is_not_an_event() {
    // Thrown up from z = 0 with v0: the event z = 0 (either way) is the landing at 2 v0 / g.
    let (v0, g) = (3.0, 9.81);
    let events = [Event::terminal(Direction::Either, |_, y: &[f64; 2]| y[0])];
    let sol = solve(
        |_, y: &[f64; 2]| [y[1], -g],
        0.0,
        [0.0, v0],
        10.0,
        &events,
        &tight(),
        &mut NoObserver,
    )
    .unwrap();
    assert_eq!(sol.stop, Stop::Event { index: 0 });
    assert!((sol.t_s - 2.0 * v0 / g).abs() < 1e-10, "{}", sol.t_s);
}

#[test]
fn invalid_options_are_errors() {
    let f = |_: f64, y: &[f64; 1]| [-y[0]];
    for o in [
        Dopri5Options {
            rtol: 0.0,
            ..Dopri5Options::default()
        },
        Dopri5Options {
            atol: f64::NAN,
            ..Dopri5Options::default()
        },
        Dopri5Options {
            event_tol_s: 0.0,
            ..Dopri5Options::default()
        },
    ] {
        assert!(matches!(
            solve(f, 0.0, [1.0], 1.0, &[], &o, &mut NoObserver),
            Err(Dopri5Error::InvalidOptions { .. })
        ));
    }
    assert!(matches!(
        solve(
            f,
            1.0,
            [1.0],
            0.0,
            &[],
            &Dopri5Options::default(),
            &mut NoObserver
        ),
        Err(Dopri5Error::InvalidOptions { .. })
    ));
    let blow_up = solve(
        |_, y: &[f64; 1]| [y[0] * y[0]],
        0.0,
        [1.0],
        2.0,
        &[],
        &Dopri5Options::default(),
        &mut NoObserver,
    );
    assert!(blow_up.is_err(), "y' = y^2 blows up at t = 1: {blow_up:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// For any height, gravity and tolerance the located impact time is sqrt(2h/g).
    #[test]
    fn falling_body_event_time(h in 0.01f64..100.0, g in 0.1f64..30.0, lr in -10.0f64..-4.0) {
        let (t, _) = falling_body_hit(h, g, 10f64.powf(lr));
        let exact = (2.0 * h / g).sqrt();
        prop_assert!((t - exact).abs() < 1e-10 * exact.max(1.0), "{} vs {}", t, exact);
    }
}
