//! Stage 1: choose the step.
//!
//! `dt_contact` while any body approaching the sand is within `flight_margin` (plus two flight
//! steps of the vertical travel of its lowest-moving point) of the surface (the local surface
//! under its bounding box, vertically, on a hillside or heightfield), while a body rising
//! clear of it is within one flight step's fall under gravity, while the spring is unlocked, or
//! while a prescribed motion runs; `dt_flight` otherwise. In flight only gravity and the locked
//! joint act: rapier's symplectic Euler is exact for the velocity, its position lag
//! `g dt^2 / 2` per step is taken back after each flight step ([`super::sand::correct_flight_lag`]),
//! and the joint is a rigid constraint, so the large step is stable and exact for the
//! translation (the attitude actuator's torque, explicit, is first order in it). The sand force and the free spring are stiff (a
//! stepper in sand oscillates with periods of a few ms) and the implicit motor resistance, though
//! unconditionally stable, is first order: they get the small step.
//!
//! Two events shorten or lengthen it:
//!
//! * **The lock.** While the spring extends towards natural length (`x < 0`, `v_rel > 0`,
//!   [`super::lock`]) the step is at most `-x / v_rel` (at least `1e-3 dt_contact`), so a step
//!   ends at the lock instead of up to one step past it. Locking a fraction of a step late
//!   changed the launch by a sawtooth in `dt` (the rise of the 45-deg paper hop moved by up to
//!   0.12 % between neighbouring steps); with the step ending there the rise converges smoothly,
//!   first order (BENCHMARKS.md, the convergence table).
//! * **Held at rest.** After a step that left the (one) dynamic body at rest and held by the sand's
//!   implicit resistance with room to spare ([`crate::coupling::Coupling::held`]: speeds below
//!   1e-5 m/s, every motor's impulse below 0.9 of its cap times the step, nothing explicit, the
//!   spring locked or absent, no drive, one body: with a joint between two bodies any change of
//!   step kicks the resting body on it), the next step is twice the last, up to
//!   `solver.dt_held_s`, and ends no later than `stop.t_max_s`. Nothing moves, so the step
//!   makes no error: gravity's impulse `m g dt` and the motor's opposite impulse scale
//!   together. The first step after anything changes (a body moving, a motor at its cap, the
//!   spring freed, a drive or an external wrench set) is the contact step again.
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | contact step (`solver.dt_contact_s`) | `dt_contact` | s |
//! | flight step (`solver.dt_flight_s` times `sqrt(9.81 / g)`, [`crate::inputs::flight_step_s`]) | `dt_flight` | s |
//! | approach margin (`solver.flight_margin_m`) | `flight_margin` | m |
//! | longest step held at rest (`solver.dt_held_s`) | `dt_held` | s |
//! | gravity | `g` | m/s^2 |

use crate::coupling::within_of_surface;
use crate::inputs::StepSizes;
use crate::world::{SimBody, SimWorld, v3};
use rapier3d_f64::prelude::*;

/// The step chosen for the coming rapier step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepChoice {
    pub dt_s: f64,
    /// Near the sand (or the spring free, or a prescribed motion): the contact step.
    pub near: bool,
}

/// Choose the coming step from the world's state.
pub fn choose(w: &SimWorld) -> StepChoice {
    let spring_free = w.spring.as_ref().is_some_and(|s| !s.locked);
    let mut near = w.inputs.motion.is_some() || spring_free;
    let steps = &w.inputs.steps;
    for b in &w.bodies {
        if let Some(rb) = w.phys.bodies.get(b.handle)
            && within_of_surface(
                rb,
                b,
                &w.inputs.terrain,
                approach_margin_m(rb, b, steps, w.inputs.gravity_m_per_s2),
            )
        {
            near = true;
        }
    }
    let mut dt_s = if near {
        steps.contact_s
    } else {
        steps.flight_s
    };
    if let Some(t) = time_to_lock_s(w, steps.contact_s) {
        dt_s = dt_s.min(t);
    }
    StepChoice { dt_s, near }
}

/// The step after a step of `prev_s` that left every body held at rest by the sand
/// ([`crate::coupling::Coupling::held`]): twice `prev_s`, at most `solver.dt_held_s`, at least
/// the step [`choose`] gave, and ending no later than `stop.t_max_s`.
pub fn held_step_s(w: &SimWorld, choice: StepChoice, prev_s: f64, t_s: f64) -> f64 {
    let left = w.inputs.stop.t_max_s - t_s;
    let grown = (2.0 * prev_s).min(w.inputs.steps.held_s).max(choice.dt_s);
    if left > 0.0 { grown.min(left) } else { grown }
}

/// The step while a landed traverse hopper settles in the sand (before it is still):
/// `dt_contact 2^k` with the largest `k` that keeps every body point's travel in the step
/// within `travel_m` (`dt <= travel_m / s`, `s` the fastest point's speed, [`point_speed_m_per_s`]),
/// at least `dt_contact` and at most `dt_rest`. `travel_m = 0`: the contact step.
///
/// Settling, the spring is locked and every force on the bodies is an implicit motor (the
/// sand's resistance, [`crate::coupling`]) or gravity, so the step is stable at any size (the
/// re-arm takes `dt_rest` with the drive stroking at 0.19 m/s). What the step costs is
/// accuracy: the sand's caps are set from the pose at the start of the step, and RFT's stress
/// grows with depth, so the travel per step is what the step's error scales with (the paper's
/// plate 16 mm deep: 3e-5 m is 0.2 % of its depth). The impact itself (3 m/s) keeps the
/// contact step (3e-5 m at 1e-5 s); the rocking after it takes longer steps as it slows. Powers
/// of two keep the changes of step few: each change kicks the bodies on their joint a little
/// (~2e-5 m/s, [`crate::coupling::Coupling::held`]).
pub fn settle_step_s(w: &SimWorld, travel_m: f64, dt_contact_s: f64, dt_rest_s: f64) -> f64 {
    let s = point_speed_m_per_s(w);
    if travel_m <= 0.0 || dt_rest_s <= dt_contact_s || !s.is_finite() {
        return dt_contact_s;
    }
    let mut dt = dt_contact_s;
    while 2.0 * dt <= dt_rest_s && 2.0 * dt * s <= travel_m {
        dt *= 2.0;
    }
    if dt_rest_s * s <= travel_m {
        dt_rest_s
    } else {
        dt
    }
}

/// Fastest speed of any point of the dynamic bodies, m/s: per body its centre of mass's speed
/// plus its spin times the farthest a vertex can be from it.
pub fn point_speed_m_per_s(w: &SimWorld) -> f64 {
    w.bodies
        .iter()
        .filter(|b| !b.kinematic)
        .filter_map(|b| {
            let rb = w.phys.bodies.get(b.handle)?;
            Some(rb.linvel().length() + rb.angvel().length() * reach_m(b))
        })
        .fold(0.0, f64::max)
}

/// The farthest a vertex of `b` can be from its centre of mass, m (its mesh's radius about the
/// body origin plus the centre of mass's offset from it): a spin `omega` moves no point faster
/// than `omega` times this.
pub fn reach_m(b: &SimBody) -> f64 {
    b.facets.radius_m() + v3(b.local_com_m).length()
}

/// The step that ends at the spring's lock.
pub fn time_to_lock_s(w: &SimWorld, dt_contact_s: f64) -> Option<f64> {
    let s = w.spring.as_ref()?;
    if s.locked || !s.lock_at_natural_length {
        return None;
    }
    let st = super::lock::spring_state(w)?;
    let (x, v) = (st.deflection_m, st.rel_velocity_m_per_s);
    if !(x < 0.0 && v > 0.0) {
        return None;
    }
    let t = -x / v;
    Some(t.max(LOCK_STEP_FLOOR * dt_contact_s))
}

/// Shortest step that approaches the lock, in contact steps.
pub const LOCK_STEP_FLOOR: f64 = 1e-3;

/// How far above the surface a body still counts as near the sand (it gets the contact step).
///
/// A body whose every point rises (the centre of mass's vertical speed beats what the spin
/// can take off any vertex) cannot reach the sand within one flight step: gravity brings it
/// back by at most `g dt^2 / 2`, so it is near only within `g dt^2` of the surface. Any other
/// body is near within `flight_margin` plus two flight steps of the vertical travel of its
/// lowest-moving point.
pub fn approach_margin_m(rb: &RigidBody, b: &SimBody, steps: &StepSizes, g: f64) -> f64 {
    let dt = steps.flight_s;
    let vz_low = rb.linvel().z - rb.angvel().length() * reach_m(b);
    let fall = g.abs() * dt * dt;
    if vz_low > 0.0 {
        fall
    } else {
        steps.flight_margin_m + 2.0 * vz_low.abs() * dt + fall
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::{set_motion, world_of};

    /// The landing's step: the contact step doubled while every point's travel per step stays
    /// within `travel`, at most the rest step. Moving as one at `v` (no spin, so the point
    /// speed is `v`): `v` = 3 m/s (the impact) keeps 1e-5 s (3e-5 m per step); 0.5 m/s gives
    /// 4e-5 s (8e-5 s would travel 4e-5 m), 0.35 m/s 8e-5 s; 0.2 m/s gives 1e-4 s, the rest step, since
    /// 0.2 * 1e-4 = 2e-5 m fits; at rest the rest step; travel 0 the contact step.
    #[test]
    fn the_landing_step_keeps_the_travel_per_step() {
        let mut w = world_of("", &["hopper.precompression_m=0"]);
        let (dc, dr, travel) = (1e-5, 1e-4, 3e-5);
        for (v, want) in [
            (3.0, 1e-5),
            (1.2, 2e-5),
            (0.5, 4e-5),
            (0.35, 8e-5),
            (0.2, 1e-4),
        ] {
            set_motion(&mut w, 0.0, -v);
            assert!((point_speed_m_per_s(&w) - v).abs() < 1e-12);
            let dt = settle_step_s(&w, travel, dc, dr);
            assert!((dt - want).abs() < 1e-18, "{v} m/s: {dt} s, want {want} s");
            assert!(dt * v <= travel * (1.0 + 1e-12));
        }
        set_motion(&mut w, 0.0, 0.0);
        assert_eq!(settle_step_s(&w, travel, dc, dr), dr);
        set_motion(&mut w, 0.0, -0.5);
        assert_eq!(settle_step_s(&w, 0.0, dc, dr), dc);
        // A spin counts at the farthest vertex: 10 rad/s on a body reaching r m is 10 r m/s.
        set_motion(&mut w, 0.0, 0.0);
        let b = &w.bodies[1];
        let reach = reach_m(b);
        if let Some(rb) = w.phys.bodies.get_mut(b.handle) {
            rb.set_angvel(rapier3d_f64::glamx::DVec3::new(0.0, 10.0, 0.0), false);
        }
        assert!((point_speed_m_per_s(&w) - 10.0 * reach).abs() < 1e-12);
    }

    /// The hopper at t = 0: the stepper is buried and the spring is free, so the contact step.
    #[test]
    fn buried_stepper_gets_the_contact_step() {
        let w = world_of("", &[]);
        let c = choose(&w);
        assert!(c.near);
        assert_eq!(c.dt_s, w.inputs.steps.contact_s);
    }

    /// A locked hopper 1 m above the sand rising at 2 m/s is clear of it: the flight step. The
    /// same body falling at 2 m/s from 1 cm above is near: its margin is
    /// `5 mm + 2 (2 m/s) dt_flight + g dt_flight^2` = 5.8 mm above its lowest point's reach.
    #[test]
    fn flight_step_only_when_clear() {
        let mut w = world_of("", &["hopper.precompression_m=0"]);
        set_motion(&mut w, 1.0, 2.0);
        let c = choose(&w);
        assert!(!c.near);
        assert_eq!(c.dt_s, w.inputs.steps.flight_s);
        let steps = w.inputs.steps;
        let g = w.inputs.gravity_m_per_s2;
        let rb = w.phys.bodies.get(w.bodies[0].handle).cloned();
        let rb = rb.expect("stepper");
        let mut falling = rb.clone();
        falling.set_linvel(rapier3d_f64::glamx::DVec3::new(0.0, 0.0, -2.0), false);
        let m = approach_margin_m(&falling, &w.bodies[0], &steps, g);
        let want = steps.flight_margin_m + 2.0 * 2.0 * steps.flight_s + g * steps.flight_s.powi(2);
        assert!((m - want).abs() < 1e-15, "{m} vs {want}");
        let rising = approach_margin_m(&rb, &w.bodies[0], &steps, g);
        assert!((rising - g * steps.flight_s.powi(2)).abs() < 1e-15);
    }

    use crate::run::test_support::RESTING_PLATE;
    const RESTING_FOR_HALF_A_SECOND: &[&str] = &["stop.at=time", "stop.t_max_s=0.5"];

    /// A plate resting 5 mm deep under its own weight (0.157 N, far below its penetration
    /// resistance of ~48 N) is held: the step doubles from `dt_contact` (1e-5 s) to
    /// `dt_held` (1e-3 s) in 7 steps and then stays there, so 0.5 s take at most
    /// 7 + 0.5 / 1e-3 + 1 steps instead of 50 000; the plate does not move and the run ends
    /// exactly at `t_max`. A load beyond the resistance (a 100 N push down) drops the step back
    /// to `dt_contact` at once.
    #[test]
    fn held_plate_grows_the_step_and_drops_back() {
        use crate::run::{Run, RunOptions, coupling_of};
        use std::ops::ControlFlow;
        let w = crate::run::test_support::world_of_text(RESTING_PLATE, RESTING_FOR_HALF_A_SECOND);
        let (contact, held) = (w.inputs.steps.contact_s, w.inputs.steps.held_s);
        assert_eq!((contact, held), (1e-5, 1e-3));
        let c = coupling_of(&w);
        let mut run = Run::start(w, c, &mut RunOptions::default()).expect("run");
        let z = |r: &Run| {
            let rb = r.w.phys.bodies.get(r.w.bodies[0].handle).expect("stepper");
            rb.translation().z
        };
        let z0 = z(&run);
        while let ControlFlow::Continue(()) = run.advance(None) {}
        assert!(run.clock.step <= 7 + 500 + 1, "{} steps", run.clock.step);
        assert!(
            (run.clock.t_s - 0.5).abs() < 1e-12,
            "ended at {}",
            run.clock.t_s
        );
        assert!((z(&run) - z0).abs() < 1e-12, "moved {} m", z(&run) - z0);
        assert!(run.books.now.residual_j.abs() < 1e-12);

        let w = crate::run::test_support::world_of_text(
            RESTING_PLATE,
            &["stop.at=time", "stop.t_max_s=1.0"],
        );
        let c = coupling_of(&w);
        let mut run = Run::start(w, c, &mut RunOptions::default()).expect("run");
        for _ in 0..20 {
            let _ = run.advance(None);
        }
        let t = run.clock.t_s;
        let _ = run.advance(None);
        assert!((run.clock.t_s - t - held).abs() < 1e-15, "not grown");
        run.set_external_wrench(0, [0.0, 0.0, -100.0], [0.0; 3])
            .expect("wrench");
        for _ in 0..3 {
            let t = run.clock.t_s;
            let _ = run.advance(None);
            assert!(
                (run.clock.t_s - t - contact).abs() < 1e-15,
                "{}",
                run.clock.t_s - t
            );
        }
    }

    /// The step that reaches the lock ends at natural length: from the Table 1 hopper's
    /// deflection `x < 0` and extension rate `v > 0` the step is `-x / v` once that is shorter
    /// than `dt_contact` (and at least `1e-3 dt_contact`).
    #[test]
    fn the_step_ends_at_the_lock() {
        let mut w = world_of("", &[]);
        let hs = w.bodies[0].handle;
        let hb = w.bodies[1].handle;
        let x = crate::run::lock::spring_state(&w)
            .expect("spring")
            .deflection_m;
        assert!((x + 0.037).abs() < 1e-12, "{x}");
        // 37 mm short of natural length, extending at 1 m/s: 37 ms away, the contact step.
        let set_v = |w: &mut SimWorld, v: f64| {
            let b = w.phys.bodies.get_mut(hb).expect("body");
            b.set_linvel(rapier3d_f64::glamx::DVec3::new(0.0, 0.0, v), false);
            let s = w.phys.bodies.get_mut(hs).expect("stepper");
            s.set_linvel(rapier3d_f64::glamx::DVec3::ZERO, false);
        };
        set_v(&mut w, 1.0);
        assert_eq!(choose(&w).dt_s, w.inputs.steps.contact_s);
        let t = time_to_lock_s(&w, w.inputs.steps.contact_s).expect("approaching");
        assert!((t - 0.037).abs() < 1e-12, "{t}");
        // At 1e4 m/s: 3.7 us, shorter than the contact step.
        set_v(&mut w, 1e4);
        assert!((choose(&w).dt_s - 3.7e-6).abs() < 1e-15);
        // Compressing: no lock ahead.
        set_v(&mut w, -1.0);
        assert_eq!(time_to_lock_s(&w, 1e-5), None);
    }
}
