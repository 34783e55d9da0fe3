//! 3D-RFT (Agarwal, Goldman & Kamrin, PNAS 120 (2023) e2214017120, "Mechanistic framework for
//! reduced-order models in soft materials: application to three-dimensional granular
//! intrusion"; arXiv:2205.14920): the stress on a leading surface element from its orientation
//! and direction of motion in full 3-D, with the twist angle `psi` between the normal's
//! horizontal part and the motion's that the planar recipe of [`super::li2013`] drops.
//!
//! | quantity | symbol | unit | source |
//! |---|---|---|---|
//! | outward unit normal of the element (selects leading faces, splits the stress) | `n` | - | main text |
//! | plate normal: the one of `+-n` that points down (`-n` when `n.up >= 0`) | `n~` | - | SI S7 (angles on `[-pi/2, pi/2]`) |
//! | unit direction of motion | `v^ = v / abs(v)` | - | |
//! | local frame | `z^` up, `r^` horizontal direction of motion (the normal's horizontal part for vertical motion), `theta^ = z^ x r^` | - | SI S7, Eq. 4 |
//! | characteristic angles | `beta` (plate tilt), `gamma` (motion, `+pi/2` straight down), `psi` (twist) | rad | SI S7, Eqs. 5-7 |
//! | in vectors: `n~ = sin(beta) cos(psi) r^ + sin(beta) sin(psi) theta^ - cos(beta) z^`, `v^ = cos(gamma) r^ - sin(gamma) z^` | | | |
//! | fit variables | `x1 = sin(gamma) = -v^.z^`, `x2 = cos(beta) = -n~.z^ = abs(n.z^)`, `x3 = cos(psi) cos(gamma) sin(beta) + sin(gamma) cos(beta) = n~.v^` | - | SI S3 |
//! | fitted functions | `f_i = sum_k c_i[k] T_k(x1, x2, x3)`, 20 monomials up to degree 3 | - | SI Table S3 |
//! | generic stress per depth | `alpha_gen = f1 n~ + f2 v^ - f3 z^` (that is `alpha_r = f1 sin(beta) cos(psi) + f2 cos(gamma)`, `alpha_theta = f1 sin(beta) sin(psi)`, `alpha_z = -f1 cos(beta) - f2 sin(gamma) - f3`) | - | main text, Eq. 1 |
//! | normal / tangential split | `alpha_n = (alpha_gen.n) n`, `alpha_t = alpha_gen - alpha_n` | - | main text (intruder surface) |
//! | intruder-surface friction cap | `alpha = xi_n (alpha_n + min(mu_surf abs(alpha_n) / abs(alpha_t), 1) alpha_t)` | N/m^3 | main text (intruder surface) |
//! | medium scale | `xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)` | N/m^3 | SI S4, Fig. S4 (cubic fit over `mu` in `[0, 0.9]`) |
//! | bulk density, internal friction, gravity | `rho_c`, `mu = mu_int`, `g` | kg/m^3, -, m/s^2 | |
//! | force on an element | `dF = alpha depth dA` (the kernel integrates the depth exactly) | N | main text (RFT superposition) |
//!
//! (The typeset paper and supplement were not among the sources this module was written from:
//! the section, equation and table numbers are those that the public implementations listed
//! below cite — SI S7 Eqs. 4-7 for the frame and angles, main-text Eq. 1 for `alpha_gen`, SI
//! Table S3, SI S4 / Fig. S4 for `xi_n`. Check them against the journal version before quoting
//! them elsewhere.)
//!
//! **Sign conventions.** Stress is exerted by the sand on the body, in the frame of the given
//! `up` (the world: `+z`). `gamma > 0` is motion into the sand. The fit is written for the
//! *plate* (an unoriented element) through its downward normal `n~`; the *outward* normal `n`
//! decides which faces lead (`n.v > 0`, beyond round-off: [`LEADING_EPS`]; edge-on faces that
//! face down carry the fit's value at `x3 = 0`: [`super::li2013::loaded_face`], the rule of
//! every law) and which way the normal stress pushes. In the vector form above no
//! angle is computed, so the law needs no trigonometric call and has no branch on the quadrant
//! of `beta`, `gamma` or `psi`; it agrees with the angle form of the public MATLAB code
//! (KKKobefeng/3D-RFT, `findAngles.m`, `findAlpha.m`) wherever that is defined (see the
//! validation page `docs/validation/rft3d.md`).
//!
//! **Guards** (no-ops where the fit is physical; both are continuous):
//! * a fitted normal stress that would *pull* a leading face (`alpha_gen.n > 0`) is set to
//!   zero, and with it the tangential part (its cap is `mu_surf` times the normal part): a dry
//!   cohesionless medium cannot pull;
//! * as in [`super::li2013`], any component of the final stress along `+v` is removed, so that
//!   `F . v <= 0` holds per element.
//!
//! **Regularisation near zero speed.** Like [`super::li2013`], below `v_reg_m_per_s` the stress
//! is scaled by `abs(v) / v_reg` (a linear ramp), which makes the law continuous at rest.
//!
//! **A property of the fit, not of this code.** At a vertical plate (`n.z = 0`) the plate
//! normal `n~` flips between `n` and `-n`; the fit is not exactly odd/even in `x3` there, so
//! the stress jumps across vertical orientations: by up to 25 % of its value, the largest
//! jumps where the stress is small (motion almost straight up, normal almost across the
//! motion; measured in `tests/rft3d.rs`). Every public implementation has the same jump.
//!
//! ## Coefficients (SI Table S3) and where they come from
//!
//! The typeset supplement was not among the stored sources. The table below is the one that
//! three independent public transcriptions agree on, one of which states that it copies "SI
//! Table S3 of arXiv:2205.14920v3, in its monomial order":
//! * `N`: newton-physics `SolverRFT` (`newton/_src/solvers/rft/kernels.py`, fork
//!   Milad-Rakhsha-NV/newton), "factual fit coefficients from arXiv:2205.14920v3, SI Table S3";
//! * `K`: KKKobefeng/3D-RFT, `src/findFit.m` (MATLAB; the code validated against here);
//! * `D`: a research digest in a public repository (markdown table of `T_k`, `c1`, `c2`, `c3`);
//! * `I`: an IsaacLab soft-contact module (`Material3DRFTCfg`, "supplementary material S3").
//!
//! All 60 entries agree between `N`, `K` and `D` except `c2[17]` (`x3 x2^2`): `N`, `D` and `I`
//! give `0.18519`, `K` gives `0.18589`; this module takes `0.18519` (three sources, one of them
//! explicit about the SI table) and [`Rft3dCoefficients::KKKOBEFENG`] keeps `K`'s table for the
//! validation. `I` disagrees in five more entries, which this module rejects (`N`, `K` and `D`
//! agree on them): `c2[8]` `+0.25739` (sign), `c2[16]` `0.27066` (for `0.20406`), `c3[9]`
//! `-0.61404` (for `-0.16404`, digits swapped), `c3[13]` `0.09701` (for `-0.00131`) and
//! `c3[16]` `0.20770` (for `-0.02730`, a factor of about 7.6 and the sign). `I` also orders
//! the monomials `14..19` differently and evaluates `alpha_theta` with `sin(gamma)` for
//! `sin(psi)`. Indices are 1-based as in the table; the golden test in `tests/rft3d.rs` pins
//! every entry.
//!
//! | k | `T_k` | `c1` | `c2` | `c3` |
//! |---|---|---|---|---|
//! | 1 | 1 | 0.00212 | -0.06796 | -0.02634 |
//! | 2 | x1 | -0.02320 | -0.10941 | -0.03436 |
//! | 3 | x2 | -0.20890 | 0.04725 | 0.45256 |
//! | 4 | x3 | -0.43083 | -0.06914 | 0.00835 |
//! | 5 | x1^2 | -0.00259 | -0.05835 | 0.02553 |
//! | 6 | x2^2 | 0.48872 | -0.65880 | -1.31290 |
//! | 7 | x3^2 | -0.00415 | -0.11985 | -0.05532 |
//! | 8 | x1 x2 | 0.07204 | -0.25739 | 0.06790 |
//! | 9 | x2 x3 | -0.02750 | -0.26834 | -0.16404 |
//! | 10 | x3 x1 | -0.08772 | 0.02692 | 0.02287 |
//! | 11 | x1^3 | 0.01992 | -0.00736 | 0.02927 |
//! | 12 | x2^3 | -0.45961 | 0.63758 | 0.95406 |
//! | 13 | x3^3 | 0.40799 | 0.08997 | -0.00131 |
//! | 14 | x1 x2^2 | -0.10107 | 0.21069 | -0.11028 |
//! | 15 | x2 x1^2 | -0.06576 | 0.04748 | 0.01487 |
//! | 16 | x2 x3^2 | 0.05664 | 0.20406 | -0.02730 |
//! | 17 | x3 x2^2 | -0.09269 | 0.18519 (K: 0.18589) | 0.10911 |
//! | 18 | x3 x1^2 | 0.01892 | 0.04934 | -0.04097 |
//! | 19 | x1 x3^2 | 0.01033 | 0.13527 | 0.07881 |
//! | 20 | x1 x2 x3 | 0.15120 | -0.33207 | -0.27519 |

use crate::element::{BATCH, ElementLaw, ElementStress, LawBatch};
use crate::vec3::dot;
use thiserror::Error;

/// Faces within this angle of edge-on count as edge-on (the rule of
/// [`super::li2013::loaded_face`]).
pub const LEADING_EPS: f64 = super::li2013::LEADING_EPS;

/// Standard gravity, m/s^2 (the default `g` of [`Rft3dMedium`]).
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.81;

/// Errors of the 3D-RFT parameters.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Rft3dError {
    #[error("`{name}` must be a finite number >= 0, got {value}")]
    Negative { name: &'static str, value: f64 },
    #[error("`{name}` must be a finite number > 0, got {value}")]
    NotPositive { name: &'static str, value: f64 },
    #[error("coefficient c{row}[{index}] (1-based, SI Table S3 order) is not a finite number")]
    NonFiniteCoefficient { row: usize, index: usize },
}

/// The 20 coefficients of each of `f1`, `f2`, `f3` in the monomial order of SI Table S3:
/// `1, x1, x2, x3, x1^2, x2^2, x3^2, x1 x2, x2 x3, x3 x1, x1^3, x2^3, x3^3, x1 x2^2, x2 x1^2,
/// x2 x3^2, x3 x2^2, x3 x1^2, x1 x3^2, x1 x2 x3` (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rft3dCoefficients {
    pub c1: [f64; 20],
    pub c2: [f64; 20],
    pub c3: [f64; 20],
}

impl Rft3dCoefficients {
    /// SI Table S3 of Agarwal, Goldman & Kamrin (2023), as the module doc records.
    pub const PAPER: Rft3dCoefficients = Rft3dCoefficients {
        c1: [
            0.00212, -0.02320, -0.20890, -0.43083, -0.00259, 0.48872, -0.00415, 0.07204, -0.02750,
            -0.08772, 0.01992, -0.45961, 0.40799, -0.10107, -0.06576, 0.05664, -0.09269, 0.01892,
            0.01033, 0.15120,
        ],
        c2: [
            -0.06796, -0.10941, 0.04725, -0.06914, -0.05835, -0.65880, -0.11985, -0.25739,
            -0.26834, 0.02692, -0.00736, 0.63758, 0.08997, 0.21069, 0.04748, 0.20406, 0.18519,
            0.04934, 0.13527, -0.33207,
        ],
        c3: [
            -0.02634, -0.03436, 0.45256, 0.00835, 0.02553, -1.31290, -0.05532, 0.06790, -0.16404,
            0.02287, 0.02927, 0.95406, -0.00131, -0.11028, 0.01487, -0.02730, 0.10911, -0.04097,
            0.07881, -0.27519,
        ],
    };

    /// The table of KKKobefeng/3D-RFT (`src/findFit.m`): [`Self::PAPER`] with
    /// `c2[17] = 0.18589`. Kept only to compare with that code bit for bit.
    pub const KKKOBEFENG: Rft3dCoefficients = {
        let mut c = Self::PAPER;
        c.c2[16] = 0.18589;
        c
    };

    /// Every entry finite.
    pub fn validate(&self) -> Result<(), Rft3dError> {
        for (row, c) in [&self.c1, &self.c2, &self.c3].into_iter().enumerate() {
            if let Some(i) = c.iter().position(|x| !x.is_finite()) {
                return Err(Rft3dError::NonFiniteCoefficient {
                    row: row + 1,
                    index: i + 1,
                });
            }
        }
        Ok(())
    }

    /// `(f1, f2, f3)` at `(x1, x2, x3)` (SI S3): `sum_k c_i[k] T_k`, evaluated as a
    /// polynomial in `x3` whose coefficients are polynomials in `x1, x2` (nested, so that the
    /// three functions are short independent chains of fused multiply-adds; the same sum as
    /// the table's up to rounding, checked against the monomial sum in `tests/rft3d.rs`).
    #[inline(always)]
    pub fn f(&self, x1: f64, x2: f64, x3: f64) -> [f64; 3] {
        [
            nested(&self.c1, x1, x2, x3),
            nested(&self.c2, x1, x2, x3),
            nested(&self.c3, x1, x2, x3),
        ]
    }
}

/// `sum_k c[k] T_k(x1, x2, x3)` grouped by powers of `x3` (indices 0-based in the table order
/// of [`monomials`]):
/// `x3^0`: `1, x1, x2, x1^2, x2^2, x1 x2, x1^3, x2^3, x1 x2^2, x2 x1^2` (0, 1, 2, 4, 5, 7, 10,
/// 11, 13, 14); `x3^1`: `1, x2, x1, x2^2, x1^2, x1 x2` (3, 8, 9, 16, 17, 19); `x3^2`: `1, x2,
/// x1` (6, 15, 18); `x3^3`: 12.
#[inline(always)]
fn nested(c: &[f64; 20], x1: f64, x2: f64, x3: f64) -> f64 {
    let p0 = c[0]
        + x1 * (c[1] + x1 * (c[4] + x1 * c[10]))
        + x2 * (c[2] + x2 * (c[5] + x2 * c[11]) + x1 * (c[7] + x1 * c[14] + x2 * c[13]));
    let p1 = c[3] + x2 * (c[8] + x2 * c[16]) + x1 * (c[9] + x1 * c[17] + x2 * c[19]);
    let p2 = c[6] + x2 * c[15] + x1 * c[18];
    p0 + x3 * (p1 + x3 * (p2 + x3 * c[12]))
}

/// The 20 monomials of SI Table S3, in its order.
#[inline(always)]
pub fn monomials(x1: f64, x2: f64, x3: f64) -> [f64; 20] {
    let (x11, x22, x33) = (x1 * x1, x2 * x2, x3 * x3);
    [
        1.0,
        x1,
        x2,
        x3,
        x11,
        x22,
        x33,
        x1 * x2,
        x2 * x3,
        x3 * x1,
        x11 * x1,
        x22 * x2,
        x33 * x3,
        x1 * x22,
        x2 * x11,
        x2 * x33,
        x3 * x22,
        x3 * x11,
        x1 * x33,
        x1 * x2 * x3,
    ]
}

/// The granular medium of 3D-RFT by its physical properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rft3dMedium {
    /// Bulk density of the (dense) bed, kg/m^3.
    pub rho_c_kg_per_m3: f64,
    /// Internal friction coefficient `mu_int` (the fit of `xi_n` covers `[0, 0.9]`).
    pub mu_int: f64,
    /// Gravity, m/s^2.
    pub gravity_m_per_s2: f64,
}

impl Rft3dMedium {
    /// A medium under standard gravity.
    pub fn new(rho_c_kg_per_m3: f64, mu_int: f64) -> Self {
        Rft3dMedium {
            rho_c_kg_per_m3,
            mu_int,
            gravity_m_per_s2: STANDARD_GRAVITY_M_PER_S2,
        }
    }

    /// `xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)`, N/m^3 (SI Fig. S4).
    pub fn xi_n_n_per_m3(&self) -> f64 {
        let mu = self.mu_int;
        self.rho_c_kg_per_m3
            * self.gravity_m_per_s2
            * (894.0 * mu * mu * mu - 386.0 * mu * mu + 89.0 * mu)
    }
}

/// 3D-RFT per element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agarwal2023 {
    /// Coefficients of `f1`, `f2`, `f3`.
    pub coefficients: Rft3dCoefficients,
    /// Medium scale `xi_n`, N/m^3.
    pub xi_n_n_per_m3: f64,
    /// Intruder-surface friction coefficient `mu_surf` (0: frictionless, normal stress only).
    pub mu_surf: f64,
    /// Speed below which the stress ramps linearly to zero, m/s.
    pub v_reg_m_per_s: f64,
}

fn finite_at_least_zero(name: &'static str, value: f64) -> Result<f64, Rft3dError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Rft3dError::Negative { name, value })
    }
}

impl Agarwal2023 {
    /// Default regularisation speed, m/s (that of [`super::li2013::Li2013`]).
    pub const DEFAULT_V_REG_M_PER_S: f64 = super::li2013::Li2013::DEFAULT_V_REG_M_PER_S;

    /// The law for a medium given by its properties (`xi_n` from SI Fig. S4).
    pub fn from_medium(medium: Rft3dMedium, mu_surf: f64) -> Result<Self, Rft3dError> {
        finite_at_least_zero("rho_c_kg_per_m3", medium.rho_c_kg_per_m3)?;
        finite_at_least_zero("mu_int", medium.mu_int)?;
        finite_at_least_zero("gravity_m_per_s2", medium.gravity_m_per_s2)?;
        Self::with_xi_n(medium.xi_n_n_per_m3(), mu_surf)
    }

    /// The law for a measured `xi_n` (N/m^3), e.g. from one vertical intrusion of a flat plate:
    /// `xi_n = F_z / (alpha_z_gen(0, pi/2, 0) A depth)`.
    pub fn with_xi_n(xi_n_n_per_m3: f64, mu_surf: f64) -> Result<Self, Rft3dError> {
        Ok(Agarwal2023 {
            coefficients: Rft3dCoefficients::PAPER,
            xi_n_n_per_m3: finite_at_least_zero("xi_n_n_per_m3", xi_n_n_per_m3)?,
            mu_surf: finite_at_least_zero("mu_surf", mu_surf)?,
            v_reg_m_per_s: Self::DEFAULT_V_REG_M_PER_S,
        })
    }

    /// The same law with other coefficients (checked finite).
    pub fn with_coefficients(self, coefficients: Rft3dCoefficients) -> Result<Self, Rft3dError> {
        coefficients.validate()?;
        Ok(Agarwal2023 {
            coefficients,
            ..self
        })
    }

    /// The same law with another regularisation speed (> 0), m/s.
    pub fn with_v_reg(self, v_reg_m_per_s: f64) -> Result<Self, Rft3dError> {
        if !(v_reg_m_per_s.is_finite() && v_reg_m_per_s > 0.0) {
            return Err(Rft3dError::NotPositive {
                name: "v_reg_m_per_s",
                value: v_reg_m_per_s,
            });
        }
        Ok(Agarwal2023 {
            v_reg_m_per_s,
            ..self
        })
    }

    /// The generic (medium-free) stress per depth `alpha_gen` of SI S3 for a plate of downward
    /// unit normal `plate_normal` moving along the unit direction `dir`, in the frame of `up`.
    #[inline(always)]
    pub fn alpha_gen(&self, plate_normal: [f64; 3], dir: [f64; 3], up: [f64; 3]) -> [f64; 3] {
        let x1 = -dot(dir, up);
        let x2 = -dot(plate_normal, up);
        let x3 = dot(plate_normal, dir);
        let [f1, f2, f3] = self.coefficients.f(x1, x2, x3);
        [
            f1 * plate_normal[0] + f2 * dir[0] - f3 * up[0],
            f1 * plate_normal[1] + f2 * dir[1] - f3 * up[1],
            f1 * plate_normal[2] + f2 * dir[2] - f3 * up[2],
        ]
    }

    /// Stress per depth (N/m^3) on an element of outward unit normal `n` moving with `v`, in
    /// the frame of `up`. `None` when the element is not loaded
    /// ([`super::li2013::loaded_face`]) or is at rest.
    #[inline(always)]
    pub fn stress_per_depth_up(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> Option<[f64; 3]> {
        let (s, loaded) = self.stress_core(n, v, up);
        loaded.then_some(s)
    }

    /// The law without branches (selects only), shared by the scalar and the batched path so
    /// that both give the same bits: the stress per depth and whether the element is loaded
    /// (when not, the stress is zero). One square root and one division for the direction of
    /// motion, one of each for the friction cap. In three stages ([`Self::prepare`], the
    /// fitted functions, [`Self::finish`]), which the batched path runs as three loops over
    /// its lanes so that each vectorises.
    #[inline(always)]
    pub fn stress_core(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> ([f64; 3], bool) {
        let p = self.prepare(n, v, up);
        let f = self.coefficients.f(p.x[0], p.x[1], p.x[2]);
        self.finish(n, v, up, &p, f)
    }

    /// First stage: the direction of motion, the plate normal and the fit variables.
    #[inline(always)]
    fn prepare(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> Prepared {
        let vn = dot(n, v);
        let speed2 = dot(v, v);
        let speed = if speed2 > 1e-200 { speed2.sqrt() } else { 1.0 };
        let inv_speed = 1.0 / speed;
        let dir = [v[0] * inv_speed, v[1] * inv_speed, v[2] * inv_speed];
        // Plate normal: the downward one of +-n (SI S7: beta in [-pi/2, pi/2]).
        let nz = dot(n, up);
        // Leading faces, and edge-on faces that face down (the rule of `li2013::loaded_face`).
        let leading = super::li2013::loaded_face(vn, nz, speed2);
        let sign = if nz >= 0.0 { -1.0 } else { 1.0 };
        let pn = [sign * n[0], sign * n[1], sign * n[2]];
        let x = [-dot(dir, up), -dot(pn, up), dot(pn, dir)];
        Prepared {
            leading,
            speed,
            inv_speed,
            dir,
            pn,
            x,
        }
    }

    /// Last stage: `alpha_gen`, the normal / tangential split with the friction cap, the
    /// guards and the ramp.
    #[inline(always)]
    fn finish(
        &self,
        n: [f64; 3],
        v: [f64; 3],
        up: [f64; 3],
        p: &Prepared,
        f: [f64; 3],
    ) -> ([f64; 3], bool) {
        let (pn, dir) = (p.pn, p.dir);
        let [f1, f2, f3] = f;
        let a = [
            f1 * pn[0] + f2 * dir[0] - f3 * up[0],
            f1 * pn[1] + f2 * dir[1] - f3 * up[1],
            f1 * pn[2] + f2 * dir[2] - f3 * up[2],
        ];
        // Normal / tangential split on the outward normal; a pulling normal stress is dropped.
        let an = dot(a, n);
        let at = [a[0] - an * n[0], a[1] - an * n[1], a[2] - an * n[2]];
        let pr = (-an).max(0.0);
        let at_len = dot(at, at).sqrt();
        let at_safe = if at_len > 0.0 { at_len } else { 1.0 };
        let factor = (self.mu_surf * pr / at_safe).min(1.0);
        let ramp = if p.speed < self.v_reg_m_per_s {
            p.speed * (1.0 / self.v_reg_m_per_s)
        } else {
            1.0
        };
        let k = self.xi_n_n_per_m3 * ramp;
        let (kn, kt) = (-pr * k, factor * k);
        let s = [
            kn * n[0] + kt * at[0],
            kn * n[1] + kt * at[1],
            kn * n[2] + kt * at[2],
        ];
        // Dissipation guard: drop any component along +v.
        let sv = dot(s, v);
        let g = sv.max(0.0) * p.inv_speed * p.inv_speed;
        let s = [s[0] - g * v[0], s[1] - g * v[1], s[2] - g * v[2]];
        if p.leading {
            (s, true)
        } else {
            ([0.0; 3], false)
        }
    }

    /// Which guards act on an element (for tests and the validation): `(pull, along_v)`, the
    /// fitted normal stress would pull / the stress had a component along `+v` before the
    /// dissipation guard.
    pub fn guards(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> (bool, bool) {
        let speed = dot(v, v).sqrt();
        if speed == 0.0 {
            return (false, false);
        }
        let dir = [v[0] / speed, v[1] / speed, v[2] / speed];
        let sign = if dot(n, up) >= 0.0 { -1.0 } else { 1.0 };
        let a = self.alpha_gen([sign * n[0], sign * n[1], sign * n[2]], dir, up);
        let an = dot(a, n);
        let at = [a[0] - an * n[0], a[1] - an * n[1], a[2] - an * n[2]];
        let p = (-an).max(0.0);
        let at_len = dot(at, at).sqrt();
        let factor = if at_len > 0.0 {
            (self.mu_surf * p / at_len).min(1.0)
        } else {
            1.0
        };
        let s = [0, 1, 2].map(|c| -p * n[c] + factor * at[c]);
        (an > 0.0, dot(s, v) > 0.0)
    }
}

/// The first stage of the law on one element.
#[derive(Debug, Clone, Copy, Default)]
struct Prepared {
    leading: bool,
    speed: f64,
    inv_speed: f64,
    dir: [f64; 3],
    pn: [f64; 3],
    x: [f64; 3],
}

impl ElementLaw for Agarwal2023 {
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
        // Whole groups of eight lanes (the lanes past `len` compute on scratch and are
        // ignored), in three loops (the stages of `stress_core`, same operations in the same
        // order, so the same bits as `element`), each of which the compiler runs vector-wide.
        let lanes = b.len.next_multiple_of(8).min(BATCH);
        let (n, v) = (&b.n, &b.v);
        let lane = |i: usize| ([n[0][i], n[1][i], n[2][i]], [v[0][i], v[1][i], v[2][i]]);
        // Structure of arrays between the stages (an array of `Prepared` would not vectorise).
        let mut leading = [false; BATCH];
        let mut speed = [0.0; BATCH];
        let mut inv_speed = [0.0; BATCH];
        let mut dir = [[0.0; BATCH]; 3];
        let mut pn = [[0.0; BATCH]; 3];
        let mut x = [[0.0; BATCH]; 3];
        for i in 0..lanes {
            let (ni, vi) = lane(i);
            let p = self.prepare(ni, vi, up);
            leading[i] = p.leading;
            speed[i] = p.speed;
            inv_speed[i] = p.inv_speed;
            for c in 0..3 {
                dir[c][i] = p.dir[c];
                pn[c][i] = p.pn[c];
                x[c][i] = p.x[c];
            }
        }
        let mut f = [[0.0; BATCH]; 3];
        for i in 0..lanes {
            let fi = self.coefficients.f(x[0][i], x[1][i], x[2][i]);
            for c in 0..3 {
                f[c][i] = fi[c];
            }
        }
        for i in 0..lanes {
            let (ni, vi) = lane(i);
            let p = Prepared {
                leading: leading[i],
                speed: speed[i],
                inv_speed: inv_speed[i],
                dir: [dir[0][i], dir[1][i], dir[2][i]],
                pn: [pn[0][i], pn[1][i], pn[2][i]],
                x: [x[0][i], x[1][i], x[2][i]],
            };
            let (s, ok) = self.finish(ni, vi, up, &p, [f[0][i], f[1][i], f[2][i]]);
            b.per_depth[0][i] = s[0];
            b.per_depth[1][i] = s[1];
            b.per_depth[2][i] = s[2];
            b.loaded[i] = ok;
        }
    }
}

super::descriptor::stress_law_via_kernel!(Agarwal2023, DESCRIPTOR.name);

/// The registry's entry ([`super::registry`]; `xi_n` from the medium or calibrated to `zeta`:
/// [`rft3d`]).
pub const DESCRIPTOR: super::descriptor::LawDescriptor = super::descriptor::LawDescriptor {
    name: "rft3d",
    description: "per-facet 3D-RFT (Agarwal, Goldman & Kamrin 2023): beta, gamma and psi per facet, surface friction cap; for motion at any angle to a facet, resists motion",
    resistive: true,
    needs_plate: false,
    at_rest: None,
    build: |p| Ok(Box::new(rft3d(p)?)),
};

/// `rft3d` from the registry's inputs: `xi_n` from the medium's properties, or calibrated to
/// `zeta` (see [`super::registry`], "`rft3d` calibrated to `zeta`").
pub fn rft3d(p: &super::descriptor::LawInputs) -> Result<Agarwal2023, crate::RftError> {
    let bad = |e: Rft3dError| crate::RftError::InvalidLaw {
        law: DESCRIPTOR.name,
        reason: e.to_string(),
    };
    match p.internal_friction {
        Some(mu) => Agarwal2023::from_medium(
            Rft3dMedium {
                rho_c_kg_per_m3: p.density_kg_per_m3,
                mu_int: mu,
                gravity_m_per_s2: p.gravity_m_per_s2,
            },
            p.surface_friction,
        )
        .map_err(bad),
        None => {
            let unit = Agarwal2023::with_xi_n(1.0, p.surface_friction).map_err(bad)?;
            let down = [0.0, 0.0, -1.0];
            let alpha_z = unit
                .stress_per_depth_up(down, down, [0.0, 0.0, 1.0])
                .map_or(0.0, |s| s[2]);
            if alpha_z.is_nan() || alpha_z <= 0.0 {
                return Err(crate::RftError::InvalidLaw {
                    law: DESCRIPTOR.name,
                    reason: format!(
                        "the fit gives no push on a horizontal plate pushed down ({alpha_z})"
                    ),
                });
            }
            Agarwal2023::with_xi_n(p.zeta * crate::N_PER_CM3_TO_N_PER_M3 / alpha_z, p.surface_friction)
                .map_err(bad)
        }
    }
}
