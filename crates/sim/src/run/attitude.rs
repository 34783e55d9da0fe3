//! The traverse's attitude actuator and heading controller.
//!
//! **Actuator.** A torque on the body about its centre of mass, reacting on something inside
//! it (a reaction wheel, whose own state is not modelled): a PD law on the body's axis `a`
//! (its `+z`) towards the commanded axis `a*`, clipped to `tau_max`,
//!
//! ```text
//! tau = clip(kp (a x a*) - kd omega, tau_max),    |a x a*| = sin(angle between them),
//! ```
//!
//! on in flight only (where only the locked hopper's inertia resists it; see
//! [`super::traverse`] for why not on the sand). Twist about the axis is only damped. It is explicit (a user
//! torque set before each step): stable for `kd dt / I < 2` and `sqrt(kp / I) dt < 2`, with
//! `I` ~ 1.4e-4 kg m^2 for the paper's hopper (kd = 0.02, kp = 0.5 at dt = 2e-4: 0.03 and
//! 0.012). Its work over a step is `tau dt . (omega0 + omega1) / 2`, the kinetic energy the
//! impulse adds, booked as energy in (or taken back).
//!
//! **Heading controller** (pure pursuit). The goal is the line through the body's start along
//! the heading `h`. After each landing the next lean's azimuth points from the body's
//! centre of mass `p` at the point `lookahead` ahead of its foot on the line:
//!
//! ```text
//! q = p0 + ((p - p0) . h + lookahead) h,    azimuth = atan2(q_y - p_y, q_x - p_x),
//! a* = (sin(tilt) cos(azimuth), sin(tilt) sin(azimuth), cos(tilt)).
//! ```
//!
//! On the line it leans along `h`; off it by `e` it turns back by `atan(e / lookahead)`.

use crate::world::SimWorld;
use rapier3d_f64::glamx::DVec3;

/// The attitude actuator's law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    pub stiffness_n_m_per_rad: f64,
    pub damping_n_m_s_per_rad: f64,
    pub max_torque_n_m: f64,
    /// The commanded axis `a*` (unit).
    pub target_axis: DVec3,
    /// Torque of the coming step and the body's angular velocity at its start.
    applied: Option<(DVec3, DVec3)>,
}

impl Attitude {
    pub fn new(kp: f64, kd: f64, tau_max: f64, target_axis: DVec3) -> Attitude {
        Attitude {
            stiffness_n_m_per_rad: kp,
            damping_n_m_s_per_rad: kd,
            max_torque_n_m: tau_max,
            target_axis,
            applied: None,
        }
    }

    /// The PD torque for the body's axis `axis` and angular velocity `omega`, N m.
    pub fn torque(&self, axis: DVec3, omega: DVec3) -> DVec3 {
        let tau = axis.cross(self.target_axis) * self.stiffness_n_m_per_rad
            - omega * self.damping_n_m_s_per_rad;
        let m = tau.length();
        if m > self.max_torque_n_m && m > 0.0 {
            tau * (self.max_torque_n_m / m)
        } else {
            tau
        }
    }

    /// Add the torque to the body for the coming step (after the sand hook reset the forces).
    pub fn apply(&mut self, w: &mut SimWorld) {
        self.applied = None;
        let Some(b) = w.bodies.get(1) else { return };
        let Some(rb) = w.phys.bodies.get_mut(b.handle) else {
            return;
        };
        let tau = self.torque(*rb.rotation() * DVec3::Z, rb.angvel());
        rb.add_torque(tau, false);
        self.applied = Some((tau, rb.angvel()));
    }

    /// Off for the coming step.
    pub fn idle(&mut self) {
        self.applied = None;
    }

    /// Its work over the step of length `dt_s` that just ended, J.
    pub fn work_j(&self, w: &SimWorld, dt_s: f64) -> f64 {
        let (Some((tau, om0)), Some(rb)) = (
            self.applied,
            w.bodies.get(1).and_then(|b| w.phys.bodies.get(b.handle)),
        ) else {
            return 0.0;
        };
        (tau * dt_s).dot((om0 + rb.angvel()) * 0.5)
    }
}

/// The pure-pursuit azimuth from the body at `p_m` towards the goal line through `p0_m` along
/// `heading_rad` (module docs), rad.
pub fn pursuit_azimuth(p0_m: [f64; 2], p_m: [f64; 2], heading_rad: f64, lookahead_m: f64) -> f64 {
    let h = [heading_rad.cos(), heading_rad.sin()];
    let along = (p_m[0] - p0_m[0]) * h[0] + (p_m[1] - p0_m[1]) * h[1];
    let q = [
        p0_m[0] + (along + lookahead_m) * h[0],
        p0_m[1] + (along + lookahead_m) * h[1],
    ];
    (q[1] - p_m[1]).atan2(q[0] - p_m[0])
}

/// The axis leaning `tilt_rad` from the vertical towards `azimuth_rad`.
pub fn leaning_axis(tilt_rad: f64, azimuth_rad: f64) -> DVec3 {
    DVec3::new(
        tilt_rad.sin() * azimuth_rad.cos(),
        tilt_rad.sin() * azimuth_rad.sin(),
        tilt_rad.cos(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the goal line the controller leans along the heading; 0.1 m to its left with a 0.3 m
    /// look-ahead it turns right by atan(0.1 / 0.3) = 18.43 deg.
    #[test]
    fn pursuit_steers_back_to_the_line() {
        let h = 30f64.to_radians();
        let az = pursuit_azimuth(
            [1.0, 2.0],
            [1.0 + 2.0 * h.cos(), 2.0 + 2.0 * h.sin()],
            h,
            0.3,
        );
        assert!((az - h).abs() < 1e-12, "{az}");
        let left = [-h.sin() * 0.1, h.cos() * 0.1];
        let az = pursuit_azimuth([0.0, 0.0], left, h, 0.3);
        assert!((h - az - (0.1f64 / 0.3).atan()).abs() < 1e-12, "{az}");
    }

    /// The PD torque turns the axis towards the target (about `a x a*`), is clipped to its
    /// limit, and a body at the target spinning is only damped.
    #[test]
    fn pd_torque_points_towards_the_target() {
        let target = leaning_axis(0.2, 0.0);
        let a = Attitude::new(0.5, 0.02, 0.05, target);
        let tau = a.torque(DVec3::Z, DVec3::ZERO);
        // Turning +z towards +x is a positive rotation about +y.
        assert!(
            tau.y > 0.0 && tau.x.abs() < 1e-15 && tau.z.abs() < 1e-15,
            "{tau}"
        );
        assert!((tau.y - (0.5 * 0.2f64.sin()).min(0.05)).abs() < 1e-15);
        let tau = a.torque(target, DVec3::new(0.0, 0.0, 1.0));
        assert!(
            (tau - DVec3::new(0.0, 0.0, -0.02)).length() < 1e-15,
            "{tau}"
        );
    }
}
