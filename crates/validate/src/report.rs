//! Running cases and writing what they found: `report.md` (a section per case, its table of
//! headlines with the anchor's error and the tolerance), `report.json` (everything, for
//! `tools/validation_table.py`) and one PNG per figure (`crates/plot`'s line plot: measured
//! as squares, predicted as lines).

use crate::case::{Case, CaseResult, Ctx, Figure};
use crate::error::ValidateError;
use crate::stats;
use std::fmt::Write as _;
use std::path::Path;

/// One case's outcome in the report.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseOutcome {
    pub name: String,
    pub title: String,
    /// Wall time, s.
    pub wall_s: f64,
    /// `None` when the case failed to run (`error` says why).
    pub result: Option<CaseResult>,
    pub error: Option<String>,
    /// Every headline within its tolerance (and the case ran).
    pub passed: bool,
}

/// The whole report.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Report {
    pub fast: bool,
    pub cases: Vec<CaseOutcome>,
    pub wall_s: f64,
}

impl Report {
    /// Every case ran and kept its tolerances.
    pub fn passed(&self) -> bool {
        self.cases.iter().all(|c| c.passed)
    }
}

/// Run `cases` in order, telling `progress` before (`None`) and after (`Some`) each.
pub fn run(
    cases: &[Box<dyn Case>],
    ctx: &Ctx,
    mut progress: impl FnMut(usize, &dyn Case, Option<&CaseOutcome>),
) -> Report {
    let t0 = std::time::Instant::now();
    let mut out = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        progress(k, c.as_ref(), None);
        let t = std::time::Instant::now();
        let r = c.run(ctx);
        let wall_s = t.elapsed().as_secs_f64();
        let o = match r {
            Ok(result) => CaseOutcome {
                name: c.name().into(),
                title: c.title().into(),
                wall_s,
                passed: result.headlines.iter().all(stats::within),
                result: Some(result),
                error: None,
            },
            Err(e) => CaseOutcome {
                name: c.name().into(),
                title: c.title().into(),
                wall_s,
                result: None,
                error: Some(e.to_string()),
                passed: false,
            },
        };
        progress(k, c.as_ref(), Some(&o));
        out.push(o);
    }
    Report {
        fast: ctx.fast,
        cases: out,
        wall_s: t0.elapsed().as_secs_f64(),
    }
}

fn num(x: f64) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), num)
}

/// `report.md`.
pub fn markdown(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Validation report\n");
    let _ = writeln!(
        s,
        "`sandhopper validate`{}: {} cases, {:.1} s. Each headline is predicted minus measured: \
         RMS, bias, correlation; the anchor is the published model's own RMS on the same data \
         where one is published; a headline passes when its RMS is within the case's stated \
         tolerance.\n",
        if report.fast { " --fast" } else { "" },
        report.cases.len(),
        report.wall_s
    );
    let _ = writeln!(
        s,
        "| case | quantity | unit | RMS | bias | correlation | anchor RMS | tolerance | n | pass |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for c in &report.cases {
        match &c.result {
            Some(r) => {
                for h in &r.headlines {
                    let _ = writeln!(
                        s,
                        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                        c.name,
                        h.quantity,
                        h.unit,
                        num(h.rms),
                        num(h.bias),
                        opt(h.correlation),
                        opt(h.anchor_rms),
                        opt(h.tolerance),
                        h.n,
                        match h.tolerance {
                            None => "reported",
                            Some(_) if stats::within(h) => "yes",
                            Some(_) => "**no**",
                        }
                    );
                }
            }
            None => {
                let _ = writeln!(s, "| {} | (failed) | | | | | | | | **no** |", c.name);
            }
        }
    }
    for c in &report.cases {
        let _ = writeln!(s, "\n## {} (`{}`, {:.1} s)\n", c.title, c.name, c.wall_s);
        match (&c.result, &c.error) {
            (Some(r), _) => {
                s.push_str(&r.markdown);
                for f in &r.figures {
                    let _ = writeln!(s, "\n![{}]({}.png)", f.title, f.name);
                }
            }
            (None, Some(e)) => {
                let _ = writeln!(s, "The case failed: {e}");
            }
            (None, None) => {}
        }
    }
    s
}

/// The figure as a `crates/plot` line plot.
pub fn line_plot(f: &Figure) -> sandhopper_plot::LinePlot {
    let mut p = sandhopper_plot::LinePlot {
        title: f.title.clone(),
        x_label: f.x_label.clone(),
        y_label: f.y_label.clone(),
        ..Default::default()
    };
    for s in &f.series {
        let pts: Vec<[f64; 2]> = s
            .points
            .iter()
            .copied()
            .filter(|q| q[0].is_finite() && q[1].is_finite())
            .collect();
        if pts.is_empty() {
            continue;
        }
        if s.markers {
            p.markers.push(sandhopper_plot::Markers {
                name: s.label.clone(),
                points: pts.iter().map(|q| (q[0], q[1], 0.0)).collect(),
            });
        } else {
            p.lines.push(sandhopper_plot::Line {
                name: s.label.clone(),
                points: pts.iter().map(|q| (q[0], q[1])).collect(),
            });
        }
    }
    p
}

/// Write `report.md`, `report.json` and the figures into `dir` (which must exist).
pub fn write(report: &Report, dir: &Path) -> Result<(), ValidateError> {
    let fail = |path: &Path, e: &dyn std::fmt::Display| ValidateError::Output {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    for c in &report.cases {
        for f in c.result.iter().flat_map(|r| &r.figures) {
            let path = dir.join(format!("{}.png", f.name));
            sandhopper_plot::line_plot(&path, &line_plot(f)).map_err(|e| fail(&path, &e))?;
        }
    }
    let md = dir.join("report.md");
    std::fs::write(&md, markdown(report)).map_err(|e| fail(&md, &e))?;
    let js = dir.join("report.json");
    let text = serde_json::to_string_pretty(report).map_err(|e| fail(&js, &e))?;
    std::fs::write(&js, text).map_err(|e| fail(&js, &e))?;
    Ok(())
}

/// The headline errors of every case, as `--json` prints them.
pub fn headlines_json(report: &Report) -> serde_json::Value {
    let cases: Vec<serde_json::Value> = report
        .cases
        .iter()
        .map(|c| {
            serde_json::json!({
                "case": c.name,
                "passed": c.passed,
                "error": c.error,
                "wall_s": c.wall_s,
                "headlines": c.result.as_ref().map(|r| &r.headlines),
            })
        })
        .collect();
    serde_json::json!({ "fast": report.fast, "passed": report.passed(), "cases": cases })
}
