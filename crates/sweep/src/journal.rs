//! The records of a sweep directory that make it resumable: `sweep.json` (the [`Manifest`])
//! and `cases.jsonl`, one line per finished case, appended and synced as each case finishes.
//!
//! A line of `cases.jsonl` is `{"case":N,"failure":F,"metrics":{...},"values":[...]}`: keys in
//! alphabetical order (also inside `metrics`), no spaces, every number stored as its Rust
//! shortest round-trip `{}` text (`"0.30000000000000004"`, `"NaN"`), so that it reads back bit
//! for bit; a missing number is `null`. A killed sweep may leave a truncated last line, which
//! [`read_cases`] drops.

use crate::cells::Cell;
use crate::error::{SweepError, from_sim, io_err};
use crate::metrics::{CaseRow, Failure, Metrics};
use crate::plan::{MANIFEST_FORMAT, Manifest, SweepPlan};
use sandhopper_sim::output::write_atomic;
use serde::de::value::MapDeserializer;
use serde::de::{self, IntoDeserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// File names inside a sweep directory.
pub const MANIFEST_FILE: &str = "sweep.json";
pub const CASES_FILE: &str = "cases.jsonl";

/// One line of `cases.jsonl`; the fields in alphabetical order, as stored.
#[derive(Debug, Serialize, Deserialize)]
struct Line<M> {
    case: usize,
    #[serde(default)]
    failure: Option<Failure>,
    metrics: M,
    values: Vec<String>,
}

/// A metric as stored: numbers as text.
struct Stored(Cell);

impl Serialize for Stored {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match &self.0 {
            Cell::Number(x) => s.collect_str(x),
            Cell::Missing => s.serialize_none(),
            Cell::Bool(b) => s.serialize_bool(*b),
            Cell::Text(t) => s.serialize_str(t),
        }
    }
}

impl CaseRow {
    /// One line of `cases.jsonl` (without the newline).
    pub fn to_json_line(&self) -> String {
        let metrics: BTreeMap<&'static str, Stored> = self
            .metrics
            .cells()
            .into_iter()
            .map(|(name, c)| (name, Stored(c)))
            .collect();
        let line = Line {
            case: self.index,
            failure: self.failure.clone(),
            metrics,
            values: self.values.clone(),
        };
        // A map of scalars with string keys always serializes.
        serde_json::to_string(&line).unwrap_or_default()
    }

    /// Read a line of `cases.jsonl`.
    pub fn from_json_line(line: &str) -> Result<CaseRow, String> {
        let l: Line<serde_json::Value> = serde_json::from_str(line).map_err(|e| e.to_string())?;
        let metrics = Metrics::deserialize(TextNumbers(&l.metrics)).map_err(|e| e.to_string())?;
        Ok(CaseRow {
            index: l.case,
            values: l.values,
            metrics,
            failure: l.failure,
        })
    }
}

/// A JSON value read with numbers stored as text: where a number is expected, `"0.1"` reads as
/// 0.1 (and `"NaN"` as NaN), bit for bit.
#[derive(Clone, Copy)]
struct TextNumbers<'a>(&'a serde_json::Value);

impl<'de> de::Deserializer<'de> for TextNumbers<'de> {
    type Error = serde_json::Error;

    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            serde_json::Value::Object(m) => v.visit_map(MapDeserializer::new(
                m.iter().map(|(k, x)| (k.as_str(), TextNumbers(x))),
            )),
            other => de::Deserializer::deserialize_any(other, v),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            serde_json::Value::String(s) => match s.parse::<f64>() {
                Ok(x) => v.visit_f64(x),
                Err(_) => Err(de::Error::custom(format!("`{s}` is not a number"))),
            },
            other => de::Deserializer::deserialize_f64(other, v),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            serde_json::Value::Null => v.visit_none(),
            _ => v.visit_some(self),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 char str string bytes byte_buf unit
        unit_struct newtype_struct seq tuple tuple_struct map struct enum identifier ignored_any
    }
}

impl<'de> IntoDeserializer<'de, serde_json::Error> for TextNumbers<'de> {
    type Deserializer = TextNumbers<'de>;
    fn into_deserializer(self) -> Self {
        self
    }
}

pub(crate) fn read_manifest(dir: &Path) -> Result<Option<Manifest>, SweepError> {
    let path = dir.join(MANIFEST_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io_err(&path, e)),
    };
    let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepError::Corrupt {
        path: path.clone(),
        line: e.line(),
        reason: e.to_string(),
    })?;
    if m.format != MANIFEST_FORMAT {
        return Err(SweepError::Corrupt {
            path,
            line: 1,
            reason: format!("format `{}`, expected `{MANIFEST_FORMAT}`", m.format),
        });
    }
    Ok(Some(m))
}

pub(crate) fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), SweepError> {
    let path = dir.join(MANIFEST_FILE);
    let json = serde_json::to_string_pretty(m).map_err(|e| io_err(&path, e))?;
    write_atomic(&path, format!("{json}\n").as_bytes()).map_err(from_sim)
}

/// Rows read back from a `cases.jsonl`.
#[derive(Debug)]
pub struct CasesFile {
    pub rows: Vec<CaseRow>,
    /// Whether a truncated (or unreadable) last line was dropped.
    pub dropped_tail: bool,
}

/// Read `cases.jsonl`, dropping a truncated last line; every row is checked against `plan`
/// (its case must belong to the plan's shard and carry the plan's values).
pub fn read_cases(path: &Path, plan: &SweepPlan) -> Result<CasesFile, SweepError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(CasesFile {
                rows: Vec::new(),
                dropped_tail: false,
            });
        }
        Err(e) => return Err(io_err(path, e)),
    };
    let segments: Vec<&str> = text.split('\n').collect();
    // The text after the last newline is a partial line (empty when the file ends cleanly).
    let (complete, tail) = segments.split_at(segments.len() - 1);
    let mut dropped_tail = tail.first().is_some_and(|t| !t.is_empty());
    let mut by_index: BTreeMap<usize, CaseRow> = BTreeMap::new();
    let total = plan.total_cases();
    for (k, line) in complete.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let corrupt = |reason: String| SweepError::Corrupt {
            path: path.to_path_buf(),
            line: k + 1,
            reason,
        };
        let row = match CaseRow::from_json_line(line) {
            Ok(r) => r,
            Err(_) if k + 1 == complete.len() => {
                dropped_tail = true;
                continue;
            }
            Err(e) => return Err(corrupt(e)),
        };
        if row.index >= total || plan.shard.is_some_and(|s| !s.contains(row.index)) {
            return Err(corrupt(format!(
                "case {} does not belong to this sweep{}",
                row.index,
                plan.shard
                    .map_or(String::new(), |s| format!(" (shard {s})"))
            )));
        }
        if row.values != plan.values_of(row.index) {
            return Err(corrupt(format!(
                "case {} has values {:?}, the sweep gives {:?}",
                row.index,
                row.values,
                plan.values_of(row.index)
            )));
        }
        if let Some(prev) = by_index.get(&row.index) {
            if *prev != row {
                return Err(corrupt(format!(
                    "case {} is recorded twice with different results",
                    row.index
                )));
            }
            continue;
        }
        by_index.insert(row.index, row);
    }
    Ok(CasesFile {
        rows: by_index.into_values().collect(),
        dropped_tail,
    })
}

/// Rewrite `cases.jsonl` whole (atomically) from `rows`.
pub(crate) fn write_cases_file(path: &Path, rows: &[&CaseRow]) -> Result<(), SweepError> {
    let mut s = String::new();
    for r in rows {
        s.push_str(&r.to_json_line());
        s.push('\n');
    }
    write_atomic(path, s.as_bytes()).map_err(from_sim)
}

/// `cases.jsonl` open for appending: each row is written and synced before the next.
#[derive(Debug)]
pub(crate) struct Journal {
    path: PathBuf,
    file: std::fs::File,
}

impl Journal {
    pub(crate) fn open(path: PathBuf) -> Result<Journal, SweepError> {
        let file = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&path)
            .map_err(|e| io_err(&path, e))?;
        Ok(Journal { path, file })
    }

    /// Append `row` and sync it to disk.
    pub(crate) fn append(&mut self, row: &CaseRow) -> Result<(), SweepError> {
        let mut line = row.to_json_line();
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .and_then(|_| self.file.sync_data())
            .map_err(|e| io_err(&self.path, e))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::metrics::FailureKind;
    use crate::plan::parse_vary;
    use crate::results::results_csv;

    pub(crate) fn row(index: usize) -> CaseRow {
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
        r.metrics.horizontal_displacement_m = Some(-1.234_567_890_123_456_7e-300);
        r
    }

    #[test]
    fn jsonl_round_trip_is_exact() {
        let r = row(7);
        let back = CaseRow::from_json_line(&r.to_json_line()).unwrap();
        assert_eq!(back.index, 7);
        assert_eq!(back.values, r.values);
        assert_eq!(back.metric("max_body_rise_m"), Some(0.1 + 0.2));
        assert!(back.metric("max_sinkage_m").unwrap().is_nan());
        assert_eq!(
            back.metric("horizontal_displacement_m").unwrap().to_bits(),
            (-1.234_567_890_123_456_7e-300f64).to_bits()
        );
        assert_eq!(back.failure, r.failure);
        let keys = vec!["a".to_string(), "b".to_string()];
        assert_eq!(results_csv(&keys, [&r]), results_csv(&keys, [&back]));
    }

    /// The stored text of a line, as sweeps before the serde rows wrote it.
    #[test]
    fn jsonl_line_text_is_stable() {
        let mut r = row(3);
        r.failure = None;
        r.metrics.complete = true;
        r.metrics.stop_reason = "apex".into();
        r.metrics.apex_time_s = Some(20.0);
        r.metrics.horizontal_displacement_m = Some(1e-7);
        assert_eq!(
            r.to_json_line(),
            "{\"case\":3,\"failure\":null,\"metrics\":{\"apex_time_s\":\"20\",\
             \"body_tilt_at_apex_deg\":null,\"complete\":true,\"cost_of_transport\":null,\
             \"energy_damper_j\":null,\
             \"energy_kinetic_j\":null,\"energy_lock_loss_j\":null,\"energy_potential_j\":null,\
             \"energy_residual_j\":null,\"energy_sand_work_j\":null,\"energy_spring_j\":null,\
             \"energy_spring_now_j\":null,\"footprint_area_m2\":null,\
             \"horizontal_displacement_m\":\"0.0000001\",\
             \"max_body_rise_m\":\"0.30000000000000004\",\"max_sinkage_m\":\"NaN\",\
             \"mean_drag_force_n\":null,\"peak_mount_force_n\":null,\
             \"peak_mount_moment_n_m\":null,\"peak_pressure_pa\":null,\"release_time_s\":null,\"stop_reason\":\"apex\",\
             \"total_distance_m\":null},\
             \"values\":[\"20\",\"[4,3]\"]}"
        );
        let f = row(1).to_json_line();
        assert!(
            f.contains("\"failure\":{\"kind\":\"numerical\",\"message\":\"boom, \\\"quoted\\\"\"}"),
            "{f}"
        );
    }

    #[test]
    fn truncated_last_line_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(CASES_FILE);
        let p = SweepPlan::new(
            PathBuf::from("x.toml"),
            vec![
                parse_vary("stepper.slope_deg=20").unwrap(),
                parse_vary("stepper.subdivisions=[4,3],[8,6]").unwrap(),
            ],
            vec![],
            None,
        )
        .unwrap();
        let mut r1 = row(1);
        r1.values = p.values_of(1);
        let mut r0 = row(0);
        r0.values = p.values_of(0);
        let full = format!("{}\n{}\n", r1.to_json_line(), r0.to_json_line());
        let cut = &full[..full.len() - 10];
        std::fs::write(&path, cut).unwrap();
        let f = read_cases(&path, &p).unwrap();
        assert!(f.dropped_tail);
        assert_eq!(f.rows.len(), 1);
        assert_eq!(f.rows[0].index, 1);
        std::fs::write(&path, &full).unwrap();
        let f = read_cases(&path, &p).unwrap();
        assert!(!f.dropped_tail);
        assert_eq!(f.rows.iter().map(|r| r.index).collect::<Vec<_>>(), [0, 1]);
        // A row of another sweep is refused.
        let mut bad = row(0);
        bad.values = vec!["30".into(), "[4,3]".into()];
        std::fs::write(
            &path,
            format!("{}\n{}\n", bad.to_json_line(), r1.to_json_line()),
        )
        .unwrap();
        assert!(read_cases(&path, &p).is_err());
    }
}
