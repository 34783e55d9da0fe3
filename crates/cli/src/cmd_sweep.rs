//! `sandhopper sweep SCENE --vary key=LIST_OR_RANGE ...` and `sandhopper sweep-merge DIR...`:
//! thin wrappers around `sandhopper_sweep` (case expansion, ordering, resume, merge), plus
//! the progress bar and the plots.

use crate::exit::{NumericalError, input, lift};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use sandhopper_plot::{Line, LinePlot};
use sandhopper_sweep::{
    self as sweep, CaseRow, Engine, FailureKind, RunKind, Shard, Sweep, SweepOptions, SweepOutcome,
    SweepPlan, Vary,
};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// What evaluates the cases (`--engine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EngineArg {
    /// The 3-D sandbox (rapier bodies, per-facet RFT).
    #[value(name = "3d")]
    ThreeD,
    /// The paper's reduced two-mass model.
    Reduced,
}

impl From<EngineArg> for Engine {
    fn from(e: EngineArg) -> Engine {
        match e {
            EngineArg::ThreeD => Engine::Sandbox,
            EngineArg::Reduced => Engine::Reduced,
        }
    }
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// A varied key: KEY=START:STOP:STEP (inclusive) or KEY=V1,V2,... (repeatable; the cases
    /// are the cartesian product, the first --vary varying slowest).
    #[arg(long = "vary", value_name = "KEY=LIST|START:STOP:STEP")]
    pub vary: Vec<String>,
    /// Override a scene value in every case: --set solver.dt_contact_s=5e-5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Cases run at once (default: all cores; never more than the cores or the cases).
    #[arg(long, short = 'j', value_name = "N", value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// Output directory (default: sweep-<scene name>-<hash> in the current directory, the hash
    /// of the scene's content, --vary, --set and --engine, so that another sweep of the scene
    /// gets its own; the path is printed when the sweep starts).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run a sweep of more than 100000 cases or of more than 30 minutes' estimated wall time
    /// (without it such a sweep stops after printing its estimate).
    #[arg(long)]
    pub yes: bool,
    /// Continue the sweep in DIR: skip the cases recorded in DIR/cases.jsonl, run the rest.
    #[arg(long)]
    pub resume: bool,
    /// Run only the cases i with i % N == I.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// What evaluates each case: `3d`, the 3-D sandbox; `reduced`, the paper's reduced model
    /// with the parameters the scene gives (a hopper scene with a plate stepper).
    #[arg(long, value_enum, default_value = "3d")]
    pub engine: EngineArg,
    /// Print the results as JSON (the content of results.json).
    #[arg(long)]
    pub json: bool,
    /// Plot each metric against the first varied key, one line per value of the others, to
    /// FILE_<metric>.png|.svg.
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Save every case into one Rerun recording, each under `world/cases/NNNN` and
    /// `plots/.../cases/NNNN`.
    #[cfg(feature = "rerun")]
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct SweepMergeArgs {
    /// Shard directories of one sweep (outputs of `sweep --shard I/N`).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Directory for the merged results.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Print the merged results as JSON.
    #[arg(long)]
    pub json: bool,
    /// Plot as `sweep --plot`.
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// `--jobs N` of every command: a whole number >= 1 (0 is refused, exit code 2; the workers
/// are then capped at the cores and the cases, [`sweep::workers`]).
pub(crate) fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1 (leave --jobs out to use every core)".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("expected a whole number >= 1: {e}")),
    }
}

/// Refuse a plot file of another format before anything runs (`sweep`, `fit`).
pub(crate) fn check_plot_path(plot: Option<&Path>) -> Result<()> {
    if let Some(p) = plot {
        let ext = p
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        if !matches!(ext.as_deref(), Some("png" | "svg")) {
            return Err(input(format!(
                "--plot {}: the file must end in .png or .svg",
                p.display()
            )));
        }
    }
    Ok(())
}

pub fn run(a: &SweepArgs) -> Result<()> {
    check_plot_path(a.plot.as_deref())?;
    let varies = a
        .vary
        .iter()
        .map(|v| sweep::parse_vary(v))
        .collect::<Result<Vec<Vary>, _>>()
        .map_err(lift)?;
    let shard = a
        .shard
        .as_deref()
        .map(str::parse::<Shard>)
        .transpose()
        .map_err(lift)?;
    let plan = SweepPlan::new(a.scene.clone(), varies, a.set.clone(), shard)
        .map_err(lift)?
        .with_engine(a.engine.into());
    let jobs = a.jobs.unwrap_or(0);
    // The cost first, before a million cases are loaded.
    let estimate = sweep::estimate::estimate(&plan, jobs).map_err(lift)?;
    eprintln!("sweep: {}", estimate.describe());
    if let Some(why) = estimate.needs_confirmation()
        && !a.yes
    {
        return Err(input(format!(
            "the sweep is large ({why}); add --yes to run it, or run fewer cases (coarser --vary, or --shard I/N on several machines). --yes is asked for above {} cases or {:.0} min of estimated wall time",
            sweep::CONFIRM_CASES,
            sweep::CONFIRM_WALL_S / 60.0
        )));
    }
    let mut opts = SweepOptions::new(a.out.clone());
    opts.jobs = jobs;
    opts.resume = a.resume;
    let prepared = Sweep::prepare(plan, opts).map_err(lift)?;
    let out = prepared.dir().to_path_buf();
    let kind = prepared.kind();
    if prepared.total() > prepared.resumed() {
        eprintln!(
            "writing {}: each case to {} as it finishes, {} and {} once all are done",
            out.display(),
            sweep::CASES_FILE,
            sweep::RESULTS_CSV,
            sweep::RESULTS_JSON
        );
        let resume = resume_command(a.out.is_none().then_some(out.as_path()));
        eprintln!("if interrupted (Ctrl-C), continue with: {resume}");
        say_how_to_continue_on_interrupt(resume);
    }
    #[cfg(feature = "rerun")]
    let (prepared, stream) = match &a.rrd {
        Some(path) => {
            let name = a.scene.display().to_string();
            let stream = std::sync::Arc::new(sandhopper_viz::RrdStream::open(
                &format!("sweep of {name}"),
                sandhopper_viz::Sink::File(path.clone()),
                None,
            )?);
            let s2 = std::sync::Arc::clone(&stream);
            let factory: Box<sweep::RecorderFactory> = Box::new(move |case| {
                let opts = sandhopper_viz::VizOptions {
                    entity_prefix: Some(format!("cases/{:04}", case.index)),
                    ..Default::default()
                };
                Some(Box::new(s2.recorder(opts))
                    as Box<dyn sandhopper_sim::recorder::Recorder + Send>)
            });
            (prepared.with_recorders(factory), Some(stream))
        }
        None => (prepared, None),
    };
    let total = prepared.total();
    let resumed = prepared.resumed();
    if resumed > 0 {
        eprintln!(
            "resuming {}: {resumed} of {total} cases already done",
            out.display()
        );
    }
    let bar = progress_bar(total as u64, resumed as u64);
    let t0 = std::time::Instant::now();
    let outcome = prepared
        .run(&mut |p| {
            bar.set_position(p.done as u64);
            if let Some(f) = &p.row.failure
                && !bar.is_hidden()
            {
                bar.suspend(|| eprintln!("case {} failed: {}", p.row.index, f.message));
            }
        })
        .map_err(lift)?;
    bar.finish_and_clear();
    #[cfg(feature = "rerun")]
    if let Some(stream) = stream {
        let stream = std::sync::Arc::try_unwrap(stream)
            .map_err(|_| anyhow::anyhow!("the recording is still in use"))?;
        stream.close()?;
    }
    eprintln!(
        "{} cases ({} run now, {} resumed) in {:.1} s; wrote {} and {}",
        outcome.rows.len(),
        outcome.ran,
        outcome.resumed,
        t0.elapsed().as_secs_f64(),
        out.join(sweep::RESULTS_CSV).display(),
        out.join(sweep::RESULTS_JSON).display()
    );
    report(&outcome, kind, a.json, a.plot.as_deref())
}

/// This command line with `--resume` (and `--out DIR` when the directory was the default),
/// quoted for a POSIX shell: what continues an interrupted sweep.
fn resume_command(default_out: Option<&Path>) -> String {
    let mut args: Vec<String> = std::env::args_os()
        .map(|x| x.to_string_lossy().into_owned())
        .collect();
    if let Some(dir) = default_out {
        args.push("--out".into());
        args.push(dir.display().to_string());
    }
    if !args.iter().any(|x| x == "--resume") {
        args.push("--resume".into());
    }
    args.iter()
        .map(|x| shell_quote(x))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `x` as one word of a POSIX shell.
fn shell_quote(x: &str) -> String {
    let plain = !x.is_empty()
        && x.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./=:,+@%".contains(c));
    if plain {
        x.to_string()
    } else {
        format!("'{}'", x.replace('\'', "'\\''"))
    }
}

pub fn merge(a: &SweepMergeArgs) -> Result<()> {
    check_plot_path(a.plot.as_deref())?;
    let outcome = sweep::merge(&a.dirs, &a.out).map_err(lift)?;
    eprintln!(
        "merged {} cases from {} directories into {}",
        outcome.rows.len(),
        a.dirs.len(),
        a.out.join(sweep::RESULTS_CSV).display()
    );
    let kind = outcome.kind;
    report(&outcome, kind, a.json, a.plot.as_deref())
}

fn progress_bar(total: u64, done: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40.cyan/blue} {pos}/{len} cases  {per_sec}  elapsed {elapsed}  ETA {eta}",
    ) {
        bar.set_style(style);
    }
    bar.set_position(done);
    bar.reset_eta();
    bar
}

fn report(o: &SweepOutcome, kind: RunKind, json: bool, plot: Option<&Path>) -> Result<()> {
    if let Some(path) = plot {
        plots(path, o, kind)?;
    }
    if json {
        print!("{}", sweep::results_json(&o.manifest, &o.rows));
    } else {
        print_table(o, kind);
    }
    let failed: Vec<&CaseRow> = o.failures().collect();
    for r in &failed {
        if let Some(f) = &r.failure {
            eprintln!(
                "case {} ({}) failed: {}",
                r.index,
                o.manifest
                    .varies
                    .iter()
                    .zip(&r.values)
                    .map(|(v, x)| format!("{}={x}", v.key))
                    .collect::<Vec<_>>()
                    .join(" "),
                f.message
            );
        }
    }
    let numerical = o.count_failures(FailureKind::Numerical);
    if numerical > 0 {
        return Err(anyhow::Error::new(NumericalError(format!(
            "{numerical} of {} cases failed numerically (recorded with complete=false)",
            o.rows.len()
        ))));
    }
    let inputs = o.count_failures(FailureKind::Input);
    if inputs > 0 {
        return Err(input(format!(
            "{inputs} of {} cases could not be built (recorded with complete=false)",
            o.rows.len()
        )));
    }
    if !failed.is_empty() {
        anyhow::bail!(
            "{} of {} cases failed (recorded with complete=false)",
            failed.len(),
            o.rows.len()
        );
    }
    Ok(())
}

/// The console table: the case, its values, the metrics of the scene's kind of run
/// ([`RunKind::shown`]; every metric is in results.csv), the stop reason.
fn print_table(o: &SweepOutcome, kind: RunKind) {
    let keys: Vec<&str> = o.manifest.varies.iter().map(|v| v.key.as_str()).collect();
    let widths: Vec<usize> = keys.iter().map(|k| k.len().max(8)).collect();
    let shown = kind.shown();
    let mut head = format!("{:>6}", "case");
    for (k, w) in keys.iter().zip(&widths) {
        head.push_str(&format!("  {k:>w$}"));
    }
    for m in shown {
        head.push_str(&format!("  {:>15}", m.heading));
    }
    head.push_str("  stop");
    println!("{head}");
    let num = |r: &CaseRow, m: &str| {
        r.metric(m)
            .map_or_else(|| "-".to_string(), |v| format!("{v:.6}"))
    };
    for r in &o.rows {
        let mut line = format!("{:>6}", r.index);
        for (v, w) in r.values.iter().zip(&widths) {
            line.push_str(&format!("  {v:>w$}"));
        }
        for m in shown {
            line.push_str(&format!("  {:>15}", num(r, m.metric)));
        }
        line.push_str(&format!("  {}", r.metrics.stop_reason));
        println!("{line}");
    }
}

/// `FILE.png` -> `FILE_<metric>.png`.
fn metric_path(path: &Path, metric: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}_{metric}.{}", ext.to_string_lossy()),
        None => format!("{stem}_{metric}"),
    };
    path.with_file_name(name)
}

fn plots(path: &Path, o: &SweepOutcome, kind: RunKind) -> Result<()> {
    let varies = &o.manifest.varies;
    let x_key = varies.first().map(|v| v.key.clone()).unwrap_or_default();
    let scene = Path::new(&o.manifest.scene)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    for shown in kind.shown() {
        let (metric, label) = (shown.metric, shown.label);
        let series = sweep::plot_series(varies, &o.rows, metric).map_err(lift)?;
        let fig = LinePlot {
            title: format!("{metric} against {x_key} ({scene})"),
            x_label: x_key.clone(),
            y_label: label.to_string(),
            x_range: None,
            y_range: None,
            lines: series
                .into_iter()
                .map(|s| Line {
                    name: s.label,
                    points: s.points,
                })
                .collect(),
            markers: Vec::new(),
        };
        let file = metric_path(path, metric);
        sandhopper_plot::line_plot(&file, &fig)
            .with_context(|| format!("--plot {}", path.display()))?;
        eprintln!("wrote {}", file.display());
    }
    Ok(())
}

/// On Ctrl-C (SIGINT) or SIGTERM: print the command that continues the sweep, then end with the
/// signal's conventional status (128 + signal). Every finished case is already synced to the
/// journal and the result files are written only once all cases are done, so ending here is
/// the same as being killed: `--resume` continues to byte-identical results.
fn say_how_to_continue_on_interrupt(resume: String) {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            eprintln!(
                "\ninterrupted: the finished cases are kept in the journal; continue with: {resume}"
            );
            std::process::exit(128 + signal);
        }
    });
}
