//! `sandhopper compare SCENE --stepper A.toml --stepper B.toml ...`: steppers on the same
//! hopper, sand and Table 2 angles; a table, `--plot FIG.png`, `--out DIR` (compare.csv).
//! Thin: parse, call `sandhopper_optimize::compare`, print.

use crate::exit::lift;
use anyhow::Result;
use clap::Args;
use sandhopper_optimize::compare;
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
    /// Cases run at once (default: all cores).
    #[arg(long, short = 'j', value_name = "N")]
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
    let c = compare(&a.scene, &a.set, &a.stepper, a.jobs.unwrap_or(0)).map_err(lift)?;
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
        return Ok(());
    }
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
    Ok(())
}
