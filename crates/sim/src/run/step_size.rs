//! Stage 1: choose the step.
//!
//! `dt_contact` while any body approaching the sand is within `flight_margin` (plus two flight
//! steps of the vertical travel of its lowest-moving point) of the surface (the local surface
//! under its bounding box, vertically, on a hillside or heightfield), while a body rising
//! clear of it is within one flight step's fall under gravity, while the spring is unlocked, or
//! while a prescribed motion runs; `dt_flight` otherwise. In flight only gravity and the locked
//! joint act: rapier's symplectic Euler is exact for the velocity and lags the position by
//! `g t dt / 2`, and the joint is a rigid constraint, so the large step is stable and its error
//! small (0.03 % of a 0.6 m rise at 2e-4 s). The sand force and the free spring are stiff (a
//! stepper in sand oscillates with periods of a few ms) and the implicit motor resistance, though
//! unconditionally stable, is first order: they get the small step.
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | contact step (`solver.dt_contact_s`) | `dt_contact` | s |
//! | flight step (`solver.dt_flight_s` times `sqrt(9.81 / g)`, [`crate::inputs::flight_step_s`]) | `dt_flight` | s |
//! | approach margin (`solver.flight_margin_m`) | `flight_margin` | m |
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
    StepChoice {
        dt_s: if near {
            steps.contact_s
        } else {
            steps.flight_s
        },
        near,
    }
}

/// How far above the surface a body still counts as near the sand (it gets the contact step).
///
/// A body whose every point rises (the centre of mass's vertical speed beats what the spin
/// can take off any vertex) cannot reach the sand within one flight step: gravity brings it
/// back by at most `g dt^2 / 2`, so it is near only within `g dt^2` of the surface. Any other
/// body is near within `flight_margin` plus two flight steps of the vertical travel of its
/// lowest-moving point.
pub fn approach_margin_m(rb: &RigidBody, b: &SimBody, steps: &StepSizes, g: f64) -> f64 {
    let dt = steps.flight_s;
    let reach = b.facets.radius_m() + v3(b.local_com_m).length();
    let vz_low = rb.linvel().z - rb.angvel().length() * reach;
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
}
