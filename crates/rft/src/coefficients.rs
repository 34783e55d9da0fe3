//! Fourier coefficient sets of the RFT stress-per-depth fit (Li, Zhang & Goldman, Science 2013,
//! Eq. 3 and Table S2 of its supplement).
//!
//! | quantity | symbol | unit in tables | unit inside |
//! |---|---|---|---|
//! | Fourier coefficients | `A00 … D10` | N/cm^3 | N/cm^3 (converted at use) |
//! | medium scaling factor | `zeta` | - | - |
//! | stress per depth | `alpha` | N/cm^3 | N/m^3 via [`N_PER_CM3_TO_N_PER_M3`] |
//!
//! The generic set is normalised so that `alpha_z(0, pi/2) = 1` (a horizontal plate pushed
//! straight down); multiplied by a medium's `zeta` it gives that medium's stress per depth. The
//! poppy-seed sets are measured values of their own media: use them with `zeta = 1` to reproduce
//! those media.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// 1 N/cm^3 expressed in N/m^3.
pub const N_PER_CM3_TO_N_PER_M3: f64 = 1.0e6;

/// The nine Fourier coefficients of Li et al. (2013), Eq. 3, in N/cm^3.
///
/// `alpha_z = A00 + A10 cos(2b) + B11 sin(2b + g) + B01 sin(g) + B_11 sin(-2b + g)`
/// `alpha_x = C11 cos(2b + g) + C01 cos(g) + C_11 cos(-2b + g) + D10 sin(2b)`
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coefficients {
    pub a00: f64,
    pub a10: f64,
    pub b11: f64,
    pub b01: f64,
    /// `B_{-1,1}`.
    pub b_11: f64,
    pub c11: f64,
    pub c01: f64,
    /// `C_{-1,1}`.
    pub c_11: f64,
    pub d10: f64,
}

impl Coefficients {
    /// Generic coefficients (Li et al. 2013): `alpha_z(0, pi/2) = 1.000`.
    pub const GENERIC: Coefficients = Coefficients {
        a00: 0.206,
        a10: 0.169,
        b11: 0.212,
        b01: 0.358,
        b_11: 0.055,
        c11: -0.124,
        c01: 0.253,
        c_11: 0.007,
        d10: 0.088,
    };
    /// Loosely packed poppy seeds (Li et al. 2013).
    pub const LP_POPPY: Coefficients = Coefficients {
        a00: 0.051,
        a10: 0.047,
        b11: 0.053,
        b01: 0.083,
        b_11: 0.020,
        c11: -0.026,
        c01: 0.057,
        c_11: 0.000,
        d10: 0.025,
    };
    /// Closely packed poppy seeds (Li et al. 2013).
    pub const CP_POPPY: Coefficients = Coefficients {
        a00: 0.094,
        a10: 0.092,
        b11: 0.092,
        b01: 0.151,
        b_11: 0.035,
        c11: -0.039,
        c01: 0.086,
        c_11: 0.018,
        d10: 0.046,
    };

    /// The nine values in table order `A00, A10, B11, B01, B-11, C11, C01, C-11, D10`.
    pub fn to_array(&self) -> [f64; 9] {
        [
            self.a00, self.a10, self.b11, self.b01, self.b_11, self.c11, self.c01, self.c_11,
            self.d10,
        ]
    }

    /// Build from the nine values in table order; every value must be finite.
    pub fn from_array(v: [f64; 9]) -> Result<Self, crate::RftError> {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(crate::RftError::NonFiniteCoefficient { index: i });
        }
        Ok(Coefficients {
            a00: v[0],
            a10: v[1],
            b11: v[2],
            b01: v[3],
            b_11: v[4],
            c11: v[5],
            c01: v[6],
            c_11: v[7],
            d10: v[8],
        })
    }
}

/// A named coefficient set, as typed on the command line and in scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoefficientSet {
    /// [`Coefficients::GENERIC`]
    Generic,
    /// [`Coefficients::LP_POPPY`]
    LpPoppy,
    /// [`Coefficients::CP_POPPY`]
    CpPoppy,
}

impl CoefficientSet {
    /// Every named set, in the order shown to users.
    pub const ALL: [CoefficientSet; 3] = [
        CoefficientSet::Generic,
        CoefficientSet::LpPoppy,
        CoefficientSet::CpPoppy,
    ];

    pub fn coefficients(self) -> Coefficients {
        match self {
            CoefficientSet::Generic => Coefficients::GENERIC,
            CoefficientSet::LpPoppy => Coefficients::LP_POPPY,
            CoefficientSet::CpPoppy => Coefficients::CP_POPPY,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            CoefficientSet::Generic => "generic",
            CoefficientSet::LpPoppy => "lp-poppy",
            CoefficientSet::CpPoppy => "cp-poppy",
        }
    }
}

impl fmt::Display for CoefficientSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CoefficientSet {
    type Err = crate::RftError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        CoefficientSet::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| crate::RftError::UnknownCoefficientSet {
                name: s.to_string(),
            })
    }
}
