//! Quasi-static Resistive Force Theory per surface element (Li, Zhang & Goldman, Science 2013,
//! Eq. 3), applied in 3-D in the local vertical plane of motion (physics.md section 2, after
//! Treers et al., RA-L 2021, and Agarwal et al., PNAS 2023).
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | outward unit normal of the element | `n` | - |
//! | element velocity | `v` | m/s |
//! | local frame | `e_z` up, `e_r` horizontal direction of motion, `e_t = e_z x e_r` | - |
//! | attack angle | `beta = atan2(n.e_z, n.e_r) + pi/2`, folded by period `pi` | rad |
//! | intrusion angle | `gamma = atan2(-v.e_z, v.e_r)`, `+pi/2` straight down | rad |
//! | stress per depth | `zeta * 1e6 * (-alpha_x e_r + alpha_z e_z)` | N/m^3 |
//!
//! Only leading elements (`n . v > 0`, beyond round-off: [`LEADING_EPS`]) feel stress. `e_r` falls back to the horizontal part of
//! the normal when the motion is (nearly) vertical, and to `+x` when both are vertical; the
//! symmetry `alpha_x(-beta, gamma) = -alpha_x(beta, gamma)` at `gamma = +-pi/2` makes the force
//! continuous across that switch. With `v.e_r >= 0` by construction `gamma` stays in
//! `[-pi/2, pi/2]` and `alpha` depends on `beta` only through `sin 2beta`, `cos 2beta`, so the
//! kernel needs no trigonometric call: both come from the components of `n`.
//!
//! The fit itself does not guarantee dissipation everywhere; this law removes any component of
//! the element stress along `+v` (a fitted-surface artefact, zero for the generic coefficients
//! over the whole domain, see the crate's tests), so that `F . v <= 0` holds per element.
//!
//! **Regularisation near zero speed.** Quasi-static RFT depends only on the direction of
//! motion, so it jumps at `v = 0`. Below `v_reg_m_per_s` the stress is scaled by `|v| / v_reg`
//! (a linear ramp, i.e. a viscous law of damping `stress / v_reg`), which makes it continuous.
//! An explicit integrator must not rely on the ramp to hold a plate still: the simulation
//! crate treats the resistance implicitly (stick when the load is below the resistance).

use super::{ElementLaw, ElementStress};
use crate::Coefficients;
use crate::N_PER_CM3_TO_N_PER_M3;

/// A face leads when `n . v > LEADING_EPS |v|`: faces within 1e-12 rad of edge-on count as
/// trailing, so that round-off cannot switch them on and off.
pub const LEADING_EPS: f64 = 1e-12;

/// Below this horizontal speed fraction the motion counts as vertical for the choice of `e_r`.
const VERTICAL_EPS: f64 = 1e-9;

/// Quasi-static per-element RFT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Li2013 {
    /// Fourier coefficients, N/cm^3.
    pub coefficients: Coefficients,
    /// Medium scaling factor (the seed paper's silica sand: 2.0).
    pub zeta: f64,
    /// Speed below which the stress ramps linearly to zero, m/s.
    pub v_reg_m_per_s: f64,
}

impl Li2013 {
    /// Default regularisation speed, m/s: small against the speeds of a hop (0.1-5 m/s).
    pub const DEFAULT_V_REG_M_PER_S: f64 = 1e-6;

    pub fn new(coefficients: Coefficients, zeta: f64) -> Self {
        Li2013 {
            coefficients,
            zeta,
            v_reg_m_per_s: Self::DEFAULT_V_REG_M_PER_S,
        }
    }

    /// Stress per depth (N/m^3) on an element of outward unit normal `n` moving with `v`, in
    /// the world frame (`+z` up). `None` when the element trails (`n . v <= 0`) or is at rest.
    #[inline]
    pub fn stress_per_depth(&self, n: [f64; 3], v: [f64; 3]) -> Option<[f64; 3]> {
        self.stress_per_depth_up(n, v, [0.0, 0.0, 1.0])
    }

    /// The same in any frame, given the unit vector `up` (opposite to gravity) in that frame.
    #[inline(always)]
    pub fn stress_per_depth_up(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> Option<[f64; 3]> {
        let vn = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
        if vn <= 0.0 {
            return None;
        }
        // Leading faces only; an edge-on face (n . v = 0 up to round-off) trails.
        let speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        if vn * vn <= LEADING_EPS * LEADING_EPS * speed2 {
            return None;
        }
        let speed = speed2.sqrt();
        let vz = v[0] * up[0] + v[1] * up[1] + v[2] * up[2];
        let h = [v[0] - vz * up[0], v[1] - vz * up[1], v[2] - vz * up[2]];
        let vh2 = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
        // e_r: horizontal direction of motion; fallbacks for vertical motion.
        let nz = n[0] * up[0] + n[1] * up[1] + n[2] * up[2];
        let er = if vh2 > VERTICAL_EPS * VERTICAL_EPS * speed2 {
            let inv = 1.0 / vh2.sqrt();
            [h[0] * inv, h[1] * inv, h[2] * inv]
        } else {
            let nh = [n[0] - nz * up[0], n[1] - nz * up[1], n[2] - nz * up[2]];
            let nh2 = nh[0] * nh[0] + nh[1] * nh[1] + nh[2] * nh[2];
            if nh2 > VERTICAL_EPS * VERTICAL_EPS {
                let inv = 1.0 / nh2.sqrt();
                [nh[0] * inv, nh[1] * inv, nh[2] * inv]
            } else {
                // Any horizontal direction: alpha_x vanishes for a horizontal plate moving
                // vertically.
                let a = if up[0].abs() < 0.9 {
                    [1.0, 0.0, 0.0]
                } else {
                    [0.0, 1.0, 0.0]
                };
                let d = a[0] * up[0] + a[1] * up[1] + a[2] * up[2];
                let t = [a[0] - d * up[0], a[1] - d * up[1], a[2] - d * up[2]];
                let inv = 1.0 / (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
                [t[0] * inv, t[1] * inv, t[2] * inv]
            }
        };
        // Intrusion angle: cos(gamma) = v.e_r/|v| >= 0, sin(gamma) = -v.up/|v|.
        let inv_speed = 1.0 / speed;
        let vr = v[0] * er[0] + v[1] * er[1] + v[2] * er[2];
        let cg = vr * inv_speed;
        let sg = -vz * inv_speed;
        // Attack angle from the normal's tilt in the (e_r, up) plane:
        // beta = theta + pi/2 with theta = atan2(n_z, n_r), so
        // sin(2 beta) = -sin(2 theta), cos(2 beta) = -cos(2 theta).
        let nr = n[0] * er[0] + n[1] * er[1] + n[2] * er[2];
        let m2 = nr * nr + nz * nz;
        if m2 == 0.0 {
            return None; // normal along e_t: the element moves in its own plane
        }
        let inv_m2 = 1.0 / m2;
        let s2b = -2.0 * nr * nz * inv_m2;
        let c2b = (nz * nz - nr * nr) * inv_m2;
        let c = &self.coefficients;
        let s_p = s2b * cg + c2b * sg; // sin(2b + g)
        let s_m = -s2b * cg + c2b * sg; // sin(-2b + g)
        let c_p = c2b * cg - s2b * sg; // cos(2b + g)
        let c_m = c2b * cg + s2b * sg; // cos(-2b + g)
        let az = c.a00 + c.a10 * c2b + c.b11 * s_p + c.b01 * sg + c.b_11 * s_m;
        let ax = c.c11 * c_p + c.c01 * cg + c.c_11 * c_m + c.d10 * s2b;
        let mut scale = self.zeta * N_PER_CM3_TO_N_PER_M3;
        if speed < self.v_reg_m_per_s {
            scale *= speed / self.v_reg_m_per_s;
        }
        let (kx, kz) = (-ax * scale, az * scale);
        let mut s = [
            kx * er[0] + kz * up[0],
            kx * er[1] + kz * up[1],
            kx * er[2] + kz * up[2],
        ];
        // Dissipation guard: drop any component along +v.
        let sv = s[0] * v[0] + s[1] * v[1] + s[2] * v[2];
        if sv > 0.0 {
            let k = sv / speed2;
            s = [s[0] - k * v[0], s[1] - k * v[1], s[2] - k * v[2]];
        }
        Some(s)
    }
}

impl ElementLaw for Li2013 {
    #[inline(always)]
    fn element(
        &self,
        normal: [f64; 3],
        velocity_m_per_s: [f64; 3],
        up: [f64; 3],
    ) -> Option<ElementStress> {
        self.stress_per_depth_up(normal, velocity_m_per_s, up)
            .map(|per_depth| ElementStress {
                per_depth,
                per_area: [0.0; 3],
            })
    }
}

super::stress_law_via_kernel!(Li2013, "rft");
