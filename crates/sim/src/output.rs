//! Outputs written atomically: to a temporary file in the same directory, then renamed, so a
//! killed run never leaves a truncated CSV or JSON behind.
//!
//! The temporary file is a hidden dot-file next to the target, `.NAME.tmp-PID-N` (PID of the
//! writing process, N a counter within it). It is removed on any error; only a process killed
//! between creating and renaming it can leave one behind, and nothing reads such files.
//!
//! [`write_run`] removes a stale `summary.json` first and writes it last: when `summary.json`
//! exists, the `history.csv` beside it is the one of the same run.

use crate::SimError;
use crate::run::{HistoryRow, Summary};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of one process (threads may write at the same time).
static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary name [`write_atomic`] uses for `path`: `.NAME.tmp-PID-N` in the same directory.
pub fn temp_path(path: &Path) -> PathBuf {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let n = TMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// Whether `name` is a temporary name of [`write_atomic`] (for cleaning up after a kill).
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

/// Write `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SimError> {
    let err = |reason: String| SimError::Output {
        path: path.to_path_buf(),
        reason,
    };
    if path.is_dir() {
        return Err(err("it is a directory".into()));
    }
    let tmp = temp_path(path);
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e.to_string()));
    }
    // Make the rename itself durable where directories can be synced (best effort).
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty())
        && let Ok(d) = std::fs::File::open(dir)
    {
        let _ = d.sync_all();
    }
    Ok(())
}

/// The CSV header of the time series.
pub const HISTORY_COLUMNS: &[&str] = &[
    "t_s",
    "dt_s",
    "body_x_m",
    "body_y_m",
    "body_z_m",
    "body_qx",
    "body_qy",
    "body_qz",
    "body_qw",
    "body_vx_m_per_s",
    "body_vy_m_per_s",
    "body_vz_m_per_s",
    "body_wx_rad_per_s",
    "body_wy_rad_per_s",
    "body_wz_rad_per_s",
    "stepper_x_m",
    "stepper_y_m",
    "stepper_z_m",
    "stepper_qx",
    "stepper_qy",
    "stepper_qz",
    "stepper_qw",
    "stepper_vx_m_per_s",
    "stepper_vy_m_per_s",
    "stepper_vz_m_per_s",
    "stepper_wx_rad_per_s",
    "stepper_wy_rad_per_s",
    "stepper_wz_rad_per_s",
    "stepper_depth_m",
    "sand_fx_n",
    "sand_fy_n",
    "sand_fz_n",
    "sand_tx_n_m",
    "sand_ty_n_m",
    "sand_tz_n_m",
    "body_sand_fz_n",
    "spring_deflection_m",
    "spring_j",
    "kinetic_j",
    "potential_j",
    "spring_now_j",
    "damper_j",
    "sand_work_j",
    "lock_loss_j",
    "residual_j",
];

/// The time series as CSV (shortest round-trip representation of every number).
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let mut s = HISTORY_COLUMNS.join(",");
    s.push('\n');
    for r in rows {
        let e = &r.energy;
        let mut vals: Vec<f64> = vec![r.t_s, r.dt_s];
        vals.extend(r.body_com_m);
        vals.extend(r.body_rotation_xyzw);
        vals.extend(r.body_velocity_m_per_s);
        vals.extend(r.body_angular_velocity_rad_per_s);
        vals.extend(r.stepper_com_m);
        vals.extend(r.stepper_rotation_xyzw);
        vals.extend(r.stepper_velocity_m_per_s);
        vals.extend(r.stepper_angular_velocity_rad_per_s);
        vals.push(r.stepper_depth_m);
        vals.extend(r.sand_force_n);
        vals.extend(r.sand_torque_n_m);
        vals.push(r.body_sand_force_n[2]);
        vals.push(r.spring_deflection_m);
        vals.extend([
            e.spring_j,
            e.kinetic_j,
            e.potential_j,
            e.spring_now_j,
            e.damper_j,
            e.sand_work_j,
            e.lock_loss_j,
            e.residual_j,
        ]);
        let line: Vec<String> = vals.iter().map(|v| format!("{v}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// Write `history.csv` and then `summary.json` into `dir` (created if missing), each atomically.
pub fn write_run(dir: &Path, summary: &Summary, rows: &[HistoryRow]) -> Result<(), SimError> {
    prepare_dir(dir)?;
    let summary_path = dir.join("summary.json");
    let json = serde_json::to_string_pretty(summary).map_err(|e| SimError::Output {
        path: summary_path.clone(),
        reason: e.to_string(),
    })?;
    // A summary from an earlier run must not sit beside this run's history.
    match std::fs::remove_file(&summary_path) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => {
            return Err(SimError::Output {
                path: summary_path,
                reason: e.to_string(),
            });
        }
    }
    write_atomic(&dir.join("history.csv"), history_csv(rows).as_bytes())?;
    write_atomic(&summary_path, format!("{json}\n").as_bytes())
}

/// Create the output directory `dir` (and its parents) if missing; refuse a path that exists
/// and is not a directory. Call it before a long run to fail early.
pub fn prepare_dir(dir: &Path) -> Result<(), SimError> {
    let err = |reason: String| SimError::Output {
        path: dir.to_path_buf(),
        reason,
    };
    if dir.exists() && !dir.is_dir() {
        return Err(err("it exists and is not a directory".into()));
    }
    std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))
}
