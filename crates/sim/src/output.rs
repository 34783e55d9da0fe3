//! Outputs written atomically: to a temporary file in the same directory, synced, then renamed
//! over the target (`tempfile::NamedTempFile::persist`), so a killed run never leaves a
//! truncated CSV or JSON behind. [`write_atomic`] is the workspace's one atomic write (the sweep
//! crate and the command line use it too).
//!
//! The temporary file is a hidden dot-file next to the target, `.NAME.tmp-XXXXXX` (random
//! letters, so threads and processes never collide). It is removed on any error; only a
//! process killed between creating and renaming it can leave one behind, and nothing reads such
//! files ([`is_temp_name`]). Its permissions are those of a new file (`0o666` less the umask),
//! not `tempfile`'s private `0o600`.
//!
//! [`write_run`] removes a stale `summary.json` first and writes it last: when `summary.json`
//! exists, the `history.csv` beside it is the one of the same run.

use crate::SimError;
use crate::history::HistoryRow;
use crate::run::Summary;
use std::io::Write;
use std::path::Path;

/// Whether `name` is a temporary name of [`write_atomic`] (for cleaning up after a kill).
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

/// Write `bytes` to `path` through a synced temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SimError> {
    let err = |reason: String| SimError::Output {
        path: path.to_path_buf(),
        reason,
    };
    if path.is_dir() {
        return Err(err("it is a directory".into()));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let prefix = format!(".{name}.tmp-");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).rand_bytes(6);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(|e| err(e.to_string()))?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.as_file().sync_all())
        .map_err(|e| err(e.to_string()))?;
    // On failure the temporary file is dropped, which removes it.
    tmp.persist(path).map_err(|e| err(e.error.to_string()))?;
    // Make the rename itself durable where directories can be synced (best effort).
    if let Ok(d) = std::fs::File::open(dir) {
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
        let line: Vec<String> = history_values(r).iter().map(|v| format!("{v}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// One row's values in the order of [`HISTORY_COLUMNS`] (a CSV line, a column of a table).
pub fn history_values(r: &HistoryRow) -> Vec<f64> {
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
    vals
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<String> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["a.csv"]);
        assert!(write_atomic(d.path(), b"x").is_err());
        assert!(write_atomic(&d.path().join("no/such/dir/a.csv"), b"x").is_err());
        assert!(is_temp_name(".a.csv.tmp-Ab3dE9"));
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
            let plain = d.path().join("plain");
            std::fs::File::create(&plain).unwrap();
            assert_eq!(mode(&p), mode(&plain), "the mode of a new file");
        }
    }
}
