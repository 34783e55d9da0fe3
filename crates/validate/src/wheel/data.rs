//! The smooth-wheel trials (`validation/wheel/cmu_wheel_smooth.csv`, from
//! robomechanics/3d-terramechanics, MIT): one row per trial, means over its steady window.
//!
//! Frames and signs, checked against the source's processing code
//! (`raw-data-processing/plot_all_raw_data.m`, `read_ft_speed_data.m`,
//! `terramechanics/average_data_to_model.m`): the force sensor turns with the wheel, so the
//! forces are in the wheel's frame: `drawbar = -Fy` along the wheel's heading (the model's
//! "Fx, along wheel's x axis (forward)"), `side = -Fx` along its axle, `load = -Fz`; at a
//! slip angle of 90 deg and slip -1 (the wheel dragged sideways, not turning) the side force
//! is the large one (-53 N) and the drawbar small (-7 N), which only the wheel's frame gives.
//! The slip is `(Vry - Vx) / max(Vry, Vx)` with `Vx` the carriage's speed (not its component
//! along the heading). The side force is negative at every positive slip angle: it resists the
//! wheel's sideways slip, which the testbed's convention (heading turned towards `-y`, axle
//! `(sin a, cos a, 0)`) also makes negative.

use crate::error::ValidateError;
use std::path::Path;

/// One trial, SI.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Trial {
    /// Row number in the file (1-based, data rows only).
    pub row: usize,
    pub slip_angle_deg: f64,
    pub carriage_speed_m_per_s: f64,
    pub slip: f64,
    pub sinkage_m: f64,
    pub drawbar_n: f64,
    pub side_force_n: f64,
    pub load_n: f64,
}

const COLUMNS: [&str; 14] = [
    "wheel",
    "trial",
    "slip_angle_deg",
    "rim_speed_mm_per_s",
    "carriage_speed_mm_per_s",
    "slip",
    "sinkage_mm",
    "sinkage_std_mm",
    "drawbar_n",
    "drawbar_std_n",
    "side_force_n",
    "side_force_std_n",
    "load_n",
    "load_std_n",
];

/// Read the trials (`#` lines are comments, the first other line the header).
pub fn read_trials(path: &Path) -> Result<Vec<Trial>, ValidateError> {
    let bad = |reason: String| ValidateError::Data {
        path: path.to_path_buf(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| bad("no header".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != COLUMNS {
        return Err(bad(format!(
            "header `{header}`; expected the columns {}",
            COLUMNS.join(",")
        )));
    }
    let mut out = Vec::new();
    for (row, (ln, line)) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != COLUMNS.len() {
            return Err(bad(format!(
                "line {}: {} cells, expected {}",
                ln + 1,
                cells.len(),
                COLUMNS.len()
            )));
        }
        let num = |k: usize| -> Result<f64, ValidateError> {
            cells[k]
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "line {}: `{}` = `{}` is not a number",
                        ln + 1,
                        COLUMNS[k],
                        cells[k]
                    ))
                })
        };
        out.push(Trial {
            row: row + 1,
            slip_angle_deg: num(2)?,
            carriage_speed_m_per_s: num(4)? * 1e-3,
            slip: num(5)?.clamp(-1.0, 1.0),
            sinkage_m: num(6)? * 1e-3,
            drawbar_n: num(8)?,
            side_force_n: num(10)?,
            load_n: num(12)?,
        });
    }
    if out.is_empty() {
        return Err(bad("no trials".into()));
    }
    Ok(out)
}
