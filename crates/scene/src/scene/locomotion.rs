//! The `[locomotion]` section of a general scene: which body is a walker's base and which are
//! its feet, for the walking summary (`distance_m`, `mean_speed_m_per_s`, `cost_of_transport`,
//! `mean_foot_sinkage_m`; computed by the sim crate's `assembly/locomotion.rs`).

use std::path::Path;

use super::declare::section;
use super::schema::{Allowed, Bounds};
use crate::SceneError;

section! {
    /// A walker's base and feet, for the walking summary.
    pub struct Locomotion in "locomotion" {
        pub base: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "the body whose centre of mass `distance_m` and `mean_speed_m_per_s` follow (a body's name; a `[robot]` link's is its URDF name with the robot's `prefix`)",
        }
        pub feet: Vec<String> = (Vec::new()) {
            unit: "-",
            allowed: Allowed::Text,
            note: "a list of body names, each with `sand = true`",
            meaning: "the feet whose depth below the surface, while in the sand, `mean_foot_sinkage_m` averages (over time, then over the feet)",
        }
        pub from_s: f64 = 0.0 {
            unit: "s",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "the walk's start: `distance_m` is from the base's centre of mass at this time (after the robot has settled into the sand), `mean_speed_m_per_s` is over the time after it, and the drives' work and the feet's sinkage are counted after it",
        }
        pub forward: [f64; 3] = [1.0, 0.0, 0.0] {
            unit: "-",
            allowed: Allowed::Numbers { len: 3, each: Bounds::FINITE },
            meaning: "the direction `distance_m` is counted along (world; horizontal part, normalised)",
        }
    }
}

impl Locomotion {
    /// Every name must be a body of the scene; `forward` must have a horizontal part.
    pub(crate) fn check_names(&self, path: &Path, bodies: &[String]) -> Result<(), SceneError> {
        let bad = |key: &str, value: &str, allowed: String| SceneError::SceneValue {
            path: path.to_path_buf(),
            key: format!("locomotion.{key}"),
            value: value.to_string(),
            allowed,
        };
        let known = |n: &str| bodies.iter().any(|b| b == n);
        if !known(&self.base) {
            return Err(bad(
                "base",
                &self.base,
                format!("a body of the scene: {}", bodies.join(", ")),
            ));
        }
        for f in &self.feet {
            if !known(f) {
                return Err(bad(
                    "feet",
                    f,
                    format!("bodies of the scene: {}", bodies.join(", ")),
                ));
            }
        }
        let [x, y, _] = self.forward;
        if x.hypot(y) < 1e-12 {
            return Err(bad(
                "forward",
                &format!("{:?}", self.forward),
                "a direction with a horizontal part".into(),
            ));
        }
        Ok(())
    }
}
