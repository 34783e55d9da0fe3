//! The measurements: a CSV file (lines starting with `#` are comments, the first other line
//! names the columns) with a match column (the scene value of each row, e.g.
//! `stepper_angle_deg`), a measured column (`hop_height_mean_m`) and, for weighted fits, a
//! standard-deviation column (`hop_height_sd_m`).
//!
//! The default is the seed paper's Table 2, shipped as
//! `scenes/data/sakamoto_table2_hop_height.csv`.

use crate::error::FitError;
use std::path::{Path, PathBuf};

/// The default data file, relative to the scene's directory.
pub const DEFAULT_DATA: &str = "data/sakamoto_table2_hop_height.csv";
/// Default `--match COLUMN=KEY`.
pub const DEFAULT_MATCH: (&str, &str) = ("stepper_angle_deg", "stepper.slope_deg");
/// Default `--measure COLUMN=METRIC`.
pub const DEFAULT_MEASURE: (&str, &str) = ("hop_height_mean_m", "max_body_rise_m");
/// Default `--sd COLUMN`.
pub const DEFAULT_SD: &str = "hop_height_sd_m";

/// One measured row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The match column's text: the value given to the matched scene key.
    pub label: String,
    /// The same as a number, when it is one (for plots and `--exclude 20` = `20.0`).
    pub x: Option<f64>,
    /// The measured value (the measured column), in its unit (m for hop heights).
    pub measured: f64,
    /// Its standard deviation (weighted fits only).
    pub sd: Option<f64>,
    /// Whether the fit uses the row (`false`: excluded with `--exclude`).
    pub used: bool,
}

/// Which columns a data file is read through.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    pub match_column: String,
    pub measure_column: String,
    /// `None`: unweighted (the column is not read).
    pub sd_column: Option<String>,
}

/// Read the rows of `path` through `columns`; rows whose match value is in `exclude` are kept
/// with `used = false`. Every excluded value must match a row, and at least one row must stay
/// used.
pub fn read_rows(path: &Path, columns: &Columns, exclude: &[String]) -> Result<Vec<Row>, FitError> {
    let bad = |reason: String| FitError::Data {
        path: path.to_path_buf(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| bad(format!("no header line: {e}")))?
        .clone();
    // A name given twice leaves it unclear which column is meant.
    for (k, h) in headers.iter().enumerate() {
        if headers.iter().take(k).any(|g| g == h) {
            return Err(bad(format!(
                "the column `{h}` is named twice in the header line; give every column its own name"
            )));
        }
    }
    let column = |flag: &str, name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            bad(format!(
                "{flag}: no column `{name}`; the columns are: {}",
                headers.iter().collect::<Vec<_>>().join(", ")
            ))
        })
    };
    let mc = column("--match", &columns.match_column)?;
    let vc = column("--measure", &columns.measure_column)?;
    let sc = match &columns.sd_column {
        Some(s) => Some(column("--sd (or --unweighted)", s)?),
        None => None,
    };
    let mut rows = Vec::new();
    for (k, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let line = rec.position().map_or(k + 2, |p| p.line() as usize);
        let cell = |c: usize| rec.get(c).unwrap_or("").to_string();
        let number = |c: usize, name: &str| {
            let t = cell(c);
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "line {line}: column `{name}` = `{t}` is not a finite number"
                    ))
                })
        };
        let label = cell(mc);
        if label.is_empty() {
            return Err(bad(format!(
                "line {line}: column `{}` is empty",
                columns.match_column
            )));
        }
        let measured = number(vc, &columns.measure_column)?;
        let sd = match (sc, &columns.sd_column) {
            (Some(c), Some(name)) => {
                let s = number(c, name)?;
                if s <= 0.0 {
                    return Err(bad(format!(
                        "line {line}: column `{name}` = {s}: a weight 1/sd^2 needs sd > 0 (or use --unweighted)"
                    )));
                }
                Some(s)
            }
            _ => None,
        };
        rows.push(Row {
            x: label.parse::<f64>().ok().filter(|v| v.is_finite()),
            label,
            measured,
            sd,
            used: true,
        });
    }
    if rows.is_empty() {
        return Err(bad("no data rows".into()));
    }
    for e in exclude {
        let hits: Vec<&mut Row> = rows.iter_mut().filter(|r| same_value(r, e)).collect();
        if hits.is_empty() {
            return Err(FitError::flag(
                "--exclude",
                e,
                format!(
                    "no row has {} = {e} (values: {})",
                    columns.match_column,
                    rows.iter()
                        .map(|r| r.label.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        for r in hits {
            r.used = false;
        }
    }
    if !rows.iter().any(|r| r.used) {
        return Err(FitError::flag(
            "--exclude",
            &exclude.join(","),
            "no rows are left to fit",
        ));
    }
    Ok(rows)
}

/// Whether a row's match value is `value` (as numbers when both are, else as text).
fn same_value(r: &Row, value: &str) -> bool {
    match (r.x, value.trim().parse::<f64>()) {
        (Some(x), Ok(v)) => x == v,
        _ => r.label == value.trim(),
    }
}

/// The data file: `given`, or [`DEFAULT_DATA`] beside the scene.
pub fn data_path(scene: &Path, given: Option<&Path>) -> PathBuf {
    match given {
        Some(p) => p.to_path_buf(),
        None => scene
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
            .join(DEFAULT_DATA),
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    fn table2() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes/data/sakamoto_table2_hop_height.csv")
    }

    fn cols(sd: bool) -> Columns {
        Columns {
            match_column: DEFAULT_MATCH.0.into(),
            measure_column: DEFAULT_MEASURE.0.into(),
            sd_column: sd.then(|| DEFAULT_SD.into()),
        }
    }

    #[test]
    fn reads_table2_and_excludes_by_number() {
        let rows = read_rows(&table2(), &cols(true), &["20.0".into()]).unwrap();
        assert_eq!(rows.len(), 7);
        assert_eq!(rows[0].label, "90");
        assert_eq!(rows[0].measured, 0.635);
        assert_eq!(rows[0].sd, Some(0.0109));
        assert!(rows[..6].iter().all(|r| r.used));
        assert!(!rows[6].used && rows[6].x == Some(20.0));
        let un = read_rows(&table2(), &cols(false), &[]).unwrap();
        assert!(un.iter().all(|r| r.sd.is_none() && r.used));
    }

    #[test]
    fn bad_data_names_the_column_or_value() {
        let mut c = cols(true);
        c.measure_column = "nope".into();
        let e = read_rows(&table2(), &c, &[]).unwrap_err().to_string();
        assert!(e.contains("--measure") && e.contains("`nope`"), "{e}");
        let e = read_rows(&table2(), &cols(true), &["33".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--exclude") && e.contains("33"), "{e}");
        let all: Vec<String> = ["90", "75", "60", "45", "30", "25", "20"]
            .map(String::from)
            .to_vec();
        let e = read_rows(&table2(), &cols(true), &all)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no rows are left"), "{e}");
        let e = read_rows(Path::new("/nonexistent.csv"), &cols(true), &[]).unwrap_err();
        assert!(e.is_input() && e.to_string().contains("--data"));
    }

    /// A column named twice is refused, naming the file and the column, whether or not the
    /// fit reads it (the first copy would otherwise be taken silently).
    #[test]
    fn a_column_named_twice_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("twice.csv");
        for header in [
            "stepper_angle_deg,hop_height_mean_m,hop_height_sd_m,hop_height_mean_m",
            "stepper_angle_deg,hop_height_mean_m,hop_height_sd_m, note,note",
        ] {
            std::fs::write(&path, format!("# c\n{header}\n90,0.6,0.01,0.7\n")).unwrap();
            let e = read_rows(&path, &cols(true), &[]).unwrap_err();
            let text = e.to_string();
            assert!(e.is_input(), "{text}");
            assert!(text.contains("twice.csv"), "{text}");
            let twice = header.rsplit(',').next().unwrap().trim();
            assert!(
                text.contains(&format!("`{twice}` is named twice")),
                "{text}"
            );
        }
    }
}
