//! Stage 7b: check the stop conditions and the guard.
//!
//! A run stops at `stop.t_max_s`, or at the event `stop.at` names (the apex; the first landing
//! after it; 0.05 s at rest after landing), when a body's bounding box leaves the heightfield's
//! extent (a clean stop: the surface beyond is unknown, the run up to there is valid), or when
//! the guard found the state outside what a sensible run reaches: a number that is not finite
//! (the pose or velocity of any rapier body, or the sand's wrench on a body), a body beyond
//! [`MAX_DISTANCE_M`], faster
//! than [`MAX_SPEED_M_PER_S`] or deeper than [`MAX_DEPTH_M`], energy beyond its books by more
//! than a quarter of the run's energy scale, or a spring-damper that returned more than that.

use super::summary::StopReason;
use super::track::Tracker;
use crate::SimError;
use crate::coupling::{SandLoad, body_motion, deepest_vertex_depth_m};
use crate::energy::EnergyBooks;
use crate::inputs::StopRule;
use crate::world::{SimWorld, v3};
use rapier3d_f64::prelude::RigidBody;
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{LoadedScene, StopAt};

/// Limits of a sensible run, one constant each, shared with the scene keys that set a start
/// ([`sandhopper_scene::scene::limits`]): the guard's speed is below rapier's own clamp of
/// linear speeds (400 m/s), so that the guard fires first.
pub use sandhopper_scene::scene::limits::{MAX_DEPTH_M, MAX_DISTANCE_M, MAX_SPEED_M_PER_S};
/// Share of the run's energy scale by which the books may be off before the guard stops it.
pub const ENERGY_TOLERANCE: f64 = 0.25;
/// Time at rest after landing that counts as settled, s.
pub const SETTLE_TIME_S: f64 = 0.05;

/// Whether the run stops at `t_s` (before stepping on), and why.
pub fn check(rule: &StopRule, t_s: f64, tracker: &Tracker) -> Option<StopReason> {
    if t_s >= rule.t_max_s - 1e-12 {
        return Some(StopReason::TimeLimit);
    }
    if tracker.left_terrain {
        return Some(StopReason::LeftTerrain);
    }
    match rule.at {
        StopAt::Apex => tracker.apex.map(|_| StopReason::Apex),
        StopAt::Landing => tracker.landed.then_some(StopReason::Landing),
        StopAt::Settle => tracker
            .settle_since_s
            .is_some_and(|s0| t_s - s0 >= SETTLE_TIME_S)
            .then_some(StopReason::Settled),
        StopAt::Time => None,
    }
}

/// The guard: `Some(error)` when the state left the sensible range.
pub fn guard(
    w: &SimWorld,
    t_s: f64,
    books: &EnergyBooks,
    scale_j: f64,
    loads: &[SandLoad],
) -> Option<SimError> {
    let hint =
        "reduce solver.dt_contact_s (and solver.dt_flight_s), or check masses and stiffnesses";
    let numerical = |body: String, quantity: String| SimError::Numerical {
        t_s,
        body,
        quantity,
        hint: hint.into(),
    };
    // Every rapier body (the ground and any other body included): pose and velocities.
    for (handle, rb) in w.phys.bodies.iter() {
        if !rigid_body_is_finite(rb) {
            let name = w.bodies.iter().find(|b| b.handle == handle).map_or_else(
                || "a rapier body".to_string(),
                |b| b.role.name().to_string(),
            );
            return Some(numerical(
                name,
                "position, rotation or velocity is not a finite number".into(),
            ));
        }
    }
    for (k, b) in w.bodies.iter().enumerate() {
        let rb = w.phys.bodies.get(b.handle)?;
        let m = body_motion(rb, b.local_com_m);
        let name = b.role.name().to_string();
        // The sand's wrench and work of the last step.
        if let Some(l) = loads.get(k)
            && !sand_load_is_finite(l)
        {
            return Some(numerical(
                name,
                format!(
                    "the sand's wrench is not a finite number (force {:?} N, torque {:?} N m, work {:e} J, depth {:e} m)",
                    l.force_n, l.torque_n_m, l.work_j, l.depth_m
                ),
            ));
        }
        let dist = v3(m.translation_m).length();
        let speed = v3(m.linear_velocity_m_per_s).length();
        if dist > MAX_DISTANCE_M || speed > MAX_SPEED_M_PER_S || loads[k].depth_m > MAX_DEPTH_M {
            return Some(numerical(
                name,
                format!(
                    "left the sensible range (distance {dist:.3e} m, speed {speed:.3e} m/s, depth {:.3e} m; limits {MAX_DISTANCE_M} m, {MAX_SPEED_M_PER_S} m/s, {MAX_DEPTH_M} m)",
                    loads[k].depth_m
                ),
            ));
        }
    }
    // The spring-damper's book is measured from the motor's impulse, so the residual cannot
    // see it go wrong: a damper that returned energy is energy from nowhere.
    if !books.damper_j.is_finite() || books.damper_j < -ENERGY_TOLERANCE * scale_j {
        return Some(numerical(
            "system".into(),
            format!(
                "energy grew beyond its books: the spring-damper returned {:.4e} J (a damper only dissipates) against a scale of {:.4e} J",
                -books.damper_j, scale_j
            ),
        ));
    }
    if !books.residual_j.is_finite() || books.residual_j.abs() > ENERGY_TOLERANCE * scale_j {
        let how = if books.residual_j < 0.0 {
            "vanished"
        } else {
            "grew"
        };
        return Some(numerical(
            "system".into(),
            format!(
                "energy {how} beyond its books: residual {:.4e} J against a scale of {:.4e} J",
                books.residual_j, scale_j
            ),
        ));
    }
    None
}

/// The start of a run against the guard's limits: a body that starts deeper than
/// [`MAX_DEPTH_M`] below the local surface, farther than [`MAX_DISTANCE_M`] from the origin or
/// faster than [`MAX_SPEED_M_PER_S`] would stop the run at its first step as a numerical
/// error, although it is the scene that placed it there. Refused as input instead, naming the
/// key that placed it (for the depth: the terrain's when the surface is not flat, else
/// `stepper.initial_sinkage_m`).
pub fn check_start(w: &SimWorld, ls: &LoadedScene) -> Result<(), SimError> {
    let sc = &ls.scene;
    let refuse = |key: &str, value: String, allowed: String| {
        SimError::Scene(SceneError::SceneValue {
            path: ls.path.clone(),
            key: key.to_string(),
            value,
            allowed,
        })
    };
    let depth_key = if let Some(f) = &sc.terrain.heightfield_file {
        ("terrain.heightfield_file", format!("{f:?}"))
    } else if sc.terrain.slope_deg != 0.0 {
        ("terrain.slope_deg", sc.terrain.slope_deg.to_string())
    } else {
        (
            "stepper.initial_sinkage_m",
            sc.stepper.initial_sinkage_m.to_string(),
        )
    };
    for b in &w.bodies {
        let Some(rb) = w.phys.bodies.get(b.handle) else {
            continue;
        };
        let name = b.role.name();
        let depth = deepest_vertex_depth_m(rb, b, &w.inputs.terrain);
        if !depth.is_finite() || depth > MAX_DEPTH_M {
            return Err(refuse(
                depth_key.0,
                depth_key.1.clone(),
                format!(
                    "a start no deeper than the run's limit of {MAX_DEPTH_M} m below the local surface; with it the {name}'s lowest point starts {depth:.4} m below the surface"
                ),
            ));
        }
        let m = body_motion(rb, b.local_com_m);
        let dist = v3(m.translation_m).length();
        if !dist.is_finite() || dist > MAX_DISTANCE_M {
            return Err(refuse(
                "medium.surface_z_m",
                sc.medium.surface_z_m.to_string(),
                format!(
                    "a start within the run's limit of {MAX_DISTANCE_M} m of the origin; the {name} starts {dist:.4e} m from it"
                ),
            ));
        }
        let speed = v3(m.linear_velocity_m_per_s).length();
        if !speed.is_finite() || speed > MAX_SPEED_M_PER_S {
            return Err(refuse(
                "stepper.initial_velocity_m_per_s",
                format!("{:?}", sc.stepper.initial_velocity_m_per_s),
                format!(
                    "a speed of at most {MAX_SPEED_M_PER_S} m/s (the run's limit); the {name} starts at {speed:.4e} m/s"
                ),
            ));
        }
    }
    Ok(())
}

/// Whether a rapier body's position, rotation and velocities are all finite.
pub fn rigid_body_is_finite(rb: &RigidBody) -> bool {
    rb.translation().is_finite()
        && rb.rotation().is_finite()
        && rb.linvel().is_finite()
        && rb.angvel().is_finite()
}

/// Whether a step's sand load (force, torque, work, depth, elasto-plastic energies) is finite.
pub fn sand_load_is_finite(l: &SandLoad) -> bool {
    l.force_n.iter().chain(&l.torque_n_m).all(|x| x.is_finite())
        && l.work_j.is_finite()
        && l.depth_m.is_finite()
        && l.recoverable_j.is_finite()
        && l.elastic_work_j.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::world_of;
    use crate::run::track::Apex;
    use rapier3d_f64::glamx::DVec3;

    /// `t_max_s` wins over everything; with `stop.at = "apex"` the run stops once an apex is
    /// seen, and never before.
    #[test]
    fn stops_at_the_apex_or_the_time_limit() {
        let w = world_of("", &[]);
        let mut tr = Tracker::start(&w, None).expect("bodies");
        let rule = w.inputs.stop;
        assert_eq!(rule.at, StopAt::Apex);
        assert_eq!(check(&rule, 0.1, &tr), None);
        tr.apex = Some(Apex {
            t_s: 0.1,
            com_m: DVec3::ZERO,
            axis: DVec3::Z,
        });
        assert_eq!(check(&rule, 0.1, &tr), Some(StopReason::Apex));
        assert_eq!(check(&rule, rule.t_max_s, &tr), Some(StopReason::TimeLimit));
    }

    /// The guard passes the state at t = 0, and refuses books whose residual is not finite or
    /// is beyond a quarter of the energy scale, or whose damper gave energy back.
    #[test]
    fn guard_refuses_broken_books() {
        let w = world_of("", &[]);
        let loads = vec![SandLoad::default(); 2];
        let mut b = EnergyBooks::default();
        assert!(guard(&w, 0.0, &b, 1.0, &loads).is_none());
        b.residual_j = -0.2;
        assert!(guard(&w, 0.0, &b, 1.0, &loads).is_none());
        b.residual_j = -0.3;
        let e = guard(&w, 0.0, &b, 1.0, &loads).expect("energy vanished");
        assert!(e.to_string().contains("vanished"), "{e}");
        b.residual_j = f64::NAN;
        assert!(guard(&w, 0.0, &b, 1.0, &loads).is_some());
        b.residual_j = 0.0;
        b.damper_j = -0.3;
        let e = guard(&w, 0.0, &b, 1.0, &loads).expect("damper returned energy");
        assert!(e.to_string().contains("grew"), "{e}");
    }

    /// A non-finite number anywhere in a rapier body is refused: the stepper's velocity, the
    /// body's spin, and the ground (a body the stages never read) alike.
    #[test]
    fn guard_refuses_a_non_finite_rapier_body() {
        let loads = vec![SandLoad::default(); 2];
        let b = EnergyBooks::default();
        let poison: [fn(&mut RigidBody); 3] = [
            |rb| rb.set_linvel(DVec3::new(0.0, f64::NAN, 0.0), false),
            |rb| rb.set_angvel(DVec3::new(f64::INFINITY, 0.0, 0.0), false),
            |rb| rb.set_translation(DVec3::new(0.0, 0.0, f64::NEG_INFINITY), false),
        ];
        for (k, f) in poison.into_iter().enumerate() {
            let mut w = world_of("", &[]);
            let handle = [w.bodies[0].handle, w.bodies[1].handle, w.ground][k];
            assert!(guard(&w, 0.0, &b, 1.0, &loads).is_none());
            if let Some(rb) = w.phys.bodies.get_mut(handle) {
                f(rb);
            }
            let e = guard(&w, 0.0, &b, 1.0, &loads).expect("non-finite body");
            assert!(e.is_numerical(), "{e}");
            assert!(e.to_string().contains("not a finite number"), "{e}");
        }
    }

    /// A sand wrench that is not finite is refused, whatever the bodies do.
    #[test]
    fn guard_refuses_a_non_finite_sand_wrench() {
        let w = world_of("", &[]);
        let b = EnergyBooks::default();
        for k in 0..4 {
            let mut loads = vec![SandLoad::default(); 2];
            match k {
                0 => loads[0].force_n[2] = f64::NAN,
                1 => loads[1].torque_n_m[0] = f64::INFINITY,
                2 => loads[0].work_j = f64::NAN,
                _ => loads[1].depth_m = f64::NAN,
            }
            let e = guard(&w, 0.0, &b, 1.0, &loads).expect("non-finite sand load");
            assert!(e.to_string().contains("sand's wrench"), "{e}");
        }
    }

    /// A state turned non-finite in the middle of a run ends it at the next step with the
    /// numerical error, and the result says it is not complete.
    #[test]
    fn a_non_finite_state_ends_the_run_incomplete() {
        use crate::coupling::Coupling;
        use crate::run::{Run, RunOptions, summary::RunLabel};
        use std::ops::ControlFlow;
        let w = world_of("", &[]);
        let c = Coupling::new(w.inputs.law.clone(), w.bodies.len());
        let mut run = Run::start(w, c, &mut RunOptions::default()).expect("run");
        for _ in 0..100 {
            assert_eq!(run.advance(None), ControlFlow::Continue(()));
        }
        let h = run.w.bodies[1].handle;
        if let Some(rb) = run.w.phys.bodies.get_mut(h) {
            rb.set_linvel(DVec3::new(0.0, 0.0, f64::NAN), false);
        }
        // Rapier carries the NaN on; the guard after the step sees it, the next pass stops.
        assert_eq!(run.advance(None), ControlFlow::Continue(()));
        assert_eq!(
            run.advance(None),
            ControlFlow::Break(StopReason::NumericalError)
        );
        let label = RunLabel {
            scene: "t",
            law: "rft",
            notes: &[],
        };
        let r = run.finish(&label, StopReason::NumericalError);
        assert!(!r.summary.complete);
        assert_eq!(r.summary.stop_reason, StopReason::NumericalError);
        let e = r.error.expect("the numerical error");
        assert!(
            e.is_numerical() && e.to_string().contains("not a finite number"),
            "{e}"
        );
    }
}
