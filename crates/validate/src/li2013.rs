//! Li, Zhang & Goldman (Science 2013): the generic coefficients' identities, and the seed
//! paper's Table 2 (Sakamoto et al.; `scenes/data/sakamoto_table2_hop_height.csv`) through the
//! 3-D sandbox with the physical sand (`scenes/paper_vertical.toml`, zeta 2, under `rft` and
//! `rft3d`) and with the calibrated one (`scenes/paper_calibrated.toml`).

use crate::case::{Case, CaseResult, Ctx, Figure, Headline, Series};
use crate::data::Table;
use crate::error::ValidateError;
use crate::stats;
use sandhopper_rft::Coefficients;
use sandhopper_scene::scene;
use sandhopper_sweep::{Engine, evaluate};
use std::fmt::Write as _;

/// The identities of the generic set (physics.md section 1).
#[derive(Debug)]
pub struct Identities;

/// `(what, beta_deg, gamma_deg, component, published)`: physics.md section 1's closed forms.
pub const IDENTITIES: [(&str, f64, f64, char, f64); 4] = [
    ("alpha_z(0, 90 deg): plate pushed down", 0.0, 90.0, 'z', 1.0),
    (
        "alpha_z(0, -90 deg): plate pulled up",
        0.0,
        -90.0,
        'z',
        -0.25,
    ),
    (
        "alpha_x(90, 0 deg): vertical plate dragged",
        90.0,
        0.0,
        'x',
        0.370,
    ),
    (
        "alpha_z(90, 0 deg): vertical plate dragged",
        90.0,
        0.0,
        'z',
        0.037,
    ),
];

impl Case for Identities {
    fn name(&self) -> &'static str {
        "li2013-identities"
    }
    fn title(&self) -> &'static str {
        "Li et al. 2013: the generic coefficients' closed forms"
    }
    fn run(&self, _ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let c = Coefficients::GENERIC;
        let mut md = String::from(
            "The generic coefficients (N/cm^3) normalised so that a horizontal plate pushed \
             down has `alpha_z = 1`: `zeta` is then the medium's stress per depth of that plate \
             (physics.md section 1). Published values to three decimals.\n\n\
             | identity | published | computed | difference |\n|---|---|---|---|\n",
        );
        let mut headlines = Vec::new();
        for (what, b, g, comp, want) in IDENTITIES {
            let a = c.alpha_deg(b, g);
            let got = if comp == 'z' { a.z } else { a.x };
            let _ = writeln!(md, "| {what} | {want} | {got:.6} | {:.2e} |", got - want);
            // The published values have three decimals: within half a unit of the last.
            headlines.push(stats::headline(what, "N/cm^3", &[want], &[got], Some(5e-4)));
        }
        Ok(CaseResult {
            markdown: md,
            headlines,
            figures: Vec::new(),
            details: serde_json::json!({ "coefficients": c.to_array() }),
        })
    }
}

/// Table 2 through the 3-D sandbox.
#[derive(Debug)]
pub struct Table2;

/// The variants: `(label, scene, overrides, tolerance on the RMS in m)`.
fn variants() -> Vec<(&'static str, &'static str, Vec<String>, Option<f64>)> {
    vec![
        (
            "physical sand, rft, zeta 2",
            "scenes/paper_vertical.toml",
            vec![],
            None,
        ),
        (
            "physical sand, rft3d, zeta 2",
            "scenes/paper_vertical.toml",
            vec!["medium.law=\"rft3d\"".into()],
            None,
        ),
        // The shipped fit reaches 0.074 m over 25-90 deg (its header); 0.1 m over every row
        // including the 20 deg outlier it was not fitted to.
        (
            "calibrated (zeta 10.13, r = 1)",
            "scenes/paper_calibrated.toml",
            vec![],
            Some(0.1),
        ),
    ]
}

impl Case for Table2 {
    fn name(&self) -> &'static str {
        "table2"
    }
    fn title(&self) -> &'static str {
        "Seed paper's Table 2 (hop height against stepper angle) through the 3-D sandbox"
    }
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let data_path = ctx.root.join("scenes/data/sakamoto_table2_hop_height.csv");
        let t = Table::read(&data_path)?;
        let angles = t.numbers("stepper_angle_deg")?;
        let heights = t.numbers("hop_height_mean_m")?;
        let sds = t.numbers("hop_height_sd_m")?;
        let mut md = String::from(
            "Measured mean hop height of ten trials per angle (Sakamoto et al., Table 2) against \
             the 3-D sandbox's rise (`max_body_rise_m`). The physical sand misses by design: \
             quasi-static RFT only resists, so the rise is capped near 0.573 m (physics.md \
             section 5); the calibrated scene is a fit to these same rows (20 deg left out).\n\n",
        );
        let _ = write!(md, "| angle (deg) | measured (m) | sd (m) |");
        let mut headlines = Vec::new();
        let mut series = vec![Series {
            label: "Table 2 (measured)".into(),
            points: angles.iter().zip(&heights).map(|(a, h)| [*a, *h]).collect(),
            markers: true,
        }];
        let mut preds = Vec::new();
        for (label, scene_rel, sets, tol) in variants() {
            let path = ctx.root.join(scene_rel);
            let scenes = angles
                .iter()
                .map(|a| {
                    let mut o = sets.clone();
                    o.push(format!("stepper.slope_deg={a}"));
                    scene::load(&path, &o)
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| ValidateError::Scene {
                    case: "table2".into(),
                    source: Box::new(e),
                })?;
            let out = evaluate(&scenes, Engine::Sandbox, ctx.threads).map_err(|e| {
                ValidateError::Sweep {
                    case: "table2".into(),
                    source: Box::new(e),
                }
            })?;
            let p: Vec<f64> = out
                .iter()
                .map(|o| {
                    o.as_ref()
                        .ok()
                        .and_then(|m| m.max_body_rise_m)
                        .unwrap_or(f64::NAN)
                })
                .collect();
            let mut h: Headline =
                stats::headline(&format!("{label}: hop_height_m"), "m", &heights, &p, tol);
            if label.starts_with("calibrated") {
                h.anchor_rms = Some(0.074);
            }
            headlines.push(h);
            let _ = write!(md, " {label} (m) |");
            series.push(Series {
                label: label.into(),
                points: angles.iter().zip(&p).map(|(a, h)| [*a, *h]).collect(),
                markers: false,
            });
            preds.push(p);
        }
        let _ = writeln!(md, "\n|---|---|---|{}", "---|".repeat(preds.len()));
        for i in 0..angles.len() {
            let _ = write!(md, "| {} | {} | {} |", angles[i], heights[i], sds[i]);
            for p in &preds {
                let _ = write!(md, " {:.4} |", p[i]);
            }
            md.push('\n');
        }
        let _ = writeln!(
            md,
            "\nThe anchor of the calibrated row is the shipped fit's own RMS over 25-90 deg \
             (0.074 m, `scenes/paper_calibrated.toml`); the headline RMS here is over all seven \
             rows, 20 deg included."
        );
        for s in &mut series {
            s.points.sort_by(|a, b| a[0].total_cmp(&b[0]));
        }
        Ok(CaseResult {
            markdown: md,
            headlines,
            figures: vec![Figure {
                name: "table2".into(),
                title: "Table 2: hop height against stepper angle".into(),
                x_label: "stepper angle phi [deg]".into(),
                y_label: "hop height [m]".into(),
                series,
            }],
            details: serde_json::json!({
                "angles_deg": angles, "measured_m": heights, "sd_m": sds, "predicted_m": preds,
            }),
        })
    }
}
