//! `sandhopper optimize SCENE --param KEY=LO:HI ... --objective METRIC ...`: a derivative-free
//! search over scene keys (argmin's particle swarm, then Nelder-Mead), with constraints and,
//! for two objectives, the Pareto front. Thin: parse, call `sandhopper_optimize`, print.

use crate::cmd_sweep::EngineArg;
use crate::exit::{input, lift};
use anyhow::Result;
use clap::Args;
use sandhopper_optimize::{self as opt, OptimizeOptions, Problem, ProblemSpec, Report};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Scene file (TOML), e.g. scenes/paper_vertical.toml.
    pub scene: PathBuf,
    /// A searched scene key and its range: KEY=LO:HI, e.g. stepper.width_m=0.04:0.12
    /// (repeatable).
    #[arg(long = "param", value_name = "KEY=LO:HI", required = true)]
    pub param: Vec<String>,
    /// The metric to optimise (maximised unless --minimize or METRIC:min); give it twice for
    /// two objectives and their Pareto front, e.g. --objective max_body_rise_m
    /// --objective max_sinkage_m:min.
    #[arg(long = "objective", value_name = "METRIC[:min|:max]", required = true)]
    pub objective: Vec<String>,
    /// Minimise the objectives given without :min or :max.
    #[arg(long)]
    pub minimize: bool,
    /// A constraint on a metric: METRIC<=VALUE or METRIC>=VALUE (repeatable).
    #[arg(long = "constraint", value_name = "METRIC<=VALUE")]
    pub constraint: Vec<String>,
    /// Override a scene value in every evaluation: --set stepper.slope_deg=45 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Most evaluations (distinct points).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub budget: usize,
    /// Seed of the particle swarm.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// What evaluates each point.
    #[arg(long, value_enum, default_value = "3d")]
    pub engine: EngineArg,
    /// Cases run at once (default: all cores; never more than the cores or the cases).
    #[arg(long, short = 'j', value_name = "N", value_parser = crate::cmd_sweep::parse_jobs)]
    pub jobs: Option<usize>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the journal (resume by rerunning the command), evaluations.csv, result.json and
    /// search.png in DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn run(a: &OptimizeArgs) -> Result<()> {
    if a.budget == 0 {
        return Err(input("--budget 0: must be at least 1"));
    }
    let spec = ProblemSpec {
        scene: a.scene.clone(),
        sets: a.set.clone(),
        params: a.param.clone(),
        objectives: a.objective.clone(),
        minimize: a.minimize,
        constraints: a.constraint.clone(),
        engine: a.engine.into(),
    };
    let problem = Problem::new(&spec).map_err(lift)?;
    let opts = OptimizeOptions {
        budget: a.budget,
        seed: a.seed,
        jobs: a.jobs.unwrap_or(0),
        out: a.out.clone(),
    };
    let t0 = Instant::now();
    let report = opt::optimize(&problem, &opts, |p| {
        eprintln!(
            "  {} evaluations ({} from the journal), {} feasible",
            p.evaluations, p.resumed, p.feasible
        );
        let _ = std::io::stderr().flush();
    })
    .map_err(lift)?;
    eprintln!(
        "optimize done in {:.1} s: {} evaluations ({} from the journal, {} failed)",
        t0.elapsed().as_secs_f64(),
        report.evaluations,
        report.resumed,
        report.failed
    );
    if let Some(dir) = &a.out {
        eprintln!("wrote {}", dir.display());
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

fn print_report(r: &Report) {
    println!(
        "optimize {} on {} (engine {}, {} evaluations, {} feasible, seed {})",
        r.objectives.join(", "),
        r.scene,
        r.engine,
        r.evaluations,
        r.feasible,
        r.seed
    );
    if !r.constraints.is_empty() {
        println!("  subject to {}", r.constraints.join(", "));
    }
    println!("best (evaluation {}):", r.best_evaluation);
    for (k, v) in &r.best {
        println!("  {k} = {v}");
    }
    for (m, v) in &r.best_metrics {
        println!("  {m} = {v}");
    }
    if let Some(front) = &r.front {
        println!("Pareto front ({} points):", front.len());
        for f in front {
            let p: Vec<String> = f
                .params
                .iter()
                .map(|(k, v)| format!("{k}={v:.6}"))
                .collect();
            let o: Vec<String> = f
                .objectives
                .iter()
                .map(|(k, v)| format!("{k}={v:.6}"))
                .collect();
            println!(
                "  #{:<4} {}  ->  {}",
                f.evaluation,
                p.join(" "),
                o.join(" ")
            );
        }
    }
    println!("reproduce: {}", r.reproduce);
}
