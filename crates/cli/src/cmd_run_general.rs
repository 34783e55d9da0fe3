//! `sandhopper run SCENE` for a general scene (`[[body]]`, `[[joint]]`, `[[drive]]`): the run
//! to `stop.t_max_s`, its summary (`bodies`, `joints`, the energy books) printed or as JSON,
//! `--out DIR` with `history.csv` and `summary.json`, `--rrd FILE`, `--spawn` or `--connect`
//! with the bodies, joints, stress and plots drawn for Rerun (`sandhopper_viz::GeneralRecorder`).

use crate::cmd_run::RunArgs;
use crate::exit::NumericalError;
use anyhow::{Context, Result};
use sandhopper_sim::assembly::{
    GeneralOptions, GeneralRun, GeneralSummary, run_general_watched, write_general,
};
use sandhopper_sim::{SimError, output};

/// Whether `a.scene` is a general scene (an unreadable file is not: the hopper's loader says
/// why).
pub fn is_general(a: &RunArgs) -> bool {
    std::fs::read_to_string(&a.scene).is_ok_and(|t| sandhopper_scene::scene::is_general(&t))
}

pub fn run(a: &RunArgs) -> Result<()> {
    // Everything the user gave is checked before any file or directory is created.
    let lg = sandhopper_scene::scene::load_general(&a.scene, &a.set).map_err(SimError::from)?;
    for n in lg.robot.iter().flat_map(|r| &r.notes) {
        eprintln!("note: {n}");
    }
    let built = GeneralRun::new(&lg)?;
    if let Some(dir) = &a.out
        && dir.exists()
        && !dir.is_dir()
    {
        return Err(crate::exit::input(format!(
            "--out {}: exists and is not a directory; allowed: a directory (created if missing)",
            dir.display()
        )));
    }
    crate::viz_args::check_paths(&a.viz, a.force)?;
    let mut recorder = crate::viz_args::general_recorder(&a.viz, &lg)?;
    if let Some(dir) = &a.out {
        output::prepare_dir(dir).with_context(|| format!("--out {}", dir.display()))?;
    }
    let t0 = std::time::Instant::now();
    let run = run_general_watched(
        &lg,
        built,
        GeneralOptions {
            record_history: a.out.is_some(),
        },
        &mut |r| {
            if let Some(rec) = recorder.as_mut() {
                rec.frame(r);
            }
        },
    );
    // The recording is closed (complete, renamed into place) whatever the run's end.
    crate::viz_args::finish_general(recorder)?;
    let result = match run {
        Ok(r) => r,
        Err(e @ SimError::Numerical { .. }) => {
            return Err(anyhow::Error::new(NumericalError(e.to_string())));
        }
        Err(e) => return Err(e.into()),
    };
    if let Some(dir) = &a.out {
        write_general(dir, &result).with_context(|| format!("--out {}", dir.display()))?;
        eprintln!(
            "wrote {} and {}",
            dir.join("history.csv").display(),
            dir.join("summary.json").display()
        );
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&result.summary)?);
    } else {
        print_summary(&result.summary);
    }
    eprintln!(
        "{} steps, {:.3} s simulated, {:.3} s wall",
        result.summary.steps,
        result.summary.end_time_s,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

fn v(a: &[f64]) -> String {
    let p: Vec<String> = a.iter().map(|x| format!("{x:.6}")).collect();
    format!("[{}]", p.join(", "))
}

pub fn print_summary(s: &GeneralSummary) {
    println!("scene                      {}", s.scene);
    println!("law                        {}", s.law);
    println!(
        "stopped                    {} at {:.6} s",
        s.stop_reason, s.end_time_s
    );
    for (name, b) in &s.bodies {
        println!(
            "body {name}: position {} m, velocity {} m/s, max rise {:.6} m, max sinkage {:.6} m, mean sand force {} N",
            v(&b.position_m),
            v(&b.velocity_m_per_s),
            b.max_rise_m,
            b.max_sinkage_m,
            v(&b.mean_sand_force_n)
        );
    }
    for (name, j) in &s.joints {
        println!(
            "joint {name}: position {:.6}, velocity {:.6}, peak force {:.6} N",
            j.position, j.velocity, j.peak_force
        );
    }
    if let Some(h) = &s.hop {
        println!(
            "hop (the hopper's stages): max body rise {:.6} m",
            h.max_body_rise_m
        );
    }
    let e = &s.energy;
    println!(
        "energy books (J):  kinetic {:.6}  potential {:.6}  sand work {:.6}  drives {:.6}  springs {:.6}  damper {:.6}  energy in {:.6}  residual {:.3e} ({:.3} % of energy in)",
        e.kinetic_j,
        e.potential_j,
        e.sand_work_j,
        e.drive_work_j,
        e.spring_work_j,
        e.damper_j,
        e.energy_in_j,
        e.residual_j,
        if e.energy_in_j > 0.0 {
            100.0 * e.residual_j / e.energy_in_j
        } else {
            0.0
        }
    );
}
