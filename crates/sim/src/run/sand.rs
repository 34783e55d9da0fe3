//! Stages 2 and 3 (with rapier's step between them): apply the sand, read it back.
//!
//! [`apply`] hands the force hook ([`crate::coupling`]) the world before rapier's step: the
//! explicit part of the sand's wrench as user forces, the resistance as motor caps on each
//! body's sand joint. [`read`] collects, after the step, what the sand did over it: the explicit
//! part plus the motor impulses divided by `dt`, and its work `F dt . (v_start + v_end) / 2`,
//! the kinetic energy the impulse `F dt` adds.
//!
//! | quantity | unit |
//! |---|---|
//! | sand force, torque on a body (world, about its centre of mass) | N, N m |
//! | work of the sand over the step | J |
//! | depth of a body's lowest vertex below the surface | m |

use crate::coupling::{Coupling, SandLoad};
use crate::world::SimWorld;
use sandhopper_rft::kernel::FacetLoad;

/// Set the sand's forces and caps for the coming step of length `dt_s`; with `per_facet`, keep
/// each body's per-facet loads (for a viewer).
pub fn apply(
    coupling: &mut Coupling,
    w: &mut SimWorld,
    dt_s: f64,
    per_facet: Option<&mut Vec<Vec<FacetLoad>>>,
) {
    coupling.before_step(w, dt_s, per_facet);
}

/// Before a step of `dt_s` (`solver.spring_at_start_pose`): the free spring's motor damping set
/// to `c' = max(cs - ks dt, 0)`.
///
/// Rapier's `MotorModel::ForceBased` position motor is implicit (backward Euler): over the step
/// it applies `-ks (x0 + v1 dt) - c' v1`, with `x0` the deflection from the target at the start
/// and `v1` the relative velocity at the end. With `c' = cs` that is the spring at the end pose,
/// which loses `ks v1^2 dt^2 / 2 + mu (v1 - v0)^2 / 2` per step on top of the damper's
/// `cs v1^2 dt` ([`super::books`]): about `ks dt / cs` of the damper's dissipation (1.2 % of
/// it at 1e-5 s, 0.14-0.26 % of the spring's energy, for every sand law; BENCHMARKS.md, the
/// convergence table). With
/// `c' = cs - ks dt` it applies `-ks x0 - cs v1`: the spring at the start pose, the damper
/// implicit, i.e. symplectic Euler for the pair, whose energy error does not accumulate
/// (Hairer, Lubich & Wanner, *Geometric Numerical Integration*, 2006, Sec. IX.1: it keeps a
/// modified energy `H - (dt / 2) ks x v`, equal to `H` at natural length, where the lock
/// happens). Rapier's denominators `ks dt + c'` stay `cs > 0`. For `cs < ks dt` (a stiff,
/// lightly damped spring at a long step) `c'` is 0 and part of the spring stays implicit.
pub fn spring_at_start_pose(w: &mut SimWorld, dt_s: f64) {
    let Some(s) = w.spring.as_ref().filter(|s| !s.locked) else {
        return;
    };
    let k = s.stiffness_n_per_m;
    let c = (s.damping_n_s_per_m - k * dt_s).max(0.0);
    if let Some(j) = w.phys.impulse_joints.get_mut(s.handle, false) {
        j.data
            .set_motor_position(rapier3d_f64::prelude::JointAxis::LinX, s.target_m, k, c);
    }
}

/// Step rapier by `dt_s`.
pub fn step_rapier(w: &mut SimWorld, dt_s: f64) {
    w.phys.integration_parameters.dt = dt_s;
    w.phys.step();
}

/// After a flight step of length `dt_s`: move every dynamic body by `-g dt^2 / 2`, which makes
/// the step exact for the translation under gravity.
///
/// Rapier's symplectic Euler sets `x1 = x0 + v1 dt` with `v1 = v0 + g dt`: exact for the
/// velocity, but the position gains `g dt^2` per step instead of `g dt^2 / 2`, a lag of
/// `g t dt / 2` after a flight of `t` (0.06 % of the 45-deg paper hop's rise at 2e-4 s, and all of
/// its energy books' residual, since the potential energy lags with it). In flight only gravity
/// acts on the translation (the spring is locked, the sand is out of reach, the attitude
/// actuator is a pure torque), and every body gets the same shift, so the locked joint between
/// them is untouched. Then `v1^2 / 2 - g . x1` equals `v0^2 / 2 - g . x0` exactly.
pub fn correct_flight_lag(w: &mut SimWorld, dt_s: f64) {
    let shift = w.phys.gravity * (-0.5 * dt_s * dt_s);
    for b in w.bodies.iter().filter(|b| !b.kinematic) {
        if let Some(rb) = w.phys.bodies.get_mut(b.handle)
            && rb.is_dynamic()
        {
            let p = rb.translation() + shift;
            rb.set_translation(p, false);
        }
    }
}

/// What the sand did to each body over the step of length `dt_s` that just ended.
pub fn read(coupling: &mut Coupling, w: &SimWorld, dt_s: f64) -> Vec<SandLoad> {
    coupling.after_step(w, dt_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::{RESTING_PLATE, world_of_text};

    /// A plate resting 5 mm deep under its own weight (0.157 N, far below its penetration
    /// resistance `zeta 1e6 z A` = 48 N): over each step the sand carries exactly its weight
    /// (the implicit motor holds it), it does no work, and the plate does not move.
    #[test]
    fn resting_plate_is_held_by_its_weight() {
        let mut w = world_of_text(RESTING_PLATE, &[]);
        let mut c = Coupling::new(w.inputs.law.clone(), w.bodies.len());
        let dt = w.inputs.steps.contact_s;
        let weight = 0.016 * w.inputs.gravity_m_per_s2;
        let z0 = w
            .phys
            .bodies
            .get(w.bodies[0].handle)
            .map(|r| r.translation().z);
        for _ in 0..20 {
            apply(&mut c, &mut w, dt, None);
            step_rapier(&mut w, dt);
            let l = read(&mut c, &w, dt);
            assert!(l[0].in_sand);
            assert!(
                (l[0].force_n[2] - weight).abs() < 1e-6 * weight,
                "{:?}",
                l[0]
            );
            assert!(l[0].work_j.abs() < 1e-12);
            assert!((l[0].depth_m - 0.005).abs() < 1e-9, "{}", l[0].depth_m);
        }
        let z1 = w
            .phys
            .bodies
            .get(w.bodies[0].handle)
            .map(|r| r.translation().z);
        let (Some(z0), Some(z1)) = (z0, z1) else {
            panic!("stepper missing")
        };
        assert!((z1 - z0).abs() < 1e-12, "moved {} m", z1 - z0);
    }

    /// The hop's rise and books with the spring as rapier's implicit motor or at the start
    /// pose, for the Table 1 hopper with `sets`.
    fn hop(sets: &[String]) -> (f64, f64) {
        use crate::run::test_support::PAPER_VERTICAL;
        use crate::run::{RunOptions, run};
        let ls =
            sandhopper_scene::scene::parse(PAPER_VERTICAL, std::path::Path::new("test.toml"), sets)
                .expect("scene");
        let r = run(&ls, RunOptions::default()).expect("run");
        assert!(r.error.is_none(), "{:?}", r.error);
        let e = &r.summary.energy;
        (r.summary.max_body_rise_m, e.residual_j / e.spring_j)
    }

    /// The `rft3d` hop at 20 deg, the slowest of its Table 2 angles to converge: with the spring
    /// at the start pose a step of 1.6e-4 s holds the rise within 0.5 % of its dt -> 0 limit
    /// (the first-order Richardson extrapolation `2 R(h / 2) - R(h)` of the implicit spring at
    /// 2.5e-6 and 1.25e-6 s) and the books within 0.5 % of the spring's energy. The implicit
    /// spring at the same step loses `ks dt / cs` = 19 % of the damper's dissipation (about 0.02
    /// J of the 0.70 J) on top of it, a few % of the rise: more than 1 % off. Both treatments
    /// tend to the same limit (their difference at 2.5e-6 s is within 0.05 %, the implicit
    /// spring's own error there being ~0.07 %).
    #[test]
    fn the_spring_at_the_start_pose_removes_the_implicit_loss() {
        let set = |dt: f64, start: bool| {
            vec![
                "medium.law=\"rft3d\"".to_string(),
                "stepper.slope_deg=20".to_string(),
                format!("solver.dt_contact_s={dt:e}"),
                format!("solver.spring_at_start_pose={start}"),
            ]
        };
        let (fine, _) = hop(&set(2.5e-6, false));
        let (finer, _) = hop(&set(1.25e-6, false));
        let limit = 2.0 * finer - fine;
        let (start, books) = hop(&set(1.6e-4, true));
        assert!((start / limit - 1.0).abs() < 5e-3, "{start} vs {limit}");
        assert!(books.abs() < 5e-3, "books {books}");
        let (implicit, _) = hop(&set(1.6e-4, false));
        assert!(
            (implicit / limit - 1.0).abs() > 1e-2,
            "{implicit} vs {limit}"
        );
        let (start_fine, _) = hop(&set(2.5e-6, true));
        assert!(
            (start_fine / limit - 1.0).abs() < 5e-4,
            "{start_fine} vs {limit}"
        );
    }

    /// A locked hopper thrown up at 2 m/s from 1 m above the sand, 200 flight steps of 1e-3 s:
    /// with the lag taken back its centre of mass follows `z0 + v t - g t^2 / 2` and its
    /// velocity `v - g t` to round-off (rapier alone lags by `g t dt / 2` = 1 mm at t = 0.2 s).
    #[test]
    fn the_flight_step_is_exact_for_the_translation() {
        use crate::run::test_support::{set_motion, world_of};
        let mut w = world_of("", &["hopper.precompression_m=0"]);
        set_motion(&mut w, 1.0, 2.0);
        let g = w.inputs.gravity_m_per_s2;
        let h = w.bodies[1].handle;
        let z = |w: &SimWorld| w.phys.bodies.get(h).map(|rb| rb.translation().z);
        let z0 = z(&w).expect("body");
        let dt = 1e-3;
        for _ in 0..200 {
            step_rapier(&mut w, dt);
            correct_flight_lag(&mut w, dt);
        }
        let t = 200.0 * dt;
        let want = z0 + 2.0 * t - 0.5 * g * t * t;
        let got = z(&w).expect("body");
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        let vz = w.phys.bodies.get(h).map(|rb| rb.linvel().z).expect("body");
        assert!((vz - (2.0 - g * t)).abs() < 1e-12, "{vz}");
    }
}
