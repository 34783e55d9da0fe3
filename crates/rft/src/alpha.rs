//! The RFT stress per unit depth `alpha(beta, gamma)` for every angle (Li et al. 2013, Eq. 3,
//! extended outside its fitted square as public 3-D RFT codes do; see `physics.md` section 1).
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | attack angle | `beta` | rad, plate against the horizontal |
//! | intrusion angle | `gamma` | rad, velocity against the horizontal, `+pi/2` = straight down |
//! | stress per depth | `alpha_x`, `alpha_z` | N/cm^3 (times `zeta`, times 1e6 for N/m^3) |

use crate::coefficients::Coefficients;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// Stress per unit depth in the vertical plane of motion, in N/cm^3 (before `zeta`).
///
/// Sign convention: `z` > 0 pushes the plate **up**; `x` > 0 **opposes** the horizontal
/// component of the plate's motion (the force on the plate is `-x e_r + z e_z`, with `e_r` the
/// horizontal direction of motion).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Alpha {
    pub x: f64,
    pub z: f64,
}

/// Wrap an angle to `(-pi, pi]`.
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut w = a % two_pi; // (-2pi, 2pi)
    if w > PI {
        w -= two_pi;
    } else if w <= -PI {
        w += two_pi;
    }
    w
}

/// Map `(beta, gamma)` of any value into the fitted square `[-pi/2, pi/2]^2`.
///
/// Returns `(beta', gamma', sign_x)`: the force is `(sign_x * alpha_x(beta', gamma'),
/// alpha_z(beta', gamma'))`. Rules (physics.md section 1): wrap both to `(-pi, pi]`; a plate
/// repeats every `pi` in `beta`; for `gamma` in `(pi/2, pi]` use `beta -> -beta`,
/// `gamma -> pi - gamma` and negate `alpha_x`; for `gamma` in `[-pi, -pi/2)` use
/// `beta -> -beta`, `gamma -> -pi - gamma` and negate `alpha_x`.
pub fn fold_angles(beta_rad: f64, gamma_rad: f64) -> (f64, f64, f64) {
    let mut b = wrap_pi(beta_rad);
    if b > FRAC_PI_2 {
        b -= PI;
    } else if b < -FRAC_PI_2 {
        b += PI;
    }
    let g = wrap_pi(gamma_rad);
    if g > FRAC_PI_2 {
        (-b, PI - g, -1.0)
    } else if g < -FRAC_PI_2 {
        (-b, -PI - g, -1.0)
    } else {
        (b, g, 1.0)
    }
}

impl Coefficients {
    /// The fit of Li et al. (2013), Eq. 3, evaluated as written (meaningful inside the fitted
    /// square `beta, gamma in [-pi/2, pi/2]`).
    #[inline]
    pub fn alpha_fitted(&self, beta_rad: f64, gamma_rad: f64) -> Alpha {
        let (b, g) = (beta_rad, gamma_rad);
        let (s2b, c2b) = (2.0 * b).sin_cos();
        let (sg, cg) = g.sin_cos();
        // sin(2b + g), sin(-2b + g), cos(2b + g), cos(-2b + g) by angle addition.
        let s_p = s2b * cg + c2b * sg;
        let s_m = -s2b * cg + c2b * sg;
        let c_p = c2b * cg - s2b * sg;
        let c_m = c2b * cg + s2b * sg;
        Alpha {
            z: self.a00 + self.a10 * c2b + self.b11 * s_p + self.b01 * sg + self.b_11 * s_m,
            x: self.c11 * c_p + self.c01 * cg + self.c_11 * c_m + self.d10 * s2b,
        }
    }

    /// `alpha(beta, gamma)` for any angles (radians), folded into the fitted square by
    /// [`fold_angles`].
    #[inline]
    pub fn alpha(&self, beta_rad: f64, gamma_rad: f64) -> Alpha {
        let (b, g, sx) = fold_angles(beta_rad, gamma_rad);
        let a = self.alpha_fitted(b, g);
        Alpha {
            x: sx * a.x,
            z: a.z,
        }
    }

    /// `alpha` with the angles in degrees (the command line's unit).
    pub fn alpha_deg(&self, beta_deg: f64, gamma_deg: f64) -> Alpha {
        self.alpha(beta_deg.to_radians(), gamma_deg.to_radians())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// The closed-form table of physics.md section 1 (generic coefficients): sums of the
    /// coefficients at the three special angles.
    #[test]
    fn closed_form_table() {
        let c = Coefficients::GENERIC;
        let down = c.alpha(0.0, FRAC_PI_2);
        assert!(close(down.x, 0.0, 1e-15) && close(down.z, 1.0, 1e-12));
        let up = c.alpha(0.0, -FRAC_PI_2);
        assert!(close(up.x, 0.0, 1e-15) && close(up.z, -0.25, 1e-12));
        let side = c.alpha(FRAC_PI_2, 0.0);
        assert!(close(side.x, 0.370, 1e-12) && close(side.z, 0.037, 1e-12));
    }

    #[test]
    fn wrap_is_half_open() {
        assert!(close(wrap_pi(PI), PI, 0.0));
        assert!(close(wrap_pi(-PI), PI, 1e-15));
        assert!(close(wrap_pi(3.0 * PI), PI, 1e-12));
        assert!(close(wrap_pi(0.5), 0.5, 0.0));
        assert!(close(wrap_pi(-7.0), -7.0 + 2.0 * PI, 1e-12));
    }

    /// A plate is the same plate after a half turn: alpha is pi-periodic in beta.
    #[test]
    fn beta_period_pi() {
        let c = Coefficients::GENERIC;
        for &(b, g) in &[(0.3, 0.2), (-1.2, 2.5), (1.4, -2.9), (0.0, -1.0)] {
            let a0 = c.alpha(b, g);
            let a1 = c.alpha(b + PI, g);
            assert!(close(a0.x, a1.x, 1e-12) && close(a0.z, a1.z, 1e-12));
        }
    }

    /// The extension is continuous across the edges of the fitted square at gamma = +-pi/2.
    #[test]
    fn continuous_at_gamma_edges() {
        let c = Coefficients::GENERIC;
        for i in 0..=20 {
            let b = -FRAC_PI_2 + PI * i as f64 / 20.0;
            for &g in &[FRAC_PI_2, -FRAC_PI_2] {
                let a = c.alpha(b, g - 1e-9);
                let d = c.alpha(b, g + 1e-9);
                assert!(
                    close(a.x, d.x, 1e-7) && close(a.z, d.z, 1e-7),
                    "b={b} g={g}"
                );
            }
        }
    }
}
