//! The result files of a sweep, rewritten atomically from all known rows in case order.
//!
//! | file | layout |
//! |---|---|
//! | `results.csv` | header `case`, the varied keys, then [`Metrics::names`]; a row per case; numbers in Rust's shortest round-trip `{}` form (`0.30000000000000004`, `NaN`), missing numbers empty, cells quoted only when they hold a comma, a quote or a line break |
//! | `results.json` | `scene`, `varies`, `sets`, `total_cases` one per line, then `cases`, one object per line: `case`, the varied keys (a value that reads as a number or a boolean is one), the metrics, `error`; numbers in `{}` form, non-finite numbers `null` |
//!
//! Why not `csv`'s serde rows: it prints floats in exponent form (`1e-5`) where these files
//! have always had `{}` form (`0.00001`), and the varied columns differ from sweep to sweep;
//! the rows are written as cells through `csv` (quoting) instead.

use crate::cells::Cell;
use crate::error::{SweepError, from_sim};
use crate::json_layout::LayoutFormatter;
use crate::metrics::{CaseRow, Metrics};
use crate::plan::Manifest;
use sandhopper_sim::output::write_atomic;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use std::path::Path;

pub const RESULTS_CSV: &str = "results.csv";
pub const RESULTS_JSON: &str = "results.json";

fn cell_text(c: &Cell) -> String {
    match c {
        Cell::Number(x) => format!("{x}"),
        Cell::Missing => String::new(),
        Cell::Bool(b) => b.to_string(),
        Cell::Text(t) => t.clone(),
    }
}

/// `results.csv`: header `case`, the varied keys, [`Metrics::names`]; rows in the given order.
pub fn results_csv<'a>(keys: &[String], rows: impl IntoIterator<Item = &'a CaseRow>) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let header = std::iter::once("case")
        .chain(keys.iter().map(String::as_str))
        .chain(Metrics::names().iter().copied());
    // Writing into a Vec cannot fail.
    let _ = w.write_record(header);
    for r in rows {
        let metrics = r.metrics.cells();
        let cells = std::iter::once(r.index.to_string())
            .chain(r.values.iter().cloned())
            .chain(metrics.iter().map(|(_, c)| cell_text(c)));
        let _ = w.write_record(cells);
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// A varied value in `results.json`: a number if it reads as one, a boolean, else the text.
struct Scalar<'a>(&'a str);

impl Serialize for Scalar<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0.trim() {
            "true" => s.serialize_bool(true),
            "false" => s.serialize_bool(false),
            t => match t.parse::<f64>() {
                Ok(x) if x.is_finite() => s.serialize_f64(x),
                _ => s.serialize_str(self.0),
            },
        }
    }
}

#[derive(Serialize)]
struct VaryEntry<'a> {
    key: &'a str,
    spec: &'a str,
    values: Vec<Scalar<'a>>,
}

/// The varied keys of a case with their values, as entries of its object.
struct Varied<'a> {
    keys: &'a [String],
    values: &'a [String],
}

impl Serialize for Varied<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.keys.len()))?;
        for (k, v) in self.keys.iter().zip(self.values) {
            m.serialize_entry(k, &Scalar(v))?;
        }
        m.end()
    }
}

/// One case of `results.json`: `case`, the varied keys, the metrics, `error`.
#[derive(Serialize)]
struct CaseEntry<'a> {
    case: usize,
    #[serde(flatten)]
    varied: Varied<'a>,
    #[serde(flatten)]
    metrics: &'a Metrics,
    error: Option<&'a str>,
}

#[derive(Serialize)]
struct ResultsFile<'a> {
    scene: &'a str,
    varies: Vec<VaryEntry<'a>>,
    sets: &'a [String],
    total_cases: usize,
    cases: Vec<CaseEntry<'a>>,
}

/// `results.json`: scene, varies, sets and the rows (one object per line), numbers in `{}`
/// form.
pub fn results_json<'a>(
    manifest: &Manifest,
    rows: impl IntoIterator<Item = &'a CaseRow>,
) -> String {
    let keys: Vec<String> = manifest.varies.iter().map(|v| v.key.clone()).collect();
    let file = ResultsFile {
        scene: &manifest.scene,
        varies: manifest
            .varies
            .iter()
            .map(|v| VaryEntry {
                key: &v.key,
                spec: &v.spec,
                values: v.values.iter().map(|x| Scalar(x)).collect(),
            })
            .collect(),
        sets: &manifest.sets,
        total_cases: manifest.total_cases,
        cases: rows
            .into_iter()
            .map(|row| CaseEntry {
                case: row.index,
                varied: Varied {
                    keys: &keys,
                    values: &row.values,
                },
                metrics: &row.metrics,
                error: row.failure.as_ref().map(|f| f.message.as_str()),
            })
            .collect(),
    };
    let mut out = Vec::new();
    let mut ser =
        serde_json::Serializer::with_formatter(&mut out, LayoutFormatter::new(&["cases"]));
    // Strings, numbers and maps with string keys always serialize.
    let _ = file.serialize(&mut ser);
    out.push(b'\n');
    String::from_utf8(out).unwrap_or_default()
}

/// Rewrite `results.csv` and `results.json` in `dir` from `rows` (case order).
pub(crate) fn write_results(
    dir: &Path,
    manifest: &Manifest,
    rows: &[&CaseRow],
) -> Result<(), SweepError> {
    let keys: Vec<String> = manifest.varies.iter().map(|v| v.key.clone()).collect();
    write_atomic(
        &dir.join(RESULTS_CSV),
        results_csv(&keys, rows.iter().copied()).as_bytes(),
    )
    .map_err(from_sim)?;
    write_atomic(
        &dir.join(RESULTS_JSON),
        results_json(manifest, rows.iter().copied()).as_bytes(),
    )
    .map_err(from_sim)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::metrics::{Failure, FailureKind};
    use crate::plan::{SweepPlan, parse_vary};
    use std::path::PathBuf;

    fn row(index: usize) -> CaseRow {
        let mut r = CaseRow::failed(
            index,
            vec!["20".into(), "[4,3]".into()],
            Failure {
                kind: FailureKind::Numerical,
                message: "boom, \"quoted\"".into(),
            },
        );
        r.metrics.max_body_rise_m = Some(0.1 + 0.2);
        r.metrics.max_sinkage_m = Some(f64::NAN);
        r.metrics.horizontal_displacement_m = Some(1e-7);
        r
    }

    fn plan() -> SweepPlan {
        SweepPlan::new(
            PathBuf::from("x.toml"),
            vec![
                parse_vary("stepper.slope_deg=20:40:10").unwrap(),
                parse_vary("stepper.subdivisions=[4,3],[8,6]").unwrap(),
            ],
            vec!["solver.dt_contact_s=5e-5".into()],
            None,
        )
        .unwrap()
    }

    #[test]
    fn csv_quotes_and_number_text() {
        let keys = vec![
            "stepper.slope_deg".to_string(),
            "stepper.subdivisions".to_string(),
        ];
        let csv = results_csv(&keys, [&row(0)]);
        assert_eq!(
            csv,
            "case,stepper.slope_deg,stepper.subdivisions,max_body_rise_m,apex_time_s,\
             release_time_s,max_sinkage_m,horizontal_displacement_m,body_tilt_at_apex_deg,\
             energy_spring_j,energy_kinetic_j,energy_potential_j,energy_spring_now_j,\
             energy_damper_j,energy_sand_work_j,energy_lock_loss_j,energy_residual_j,\
             mean_drag_force_n,total_distance_m,cost_of_transport,footprint_area_m2,\
             peak_pressure_pa,peak_mount_force_n,peak_mount_moment_n_m,complete,stop_reason\n\
             0,20,\"[4,3]\",0.30000000000000004,,,NaN,0.0000001,,,,,,,,,,,,,,,,,false,\
             \"error: boom, \"\"quoted\"\"\"\n"
        );
        assert_eq!(
            results_csv(&keys, []).lines().count(),
            1,
            "a header without rows"
        );
    }

    #[test]
    fn json_layout_and_nulls() {
        let p = plan();
        let mut ok = row(1);
        ok.failure = None;
        ok.values = vec!["30".into(), "[8,6]".into()];
        ok.metrics.complete = true;
        ok.metrics.stop_reason = "apex".into();
        let json = results_json(&p.manifest(), [&row(0), &ok]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert!(v["cases"][0]["max_sinkage_m"].is_null());
        assert_eq!(v["cases"][0]["stepper.slope_deg"], 20);
        assert_eq!(v["cases"][0]["complete"], false);
        assert_eq!(v["cases"][0]["error"], "boom, \"quoted\"");
        assert!(v["cases"][1]["error"].is_null());
        let lines: Vec<&str> = json.lines().collect();
        assert_eq!(lines[0], "{");
        assert_eq!(lines[1], "  \"scene\": \"x.toml\",");
        assert_eq!(
            lines[2],
            "  \"varies\": [{\"key\": \"stepper.slope_deg\", \"spec\": \"20:40:10\", \
             \"values\": [20, 30, 40]}, {\"key\": \"stepper.subdivisions\", \"spec\": \
             \"[4,3],[8,6]\", \"values\": [\"[4,3]\", \"[8,6]\"]}],"
        );
        assert_eq!(lines[3], "  \"sets\": [\"solver.dt_contact_s=5e-5\"],");
        assert_eq!(lines[4], "  \"total_cases\": 6,");
        assert_eq!(lines[5], "  \"cases\": [");
        assert!(lines[6].starts_with(
            "    {\"case\": 0, \"stepper.slope_deg\": 20, \"stepper.subdivisions\": \"[4,3]\", \
             \"max_body_rise_m\": 0.30000000000000004, \"apex_time_s\": null,"
        ));
        assert!(lines[6].contains("\"horizontal_displacement_m\": 0.0000001,"));
        assert!(lines[6].ends_with("\"error\": \"boom, \\\"quoted\\\"\"},"));
        assert!(lines[7].ends_with("\"stop_reason\": \"apex\", \"error\": null}"));
        assert_eq!(&lines[8..], ["  ]", "}"]);
        assert!(json.ends_with("}\n"));
        let empty = results_json(&p.manifest(), []);
        assert!(empty.ends_with("  \"cases\": []\n}\n"), "{empty}");
    }
}
