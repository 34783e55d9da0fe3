//! The wheel: the 190 smooth-wheel trials of robomechanics/3d-terramechanics (MIT; a rigid
//! wheel 125 mm across and 60 mm wide on a carriage at 10 mm/s, slip -1 to 0.9, slip angle 0
//! to 90 deg; `data.rs` for the frames and signs) on the testbed `scenes/wheel_testbed.toml`,
//! in two modes:
//!
//! * `wheel-prescribed-sinkage`: the wheel held at each trial's measured sinkage, at its
//!   measured slip and slip angle -> drawbar, side force, load. The anchor: the authors' own
//!   3D-RFT with measured sinkage misses by RMS 7.4 N (drawbar), 5.5 N (side), 11.4 N (load),
//!   its load anti-correlated with the measurement.
//! * `wheel-free-sinkage`: the wheel free to sink under each trial's measured load ->
//!   sinkage, drawbar, side force.
//!
//! The sand is the scene's (3D-RFT, `zeta = 1.75` N/cm^3 from the source's own plate-sinkage
//! law for this sand, `terramechanics/set_soil_params.m`: the scene's header says how), never
//! fitted to these trials. Trials run in parallel (rayon, `Ctx::threads`), each on its own
//! world, collected in file order: the results are the same for any thread count.

pub mod data;
pub mod stats;

use crate::case::{Case, CaseResult, Ctx, Figure, Headline, Series};
use crate::error::ValidateError;
use data::{Trial, read_trials};
use rayon::prelude::*;
use sandhopper_scene::scene::wheel_testbed::parse_wheel_testbed;
use sandhopper_sim::assembly::{WheelSummary, run_wheel};

/// The scene and the data, relative to the repository's root.
pub const SCENE: &str = "scenes/wheel_testbed.toml";
pub const DATA: &str = "validation/wheel/cmu_wheel_smooth.csv";

/// The anchor's RMS errors (the authors' 3D-RFT with measured sinkage), N.
pub const ANCHOR_DRAWBAR_N: f64 = 7.4;
pub const ANCHOR_SIDE_N: f64 = 5.5;
pub const ANCHOR_LOAD_N: f64 = 11.4;

/// Every how many trials the fast subset takes one (8 of the 190, every slip angle).
pub const FAST_EVERY: usize = 24;

/// How a trial is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Held at the measured sinkage.
    Prescribed,
    /// Free to sink under the measured load.
    Free,
}

/// The testbed's `--set`s for one trial.
pub fn overrides(t: &Trial, mode: Mode) -> Vec<String> {
    let mut o = vec![
        format!("wheel_testbed.slip={:?}", t.slip),
        format!("wheel_testbed.slip_angle_deg={:?}", t.slip_angle_deg),
        format!(
            "wheel_testbed.carriage_speed_m_per_s={:?}",
            t.carriage_speed_m_per_s
        ),
    ];
    match mode {
        // The held wheel's force is steady from the first step; a second of rolling averages
        // out the facets' ripple.
        Mode::Prescribed => o.extend([
            format!("wheel_testbed.sinkage_m={:?}", t.sinkage_m),
            "wheel_testbed.settle_s=0.0".into(),
            "wheel_testbed.average_from_s=0.2".into(),
            "stop.t_max_s=1.2".into(),
        ]),
        // The free wheel reaches its rolling sinkage within a few tenths of a second at small
        // slip; at slip 0.9 it is still digging in over the window (2.3 mm/s at 2.5 s, through
        // the sink joint's damper: the sand's load about 2 % below the set one).
        Mode::Free => o.extend([
            format!("wheel_testbed.load_n={:?}", t.load_n),
            "wheel_testbed.settle_s=0.3".into(),
            "wheel_testbed.average_from_s=2.5".into(),
            "stop.t_max_s=3.3".into(),
        ]),
    }
    o
}

/// Run the trials (the fast subset with `ctx.fast`) in `mode`, in file order.
pub fn run_trials(ctx: &Ctx, mode: Mode) -> Result<Vec<(Trial, WheelSummary)>, ValidateError> {
    let case = match mode {
        Mode::Prescribed => "wheel-prescribed-sinkage",
        Mode::Free => "wheel-free-sinkage",
    };
    let trials = read_trials(&ctx.root.join(DATA))?;
    let trials: Vec<Trial> = trials
        .into_iter()
        .enumerate()
        .filter(|(i, _)| !ctx.fast || i % FAST_EVERY == 0)
        .map(|(_, t)| t)
        .collect();
    let scene_path = ctx.root.join(SCENE);
    let text = std::fs::read_to_string(&scene_path).map_err(|e| ValidateError::Data {
        path: scene_path.clone(),
        reason: e.to_string(),
    })?;
    let one = |t: &Trial| -> Result<(Trial, WheelSummary), ValidateError> {
        let lw = parse_wheel_testbed(&text, &scene_path, &overrides(t, mode)).map_err(|e| {
            ValidateError::Scene {
                case: case.into(),
                source: Box::new(e),
            }
        })?;
        let s = run_wheel(&lw).map_err(|e| ValidateError::Sim {
            case: case.into(),
            source: Box::new(e),
        })?;
        Ok((*t, s))
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(ctx.threads.max(1))
        .build()
        .map_err(|e| ValidateError::Data {
            path: scene_path.clone(),
            reason: format!("thread pool: {e}"),
        })?;
    pool.install(|| trials.par_iter().map(one).collect())
}

/// One compared quantity: its name, unit, the measured and predicted values of a trial, the
/// anchor's RMS.
struct Quantity {
    name: &'static str,
    unit: &'static str,
    measured: fn(&Trial) -> f64,
    predicted: fn(&WheelSummary) -> f64,
    anchor: Option<f64>,
}

fn quantities(mode: Mode) -> Vec<Quantity> {
    let drawbar = Quantity {
        name: "drawbar_n",
        unit: "N",
        measured: |t| t.drawbar_n,
        predicted: |s| s.longitudinal_force_n,
        anchor: (mode == Mode::Prescribed).then_some(ANCHOR_DRAWBAR_N),
    };
    let side = Quantity {
        name: "side_force_n",
        unit: "N",
        measured: |t| t.side_force_n,
        predicted: |s| s.lateral_force_n,
        anchor: (mode == Mode::Prescribed).then_some(ANCHOR_SIDE_N),
    };
    match mode {
        Mode::Prescribed => vec![
            drawbar,
            side,
            Quantity {
                name: "load_n",
                unit: "N",
                measured: |t| t.load_n,
                predicted: |s| s.load_n,
                anchor: Some(ANCHOR_LOAD_N),
            },
        ],
        Mode::Free => vec![
            Quantity {
                name: "sinkage_m",
                unit: "m",
                measured: |t| t.sinkage_m,
                predicted: |s| s.sinkage_m,
                anchor: None,
            },
            drawbar,
            side,
        ],
    }
}

fn fmt_corr(c: Option<f64>) -> String {
    c.map_or_else(|| "-".into(), |c| format!("{c:.2}"))
}

/// The case's result from its trials.
pub fn compare(mode: Mode, title: &str, runs: &[(Trial, WheelSummary)]) -> CaseResult {
    let qs = quantities(mode);
    let mut headlines = Vec::new();
    let mut figures = Vec::new();
    let mut md = format!(
        "### {title}\n\n{} trials of `{DATA}` on `{SCENE}` (the sand: the scene's `[medium]`; forces in the wheel's frame, as the source's sensor; data.rs). Errors are predicted minus measured.\n\n",
        runs.len()
    );
    let mut angles: Vec<f64> = runs.iter().map(|(t, _)| t.slip_angle_deg).collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    md.push_str("| slip angle (deg) | n |");
    for q in &qs {
        md.push_str(&format!(
            " {0} RMS ({1}) | {0} bias ({1}) | {0} corr |",
            q.name, q.unit
        ));
    }
    md.push_str("\n|---|---|");
    for _ in &qs {
        md.push_str("---|---|---|");
    }
    md.push('\n');
    let mut per_angle = serde_json::Map::new();
    let rows: Vec<(String, Vec<&(Trial, WheelSummary)>)> = angles
        .iter()
        .map(|a| {
            (
                format!("{a}"),
                runs.iter()
                    .filter(|(t, _)| t.slip_angle_deg == *a)
                    .collect(),
            )
        })
        .chain(std::iter::once(("all".to_string(), runs.iter().collect())))
        .collect();
    for (label, sel) in &rows {
        md.push_str(&format!("| {label} | {} |", sel.len()));
        let mut entry = serde_json::Map::new();
        for q in &qs {
            let m: Vec<f64> = sel.iter().map(|(t, _)| (q.measured)(t)).collect();
            let p: Vec<f64> = sel.iter().map(|(_, s)| (q.predicted)(s)).collect();
            let (rms, bias, corr) = stats::errors(&m, &p);
            md.push_str(&format!(" {rms:.4} | {bias:.4} | {} |", fmt_corr(corr)));
            entry.insert(
                q.name.into(),
                serde_json::json!({"rms": rms, "bias": bias, "correlation": corr}),
            );
        }
        md.push('\n');
        per_angle.insert(label.clone(), serde_json::Value::Object(entry));
    }
    md.push('\n');
    for q in &qs {
        let m: Vec<f64> = runs.iter().map(|(t, _)| (q.measured)(t)).collect();
        let p: Vec<f64> = runs.iter().map(|(_, s)| (q.predicted)(s)).collect();
        let (rms, bias, correlation) = stats::errors(&m, &p);
        if let Some(a) = q.anchor {
            md.push_str(&format!(
                "- {}: RMS {rms:.3} {} against the anchor's {a} {} ({}).\n",
                q.name,
                q.unit,
                q.unit,
                if rms <= a { "at or below" } else { "above" }
            ));
        }
        headlines.push(Headline {
            quantity: q.name.into(),
            unit: q.unit.into(),
            rms,
            bias,
            correlation,
            anchor_rms: q.anchor,
            tolerance: None,
            n: m.len(),
        });
        let lo = m.iter().chain(&p).copied().fold(f64::INFINITY, f64::min);
        let hi = m
            .iter()
            .chain(&p)
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let mut series: Vec<Series> = angles
            .iter()
            .map(|a| Series {
                label: format!("slip angle {a} deg"),
                points: runs
                    .iter()
                    .filter(|(t, _)| t.slip_angle_deg == *a)
                    .map(|(t, s)| [(q.measured)(t), (q.predicted)(s)])
                    .collect(),
                markers: true,
            })
            .collect();
        series.push(Series {
            label: "predicted = measured".into(),
            points: vec![[lo, lo], [hi, hi]],
            markers: false,
        });
        let mode_name = match mode {
            Mode::Prescribed => "prescribed",
            Mode::Free => "free",
        };
        figures.push(Figure {
            name: format!("wheel_{mode_name}_{}", q.name),
            title: format!("{title}: {}", q.name),
            x_label: format!("measured {} ({})", q.name, q.unit),
            y_label: format!("predicted {} ({})", q.name, q.unit),
            series,
        });
    }
    let trials: Vec<serde_json::Value> = runs
        .iter()
        .map(|(t, s)| serde_json::json!({"measured": t, "predicted": s}))
        .collect();
    CaseResult {
        markdown: md,
        headlines,
        figures,
        details: serde_json::json!({"per_slip_angle_deg": per_angle, "trials": trials}),
    }
}

/// `wheel-prescribed-sinkage` (module docs).
#[derive(Debug, Clone, Copy)]
pub struct WheelPrescribedSinkage;

/// `wheel-free-sinkage` (module docs).
#[derive(Debug, Clone, Copy)]
pub struct WheelFreeSinkage;

impl Case for WheelPrescribedSinkage {
    fn name(&self) -> &'static str {
        "wheel-prescribed-sinkage"
    }
    fn title(&self) -> &'static str {
        "Wheel, held at the measured sinkage: drawbar, side force, load (190 smooth-wheel trials)"
    }
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let runs = run_trials(ctx, Mode::Prescribed)?;
        Ok(compare(Mode::Prescribed, self.title(), &runs))
    }
}

impl Case for WheelFreeSinkage {
    fn name(&self) -> &'static str {
        "wheel-free-sinkage"
    }
    fn title(&self) -> &'static str {
        "Wheel, free to sink under the measured load: sinkage, drawbar, side force (190 smooth-wheel trials)"
    }
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError> {
        let runs = run_trials(ctx, Mode::Free)?;
        Ok(compare(Mode::Free, self.title(), &runs))
    }
}
