//! Plate insertion: calibrating a sand from one plate push (Yu et al., J. Terramechanics 115
//! (2024) 100987; data qishuny/3D-RFT-wheel `platetest/`, carried as the published figures in
//! `validation/plate_insertion/trials.csv`).
//!
//! A horizontal plate 42.64 x 32.57 mm pushed down at 9.2 mm/s to 5 cm; five trials, slopes of
//! stress against depth 1.19, 1.19, 1.12, 1.01, 1.11 N/cm^3, forces at 5 cm 69-84 N. Under
//! `rft` with the generic coefficients a horizontal plate pushed down feels `zeta` N/cm^3 per
//! depth (`alpha_z(0, 90 deg) = 1`, physics.md section 1), so the fit of `medium.zeta` to the
//! force-depth curve is the mean slope. Under `rft3d` the medium's scale is
//! `xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)` (Agarwal, Goldman & Kamrin, PNAS 2023, SI
//! Fig. S4): the plate fixes `xi_n`, not `rho_c` and `mu` apart, so `rho_c` is held at
//! [`RFT3D_DENSITY_KG_PER_M3`] and `medium.internal_friction` is fitted.
//!
//! Both fits run through `sandhopper fit`'s machinery (`sandhopper_fit::fit`, Levenberg-Marquardt,
//! uncertainty `s^2 (J^T J)^-1`) on `force_depth.csv`, a force-depth curve synthesised from the
//! five slopes (five depths a trial). The result is kept in `validation/sand_calibration.toml`
//! ([`calibration`]), which the case checks against its own fit.

use crate::case::{Case, CaseResult, Ctx, Figure, Series};
use crate::data::Table;
use crate::error::ValidateError;
use crate::stats;
use sandhopper_fit::{FitOptions, FitReport, Problem, ProblemSpec};
use sandhopper_rft::law::agarwal2023::Rft3dMedium;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The case's name.
pub const NAME: &str = "plate-insertion";
/// Plate area, m^2 (42.64 x 32.57 mm).
pub const PLATE_AREA_M2: f64 = 0.04264 * 0.03257;
/// The measured range of the force at 5 cm over the five trials, N.
pub const FORCE_5CM_RANGE_N: [f64; 2] = [69.0, 84.0];
/// The density `rft3d`'s `xi_n` is written with (only `xi_n` is identified by the plate).
pub const RFT3D_DENSITY_KG_PER_M3: f64 = 1600.0;
/// The calibration file, relative to the root.
pub const CALIBRATION_FILE: &str = "validation/sand_calibration.toml";

/// The sand calibrated by this case (`validation/sand_calibration.toml`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
pub struct SandCalibration {
    /// `rft`/`dynamic-rft`: `medium.zeta`, N/cm^3.
    pub zeta: f64,
    /// Its standard uncertainty (the fit's), N/cm^3.
    pub zeta_sd: f64,
    /// The standard error of the mean of the five trials' slopes, N/cm^3.
    pub zeta_trial_se: f64,
    /// `rft3d`: `medium.density_kg_per_m3` held.
    pub density_kg_per_m3: f64,
    /// `rft3d`: `medium.internal_friction` fitted.
    pub internal_friction: f64,
    pub internal_friction_sd: f64,
    /// `rft3d`: `xi_n` of that pair, N/m^3.
    pub xi_n_n_per_m3: f64,
}

impl SandCalibration {
    /// The `--set` overrides that give this sand to a scene under `law`.
    pub fn sets(&self, law: &str) -> Vec<String> {
        match law {
            "rft3d" => vec![
                "medium.law=\"rft3d\"".into(),
                format!("medium.density_kg_per_m3={}", self.density_kg_per_m3),
                format!("medium.internal_friction={}", self.internal_friction),
            ],
            other => vec![
                format!("medium.law=\"{other}\""),
                format!("medium.zeta={}", self.zeta),
            ],
        }
    }
}

/// Read the calibration (`validation/sand_calibration.toml` under `root`).
pub fn calibration(root: &Path) -> Result<SandCalibration, ValidateError> {
    let path = root.join(CALIBRATION_FILE);
    let bad = |reason: String| ValidateError::CaseFile {
        path: path.clone(),
        reason,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    #[derive(serde::Deserialize)]
    struct File {
        sand: SandCalibration,
    }
    let f: File = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
    Ok(f.sand)
}

/// The calibrated `zeta` (N/cm^3) of `validation/sand_calibration.toml`.
pub fn calibrated_zeta(root: &Path) -> Result<f64, ValidateError> {
    Ok(calibration(root)?.zeta)
}

/// The plate-insertion case.
#[derive(Debug)]
pub struct PlateInsertion;

fn dir(root: &Path) -> PathBuf {
    root.join("validation/plate_insertion")
}

/// `(mean, standard error of the mean)` of the trials' slopes, N/cm^3.
pub fn trial_slopes(root: &Path) -> Result<Vec<f64>, ValidateError> {
    Table::read(&dir(root).join("trials.csv"))?.numbers("stress_slope_n_per_cm3")
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

fn run_fit(root: &Path, ctx: &Ctx, sets: &[&str], fit: &str) -> Result<FitReport, ValidateError> {
    let wrap = |e: sandhopper_fit::FitError| ValidateError::Fit {
        case: NAME.into(),
        source: Box::new(e),
    };
    let spec = ProblemSpec {
        scene: dir(root).join("plate.toml"),
        sets: sets.iter().map(|s| s.to_string()).collect(),
        fits: vec![fit.into()],
        data: Some(dir(root).join("force_depth.csv")),
        match_spec: Some("start_m=stepper.initial_sinkage_m".into()),
        measure: Some("force_n=mean_drag_force_n".into()),
        sd: None,
        unweighted: true,
        exclude: Vec::new(),
        engine: sandhopper_sweep::Engine::Sandbox,
    };
    let problem = Problem::new(&spec).map_err(wrap)?;
    let opts = FitOptions {
        loo: false,
        jobs: ctx.threads,
        ..FitOptions::default()
    };
    sandhopper_fit::fit(&problem, &opts, |_| {}).map_err(wrap)
}

/// Predicted and measured force at 5 cm (the rows at that depth), N.
fn at_5cm(report: &FitReport, depths: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut m = Vec::new();
    let mut p = Vec::new();
    for (r, d) in report.rows.iter().zip(depths) {
        if (d - 0.05).abs() < 1e-9 {
            m.push(r.measured);
            p.push(r.predicted);
        }
    }
    (m, p)
}

impl Case for PlateInsertion {
    fn name(&self) -> &'static str {
        NAME
    }
    fn title(&self) -> &'static str {
        "Plate insertion: a sand calibrated from one plate push (Yu et al. 2024)"
    }
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let root = &ctx.root;
        let slopes = trial_slopes(root)?;
        let (slope_mean, slope_se) = mean_se(&slopes);
        let table = Table::read(&dir(root).join("force_depth.csv"))?;
        let depths = table.numbers("depth_m")?;
        let measured = table.numbers("force_n")?;
        // The best any straight line through the origin can do: the trials' own scatter.
        let scatter_rms = {
            let d: Vec<f64> = depths
                .iter()
                .map(|z| slope_mean * 1e6 * PLATE_AREA_M2 * z)
                .collect();
            stats::compare(&measured, &d).0
        };

        let rft = run_fit(root, ctx, &["medium.law=\"rft\""], "medium.zeta=0.05:20")?;
        let zeta = rft.parameters["medium.zeta"];
        let zeta_sd = rft.uncertainty["medium.zeta"].unwrap_or(f64::NAN);
        let density = format!("medium.density_kg_per_m3={RFT3D_DENSITY_KG_PER_M3}");
        let r3 = run_fit(
            root,
            ctx,
            &["medium.law=\"rft3d\"", &density],
            "medium.internal_friction=0.02:0.9",
        )?;
        let mu = r3.parameters["medium.internal_friction"];
        let mu_sd = r3.uncertainty["medium.internal_friction"].unwrap_or(f64::NAN);
        let xi_n = Rft3dMedium::new(RFT3D_DENSITY_KG_PER_M3, mu).xi_n_n_per_m3();

        let mut headlines = Vec::new();
        let mut figures_series = Vec::new();
        let mut md = String::new();
        let _ = writeln!(
            md,
            "A horizontal plate 42.64 x 32.57 mm pushed down at 9.2 mm/s (five trials, Yu et al., \
             J. Terramechanics 115 (2024) 100987). The force-depth curve is synthesised from the \
             five published slopes (`validation/plate_insertion/force_depth.csv`, 25 rows); \
             `zeta` (`rft`) and `internal_friction` at {RFT3D_DENSITY_KG_PER_M3} kg/m^3 (`rft3d`) \
             are fitted to it with `sandhopper fit`'s Levenberg-Marquardt.\n"
        );
        let _ = writeln!(
            md,
            "| law | fitted | uncertainty (fit) | force-depth RMS (N) | force at 5 cm (N), mean of trials | measured at 5 cm (N) |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|");
        for (law, rep, fitted, sd) in [
            ("rft", &rft, format!("zeta = {zeta:.4} N/cm^3"), zeta_sd),
            (
                "rft3d",
                &r3,
                format!(
                    "internal_friction = {mu:.4} (xi_n = {:.4} N/cm^3)",
                    xi_n / 1e6
                ),
                mu_sd,
            ),
        ] {
            let pred: Vec<f64> = rep.rows.iter().map(|r| r.predicted).collect();
            let mut h = stats::headline(
                &format!("{law}: force_depth_n"),
                "N",
                &measured,
                &pred,
                Some(1.05 * scatter_rms),
            );
            h.correlation = stats::pearson(&measured, &pred);
            headlines.push(h);
            let (m5, p5) = at_5cm(rep, &depths);
            let p5_mean = p5.iter().sum::<f64>() / p5.len().max(1) as f64;
            let mid = 0.5 * (FORCE_5CM_RANGE_N[0] + FORCE_5CM_RANGE_N[1]);
            let mut h5 = stats::headline(
                &format!("{law}: force_at_5cm_n"),
                "N",
                &[mid],
                &[p5_mean],
                Some(0.5 * (FORCE_5CM_RANGE_N[1] - FORCE_5CM_RANGE_N[0])),
            );
            h5.correlation = None;
            headlines.push(h5);
            let _ = writeln!(
                md,
                "| `{law}` | {fitted} | {sd:.4} | {:.3} | {p5_mean:.2} | {:.0}-{:.0} (synthesised mean {:.2}) |",
                headlines[headlines.len() - 2].rms,
                FORCE_5CM_RANGE_N[0],
                FORCE_5CM_RANGE_N[1],
                m5.iter().sum::<f64>() / m5.len().max(1) as f64
            );
            let mut pts: Vec<[f64; 2]> = depths
                .iter()
                .zip(&pred)
                .map(|(d, p)| [d * 100.0, *p])
                .collect();
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
            pts.dedup_by(|a, b| a[0] == b[0]);
            figures_series.push(Series {
                label: format!("{law} (fitted)"),
                points: pts,
                markers: false,
            });
        }
        let zh = stats::headline(
            "rft: zeta_n_per_cm3",
            "N/cm^3",
            &[slope_mean],
            &[zeta],
            Some(slope_se),
        );
        headlines.push(zh);
        let _ = writeln!(
            md,
            "\nThe five slopes: mean {slope_mean:.4} N/cm^3, standard error of the mean \
             {slope_se:.4} N/cm^3. The fitted `zeta` {zeta:.4} +- {zeta_sd:.4} N/cm^3 (the fit's \
             uncertainty treats the 25 rows as independent; five trials of five depths each, the \
             honest uncertainty is the trials' standard error, {slope_se:.4}). The tolerance on \
             the force-depth RMS is 1.05 times the trials' own scatter about their mean slope \
             ({scatter_rms:.3} N): no line through the origin does better.\n"
        );

        // The calibration file must say what this fit says.
        let cal = calibration(root)?;
        let rel = ((cal.zeta - zeta) / zeta)
            .abs()
            .max(((cal.internal_friction - mu) / mu).abs());
        let _ = writeln!(
            md,
            "`{CALIBRATION_FILE}` holds zeta = {} N/cm^3 and internal_friction = {} at {} kg/m^3; \
             largest relative difference from this fit {rel:.2e} (tolerance 1e-3).\n",
            cal.zeta, cal.internal_friction, cal.density_kg_per_m3
        );
        headlines.push(crate::case::Headline {
            quantity: "calibration_file_rel_diff".into(),
            unit: "1".into(),
            rms: rel,
            bias: rel,
            correlation: None,
            anchor_rms: None,
            tolerance: Some(1e-3),
            n: 2,
        });

        let mut measured_pts: Vec<[f64; 2]> = depths
            .iter()
            .zip(&measured)
            .map(|(d, f)| [d * 100.0, *f])
            .collect();
        measured_pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut series = vec![Series {
            label: "five trials (synthesised from the slopes)".into(),
            points: measured_pts,
            markers: true,
        }];
        series.extend(figures_series);
        let figure = Figure {
            name: "plate_insertion".into(),
            title: "Plate insertion: force against depth".into(),
            x_label: "depth [cm]".into(),
            y_label: "force [N]".into(),
            series,
        };
        let details = serde_json::json!({
            "slopes_n_per_cm3": slopes,
            "slope_mean_n_per_cm3": slope_mean,
            "slope_se_n_per_cm3": slope_se,
            "rft": {"zeta": zeta, "zeta_sd": zeta_sd, "rms_n": rft.rms_m, "evaluations": rft.evaluations},
            "rft3d": {"density_kg_per_m3": RFT3D_DENSITY_KG_PER_M3, "internal_friction": mu,
                      "internal_friction_sd": mu_sd, "xi_n_n_per_m3": xi_n, "rms_n": r3.rms_m},
            "calibration_file": cal,
        });
        Ok(CaseResult {
            markdown: md,
            headlines,
            figures: vec![figure],
            details,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    /// The synthesised curve is the published slopes times area times depth (physics.md
    /// section 1: `F_z = zeta 1e6 z A` for a horizontal plate), and its forces at 5 cm lie in
    /// the published 69-84 N.
    #[test]
    fn synthesised_curve_follows_the_slopes() {
        let slopes = trial_slopes(&root()).unwrap();
        assert_eq!(slopes, vec![1.19, 1.19, 1.12, 1.01, 1.11]);
        let t = Table::read(&dir(&root()).join("force_depth.csv")).unwrap();
        let trial = t.numbers("trial").unwrap();
        let d = t.numbers("depth_m").unwrap();
        let s = t.numbers("start_m").unwrap();
        let f = t.numbers("force_n").unwrap();
        for i in 0..f.len() {
            let k = trial[i] as usize - 1;
            let want = slopes[k] * 1e6 * PLATE_AREA_M2 * d[i];
            assert!((f[i] - want).abs() < 1e-5, "row {i}: {} vs {want}", f[i]);
            assert!((d[i] - s[i] - 0.0092 * 0.02 / 2.0).abs() < 1e-9);
            if (d[i] - 0.05).abs() < 1e-12 {
                assert!(f[i] >= FORCE_5CM_RANGE_N[0] && f[i] <= FORCE_5CM_RANGE_N[1]);
            }
        }
    }

    #[test]
    fn calibration_file_reads_and_gives_sets() {
        let c = calibration(&root()).unwrap();
        // The mean of the five slopes within its standard error.
        let (m, se) = mean_se(&trial_slopes(&root()).unwrap());
        assert!((c.zeta - m).abs() < se, "{} vs {m} +- {se}", c.zeta);
        assert!(c.sets("rft").contains(&format!("medium.zeta={}", c.zeta)));
        assert_eq!(c.sets("rft3d").len(), 3);
        let xi = Rft3dMedium::new(c.density_kg_per_m3, c.internal_friction).xi_n_n_per_m3();
        assert!((xi - c.xi_n_n_per_m3).abs() < 1e-6 * xi);
    }
}
