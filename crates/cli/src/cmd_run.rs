//! `sandhopper run SCENE`: one 3-D run to its stop condition.

use crate::exit::NumericalError;
use anyhow::{Context, Result};
use clap::Args;
use sandhopper_scene::scene::Scene;
use sandhopper_sim::run::{RunOptions, RunResult, Summary};
use sandhopper_sim::{SimError, cost, output, run};
use std::path::PathBuf;

/// The files `run --out DIR` writes; an earlier run's are replaced only with `--force`.
pub const RUN_FILES: [&str; 5] = [
    "history.csv",
    "summary.json",
    "foot_loads.ply",
    "foot_loads.csv",
    "mount.csv",
];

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
    /// Write history.csv and summary.json into DIR (refused if DIR holds an earlier run's
    /// outputs, unless --force).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace the outputs of an earlier run in --out DIR (and an existing --rrd file).
    #[arg(long)]
    pub force: bool,
    /// Start a run estimated beyond 1e8 steps or 30 min of wall time (the estimate is printed
    /// first; `sandhopper check` prints it too).
    #[arg(long)]
    pub yes: bool,
    #[command(flatten)]
    pub viz: crate::viz_args::VizArgs,
}

pub fn run(a: &RunArgs) -> Result<()> {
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
    let facets = world
        .bodies
        .first()
        .map_or(0, |b| b.mesh.triangles.len() as u64);
    let estimate = cost::run_estimate(&ls, facets);
    let beyond = estimate.beyond_limit();
    if let Some(why) = &beyond
        && !a.yes
    {
        return Err(crate::exit::input(format!(
            "{}: this run is estimated at {}: {why}; pass --yes to start it, or shorten stop.t_max_s or lengthen solver.dt_contact_s and solver.dt_flight_s",
            a.scene.display(),
            estimate.describe()
        )));
    }
    if let Some(dir) = &a.out {
        crate::exit::check_out_dir(dir, a.force, &RUN_FILES, "the outputs of an earlier run")?;
    }
    if beyond.is_some() || estimate.wall_s > cost::TELL_WALL_S {
        eprintln!("note: estimate: {}", estimate.describe());
    }
    crate::viz_args::check_paths(&a.viz, a.force)?;
    let mut recorder = crate::viz_args::recorder(&a.viz, &ls)?;
    if let Some(dir) = &a.out {
        output::prepare_dir(dir).with_context(|| format!("--out {}", dir.display()))?;
    }
    let t0 = std::time::Instant::now();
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
    // The summary and the files first: a recording that cannot be finished loses no result.
    let written = report(a, &ls.scene, &result);
    let recorded = crate::viz_args::finish(recorder);
    let written = written.and(recorded);
    let wall = t0.elapsed();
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

fn report(a: &RunArgs, sc: &Scene, r: &RunResult) -> Result<()> {
    if let Some(dir) = &a.out {
        // With --force, an earlier run's foot loads must not sit beside this run's summary.
        if r.foot_loads.is_none() {
            for f in &RUN_FILES[2..] {
                match std::fs::remove_file(dir.join(f)) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => {
                        return Err(anyhow::Error::new(e))
                            .with_context(|| format!("--out {}", dir.join(f).display()));
                    }
                }
            }
        }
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
        print_summary(&r.summary, sc);
    }
    Ok(())
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map(|x| format!("{x:.6} {unit}"))
        .unwrap_or_else(|| "-".into())
}

/// The printed summary, for what the scene's kind of run is about: a drag (`[motion]`) its
/// mean forces over the averaging window; a traverse (`[traverse]`) its hop table and the totals
/// that follow from it; a hop its rise, sinkage, apex and energy books. `summary.json` and
/// `--json` hold every field whatever the kind.
pub fn print_summary(s: &Summary, sc: &Scene) {
    println!("scene                      {}", s.scene);
    println!("law                        {}", s.law);
    println!(
        "stopped                    {} at t = {:.6} s{}",
        s.stop_reason,
        s.end_time_s,
        if s.complete { "" } else { " (incomplete)" }
    );
    match (&sc.motion, &s.traverse) {
        (Some(m), _) => print_drag(s, m),
        (None, Some(t)) => print_traverse(s, t),
        (None, None) => print_hop(s),
    }
    for n in &s.notes {
        println!("note: {n}");
    }
}

/// A prescribed motion: the mean sand force over the window, as drag (against the motion),
/// side force (horizontal, across it: along `z x v`) and vertical force.
fn print_drag(s: &Summary, m: &sandhopper_scene::scene::Motion) {
    let v = m.velocity_m_per_s;
    println!(
        "prescribed motion          [{}, {}, {}] m/s, stepper {:.6} m deep at most",
        v[0], v[1], v[2], s.max_sinkage_m
    );
    println!(
        "averaged over              [{}, {:.6}] s",
        m.average_from_s, s.end_time_s
    );
    match (s.mean_sand_force_n, s.mean_drag_force_n) {
        (Some(f), Some(d)) => {
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            // z x v, horizontal and across the motion (left of it seen from above).
            let (ax, ay) = (-v[1], v[0]);
            let across = (ax * ax + ay * ay).sqrt();
            let side = if across > 0.0 && speed > 0.0 {
                (f[0] * ax + f[1] * ay) / across
            } else {
                0.0
            };
            println!("mean drag force            {d:.6} N (against the motion)");
            println!("mean side force            {side:.6} N (horizontal, along z x v)");
            println!("mean vertical force        {:.6} N", f[2]);
            println!(
                "mean sand force            [{:.6}, {:.6}, {:.6}] N",
                f[0], f[1], f[2]
            );
        }
        _ => println!("mean drag force            - (no step in the window)"),
    }
    print_foot_loads(s);
}

/// Hop after hop: the hop table, and the totals of the same hops.
fn print_traverse(s: &Summary, t: &sandhopper_sim::run::TraverseSummary) {
    let highest = t.hops.iter().map(|h| h.rise_m).fold(f64::NAN, f64::max);
    let deepest = t
        .hops
        .iter()
        .map(|h| h.max_sinkage_m)
        .fold(f64::NAN, f64::max);
    let hops_distance: f64 = t.hops.iter().map(|h| h.distance_m).sum();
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
    println!("hops                       {}", t.hops.len());
    println!("highest hop rise           {highest:.6} m");
    println!("deepest hop sinkage        {deepest:.6} m");
    println!("hop distances, summed      {hops_distance:.6} m (launch to touchdown)");
    println!(
        "total distance             {:.6} m (start to end, straight)",
        t.total_distance_m
    );
    println!(
        "cost of transport          {}",
        t.cost_of_transport
            .map(|c| format!("{c:.4}"))
            .unwrap_or_else(|| "-".into())
    );
    println!("stuck                      {}", t.stuck);
    print_books(s);
}

/// One hop: rise, apex, sinkage, the energy books.
fn print_hop(s: &Summary) {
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
    print_foot_loads(s);
    print_books(s);
}

fn print_foot_loads(s: &Summary) {
    if let (Some(p), Some(f), Some(m)) = (
        s.peak_pressure_pa,
        s.peak_mount_force_n,
        s.peak_mount_moment_n_m,
    ) {
        println!("peak pressure on the foot  {p:.6e} Pa");
        println!("peak mount force           {f:.6} N");
        println!("peak mount moment          {m:.6} N m");
    }
}

fn print_books(s: &Summary) {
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
}
