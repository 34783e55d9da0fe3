//! `sandhopper run SCENE` for a testbed scene (`[wheel_testbed]`): the run to `stop.t_max_s`
//! and its summary (the sand's forces on the wheel, its sinkage and slip, averaged over the
//! steady window, and the general world's summary under `general`) printed or as JSON;
//! `--out DIR` writes `history.csv` (the general world's) and `summary.json`.

use crate::cmd_run::RunArgs;
use crate::exit::NumericalError;
use anyhow::{Context, Result};
use sandhopper_sim::assembly::{run_wheel_recorded, write_general};
use sandhopper_sim::{SimError, output};

/// Whether `a.scene` is a testbed scene (an unreadable file is not: the hopper's loader says
/// why).
pub fn is_wheel(a: &RunArgs) -> bool {
    std::fs::read_to_string(&a.scene).is_ok_and(|t| sandhopper_scene::scene::is_wheel_testbed(&t))
}

pub fn run(a: &RunArgs) -> Result<()> {
    let lw =
        sandhopper_scene::scene::load_wheel_testbed(&a.scene, &a.set).map_err(SimError::from)?;
    if a.viz.wants_history() {
        return Err(crate::exit::input(
            "--rerun/--save-rrd: the viewer does not draw the wheel testbed yet; run without it",
        ));
    }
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
    let (s, general) = match run_wheel_recorded(&lw, a.out.is_some()) {
        Ok(r) => r,
        Err(e @ SimError::Numerical { .. }) => {
            return Err(anyhow::Error::new(NumericalError(e.to_string())));
        }
        Err(e) => return Err(e.into()),
    };
    // The testbed's averages, and the general world's summary under `general`.
    let mut value = serde_json::to_value(&s)?;
    if let Some(m) = value.as_object_mut() {
        m.insert("general".into(), serde_json::to_value(&general.summary)?);
        m.insert("complete".into(), serde_json::Value::Bool(true));
    }
    let json = serde_json::to_string_pretty(&value)?;
    if let Some(dir) = &a.out {
        write_general(dir, &general).with_context(|| format!("--out {}", dir.display()))?;
        let path = dir.join("summary.json");
        std::fs::write(&path, format!("{json}\n"))
            .with_context(|| format!("--out {}", dir.display()))?;
        eprintln!(
            "wrote {} and {}",
            dir.join("history.csv").display(),
            path.display()
        );
    }
    if a.json {
        println!("{json}");
    } else {
        println!("scene                      {}", s.scene);
        println!("law                        {}", s.law);
        println!(
            "drawbar                    {:.6} N (along the travel)",
            s.drawbar_n
        );
        println!(
            "side force                 {:.6} N (across the travel)",
            s.side_force_n
        );
        println!("load                       {:.6} N", s.load_n);
        println!("sinkage                    {:.6} m", s.sinkage_m);
        println!("slip                       {:.6}", s.slip);
        println!(
            "wheel frame                {:.6} N along the heading, {:.6} N along the axle",
            s.longitudinal_force_n, s.lateral_force_n
        );
        println!(
            "averaged                   {:.3} s to {:.3} s",
            s.average_from_s, s.end_time_s
        );
    }
    eprintln!(
        "{} steps, {:.3} s simulated, {:.3} s wall, wheel of {} facets",
        s.steps,
        s.end_time_s,
        t0.elapsed().as_secs_f64(),
        s.wheel_facets
    );
    Ok(())
}
