//! Stage 4: book energy (the table is in [`crate::energy`]).
//!
//! Flows over the step ([`Books::book_flows`]): the sand's work (the kinetic energy its
//! impulse adds, see [`super::sand`]) and the spring-damper's dissipation. Rapier's motor is an
//! implicit spring-damper: over a step its impulse `J` (on the body along `+a`) changes the
//! relative kinetic energy by `J (v_rel0 + v_rel1) / 2` while the spring's energy changes by
//! `ks (x1^2 - x0^2) / 2`, so it dissipates
//!
//! ```text
//! D_step = -J (v_rel0 + v_rel1) / 2 - ks (x1^2 - x0^2) / 2
//!        = cs v_rel1^2 dt + ks v_rel1^2 dt^2 / 2 + mu (v_rel1 - v_rel0)^2 / 2   (free pair),
//! ```
//!
//! the damper's `cs v^2 dt` plus the implicit integration's own first-order loss (about 1 % of
//! the damper's at 1e-5 s). Booking `cs v^2 dt` alone left -0.4 to -0.65 % of the spring
//! energy unexplained. State ([`Books::book_state`]): kinetic energy,
//! potential energy `sum m g z_com` relative to t = 0, the spring's `ks x^2 / 2` while it is
//! free, and the residual. The lock's loss is booked by the lock stage ([`super::lock`]).
//!
//! Elasto-plastic RFT (`r > 0`) splits the sand's work `W` without touching the residual: the
//! energy the sand holds now, `E = sum` of the bodies' recoverable stores, the net work of the
//! elastic force `W_e`, and the dissipation `D_s = -W - E` (>= 0 for a passive sand).

use super::lock::spring_state;
use crate::coupling::SandLoad;
use crate::energy::{EnergyBooks, kinetic_j};
use crate::world::{SimWorld, v3};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::JointAxis;

/// The books of a run and what they are measured against.
#[derive(Debug, Clone)]
pub struct Books {
    pub now: EnergyBooks,
    kinetic0_j: f64,
    potential0_j: f64,
    /// Scale of the run's energy for the guard: spring, kinetic and 5 cm of the weights, J.
    pub scale_j: f64,
    /// The dynamic bodies (index into `SimWorld::bodies`).
    dynamic: Vec<usize>,
    /// The spring's `(v_rel, ks x^2 / 2)` at the end of the last step.
    spring_prev: Option<(f64, f64)>,
    /// Elasto-plastic RFT is on: book its split.
    elastoplastic: bool,
}

/// World centre of mass of a scene body from its own mass properties (valid before the first
/// step, when rapier has not yet folded the mass properties in).
pub fn com_world(w: &SimWorld, k: usize) -> Option<DVec3> {
    let b = w.bodies.get(k)?;
    w.phys
        .bodies
        .get(b.handle)
        .map(|rb| rb.position() * v3(b.local_com_m))
}

impl Books {
    /// Open the books at t = 0.
    pub fn open(w: &SimWorld) -> Books {
        let dynamic: Vec<usize> = (0..w.bodies.len())
            .filter(|&k| !w.bodies[k].kinematic)
            .collect();
        let g = w.inputs.gravity_m_per_s2;
        let mut b = Books {
            now: EnergyBooks::default(),
            kinetic0_j: 0.0,
            potential0_j: 0.0,
            scale_j: 0.0,
            dynamic,
            spring_prev: spring_state(w).map(|ss| (ss.rel_velocity_m_per_s, spring_energy_j(w))),
            elastoplastic: w.inputs.recoverable_fraction > 0.0 && w.inputs.law.is_resistive(),
        };
        if w.inputs.traverse.is_some() {
            b.now.actuator_in_j = Some(0.0);
            b.now.actuator_absorbed_j = Some(0.0);
        }
        if b.elastoplastic {
            b.now.sand_stored_j = Some(0.0);
            b.now.sand_returned_j = Some(0.0);
            b.now.sand_dissipated_j = Some(0.0);
        }
        b.potential0_j = b.potential_j(w);
        b.kinetic0_j = b.kinetic_j(w);
        b.now.spring_j = spring_energy_j(w);
        b.scale_j = b.now.spring_j
            + b.kinetic0_j
            + b.dynamic
                .iter()
                .map(|&k| w.bodies[k].mass_kg * g * 0.05)
                .sum::<f64>()
            + 1e-9;
        b
    }

    /// The dynamic bodies' indices.
    pub fn dynamic(&self) -> &[usize] {
        &self.dynamic
    }

    fn potential_j(&self, w: &SimWorld) -> f64 {
        let g = w.inputs.gravity_m_per_s2;
        self.dynamic
            .iter()
            .filter_map(|&k| com_world(w, k).map(|c| w.bodies[k].mass_kg * g * c.z))
            .sum()
    }

    fn kinetic_j(&self, w: &SimWorld) -> f64 {
        self.dynamic
            .iter()
            .filter_map(|&k| {
                w.phys
                    .bodies
                    .get(w.bodies[k].handle)
                    .map(|rb| kinetic_j(rb, w.bodies[k].mass_kg, w.bodies[k].inertia_kg_m2))
            })
            .sum()
    }

    /// Book the sand's work and the spring-damper's dissipation over the step that just ended.
    pub fn book_flows(&mut self, w: &SimWorld, loads: &[SandLoad]) {
        for l in loads {
            self.now.sand_work_j += l.work_j;
        }
        if self.elastoplastic {
            let stored: f64 = loads.iter().map(|l| l.recoverable_j).sum();
            let returned: f64 = loads.iter().map(|l| l.elastic_work_j).sum();
            self.now.sand_stored_j = Some(stored);
            self.now.sand_returned_j = Some(self.now.sand_returned_j.unwrap_or(0.0) + returned);
            self.now.sand_dissipated_j = Some(-self.now.sand_work_j - stored);
        }
        if let (Some(s), Some(ss)) = (&w.spring, spring_state(w))
            && !s.locked
        {
            let e1 = spring_energy_j(w);
            let v1 = ss.rel_velocity_m_per_s;
            if let Some((v0, e0)) = self.spring_prev {
                let j = spring_motor_impulse_n_s(w).unwrap_or(0.0);
                self.now.damper_j += -j * 0.5 * (v0 + v1) - (e1 - e0);
            }
            self.spring_prev = Some((v1, e1));
        }
    }

    /// Book the drive's work, J ([`super::drive`]); a moved spring target also moves the
    /// energy the damper's book starts the next step from.
    pub fn book_drive_work(&mut self, w: &SimWorld, work_j: f64) {
        self.now.drive_work_j = Some(self.now.drive_work_j.unwrap_or(0.0) + work_j);
        if let (Some((v, _)), Some(s)) = (self.spring_prev, &w.spring)
            && !s.locked
        {
            self.spring_prev = Some((v, spring_energy_j(w)));
        }
    }

    /// Book the work `w_j` an actuator did on the bodies over the last step (positive: energy
    /// put in; negative: taken back).
    pub fn book_actuator(&mut self, w_j: f64) {
        let a = self.now.actuator_in_j.get_or_insert(0.0);
        if w_j > 0.0 {
            *a += w_j;
        }
        let b = self.now.actuator_absorbed_j.get_or_insert(0.0);
        if w_j < 0.0 {
            *b -= w_j;
        }
    }

    /// The spring was unlocked (a re-arm): its flows are booked from now on, and the energy it
    /// holds at once (`ks x^2 / 2` of the lock's overshoot, booked lost at the lock) is put in.
    pub fn spring_unlocked(&mut self, w: &SimWorld) {
        let e = spring_energy_j(w);
        self.spring_prev = spring_state(w).map(|ss| (ss.rel_velocity_m_per_s, e));
        self.book_actuator(e);
    }

    /// Book energy lost at the lock, J.
    pub fn book_lock_loss(&mut self, loss_j: f64) {
        self.now.lock_loss_j += loss_j;
    }

    /// Book the state's energies and close the books.
    pub fn book_state(&mut self, w: &SimWorld) {
        self.now.kinetic_j = self.kinetic_j(w);
        self.now.potential_j = self.potential_j(w) - self.potential0_j;
        self.now.spring_now_j = spring_energy_j(w);
        self.now.close(self.kinetic0_j);
    }
}

/// Sign of rapier's motor impulse as an impulse on body 2 (the body) along the joint axis.
const SPRING_MOTOR_IMPULSE_SIGN: f64 = -1.0;

/// The spring motor's impulse over the last step on the body along `+a`, N s.
pub fn spring_motor_impulse_n_s(w: &SimWorld) -> Option<f64> {
    let s = w.spring.as_ref()?;
    let j = w.phys.impulse_joints.get(s.handle)?;
    Some(SPRING_MOTOR_IMPULSE_SIGN * j.data.motors[JointAxis::LinX as usize].impulse)
}

/// Energy held by the spring now, `ks (x - x_0)^2 / 2` for the motor's target `x_0` (0 unless
/// a drive moved it; 0 once locked), J.
pub fn spring_energy_j(w: &SimWorld) -> f64 {
    match (&w.spring, spring_state(w)) {
        (Some(s), Some(ss)) if !s.locked => {
            0.5 * s.stiffness_n_per_m * (ss.deflection_m - s.target_m).powi(2)
        }
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::world_of;

    /// At t = 0 the Table 1 spring (1025 N/m) compressed by 37 mm holds `ks d^2 / 2` =
    /// 0.7016 J, the bodies are at rest, and the books close to zero.
    #[test]
    fn books_open_with_the_spring_energy() {
        let w = world_of("", &[]);
        let mut b = Books::open(&w);
        let want = 0.5 * 1025.0 * 0.037f64.powi(2);
        assert!(
            (b.now.spring_j - want).abs() < 1e-12 * want,
            "{}",
            b.now.spring_j
        );
        b.book_state(&w);
        assert!((b.now.spring_now_j - want).abs() < 1e-12 * want);
        assert_eq!(b.now.kinetic_j, 0.0);
        assert!(b.now.residual_j.abs() < 1e-15);
    }

    /// Lifting both dynamic bodies (0.09 kg) by 1 m books `m g h` = 0.8829 J of potential
    /// energy.
    #[test]
    fn potential_energy_of_a_lift() {
        let mut w = world_of("", &[]);
        let b = Books::open(&w);
        for k in 0..w.bodies.len() {
            let h = w.bodies[k].handle;
            if let Some(rb) = w.phys.bodies.get_mut(h) {
                let p = rb.translation() + DVec3::new(0.0, 0.0, 1.0);
                rb.set_translation(p, false);
            }
        }
        let mut b2 = b.clone();
        b2.book_state(&w);
        let want = 0.09 * 9.81;
        assert!(
            (b2.now.potential_j - want).abs() < 1e-9,
            "{}",
            b2.now.potential_j
        );
    }
}
