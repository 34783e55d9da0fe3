//! The re-arm drive of a traverse: the spring compressed back to its precompression.
//!
//! The drive is a linear actuator between stepper and body along the hopper axis, in parallel
//! with the spring (a winch or a screw that pulls the body down onto the stepper and latches).
//! It is a second joint between the two bodies with the spring joint's frames and no locked
//! axis, whose `ForceBased` position motor on the axis is a servo of stiffness `K`
//! (`traverse.drive_stiffness_n_per_m`), critically damped for the pair's reduced mass
//! `mu = mb ms / (mb + ms)`, `C = 2 sqrt(K mu)`, implicit in rapier's solver (stable at any
//! step). Its target moves at constant speed from the deflection at the start, `x0` (natural
//! length, the lock's overshoot), to `-d` over the re-arm time `T`:
//!
//! ```text
//! x*(t) = x0 + (-d - x0) min(1, (t - t0) / T),    v*(t) = (-d - x0) / T while t - t0 < T.
//! ```
//!
//! Quasi-statically the drive and the spring cancel on each body (the stepper does not feel the
//! spring's `ks d` = 38 N): only the body's weight goes into the sand while the body is lowered.
//! At `t0 + T` the drive lets go (the joint is removed) and the spring launches the hop.
//!
//! Its work over a step is the kinetic energy its impulse `J` (on the body along `+a`) adds to
//! the relative motion, `J (v_rel0 + v_rel1) / 2` (as the spring-damper's, [`super::books`]):
//! about `ks d^2 / 2 - mb g d cos(tilt)` per re-arm (the body's descent helps).

use super::books::Books;
use super::lock::{SpringState, spring_state};
use crate::world::SimWorld;
use rapier3d_f64::prelude::*;

/// Sign of rapier's motor impulse as an impulse on body 2 (the body) along the axis (the
/// spring joint's, [`super::books`]).
const DRIVE_IMPULSE_SIGN: f64 = -1.0;

/// A re-arm in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rearm {
    joint: ImpulseJointHandle,
    t0_s: f64,
    x0_m: f64,
    target_m: f64,
    time_s: f64,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
    /// The spring's state at the start of the coming step.
    before: Option<SpringState>,
}

/// Unlock the spring (limits off, the spring-damper motor back on).
pub fn unlock_spring(w: &mut SimWorld) -> Option<()> {
    let s = w.spring.as_mut()?;
    let j = w.phys.impulse_joints.get_mut(s.handle, true)?;
    j.data.limit_axes.remove(JointAxesMask::LIN_X);
    j.data.limits[JointAxis::LinX as usize].impulse = 0.0;
    j.data
        .set_motor_model(JointAxis::LinX, MotorModel::ForceBased)
        .set_motor(
            JointAxis::LinX,
            0.0,
            0.0,
            s.stiffness_n_per_m,
            s.damping_n_s_per_m,
        )
        .set_motor_max_force(JointAxis::LinX, f64::MAX);
    s.locked = false;
    Some(())
}

impl Rearm {
    /// Unlock the spring and put the drive in at `t0_s`, to compress it to `precompression_m`
    /// over `time_s`. `None` without a spring and its bodies.
    pub fn start(
        w: &mut SimWorld,
        books: &mut Books,
        t0_s: f64,
        precompression_m: f64,
        time_s: f64,
        stiffness_n_per_m: f64,
    ) -> Option<Rearm> {
        unlock_spring(w)?;
        books.spring_unlocked(w);
        let s = w.spring.as_ref()?;
        let (hs, hb) = (w.bodies.first()?.handle, w.bodies.get(1)?.handle);
        let (ms, mb) = (w.bodies[0].mass_kg, w.bodies[1].mass_kg);
        let mu = ms * mb / (ms + mb);
        let damping = 2.0 * (stiffness_n_per_m * mu).sqrt();
        let mut data = w.phys.impulse_joints.get(s.handle)?.data;
        data.locked_axes = JointAxesMask::empty();
        data.limit_axes = JointAxesMask::empty();
        data.motor_axes = JointAxesMask::empty();
        data.motors = Default::default();
        let x0 = spring_state(w)?.deflection_m;
        let mut r = Rearm {
            joint: ImpulseJointHandle::invalid(),
            t0_s,
            x0_m: x0,
            target_m: -precompression_m,
            time_s,
            stiffness_n_per_m,
            damping_n_s_per_m: damping,
            before: None,
        };
        data.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
        r.set_target(&mut data, t0_s);
        r.joint = w.phys.impulse_joints.insert(hs, hb, data, true);
        Some(r)
    }

    fn set_target(&self, data: &mut GenericJoint, t_s: f64) {
        let s = ((t_s - self.t0_s) / self.time_s).clamp(0.0, 1.0);
        let span = self.target_m - self.x0_m;
        let v = if s < 1.0 { span / self.time_s } else { 0.0 };
        data.set_motor(
            JointAxis::LinX,
            self.x0_m + span * s,
            v,
            self.stiffness_n_per_m,
            self.damping_n_s_per_m,
        )
        .set_motor_max_force(JointAxis::LinX, f64::MAX);
    }

    /// Set the target for the step from `t_s` to `t_s + dt_s` (the target at its end) and note
    /// the spring's state at its start.
    pub fn before_step(&mut self, w: &mut SimWorld, t_s: f64, dt_s: f64) {
        self.before = spring_state(w);
        let r = *self;
        if let Some(j) = w.phys.impulse_joints.get_mut(self.joint, false) {
            r.set_target(&mut j.data, t_s + dt_s);
        }
    }

    /// The drive's work over the step that just ended, J.
    pub fn work_j(&self, w: &SimWorld) -> f64 {
        let (Some(b), Some(a), Some(j)) = (
            self.before,
            spring_state(w),
            w.phys.impulse_joints.get(self.joint),
        ) else {
            return 0.0;
        };
        let imp = DRIVE_IMPULSE_SIGN * j.data.motors[JointAxis::LinX as usize].impulse;
        imp * 0.5 * (b.rel_velocity_m_per_s + a.rel_velocity_m_per_s)
    }

    /// Whether the re-arm time is over at `t_s`.
    pub fn done(&self, t_s: f64) -> bool {
        t_s - self.t0_s >= self.time_s - 1e-12
    }

    /// Let go: remove the drive (the spring launches).
    pub fn release(self, w: &mut SimWorld) {
        w.phys.impulse_joints.remove(self.joint, true);
    }
}
