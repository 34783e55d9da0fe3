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
use crate::cells::{Cell, fields_of};
use crate::history::HistoryRow;
use crate::run::Summary;
use serde::Serialize;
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

/// One line of `history.csv`: [`HistoryRow`] flattened into scalar columns. The field names are
/// the CSV header (taken from the derived `Serialize` by [`crate::cells::fields_of`]), so the
/// columns are listed once, here. Signs and units as on [`HistoryRow`].
#[derive(Debug, Clone, Default, Serialize)]
pub struct HistoryCsvRow {
    pub t_s: f64,
    pub dt_s: f64,
    pub body_x_m: f64,
    pub body_y_m: f64,
    pub body_z_m: f64,
    pub body_qx: f64,
    pub body_qy: f64,
    pub body_qz: f64,
    pub body_qw: f64,
    pub body_vx_m_per_s: f64,
    pub body_vy_m_per_s: f64,
    pub body_vz_m_per_s: f64,
    pub body_wx_rad_per_s: f64,
    pub body_wy_rad_per_s: f64,
    pub body_wz_rad_per_s: f64,
    pub stepper_x_m: f64,
    pub stepper_y_m: f64,
    pub stepper_z_m: f64,
    pub stepper_qx: f64,
    pub stepper_qy: f64,
    pub stepper_qz: f64,
    pub stepper_qw: f64,
    pub stepper_vx_m_per_s: f64,
    pub stepper_vy_m_per_s: f64,
    pub stepper_vz_m_per_s: f64,
    pub stepper_wx_rad_per_s: f64,
    pub stepper_wy_rad_per_s: f64,
    pub stepper_wz_rad_per_s: f64,
    pub stepper_depth_m: f64,
    pub sand_fx_n: f64,
    pub sand_fy_n: f64,
    pub sand_fz_n: f64,
    pub sand_tx_n_m: f64,
    pub sand_ty_n_m: f64,
    pub sand_tz_n_m: f64,
    pub body_sand_fz_n: f64,
    pub spring_deflection_m: f64,
    pub spring_j: f64,
    pub kinetic_j: f64,
    pub potential_j: f64,
    pub spring_now_j: f64,
    pub damper_j: f64,
    pub sand_work_j: f64,
    pub lock_loss_j: f64,
    pub residual_j: f64,
}

impl From<&HistoryRow> for HistoryCsvRow {
    fn from(r: &HistoryRow) -> Self {
        let [body_x_m, body_y_m, body_z_m] = r.body_com_m;
        let [body_qx, body_qy, body_qz, body_qw] = r.body_rotation_xyzw;
        let [body_vx_m_per_s, body_vy_m_per_s, body_vz_m_per_s] = r.body_velocity_m_per_s;
        let [body_wx_rad_per_s, body_wy_rad_per_s, body_wz_rad_per_s] =
            r.body_angular_velocity_rad_per_s;
        let [stepper_x_m, stepper_y_m, stepper_z_m] = r.stepper_com_m;
        let [stepper_qx, stepper_qy, stepper_qz, stepper_qw] = r.stepper_rotation_xyzw;
        let [stepper_vx_m_per_s, stepper_vy_m_per_s, stepper_vz_m_per_s] =
            r.stepper_velocity_m_per_s;
        let [
            stepper_wx_rad_per_s,
            stepper_wy_rad_per_s,
            stepper_wz_rad_per_s,
        ] = r.stepper_angular_velocity_rad_per_s;
        let [sand_fx_n, sand_fy_n, sand_fz_n] = r.sand_force_n;
        let [sand_tx_n_m, sand_ty_n_m, sand_tz_n_m] = r.sand_torque_n_m;
        let e = &r.energy;
        Self {
            t_s: r.t_s,
            dt_s: r.dt_s,
            body_x_m,
            body_y_m,
            body_z_m,
            body_qx,
            body_qy,
            body_qz,
            body_qw,
            body_vx_m_per_s,
            body_vy_m_per_s,
            body_vz_m_per_s,
            body_wx_rad_per_s,
            body_wy_rad_per_s,
            body_wz_rad_per_s,
            stepper_x_m,
            stepper_y_m,
            stepper_z_m,
            stepper_qx,
            stepper_qy,
            stepper_qz,
            stepper_qw,
            stepper_vx_m_per_s,
            stepper_vy_m_per_s,
            stepper_vz_m_per_s,
            stepper_wx_rad_per_s,
            stepper_wy_rad_per_s,
            stepper_wz_rad_per_s,
            stepper_depth_m: r.stepper_depth_m,
            sand_fx_n,
            sand_fy_n,
            sand_fz_n,
            sand_tx_n_m,
            sand_ty_n_m,
            sand_tz_n_m,
            body_sand_fz_n: r.body_sand_force_n[2],
            spring_deflection_m: r.spring_deflection_m,
            spring_j: e.spring_j,
            kinetic_j: e.kinetic_j,
            potential_j: e.potential_j,
            spring_now_j: e.spring_now_j,
            damper_j: e.damper_j,
            sand_work_j: e.sand_work_j,
            lock_loss_j: e.lock_loss_j,
            residual_j: e.residual_j,
        }
    }
}

/// The CSV header of the time series: the fields of [`HistoryCsvRow`], in order.
pub fn history_columns() -> Vec<&'static str> {
    csv_fields(&HistoryCsvRow::default())
        .into_iter()
        .map(|(name, _)| name)
        .collect()
}

fn csv_fields(row: &HistoryCsvRow) -> Vec<(&'static str, Cell)> {
    // A struct of plain `f64` fields always serializes into cells.
    fields_of(row).unwrap_or_default()
}

/// The time series as CSV (shortest round-trip representation of every number).
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let mut s = history_columns().join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = csv_fields(&HistoryCsvRow::from(r))
            .into_iter()
            .map(|(_, cell)| match cell {
                Cell::Number(v) => format!("{v}"),
                Cell::Missing => String::new(),
                Cell::Bool(b) => b.to_string(),
                Cell::Text(t) => t,
            })
            .collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// One row's values in the order of [`history_columns`] (a column of a table). Every field of
/// [`HistoryCsvRow`] is an `f64`.
pub fn history_values(r: &HistoryRow) -> Vec<f64> {
    csv_fields(&HistoryCsvRow::from(r))
        .into_iter()
        .map(|(_, cell)| match cell {
            Cell::Number(v) => v,
            _ => f64::NAN,
        })
        .collect()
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
    fn history_header_is_the_row_fields_and_rows_line_up() {
        let cols = history_columns();
        assert_eq!(cols.len(), 45);
        assert_eq!(cols.first(), Some(&"t_s"));
        assert_eq!(cols.last(), Some(&"residual_j"));
        let mut row = HistoryRow {
            t_s: 1.5,
            dt_s: 1e-5,
            body_com_m: [1.0, 2.0, 3.0],
            body_rotation_xyzw: [0.0, 0.0, 0.0, 1.0],
            body_velocity_m_per_s: [0.0; 3],
            body_angular_velocity_rad_per_s: [0.0; 3],
            stepper_com_m: [4.0, 5.0, 6.0],
            stepper_rotation_xyzw: [0.0, 0.0, 0.0, 1.0],
            stepper_velocity_m_per_s: [0.0; 3],
            stepper_angular_velocity_rad_per_s: [0.0; 3],
            stepper_depth_m: -0.25,
            sand_force_n: [0.0; 3],
            sand_torque_n_m: [0.0; 3],
            body_sand_force_n: [7.0, 8.0, 9.0],
            spring_deflection_m: 0.0,
            energy: Default::default(),
        };
        row.energy.residual_j = 0.125;
        let csv = history_csv(&[row]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let values: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header, cols);
        let at = |name: &str| values[header.iter().position(|c| *c == name).unwrap()];
        assert_eq!(at("t_s"), "1.5");
        assert_eq!(at("body_z_m"), "3");
        assert_eq!(at("stepper_x_m"), "4");
        assert_eq!(at("stepper_depth_m"), "-0.25");
        assert_eq!(at("body_sand_fz_n"), "9");
        assert_eq!(at("residual_j"), "0.125");
    }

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
