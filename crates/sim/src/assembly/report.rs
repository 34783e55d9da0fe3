//! What a general run reports: each body and joint at the end (`bodies`, `joints` of the
//! summary), the energy books, the history rows, and the files `--out` writes.

use crate::SimError;
use serde::Serialize;
use std::collections::BTreeMap;

/// One body at the end of a run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BodyReport {
    /// Origin of the body frame, m.
    pub position_m: [f64; 3],
    /// Rotation `[x, y, z, w]`.
    pub rotation_quat: [f64; 4],
    /// Velocity of the centre of mass, m/s.
    pub velocity_m_per_s: [f64; 3],
    /// Highest rise of the centre of mass above its start, m (>= 0).
    pub max_rise_m: f64,
    /// Deepest any point of the body went below the surface, m (0: never in the sand).
    pub max_sinkage_m: f64,
    /// Time average of the sand's force over the run, N.
    pub mean_sand_force_n: [f64; 3],
    /// Time average of the sand's torque about the centre of mass, N m.
    pub mean_sand_torque_n_m: [f64; 3],
}

/// One joint at the end of a run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct JointReport {
    /// Along (m) or about (rad, unwrapped) the axis, from 0 at t = 0.
    pub position: f64,
    /// Child relative to parent, m/s or rad/s.
    pub velocity: f64,
    /// Largest force the joint carried (its constraint's linear part, N).
    pub peak_force: f64,
}

/// The general world's energy books, J (module docs).
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct GeneralBooks {
    pub kinetic0_j: f64,
    pub kinetic_j: f64,
    /// Gravitational energy now minus at t = 0.
    pub potential_j: f64,
    /// Work of the sand on every sand body (<= 0 for a resistive law).
    pub sand_work_j: f64,
    /// Net work of the drives on the bodies.
    pub drive_work_j: f64,
    /// The drives' positive work (energy put in).
    pub drive_in_j: f64,
    /// Net work of the kinematic bodies on the dynamic ones through their joints.
    pub kinematic_work_j: f64,
    /// The kinematic bodies' positive work (energy put in).
    pub kinematic_in_j: f64,
    /// Net work of the joints' springs and dampers.
    pub spring_work_j: f64,
    /// Energy the springs hold now minus at t = 0.
    pub spring_stored_j: f64,
    /// Dissipated by the joints' dampers: `-spring_work_j - spring_stored_j`.
    pub damper_j: f64,
    /// Energy put in (module docs).
    pub energy_in_j: f64,
    pub residual_j: f64,
}

/// The summary of a general run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GeneralSummary {
    pub scene: String,
    pub law: String,
    pub end_time_s: f64,
    pub steps: u64,
    /// `time` or `settle`.
    pub stop_reason: String,
    /// The run reached its stop rule (a run that goes numerically wrong is an error instead).
    pub complete: bool,
    pub bodies: BTreeMap<String, BodyReport>,
    pub joints: BTreeMap<String, JointReport>,
    pub energy: GeneralBooks,
    /// A hopper mechanism's hop (a joint with `lock_at_rest`): the hopper scenes' summary.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hop: Option<Box<crate::run::Summary>>,
    /// The walking summary's keys, with `[locomotion]`.
    #[serde(flatten)]
    pub locomotion: Option<super::locomotion::LocomotionReport>,
}

/// One row of the history: the column names are [`GeneralRun::columns`].
pub type GeneralRow = Vec<f64>;

/// A general run's result.
#[derive(Debug, Clone)]
pub struct GeneralResult {
    pub summary: GeneralSummary,
    pub columns: Vec<String>,
    pub rows: Vec<GeneralRow>,
}

/// The history as CSV text (round-trip exact numbers).
pub fn history_csv(columns: &[String], rows: &[GeneralRow]) -> String {
    let mut s = columns.join(",");
    s.push('\n');
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Write `history.csv` and `summary.json` of a general run into `dir` (atomically).
pub fn write_general(dir: &std::path::Path, result: &GeneralResult) -> Result<(), SimError> {
    let json = serde_json::to_string_pretty(&result.summary).map_err(|e| SimError::Output {
        path: dir.join("summary.json"),
        reason: e.to_string(),
    })?;
    crate::output::write_atomic(
        &dir.join("history.csv"),
        history_csv(&result.columns, &result.rows).as_bytes(),
    )?;
    crate::output::write_atomic(&dir.join("summary.json"), json.as_bytes())
}
