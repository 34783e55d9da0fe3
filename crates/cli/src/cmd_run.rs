//! `sandhopper run SCENE`: one 3-D run to its stop condition.

use crate::exit::NumericalError;
use anyhow::{Context, Result};
use clap::Args;
use sandhopper_sim::run::{RunOptions, RunResult, Summary};
use sandhopper_sim::{SimError, output, run};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML), e.g. scenes/paper_vertical.toml.
    pub scene: PathBuf,
    /// Override a scene value: --set stepper.slope_deg=45 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write history.csv and summary.json into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub viz: crate::viz_args::VizArgs,
}

pub fn run(a: &RunArgs) -> Result<()> {
    // A general scene (`[[body]]`, `[[joint]]`, `[[drive]]`) has its own run.
    if crate::cmd_run_general::is_general(a) {
        return crate::cmd_run_general::run(a);
    }
    // Everything the user gave is checked (scene, overrides, meshes, --out) before any file
    // or directory is created.
    let (ls, world, notes) = crate::cmd_check::load_and_build(&a.scene, &a.set)?;
    crate::cmd_check::print_notes(
        &notes
            .iter()
            .filter(|n| n.starts_with("warning: "))
            .cloned()
            .collect::<Vec<_>>(),
        false,
    );
    if let Some(dir) = &a.out {
        if dir.exists() && !dir.is_dir() {
            return Err(crate::exit::input(format!(
                "--out {}: exists and is not a directory; allowed: a directory (created if missing)",
                dir.display()
            )));
        }
        output::prepare_dir(dir).with_context(|| format!("--out {}", dir.display()))?;
    }
    let t0 = std::time::Instant::now();
    let mut recorder = crate::viz_args::recorder(&a.viz, &ls)?;
    // A bar per hop of a traverse; a bar of simulated time for any other run that lasts.
    let mut bars = crate::run_progress::Bars::on_terminal(&ls.scene);
    let result = run::run_built(
        &ls,
        world,
        &notes,
        RunOptions {
            record_history: a.out.is_some() || a.viz.wants_history(),
            recorder: recorder
                .as_deref_mut()
                .map(|r| r as &mut dyn sandhopper_sim::recorder::Recorder),
            progress: bars
                .as_mut()
                .map(|b| b as &mut dyn sandhopper_sim::recorder::Progress),
            ..Default::default()
        },
    )?;
    drop(bars);
    crate::viz_args::finish(recorder)?;
    let wall = t0.elapsed();
    let written = report(a, &result);
    eprintln!(
        "{} steps, {:.3} s simulated, {:.3} s wall",
        result.summary.steps,
        result.summary.end_time_s,
        wall.as_secs_f64()
    );
    match (result.error, written) {
        (None, written) => written,
        (Some(e), written) => {
            let outputs = match (&a.out, &written) {
                (Some(dir), Ok(())) => format!(
                    "Outputs up to this point: {} and {} (\"complete\": false)",
                    dir.join("history.csv").display(),
                    dir.join("summary.json").display()
                ),
                (Some(_), Err(w)) => format!(
                    "The outputs could not be written: {}",
                    crate::exit::message(w)
                ),
                (None, _) => {
                    "No outputs: rerun with --out DIR to keep the history up to this point".into()
                }
            };
            Err(anyhow::Error::new(NumericalError(numerical_message(
                &e, &outputs,
            ))))
        }
    }
}

/// One message for a run that went wrong: when, which body, what, a hint, where the outputs are.
fn numerical_message(e: &SimError, outputs: &str) -> String {
    match e {
        SimError::Numerical {
            t_s,
            body,
            quantity,
            hint,
        } => format!(
            "the run went wrong at t = {t_s:.6} s: {body}: {quantity}. Hint: {hint}. {outputs}"
        ),
        other => format!("{other}. {outputs}"),
    }
}

fn report(a: &RunArgs, r: &RunResult) -> Result<()> {
    if let Some(dir) = &a.out {
        output::write_run(dir, &r.summary, &r.history)
            .with_context(|| format!("--out {}", dir.display()))?;
        eprintln!(
            "wrote {} and {}",
            dir.join("history.csv").display(),
            dir.join("summary.json").display()
        );
        if let Some(f) = &r.foot_loads {
            sandhopper_sim::foot_loads_files::write_foot_loads(dir, f)
                .with_context(|| format!("--out {}", dir.display()))?;
            eprintln!(
                "wrote {}, {} and {}",
                dir.join("foot_loads.ply").display(),
                dir.join("foot_loads.csv").display(),
                dir.join("mount.csv").display()
            );
        }
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r.summary)?);
    } else {
        print_summary(&r.summary);
    }
    Ok(())
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map(|x| format!("{x:.6} {unit}"))
        .unwrap_or_else(|| "-".into())
}

pub fn print_summary(s: &Summary) {
    println!("scene                      {}", s.scene);
    println!("law                        {}", s.law);
    println!(
        "stopped                    {}{}",
        s.stop_reason,
        if s.complete { "" } else { " (incomplete)" }
    );
    println!("max body rise              {:.6} m", s.max_body_rise_m);
    println!("apex time                  {}", opt(s.apex_time_s, "s"));
    println!("release (lock) time        {}", opt(s.release_time_s, "s"));
    println!("max sinkage                {:.6} m", s.max_sinkage_m);
    println!(
        "horizontal displacement    {:.6} m",
        s.horizontal_displacement_m
    );
    println!(
        "body tilt at apex          {:.4} deg",
        s.body_tilt_at_apex_deg
    );
    if let Some(d) = s.mean_drag_force_n {
        println!("mean drag force            {d:.6} N");
    }
    if let (Some(p), Some(f), Some(m)) = (
        s.peak_pressure_pa,
        s.peak_mount_force_n,
        s.peak_mount_moment_n_m,
    ) {
        println!("peak pressure on the foot  {p:.6e} Pa");
        println!("peak mount force           {f:.6} N");
        println!("peak mount moment          {m:.6} N m");
    }
    let e = &s.energy;
    println!(
        "energy books (J):  spring {:.6}  kinetic {:.6}  potential {:.6}  damper {:.6}  sand work {:.6}  lock loss {:.6}  residual {:.3e} ({:.3} % of spring)",
        e.spring_j,
        e.kinetic_j,
        e.potential_j,
        e.damper_j,
        e.sand_work_j,
        e.lock_loss_j,
        e.residual_j,
        if e.spring_j > 0.0 {
            100.0 * e.residual_j / e.spring_j
        } else {
            0.0
        }
    );
    if let (Some(a), Some(b)) = (e.actuator_in_j, e.actuator_absorbed_j) {
        let e_in = e.energy_in_j();
        println!(
            "actuators (J):  put in {a:.6}  taken back {b:.6}  energy in {e_in:.6}  residual {:.3} % of energy in",
            if e_in > 0.0 {
                100.0 * e.residual_j / e_in
            } else {
                0.0
            }
        );
    }
    if let Some(t) = &s.traverse {
        // With footprints, the depth of each hop's crater as a last column.
        let craters = t.hops.iter().any(|h| h.crater_depth_m.is_some());
        println!(
            "hop  rise (m)  distance (m)  max sinkage (m)  flight (s)  energy in (J){}",
            if craters { "  crater (m)" } else { "" }
        );
        for (k, h) in t.hops.iter().enumerate() {
            let crater = match (craters, h.crater_depth_m) {
                (true, Some(d)) => format!("  {d:>10.4}"),
                (true, None) => format!("  {:>10}", "-"),
                (false, _) => String::new(),
            };
            println!(
                "{:>3}  {:>8.4}  {:>12.4}  {:>15.4}  {:>10.4}  {:>13.4}{crater}",
                k + 1,
                h.rise_m,
                h.distance_m,
                h.max_sinkage_m,
                h.flight_time_s,
                h.energy_in_j
            );
        }
        println!("total distance             {:.6} m", t.total_distance_m);
        println!(
            "cost of transport          {}",
            t.cost_of_transport
                .map(|c| format!("{c:.4}"))
                .unwrap_or_else(|| "-".into())
        );
        println!("stuck                      {}", t.stuck);
    }
    for n in &s.notes {
        println!("note: {n}");
    }
}
