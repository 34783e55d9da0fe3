//! `sandhopper compare`: several steppers on the same hopper, sand and Table 2 angles.
//!
//! A stepper file is TOML with a `[stepper]` table and nothing else (a `[medium]` or any other
//! section is refused, naming the file and the section: the comparison keeps the scene's
//! hopper and sand); each of its keys replaces the scene's (as `--set stepper.KEY=VALUE`),
//! the others keep the scene's values. A relative `mesh_file` is the file's own: it is
//! resolved against the stepper file's directory, not the scene's. Every stepper runs at each Table 2 angle
//! (`stepper.slope_deg` set per angle, as `sandhopper paper --engine 3d`), all cases in one
//! parallel batch through the sweep crate's `evaluate`, in order.
//!
//! The columns: rise (`max_body_rise_m`), sinkage (`max_sinkage_m`), drift
//! (`horizontal_displacement_m`), the footprint at that angle (`footprint_area_m2`) and the
//! peak mount load (`peak_mount_force_n`, `peak_mount_moment_n_m`; with
//! `--set output.foot_loads=true`, else empty).

use crate::error::OptimizeError;
use sandhopper_paper::{Measurement, experiment_table2};
use sandhopper_plot::{Line, LinePlot, Markers, line_plot};
use sandhopper_scene::scene;
use sandhopper_sweep::{CaseRow, Engine, FailureKind, Metrics, evaluate};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The compared metrics, those of them the sweep crate declares.
pub fn columns() -> Vec<&'static str> {
    [
        "max_body_rise_m",
        "max_sinkage_m",
        "horizontal_displacement_m",
        "footprint_area_m2",
        "peak_mount_force_n",
        "peak_mount_moment_n_m",
    ]
    .into_iter()
    .filter(|m| Metrics::is_numeric(m))
    .collect()
}

/// One stepper file, read and checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stepper {
    pub file: String,
    /// Its keys as `stepper.KEY=VALUE` overrides.
    pub sets: Vec<String>,
}

/// Read a stepper file: its `[stepper]` table as overrides.
pub fn read_stepper(path: &Path) -> Result<Stepper, OptimizeError> {
    let bad = |reason: String| OptimizeError::Stepper {
        path: path.to_path_buf(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| bad(e.to_string()))?;
    let Some(toml::Value::Table(st)) = table.get("stepper") else {
        return Err(bad(
            "no [stepper] table; a stepper file is a [stepper] section and nothing else".into(),
        ));
    };
    if let Some(other) = table.keys().find(|k| *k != "stepper") {
        let what = if table.get(other).is_some_and(toml::Value::is_table) {
            format!("a [{other}] section")
        } else {
            format!("the top-level key `{other}`")
        };
        return Err(bad(format!(
            "{what}: a stepper file holds only a [stepper] section (the comparison runs every stepper on the scene's own hopper and sand; change those in the scene or with --set)"
        )));
    }
    if st.is_empty() {
        return Err(bad("the [stepper] table is empty".into()));
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let sets = st
        .iter()
        .map(|(k, v)| match (k.as_str(), v) {
            ("slope_deg", _) => Err(bad(
                "`stepper.slope_deg` is set per Table 2 angle; leave it out".into(),
            )),
            // The file's mesh, wherever the scene is.
            ("mesh_file", toml::Value::String(f)) if Path::new(f).is_relative() => {
                let full = std::path::absolute(dir.join(f))
                    .map_err(|e| bad(format!("stepper.mesh_file `{f}`: {e}")))?;
                let text = toml::Value::String(full.display().to_string());
                Ok(format!("stepper.{k}={text}"))
            }
            _ => Ok(format!("stepper.{k}={v}")),
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Stepper {
        file: path.display().to_string(),
        sets,
    })
}

/// One stepper at one angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareRow {
    pub stepper: String,
    pub slope_deg: f64,
    /// The columns' values (`None`: the case has none), in [`columns`] order.
    pub values: Vec<Option<f64>>,
    pub failure: Option<String>,
    /// What kind of failure `failure` is (for the exit code).
    #[serde(skip)]
    pub failure_kind: Option<FailureKind>,
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    pub scene: String,
    pub columns: Vec<&'static str>,
    pub steppers: Vec<Stepper>,
    pub rows: Vec<CompareRow>,
    #[serde(skip)]
    pub measured: Vec<Measurement>,
}

/// Run every stepper at every Table 2 angle on `scene_path` with `sets`.
pub fn compare(
    scene_path: &Path,
    sets: &[String],
    files: &[PathBuf],
    jobs: usize,
) -> Result<Comparison, OptimizeError> {
    if files.is_empty() {
        return Err(OptimizeError::flag(
            "--stepper",
            "",
            "give at least one stepper file, e.g. --stepper scenes/steppers/paper_plate.toml",
        ));
    }
    let steppers = files
        .iter()
        .map(|f| read_stepper(f))
        .collect::<Result<Vec<_>, _>>()?;
    let table = experiment_table2();
    let mut scenes = Vec::new();
    for (s, f) in steppers.iter().zip(files) {
        for m in &table {
            let mut o = sets.to_vec();
            o.extend(s.sets.iter().cloned());
            o.push(format!("stepper.slope_deg={}", m.slope_deg));
            let ls = scene::load(scene_path, &o).map_err(|e| OptimizeError::Stepper {
                path: f.clone(),
                reason: e.to_string(),
            })?;
            scenes.push(ls);
        }
    }
    let outcomes = evaluate(&scenes, Engine::Sandbox, jobs)?;
    let cols = columns();
    let mut rows = Vec::new();
    for (k, outcome) in outcomes.into_iter().enumerate() {
        let (s, m) = (&steppers[k / table.len()], &table[k % table.len()]);
        let r = CaseRow::from_outcome(k, Vec::new(), outcome);
        rows.push(CompareRow {
            stepper: s.file.clone(),
            slope_deg: m.slope_deg,
            values: cols.iter().map(|c| r.metric(c)).collect(),
            failure_kind: r.failure.as_ref().map(|f| f.kind),
            failure: r.failure.map(|f| f.message),
        });
    }
    Ok(Comparison {
        scene: scene_path.display().to_string(),
        columns: cols,
        steppers,
        rows,
        measured: table,
    })
}

impl Comparison {
    /// The rows whose case failed.
    pub fn failures(&self) -> impl Iterator<Item = &CompareRow> {
        self.rows.iter().filter(|r| r.failure.is_some())
    }

    /// The CSV: `stepper,slope_deg`, the columns, `failure`.
    pub fn csv(&self) -> String {
        let mut out = format!("stepper,slope_deg,{},failure\n", self.columns.join(","));
        for r in &self.rows {
            let v: Vec<String> = r
                .values
                .iter()
                .map(|v| v.map_or(String::new(), |x| format!("{x}")))
                .collect();
            out.push_str(&format!(
                "{},{},{},{}\n",
                csv_text(&r.stepper),
                r.slope_deg,
                v.join(","),
                csv_text(r.failure.as_deref().unwrap_or(""))
            ));
        }
        out
    }

    /// Rise against the angle, one line per stepper, with the paper's measurements.
    pub fn plot(&self, path: &Path) -> Result<(), OptimizeError> {
        let lines = self
            .steppers
            .iter()
            .map(|s| Line {
                name: s.file.clone(),
                points: self
                    .rows
                    .iter()
                    .filter(|r| r.stepper == s.file)
                    .filter_map(|r| {
                        r.values
                            .first()
                            .copied()
                            .flatten()
                            .map(|v| (r.slope_deg, v))
                    })
                    .collect(),
            })
            .filter(|l| !l.points.is_empty())
            .collect();
        let fig = LinePlot {
            title: format!("steppers compared, {}", self.scene),
            x_label: "stepper angle phi (deg)".into(),
            y_label: "max body rise (m)".into(),
            lines,
            markers: vec![Markers {
                name: "Table 2 (paper's plate)".into(),
                points: self
                    .measured
                    .iter()
                    .map(|m| (m.slope_deg, m.mean_m, m.sd_m))
                    .collect(),
            }],
            ..LinePlot::default()
        };
        line_plot(path, &fig).map_err(|e| OptimizeError::Output {
            what: "--plot",
            path: path.to_path_buf(),
            reason: e.to_string(),
        })
    }
}

fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
