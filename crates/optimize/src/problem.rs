//! What is searched: the scene with its `--set` overrides, the keys with their ranges, the
//! objectives, the constraints and the engine. [`Problem::new`] checks every flag, and loads
//! the scene with each key at each bound, before anything runs.

use crate::error::OptimizeError;
use crate::spec::{Constraint, Objective, check_compatible, parse_constraint, parse_objective};
use sandhopper_scene::scene::{self, LoadedScene};
use sandhopper_sweep::{
    Engine, ParamRange, SweepError, numeric_value, params_of_scene, parse_param_range,
};
use std::path::PathBuf;

/// The flags of an optimisation, as given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProblemSpec {
    pub scene: PathBuf,
    /// `--set key=value`, applied to every evaluation.
    pub sets: Vec<String>,
    /// `--param KEY=LO:HI`.
    pub params: Vec<String>,
    /// `--objective METRIC[:min|:max]`.
    pub objectives: Vec<String>,
    /// `--minimize`: bare objectives are minimised.
    pub minimize: bool,
    /// `--constraint METRIC<=VALUE` or `>=`.
    pub constraints: Vec<String>,
    pub engine: Engine,
}

/// A checked optimisation problem.
#[derive(Debug, Clone)]
pub struct Problem {
    pub scene_path: PathBuf,
    scene_text: String,
    pub sets: Vec<String>,
    pub params: Vec<ParamRange>,
    pub objectives: Vec<Objective>,
    pub constraints: Vec<Constraint>,
    pub engine: Engine,
}

impl Problem {
    pub fn new(spec: &ProblemSpec) -> Result<Problem, OptimizeError> {
        if spec.params.is_empty() {
            return Err(OptimizeError::flag(
                "--param",
                "",
                "give at least one KEY=LO:HI, e.g. --param stepper.width_m=0.04:0.12",
            ));
        }
        if spec.objectives.is_empty() || spec.objectives.len() > 2 {
            return Err(OptimizeError::flag(
                "--objective",
                &spec.objectives.join(" "),
                format!(
                    "give one or two objectives (got {}), e.g. --objective max_body_rise_m",
                    spec.objectives.len()
                ),
            ));
        }
        let objectives = spec
            .objectives
            .iter()
            .map(|o| parse_objective(o, spec.minimize))
            .collect::<Result<Vec<_>, _>>()?;
        if objectives.len() == 2 && objectives[0].metric == objectives[1].metric {
            return Err(OptimizeError::flag(
                "--objective",
                &objectives[1].metric,
                "the two objectives are the same metric",
            ));
        }
        let constraints = spec
            .constraints
            .iter()
            .map(|c| parse_constraint(c))
            .collect::<Result<Vec<_>, _>>()?;
        check_compatible(&constraints)?;
        let scene_text = std::fs::read_to_string(&spec.scene).map_err(|e| {
            SweepError::Scene(sandhopper_scene::SceneError::SceneRead {
                path: spec.scene.clone(),
                reason: e.to_string(),
            })
        })?;
        let base = scene::parse(&scene_text, &spec.scene, &spec.sets).map_err(SweepError::from)?;
        if spec.engine == Engine::Reduced {
            params_of_scene(&base)?;
        }
        let mut params: Vec<ParamRange> = Vec::new();
        for p in &spec.params {
            let r = parse_param_range("--param", p)?;
            if params.iter().any(|q| q.key == r.key) {
                return Err(OptimizeError::flag(
                    "--param",
                    p,
                    format!("`{}` is given twice", r.key),
                ));
            }
            numeric_value(&base.scene, "--param", &r.key)?;
            params.push(r);
        }
        let problem = Problem {
            scene_path: spec.scene.clone(),
            scene_text,
            sets: spec.sets.clone(),
            params,
            objectives,
            constraints,
            engine: spec.engine,
        };
        let mid = vec![0.5; problem.params.len()];
        for (j, p) in spec.params.iter().enumerate() {
            for (bound, x) in [("LO", 0.0), ("HI", 1.0)] {
                let mut at = mid.clone();
                at[j] = x;
                problem.scene_at(&at).map_err(|e| {
                    OptimizeError::flag(
                        "--param",
                        p,
                        format!("at {bound} = {}: {e}", problem.theta(&at)[j]),
                    )
                })?;
            }
        }
        Ok(problem)
    }

    /// The key values at unit coordinates `x` (`theta = lo + (hi - lo) x`, within the bounds).
    pub fn theta(&self, x: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(x)
            .map(|(p, x)| (p.lo + (p.hi - p.lo) * x).clamp(p.lo, p.hi))
            .collect()
    }

    /// The values as text (Rust's shortest round-trip form, so they read back bit for bit).
    pub fn values(&self, x: &[f64]) -> Vec<String> {
        self.theta(x).iter().map(|t| format!("{t:?}")).collect()
    }

    /// The `--set` overrides of the evaluation at `x`.
    pub fn overrides(&self, x: &[f64]) -> Vec<String> {
        let mut o = self.sets.clone();
        o.extend(
            self.params
                .iter()
                .zip(self.values(x))
                .map(|(p, v)| format!("{}={v}", p.key)),
        );
        o
    }

    /// The keys and values, for messages (`stepper.width_m=0.1 stepper.height_m=0.05`).
    pub fn assignment(&self, x: &[f64]) -> String {
        self.params
            .iter()
            .zip(self.values(x))
            .map(|(p, v)| format!("{}={v}", p.key))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The scene of the evaluation at `x`.
    pub fn scene_at(&self, x: &[f64]) -> Result<LoadedScene, SweepError> {
        Ok(scene::parse(
            &self.scene_text,
            &self.scene_path,
            &self.overrides(x),
        )?)
    }

    /// The searched keys.
    pub fn keys(&self) -> Vec<String> {
        self.params.iter().map(|p| p.key.clone()).collect()
    }
}
