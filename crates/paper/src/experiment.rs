//! The seed paper's experiment: measured vertical hop height against stepper angle (Sakamoto et
//! al., Table 2; ten trials per angle on silica sand, `zeta = 2.0`).
//!
//! | quantity | field | unit |
//! |---|---|---|
//! | stepper slope angle `phi` | [`Measurement::slope_deg`] | deg, 90 = horizontal plate |
//! | mean hop height | [`Measurement::mean_m`] | m |
//! | standard deviation | [`Measurement::sd_m`] | m |
//!
//! The CSV ships in `scenes/data/` and is embedded, so [`experiment_table2`] reads the very file
//! the scenes use.

use crate::params::ParamError;
use serde::{Deserialize, Serialize};

/// The shipped copy of the paper's Table 2 (`scenes/data/sakamoto_table2_hop_height.csv`).
pub const TABLE2_CSV: &str = include_str!("../../../scenes/data/sakamoto_table2_hop_height.csv");

/// One row of the paper's Table 2: measured hop height at one stepper angle (ten trials, silica
/// sand, `zeta = 2.0`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Stepper slope angle `phi`, deg (90 = horizontal).
    pub slope_deg: f64,
    /// Mean hop height, m.
    pub mean_m: f64,
    /// Standard deviation of the hop height, m.
    pub sd_m: f64,
}

/// Parse the Table 2 CSV format: `#` comments, header
/// `stepper_angle_deg,hop_height_mean_m,hop_height_sd_m`, then one row per angle.
pub fn parse_table2_csv(text: &str) -> Result<Vec<Measurement>, ParamError> {
    let mut out = Vec::new();
    let mut header_seen = false;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let s = raw.trim();
        if s.is_empty() || s.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = s.split(',').map(str::trim).collect();
        if !header_seen {
            if cols != ["stepper_angle_deg", "hop_height_mean_m", "hop_height_sd_m"] {
                return Err(ParamError::Csv {
                    line,
                    reason: format!(
                        "expected header `stepper_angle_deg,hop_height_mean_m,hop_height_sd_m`, got `{s}`"
                    ),
                });
            }
            header_seen = true;
            continue;
        }
        if cols.len() != 3 {
            return Err(ParamError::Csv {
                line,
                reason: format!("expected 3 columns, got {}", cols.len()),
            });
        }
        let mut v = [0.0; 3];
        for (slot, c) in v.iter_mut().zip(&cols) {
            *slot = c
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| ParamError::Csv {
                    line,
                    reason: format!("`{c}` is not a finite number"),
                })?;
        }
        out.push(Measurement {
            slope_deg: v[0],
            mean_m: v[1],
            sd_m: v[2],
        });
    }
    if !header_seen {
        return Err(ParamError::Csv {
            line: 0,
            reason: "no header found".to_string(),
        });
    }
    Ok(out)
}

/// The paper's Table 2 (measured hop height against stepper angle), parsed from the shipped
/// `scenes/data/sakamoto_table2_hop_height.csv`. A unit test checks that it parses to its seven
/// rows; should it ever fail to parse, the result is empty.
pub fn experiment_table2() -> Vec<Measurement> {
    match parse_table2_csv(TABLE2_CSV) {
        Ok(v) => v,
        Err(e) => {
            debug_assert!(false, "embedded Table 2 does not parse: {e}");
            Vec::new()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table2_from_shipped_csv_matches_paper() {
        let t = experiment_table2();
        let expected = [
            (90.0, 0.635, 0.0109),
            (75.0, 0.622, 0.0102),
            (60.0, 0.597, 0.00274),
            (45.0, 0.531, 0.00790),
            (30.0, 0.396, 0.00400),
            (25.0, 0.304, 0.00642),
            (20.0, 0.466, 0.00927),
        ];
        assert_eq!(t.len(), expected.len());
        for (m, (a, h, sd)) in t.iter().zip(expected) {
            assert_eq!((m.slope_deg, m.mean_m, m.sd_m), (a, h, sd));
        }
        assert!(TABLE2_CSV.contains("Table 2"));
    }
}
