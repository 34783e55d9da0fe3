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
//! Only leading elements (`n . v > 0`, beyond round-off: [`LEADING_EPS`]) feel stress, and
//! edge-on elements that face down, with the fit's value at `n . v = 0` ([`loaded_face`]). `e_r` falls back to the horizontal part of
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

use crate::Coefficients;
use crate::N_PER_CM3_TO_N_PER_M3;
use crate::element::{BATCH, ElementLaw, ElementStress, LawBatch};

/// Faces within `LEADING_EPS` (rad) of edge-on (`abs(n . v) <= LEADING_EPS abs(v)`) count as
/// edge-on, so that round-off cannot switch them on and off (see [`loaded_face`]).
pub const LEADING_EPS: f64 = 1e-12;

/// The leading rule of every per-facet law: whether a face of outward unit normal `n`
/// (`nz = n . up`) moving with `v` (`vn = n . v`, `speed2 = v . v`) carries stress.
///
/// * `n . v > LEADING_EPS abs(v)`: the face leads (Li, Zhang & Goldman, Science 2013: only
///   the leading surface of an intruder feels stress);
/// * `n . v < -LEADING_EPS abs(v)`: it trails (the sand separates behind the intruder);
/// * edge-on (`abs(n . v) <= LEADING_EPS abs(v)`): it is loaded when it faces down
///   (`n . up < -LEADING_EPS`), with the fit's value at `n . v = 0`. That value is the limit
///   of the stress of a leading face as it turns edge-on (both fits are continuous there), and
///   it is measured: a horizontal plate dragged horizontally carries a lift, Li 2013 Fig. 2
///   (`alpha_z(0, 0) = A00 + A10 = 0.375` with the generic coefficients), and 3D-RFT's fit at `x3 = 0` is
///   the same kind (`alpha_z = 0.110`, Agarwal et al. 2023 SI Table S3). Of the two one-sided
///   limits (motion tipped into the sand, where the down-facing face leads; motion tipped out
///   of it, where the up-facing face of a closed body leads), the rule takes the first: a sole
///   sliding flat over sand is a face sliding on the sand that carries it. The force is
///   therefore continuous as the motion tips from into the sand to edge-on, and jumps (by the
///   stress of the down-facing faces, as RFT's leading rule requires) when it tips out of it.
///   A face edge-on to the motion and vertical (`n . up = 0`, a side wall moving in its own
///   plane) is not loaded: its two one-sided limits load either one wall or the opposite one.
///   The public 3D-RFT code (KKKobefeng/3D-RFT, `checkConditions.m`) loads every edge-on face
///   (`n . v^ >= -1e-12`); the two rules differ only on the edge-on set
///   (`docs/physics/edge-on.md`).
#[inline(always)]
pub fn loaded_face(vn: f64, nz: f64, speed2: f64) -> bool {
    let edge_on = vn * vn <= LEADING_EPS * LEADING_EPS * speed2;
    let leading = vn > 0.0 && !edge_on;
    let down_edge = edge_on && nz < -LEADING_EPS;
    (leading || down_edge) && speed2 > 1e-200
}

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
    /// the world frame (`+z` up). `None` when the element is not loaded ([`loaded_face`]) or is
    /// at rest.
    #[inline]
    pub fn stress_per_depth(&self, n: [f64; 3], v: [f64; 3]) -> Option<[f64; 3]> {
        self.stress_per_depth_up(n, v, [0.0, 0.0, 1.0])
    }

    /// The same in any frame, given the unit vector `up` (opposite to gravity) in that frame.
    #[inline(always)]
    pub fn stress_per_depth_up(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> Option<[f64; 3]> {
        let (s, loaded) = self.stress_core(n, v, up);
        loaded.then_some(s)
    }

    /// The law without branches (selects only), so that a loop over elements runs them side by
    /// side: the stress per depth and whether the element is loaded (when it is not, the
    /// stress is zero). The scalar and the batched path both call this, so they agree bit for
    /// bit.
    ///
    /// With `g` the horizontal direction of motion before normalisation (`h`, the horizontal
    /// part of `v`, or a fallback for vertical motion), `e_r = g/|g|`, and with
    /// `n_r' = n.g`, `M = n_r'^2 + n_z^2 |g|^2` (that is `(n_r^2 + n_z^2) |g|^2`):
    /// `sin 2beta = -2 n_z n_r' |g| / M`, `cos 2beta = (n_z^2 |g|^2 - n_r'^2) / M`,
    /// `cos gamma = v.g / (|g| |v|)`, `sin gamma = -v.up / |v|`. Two square roots and two
    /// divisions per element, independent of each other.
    ///
    /// Below `|v| = 1e-100` m/s (where the regularisation ramp has scaled the stress by
    /// `1e-94`) the element counts as at rest, which keeps every intermediate in range.
    #[inline(always)]
    pub fn stress_core(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> ([f64; 3], bool) {
        let vn = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
        let speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        let vz = v[0] * up[0] + v[1] * up[1] + v[2] * up[2];
        let nz = n[0] * up[0] + n[1] * up[1] + n[2] * up[2];
        // Leading faces, and edge-on faces that face down ([`loaded_face`]).
        let leading = loaded_face(vn, nz, speed2);
        let h = [v[0] - vz * up[0], v[1] - vz * up[1], v[2] - vz * up[2]];
        let vh2 = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
        // e_r: horizontal direction of motion; for vertical motion the horizontal part of the
        // normal; when both are vertical any horizontal direction (alpha_x vanishes there).
        let nh = [n[0] - nz * up[0], n[1] - nz * up[1], n[2] - nz * up[2]];
        let nh2 = nh[0] * nh[0] + nh[1] * nh[1] + nh[2] * nh[2];
        let any = any_horizontal(up);
        let fallback = if nh2 > VERTICAL_EPS * VERTICAL_EPS {
            nh
        } else {
            any
        };
        let g = if vh2 > VERTICAL_EPS * VERTICAL_EPS * speed2 {
            h
        } else {
            fallback
        };
        let g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        let gl = g2.sqrt();
        let speed = speed2.sqrt();
        let nr_u = n[0] * g[0] + n[1] * g[1] + n[2] * g[2];
        let vr_u = v[0] * g[0] + v[1] * g[1] + v[2] * g[2];
        let m = nr_u * nr_u + nz * nz * g2;
        // A normal along e_t (m = 0): the element moves in its own plane.
        let loaded = leading && m > 0.0;
        let m_safe = if m > 0.0 { m } else { 1.0 };
        let inv_m = 1.0 / m_safe;
        let inv_gs = 1.0 / (gl * speed);
        let inv_speed = gl * inv_gs;
        let inv_g = speed * inv_gs;
        let cg = vr_u * inv_gs;
        let sg = -vz * inv_speed;
        // beta = theta + pi/2 with theta = atan2(n_z, n_r): sin 2b = -sin 2theta,
        // cos 2b = -cos 2theta.
        let s2b = -2.0 * nz * nr_u * gl * inv_m;
        let c2b = (nz * nz * g2 - nr_u * nr_u) * inv_m;
        let c = &self.coefficients;
        let s_p = s2b * cg + c2b * sg; // sin(2b + g)
        let s_m = -s2b * cg + c2b * sg; // sin(-2b + g)
        let c_p = c2b * cg - s2b * sg; // cos(2b + g)
        let c_m = c2b * cg + s2b * sg; // cos(-2b + g)
        let az = c.a00 + c.a10 * c2b + c.b11 * s_p + c.b01 * sg + c.b_11 * s_m;
        let ax = c.c11 * c_p + c.c01 * cg + c.c_11 * c_m + c.d10 * s2b;
        // `1 / v_reg` is the same for every element (hoisted out of a batch's loop): no
        // division per element for a ramp that is almost never taken.
        let ramp = if speed < self.v_reg_m_per_s {
            speed * (1.0 / self.v_reg_m_per_s)
        } else {
            1.0
        };
        let scale = self.zeta * N_PER_CM3_TO_N_PER_M3 * ramp;
        let (kx, kz) = (-ax * scale * inv_g, az * scale);
        let s = [
            kx * g[0] + kz * up[0],
            kx * g[1] + kz * up[1],
            kx * g[2] + kz * up[2],
        ];
        // Dissipation guard: drop any component along +v.
        let sv = s[0] * v[0] + s[1] * v[1] + s[2] * v[2];
        let k = sv.max(0.0) * inv_speed * inv_speed;
        let s = [s[0] - k * v[0], s[1] - k * v[1], s[2] - k * v[2]];
        if loaded { (s, true) } else { ([0.0; 3], false) }
    }
}

/// A unit horizontal vector for the frame with unit `up`.
#[inline(always)]
fn any_horizontal(up: [f64; 3]) -> [f64; 3] {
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

impl ElementLaw for Li2013 {
    const DEPTH_ONLY: bool = true;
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

    #[inline(always)]
    fn element_batch(&self, up: [f64; 3], b: &mut LawBatch) {
        // Whole groups of eight lanes, so that the loop runs vector-wide without a remainder
        // (the lanes past `len` compute on scratch and are ignored).
        let lanes = b.len.next_multiple_of(8).min(BATCH);
        let (n, v) = (&b.n, &b.v);
        for i in 0..lanes {
            let (s, ok) =
                self.stress_core([n[0][i], n[1][i], n[2][i]], [v[0][i], v[1][i], v[2][i]], up);
            b.per_depth[0][i] = s[0];
            b.per_depth[1][i] = s[1];
            b.per_depth[2][i] = s[2];
            b.loaded[i] = ok;
        }
    }
}

super::descriptor::stress_law_via_kernel!(Li2013, DESCRIPTOR.name);

/// The registry's entry ([`super::registry`]).
pub const DESCRIPTOR: super::descriptor::LawDescriptor = super::descriptor::LawDescriptor {
    name: "rft",
    description: "per-facet quasi-static RFT (Li et al. 2013) in the local vertical plane of motion; resists motion",
    resistive: true,
    needs_plate: false,
    at_rest: None,
    build: |p| Ok(Box::new(Li2013::new(p.coefficients, p.zeta))),
};
