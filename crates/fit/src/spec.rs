//! The fitted parameters (`--fit KEY=LO:HI`) and the bounded transform the optimisers work in.
//!
//! The optimisers are unconstrained; each parameter `theta` in `[lo, hi]` is optimised as an
//! unbounded `u` with the logistic map
//!
//! ```text
//! theta(u) = lo + (hi - lo) / (1 + exp(-u))        d theta / d u = (theta - lo)(hi - theta)/(hi - lo)
//! u(theta) = ln((theta - lo) / (hi - theta))
//! ```
//!
//! so every point the optimiser can reach is inside the bounds (no clamping, no penalty), and
//! near a bound the map is exponential (`theta - lo ~ exp(u)`): a step in `u` there is a
//! relative step in `theta - lo`, which suits scale factors like `medium.zeta=0.5:600`. An
//! optimum on a bound shows as `u` running off to infinity (the value is then within rounding
//! of the bound).

use crate::error::FitError;
use sandhopper_scene::scene::Scene;

/// One fitted parameter: a numeric scene key and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FitParam {
    /// `section.name`, e.g. `medium.zeta`.
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

impl FitParam {
    /// `theta(u)` (see the module docs).
    pub fn theta(&self, u: f64) -> f64 {
        let s = 1.0 / (1.0 + (-u).exp());
        (self.lo + (self.hi - self.lo) * s).clamp(self.lo, self.hi)
    }

    /// `u(theta)`, for `theta` strictly inside the bounds.
    pub fn u(&self, theta: f64) -> f64 {
        ((theta - self.lo) / (self.hi - theta)).ln()
    }

    /// `d theta / d u` at `theta`.
    pub fn dtheta_du(&self, theta: f64) -> f64 {
        (theta - self.lo) * (self.hi - theta) / (self.hi - self.lo)
    }

    /// A start inside the bounds: `theta0` moved at least 0.1 % of the range away from each
    /// bound (`abs(u) <= 6.9`).
    pub fn start(&self, theta0: f64) -> f64 {
        let span = self.hi - self.lo;
        let t = if theta0.is_finite() {
            theta0
        } else {
            self.lo + 0.5 * span
        };
        t.clamp(self.lo + 1e-3 * span, self.hi - 1e-3 * span)
    }

    /// The `--set` text of a value (`key=value`, the value in Rust's shortest round-trip form
    /// with a decimal point, so that it reads back as the same float).
    pub fn assignment(&self, theta: f64) -> String {
        format!("{}={theta:?}", self.key)
    }
}

/// Parse `KEY=LO:HI` (through the sweep crate's [`sandhopper_sweep::parse_param_range`]). The key
/// must be a scene key that `--set` accepts; that it is a number in the scene is checked by
/// [`numeric_value`].
pub fn parse_fit(spec: &str) -> Result<FitParam, FitError> {
    let r = sandhopper_sweep::parse_param_range("--fit", spec)?;
    Ok(FitParam {
        key: r.key,
        lo: r.lo,
        hi: r.hi,
    })
}

/// The value of a numeric (floating-point) key in a scene (the sweep crate's
/// [`sandhopper_sweep::numeric_value`]); an error naming the key when the key is text, a flag,
/// a whole number, a list or not set in this scene.
pub fn numeric_value(scene: &Scene, flag: &'static str, key: &str) -> Result<f64, FitError> {
    Ok(sandhopper_sweep::numeric_value(scene, flag, key)?)
}

/// Split `A=B` (for `--match COLUMN=KEY`, `--measure COLUMN=METRIC`).
pub fn parse_pair(
    flag: &'static str,
    spec: &str,
    example: &str,
) -> Result<(String, String), FitError> {
    match spec.split_once('=') {
        Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => {
            Ok((a.trim().to_string(), b.trim().to_string()))
        }
        _ => Err(FitError::flag(flag, spec, format!("expected {example}"))),
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// The logistic map and its inverse are inverse, its derivative is the finite difference,
    /// and extreme `u` stays within the bounds.
    #[test]
    fn transform_round_trips_and_stays_in_bounds() {
        let p = parse_fit("medium.zeta=0.5:600").unwrap();
        for theta in [0.6, 2.0, 37.0, 599.0] {
            let u = p.u(theta);
            assert!((p.theta(u) - theta).abs() < 1e-12 * theta);
            let h = 1e-6;
            let fd = (p.theta(u + h) - p.theta(u - h)) / (2.0 * h);
            assert!((fd - p.dtheta_du(theta)).abs() < 1e-6 * fd.abs());
        }
        assert_eq!(p.theta(-1e6), 0.5);
        assert_eq!(p.theta(1e6), 600.0);
        assert_eq!(p.start(2.0), 2.0);
        assert!((p.start(0.0) - (0.5 + 0.5995)).abs() < 1e-12);
        assert_eq!(p.assignment(2.0), "medium.zeta=2.0");
    }

    #[test]
    fn bad_specs_name_the_flag() {
        for (spec, want) in [
            ("medium.zeta=5:1", "inverted"),
            ("medium.zeta=1:1", "inverted"),
            ("medium.zeta=a:1", "LO `a`"),
            ("medium.zeta", "KEY=LO:HI"),
            ("medium.zeta=1", "two numbers"),
            ("medium.nope=1:2", "unknown key"),
        ] {
            let e = parse_fit(spec).unwrap_err().to_string();
            assert!(e.contains("--fit") && e.contains(want), "{spec}: {e}");
        }
    }
}
