//! Engines: what evaluates a case's scene into its [`Metrics`].
//!
//! | engine | name | what runs |
//! |---|---|---|
//! | [`Engine::Sandbox`] | `3d` | the 3-D sandbox: rapier bodies with per-facet RFT (`sandhopper_sim::run`) |
//! | [`Engine::Reduced`] | `reduced` | the seed paper's reduced two-mass model (`sandhopper_paper`), with the parameters the scene gives ([`params_of_scene`]) |
//!
//! [`evaluate`] runs many cases on a local thread pool and returns their outcomes in case
//! order, the same for any number of threads (every run is deterministic and each case runs
//! alone on its thread).

pub use crate::engine_kind::Engine;
use crate::error::{CaseError, SweepError};
use crate::execute::{for_each_parallel, pool};
use crate::metrics::{Failure, FailureKind, Metrics};
use crate::plan::SweepPlan;
use sandhopper_paper::{EndReason, HopResult, HopperParams, ParamKey, SandLaw, SolverOptions};
use sandhopper_scene::scene::{LawName, LoadedScene, Shape};
use sandhopper_sim::SimError;
use sandhopper_sim::inputs::MediumGravity;
use sandhopper_sim::recorder::Recorder;
use sandhopper_sim::run::{self, RunOptions};

/// The outcome of one case: its metrics, or why it has none complete.
pub type Outcome = Result<Metrics, CaseError>;

/// The reduced model's law for a scene's `medium.law`: the elastic Eq. 5 for an elastic law
/// (`paper`), the resistive plate for the resistive (RFT) laws (the registry's descriptor says
/// which a law is).
pub fn reduced_law(law: LawName) -> SandLaw {
    if law.is_resistive() {
        SandLaw::Resistive
    } else {
        SandLaw::Paper
    }
}

/// The reduced model's parameters read from a hopper scene: masses, spring, damping,
/// precompression, plate, sinkage, zeta at the scene's gravity ([`MediumGravity::zeta`]) and
/// coefficients (the slope is left at Table 1's; see
/// [`HopperParams::with_slope_deg`]).
pub fn params_of_scene(ls: &LoadedScene) -> Result<HopperParams, SweepError> {
    let sc = &ls.scene;
    let bad = |reason: String| SweepError::Engine {
        path: ls.path.clone(),
        reason,
    };
    let (Some(body), Some(h)) = (&sc.body, &sc.hopper) else {
        return Err(bad(
            "the reduced model needs a hopper scene ([body] and [hopper]), like scenes/paper_vertical.toml"
                .into(),
        ));
    };
    if sc.stepper.shape != Shape::Plate {
        return Err(bad(
            "the reduced model needs a plate stepper (it is a flat plate)".into(),
        ));
    }
    let mut p = HopperParams::table1();
    p.g_m_per_s2 = sc.world.gravity_m_per_s2;
    p.body_mass_kg = body.mass_kg;
    p.stepper_mass_kg = sc.stepper.mass_kg;
    p.spring_stiffness_n_per_m = h.spring_stiffness_n_per_m;
    p.damping_n_s_per_m = h.damping_n_s_per_m;
    p.precompression_m = h.precompression_m;
    p.initial_sinkage_m = sc.stepper.initial_sinkage_m;
    p.stepper_width_m = sc.stepper.geometry.width_m;
    p.stepper_height_m = sc.stepper.geometry.height_m;
    p.stepper_thickness_m = sc.stepper.geometry.thickness_m;
    p.zeta = MediumGravity::zeta(sc);
    p.coefficients = sc.coefficients(&ls.path).map_err(|e| bad(e.to_string()))?;
    p.validate()
        .map_err(|e| bad(format!("reduced-model parameters: {e}")))?;
    Ok(p)
}

/// The scene key of a reduced-model parameter (what [`params_of_scene`] reads it from); `None`
/// for the slope, which each case sets.
pub fn scene_key(k: ParamKey) -> Option<&'static str> {
    Some(match k {
        ParamKey::Gravity => "world.gravity_m_per_s2",
        ParamKey::BodyMass => "body.mass_kg",
        ParamKey::StepperMass => "stepper.mass_kg",
        ParamKey::SpringStiffness => "hopper.spring_stiffness_n_per_m",
        ParamKey::Damping => "hopper.damping_n_s_per_m",
        ParamKey::Precompression => "hopper.precompression_m",
        ParamKey::InitialSinkage => "stepper.initial_sinkage_m",
        ParamKey::StepperWidth => "stepper.width_m",
        ParamKey::StepperHeight => "stepper.height_m",
        ParamKey::StepperThickness => "stepper.thickness_m",
        ParamKey::Zeta => "medium.zeta",
        ParamKey::Slope => return None,
    })
}

/// The metrics of a reduced-model hop (no horizontal motion, tilt or drag in one dimension).
pub fn metrics_of_hop(r: &HopResult) -> Metrics {
    let e = &r.energy;
    Metrics {
        max_body_rise_m: Some(r.max_body_rise_m),
        apex_time_s: Some(r.apex_time_s),
        release_time_s: r.release_time_s,
        max_sinkage_m: Some(r.max_sinkage_m),
        horizontal_displacement_m: None,
        body_tilt_at_apex_deg: None,
        energy_spring_j: Some(e.spring_j),
        energy_kinetic_j: Some(e.kinetic_j),
        energy_potential_j: Some(e.potential_j),
        energy_spring_now_j: Some(e.spring_end_j),
        energy_damper_j: Some(e.damper_j),
        energy_sand_work_j: Some(e.sand_work_j),
        energy_lock_loss_j: Some(e.lock_loss_j),
        energy_residual_j: Some(e.residual_j),
        mean_drag_force_n: None,
        total_distance_m: None,
        cost_of_transport: None,
        footprint_area_m2: None,
        peak_pressure_pa: None,
        peak_mount_force_n: None,
        peak_mount_moment_n_m: None,
        complete: true,
        stop_reason: match r.end {
            EndReason::Apex => "apex".into(),
            EndReason::TimeLimit => "t_max_s reached".into(),
        },
    }
}

fn failure(kind: FailureKind, message: String) -> CaseError {
    CaseError {
        failure: Failure { kind, message },
        partial: None,
    }
}

fn kind_of(e: &SimError) -> FailureKind {
    if e.is_numerical() {
        FailureKind::Numerical
    } else if e.is_input() {
        FailureKind::Input
    } else {
        FailureKind::Other
    }
}

/// The reduced model on a case's scene (its slope, and the law its `medium.law` maps to).
fn run_reduced(ls: &LoadedScene) -> Result<Metrics, CaseError> {
    let p = params_of_scene(ls)
        .and_then(|p| {
            p.with_slope_deg(ls.scene.stepper.slope_deg)
                .map_err(|e| SweepError::Engine {
                    path: ls.path.clone(),
                    reason: e.to_string(),
                })
        })
        .map_err(|e| failure(FailureKind::Input, e.to_string()))?;
    let law = reduced_law(ls.scene.medium.law);
    let r = sandhopper_paper::simulate(&p, law, &SolverOptions::default()).map_err(|e| {
        let kind = match e {
            sandhopper_paper::SimError::Params(_) => FailureKind::Input,
            _ => FailureKind::Numerical,
        };
        failure(
            kind,
            format!("slope {} deg: {e}", ls.scene.stepper.slope_deg),
        )
    })?;
    Ok(metrics_of_hop(&r))
}

/// The metrics with the stepper's footprint (of the scene, at its slope) filled in; a failed
/// case keeps its partial metrics' footprint too.
fn with_footprint(ls: &LoadedScene, outcome: Outcome) -> Outcome {
    let area = sandhopper_sim::footprint::stepper_footprint_area_m2(ls).ok();
    match outcome {
        Ok(mut m) => {
            m.footprint_area_m2 = area;
            Ok(m)
        }
        Err(mut e) => {
            if let Some(m) = e.partial.as_mut() {
                m.footprint_area_m2 = area;
            }
            Err(e)
        }
    }
}

/// The 3-D sandbox on a case's scene; a run that went wrong midway keeps its partial metrics.
fn run_sandbox(
    ls: &LoadedScene,
    recorder: Option<&mut (dyn Recorder + Send + 'static)>,
) -> Result<Metrics, CaseError> {
    let opts = RunOptions {
        recorder: recorder.map(|r| r as &mut dyn Recorder),
        ..RunOptions::default()
    };
    match run::run(ls, opts) {
        Ok(r) => match &r.error {
            None => Ok(Metrics::from_summary(&r.summary, false)),
            Some(e) => Err(CaseError {
                failure: Failure {
                    kind: kind_of(e),
                    message: e.to_string(),
                },
                partial: Some(Box::new(Metrics::from_summary(&r.summary, true))),
            }),
        },
        Err(e) => Err(failure(kind_of(&e), e.to_string())),
    }
}

/// Evaluate one case's scene with `engine`, logging a 3-D run to `recorder` when given. A
/// panic is caught and returned as a [`FailureKind::Panic`] failure.
pub fn evaluate_scene(
    engine: Engine,
    ls: &LoadedScene,
    recorder: Option<&mut (dyn Recorder + Send + 'static)>,
) -> Outcome {
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match engine {
        Engine::Sandbox => with_footprint(ls, run_sandbox(ls, recorder)),
        Engine::Reduced => with_footprint(ls, run_reduced(ls)),
    }));
    outcome.unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        Err(failure(FailureKind::Panic, format!("panic: {msg}")))
    })
}

/// Evaluate every scene with `engine` on `jobs` threads (0: all cores; never more than the
/// cores or the cases, [`crate::execute::workers`]); the outcomes in the
/// order of `cases`, identical for any `jobs`. The error is only the thread pool's.
pub fn evaluate(
    cases: &[LoadedScene],
    engine: Engine,
    jobs: usize,
) -> Result<Vec<Outcome>, SweepError> {
    let pool = pool(jobs, cases.len()).map_err(|reason| SweepError::Threads { reason })?;
    let mut out: Vec<Option<Outcome>> = vec![None; cases.len()];
    for_each_parallel(
        &pool,
        cases,
        |ls| evaluate_scene(engine, ls, None),
        |k, outcome| {
            out[k] = Some(outcome);
            Ok(())
        },
    )?;
    Ok(out
        .into_iter()
        .map(|o| o.unwrap_or_else(|| Err(failure(FailureKind::Other, "not evaluated".into()))))
        .collect())
}

/// Evaluate the cases of a plan (its shard) with `engine`: every case's scene is loaded and
/// checked first (as [`SweepPlan::load_cases`]); the outcomes with their case numbers, in case
/// order.
pub fn evaluate_plan(
    plan: &SweepPlan,
    engine: Engine,
    jobs: usize,
) -> Result<Vec<(usize, Outcome)>, SweepError> {
    let cases = plan.load_cases()?;
    let scenes: Vec<LoadedScene> = cases.iter().map(|c| c.scene.clone()).collect();
    let outcomes = evaluate(&scenes, engine, jobs)?;
    Ok(cases.iter().map(|c| c.index).zip(outcomes).collect())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use sandhopper_scene::scene;
    use std::path::PathBuf;

    fn scene_at(slope_deg: f64, extra: &[&str]) -> LoadedScene {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml");
        let mut o = vec![format!("stepper.slope_deg={slope_deg}")];
        o.extend(extra.iter().map(|s| s.to_string()));
        scene::load(&path, &o).unwrap()
    }

    /// The reduced engine is the paper's model with the scene's parameters at the scene's slope
    /// and the law its `medium.law` maps to.
    #[test]
    fn reduced_engine_is_the_paper_model_of_the_scene() {
        let ls = scene_at(45.0, &["medium.law=paper"]);
        let m = evaluate_scene(Engine::Reduced, &ls, None).unwrap();
        let p = params_of_scene(&ls).unwrap().with_slope_deg(45.0).unwrap();
        let r = sandhopper_paper::simulate(&p, SandLaw::Paper, &SolverOptions::default()).unwrap();
        assert_eq!(m.max_body_rise_m, Some(r.max_body_rise_m));
        assert_eq!(m.energy_spring_now_j, Some(r.energy.spring_end_j));
        assert_eq!(m.horizontal_displacement_m, None);
        assert!(m.complete);
        assert_eq!(m.stop_reason, "apex");
        let named = |n: &str| LawName::parse(n).unwrap();
        assert_eq!(reduced_law(named("dynamic-rft")), SandLaw::Resistive);
    }

    /// Outcomes come back in case order, bit for bit the same on one thread or three.
    #[test]
    fn evaluate_is_in_case_order_for_any_thread_count() {
        let scenes: Vec<LoadedScene> = [90.0, 30.0, 60.0, 45.0]
            .iter()
            .map(|s| {
                scene_at(
                    *s,
                    &["stepper.subdivisions=[4,3]", "solver.dt_contact_s=1e-4"],
                )
            })
            .collect();
        for engine in [Engine::Reduced, Engine::Sandbox] {
            let one = evaluate(&scenes, engine, 1).unwrap();
            let three = evaluate(&scenes, engine, 3).unwrap();
            assert_eq!(one, three, "{engine}");
            for (ls, m) in scenes.iter().zip(&one) {
                let alone = evaluate_scene(engine, ls, None);
                assert_eq!(&alone, m, "{engine}: case order");
            }
            let rise: Vec<f64> = one
                .iter()
                .map(|m| m.as_ref().unwrap().max_body_rise_m.unwrap())
                .collect();
            assert!(
                rise[0] > rise[1],
                "{engine}: 90 deg hops higher than 30: {rise:?}"
            );
        }
    }

    #[test]
    fn reduced_engine_needs_a_hopper_plate() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/lateral_drag.toml");
        let ls = scene::load(&path, &[]).unwrap();
        let e = evaluate_scene(Engine::Reduced, &ls, None).unwrap_err();
        assert_eq!(e.failure.kind, FailureKind::Input);
        assert!(e.partial.is_none());
        assert!(params_of_scene(&ls).unwrap_err().is_input());
    }
}
