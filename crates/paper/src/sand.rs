//! The lumped sand force on the stepper: the seed paper's Eq. 5 read literally, and a resistive
//! reading of it.
//!
//! | quantity | symbol | unit | definition |
//! |---|---|---|---|
//! | stepper area | `A_s` | m^2 | `h0 * w` (paper Eq. 2) |
//! | attack angle | `beta` | rad | `pi/2 - phi` (paper Eq. 7) |
//! | intrusion angle | `gamma` | rad | `+pi/2` sinking (paper Eq. 8), `-pi/2` rising |
//! | sand stiffness per depth | `K` | N/m | `zeta * 1e6 * sin(phi) * A_s` |
//! | stress per depth, sinking | `alpha_down` | N/cm^3 | `alpha_z(beta, +pi/2)` (paper Eq. 6) |
//! | stress per depth, rising | `alpha_up` | N/cm^3 | `alpha_z(beta, -pi/2)` (< 0: pulls down) |
//! | depth | `s` | m | `max(0, -zj)`, `zj` the stepper's lowest point, surface at `z = 0` |
//! | sand force | `F` | N | on the stepper, `+` = up |
//!
//! **Paper** (Eqs. 5, 8, 9 read literally): `F = K * alpha_down * s`. It depends on depth
//! alone, whatever the direction of motion: an elastic sand spring that gives back on the way up
//! what it took on the way down.
//!
//! **Resistive**: the sand only resists motion, as a per-facet RFT law does. Sinking
//! (`vj < 0`): `F = K * max(alpha_down, 0) * s` (up); rising (`vj > 0`):
//! `F = K * min(alpha_up, 0) * s` (down). At rest the sand holds the stepper with any force in
//! `[F_min, F_max] = [K min(alpha_up, 0) s, K max(alpha_down, 0) s]` (static friction-like
//! stick); the stick and slip modes are handled by [`crate::model`]. With the clamps at zero
//! the resistive sand can never do positive work: `F * vj <= 0` always.

use crate::params::HopperParams;
use sandhopper_rft::N_PER_CM3_TO_N_PER_M3;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Which reading of the paper's sand force to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SandLaw {
    /// Eq. 5 read literally: `F = K alpha_z(beta, pi/2) s`, elastic, direction-blind.
    Paper,
    /// The sand resists the stepper's motion (sinking and rising branches, stick at rest).
    Resistive,
}

impl SandLaw {
    /// Both laws, in the order shown to users.
    pub const ALL: [SandLaw; 2] = [SandLaw::Paper, SandLaw::Resistive];

    /// Lower-case name (`paper`, `resistive`).
    pub fn name(self) -> &'static str {
        match self {
            SandLaw::Paper => "paper",
            SandLaw::Resistive => "resistive",
        }
    }
}

impl std::fmt::Display for SandLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which branch of the resistive law applies when the stepper's velocity is exactly zero
/// (set by the mode logic of [`crate::model`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Branch {
    /// Sinking: the sand pushes up.
    Down,
    /// Rising: the sand pulls down.
    Up,
}

/// The lumped sand contact of one stepper, precomputed from [`HopperParams`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SandContact {
    /// `K = zeta * 1e6 * sin(phi) * h0 * w`, N/m (N per m of depth, per unit `alpha`).
    pub k_n_per_m: f64,
    /// `alpha_z(beta, +pi/2)`, N/cm^3 (before `zeta`).
    pub alpha_down: f64,
    /// `alpha_z(beta, -pi/2)`, N/cm^3 (before `zeta`).
    pub alpha_up: f64,
}

impl SandContact {
    /// Evaluate `K`, `alpha_down` and `alpha_up` for the stepper of `p`
    /// (paper Eqs. 2, 5, 7, 8).
    pub fn new(p: &HopperParams) -> SandContact {
        let phi = p.slope_deg.to_radians();
        let beta = FRAC_PI_2 - phi;
        let area_m2 = p.stepper_height_m * p.stepper_width_m;
        SandContact {
            k_n_per_m: p.zeta * N_PER_CM3_TO_N_PER_M3 * phi.sin() * area_m2,
            alpha_down: p.coefficients.alpha(beta, FRAC_PI_2).z,
            alpha_up: p.coefficients.alpha(beta, -FRAC_PI_2).z,
        }
    }

    /// Depth of the stepper's lowest point, `s = max(0, -zj)`, m.
    #[inline]
    pub fn depth_m(zj_m: f64) -> f64 {
        (-zj_m).max(0.0)
    }

    /// Largest upward force the sand can give at stepper height `zj_m` (resistive law), N.
    #[inline]
    pub fn max_up_n(&self, zj_m: f64) -> f64 {
        self.k_n_per_m * self.alpha_down.max(0.0) * Self::depth_m(zj_m)
    }

    /// Most negative (downward) force the sand can give at `zj_m` (resistive law), N.
    #[inline]
    pub fn max_down_n(&self, zj_m: f64) -> f64 {
        self.k_n_per_m * self.alpha_up.min(0.0) * Self::depth_m(zj_m)
    }

    /// The paper's Eq. 5 force `K alpha_down s`, N.
    #[inline]
    pub fn paper_force_n(&self, zj_m: f64) -> f64 {
        self.k_n_per_m * self.alpha_down * Self::depth_m(zj_m)
    }

    /// Sand force on a **moving** stepper at height `zj_m` with velocity `vj_m_per_s`, N.
    /// For the resistive law, `at_rest` picks the branch when `vj_m_per_s == 0`.
    #[inline]
    pub fn force_n(&self, law: SandLaw, zj_m: f64, vj_m_per_s: f64, at_rest: Branch) -> f64 {
        let branch = if vj_m_per_s < 0.0 {
            Branch::Down
        } else if vj_m_per_s > 0.0 {
            Branch::Up
        } else {
            at_rest
        };
        self.branch_force_n(law, zj_m, branch)
    }

    /// Sand force on a stepper at height `zj_m` sliding in the direction `branch`, N.
    ///
    /// This is what the integrator sees inside one mode of [`crate::model`]: the branch is a
    /// property of the mode (switched by an event when the velocity passes through zero), so
    /// the right-hand side stays smooth within a step. The paper law ignores `branch`.
    #[inline]
    pub fn branch_force_n(&self, law: SandLaw, zj_m: f64, branch: Branch) -> f64 {
        match (law, branch) {
            (SandLaw::Paper, _) => self.paper_force_n(zj_m),
            (SandLaw::Resistive, Branch::Down) => self.max_up_n(zj_m),
            (SandLaw::Resistive, Branch::Up) => self.max_down_n(zj_m),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// A horizontal plate (phi = 90) of Table 1: K = 2 * 1e6 * 0.0048 = 9600 N/m, and with the
    /// generic coefficients alpha_down = 1, alpha_up = -0.25 (physics.md closed-form table).
    #[test]
    fn horizontal_plate_table1() {
        let c = SandContact::new(&HopperParams::table1());
        assert!((c.k_n_per_m - 9600.0).abs() < 1e-9);
        assert!((c.alpha_down - 1.0).abs() < 1e-12);
        assert!((c.alpha_up + 0.25).abs() < 1e-12);
        assert!((c.force_n(SandLaw::Paper, -0.01, 1.0, Branch::Up) - 96.0).abs() < 1e-9);
        assert!((c.force_n(SandLaw::Resistive, -0.01, -1.0, Branch::Up) - 96.0).abs() < 1e-9);
        assert!((c.force_n(SandLaw::Resistive, -0.01, 1.0, Branch::Down) + 24.0).abs() < 1e-9);
        assert_eq!(c.force_n(SandLaw::Paper, 0.01, -1.0, Branch::Down), 0.0);
    }

    /// alpha_z(beta, +-pi/2) in closed form from the generic coefficients:
    /// down `0.564 + 0.436 cos 2beta`, up `-0.152 - 0.098 cos 2beta`.
    #[test]
    fn tilted_plate_closed_form() {
        for phi in [20.0_f64, 25.0, 45.0, 60.0, 75.0] {
            let p = HopperParams::table1().with_slope_deg(phi).unwrap();
            let c = SandContact::new(&p);
            let c2b = (2.0 * (90.0 - phi).to_radians()).cos();
            assert!((c.alpha_down - (0.564 + 0.436 * c2b)).abs() < 1e-12);
            assert!((c.alpha_up - (-0.152 - 0.098 * c2b)).abs() < 1e-12);
            let k = 2.0e6 * phi.to_radians().sin() * 0.0048;
            assert!((c.k_n_per_m - k).abs() < 1e-9 * k);
        }
    }
}
