//! Parameters of the seed paper's vertical hopper (Sakamoto et al., Table 1).
//!
//! | quantity | paper symbol | field | unit | Table 1 value |
//! |---|---|---|---|---|
//! | gravitational acceleration | `g` | [`HopperParams::g_m_per_s2`] | m/s^2 | 9.81 |
//! | body mass | `Mb` | [`HopperParams::body_mass_kg`] | kg | 0.074 |
//! | stepper mass | `mj` | [`HopperParams::stepper_mass_kg`] | kg | 0.016 |
//! | spring stiffness | `ks` | [`HopperParams::spring_stiffness_n_per_m`] | N/m | 1025 |
//! | damping coefficient | `cs` | [`HopperParams::damping_n_s_per_m`] | N s/m | 0.87 |
//! | initial spring compression | `d` | [`HopperParams::precompression_m`] | m | 0.037 |
//! | initial stepper sinkage | `z0` | [`HopperParams::initial_sinkage_m`] | m | 0.001 |
//! | stepper width | `w` | [`HopperParams::stepper_width_m`] | m | 0.08 |
//! | stepper height | `h0` | [`HopperParams::stepper_height_m`] | m | 0.06 |
//! | stepper thickness | `b` | [`HopperParams::stepper_thickness_m`] | m | 0.004 |
//! | RFT scaling factor | `zeta` | [`HopperParams::zeta`] | - (N/cm^3 per unit `alpha`) | 2.0 |
//! | stepper slope angle | `phi` | [`HopperParams::slope_deg`] | deg, 90 = horizontal plate | 90 |
//!
//! The Table 1 CSV file ships in `scenes/data/` and is embedded here, so
//! [`HopperParams::table1`] is parsed from the very file the scenes use (Table 2 likewise in
//! [`crate::experiment`]). The stepper thickness `b` is listed by the paper but does not enter its lumped model.

use sandhopper_rft::Coefficients;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The shipped copy of the paper's Table 1 (`scenes/data/sakamoto_table1_parameters.csv`).
pub const TABLE1_CSV: &str = include_str!("../../../scenes/data/sakamoto_table1_parameters.csv");

/// Errors raised while setting, validating or parsing hopper parameters.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ParamError {
    #[error("unknown hopper parameter `{key}`; allowed keys: {allowed}")]
    UnknownKey { key: String, allowed: String },
    #[error("hopper parameter `{key}` = {value:?} is invalid: must be {rule}")]
    InvalidValue {
        key: &'static str,
        value: f64,
        rule: &'static str,
    },
    #[error(
        "hopper parameters ks = {ks} N/m, d = {d} m, Mb = {mb} kg: the spring's energy ks d^2 / 2 would launch the body at up to d sqrt(ks / Mb) = {speed:.4e} m/s; allowed: at most {MAX_LAUNCH_SPEED_M_PER_S} m/s (lower d or ks)"
    )]
    LaunchTooFast {
        ks: f64,
        d: f64,
        mb: f64,
        speed: f64,
    },
    #[error(
        "hopper parameters cs = {cs} N s/m, Mb = {mb} kg, mj = {mj} kg: the damper's rate cs (1/Mb + 1/mj) = {rate:.4e} 1/s; allowed: at most {MAX_DAMPING_RATE_PER_S:e} 1/s (the explicit integrator steps within the damper's time; lower cs or raise the masses)"
    )]
    DampingTooStiff {
        cs: f64,
        mb: f64,
        mj: f64,
        rate: f64,
    },
    #[error("RFT coefficient number {index} is not finite")]
    NonFiniteCoefficient { index: usize },
    #[error("CSV line {line}: {reason}")]
    Csv { line: usize, reason: String },
    #[error("CSV line {line}: parameter `{key}` is given twice")]
    Duplicate { line: usize, key: &'static str },
    #[error("CSV line {line}: parameter `{key}` has unit `{unit}`, expected `{expected}`")]
    WrongUnit {
        line: usize,
        key: &'static str,
        unit: String,
        expected: &'static str,
    },
    #[error("CSV: required parameter `{key}` ({symbol}) is missing")]
    Missing {
        key: &'static str,
        symbol: &'static str,
    },
}

/// One parameter of [`HopperParams`], with every name it answers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamKey {
    Gravity,
    BodyMass,
    StepperMass,
    SpringStiffness,
    Damping,
    Precompression,
    InitialSinkage,
    StepperWidth,
    StepperHeight,
    StepperThickness,
    Zeta,
    Slope,
}

/// Validation rule of a parameter: a closed range `[lo, hi]`, or `(lo, hi]` with a positive
/// lower bound excluded (`lo_excl`).
///
/// The upper bounds are those of the 3-D scene keys where there is one (gravity 1000 m/s^2, a
/// depth of 10 m) and otherwise far beyond any benchtop hopper, so that the reduced model's
/// integrator resolves the run; [`HopperParams::validate`] also bounds the launch speed (the
/// spring's energy all in the body) by the 3-D run's limit of 300 m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rule {
    lo: f64,
    lo_excl: bool,
    hi: f64,
    text: &'static str,
}

impl Rule {
    const fn positive(hi: f64, text: &'static str) -> Rule {
        Rule {
            lo: 0.0,
            lo_excl: true,
            hi,
            text,
        }
    }
    const fn within(lo: f64, hi: f64, text: &'static str) -> Rule {
        Rule {
            lo,
            lo_excl: false,
            hi,
            text,
        }
    }
    fn check(self, v: f64) -> bool {
        v.is_finite()
            && (if self.lo_excl {
                v > self.lo
            } else {
                v >= self.lo
            })
            && v <= self.hi
    }
    fn text(self) -> &'static str {
        self.text
    }
}

/// Fastest relative motion the damper may settle, `cs (1/Mb + 1/mj)`, 1/s: the explicit
/// DOPRI5 steps within the damper's time `1 / rate`, so a run takes of order `rate` times its
/// length in steps (Table 1: 66 1/s; at 1e6 1/s the seven angles take about 10 s).
pub const MAX_DAMPING_RATE_PER_S: f64 = 1e6;

/// Fastest the body may leave: the 3-D run's limit (`sandhopper_scene::scene::limits`), m/s.
pub const MAX_LAUNCH_SPEED_M_PER_S: f64 = 300.0;

impl ParamKey {
    /// Every parameter, in Table 1 order (the slope last).
    pub const ALL: [ParamKey; 12] = [
        ParamKey::Gravity,
        ParamKey::BodyMass,
        ParamKey::StepperMass,
        ParamKey::SpringStiffness,
        ParamKey::Damping,
        ParamKey::Precompression,
        ParamKey::InitialSinkage,
        ParamKey::StepperWidth,
        ParamKey::StepperHeight,
        ParamKey::StepperThickness,
        ParamKey::Zeta,
        ParamKey::Slope,
    ];

    /// The `name` column of the Table 1 CSV.
    pub fn csv_name(self) -> &'static str {
        match self {
            ParamKey::Gravity => "gravitational_acceleration",
            ParamKey::BodyMass => "body_mass",
            ParamKey::StepperMass => "stepper_mass",
            ParamKey::SpringStiffness => "spring_stiffness",
            ParamKey::Damping => "damping_coefficient",
            ParamKey::Precompression => "initial_spring_compression",
            ParamKey::InitialSinkage => "initial_stepper_sinkage",
            ParamKey::StepperWidth => "stepper_width",
            ParamKey::StepperHeight => "stepper_height",
            ParamKey::StepperThickness => "stepper_thickness",
            ParamKey::Zeta => "scaling_factor",
            ParamKey::Slope => "stepper_angle",
        }
    }

    /// The paper's symbol (the `symbol` column of the CSV).
    pub fn symbol(self) -> &'static str {
        match self {
            ParamKey::Gravity => "g",
            ParamKey::BodyMass => "Mb",
            ParamKey::StepperMass => "mj",
            ParamKey::SpringStiffness => "ks",
            ParamKey::Damping => "cs",
            ParamKey::Precompression => "d",
            ParamKey::InitialSinkage => "z0",
            ParamKey::StepperWidth => "w",
            ParamKey::StepperHeight => "h0",
            ParamKey::StepperThickness => "b",
            ParamKey::Zeta => "zeta",
            ParamKey::Slope => "phi",
        }
    }

    /// The Rust field name in [`HopperParams`].
    pub fn field_name(self) -> &'static str {
        match self {
            ParamKey::Gravity => "g_m_per_s2",
            ParamKey::BodyMass => "body_mass_kg",
            ParamKey::StepperMass => "stepper_mass_kg",
            ParamKey::SpringStiffness => "spring_stiffness_n_per_m",
            ParamKey::Damping => "damping_n_s_per_m",
            ParamKey::Precompression => "precompression_m",
            ParamKey::InitialSinkage => "initial_sinkage_m",
            ParamKey::StepperWidth => "stepper_width_m",
            ParamKey::StepperHeight => "stepper_height_m",
            ParamKey::StepperThickness => "stepper_thickness_m",
            ParamKey::Zeta => "zeta",
            ParamKey::Slope => "slope_deg",
        }
    }

    /// The SI unit as written in the CSV `unit` column.
    pub fn unit(self) -> &'static str {
        match self {
            ParamKey::Gravity => "m/s^2",
            ParamKey::BodyMass | ParamKey::StepperMass => "kg",
            ParamKey::SpringStiffness => "N/m",
            ParamKey::Damping => "N s/m",
            ParamKey::Precompression
            | ParamKey::InitialSinkage
            | ParamKey::StepperWidth
            | ParamKey::StepperHeight
            | ParamKey::StepperThickness => "m",
            ParamKey::Zeta => "-",
            ParamKey::Slope => "deg",
        }
    }

    fn extra_aliases(self) -> &'static [&'static str] {
        match self {
            ParamKey::Gravity => &["gravity"],
            ParamKey::Damping => &["damping"],
            ParamKey::Precompression => &["precompression"],
            ParamKey::InitialSinkage => &["initial_sinkage"],
            ParamKey::Slope => &["slope", "slope_angle", "stepper_angle_deg"],
            _ => &[],
        }
    }

    fn rule(self) -> Rule {
        match self {
            ParamKey::Gravity => Rule::positive(1000.0, "finite, in (0, 1000] m/s^2"),
            ParamKey::BodyMass | ParamKey::StepperMass => {
                Rule::within(1e-4, 1e3, "finite, in [1e-4, 1000] kg")
            }
            ParamKey::SpringStiffness => Rule::positive(1e7, "finite, in (0, 1e7] N/m"),
            ParamKey::Damping => Rule::within(0.0, 1e4, "finite, in [0, 1e4] N s/m"),
            ParamKey::Precompression => Rule::within(0.0, 1.0, "finite, in [0, 1] m"),
            ParamKey::InitialSinkage => Rule::within(0.0, 10.0, "finite, in [0, 10] m"),
            ParamKey::StepperWidth | ParamKey::StepperHeight => {
                Rule::positive(10.0, "finite, in (0, 10] m")
            }
            ParamKey::StepperThickness => Rule::within(0.0, 1.0, "finite, in [0, 1] m"),
            ParamKey::Zeta => Rule::within(
                0.0,
                1e6,
                "finite, in [0, 1e6] (1e6: the rigid-ground limit)",
            ),
            ParamKey::Slope => Rule::within(0.0, 90.0, "finite, in [0, 90] deg"),
        }
    }

    /// Look a key up by CSV name, symbol, field name or alias (ASCII case-insensitive).
    pub fn parse(key: &str) -> Option<ParamKey> {
        let k = key.trim();
        ParamKey::ALL.into_iter().find(|p| {
            [p.csv_name(), p.symbol(), p.field_name()]
                .iter()
                .chain(p.extra_aliases())
                .any(|a| a.eq_ignore_ascii_case(k))
        })
    }

    /// Every accepted key, for error messages.
    pub fn allowed_keys() -> String {
        ParamKey::ALL
            .iter()
            .map(|p| {
                let mut names: Vec<&str> = Vec::new();
                for n in [p.symbol(), p.csv_name(), p.field_name()]
                    .iter()
                    .chain(p.extra_aliases())
                {
                    if !names.contains(n) {
                        names.push(n);
                    }
                }
                names.join("|")
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Parameters of the reduced two-mass hopper, in SI units (see the module table).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HopperParams {
    /// `g`, m/s^2.
    pub g_m_per_s2: f64,
    /// `Mb`, kg.
    pub body_mass_kg: f64,
    /// `mj`, kg.
    pub stepper_mass_kg: f64,
    /// `ks`, N/m.
    pub spring_stiffness_n_per_m: f64,
    /// `cs`, N s/m.
    pub damping_n_s_per_m: f64,
    /// `d`, m: how far the spring is compressed below its natural length at `t = 0`.
    pub precompression_m: f64,
    /// `z0`, m: depth of the stepper's lowest point below the sand surface at `t = 0`.
    pub initial_sinkage_m: f64,
    /// `w`, m.
    pub stepper_width_m: f64,
    /// `h0`, m.
    pub stepper_height_m: f64,
    /// `b`, m (listed in Table 1, unused by the lumped model).
    pub stepper_thickness_m: f64,
    /// `zeta`, RFT scaling factor of the medium (N/cm^3 per unit of the generic `alpha`).
    pub zeta: f64,
    /// `phi`, deg: the paper's slope angle; 90 = horizontal plate, attack angle
    /// `beta = 90 deg - phi` (paper Eq. 7).
    pub slope_deg: f64,
    /// RFT Fourier coefficients (paper Eq. 6; Li et al. 2013).
    pub coefficients: Coefficients,
}

impl Default for HopperParams {
    fn default() -> Self {
        HopperParams::table1()
    }
}

impl HopperParams {
    /// Table 1 of the paper as constants (slope 90 deg, generic coefficients). [`Self::table1`]
    /// parses the shipped CSV instead; the two agree (tested).
    pub const TABLE1_DOCUMENTED: HopperParams = HopperParams {
        g_m_per_s2: 9.81,
        body_mass_kg: 0.074,
        stepper_mass_kg: 0.016,
        spring_stiffness_n_per_m: 1025.0,
        damping_n_s_per_m: 0.87,
        precompression_m: 0.037,
        initial_sinkage_m: 0.001,
        stepper_width_m: 0.08,
        stepper_height_m: 0.06,
        stepper_thickness_m: 0.004,
        zeta: 2.0,
        slope_deg: 90.0,
        coefficients: Coefficients::GENERIC,
    };

    /// The paper's Table 1, parsed from the shipped `scenes/data/sakamoto_table1_parameters.csv`
    /// (slope 90 deg, generic coefficients).
    ///
    /// The file is embedded at compile time and a unit test checks that it parses to
    /// [`Self::TABLE1_DOCUMENTED`]; should it ever fail to parse, that constant is returned.
    pub fn table1() -> HopperParams {
        match HopperParams::from_csv_str(TABLE1_CSV) {
            Ok(p) => p,
            Err(e) => {
                debug_assert!(false, "embedded Table 1 does not parse: {e}");
                HopperParams::TABLE1_DOCUMENTED
            }
        }
    }

    /// The same parameters with another slope angle `phi` (deg).
    pub fn with_slope_deg(mut self, slope_deg: f64) -> Result<HopperParams, ParamError> {
        self.set_key(ParamKey::Slope, slope_deg)?;
        Ok(self)
    }

    /// Current value of a parameter.
    pub fn get_key(&self, key: ParamKey) -> f64 {
        match key {
            ParamKey::Gravity => self.g_m_per_s2,
            ParamKey::BodyMass => self.body_mass_kg,
            ParamKey::StepperMass => self.stepper_mass_kg,
            ParamKey::SpringStiffness => self.spring_stiffness_n_per_m,
            ParamKey::Damping => self.damping_n_s_per_m,
            ParamKey::Precompression => self.precompression_m,
            ParamKey::InitialSinkage => self.initial_sinkage_m,
            ParamKey::StepperWidth => self.stepper_width_m,
            ParamKey::StepperHeight => self.stepper_height_m,
            ParamKey::StepperThickness => self.stepper_thickness_m,
            ParamKey::Zeta => self.zeta,
            ParamKey::Slope => self.slope_deg,
        }
    }

    fn field_mut(&mut self, key: ParamKey) -> &mut f64 {
        match key {
            ParamKey::Gravity => &mut self.g_m_per_s2,
            ParamKey::BodyMass => &mut self.body_mass_kg,
            ParamKey::StepperMass => &mut self.stepper_mass_kg,
            ParamKey::SpringStiffness => &mut self.spring_stiffness_n_per_m,
            ParamKey::Damping => &mut self.damping_n_s_per_m,
            ParamKey::Precompression => &mut self.precompression_m,
            ParamKey::InitialSinkage => &mut self.initial_sinkage_m,
            ParamKey::StepperWidth => &mut self.stepper_width_m,
            ParamKey::StepperHeight => &mut self.stepper_height_m,
            ParamKey::StepperThickness => &mut self.stepper_thickness_m,
            ParamKey::Zeta => &mut self.zeta,
            ParamKey::Slope => &mut self.slope_deg,
        }
    }

    /// Set a parameter after validating the value; on error `self` is unchanged.
    pub fn set_key(&mut self, key: ParamKey, value: f64) -> Result<(), ParamError> {
        let rule = key.rule();
        if !rule.check(value) {
            return Err(ParamError::InvalidValue {
                key: key.csv_name(),
                value,
                rule: rule.text(),
            });
        }
        *self.field_mut(key) = value;
        Ok(())
    }

    /// Set a parameter by name: the CSV `name` column (`spring_stiffness`, `zeta`,
    /// `initial_spring_compression`, ...), the paper's symbol (`ks`, `Mb`, `d`, `z0`, `w`, `h0`,
    /// `zeta`, `phi`, `cs`, `g`, `mj`, `b`), or the field name (`slope_deg`, ...).
    ///
    /// Validation: every value finite and in its range (`g` in (0, 1000] m/s^2, masses in
    /// [1e-4, 1000] kg, `ks` in (0, 1e7] N/m, `cs` in [0, 1e4] N s/m, `d` in [0, 1] m, `z0` in
    /// [0, 10] m, `w` and `h0` in (0, 10] m, `b` in [0, 1] m, `zeta` in [0, 1e6], slope in
    /// [0, 90] deg; the message names the range).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let key = ParamKey::parse(name).ok_or_else(|| ParamError::UnknownKey {
            key: name.to_string(),
            allowed: ParamKey::allowed_keys(),
        })?;
        self.set_key(key, value)
    }

    /// Check every field (the same rules as [`Self::set`]) and the RFT coefficients.
    pub fn validate(&self) -> Result<(), ParamError> {
        for key in ParamKey::ALL {
            let v = self.get_key(key);
            let rule = key.rule();
            if !rule.check(v) {
                return Err(ParamError::InvalidValue {
                    key: key.csv_name(),
                    value: v,
                    rule: rule.text(),
                });
            }
        }
        let speed =
            self.precompression_m * (self.spring_stiffness_n_per_m / self.body_mass_kg).sqrt();
        if speed > MAX_LAUNCH_SPEED_M_PER_S {
            return Err(ParamError::LaunchTooFast {
                ks: self.spring_stiffness_n_per_m,
                d: self.precompression_m,
                mb: self.body_mass_kg,
                speed,
            });
        }
        let rate = self.damping_n_s_per_m * (1.0 / self.body_mass_kg + 1.0 / self.stepper_mass_kg);
        if rate > MAX_DAMPING_RATE_PER_S {
            return Err(ParamError::DampingTooStiff {
                cs: self.damping_n_s_per_m,
                mb: self.body_mass_kg,
                mj: self.stepper_mass_kg,
                rate,
            });
        }
        if let Some(index) = self
            .coefficients
            .to_array()
            .iter()
            .position(|c| !c.is_finite())
        {
            return Err(ParamError::NonFiniteCoefficient { index });
        }
        Ok(())
    }

    /// Parse the Table 1 CSV format: lines starting with `#` are comments, blank lines are
    /// skipped, the header is `name,symbol,value,unit`, then one parameter per line.
    ///
    /// A row is recognised by its `name` or, failing that, its `symbol`; if both are known
    /// they must name the same parameter. The unit must be the SI unit of [`ParamKey::unit`]
    /// (an empty unit is accepted). Every Table 1 parameter is required; the slope `phi` is
    /// optional (default 90 deg, a horizontal plate). The coefficients are the generic set.
    pub fn from_csv_str(text: &str) -> Result<HopperParams, ParamError> {
        let mut p = HopperParams::TABLE1_DOCUMENTED;
        let mut seen = [false; ParamKey::ALL.len()];
        let mut header_seen = false;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let s = raw.trim();
            if s.is_empty() || s.starts_with('#') {
                continue;
            }
            let cols: Vec<&str> = s.split(',').map(str::trim).collect();
            if !header_seen {
                if cols != ["name", "symbol", "value", "unit"] {
                    return Err(ParamError::Csv {
                        line,
                        reason: format!("expected header `name,symbol,value,unit`, got `{s}`"),
                    });
                }
                header_seen = true;
                continue;
            }
            if cols.len() != 4 {
                return Err(ParamError::Csv {
                    line,
                    reason: format!("expected 4 columns, got {}", cols.len()),
                });
            }
            let by_name = ParamKey::parse(cols[0]);
            let by_symbol = ParamKey::parse(cols[1]);
            let key = match (by_name, by_symbol) {
                (Some(a), Some(b)) if a != b => {
                    return Err(ParamError::Csv {
                        line,
                        reason: format!(
                            "name `{}` and symbol `{}` denote different parameters",
                            cols[0], cols[1]
                        ),
                    });
                }
                (Some(a), _) | (None, Some(a)) => a,
                (None, None) => {
                    return Err(ParamError::UnknownKey {
                        key: cols[0].to_string(),
                        allowed: ParamKey::allowed_keys(),
                    });
                }
            };
            let value: f64 = cols[2].parse().map_err(|_| ParamError::Csv {
                line,
                reason: format!("value `{}` of `{}` is not a number", cols[2], cols[0]),
            })?;
            if !cols[3].is_empty() && cols[3] != key.unit() {
                return Err(ParamError::WrongUnit {
                    line,
                    key: key.csv_name(),
                    unit: cols[3].to_string(),
                    expected: key.unit(),
                });
            }
            let idx = ParamKey::ALL.iter().position(|k| *k == key).unwrap_or(0);
            if seen[idx] {
                return Err(ParamError::Duplicate {
                    line,
                    key: key.csv_name(),
                });
            }
            seen[idx] = true;
            p.set_key(key, value)?;
        }
        if !header_seen {
            return Err(ParamError::Csv {
                line: 0,
                reason: "no header `name,symbol,value,unit` found".to_string(),
            });
        }
        for (key, was_seen) in ParamKey::ALL.iter().zip(seen) {
            if !was_seen && *key != ParamKey::Slope {
                return Err(ParamError::Missing {
                    key: key.csv_name(),
                    symbol: key.symbol(),
                });
            }
        }
        Ok(p)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// The shipped CSV carries exactly the paper's Table 1 (values typed here from the paper).
    #[test]
    fn table1_from_shipped_csv_matches_paper() {
        let p = HopperParams::table1();
        assert_eq!(HopperParams::from_csv_str(TABLE1_CSV).unwrap(), p);
        assert_eq!(p, HopperParams::TABLE1_DOCUMENTED);
        assert_eq!(p.g_m_per_s2, 9.81);
        assert_eq!(p.body_mass_kg, 0.074);
        assert_eq!(p.stepper_mass_kg, 0.016);
        assert_eq!(p.spring_stiffness_n_per_m, 1025.0);
        assert_eq!(p.damping_n_s_per_m, 0.87);
        assert_eq!(p.precompression_m, 0.037);
        assert_eq!(p.initial_sinkage_m, 0.001);
        assert_eq!(p.stepper_width_m, 0.08);
        assert_eq!(p.stepper_height_m, 0.06);
        assert_eq!(p.stepper_thickness_m, 0.004);
        assert_eq!(p.zeta, 2.0);
        assert_eq!(p.slope_deg, 90.0);
        assert_eq!(p.coefficients, Coefficients::GENERIC);
        assert!(p.validate().is_ok());
        // The shipped file keeps its source comment.
        assert!(TABLE1_CSV.starts_with('#') && TABLE1_CSV.contains("Table 1"));
    }

    #[test]
    fn set_accepts_names_symbols_and_fields() {
        let mut p = HopperParams::table1();
        for (k, v) in [
            ("spring_stiffness", 1200.0),
            ("ks", 1300.0),
            ("spring_stiffness_n_per_m", 1400.0),
        ] {
            p.set(k, v).unwrap();
            assert_eq!(p.spring_stiffness_n_per_m, v);
        }
        p.set("Mb", 0.1).unwrap();
        assert_eq!(p.body_mass_kg, 0.1);
        p.set("initial_spring_compression", 0.02).unwrap();
        p.set("z0", 0.003).unwrap();
        p.set("phi", 45.0).unwrap();
        assert_eq!(p.slope_deg, 45.0);
        p.set("slope_deg", 60.0).unwrap();
        p.set("zeta", 0.0).unwrap();
        for k in ["cs", "g", "mj", "b", "w", "h0", "d"] {
            p.set(k, 0.5).unwrap();
        }
        assert_eq!(p.precompression_m, 0.5);
        assert_eq!(p.initial_sinkage_m, 0.003);
        assert_eq!(p.zeta, 0.0);
    }

    #[test]
    fn set_rejects_unknown_and_invalid() {
        let mut p = HopperParams::table1();
        let e = p.set("spring", 1.0).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("`spring`") && msg.contains("ks") && msg.contains("zeta"));
        assert!(msg.contains("zeta|scaling_factor,") && !msg.contains("zeta|scaling_factor|zeta"));
        for (k, v) in [
            ("ks", 0.0),
            ("Mb", -1.0),
            ("mj", f64::NAN),
            ("w", 0.0),
            ("h0", f64::INFINITY),
            ("cs", -0.1),
            ("d", -1e-3),
            ("z0", -1e-3),
            ("zeta", -1.0),
            ("phi", 91.0),
            ("phi", -1.0),
            ("g", 0.0),
            // Beyond the ranges: the 3-D limits (gravity 1000 m/s^2, depth 10 m) and what the
            // integrator resolves.
            ("zeta", 1e308),
            ("mj", 1e-12),
            ("d", 1e6),
            ("g", 1001.0),
            ("z0", 10.5),
            ("ks", 1e8),
        ] {
            let before = p;
            assert!(
                matches!(p.set(k, v), Err(ParamError::InvalidValue { .. })),
                "{k}={v}"
            );
            assert_eq!(p, before);
        }
    }

    /// `d sqrt(ks / Mb)` bounds the body's launch speed (all of `ks d^2 / 2` in the body):
    /// Table 1 launches at most 0.037 sqrt(1025 / 0.074) = 4.35 m/s; 1 m of a 1e7 N/m spring
    /// would launch 0.074 kg at 1.16e4 m/s, beyond the 3-D run's 300 m/s.
    #[test]
    fn a_spring_that_would_launch_beyond_the_runs_speed_is_refused() {
        let mut p = HopperParams::table1();
        assert!(p.validate().is_ok());
        p.set("ks", 1e7).unwrap();
        p.set("d", 1.0).unwrap();
        let e = p.validate().unwrap_err();
        assert!(matches!(e, ParamError::LaunchTooFast { .. }), "{e}");
        let want = (1e7_f64 / 0.074).sqrt();
        match e {
            ParamError::LaunchTooFast { speed, .. } => assert!((speed - want).abs() < 1e-9 * want),
            _ => unreachable!(),
        }
    }

    /// The damper's rate `cs (1/Mb + 1/mj)`: Table 1's 0.87 (1/0.074 + 1/0.016) = 66.1 1/s;
    /// 1000 N s/m on a 0.1 g stepper is 1e7 1/s, beyond what the integrator resolves.
    #[test]
    fn a_damper_too_fast_for_the_integrator_is_refused() {
        let mut p = HopperParams::table1();
        p.set("cs", 1000.0).unwrap();
        assert!(p.validate().is_ok());
        p.set("mj", 1e-4).unwrap();
        match p.validate().unwrap_err() {
            ParamError::DampingTooStiff { rate, .. } => {
                let want = 1000.0 * (1.0 / 0.074 + 1.0 / 1e-4);
                assert!((rate - want).abs() < 1e-9 * want);
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn csv_errors_are_specific() {
        let good = TABLE1_CSV;
        let missing: String = good
            .lines()
            .filter(|l| !l.starts_with("spring_stiffness"))
            .collect::<Vec<_>>()
            .join("\n");
        assert!(matches!(
            HopperParams::from_csv_str(&missing),
            Err(ParamError::Missing { symbol: "ks", .. })
        ));
        let dup = format!("{good}\nks_again,ks,1,N/m\n");
        assert!(matches!(
            HopperParams::from_csv_str(&dup),
            Err(ParamError::Duplicate { .. })
        ));
        let unit = good.replace("0.037,m", "37,mm");
        assert!(matches!(
            HopperParams::from_csv_str(&unit),
            Err(ParamError::WrongUnit { .. })
        ));
        let bad = good.replace("1025", "abc");
        assert!(matches!(
            HopperParams::from_csv_str(&bad),
            Err(ParamError::Csv { .. })
        ));
        let with_slope = format!("{good}\nstepper_angle,phi,45,deg\n");
        assert_eq!(
            HopperParams::from_csv_str(&with_slope).unwrap().slope_deg,
            45.0
        );
    }
}
