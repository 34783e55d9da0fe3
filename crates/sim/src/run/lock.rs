//! Stage 6: decide the lock, as a momentum-conserving impulse.
//!
//! The spring locks at natural length (`hopper.lock_at_natural_length`): from then on body and
//! stepper move as one (the seed paper's Sec. 2, physics.md section 4). The lock is a perfectly
//! inelastic collision of the two bodies along the spring axis, realised at once by an impulse,
//! not left to rapier's joint limit (which bites only once exceeded, one or two steps later, and
//! then fights the sand's holding motors in the same solver pass: the two outcomes of
//! `oblique_hop` a round-off apart came from there).
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | hopper axis in the world (the stepper's `+z`) | `a` | - |
//! | spring deflection `(c_b - p_1) . a` (< 0 compressed) | `x` | m |
//! | anchor on the stepper, its arm from the stepper's centre of mass | `p_1`, `r_1` | m |
//! | relative velocity `(v_b - v_s - w_s x r_1) . a` (> 0 extending) | `v_rel` | m/s |
//! | inverse effective mass along `a` | `1/mu = a.M_b^-1 a + a.M_s^-1 a + (r_1 x a).I_s^-1 (r_1 x a)` | 1/kg |
//! | impulse on the stepper along `+a` (the body gets `-P a`) | `P` | N s |
//! | spring stiffness | `ks` | N/m |
//!
//! `M^-1` and `I^-1` are rapier's effective inverse mass and world inverse inertia: zero along
//! the axes the guide locks, so the impulse moves only what may move. The body's anchor is its
//! centre of mass.
//!
//! **When.** After a step from `t0` to `t1 = t0 + dt` in which the deflection went from
//! `x0 < 0` to `x1 >= 0`, the crossing is interpolated linearly inside the step,
//!
//! ```text
//! theta = x0 / (x0 - x1),    t_lock = t0 + theta dt,
//! ```
//!
//! and reported as the release time.
//!
//! **The exchange** (at `t1`, on the state rapier left): `P = mu v_rel`, applied as `+P a` at
//! `p_1` on the stepper and `-P a` at the body's centre of mass. Then `v_rel' = v_rel - P/mu = 0`.
//! Conserved: linear momentum (equal and opposite impulses) and angular momentum (both act on
//! the same line, the spring axis through `p_1` and the body's centre of mass, which the
//! prismatic joint keeps on it). Lost: kinetic energy
//!
//! ```text
//! Delta T = -P v_rel + P^2 / (2 mu) = -mu v_rel^2 / 2,
//! ```
//!
//! exactly what is booked, together with what the spring held past natural length, `ks x1^2 /
//! 2` (taken from the relative motion between `t_lock` and `t1`; the motor is removed with it).
//! Finally the joint is locked by the limits `[x1, x1]` at the current deflection: with no
//! relative velocity left, the limit only carries the constraint force from then on, and no
//! later limit impulse changes the state. The energy books therefore close at the step of the
//! lock, with no grace period for the guard.

use crate::world::{self, SimWorld, com_of, v3};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::*;

/// The spring's state from the bodies' poses and velocities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringState {
    /// `x`, m (< 0 compressed).
    pub deflection_m: f64,
    /// `v_rel = (v_body - v_anchor) . a`, m/s (> 0 extending).
    pub rel_velocity_m_per_s: f64,
}

/// The spring's state, if the scene has a spring.
pub fn spring_state(w: &SimWorld) -> Option<SpringState> {
    let s = w.spring.as_ref()?;
    let step = w.phys.bodies.get(w.bodies[0].handle)?;
    let body = w.phys.bodies.get(w.bodies.get(1)?.handle)?;
    let axis = *step.rotation() * v3(s.axis_local);
    let anchor1 = step.position() * v3(s.anchor_on_stepper_m);
    let anchor2 = com_of(body);
    let deflection = (anchor2 - anchor1).dot(axis);
    let r1 = anchor1 - com_of(step);
    let v1 = step.linvel() + step.angvel().cross(r1);
    let v2 = body.linvel();
    let rel = (v2 - v1).dot(axis);
    Some(SpringState {
        deflection_m: deflection,
        rel_velocity_m_per_s: rel,
    })
}

/// A lock that happened in the step that just ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockEvent {
    /// When the spring reached natural length (interpolated inside the step), s.
    pub t_s: f64,
    /// The momentum exchange.
    pub exchange: Exchange,
    /// Energy lost: `mu v_rel^2 / 2` plus the spring's `ks (x1 - x_0)^2 / 2` (`x_0`: the motor's
    /// target, 0 unless a drive moved it), J.
    pub loss_j: f64,
}

/// The perfectly inelastic exchange along the spring axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exchange {
    /// `v_rel` before the exchange, m/s.
    pub rel_velocity_m_per_s: f64,
    /// `1/mu`, 1/kg.
    pub inv_mass_per_kg: f64,
    /// `P = mu v_rel` on the stepper along `+a` (the body gets `-P a`), N s.
    pub impulse_n_s: f64,
    /// `mu v_rel^2 / 2 = P v_rel / 2`, J.
    pub loss_j: f64,
}

/// Fraction `theta` of the step at which the deflection, linear from `x0_m` to `x1_m`, crosses
/// zero (0 if it was already at or past natural length at the start).
pub fn crossing_fraction(x0_m: f64, x1_m: f64) -> f64 {
    if x0_m >= 0.0 || x1_m <= x0_m {
        0.0
    } else {
        (x0_m / (x0_m - x1_m)).clamp(0.0, 1.0)
    }
}

/// Apply the perfectly inelastic exchange between stepper and body along the spring axis (the
/// module docs' equations). `None` without a spring, its bodies, or a positive effective
/// inverse mass.
pub fn inelastic_exchange(w: &mut SimWorld) -> Option<Exchange> {
    let s = w.spring.as_ref()?;
    let (hs, hb) = (w.bodies.first()?.handle, w.bodies.get(1)?.handle);
    let step = w.phys.bodies.get(hs)?;
    let body = w.phys.bodies.get(hb)?;
    let axis = *step.rotation() * v3(s.axis_local);
    let anchor1 = step.position() * v3(s.anchor_on_stepper_m);
    let inv = |rb: &RigidBody| {
        let mp = rb.mass_properties();
        if rb.is_dynamic() {
            (mp.effective_inv_mass, Some(mp.effective_world_inv_inertia))
        } else {
            (DVec3::ZERO, None)
        }
    };
    let (inv_m_s, inv_i_s) = inv(step);
    let (inv_m_b, _) = inv(body);
    let r1 = anchor1 - step.mass_properties().world_com;
    let v1 = step.linvel() + step.angvel().cross(r1);
    let v_rel = (body.linvel() - v1).dot(axis);
    let rxa = r1.cross(axis);
    let rot = inv_i_s.map_or(0.0, |i| rxa.dot(i * rxa));
    let inv_mass = axis.dot(inv_m_b * axis) + axis.dot(inv_m_s * axis) + rot;
    if !(inv_mass > 0.0 && inv_mass.is_finite()) {
        return None;
    }
    let p = v_rel / inv_mass;
    if let Some(rb) = w.phys.bodies.get_mut(hs) {
        rb.apply_impulse_at_point(axis * p, anchor1, true);
    }
    if let Some(rb) = w.phys.bodies.get_mut(hb) {
        rb.apply_impulse(-axis * p, true);
    }
    Some(Exchange {
        rel_velocity_m_per_s: v_rel,
        inv_mass_per_kg: inv_mass,
        impulse_n_s: p,
        loss_j: 0.5 * p * v_rel,
    })
}

/// Watches the spring for the step in which it reaches natural length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockWatch {
    /// Deflection at the end of the last step (the start of the coming one), m.
    prev_deflection_m: Option<f64>,
}

impl LockWatch {
    pub fn new(w: &SimWorld) -> LockWatch {
        LockWatch {
            prev_deflection_m: spring_state(w).map(|s| s.deflection_m),
        }
    }

    /// Lock the spring if it reached natural length in the step of length `dt_s` that ended at
    /// `t_s`: the exchange, then the joint's limits at the current deflection.
    pub fn decide(&mut self, w: &mut SimWorld, t_s: f64, dt_s: f64) -> Option<LockEvent> {
        let s = w.spring.as_ref()?;
        if s.locked || !s.lock_at_natural_length {
            return None;
        }
        let (k, x_0) = (s.stiffness_n_per_m, s.target_m);
        let x1 = spring_state(w)?.deflection_m;
        let x0 = self.prev_deflection_m.replace(x1).unwrap_or(x1);
        let reached = x1 >= 0.0;
        if !reached {
            return None;
        }
        let theta = crossing_fraction(x0, x1);
        let exchange = inelastic_exchange(w)?;
        world::lock_spring(&mut w.phys, w.spring.as_mut(), x1);
        Some(LockEvent {
            t_s: t_s - dt_s + theta * dt_s,
            exchange,
            loss_j: exchange.loss_j + 0.5 * k * (x1 - x_0).powi(2),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::kinetic_j;
    use crate::run::test_support::world_of;

    /// Linear interpolation of the deflection: from -3 um to +1 um the crossing is at 3/4 of
    /// the step; a spring already at natural length crosses at the start.
    #[test]
    fn crossing_is_interpolated_inside_the_step() {
        assert!((crossing_fraction(-3e-6, 1e-6) - 0.75).abs() < 1e-15);
        assert_eq!(crossing_fraction(-1e-6, 0.0), 1.0);
        assert_eq!(crossing_fraction(0.0, 1e-6), 0.0);
    }

    fn momentum(w: &SimWorld) -> (DVec3, f64) {
        let mut p = DVec3::ZERO;
        let mut t = 0.0;
        for b in &w.bodies {
            let rb = w.phys.bodies.get(b.handle).expect("body");
            p += rb.linvel() * b.mass_kg;
            t += kinetic_j(rb, b.mass_kg, b.inertia_kg_m2);
        }
        (p, t)
    }

    fn set_velocities(w: &mut SimWorld, stepper: (DVec3, DVec3), body: DVec3) {
        let (hs, hb) = (w.bodies[0].handle, w.bodies[1].handle);
        let s = w.phys.bodies.get_mut(hs).expect("stepper");
        s.set_linvel(stepper.0, false);
        s.set_angvel(stepper.1, false);
        w.phys
            .bodies
            .get_mut(hb)
            .expect("body")
            .set_linvel(body, false);
    }

    /// The guided Table 1 hopper (0.074 kg body at 2 m/s over a 0.016 kg stepper at rest):
    /// `mu = mb ms / (mb + ms)` = 0.013156 kg, both end at `mb v / (mb + ms)` = 1.6444 m/s,
    /// momentum is unchanged and `mu v^2 / 2` = 0.026311 J is lost.
    #[test]
    fn guided_exchange_is_perfectly_inelastic() {
        let mut w = world_of("", &[]);
        w.phys.step(); // rapier folds the mass properties in
        set_velocities(
            &mut w,
            (DVec3::ZERO, DVec3::ZERO),
            DVec3::new(0.0, 0.0, 2.0),
        );
        let (p0, t0) = momentum(&w);
        let ex = inelastic_exchange(&mut w).expect("exchange");
        let (p1, t1) = momentum(&w);
        let (mb, ms) = (0.074, 0.016);
        let mu = mb * ms / (mb + ms);
        assert!((1.0 / ex.inv_mass_per_kg - mu).abs() < 1e-12 * mu);
        assert!((ex.loss_j - 0.5 * mu * 4.0).abs() < 1e-12);
        assert!((p1 - p0).length() < 1e-15, "{p0} -> {p1}");
        assert!(
            (t0 - t1 - ex.loss_j).abs() < 1e-12,
            "{t0} - {t1} vs {}",
            ex.loss_j
        );
        let v = mb * 2.0 / (mb + ms);
        for b in &w.bodies {
            let vz = w.phys.bodies.get(b.handle).expect("body").linvel().z;
            assert!((vz - v).abs() < 1e-12, "{vz} vs {v}");
        }
        let after = spring_state(&w).expect("spring");
        assert!(after.rel_velocity_m_per_s.abs() < 1e-12);
    }

    /// A free hopper tilted 15 deg with a spinning stepper: the exchange removes the relative
    /// velocity along the axis (which includes the anchor's speed from the spin), conserves
    /// linear momentum, and the kinetic energy drops by exactly the booked `mu v_rel^2 / 2`.
    #[test]
    fn free_exchange_conserves_momentum_with_rotation() {
        let mut w = world_of("", &["hopper.guide=free", "hopper.launch_tilt_deg=15"]);
        w.phys.step();
        let axis = *w
            .phys
            .bodies
            .get(w.bodies[0].handle)
            .expect("stepper")
            .rotation()
            * DVec3::Z;
        set_velocities(
            &mut w,
            (DVec3::new(0.1, 0.0, -0.2), DVec3::new(0.0, 3.0, 0.5)),
            axis * 2.0 + DVec3::new(0.05, 0.0, 0.0),
        );
        let (p0, t0) = momentum(&w);
        let before = spring_state(&w).expect("spring");
        let ex = inelastic_exchange(&mut w).expect("exchange");
        let (p1, t1) = momentum(&w);
        assert!((ex.rel_velocity_m_per_s - before.rel_velocity_m_per_s).abs() < 1e-12);
        assert!((p1 - p0).length() < 1e-14, "{p0} -> {p1}");
        assert!(
            (t0 - t1 - ex.loss_j).abs() < 1e-12 * t0,
            "{t0} - {t1} vs {}",
            ex.loss_j
        );
        let after = spring_state(&w).expect("spring");
        assert!(after.rel_velocity_m_per_s.abs() < 1e-12, "{after:?}");
        // The anchor lies on the axis through the stepper's centre of mass: its rotation does
        // not enter `mu`, which is the translational `mb ms / (mb + ms)`.
        let mu_translation = 0.074 * 0.016 / 0.09;
        assert!((1.0 / ex.inv_mass_per_kg - mu_translation).abs() < 1e-9 * mu_translation);
    }
}
