//! Stage 4b: a controller's drive, for worlds stepped from outside (a controller, a learning
//! loop): external wrenches on the bodies and the spring motor's target. A plain run sets
//! neither, and this stage then does nothing (the books keep no `drive_work_j`).
//!
//! | quantity | convention | unit |
//! |---|---|---|
//! | external force, torque on a body | world axes, applied at its centre of mass, held until changed | N, N m |
//! | spring target `x_0` | the deflection at which the spring-damper pulls nothing: rest length `L + x_0` (`x < 0` compressed) | m |
//! | drive work | energy the drive put into the bodies and the spring | J |
//!
//! **Books.** The work of an external wrench over a step is the kinetic energy its impulse
//! adds, `F dt . (v_start + v_end) / 2 + T dt . (omega_start + omega_end) / 2` (the same measure
//! as the sand's work, [`super::sand`]). Moving the spring's target from `x_0` to `x_0'` at
//! deflection `x` changes the energy the spring holds, `ks ((x - x_0')^2 - (x - x_0)^2) / 2`:
//! work of the drive. Both are booked in `drive_work_j`, so the residual still closes and the
//! guard still watches the run.

use crate::world::SimWorld;
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::JointAxis;

/// The drive's state: the wrench held on each body, the twists at the start of the step.
#[derive(Debug, Clone, Default)]
pub struct Drive {
    /// `(force, torque)` per body (index into `SimWorld::bodies`), `None`: no external wrench.
    wrench: Vec<Option<([f64; 3], [f64; 3])>>,
    /// Each driven body's `(v, omega)` before the step.
    start: Vec<(DVec3, DVec3)>,
}

/// Why the drive refused a command.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    #[error("body {index} does not exist; allowed: 0 to {last} (stepper first, then the body)")]
    NoBody { index: usize, last: usize },
    #[error("the {name} moves at a prescribed velocity (`[motion]`); allowed: a dynamic body")]
    Kinematic { name: &'static str },
    #[error("{what} must be finite numbers, got {value:?}")]
    NotFinite { what: &'static str, value: Vec<f64> },
    #[error("the scene has no spring (no `[body]`)")]
    NoSpring,
    #[error("the run has no drive registered (its plug-ins were replaced)")]
    NoDrive,
    #[error("the spring is locked (it reached natural length); its target no longer acts")]
    SpringLocked,
}

impl Drive {
    /// A drive for `n` bodies, holding nothing.
    pub fn new(n: usize) -> Drive {
        Drive {
            wrench: vec![None; n],
            start: Vec::new(),
        }
    }

    /// Hold `force_n` and `torque_n_m` (world, at the centre of mass) on body `k` from the
    /// next step on; zeros remove it.
    pub fn set_wrench(
        &mut self,
        w: &SimWorld,
        k: usize,
        force_n: [f64; 3],
        torque_n_m: [f64; 3],
    ) -> Result<(), DriveError> {
        let b = w.bodies.get(k).ok_or(DriveError::NoBody {
            index: k,
            last: w.bodies.len().saturating_sub(1),
        })?;
        if b.kinematic {
            return Err(DriveError::Kinematic {
                name: b.role.name(),
            });
        }
        if !force_n.iter().chain(&torque_n_m).all(|x| x.is_finite()) {
            return Err(DriveError::NotFinite {
                what: "force and torque",
                value: force_n.iter().chain(&torque_n_m).copied().collect(),
            });
        }
        if self.wrench.len() < w.bodies.len() {
            self.wrench.resize(w.bodies.len(), None);
        }
        let zero = force_n == [0.0; 3] && torque_n_m == [0.0; 3];
        self.wrench[k] = (!zero).then_some((force_n, torque_n_m));
        Ok(())
    }

    /// The wrench held on body `k` (zeros when none).
    pub fn wrench(&self, k: usize) -> ([f64; 3], [f64; 3]) {
        self.wrench.get(k).copied().flatten().unwrap_or_default()
    }

    /// Add the held wrenches to rapier's user forces (after the sand's hook reset them) and
    /// remember the twists they will work against.
    pub fn apply(&mut self, w: &mut SimWorld) {
        self.start.clear();
        for (b, wr) in w.bodies.iter().zip(&self.wrench) {
            let Some(rb) = w.phys.bodies.get_mut(b.handle) else {
                continue;
            };
            let Some((f, t)) = wr else {
                continue;
            };
            rb.add_force(DVec3::new(f[0], f[1], f[2]), false);
            rb.add_torque(DVec3::new(t[0], t[1], t[2]), false);
            self.start.push((rb.linvel(), rb.angvel()));
        }
    }

    /// The external wrenches' work over the step of length `dt_s` that just ended, J.
    pub fn work_j(&self, w: &SimWorld, dt_s: f64) -> f64 {
        let mut start = self.start.iter();
        let mut work = 0.0;
        for (b, wr) in w.bodies.iter().zip(&self.wrench) {
            let (Some((f, t)), Some(rb)) = (wr, w.phys.bodies.get(b.handle)) else {
                continue;
            };
            let Some((v0, om0)) = start.next() else {
                break;
            };
            let (v1, om1) = (rb.linvel(), rb.angvel());
            let f = DVec3::new(f[0], f[1], f[2]);
            let t = DVec3::new(t[0], t[1], t[2]);
            work += dt_s * (f.dot(0.5 * (*v0 + v1)) + t.dot(0.5 * (*om0 + om1)));
        }
        work
    }

    /// Whether any external wrench is held.
    pub fn is_active(&self) -> bool {
        self.wrench.iter().any(Option::is_some)
    }
}

/// Move the spring motor's target to `x0_m` (rest length `L + x0_m`). Returns the change of the
/// spring's energy at the current deflection `x_m`, the drive's work, J.
pub fn set_spring_target(w: &mut SimWorld, x0_m: f64, x_m: f64) -> Result<f64, DriveError> {
    if !x0_m.is_finite() {
        return Err(DriveError::NotFinite {
            what: "the spring target",
            value: vec![x0_m],
        });
    }
    let s = w.spring.as_mut().ok_or(DriveError::NoSpring)?;
    if s.locked {
        return Err(DriveError::SpringLocked);
    }
    let k = s.stiffness_n_per_m;
    let before = 0.5 * k * (x_m - s.target_m).powi(2);
    s.target_m = x0_m;
    if let Some(j) = w.phys.impulse_joints.get_mut(s.handle, true) {
        j.data
            .set_motor_position(JointAxis::LinX, x0_m, k, s.damping_n_s_per_m);
    }
    Ok(0.5 * k * (x_m - x0_m).powi(2) - before)
}

#[cfg(test)]
mod tests {
    use crate::run::test_support::{set_motion, world_of};
    use crate::run::{Run, RunOptions, coupling_of};
    use std::ops::ControlFlow;

    fn started(extra: &str, sets: &[&str], lift_m: f64) -> Run {
        let mut w = world_of(extra, sets);
        set_motion(&mut w, lift_m, 0.0);
        let c = coupling_of(&w);
        Run::start(w, c, &mut RunOptions::default()).expect("bodies")
    }

    /// A vertical force `F` on the body in flight (the spring locked, both bodies one rigid
    /// pair of 0.09 kg): it accelerates at `F/m - g`, and the drive's work `F dz` closes the
    /// books, up to symplectic Euler's own lag `m a (v_end - v_0) dt / 2` (the potential energy
    /// is taken at positions, the work of the forces at the mean velocity of each step).
    #[test]
    fn external_force_accelerates_and_is_booked() {
        // Start in flight, the spring at natural length and locked (precompression 0).
        let mut run = started(
            "",
            &[
                "hopper.precompression_m=0",
                "stop.at=time",
                "stop.t_max_s=0.01",
            ],
            0.5,
        );
        let m = 0.074 + 0.016;
        let g = run.w.inputs.gravity_m_per_s2;
        let f = 3.0 * m * g;
        run.set_external_wrench(1, [0.0, 0.0, f], [0.0; 3])
            .expect("the body is dynamic");
        let vz = |r: &Run| {
            r.w.phys
                .bodies
                .get(r.w.bodies[1].handle)
                .map_or(f64::NAN, |b| b.linvel().z)
        };
        while let ControlFlow::Continue(()) = run.advance(None) {}
        let t = run.clock.t_s;
        assert!(
            (vz(&run) - (f / m - g) * t).abs() < 1e-7 * g * t,
            "{}",
            vz(&run)
        );
        let e = run.books.now;
        let work = e.drive_work_j.expect("booked");
        // The work of a constant force over the rise `(F/m - g) t^2 / 2` (to the step's lag).
        let rise = 0.5 * (f / m - g) * t * t;
        assert!(
            (work - f * rise).abs() < 0.02 * f * rise,
            "{work} vs {}",
            f * rise
        );
        let lag = m * (f / m - g) * vz(&run) * run.w.inputs.steps.flight_s;
        assert!(e.residual_j.abs() <= lag, "{} vs {lag}", e.residual_j);
        assert!(run.error().is_none());
    }

    /// Moving the spring's target to its deflection at t = 0 takes its `ks d^2 / 2`: the drive
    /// does that much negative work and the spring then holds nothing.
    #[test]
    fn spring_target_books_the_spring_energy() {
        let mut run = started("", &[], 0.0);
        let d = 0.037;
        let k = 1025.0;
        run.set_spring_target(-d).expect("a free spring");
        let e = run.books.now;
        assert!((e.drive_work_j.expect("booked") + 0.5 * k * d * d).abs() < 1e-12);
        assert!(e.spring_now_j.abs() < 1e-12, "{}", e.spring_now_j);
        assert!(e.residual_j.abs() < 1e-12, "{}", e.residual_j);
        for _ in 0..2000 {
            let _ = run.advance(None);
        }
        assert!(run.error().is_none());
        assert!(run.tracker.release_time_s.is_none());
    }

    /// Refusals: no such body, a non-finite force, a scene without a spring.
    #[test]
    fn refusals() {
        let mut run = started("", &[], 0.0);
        assert!(
            run.set_external_wrench(2, [1.0, 0.0, 0.0], [0.0; 3])
                .is_err()
        );
        assert!(
            run.set_external_wrench(0, [f64::NAN, 0.0, 0.0], [0.0; 3])
                .is_err()
        );
        assert!(run.set_spring_target(f64::INFINITY).is_err());
        // Zeros remove a wrench: nothing is held, nothing booked.
        run.set_external_wrench(0, [0.0; 3], [0.0; 3]).expect("ok");
        let _ = run.advance(None);
        assert!(run.books.now.drive_work_j.is_none());
    }
}
