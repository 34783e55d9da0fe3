//! `sandhopper fit SCENE --fit KEY=LO:HI ...`: calibrate scene keys against measurements
//! (default: the seed paper's Table 2). Thin: parse, call `sandhopper_fit`, print.

use crate::cmd_sweep::EngineArg;
use crate::exit::{input, lift};
use anyhow::Result;
use clap::{Args, ValueEnum};
use sandhopper_fit::{self as fit, FitOptions, FitReport, Method, Problem, ProblemSpec, Progress};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Nelder-Mead (argmin): derivative-free, for rugged or noisy objectives.
    NelderMead,
    /// Levenberg-Marquardt (MINPACK-style trust region) with finite-difference Jacobians, in
    /// parallel batches: the fastest on Table 2.
    Lm,
}

#[derive(Debug, Args)]
pub struct FitArgs {
    /// Scene file (TOML), e.g. scenes/paper_vertical.toml.
    pub scene: PathBuf,
    /// A fitted scene key and its bounds: KEY=LO:HI, e.g. medium.zeta=0.5:600 (repeatable).
    /// The fit starts at the scene's value (moved inside the bounds).
    #[arg(long = "fit", value_name = "KEY=LO:HI", required = true)]
    pub fit: Vec<String>,
    /// Override a scene value in every case: --set medium.law=paper (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Measurements (CSV; `#` comments) [default: data/sakamoto_table2_hop_height.csv beside
    /// the scene].
    #[arg(long, value_name = "CSV")]
    pub data: Option<PathBuf>,
    /// The data column whose value is given to a scene key per row
    /// [default: stepper_angle_deg=stepper.slope_deg].
    #[arg(long = "match", value_name = "COLUMN=KEY")]
    pub match_spec: Option<String>,
    /// The measured column and the metric it is compared with
    /// [default: hop_height_mean_m=max_body_rise_m].
    #[arg(long, value_name = "COLUMN=METRIC")]
    pub measure: Option<String>,
    /// The standard-deviation column of the weights 1/sd^2 [default: hop_height_sd_m].
    #[arg(long, value_name = "COLUMN")]
    pub sd: Option<String>,
    /// Weigh every row alike (no sd column needed).
    #[arg(long)]
    pub unweighted: bool,
    /// Rows whose match value is in the list are not fitted (but reported): --exclude 20.
    #[arg(long, value_name = "VALUE,...", value_delimiter = ',')]
    pub exclude: Vec<String>,
    /// What evaluates each case.
    #[arg(long, value_enum, default_value = "3d")]
    pub engine: EngineArg,
    /// The optimiser.
    #[arg(long, value_enum, default_value = "lm")]
    pub method: MethodArg,
    /// Largest number of objective evaluations of the fit and of each leave-one-out refit.
    #[arg(long, value_name = "N", default_value_t = FitOptions::default().max_evals)]
    pub max_evals: usize,
    /// Nelder-Mead: stop when the spread (sd) of the simplex costs is below this, m^2.
    #[arg(long, value_name = "M2", default_value_t = FitOptions::default().tol_m2)]
    pub tol_m2: f64,
    /// Relative tolerance: Nelder-Mead's stall test, Levenberg-Marquardt's ftol and xtol.
    #[arg(long, value_name = "R", default_value_t = FitOptions::default().rtol)]
    pub rtol: f64,
    /// Relative tolerance of the leave-one-out refits.
    #[arg(long, value_name = "R", default_value_t = FitOptions::default().loo_rtol)]
    pub loo_rtol: f64,
    /// Budget of each leave-one-out refit (objective evaluations).
    #[arg(long, value_name = "N", default_value_t = FitOptions::default().loo_max_evals)]
    pub loo_max_evals: usize,
    /// Skip the leave-one-out refits.
    #[arg(long)]
    pub no_loo: bool,
    /// Cases run at once (default: all cores; never more than the cores or the cases).
    #[arg(long, short = 'j', value_name = "N", value_parser = crate::cmd_sweep::parse_jobs)]
    pub jobs: Option<usize>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write DIR/fit.json and DIR/fit.png.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Draw the fit (measured with error bars, fitted model) to FIG.png or FIG.svg.
    #[arg(long, value_name = "FIG.png")]
    pub plot: Option<PathBuf>,
}

pub fn run(a: &FitArgs) -> Result<()> {
    crate::cmd_sweep::check_plot_path(a.plot.as_deref())?;
    let non_negative = |x: f64| x.is_finite() && x >= 0.0;
    if a.max_evals == 0
        || a.loo_max_evals == 0
        || !non_negative(a.tol_m2)
        || !non_negative(a.rtol)
        || !non_negative(a.loo_rtol)
    {
        return Err(input(
            "--max-evals and --loo-max-evals must be > 0; --tol-m2, --rtol and --loo-rtol >= 0",
        ));
    }
    let spec = ProblemSpec {
        scene: a.scene.clone(),
        sets: a.set.clone(),
        fits: a.fit.clone(),
        data: a.data.clone(),
        match_spec: a.match_spec.clone(),
        measure: a.measure.clone(),
        sd: a.sd.clone(),
        unweighted: a.unweighted,
        exclude: a
            .exclude
            .iter()
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect(),
        engine: a.engine.into(),
    };
    let problem = Problem::new(&spec).map_err(lift)?;
    let opts = FitOptions {
        method: match a.method {
            MethodArg::NelderMead => Method::NelderMead,
            MethodArg::Lm => Method::LevenbergMarquardt,
        },
        max_evals: a.max_evals,
        tol_m2: a.tol_m2,
        rtol: a.rtol,
        loo: !a.no_loo,
        loo_rtol: a.loo_rtol,
        loo_max_evals: a.loo_max_evals,
        jobs: a.jobs.unwrap_or(0),
        ..FitOptions::default()
    };
    let keys: Vec<String> = problem.params.iter().map(|p| p.key.clone()).collect();
    let t0 = Instant::now();
    let weighted = !a.unweighted;
    let report = fit::fit(&problem, &opts, |p: &Progress<'_>| {
        progress(&keys, weighted, p)
    })
    .map_err(lift)?;
    let wall_s = t0.elapsed().as_secs_f64();
    eprintln!(
        "fit done in {wall_s:.1} s: {} evaluations, {} cases ({}; {})",
        report.evaluations, report.cases_run, report.method, report.termination
    );
    if let Some(dir) = &a.out {
        fit::write_outputs(&report, dir).map_err(lift)?;
        eprintln!(
            "wrote {} and {}",
            dir.join(fit::FIT_JSON).display(),
            dir.join(fit::FIT_PNG).display()
        );
    }
    if let Some(path) = &a.plot {
        fit::plot(&report, path).map_err(lift)?;
        eprintln!("wrote {}", path.display());
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

/// One line per objective evaluation. The RMS it shows is the fit's objective, `sqrt(C)`:
/// weighted by 1/sd^2 unless `--unweighted` (the report then gives it beside the plain RMS).
fn progress(keys: &[String], weighted: bool, p: &Progress<'_>) {
    for f in p.failures {
        eprintln!(
            "  case {} failed (point treated as infeasible): {}",
            f.case, f.message
        );
    }
    let at: Vec<String> = keys
        .iter()
        .zip(p.best)
        .map(|(k, v)| format!("{k}={v:.6}"))
        .collect();
    eprintln!(
        "{}: {} evaluations, {} cases; best {} {:.6} m at {}",
        p.phase,
        p.evaluations,
        p.cases,
        if weighted {
            "weighted rms (1/sd^2)"
        } else {
            "rms"
        },
        p.best_rms_m,
        at.join(" ")
    );
    let _ = std::io::stderr().flush();
}

fn print_report(r: &FitReport) {
    println!(
        "fit of {} ({}) to {} ({}), engine {}, {}, {}",
        r.metric,
        r.match_key,
        r.measure_column,
        r.data,
        r.engine,
        r.method,
        if r.weighted {
            "weighted by 1/sd^2"
        } else {
            "unweighted"
        }
    );
    for (k, v) in &r.parameters {
        let s = r.uncertainty.get(k).copied().flatten();
        let bounds = r
            .bounds
            .get(k)
            .map_or("-".to_string(), |[lo, hi]| format!("{lo}:{hi}"));
        println!(
            "  {k} = {v:.6} +- {}   (bounds {bounds})",
            s.map_or("-".to_string(), |s| format!("{s:.6}")),
        );
    }
    // The first column is as wide as its name (the match column's), never cut.
    let w = r
        .rows
        .iter()
        .map(|row| row.match_value.to_string().len())
        .chain([r.match_column.len(), 10])
        .max()
        .unwrap_or(10);
    println!(
        "{:>w$}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}  used",
        r.match_column, "measured", "sd", "predicted", "difference", "loo pred"
    );
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
    for row in &r.rows {
        println!(
            "{:>w$}  {:>10.4}  {:>10}  {:>10.4}  {:>+10.4}  {:>10}  {}",
            row.match_value.to_string(),
            row.measured,
            opt(row.sd),
            row.predicted,
            row.difference,
            opt(row.loo_predicted),
            if row.used { "yes" } else { "no" }
        );
    }
    println!(
        "rms (unweighted) {:.4} m (max |d| {:.4} m) over the rows fitted; {:.4} m (max {:.4} m) over all rows; leave-one-out rms {}",
        r.rms_m,
        r.max_abs_difference_m,
        r.rms_all_m,
        r.max_abs_difference_all_m,
        r.loo_rms_m.map_or("-".to_string(), |v| format!("{v:.4} m"))
    );
    if r.weighted {
        println!(
            "weighted rms (1/sd^2, what the fit minimises and its progress shows) {:.4} m over the rows fitted",
            r.weighted_rms_m
        );
    }
    println!(
        "reproduce: sandhopper run {} {}",
        r.scene,
        r.set
            .iter()
            .map(|s| format!("--set {s}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    if !r.infeasible.is_empty() {
        println!(
            "{} cases failed during the fit (treated as infeasible; see --json)",
            r.infeasible.len()
        );
    }
}
