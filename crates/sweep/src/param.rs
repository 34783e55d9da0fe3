//! A searched scene key and its bounds, `KEY=LO:HI` (`sandhopper fit --fit`, `sandhopper
//! optimize --param`), and the value of a numeric key in a scene.

use crate::error::SweepError;
use crate::plan::check_key;
use sandhopper_scene::scene::Scene;

/// A numeric scene key and its closed range `[lo, hi]`, `lo < hi`, both finite.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRange {
    /// `section.name`, e.g. `medium.zeta`.
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

/// Parse `KEY=LO:HI` given to `flag`. The key must be a scene key that `--set` accepts; that
/// it is a real number in the scene is checked by [`numeric_value`].
pub fn parse_param_range(flag: &'static str, spec: &str) -> Result<ParamRange, SweepError> {
    let bad = |reason: String| SweepError::Key {
        flag,
        key: spec.to_string(),
        reason,
    };
    let (key, range) = spec
        .split_once('=')
        .ok_or_else(|| bad("expected KEY=LO:HI, e.g. medium.zeta=0.5:600".into()))?;
    let key = key.trim();
    check_key(flag, key)?;
    let (lo, hi) = range
        .split_once(':')
        .ok_or_else(|| bad("expected KEY=LO:HI (two numbers), e.g. medium.zeta=0.5:600".into()))?;
    let num = |t: &str, what: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("{what} `{}` is not a finite number", t.trim())))
    };
    let (lo, hi) = (num(lo, "LO")?, num(hi, "HI")?);
    if lo >= hi {
        return Err(bad(format!(
            "the range is inverted or empty (LO {lo} >= HI {hi}); write LO:HI with LO < HI"
        )));
    }
    Ok(ParamRange {
        key: key.to_string(),
        lo,
        hi,
    })
}

/// The value of a numeric (floating-point) key in a scene; an error naming `flag` and the key
/// when the key is text, a flag, a whole number, a list or not set in this scene.
pub fn numeric_value(scene: &Scene, flag: &'static str, key: &str) -> Result<f64, SweepError> {
    let bad = |reason: String| SweepError::Key {
        flag,
        key: key.to_string(),
        reason,
    };
    let tree = serde_json::to_value(scene).map_err(|e| bad(e.to_string()))?;
    let (section, name) = key
        .split_once('.')
        .ok_or_else(|| bad("the key must be section.name".into()))?;
    match tree.get(section).and_then(|s| s.get(name)) {
        Some(serde_json::Value::Number(n)) if n.is_f64() => {
            n.as_f64().ok_or_else(|| bad("not a finite number".into()))
        }
        Some(serde_json::Value::Null) | None => Err(bad(format!(
            "`{key}` is not set in this scene (its section [{section}] is absent)"
        ))),
        Some(other) => Err(bad(format!(
            "`{key}` is not a real number (it is {}); only numeric keys can be searched",
            match other {
                serde_json::Value::String(s) => format!("the text \"{s}\""),
                serde_json::Value::Bool(b) => format!("the flag {b}"),
                serde_json::Value::Number(n) => format!("the whole number {n}"),
                serde_json::Value::Array(_) => "a list".into(),
                _ => "a table".into(),
            }
        ))),
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn bad_ranges_name_the_flag() {
        for (spec, want) in [
            ("medium.zeta=5:1", "inverted"),
            ("medium.zeta=1:1", "inverted"),
            ("medium.zeta=a:1", "LO `a`"),
            ("medium.zeta=1:inf", "HI `inf`"),
            ("medium.zeta", "KEY=LO:HI"),
            ("medium.zeta=1", "two numbers"),
            ("medium.nope=1:2", "unknown key"),
        ] {
            let e = parse_param_range("--param", spec).unwrap_err().to_string();
            assert!(e.contains("--param") && e.contains(want), "{spec}: {e}");
        }
        let r = parse_param_range("--param", " medium.zeta = 0.5:600").unwrap();
        assert_eq!((r.key.as_str(), r.lo, r.hi), ("medium.zeta", 0.5, 600.0));
    }

    #[test]
    fn numeric_value_refuses_text_and_whole_numbers() {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml");
        let ls = sandhopper_scene::scene::load(&path, &[]).unwrap();
        assert_eq!(
            numeric_value(&ls.scene, "--param", "stepper.width_m").unwrap(),
            0.08
        );
        for (key, want) in [
            ("stepper.shape", "text"),
            ("medium.law", "text"),
            ("stepper.subdivisions", "a list"),
        ] {
            let e = numeric_value(&ls.scene, "--param", key)
                .unwrap_err()
                .to_string();
            assert!(e.contains("--param") && e.contains(want), "{key}: {e}");
        }
    }
}
