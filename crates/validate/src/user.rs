//! Cases written as files, without Rust: `validation/NAME/case.toml` names a general scene
//! (`[[body]]`), a data CSV, and for each comparison the run's history columns, the data's
//! columns and the tolerance (`validation/README.md` has the format). The run's `y` history
//! column is interpolated at each measured `x` (the `x` history column must increase, as time
//! or depth under a push does).

use crate::case::{Case, CaseResult, Ctx, Figure, Headline, Series};
use crate::data::Table;
use crate::error::ValidateError;
use crate::stats;
use sandhopper_scene::scene;
use sandhopper_sim::assembly::{GeneralOptions, GeneralRun, run_general_built};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A `case.toml`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub case: CaseSection,
    pub compare: Vec<Compare>,
}

/// `[case]`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSection {
    /// `--case NAME`.
    pub name: String,
    #[serde(default)]
    pub title: String,
    /// A general scene, relative to the case file.
    pub scene: PathBuf,
    /// The measured data (CSV), relative to the case file.
    pub data: PathBuf,
    /// `--set` overrides for the scene.
    #[serde(default)]
    pub sets: Vec<String>,
    /// `--fast` (CI) runs the case too (default true).
    #[serde(default = "yes")]
    pub fast: bool,
}

fn yes() -> bool {
    true
}

/// `[[compare]]`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Compare {
    /// Headline name, e.g. `force_n`.
    pub quantity: String,
    #[serde(default)]
    pub unit: String,
    /// The run's history columns (`run --out`'s `history.csv`: `BODY.z_m`, `BODY.sand_fz_n`,
    /// `BODY.depth_m`, `t_s`, ...).
    pub history_x: String,
    pub history_y: String,
    /// The data's columns.
    pub data_x: String,
    pub data_y: String,
    /// Only the data rows whose column equals the value: `["series", "force_n"]`.
    #[serde(default)]
    pub filter: Option<[String; 2]>,
    /// Multiply the history's `y` by this before comparing (e.g. -1 for a sign).
    #[serde(default = "one")]
    pub scale_y: f64,
    /// Largest RMS of predicted minus measured, in the data's unit.
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// A published model's RMS on the same data.
    #[serde(default)]
    pub anchor_rms: Option<f64>,
}

fn one() -> f64 {
    1.0
}

/// A loaded user case.
#[derive(Debug, Clone)]
pub struct UserCase {
    pub path: PathBuf,
    /// The path the report names: relative to the checkout's root when found by [`discover`],
    /// so that a report does not depend on where the checkout lives.
    pub shown: PathBuf,
    pub file: CaseFile,
    name: &'static str,
    title: &'static str,
}

impl UserCase {
    /// Read and check `path`.
    pub fn load(path: &Path) -> Result<UserCase, ValidateError> {
        let bad = |reason: String| ValidateError::CaseFile {
            path: path.to_path_buf(),
            reason,
        };
        let text =
            std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
        let file: CaseFile = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
        if file.case.name.is_empty() {
            return Err(bad(
                "[case] name: empty; allowed: a short name for --case".into()
            ));
        }
        if file.compare.is_empty() {
            return Err(bad(
                "[[compare]]: none; allowed: at least one comparison".into()
            ));
        }
        for (k, c) in file.compare.iter().enumerate() {
            if !c.scale_y.is_finite() || c.tolerance.is_some_and(|t| t.is_nan() || t < 0.0) {
                return Err(bad(format!(
                    "[[compare]] {}: scale_y must be finite and tolerance >= 0",
                    k + 1
                )));
            }
        }
        // The trait hands out &'static str: a case lives for the whole run; leak once.
        let name: &'static str = Box::leak(file.case.name.clone().into_boxed_str());
        let title: &'static str = Box::leak(
            if file.case.title.is_empty() {
                format!("user case {}", path.display())
            } else {
                file.case.title.clone()
            }
            .into_boxed_str(),
        );
        Ok(UserCase {
            path: path.to_path_buf(),
            shown: path.to_path_buf(),
            file,
            name,
            title,
        })
    }

    fn rel(&self, p: &Path) -> PathBuf {
        self.path.parent().unwrap_or(Path::new(".")).join(p)
    }
}

/// Every `validation/*/case.toml` under `root`, sorted by path.
pub fn discover(root: &Path) -> Result<Vec<UserCase>, ValidateError> {
    let dir = root.join("validation");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Ok(Vec::new());
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("case.toml"))
        .filter(|p| p.is_file())
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let mut c = UserCase::load(p)?;
            c.shown = p.strip_prefix(root).unwrap_or(p).to_path_buf();
            Ok(c)
        })
        .collect()
}

fn col(columns: &[String], name: &str, case: &str) -> Result<usize, ValidateError> {
    columns
        .iter()
        .position(|c| c == name)
        .ok_or_else(|| ValidateError::Compare {
            case: case.into(),
            reason: format!(
                "the run's history has no column {name:?} (columns: {})",
                columns.join(", ")
            ),
        })
}

impl Case for UserCase {
    fn name(&self) -> &'static str {
        self.name
    }
    fn title(&self) -> &'static str {
        self.title
    }
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let c = &self.file.case;
        if ctx.fast && !c.fast {
            return Ok(CaseResult {
                markdown: "Left out of `--fast` (`[case] fast = false`).\n".into(),
                headlines: Vec::new(),
                figures: Vec::new(),
                details: serde_json::Value::Null,
            });
        }
        let lg = scene::load_general(&self.rel(&c.scene), &c.sets).map_err(|e| {
            ValidateError::Scene {
                case: c.name.clone(),
                source: Box::new(e),
            }
        })?;
        let sim = |e: sandhopper_sim::SimError| ValidateError::Sim {
            case: c.name.clone(),
            source: Box::new(e),
        };
        let built = GeneralRun::new(&lg).map_err(sim)?;
        let r = run_general_built(
            &lg,
            built,
            GeneralOptions {
                record_history: true,
            },
        )
        .map_err(sim)?;
        let data = Table::read(&self.rel(&c.data))?;
        let mut md = format!(
            "User case `{}`: scene `{}`, data `{}`.\n\n| quantity | RMS | bias | tolerance | n |\n|---|---|---|---|---|\n",
            self.shown.display(),
            c.scene.display(),
            c.data.display()
        );
        let mut headlines = Vec::new();
        let mut figures = Vec::new();
        for cmp in &self.file.compare {
            let ix = col(&r.columns, &cmp.history_x, &c.name)?;
            let iy = col(&r.columns, &cmp.history_y, &c.name)?;
            let mut curve: Vec<[f64; 2]> = r
                .rows
                .iter()
                .map(|row| [row[ix], cmp.scale_y * row[iy]])
                .collect();
            // Keep it increasing in x (a pause repeats x).
            curve.dedup_by(|b, a| b[0] <= a[0]);
            let filter = cmp.filter.as_ref().map(|[a, b]| (a.as_str(), b.as_str()));
            let measured = data.points(&cmp.data_x, &cmp.data_y, filter)?;
            let mut m = Vec::new();
            let mut p = Vec::new();
            for q in &measured {
                if let Some(y) = stats::interpolate(&curve, q[0]) {
                    m.push(q[1]);
                    p.push(y);
                }
            }
            if m.is_empty() {
                return Err(ValidateError::Compare {
                    case: c.name.clone(),
                    reason: format!(
                        "{}: no measured {} inside the run's range of {}",
                        cmp.quantity, cmp.data_x, cmp.history_x
                    ),
                });
            }
            let mut h: Headline = stats::headline(&cmp.quantity, &cmp.unit, &m, &p, cmp.tolerance);
            h.anchor_rms = cmp.anchor_rms;
            let _ = writeln!(
                md,
                "| {} | {:.4} | {:.4} | {} | {} |",
                h.quantity,
                h.rms,
                h.bias,
                h.tolerance.map_or("-".into(), |t| t.to_string()),
                h.n
            );
            headlines.push(h);
            let mut mpts = measured.clone();
            mpts.sort_by(|a, b| a[0].total_cmp(&b[0]));
            figures.push(Figure {
                name: format!("{}_{}", c.name, cmp.quantity),
                title: format!("{}: {}", c.name, cmp.quantity),
                x_label: cmp.data_x.clone(),
                y_label: cmp.data_y.clone(),
                series: vec![
                    Series {
                        label: "measured".into(),
                        points: mpts,
                        markers: true,
                    },
                    Series {
                        label: "predicted".into(),
                        points: curve,
                        markers: false,
                    },
                ],
            });
        }
        Ok(CaseResult {
            markdown: md,
            headlines,
            figures,
            details: serde_json::json!({ "case_file": self.shown.display().to_string() }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_case_files_name_the_file_and_key() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("case.toml");
        std::fs::write(&p, "[case]\nname = \"x\"\nscene = \"s.toml\"\ndata = \"d.csv\"\nbogus = 1\n[[compare]]\nquantity = \"f\"\nhistory_x = \"t_s\"\nhistory_y = \"b.z_m\"\ndata_x = \"t\"\ndata_y = \"z\"\n").unwrap();
        let e = UserCase::load(&p).unwrap_err().to_string();
        assert!(e.contains("case.toml") && e.contains("bogus"), "{e}");
        std::fs::write(
            &p,
            "[case]\nname = \"x\"\nscene = \"s.toml\"\ndata = \"d.csv\"\ncompare = []\n",
        )
        .unwrap();
        assert!(UserCase::load(&p).is_err());
    }
}
