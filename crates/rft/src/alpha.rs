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

/// Wrap an angle in degrees to `(-180, 180]`, exactly: the floating-point remainder by 360
/// (an integer, so exactly representable) has no rounding error, and the shift by 360 that
/// follows is exact too (Sterbenz), whatever the size of the angle. Not finite: NaN.
pub fn wrap_180_deg(a_deg: f64) -> f64 {
    let w = a_deg % 360.0; // (-360, 360), exact
    if w > 180.0 {
        w - 360.0
    } else if w <= -180.0 {
        w + 360.0
    } else {
        w
    }
}

/// Wrap an angle to `(-pi, pi]`. The remainder by the `f64` nearest `2 pi` is off by about
/// `2.4e-16` rad per turn, so beyond about 1e6 rad the wrapped angle carries that error
/// (1e-10 rad); angles in degrees are better wrapped exactly with [`wrap_180_deg`].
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

    /// `alpha` with the angles in degrees (the command line's unit), for any finite value:
    /// each angle is first reduced to `(-180, 180]` deg exactly ([`wrap_180_deg`]), so a
    /// huge angle gives the same numbers as its remainder (converting it to radians first
    /// would keep none of its digits below a turn).
    pub fn alpha_deg(&self, beta_deg: f64, gamma_deg: f64) -> Alpha {
        self.alpha(
            wrap_180_deg(beta_deg).to_radians(),
            wrap_180_deg(gamma_deg).to_radians(),
        )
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

    /// Angles in degrees reduce exactly: `30 + 360 k` deg (exact in `f64` for `k = 2^40`) is
    /// 30 deg, and `1e300` deg is its remainder by 360 computed in integers (`1e300` is
    /// `m 2^e` with `e` >= 3, so the remainder by `360 = 8 x 45` is `(m 2^e mod 45)` times
    /// the factor that makes it `0 mod 8`, found by the Chinese remainder theorem).
    #[test]
    fn huge_angles_in_degrees_reduce_exactly() {
        let c = Coefficients::GENERIC;
        let k = 2f64.powi(40);
        for (b, g) in [(30.0, 60.0), (-75.0, 135.0), (10.0, -170.0)] {
            let far = c.alpha_deg(b + 360.0 * k, g - 360.0 * k);
            let near = c.alpha_deg(b, g);
            assert_eq!(far, near, "beta {b}, gamma {g}");
        }
        // 1e300 = m 2^e exactly; its residue mod 360 by integer arithmetic.
        let x = 1e300f64;
        let bits = x.to_bits();
        let m = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
        let e = ((bits >> 52) & 0x7ff) as i64 - 1075;
        assert!(e >= 3);
        let mut pow = 1u64; // 2^e mod 45
        for _ in 0..e {
            pow = pow * 2 % 45;
        }
        let r45 = m % 45 * pow % 45;
        // r = 0 mod 8 and r = r45 mod 45, 0 <= r < 360.
        let r = (0..360u64)
            .find(|r| r % 8 == 0 && r % 45 == r45)
            .unwrap_or(0) as f64;
        let r = if r > 180.0 { r - 360.0 } else { r };
        assert_eq!(wrap_180_deg(x), r);
        assert_eq!(c.alpha_deg(x, x), c.alpha_deg(r, r));
        assert_eq!(wrap_180_deg(-180.0), 180.0);
        assert_eq!(wrap_180_deg(540.0), 180.0);
        assert!(wrap_180_deg(f64::INFINITY).is_nan());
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
