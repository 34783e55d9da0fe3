//! Energy books of a run (J, all relative to t = 0; dissipated terms >= 0).
//!
//! | term | symbol | meaning |
//! |---|---|---|
//! | `spring_j` | `E_s0` | energy stored in the spring at t = 0, `ks d^2 / 2` |
//! | `kinetic_j` | `T` | kinetic energy now, translation and rotation |
//! | `potential_j` | `V` | gravitational energy now minus at t = 0 |
//! | `spring_now_j` | `E_s` | energy stored in the spring now |
//! | `damper_j` | `D` | dissipated by the spring-damper: `cs v_rel^2 dt` per step plus the implicit integration's own loss (see [`crate::run::books`]) |
//! | `sand_work_j` | `W` | work done by the sand on the bodies, the kinetic energy its impulses add (<= 0 for a resistive law) |
//! | `lock_loss_j` | `L` | kinetic energy lost in the lock's inelastic exchange (`mu v_rel^2 / 2`, see [`crate::run::lock`]) plus what the spring held past natural length |
//! | `residual_j` | `R` | `T + V + E_s - E_s0 - T0 + D + L - W - W_d - A + B`: zero for exact books |
//! | `sand_stored_j` | `E` | elasto-plastic only: energy the sand holds now on its elastic branches, recoverable ([`crate::elastoplastic`]) |
//! | `sand_returned_j` | `W_e` | elasto-plastic only: net work of the elastic force on the bodies (part of `W`) |
//! | `sand_dissipated_j` | `D_s` | elasto-plastic only: `-W - E`, what the sand lost (plastic flow, forfeited stores) |
//! | `actuator_in_j` | `A` | traverse only: positive work of the re-arm drive and the attitude actuator on the bodies, the energy put in ([`crate::run::traverse`]) |
//! | `actuator_absorbed_j` | `B` | traverse only: their negative work, energy the actuators took back (>= 0; a drive that brakes) |
//!
//! | `drive_work_j` | `W_d` | a stepped world's drive only: work of external wrenches and of moving the spring's target ([`crate::run::drive`]) |
//!
//! The three elasto-plastic terms are absent (not serialised) with `recoverable_fraction = 0`,
//! `drive_work_j` when no drive acted, the two actuator terms without `[traverse]`.
//!
//! `T0` is the kinetic energy at t = 0 (zero for the shipped hops).

use crate::world::v3;
use rapier3d_f64::glamx::DMat3;
use rapier3d_f64::prelude::*;
use serde::Serialize;

/// Energy books (see the module docs).
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct EnergyBooks {
    pub spring_j: f64,
    pub kinetic_j: f64,
    pub potential_j: f64,
    pub spring_now_j: f64,
    pub damper_j: f64,
    pub sand_work_j: f64,
    pub lock_loss_j: f64,
    pub residual_j: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sand_stored_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sand_returned_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sand_dissipated_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive_work_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actuator_in_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actuator_absorbed_j: Option<f64>,
}

impl EnergyBooks {
    /// `R = T + V + E_s - E_s0 - T0 + D + L - W - W_d (- A + B)` for the kinetic energy
    /// `kinetic0_j` at t = 0 (the actuator terms only when present, so runs without them keep
    /// their bits).
    pub fn close(&mut self, kinetic0_j: f64) {
        self.residual_j =
            self.kinetic_j + self.potential_j + self.spring_now_j - self.spring_j - kinetic0_j
                + self.damper_j
                + self.lock_loss_j
                - self.sand_work_j
                - self.drive_work_j.unwrap_or(0.0);
        if let (Some(a), Some(b)) = (self.actuator_in_j, self.actuator_absorbed_j) {
            self.residual_j += b - a;
        }
    }

    /// Energy put in so far: the spring's at t = 0 and the actuators' positive work, J.
    pub fn energy_in_j(&self) -> f64 {
        self.spring_j + self.actuator_in_j.unwrap_or(0.0)
    }
}

/// Inertia `I` about the centre of mass in body axes (rows of the scene's matrix) as glam's
/// column-major matrix.
fn inertia_matrix(i: [[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols(
        v3([i[0][0], i[1][0], i[2][0]]),
        v3([i[0][1], i[1][1], i[2][1]]),
        v3([i[0][2], i[1][2], i[2][2]]),
    )
}

/// Kinetic energy of a rigid body, `m v^2 / 2 + omega . (R I R^T) omega / 2`, J.
pub fn kinetic_j(rb: &RigidBody, mass_kg: f64, inertia_kg_m2: [[f64; 3]; 3]) -> f64 {
    let v = rb.linvel();
    let om = rb.angvel();
    let r = DMat3::from_quat(*rb.rotation());
    let i_world = r * inertia_matrix(inertia_kg_m2) * r.transpose();
    0.5 * mass_kg * v.length_squared() + 0.5 * om.dot(i_world * om)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The residual is the books' sum with the signs of the module table: a spring that gave
    /// all of its 1 J to motion, 0.1 J of it to the damper, closes to zero.
    #[test]
    fn residual_of_balanced_books_is_zero() {
        let mut b = EnergyBooks {
            spring_j: 1.0,
            kinetic_j: 0.6,
            potential_j: 0.2,
            damper_j: 0.1,
            lock_loss_j: 0.05,
            sand_work_j: -0.05,
            ..Default::default()
        };
        b.close(0.0);
        assert!(b.residual_j.abs() < 1e-15, "{}", b.residual_j);
    }

    /// A body of mass 2 kg at 3 m/s spinning at 1 rad/s about a principal axis of inertia
    /// 0.5 kg m^2: T = 9 + 0.25 J.
    #[test]
    fn kinetic_energy_of_a_spinning_body() {
        let rb = RigidBodyBuilder::dynamic()
            .linvel(rapier3d_f64::glamx::DVec3::new(3.0, 0.0, 0.0))
            .angvel(rapier3d_f64::glamx::DVec3::new(0.0, 0.0, 1.0))
            .build();
        let i = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.5]];
        assert!((kinetic_j(&rb, 2.0, i) - 9.25).abs() < 1e-12);
    }
}
