//! A landing footpad: the Apollo lunar-module subscale footpad impact (Bendix 1968, run 4,
//! experiment `b68-imp-4`, digitised by uwsbel/terramechanics-reference-data, CC BY 4.0;
//! `validation/footpad/`). A flat pad 0.157 m across with 14.1 kg moving mass meets loose
//! crushed scoria (663 kg/m^3, friction angle 40 deg) at 1.8 m/s; the measured force has an
//! impact peak of 557 N at 2.8 ms and a broad maximum of 635 N at 75 ms, and the pad stops
//! 0.105 m deep at 90 ms.
//!
//! The scene (`footpad.toml`) is a general scene: one disk dropped with its initial velocity.
//! The scoria is given to each law from the plate calibration (`validation/sand_calibration.toml`)
//! scaled as physics.md section 5 says (RFT stress proportional to `xi_n = rho_c g f(mu)`,
//! Agarwal, Goldman & Kamrin, PNAS 2023): `rft3d` takes `rho_c = 663 kg/m^3` and
//! `mu = tan 40 deg` directly; `rft` and `dynamic-rft` take
//! `zeta = zeta_cal xi_n(scoria) / xi_n(calibration sand)`, the horizontal-plate stress
//! gradient `rft3d` has in the scoria; the elasto-plastic option is `rft3d` with
//! `recoverable_fraction = 0.05` (the estimate for real sand of
//! `docs/physics/elastoplastic-study.md`). Nothing is fitted to the footpad.

use crate::case::{Case, CaseResult, Ctx, Figure, Headline, Series};
use crate::data::Table;
use crate::error::ValidateError;
use crate::stats;
use sandhopper_rft::law::agarwal2023::Rft3dMedium;
use sandhopper_scene::scene;
use sandhopper_sim::assembly::{GeneralOptions, GeneralRun, run_general_built};
use std::fmt::Write as _;
use std::path::Path;

pub const NAME: &str = "footpad";
/// The scoria's bulk density, kg/m^3.
pub const SCORIA_DENSITY_KG_PER_M3: f64 = 663.0;
/// The scoria's friction angle, deg.
pub const SCORIA_FRICTION_DEG: f64 = 40.0;
/// The elasto-plastic variant's recoverable fraction.
pub const RECOVERABLE_FRACTION: f64 = 0.05;
/// The target on peak force and penetration, relative.
pub const TARGET_REL: f64 = 0.30;
/// When the penetration is compared (the measured stop), s.
pub const PENETRATION_AT_S: f64 = 0.09;

/// The footpad case.
#[derive(Debug)]
pub struct Footpad;

/// `zeta` (N/cm^3) of the scoria for `rft` and `dynamic-rft`: the calibrated sand's, scaled by
/// the ratio of 3D-RFT's `xi_n` of the scoria to that of the calibration sand.
pub fn scoria_zeta(cal: &crate::plate::SandCalibration) -> f64 {
    let mu = SCORIA_FRICTION_DEG.to_radians().tan();
    let xi_s = Rft3dMedium::new(SCORIA_DENSITY_KG_PER_M3, mu).xi_n_n_per_m3();
    let xi_c = Rft3dMedium::new(cal.density_kg_per_m3, cal.internal_friction).xi_n_n_per_m3();
    cal.zeta * xi_s / xi_c
}

/// One law's run: `(time, force)` and `(time, penetration)` series.
#[derive(Debug)]
pub struct Curves {
    pub force: Vec<[f64; 2]>,
    pub penetration: Vec<[f64; 2]>,
}

fn column(columns: &[String], name: &str) -> Result<usize, ValidateError> {
    columns
        .iter()
        .position(|c| c == name)
        .ok_or_else(|| ValidateError::Compare {
            case: NAME.into(),
            reason: format!("the run's history has no column {name}"),
        })
}

/// Run the footpad scene with `sets`.
pub fn run_law(path: &Path, sets: &[String]) -> Result<Curves, ValidateError> {
    let lg = scene::load_general(path, sets).map_err(|e| ValidateError::Scene {
        case: NAME.into(),
        source: Box::new(e),
    })?;
    let sim = |e: sandhopper_sim::SimError| ValidateError::Sim {
        case: NAME.into(),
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
    let t = column(&r.columns, "t_s")?;
    let f = column(&r.columns, "pad.sand_fz_n")?;
    let z = column(&r.columns, "pad.z_m")?;
    let z0 = r.rows.first().map_or(0.0, |row| row[z]);
    Ok(Curves {
        force: r.rows.iter().map(|row| [row[t], row[f]]).collect(),
        penetration: r.rows.iter().map(|row| [row[t], z0 - row[z]]).collect(),
    })
}

fn at(curve: &[[f64; 2]], times: &[f64]) -> Vec<f64> {
    times
        .iter()
        .map(|t| stats::interpolate(curve, *t).unwrap_or(f64::NAN))
        .collect()
}

impl Case for Footpad {
    fn name(&self) -> &'static str {
        NAME
    }
    fn title(&self) -> &'static str {
        "A landing footpad: Apollo LM subscale impact into loose scoria (Bendix 1968, run 4)"
    }
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let dir = ctx.root.join("validation/footpad");
        let scene_path = dir.join("footpad.toml");
        let data = Table::read(&dir.join("b68-imp-4.csv"))?;
        let mf = data.points("t_s", "value", Some(("series", "force_n")))?;
        let mp = data.points("t_s", "value", Some(("series", "penetration_m")))?;
        let cal = crate::plate::calibration(&ctx.root)?;
        let zeta = scoria_zeta(&cal);
        let mu = SCORIA_FRICTION_DEG.to_radians().tan();
        let laws: Vec<(&str, Vec<String>)> = vec![
            ("rft3d", vec![]),
            (
                "rft",
                vec!["medium.law=\"rft\"".into(), format!("medium.zeta={zeta}")],
            ),
            (
                "dynamic-rft",
                vec![
                    "medium.law=\"dynamic-rft\"".into(),
                    format!("medium.zeta={zeta}"),
                ],
            ),
            (
                "rft3d elasto-plastic",
                vec![format!(
                    "medium.recoverable_fraction={RECOVERABLE_FRACTION}"
                )],
            ),
        ];
        let laws = if ctx.fast { laws[..1].to_vec() } else { laws };
        let m_peak = stats::peak(&mf).unwrap_or([f64::NAN; 2]);
        let m_impact = stats::peak_in(&mf, 0.0, 0.01).unwrap_or([f64::NAN; 2]);
        let m_pen = stats::interpolate(&mp, PENETRATION_AT_S).unwrap_or(f64::NAN);
        let mf_t: Vec<f64> = mf.iter().map(|p| p[0]).collect();
        let mf_y: Vec<f64> = mf.iter().map(|p| p[1]).collect();
        let mp_t: Vec<f64> = mp.iter().map(|p| p[0]).collect();
        let mp_y: Vec<f64> = mp.iter().map(|p| p[1]).collect();

        let mut md = String::new();
        let _ = writeln!(
            md,
            "Measured (run 4): impact peak {:.0} N at {:.1} ms, largest force {:.0} N at {:.0} ms, \
             penetration {:.4} m at {:.0} ms. The scoria for `rft`/`dynamic-rft`: zeta = {zeta:.4} \
             N/cm^3 (the calibrated sand's {:.4} times the ratio of 3D-RFT's xi_n, {:.3e} N/m^3 \
             for 663 kg/m^3 and mu = tan 40 deg = {mu:.4} over {:.3e} N/m^3); `rft3d` takes \
             the density and mu directly. Target: peak force and penetration within {:.0} %.\n",
            m_impact[1],
            m_impact[0] * 1e3,
            m_peak[1],
            m_peak[0] * 1e3,
            m_pen,
            PENETRATION_AT_S * 1e3,
            cal.zeta,
            Rft3dMedium::new(SCORIA_DENSITY_KG_PER_M3, mu).xi_n_n_per_m3(),
            cal.xi_n_n_per_m3,
            TARGET_REL * 100.0
        );
        let _ = writeln!(
            md,
            "| law | peak force (N) | error | penetration at 90 ms (m) | error | final penetration (m) | force-time RMS (N) | penetration-time RMS (m) |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
        let mut headlines: Vec<Headline> = Vec::new();
        let mut force_series = vec![Series {
            label: "measured (run 4)".into(),
            points: mf.clone(),
            markers: true,
        }];
        let mut pen_series = vec![Series {
            label: "measured (run 4)".into(),
            points: mp.clone(),
            markers: true,
        }];
        let mut details = serde_json::Map::new();
        for (law, sets) in &laws {
            let c = run_law(&scene_path, sets)?;
            let p_peak = stats::peak(&c.force).unwrap_or([f64::NAN; 2]);
            let p_pen = stats::interpolate(&c.penetration, PENETRATION_AT_S).unwrap_or(f64::NAN);
            let p_final = c.penetration.last().map_or(f64::NAN, |p| p[1]);
            let hf = stats::headline(
                &format!("{law}: force_time_n"),
                "N",
                &mf_y,
                &at(&c.force, &mf_t),
                None,
            );
            let hp = stats::headline(
                &format!("{law}: penetration_time_m"),
                "m",
                &mp_y,
                &at(&c.penetration, &mp_t),
                None,
            );
            // Single values: no stated tolerance (the 30 % target is reported; see the text).
            let hpk = stats::headline(
                &format!("{law}: peak_force_n"),
                "N",
                &[m_peak[1]],
                &[p_peak[1]],
                None,
            );
            let hpen = stats::headline(
                &format!("{law}: penetration_90ms_m"),
                "m",
                &[m_pen],
                &[p_pen],
                None,
            );
            let ef = (p_peak[1] - m_peak[1]) / m_peak[1];
            let ep = (p_pen - m_pen) / m_pen;
            let _ = writeln!(
                md,
                "| `{law}` | {:.0} at {:.1} ms | {:+.0} % | {p_pen:.4} | {:+.0} % | {p_final:.4} | {:.0} | {:.4} |",
                p_peak[1],
                p_peak[0] * 1e3,
                ef * 100.0,
                ep * 100.0,
                hf.rms,
                hp.rms
            );
            details.insert(
                (*law).into(),
                serde_json::json!({
                    "sets": sets, "peak_force_n": p_peak[1], "peak_time_s": p_peak[0],
                    "penetration_90ms_m": p_pen, "final_penetration_m": p_final,
                    "peak_force_rel_error": ef, "penetration_rel_error": ep,
                    "within_target": ef.abs() <= TARGET_REL && ep.abs() <= TARGET_REL,
                }),
            );
            headlines.extend([hpk, hpen, hf, hp]);
            force_series.push(Series {
                label: (*law).into(),
                points: c.force.iter().map(|p| [p[0] * 1e3, p[1]]).collect(),
                markers: false,
            });
            pen_series.push(Series {
                label: (*law).into(),
                points: c
                    .penetration
                    .iter()
                    .map(|p| [p[0] * 1e3, p[1] * 100.0])
                    .collect(),
                markers: false,
            });
        }
        for s in force_series.iter_mut().take(1) {
            s.points = s.points.iter().map(|p| [p[0] * 1e3, p[1]]).collect();
        }
        for s in pen_series.iter_mut().take(1) {
            s.points = s
                .points
                .iter()
                .map(|p| [p[0] * 1e3, p[1] * 100.0])
                .collect();
        }
        // What a linear law `k z` would need to stop the pad at the measured depth: its work
        // `k d^2 / 2` equal to the pad's kinetic energy plus its weight's work.
        let (mass, speed, g, n) = (14.1, 1.8, 9.81, 32.0);
        let area = 0.5 * n * 0.0785_f64.powi(2) * (2.0 * std::f64::consts::PI / n).sin();
        let d = mp_y.iter().copied().fold(0.0_f64, f64::max);
        let k = 2.0 * (0.5 * mass * speed * speed + mass * g * d) / (d * d);
        let zeta_needed = k / area / 1e6;
        let _ = writeln!(
            md,
            "\nA linear law would need zeta = {zeta_needed:.3} N/cm^3 to stop the pad at the \
             measured {d:.4} m (energy balance), {:.1} times less than the scaled {zeta:.3}; its \
             force would then still rise linearly to {:.0} N instead of staying near 400-600 N.",
            zeta / zeta_needed,
            k * d
        );
        details.insert("zeta_needed_n_per_cm3".into(), zeta_needed.into());
        let _ = writeln!(md, "{}", why_it_misses());
        details.insert("scoria_zeta_n_per_cm3".into(), zeta.into());
        details.insert("target_rel".into(), TARGET_REL.into());
        Ok(CaseResult {
            markdown: md,
            headlines,
            figures: vec![
                Figure {
                    name: "footpad_force".into(),
                    title: "Footpad impact: force against time".into(),
                    x_label: "time [ms]".into(),
                    y_label: "vertical force on the pad [N]".into(),
                    series: force_series,
                },
                Figure {
                    name: "footpad_penetration".into(),
                    title: "Footpad impact: penetration against time".into(),
                    x_label: "time [ms]".into(),
                    y_label: "penetration [cm]".into(),
                    series: pen_series,
                },
            ],
            details: serde_json::Value::Object(details),
        })
    }
}

/// The reading of the miss, in the report.
fn why_it_misses() -> &'static str {
    "\nNo law reaches the 30 % target: every one is several times too stiff. The pad's energy \
     (22.8 J of motion plus its weight's work) is absorbed by RFT's `k z` with \
     `k = zeta A` in about 4 cm, where the scoria took 10.5 cm at a nearly constant 400-600 N. \
     RFT's stress grows linearly with depth from the free surface (hydrostatic-like, a medium \
     that flows around the intruder); a loose crushed scoria is compressible and compacts \
     under the pad, so its resistance is nearly flat with depth and far below what its 40 deg \
     friction angle (measured in shear on denser beds) gives through `xi_n = rho g f(mu)`. \
     The impact peak at 2.8 ms is the momentum given to the sand under the pad (an added \
     mass); `dynamic-rft`'s `lambda rho v^2 A` is 42 N at 1.8 m/s, an order below it.\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measured figures of the brief come out of the data file.
    #[test]
    fn data_file_has_the_published_peaks() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let t = Table::read(&root.join("validation/footpad/b68-imp-4.csv")).unwrap();
        let f = t
            .points("t_s", "value", Some(("series", "force_n")))
            .unwrap();
        let p = t
            .points("t_s", "value", Some(("series", "penetration_m")))
            .unwrap();
        let imp = stats::peak_in(&f, 0.0, 0.01).unwrap();
        assert!((imp[1] - 557.0).abs() < 1.0 && (imp[0] - 0.0028).abs() < 1e-4);
        let top = stats::peak(&f).unwrap();
        assert!((top[1] - 635.0).abs() < 1.0 && (top[0] - 0.075).abs() < 1e-3);
        assert!((stats::interpolate(&p, 0.09).unwrap() - 0.105).abs() < 1e-3);
    }

    /// Under `rft` the pad is a spring `k z` with `k = zeta 1e6 A` (physics.md section 1; the
    /// pad's rim moves along its own plane and feels nothing), so it stops where
    /// `k d^2 / 2 = m v^2 / 2 + m g d` and the largest force is `k d`.
    #[test]
    fn rft_pad_stops_where_energy_balance_says() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let zeta = 1.0;
        let sets = vec![
            "medium.law=\"rft\"".to_string(),
            format!("medium.zeta={zeta}"),
        ];
        let c = run_law(&root.join("validation/footpad/footpad.toml"), &sets).unwrap();
        // The 32-gon of circumradius r: area (n/2) r^2 sin(2 pi / n).
        let n = 32.0;
        let r: f64 = 0.0785;
        let a = 0.5 * n * r * r * (2.0 * std::f64::consts::PI / n).sin();
        let k = zeta * 1e6 * a;
        let (m, v, g) = (14.1, 1.8, 9.81);
        let zs = m * g / k;
        let d = zs + (zs * zs + m * v * v / k).sqrt();
        let got = c.penetration.last().unwrap()[1];
        assert!(
            (got - d).abs() < 0.01 * d,
            "stopped at {got} m, energy balance {d} m"
        );
        let peak = stats::peak(&c.force).unwrap()[1];
        assert!(
            (peak - k * d).abs() < 0.02 * k * d,
            "peak {peak} N, k d = {} N",
            k * d
        );
    }
}
