//! The flags of a search: objectives (`--objective METRIC[:min|:max]`, `--minimize`) and
//! constraints (`--constraint METRIC<=VALUE`, `>=`), on any numeric metric of the sweep
//! crate's [`Metrics`] (declared once there, so a metric added there can be optimised at once).
//!
//! **Impossible by definition.** Some metrics cannot be negative by their definition: times
//! (`apex_time_s`, `release_time_s`), the tilt from the vertical (`body_tilt_at_apex_deg`),
//! the energies that are stored, moved or dissipated (`energy_spring_j`, `energy_kinetic_j`,
//! `energy_damper_j`, `energy_lock_loss_j`), an area (`footprint_area_m2`) and every peak of a
//! magnitude (`peak_*`). A
//! constraint `METRIC<=VALUE` with `VALUE < 0` on one of these, or two constraints on one
//! metric that no value meets (`M<=1` and `M>=2`), is refused before anything runs.

use crate::error::OptimizeError;
use sandhopper_sweep::Metrics;
use serde::{Deserialize, Serialize};

/// One objective: a numeric metric, maximised unless `minimize`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Objective {
    pub metric: String,
    pub minimize: bool,
}

impl Objective {
    /// The metric's value as a cost (lower is better): `v` or `-v`.
    pub fn cost(&self, v: f64) -> f64 {
        if self.minimize { v } else { -v }
    }

    /// `max` or `min`.
    pub fn sense(&self) -> &'static str {
        if self.minimize { "min" } else { "max" }
    }
}

/// Which side of the bound is allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Bound {
    /// `METRIC <= VALUE`
    #[serde(rename = "<=")]
    AtMost,
    /// `METRIC >= VALUE`
    #[serde(rename = ">=")]
    AtLeast,
}

/// One constraint on a numeric metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    pub metric: String,
    pub bound: Bound,
    pub value: f64,
}

impl Constraint {
    /// The violation of `v`, relative to the bound's size: `max(0, v - c) / s` for `<=`
    /// (`max(0, c - v) / s` for `>=`), `s = |c|`, or 1 when `c = 0`.
    pub fn violation(&self, v: f64) -> f64 {
        let excess = match self.bound {
            Bound::AtMost => v - self.value,
            Bound::AtLeast => self.value - v,
        };
        let scale = if self.value == 0.0 {
            1.0
        } else {
            self.value.abs()
        };
        if excess.is_nan() {
            f64::INFINITY
        } else {
            excess.max(0.0) / scale
        }
    }

    /// `metric<=value`.
    pub fn text(&self) -> String {
        let op = match self.bound {
            Bound::AtMost => "<=",
            Bound::AtLeast => ">=",
        };
        format!("{}{op}{}", self.metric, self.value)
    }
}

/// The numeric metrics, for messages.
pub fn numeric_metrics() -> Vec<&'static str> {
    Metrics::names()
        .iter()
        .copied()
        .filter(|n| Metrics::is_numeric(n))
        .collect()
}

fn check_metric(flag: &'static str, spec: &str, metric: &str) -> Result<(), OptimizeError> {
    if Metrics::is_numeric(metric) {
        Ok(())
    } else {
        Err(OptimizeError::flag(
            flag,
            spec,
            format!(
                "`{metric}` is not a numeric metric; allowed: {}",
                numeric_metrics().join(", ")
            ),
        ))
    }
}

/// Parse `--objective METRIC`, `METRIC:min` or `METRIC:max`; a bare metric is minimised when
/// `minimize` (the `--minimize` flag) is set, else maximised.
pub fn parse_objective(spec: &str, minimize: bool) -> Result<Objective, OptimizeError> {
    let s = spec.trim();
    let (metric, minimize) = match s.rsplit_once(':') {
        Some((m, "min")) => (m.trim(), true),
        Some((m, "max")) => (m.trim(), false),
        Some((_, other)) => {
            return Err(OptimizeError::flag(
                "--objective",
                spec,
                format!("unknown direction `{other}`; write METRIC, METRIC:min or METRIC:max"),
            ));
        }
        None => (s, minimize),
    };
    check_metric("--objective", spec, metric)?;
    Ok(Objective {
        metric: metric.to_string(),
        minimize,
    })
}

/// Parse `--constraint METRIC<=VALUE` or `METRIC>=VALUE`.
pub fn parse_constraint(spec: &str) -> Result<Constraint, OptimizeError> {
    let bad = |reason: String| OptimizeError::flag("--constraint", spec, reason);
    let (metric, bound, value) = if let Some((m, v)) = spec.split_once("<=") {
        (m, Bound::AtMost, v)
    } else if let Some((m, v)) = spec.split_once(">=") {
        (m, Bound::AtLeast, v)
    } else {
        return Err(bad(
            "expected METRIC<=VALUE or METRIC>=VALUE, e.g. max_sinkage_m<=0.02".into(),
        ));
    };
    let metric = metric.trim();
    check_metric("--constraint", spec, metric)?;
    let value = value
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| bad(format!("VALUE `{}` is not a finite number", value.trim())))?;
    let c = Constraint {
        metric: metric.to_string(),
        bound,
        value,
    };
    if let Some(lo) = lower_bound(metric)
        && bound == Bound::AtMost
        && value < lo
    {
        return Err(bad(format!(
            "impossible: `{metric}` is never below {lo} (by its definition), so it cannot be <= {value}"
        )));
    }
    Ok(c)
}

/// The least value a metric can take by its definition (see the module docs).
pub fn lower_bound(metric: &str) -> Option<f64> {
    const NON_NEGATIVE: [&str; 8] = [
        "apex_time_s",
        "release_time_s",
        "body_tilt_at_apex_deg",
        "energy_spring_j",
        "energy_kinetic_j",
        "energy_damper_j",
        "energy_lock_loss_j",
        "footprint_area_m2",
    ];
    (NON_NEGATIVE.contains(&metric) || metric.starts_with("peak_")).then_some(0.0)
}

/// Refuse constraints on one metric that no value meets together.
pub fn check_compatible(cs: &[Constraint]) -> Result<(), OptimizeError> {
    for a in cs.iter().filter(|c| c.bound == Bound::AtMost) {
        if let Some(b) = cs
            .iter()
            .find(|b| b.bound == Bound::AtLeast && b.metric == a.metric && b.value > a.value)
        {
            return Err(OptimizeError::flag(
                "--constraint",
                &b.text(),
                format!(
                    "impossible together with --constraint {}: no value of `{}` is both",
                    a.text(),
                    a.metric
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn objectives_and_directions() {
        let o = parse_objective("max_body_rise_m", false).unwrap();
        assert!(!o.minimize);
        assert_eq!(o.cost(2.0), -2.0);
        assert!(parse_objective("max_body_rise_m", true).unwrap().minimize);
        assert!(
            parse_objective("max_sinkage_m:min", false)
                .unwrap()
                .minimize
        );
        assert!(!parse_objective("max_sinkage_m:max", true).unwrap().minimize);
        for (spec, want) in [
            ("nope", "allowed: max_body_rise_m"),
            ("stop_reason", "not a numeric metric"),
            ("complete", "not a numeric metric"),
            ("max_body_rise_m:up", "unknown direction"),
        ] {
            let e = parse_objective(spec, false).unwrap_err().to_string();
            assert!(e.contains("--objective") && e.contains(want), "{spec}: {e}");
        }
    }

    #[test]
    fn constraints_and_violations() {
        let c = parse_constraint("max_sinkage_m<=0.02").unwrap();
        assert_eq!(c.bound, Bound::AtMost);
        assert_eq!(c.violation(0.01), 0.0);
        assert!((c.violation(0.03) - 0.5).abs() < 1e-12);
        let d = parse_constraint(" mean_drag_force_n >= 10 ").unwrap();
        assert_eq!(d.violation(12.0), 0.0);
        assert!((d.violation(5.0) - 0.5).abs() < 1e-12);
        assert_eq!(d.violation(f64::NAN), f64::INFINITY);
        let z = parse_constraint("horizontal_displacement_m<=0").unwrap();
        assert_eq!(z.violation(0.25), 0.25);
        for (spec, want) in [
            ("max_sinkage_m<0.02", "METRIC<=VALUE"),
            ("max_sinkage_m<=abc", "VALUE `abc`"),
            ("nope<=1", "not a numeric metric"),
            ("apex_time_s<=-1", "impossible"),
            ("peak_anything<=-0.5", "not a numeric metric"),
        ] {
            let e = parse_constraint(spec).unwrap_err().to_string();
            assert!(
                e.contains("--constraint") && e.contains(want),
                "{spec}: {e}"
            );
        }
        assert_eq!(lower_bound("peak_mount_force_n"), Some(0.0));
        assert_eq!(lower_bound("energy_potential_j"), None);
        let ok = [
            parse_constraint("max_sinkage_m<=0.02").unwrap(),
            parse_constraint("max_sinkage_m>=0.01").unwrap(),
        ];
        check_compatible(&ok).unwrap();
        let bad = [
            parse_constraint("max_sinkage_m<=0.01").unwrap(),
            parse_constraint("max_sinkage_m>=0.02").unwrap(),
        ];
        let e = check_compatible(&bad).unwrap_err().to_string();
        assert!(e.contains("impossible together"), "{e}");
    }
}
