//! The plan of a sweep: a scene, `--set` overrides applied to every case, and the varied keys.
//!
//! The cases are the cartesian product of the varied values, numbered `0..total` with the
//! **first** varied key slowest and the last one fastest (the order of nested loops written in
//! the order of the flags). Each case is the scene with the `--set` overrides and then the
//! case's values applied as overrides. [`Manifest`] is the plan as `sweep.json` stores it.

use crate::engine_kind::Engine;
use crate::error::SweepError;
use crate::shard::Shard;
use crate::value::expand_values;
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{self, LoadedScene};
use sandhopper_sim::SimError;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

pub use crate::value::MAX_CASES;
/// Format tag of `sweep.json`.
pub const MANIFEST_FORMAT: &str = "sandhopper-sweep/1";

/// One varied key and the values it takes (as `--set` value text).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Vary {
    /// `section.name`.
    pub key: String,
    /// The spec as written (`20:90:5`, `1,2,4`).
    pub spec: String,
    /// The values, in order.
    pub values: Vec<String>,
}

impl std::str::FromStr for Vary {
    type Err = SweepError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_vary(s)
    }
}

/// Parse `key=LIST_OR_RANGE`.
pub fn parse_vary(arg: &str) -> Result<Vary, SweepError> {
    let bad = |reason: String| SweepError::Vary {
        spec: arg.to_string(),
        reason,
    };
    let (key, spec) = arg.split_once('=').ok_or_else(|| {
        bad("expected key=LIST or key=START:STOP:STEP, e.g. stepper.slope_deg=20:90:5".into())
    })?;
    let key = key.trim();
    check_key("--vary", key)?;
    let spec = spec.trim();
    let values = expand_values(spec).map_err(bad)?;
    Ok(Vary {
        key: key.to_string(),
        spec: spec.to_string(),
        values,
    })
}

/// Check that `key` is a `section.name` that `--set` accepts.
pub fn check_key(flag: &'static str, key: &str) -> Result<(), SweepError> {
    let bad = |reason: String| SweepError::Key {
        flag,
        key: key.to_string(),
        reason,
    };
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() != 2 || parts.iter().any(|p| p.is_empty()) {
        return Err(bad(format!(
            "the key must be section.name (sections: {})",
            scene::SETTABLE_SECTIONS.join(", ")
        )));
    }
    if !scene::SETTABLE_SECTIONS.contains(&parts[0]) {
        return Err(bad(format!(
            "unknown key `{key}`: unknown section `{}`; allowed: {}",
            parts[0],
            scene::SETTABLE_SECTIONS.join(", ")
        )));
    }
    let keys = scene::keys_of(parts[0]);
    if !keys.contains(&parts[1]) {
        return Err(bad(format!(
            "unknown key `{key}`; allowed in [{}]: {}",
            parts[0],
            keys.join(", ")
        )));
    }
    Ok(())
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    /// The scene path as given when the sweep started (kept when it is resumed from another
    /// spelling of the path: the result files name it).
    pub scene: String,
    /// What the scene is: [`crate::digest::scene_digest`] of the scene's values and of the
    /// files its cases name. Two sweeps are of the same scene when their digests agree,
    /// whatever the path's spelling. Absent in a directory written without it (then the path
    /// is compared).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_digest: Option<String>,
    pub varies: Vec<Vary>,
    pub sets: Vec<String>,
    pub shard: Option<Shard>,
    pub total_cases: usize,
    /// Left out of the file for the 3-D sandbox (as before engines were chosen).
    #[serde(default, skip_serializing_if = "Engine::is_sandbox")]
    pub engine: Engine,
}

impl Manifest {
    /// How `other` differs from `self`, shard aside (empty: the same sweep).
    pub fn differences(&self, other: &Manifest) -> Vec<String> {
        let mut d = Vec::new();
        match (&self.scene_digest, &other.scene_digest) {
            (Some(a), Some(b)) => {
                if a != b {
                    d.push(format!(
                        "the scene's content (the scene `{}` as the sweep started, now `{}`: a value in it, or a mesh or heightfield it names, differs; digest stored {a}, now {b})",
                        self.scene, other.scene
                    ));
                }
            }
            _ => {
                if self.scene != other.scene {
                    d.push(format!(
                        "scene (stored `{}`, now `{}`)",
                        self.scene, other.scene
                    ));
                }
            }
        }
        let vary_text = |v: &[Vary]| {
            v.iter()
                .map(|v| format!("{}={}", v.key, v.values.join(",")))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let same_varies = self.varies.len() == other.varies.len()
            && self
                .varies
                .iter()
                .zip(&other.varies)
                .all(|(a, b)| a.key == b.key && a.values == b.values);
        if !same_varies {
            d.push(format!(
                "--vary (stored `{}`, now `{}`)",
                vary_text(&self.varies),
                vary_text(&other.varies)
            ));
        }
        if self.engine != other.engine {
            d.push(format!(
                "engine (stored `{}`, now `{}`)",
                self.engine, other.engine
            ));
        }
        if self.sets != other.sets {
            d.push(format!(
                "--set (stored `{}`, now `{}`)",
                self.sets.join(" "),
                other.sets.join(" ")
            ));
        }
        d
    }

    /// The plan this manifest describes (for merging).
    pub fn plan(&self) -> SweepPlan {
        SweepPlan {
            scene: PathBuf::from(&self.scene),
            varies: self.varies.clone(),
            sets: self.sets.clone(),
            shard: self.shard,
            engine: self.engine,
        }
    }
}

/// A sweep: scene, varied keys, common overrides, shard.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    pub scene: PathBuf,
    pub varies: Vec<Vary>,
    pub sets: Vec<String>,
    pub shard: Option<Shard>,
    /// What evaluates the cases (the 3-D sandbox unless [`SweepPlan::with_engine`]).
    pub engine: Engine,
}

/// Every case of a plan loaded and checked ([`SweepPlan::load_all`]).
#[derive(Debug, Clone)]
pub struct LoadedCases {
    /// The cases of the plan's shard, in case order.
    pub cases: Vec<PreparedCase>,
    /// [`crate::digest::scene_digest`] of the scene and of the files every case names.
    pub digest: String,
}

/// A case ready to run.
#[derive(Debug, Clone)]
pub struct PreparedCase {
    pub index: usize,
    pub values: Vec<String>,
    pub scene: LoadedScene,
}

impl SweepPlan {
    /// Check the keys (no key varied twice, none both `--set` and `--vary`) and the size.
    pub fn new(
        scene: PathBuf,
        varies: Vec<Vary>,
        sets: Vec<String>,
        shard: Option<Shard>,
    ) -> Result<SweepPlan, SweepError> {
        for (i, v) in varies.iter().enumerate() {
            if varies[..i].iter().any(|w| w.key == v.key) {
                return Err(SweepError::Key {
                    flag: "--vary",
                    key: v.key.clone(),
                    reason: "the key is varied twice".into(),
                });
            }
        }
        for s in &sets {
            let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k).trim();
            check_key("--set", key)?;
            if varies.iter().any(|v| v.key == key) {
                return Err(SweepError::Key {
                    flag: "--set",
                    key: key.to_string(),
                    reason: "the key is also varied; drop one of --set and --vary".into(),
                });
            }
        }
        let mut total = 1usize;
        for v in &varies {
            total = total
                .checked_mul(v.values.len())
                .filter(|t| *t <= MAX_CASES)
                .ok_or_else(|| SweepError::Vary {
                    spec: format!("{}={}", v.key, v.spec),
                    reason: format!("the sweep would have more than {MAX_CASES} cases"),
                })?;
        }
        Ok(SweepPlan {
            scene,
            varies,
            sets,
            shard,
            engine: Engine::default(),
        })
    }

    /// The same plan evaluated by `engine`.
    pub fn with_engine(self, engine: Engine) -> SweepPlan {
        SweepPlan { engine, ..self }
    }

    /// Number of cases of the whole sweep (all shards).
    pub fn total_cases(&self) -> usize {
        self.varies.iter().map(|v| v.values.len()).product()
    }

    /// The values of case `index` (first varied key slowest).
    pub fn values_of(&self, index: usize) -> Vec<String> {
        let mut rest = index;
        let mut out = vec![String::new(); self.varies.len()];
        for (k, v) in self.varies.iter().enumerate().rev() {
            let n = v.values.len().max(1);
            out[k] = v.values.get(rest % n).cloned().unwrap_or_default();
            rest /= n;
        }
        out
    }

    /// The cases this plan (its shard) runs, in case order.
    pub fn case_indices(&self) -> Vec<usize> {
        (0..self.total_cases())
            .filter(|i| self.shard.is_none_or(|s| s.contains(*i)))
            .collect()
    }

    /// `key=value` of each varied key for case `index`.
    pub fn assignments(&self, index: usize) -> Vec<String> {
        self.varies
            .iter()
            .zip(self.values_of(index))
            .map(|(v, x)| format!("{}={x}", v.key))
            .collect()
    }

    /// The overrides of case `index`: the `--set`s, then the case's values.
    pub fn overrides(&self, index: usize) -> Vec<String> {
        let mut o = self.sets.clone();
        o.extend(self.assignments(index));
        o
    }

    /// Load and validate the scene of **every** case (all shards, so that a bad value fails
    /// before anything runs); keep those of this shard.
    pub fn load_cases(&self) -> Result<Vec<PreparedCase>, SweepError> {
        Ok(self.load_all()?.cases)
    }

    fn scene_text(&self) -> Result<String, SweepError> {
        std::fs::read_to_string(&self.scene).map_err(|e| SweepError::Case {
            index: 0,
            assignment: "the scene".into(),
            error: Box::new(SimError::from(SceneError::SceneRead {
                path: self.scene.clone(),
                reason: e.to_string(),
            })),
        })
    }

    fn parse_case(&self, text: &str, index: usize) -> Result<LoadedScene, SweepError> {
        scene::parse(text, &self.scene, &self.overrides(index)).map_err(|error| SweepError::Case {
            index,
            assignment: self.assignments(index).join(" "),
            error: Box::new(SimError::from(error)),
        })
    }

    /// The scene of case `index` alone (e.g. for an estimate before every case is loaded).
    pub fn load_case(&self, index: usize) -> Result<LoadedScene, SweepError> {
        self.parse_case(&self.scene_text()?, index)
    }

    /// As [`SweepPlan::load_cases`], with the digest of the scene and of the files every case
    /// (of every shard) names.
    pub fn load_all(&self) -> Result<LoadedCases, SweepError> {
        let text = self.scene_text()?;
        let mut out = Vec::new();
        let mut files = std::collections::BTreeSet::new();
        for index in 0..self.total_cases() {
            let ls = self.parse_case(&text, index)?;
            files.extend(crate::digest::named_files(&ls));
            if self.shard.is_none_or(|s| s.contains(index)) {
                out.push(PreparedCase {
                    index,
                    values: self.values_of(index),
                    scene: ls,
                });
            }
        }
        let digest = crate::digest::digest_of_files(&self.scene, &text, files);
        Ok(LoadedCases { cases: out, digest })
    }

    /// The directory a sweep writes to without `--out`: `sweep-<scene stem>-<8 hex digits>`
    /// (and `-shard<I>of<N>`), the digits a hash of what makes the sweep what it is (the
    /// scene's `digest`, `--vary`, `--set`, the engine), so that another sweep of the same
    /// scene gets its own directory and the same sweep (resumed) finds its own.
    pub fn default_out_dir(&self, digest: &str) -> PathBuf {
        let stem = self
            .scene
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
        let mut h = crate::digest::Fnv128::default();
        h.field(digest.as_bytes());
        for v in &self.varies {
            h.field(v.key.as_bytes());
            for x in &v.values {
                h.field(x.as_bytes());
            }
        }
        h.field(b"sets");
        for s in &self.sets {
            h.field(s.as_bytes());
        }
        h.field(self.engine.to_string().as_bytes());
        let hex = h.hex();
        let mut name = format!("sweep-{stem}-{}", &hex[..8]);
        if let Some(s) = self.shard {
            name.push_str(&format!("-shard{}of{}", s.index, s.count));
        }
        PathBuf::from(name)
    }

    /// The manifest without a scene digest.
    pub fn manifest(&self) -> Manifest {
        self.manifest_with(None)
    }

    /// The manifest with the scene's digest ([`LoadedCases::digest`]).
    pub fn manifest_with(&self, scene_digest: Option<String>) -> Manifest {
        Manifest {
            format: MANIFEST_FORMAT.into(),
            scene: self.scene.display().to_string(),
            scene_digest,
            varies: self.varies.clone(),
            sets: self.sets.clone(),
            shard: self.shard,
            total_cases: self.total_cases(),
            engine: self.engine,
        }
    }

    pub fn keys(&self) -> Vec<String> {
        self.varies.iter().map(|v| v.key.clone()).collect()
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn vary_keys_checked() {
        let e = parse_vary("stepper.slope_dg=1,2").unwrap_err();
        assert!(e.to_string().contains("stepper.slope_dg"), "{e}");
        assert!(e.is_input());
        assert!(parse_vary("nosection=1").is_err());
        assert!(parse_vary("stepper.slope_deg").is_err());
        let v = parse_vary("medium.law=rft,paper").unwrap();
        assert_eq!(v.values, ["rft", "paper"]);
    }

    fn plan(shard: Option<Shard>) -> SweepPlan {
        SweepPlan::new(
            PathBuf::from("x.toml"),
            vec![
                parse_vary("stepper.slope_deg=20:40:10").unwrap(),
                parse_vary("medium.zeta=1,2").unwrap(),
            ],
            vec!["solver.dt_contact_s=5e-5".into()],
            shard,
        )
        .unwrap()
    }

    #[test]
    fn case_order_first_key_slowest() {
        let p = plan(None);
        assert_eq!(p.total_cases(), 6);
        assert_eq!(p.values_of(0), ["20", "1"]);
        assert_eq!(p.values_of(1), ["20", "2"]);
        assert_eq!(p.values_of(2), ["30", "1"]);
        assert_eq!(p.values_of(5), ["40", "2"]);
        assert_eq!(
            p.overrides(3),
            [
                "solver.dt_contact_s=5e-5",
                "stepper.slope_deg=30",
                "medium.zeta=2"
            ]
        );
        let s: Shard = "1/4".parse().unwrap();
        assert_eq!(plan(Some(s)).case_indices(), [1, 5]);
        assert!("4/4".parse::<Shard>().is_err());
        assert!("0/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }

    #[test]
    fn set_and_vary_same_key_rejected() {
        let e = SweepPlan::new(
            PathBuf::from("x.toml"),
            vec![parse_vary("medium.zeta=1,2").unwrap()],
            vec!["medium.zeta=3".into()],
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("medium.zeta"));
    }
}
