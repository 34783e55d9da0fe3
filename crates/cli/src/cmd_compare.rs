//! `sandhopper compare SCENE --stepper A.toml --stepper B.toml ...`: steppers on the same
//! hopper, sand and Table 2 angles; a table, `--plot FIG.png`, `--out DIR` (compare.csv).
//! Thin: parse, call `sandhopper_optimize::compare`, print.

use crate::exit::{NumericalError, input, lift};
use anyhow::Result;
use clap::Args;
use sandhopper_optimize::compare::{self, Comparison};
use sandhopper_sweep::FailureKind;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scene file (TOML) with the hopper and the sand, e.g. scenes/paper_vertical.toml.
    pub scene: PathBuf,
    /// A stepper file: TOML with a [stepper] table whose keys replace the scene's
    /// (repeatable), e.g. scenes/steppers/paper_plate.toml.
    #[arg(long = "stepper", value_name = "FILE.toml", required = true)]
    pub stepper: Vec<PathBuf>,
    /// Override a scene value in every case (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Cases run at once (default: all cores; never more than the cores or the cases).
    #[arg(long, short = 'j', value_name = "N", value_parser = crate::cmd_sweep::parse_jobs)]
    pub jobs: Option<usize>,
    /// Print the comparison as JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw the rise against the angle, one line per stepper, to FIG.png or FIG.svg.
    #[arg(long, value_name = "FIG.png")]
    pub plot: Option<PathBuf>,
    /// Write DIR/compare.csv.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn run(a: &CompareArgs) -> Result<()> {
    crate::cmd_sweep::check_plot_path(a.plot.as_deref())?;
    let c = compare::compare(&a.scene, &a.set, &a.stepper, a.jobs.unwrap_or(0)).map_err(lift)?;
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir)?;
        let p = dir.join("compare.csv");
        sandhopper_sim::output::write_atomic(&p, c.csv().as_bytes())?;
        eprintln!("wrote {}", p.display());
    }
    if let Some(p) = &a.plot {
        c.plot(p).map_err(lift)?;
        eprintln!("wrote {}", p.display());
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&c)?);
    } else {
        print_table(&c);
    }
    failed(&c)
}

/// A comparison with failed cases is not a success: exit 3 when a case went numerically
/// wrong, 2 when a case's scene could not be built, else 1 (the table and files are written
/// first, the failed rows marked).
fn failed(c: &Comparison) -> Result<()> {
    let failed: Vec<_> = c.failures().collect();
    if failed.is_empty() {
        return Ok(());
    }
    let total = c.rows.len();
    let what = if failed.len() == total {
        format!("every case failed ({total} of {total})")
    } else {
        format!("{} of {total} cases failed", failed.len())
    };
    let kind = |k: FailureKind| failed.iter().any(|r| r.failure_kind == Some(k));
    let msg = format!("compare: {what}; the failed rows say why");
    if kind(FailureKind::Numerical) {
        Err(anyhow::Error::new(NumericalError(msg)))
    } else if kind(FailureKind::Input) {
        Err(input(msg))
    } else {
        Err(anyhow::anyhow!(msg))
    }
}

fn print_table(c: &Comparison) {
    print!("{:<40} {:>9}", "stepper", "phi_deg");
    for col in &c.columns {
        print!(" {:>26}", col);
    }
    println!();
    for r in &c.rows {
        print!("{:<40} {:>9}", r.stepper, r.slope_deg);
        for v in &r.values {
            print!(" {:>26}", v.map_or("-".to_string(), |x| format!("{x:.5}")));
        }
        if let Some(f) = &r.failure {
            print!("  failed: {f}");
        }
        println!();
    }
}
