//! `sandhopper validate`: the validation cases against measured sand experiments
//! (`crates/validate`): `--list`, `--case NAME` (repeatable), `--fast` (the CI subset),
//! `--out DIR` (`report.md`, `report.json`, a PNG per figure; an earlier report is replaced
//! only with `--force`), `--json` (the headline errors). Exits 1 when a case fails or breaks
//! its stated tolerance.

use anyhow::{Context, Result};
use clap::Args;
use sandhopper_validate::{Case, Ctx, ValidateError, all_cases, report};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The files `validate --out DIR` writes (besides the figures).
pub const REPORT_FILES: [&str; 2] = ["report.md", "report.json"];

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Run only this case (repeatable); see --list.
    #[arg(long = "case", value_name = "NAME")]
    pub case: Vec<String>,
    /// List the cases and exit.
    #[arg(long)]
    pub list: bool,
    /// The CI subset: each case's fast variant.
    #[arg(long)]
    pub fast: bool,
    /// Write report.md, report.json and the figures (PNG) into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace an earlier report in --out DIR.
    #[arg(long)]
    pub force: bool,
    /// Print the headline errors as JSON.
    #[arg(long)]
    pub json: bool,
    /// The folder holding scenes/ and validation/ (default: the nearest folder upwards from
    /// the current one that holds both).
    #[arg(long, value_name = "DIR")]
    pub root: Option<PathBuf>,
    /// Worker threads for cases that run many trials (0: all cores; results identical).
    #[arg(long, short = 'j', value_name = "N", value_parser = crate::cmd_sweep::parse_jobs)]
    pub jobs: Option<usize>,
}

fn find_root(given: Option<&Path>) -> Result<PathBuf> {
    let holds = |d: &Path| d.join("validation").is_dir() && d.join("scenes").is_dir();
    if let Some(r) = given {
        if holds(r) {
            return Ok(r.to_path_buf());
        }
        return Err(crate::exit::input(format!(
            "--root {}: holds no validation/ and scenes/ folders; allowed: the repository's root",
            r.display()
        )));
    }
    let cwd = std::env::current_dir().context("the current folder")?;
    cwd.ancestors().find(|d| holds(d)).map(Path::to_path_buf).ok_or_else(|| {
        crate::exit::input(format!(
            "no folder holding validation/ and scenes/ at or above {}; run from the repository or pass --root DIR",
            cwd.display()
        ))
    })
}

fn lift(e: ValidateError) -> anyhow::Error {
    match e {
        ValidateError::UnknownCase { .. } | ValidateError::CaseFile { .. } => {
            crate::exit::input(e.to_string())
        }
        e => anyhow::Error::new(e),
    }
}

pub fn run(a: &ValidateArgs) -> Result<()> {
    let root = find_root(a.root.as_deref())?;
    let all = all_cases(&root).map_err(lift)?;
    if a.list {
        for c in &all {
            println!("{:<22} {}", c.name(), c.title());
        }
        return Ok(());
    }
    let chosen: Vec<Box<dyn Case>> = if a.case.is_empty() {
        all
    } else {
        let allowed: Vec<&str> = all.iter().map(|c| c.name()).collect();
        for n in &a.case {
            if !allowed.contains(&n.as_str()) {
                return Err(lift(ValidateError::UnknownCase {
                    name: n.clone(),
                    allowed: allowed.join(", "),
                }));
            }
        }
        all.into_iter()
            .filter(|c| a.case.iter().any(|n| n == c.name()))
            .collect()
    };
    if let Some(dir) = &a.out {
        crate::exit::check_out_dir(dir, a.force, &REPORT_FILES, "an earlier report")?;
    }
    let ctx = Ctx {
        root,
        fast: a.fast,
        threads: a.jobs.unwrap_or(0),
    };
    let total = chosen.len();
    let terminal = std::io::stderr().is_terminal();
    let rep = report::run(&chosen, &ctx, |k, c, done| match done {
        None if terminal => eprint!("[{}/{total}] {} ...", k + 1, c.name()),
        None => {}
        Some(o) => {
            let verdict = match (&o.error, o.passed) {
                (Some(e), _) => format!("FAILED: {e}"),
                (None, true) => "ok".into(),
                (None, false) => "outside its tolerance".into(),
            };
            if terminal {
                eprintln!(" {verdict} ({:.1} s)", o.wall_s);
            } else {
                eprintln!(
                    "[{}/{total}] {}: {verdict} ({:.1} s)",
                    k + 1,
                    c.name(),
                    o.wall_s
                );
            }
        }
    });
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
        report::write(&rep, dir).with_context(|| format!("--out {}", dir.display()))?;
        eprintln!("wrote {}", dir.join("report.md").display());
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report::headlines_json(&rep))?
        );
    } else if a.out.is_none() {
        print!("{}", report::markdown(&rep));
    }
    eprintln!("{} cases, {:.1} s", rep.cases.len(), rep.wall_s);
    let bad: Vec<&str> = rep
        .cases
        .iter()
        .filter(|c| !c.passed)
        .map(|c| c.name.as_str())
        .collect();
    if !bad.is_empty() {
        anyhow::bail!(
            "{} of {} cases failed or broke their stated tolerance: {}",
            bad.len(),
            rep.cases.len(),
            bad.join(", ")
        );
    }
    Ok(())
}
