//! Settle before firing (`hopper.settle_before_fire`): the hopper sinks to rest in the sand under
//! its own weight with the spring held at its precompression, then fires.
//!
//! At t = 0 the spring joint's axis is held by the limits `[x0, x0]` at the deflection it starts
//! with (`x0 = -d`, the precompression), and its spring-damper motor is switched off: the two
//! bodies move as one, and the joint's constraint force does no work (the relative velocity
//! along the axis stays zero). The spring is not marked locked, so its energy `ks x0^2 / 2`
//! stays on the books unchanged; any change of `ks x^2 / 2` by the constraint's error is booked
//! to the damper line like any other spring flow ([`super::books`]), so the books close through
//! the hold. The lock watch and the tracker are off while held.
//!
//! The hold ends when every dynamic body has moved slower than `stop.settle_speed_m_per_s` for
//! [`SETTLE_TIME_S`] (the traverse's and `stop.at = "settle"`'s rest), or after
//! `hopper.settle_max_s`: then the limits come off, the motor comes back ([`unlock_spring`]),
//! and the run starts over from there: the tracker (rise, sinkage, release time) and the lock
//! watch restart on the settled state, so `max_body_rise_m` is counted from the settled body.
//!
//! A horizontal plate of area `A` in `rft` comes to rest where the sand carries the weight
//! (physics.md: the vertical force on a plate moving down at depth `D` is `zeta A D` at 90 deg,
//! the generic coefficients' `alpha_z`), at `D >= m g / (zeta A)`; dropped from a height `h`
//! above the surface it cannot go deeper than the depth where the sand's work `zeta A D^2 / 2`
//! has taken the potential energy `m g (h + D)`, which the tests check.

use super::rearm::unlock_spring;
use super::stop::SETTLE_TIME_S;
use crate::coupling::deepest_vertex_depth_m;
use crate::world::SimWorld;
use rapier3d_f64::prelude::*;

/// A hold in progress, or the record of one that ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// Longest hold, s.
    pub max_s: f64,
    /// Since when every dynamic body has been below the settle speed, s.
    rest_since_s: Option<f64>,
    /// When the spring was released, s (`None` while held).
    pub released_s: Option<f64>,
    /// Whether it came to rest (false: released at `max_s`).
    pub at_rest: bool,
    /// Depth of the stepper's lowest point at the release, m.
    pub depth_m: f64,
}

impl Hold {
    /// Hold the spring at the deflection it has now, for at most `max_s`. `None` without a
    /// spring (nothing to hold, the hopper fires at once).
    pub fn start(w: &mut SimWorld, max_s: f64) -> Option<Hold> {
        let x0 = super::lock::spring_state(w)?.deflection_m;
        let s = w.spring.as_ref()?;
        if s.locked {
            return None;
        }
        let j = w.phys.impulse_joints.get_mut(s.handle, true)?;
        j.data
            .set_motor(JointAxis::LinX, 0.0, 0.0, 0.0, 0.0)
            .set_motor_max_force(JointAxis::LinX, 0.0)
            .set_limits(JointAxis::LinX, [x0, x0]);
        Some(Hold {
            max_s,
            rest_since_s: None,
            released_s: None,
            at_rest: false,
            depth_m: f64::NAN,
        })
    }

    /// Whether the spring is still held.
    pub fn holding(&self) -> bool {
        self.released_s.is_none()
    }

    /// After the step that ended at `t_s`: release the spring once at rest or at `max_s`.
    /// Returns true at the release.
    pub fn observe(&mut self, w: &mut SimWorld, t_s: f64, settle_speed_m_per_s: f64) -> bool {
        if !self.holding() {
            return false;
        }
        if w.top_speed_m_per_s() < settle_speed_m_per_s {
            self.rest_since_s.get_or_insert(t_s);
        } else {
            self.rest_since_s = None;
        }
        let rested = self
            .rest_since_s
            .is_some_and(|s0| t_s - s0 >= SETTLE_TIME_S - 1e-12);
        if !rested && t_s < self.max_s - 1e-12 {
            return false;
        }
        self.at_rest = rested;
        self.released_s = Some(t_s);
        self.depth_m = w
            .bodies
            .first()
            .and_then(|b| {
                w.phys
                    .bodies
                    .get(b.handle)
                    .map(|rb| deepest_vertex_depth_m(rb, b, &w.inputs.terrain))
            })
            .unwrap_or(f64::NAN);
        unlock_spring(w);
        true
    }
}

#[cfg(test)]
mod tests {
    use crate::run::books::spring_energy_j;
    use crate::run::test_support::{set_motion, world_of};
    use crate::run::{Run, RunOptions, coupling_of};
    use std::ops::ControlFlow;

    /// The Table 1 hopper (0.09 kg, a horizontal 8 x 6 cm plate, `ks` 1025 N/m, `d` 37 mm).
    const WEIGHT_N: f64 = 0.09 * 9.81;
    const AREA_M2: f64 = 0.08 * 0.06;
    const SPRING_J: f64 = 0.5 * 1025.0 * 0.037 * 0.037;

    struct Outcome {
        hold: super::Hold,
        spring_at_release_j: f64,
        max_residual_j: f64,
        rise_m: f64,
        released_before_lock: bool,
    }

    /// Run to the apex from the hopper lifted by `lift_m`, holding before firing.
    fn run_held(sets: &[&str], lift_m: f64) -> Outcome {
        let mut sets = sets.to_vec();
        sets.push("hopper.settle_before_fire=true");
        let mut w = world_of("", &sets);
        set_motion(&mut w, lift_m, 0.0);
        let c = coupling_of(&w);
        let mut run = Run::start(w, c, &mut RunOptions::default()).expect("bodies");
        assert!(
            run.plugins
                .get::<super::Hold>()
                .is_some_and(|h| h.holding()),
            "held at the start"
        );
        let (mut spring_at_release_j, mut max_residual_j) = (f64::NAN, 0.0f64);
        while let ControlFlow::Continue(()) = run.advance(None) {
            max_residual_j = max_residual_j.max(run.books.now.residual_j.abs());
            if spring_at_release_j.is_nan()
                && run
                    .plugins
                    .get::<super::Hold>()
                    .is_some_and(|h| !h.holding())
            {
                spring_at_release_j = spring_energy_j(&run.w);
            }
        }
        assert!(run.error().is_none(), "{:?}", run.error());
        let hold = *run.plugins.get::<super::Hold>().expect("hold");
        Outcome {
            hold,
            spring_at_release_j,
            max_residual_j,
            rise_m: run.tracker.max_rise_m,
            released_before_lock: run
                .tracker
                .release_time_s
                .is_some_and(|t| t > hold.released_s.unwrap_or(f64::INFINITY)),
        }
    }

    /// Dropped from 0.5 mm above the surface, the plate (`rft`, `zeta` 2) comes to rest where
    /// the sand carries the weight: at least `D_s = m g / (zeta A)` (physics.md: `F_z = zeta 1e6
    /// A D` for a horizontal plate pushed down), and no deeper than where the sand's work
    /// `zeta A D^2 / 2` has taken the potential energy `m g (h + D)`. The held spring does no
    /// work (its energy at the release is `ks d^2 / 2`), the books close, and it fires.
    #[test]
    fn settles_where_the_sand_carries_the_weight_then_fires() {
        let k = 2.0e6 * AREA_M2;
        let (h, z0) = (0.0005, 0.001);
        let d_s = WEIGHT_N / k;
        let d_max = (WEIGHT_N + (WEIGHT_N * WEIGHT_N + 2.0 * k * WEIGHT_N * h).sqrt()) / k;
        let o = run_held(&[], z0 + h);
        assert!(o.hold.at_rest, "came to rest before settle_max_s");
        let d = o.hold.depth_m;
        assert!(
            d >= 0.98 * d_s && d <= 1.02 * d_max,
            "rest depth {d} outside [{d_s}, {d_max}]"
        );
        assert!(
            k * d >= 0.98 * WEIGHT_N,
            "the sand carries the weight at rest"
        );
        assert!(
            (o.spring_at_release_j - SPRING_J).abs() < 1e-4 * SPRING_J,
            "spring energy at release {} vs ks d^2 / 2 = {SPRING_J}",
            o.spring_at_release_j
        );
        assert!(
            o.max_residual_j < 5e-3 * SPRING_J,
            "books {}",
            o.max_residual_j
        );
        assert!(o.released_before_lock, "the lock comes after the release");
        assert!(o.rise_m > 0.01, "it fired: rise {}", o.rise_m);
    }

    /// The calibrated elasto-plastic sand (`zeta` 10.13, r = 1) starting at 1 mm already carries
    /// the weight (`zeta A z0` = 48.6 N >> 0.88 N): the hold ends after the settle time with
    /// the plate where it started, and the books (sand store included) close.
    #[test]
    fn calibrated_sand_holds_at_the_start_depth_and_books_close() {
        let o = run_held(
            &["medium.zeta=10.13", "medium.recoverable_fraction=1.0"],
            0.0,
        );
        assert!(o.hold.at_rest);
        let released = o.hold.released_s.expect("released");
        assert!(
            released < 2.0 * super::SETTLE_TIME_S,
            "released at {released}"
        );
        assert!(
            (o.hold.depth_m - 0.001).abs() < 1e-4,
            "depth {}",
            o.hold.depth_m
        );
        assert!(
            o.max_residual_j < 5e-3 * SPRING_J,
            "books {}",
            o.max_residual_j
        );
        assert!(o.rise_m > 0.3, "rise {}", o.rise_m);
    }

    /// Released at `settle_max_s` when it cannot come to rest in time.
    #[test]
    fn released_at_the_max_hold_time() {
        let o = run_held(&["hopper.settle_max_s=0.01"], 0.02);
        assert!(!o.hold.at_rest);
        let t = o.hold.released_s.expect("released");
        assert!((t - 0.01).abs() < 1e-4, "released at {t}");
    }
}
