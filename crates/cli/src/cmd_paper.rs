//! `sandhopper paper`: the seed paper's reduced model beside its experiment (Table 2, Fig. 11).

use crate::exit::input;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use sandhopper_paper::{
    HopResult, HopperParams, SandLaw, SolverOptions, experiment_table2, simulate,
};
use sandhopper_plot::{Line, LinePlot, Markers};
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

#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Sand law of the reduced model.
    #[arg(long, value_enum, default_value = "paper")]
    pub law: LawArg,
    /// Scaling factor of the medium (Table 1: 2.0).
    #[arg(long)]
    pub zeta: Option<f64>,
    /// Override a Table 1 parameter by CSV name or symbol: --set ks=1200 (repeatable).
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

pub fn run(a: &PaperArgs) -> Result<()> {
    let p = params(a)?;
    let table = experiment_table2();
    let mut cases = Vec::new();
    let mut results = Vec::new();
    for m in &table {
        let r = hop(&p, m.slope_deg, a.law.law(), a.history.is_some())?;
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
        law: a.law.name(),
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
        vec![a.law]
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
        markers: vec![Markers {
            name: "experiment (Table 2, mean +- sd)".into(),
            points: table
                .iter()
                .map(|m| (m.slope_deg, m.mean_m, m.sd_m))
                .collect(),
        }],
    };
    sandhopper_plot::line_plot(path, &fig)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}
