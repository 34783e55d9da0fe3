//! `sandhopper paper`: the seed paper's reduced model beside its experiment (Table 2, Fig. 11).

use crate::exit::input;
use crate::exit::lift;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use sandhopper_paper::{
    HopResult, HopperParams, ParamKey, SandLaw, SolverOptions, experiment_table2, simulate,
};
use sandhopper_plot::{Line, LinePlot, Markers};
use sandhopper_sweep::{self as sweep, FailureKind};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LawArg {
    /// The paper's Eq. 5 read literally: stress from depth only (elastic).
    Paper,
    /// The same lumped plate, but the sand only resists the stepper's motion.
    Resistive,
}

impl LawArg {
    fn law(self) -> SandLaw {
        match self {
            LawArg::Paper => SandLaw::Paper,
            LawArg::Resistive => SandLaw::Resistive,
        }
    }
    fn name(self) -> &'static str {
        match self {
            LawArg::Paper => "paper",
            LawArg::Resistive => "resistive",
        }
    }
}

/// Which model runs the Table 2 angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Engine {
    /// The paper's reduced two-mass model only.
    Reduced,
    /// The 3-D sandbox (rapier bodies, per-facet RFT) beside the reduced model.
    #[value(name = "3d")]
    ThreeD,
}

#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Sand law [default: paper; with --engine 3d, the scene's `medium.law`]. With --engine
    /// 3d, `paper` sets the scene's `medium.law=paper` and `resistive` sets `medium.law=rft`.
    #[arg(long, value_enum)]
    pub law: Option<LawArg>,
    /// `reduced`: the paper's reduced model; `3d`: the 3-D sandbox at the seven angles
    /// (`stepper.slope_deg` set per angle), beside the reduced model with the same law.
    #[arg(long, value_enum, default_value = "reduced")]
    pub engine: Engine,
    /// Scene of --engine 3d [default: scenes/paper_vertical.toml]. The reduced model beside it
    /// takes the scene's masses, spring, plate, sinkage, zeta and coefficients.
    #[arg(long, value_name = "SCENE")]
    pub scene: Option<PathBuf>,
    /// Override a value of the --engine 3d scene: --scene-set solver.dt_contact_s=5e-5
    /// (repeatable).
    #[arg(long = "scene-set", value_name = "KEY=VALUE")]
    pub scene_set: Vec<String>,
    /// Angles run at once with --engine 3d (default: all cores; never more than the cores or
    /// the angles).
    #[arg(long, value_name = "N", value_parser = crate::cmd_sweep::parse_jobs)]
    pub jobs: Option<usize>,
    /// Scaling factor of the medium (Table 1: 2.0).
    #[arg(long)]
    pub zeta: Option<f64>,
    /// Override a Table 1 parameter by CSV name or symbol: --set ks=1200 (repeatable). With
    /// --engine 3d it sets the matching scene key (ks: hopper.spring_stiffness_n_per_m, ...).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw Fig. 11 (rise against slope, 10-90 deg, with the measurements) to FILE (.png/.svg).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Draw both laws in the plot.
    #[arg(long)]
    pub both: bool,
    /// Write per-angle time series (CSV) into DIR.
    #[arg(long, value_name = "DIR")]
    pub history: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct Case {
    slope_deg: f64,
    max_body_rise_m: f64,
    experiment_mean_m: f64,
    experiment_sd_m: f64,
    difference_m: f64,
    release_time_s: Option<f64>,
    apex_time_s: f64,
    max_sinkage_m: f64,
    energy_residual_j: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    law: &'static str,
    zeta: f64,
    cases: Vec<Case>,
    rms_error_m: f64,
    rms_error_25_90_m: f64,
}

/// Table 1 with the command's overrides.
pub fn params(a: &PaperArgs) -> Result<HopperParams> {
    let mut p = HopperParams::table1();
    for s in &a.set {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| input(format!("--set {s}: expected NAME=VALUE, e.g. ks=1200")))?;
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| input(format!("--set {s}: `{}` is not a number", v.trim())))?;
        p.set(k.trim(), v).with_context(|| format!("--set {s}"))?;
    }
    if let Some(z) = a.zeta {
        p.set("zeta", z).context("--zeta")?;
    }
    p.validate().context("parameters")?;
    Ok(p)
}

fn hop(p: &HopperParams, slope: f64, law: SandLaw, history: bool) -> Result<HopResult> {
    let p = (*p).with_slope_deg(slope)?;
    let opts = SolverOptions {
        record_history: history,
        ..SolverOptions::default()
    };
    simulate(&p, law, &opts).with_context(|| format!("slope {slope} deg"))
}

impl PaperArgs {
    /// The law of the reduced engine (default `paper`).
    fn reduced_law(&self) -> LawArg {
        self.law.unwrap_or(LawArg::Paper)
    }
}

pub fn run(a: &PaperArgs) -> Result<()> {
    if a.engine == Engine::ThreeD {
        return run_3d(a);
    }
    if a.scene.is_some() || !a.scene_set.is_empty() || a.jobs.is_some() {
        return Err(input("--scene, --scene-set and --jobs need --engine 3d"));
    }
    let p = params(a)?;
    let table = experiment_table2();
    let mut cases = Vec::new();
    let mut results = Vec::new();
    for m in &table {
        let r = hop(&p, m.slope_deg, a.reduced_law().law(), a.history.is_some())?;
        cases.push(Case {
            slope_deg: m.slope_deg,
            max_body_rise_m: r.max_body_rise_m,
            experiment_mean_m: m.mean_m,
            experiment_sd_m: m.sd_m,
            difference_m: r.max_body_rise_m - m.mean_m,
            release_time_s: r.release_time_s,
            apex_time_s: r.apex_time_s,
            max_sinkage_m: r.max_sinkage_m,
            energy_residual_j: r.energy.residual_j,
        });
        results.push((m.slope_deg, r));
    }
    let rms = |f: &dyn Fn(&Case) -> bool| {
        let d: Vec<f64> = cases
            .iter()
            .filter(|c| f(c))
            .map(|c| c.difference_m)
            .collect();
        (d.iter().map(|x| x * x).sum::<f64>() / d.len().max(1) as f64).sqrt()
    };
    let report = Report {
        law: a.reduced_law().name(),
        zeta: p.zeta,
        rms_error_m: rms(&|_| true),
        rms_error_25_90_m: rms(&|c| c.slope_deg >= 25.0),
        cases,
    };
    if let Some(dir) = &a.history {
        write_history(dir, &results)?;
    }
    if let Some(path) = &a.plot {
        plot(path, &p, a, &table)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "reduced model (Sakamoto et al. Eqs. 3-11), law {}, zeta {}",
            report.law, report.zeta
        );
        println!(
            "{:>9}  {:>12}  {:>18}  {:>11}",
            "slope deg", "rise m", "measured m", "diff m"
        );
        for c in &report.cases {
            println!(
                "{:>9}  {:>12.4}  {:>9.3} +- {:<6.4}  {:>+11.4}",
                c.slope_deg,
                c.max_body_rise_m,
                c.experiment_mean_m,
                c.experiment_sd_m,
                c.difference_m
            );
        }
        println!(
            "rms difference: {:.4} m over all seven angles, {:.4} m over 25-90 deg",
            report.rms_error_m, report.rms_error_25_90_m
        );
    }
    Ok(())
}

fn write_history(dir: &std::path::Path, results: &[(f64, HopResult)]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("--history {}", dir.display()))?;
    for (slope, r) in results {
        let mut s = String::from("t_s,body_z_m,stepper_z_m,spring_deflection_m,sand_force_n\n");
        for h in r.history.iter().flatten() {
            s.push_str(&format!(
                "{},{},{},{},{}\n",
                h.t_s, h.body_z_m, h.stepper_z_m, h.spring_deflection_m, h.sand_force_n
            ));
        }
        let path = dir.join(format!("slope_{slope}.csv"));
        sandhopper_sim::output::write_atomic(&path, s.as_bytes())?;
    }
    eprintln!("wrote {} time series into {}", results.len(), dir.display());
    Ok(())
}

fn plot(
    path: &std::path::Path,
    p: &HopperParams,
    a: &PaperArgs,
    table: &[sandhopper_paper::Measurement],
) -> Result<()> {
    let laws: Vec<LawArg> = if a.both {
        vec![LawArg::Paper, LawArg::Resistive]
    } else {
        vec![a.reduced_law()]
    };
    let mut lines = Vec::new();
    for law in laws {
        let mut pts = Vec::new();
        for i in 0..=80 {
            let slope = 10.0 + i as f64;
            let r = hop(p, slope, law.law(), false)?;
            pts.push((slope, r.max_body_rise_m));
        }
        lines.push(Line {
            name: format!("simulation, {} law (zeta {})", law.name(), p.zeta),
            points: pts,
        });
    }
    let fig = LinePlot {
        title: "Vertical hop height against stepper angle (Sakamoto et al., Fig. 11)".into(),
        x_label: "stepper angle phi [deg]".into(),
        y_label: "maximum body rise [m]".into(),
        x_range: Some((10.0, 90.0)),
        y_range: None,
        lines,
        markers: vec![experiment_markers(
            table.iter().map(|m| (m.slope_deg, m.mean_m, m.sd_m)),
        )],
    };
    sandhopper_plot::line_plot(path, &fig)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// --engine 3d: the 3-D sandbox at the Table 2 angles, beside the reduced model.

/// The scene overrides of --engine 3d (before the per-angle slope).
fn scene_overrides(a: &PaperArgs) -> Result<Vec<String>> {
    let mut o = a.scene_set.clone();
    for s in &a.set {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| input(format!("--set {s}: expected NAME=VALUE, e.g. ks=1200")))?;
        let key = ParamKey::parse(k.trim()).ok_or_else(|| {
            input(format!(
                "--set {s}: unknown hopper parameter `{}`; allowed keys: {}",
                k.trim(),
                ParamKey::allowed_keys()
            ))
        })?;
        let sk = sweep::engine::scene_key(key).ok_or_else(|| {
            input(format!(
                "--set {s}: the slope is set per Table 2 angle by --engine 3d"
            ))
        })?;
        o.push(format!("{sk}={}", v.trim()));
    }
    if let Some(z) = a.zeta {
        o.push(format!("medium.zeta={z}"));
    }
    match a.law {
        Some(LawArg::Paper) => o.push("medium.law=paper".into()),
        Some(LawArg::Resistive) => o.push("medium.law=rft".into()),
        None => {}
    }
    Ok(o)
}

#[derive(Debug, Serialize)]
struct Case3d {
    slope_deg: f64,
    rise_3d_m: f64,
    rise_reduced_m: f64,
    experiment_mean_m: f64,
    experiment_sd_m: f64,
    max_sinkage_3d_m: f64,
    max_sinkage_reduced_m: f64,
    complete_3d: bool,
    stop_reason_3d: String,
    error_3d: Option<String>,
}

#[derive(Debug, Serialize)]
struct Report3d {
    engine: &'static str,
    scene: String,
    law_3d: String,
    law_reduced: &'static str,
    zeta: f64,
    cases: Vec<Case3d>,
    rms_error_3d_m: f64,
    rms_error_reduced_m: f64,
}

fn run_3d(a: &PaperArgs) -> Result<()> {
    if a.both || a.history.is_some() {
        return Err(input(
            "--both and --history are for the reduced engine; --engine 3d compares one law",
        ));
    }
    let scene_path = a
        .scene
        .clone()
        .unwrap_or_else(|| PathBuf::from("scenes/paper_vertical.toml"));
    let overrides = scene_overrides(a)?;
    let t = sweep::table2(&scene_path, &overrides, a.jobs.unwrap_or(0)).map_err(lift)?;
    let numerical = t
        .cases
        .iter()
        .filter(|c| {
            c.error
                .as_ref()
                .is_some_and(|f| f.kind == FailureKind::Numerical)
        })
        .count();
    let number = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let cases: Vec<Case3d> = t
        .cases
        .iter()
        .map(|c| Case3d {
            slope_deg: c.measurement.slope_deg,
            rise_3d_m: number(c.sandbox.max_body_rise_m),
            rise_reduced_m: number(c.reduced.max_body_rise_m),
            experiment_mean_m: c.measurement.mean_m,
            experiment_sd_m: c.measurement.sd_m,
            max_sinkage_3d_m: number(c.sandbox.max_sinkage_m),
            max_sinkage_reduced_m: number(c.reduced.max_sinkage_m),
            complete_3d: c.sandbox.complete,
            stop_reason_3d: c.sandbox.stop_reason.clone(),
            error_3d: c.error.as_ref().map(|f| f.message.clone()),
        })
        .collect();
    let rms = |f: &dyn Fn(&Case3d) -> f64| {
        let n = cases.len().max(1) as f64;
        (cases
            .iter()
            .map(|c| (f(c) - c.experiment_mean_m).powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    };
    let report = Report3d {
        engine: "3d",
        scene: t.scene,
        law_3d: t.law_3d.into(),
        law_reduced: t.law_reduced.name(),
        zeta: t.zeta,
        rms_error_3d_m: rms(&|c| c.rise_3d_m),
        rms_error_reduced_m: rms(&|c| c.rise_reduced_m),
        cases,
    };
    if let Some(path) = &a.plot {
        plot_3d(path, &report)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "3-D sandbox ({}, law {}) beside the reduced model (law {}), zeta {}",
            report.scene, report.law_3d, report.law_reduced, report.zeta
        );
        println!(
            "{:>9}  {:>11}  {:>14}  {:>18}",
            "slope deg", "3-D rise m", "reduced rise m", "measured m"
        );
        for c in &report.cases {
            println!(
                "{:>9}  {:>11.4}{}  {:>14.4}  {:>9.3} +- {:<6.4}",
                c.slope_deg,
                c.rise_3d_m,
                if c.complete_3d { " " } else { "*" },
                c.rise_reduced_m,
                c.experiment_mean_m,
                c.experiment_sd_m
            );
        }
        println!(
            "rms difference to the measurements: 3-D {:.4} m, reduced {:.4} m (seven angles)",
            report.rms_error_3d_m, report.rms_error_reduced_m
        );
        if report.cases.iter().any(|c| !c.complete_3d) {
            println!("* 3-D run incomplete (see stderr)");
        }
    }
    for c in &report.cases {
        if let Some(e) = &c.error_3d {
            eprintln!("slope {} deg: {e}", c.slope_deg);
        }
    }
    eprintln!(
        "{} 3-D runs in {:.2} s wall",
        report.cases.len(),
        t.wall_3d.as_secs_f64()
    );
    if numerical > 0 {
        return Err(anyhow::Error::new(crate::exit::NumericalError(format!(
            "{numerical} of the 3-D runs went numerically wrong"
        ))));
    }
    Ok(())
}

fn plot_3d(path: &std::path::Path, r: &Report3d) -> Result<()> {
    let pts = |f: &dyn Fn(&Case3d) -> f64| r.cases.iter().map(|c| (c.slope_deg, f(c))).collect();
    let fig = LinePlot {
        title: "Hop height against stepper angle: 3-D sandbox and reduced model".into(),
        x_label: "stepper angle phi [deg]".into(),
        y_label: "maximum body rise [m]".into(),
        x_range: Some((0.0, 90.0)),
        y_range: None,
        lines: vec![
            Line {
                name: format!("3-D sandbox, {} law (zeta {})", r.law_3d, r.zeta),
                points: pts(&|c| c.rise_3d_m),
            },
            Line {
                name: format!("reduced model, {} law", r.law_reduced),
                points: pts(&|c| c.rise_reduced_m),
            },
        ],
        markers: vec![experiment_markers(
            r.cases
                .iter()
                .map(|c| (c.slope_deg, c.experiment_mean_m, c.experiment_sd_m)),
        )],
    };
    sandhopper_plot::line_plot(path, &fig)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// The measured hop heights (slope, mean, sd) as the figure's markers with error bars.
fn experiment_markers(points: impl Iterator<Item = (f64, f64, f64)>) -> Markers {
    Markers {
        name: "experiment (Table 2, mean +- sd)".into(),
        points: points.collect(),
    }
}
