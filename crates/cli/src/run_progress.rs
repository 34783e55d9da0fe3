//! `run`'s progress bar for a run that is not a traverse: simulated time against
//! `stop.t_max_s`, steps and steps per second, on a terminal only, and only once the run has
//! taken more than [`SHOW_AFTER`] (a hop of the shipped scenes ends before it shows).

use crate::hop_progress::HopBars;
use indicatif::{ProgressBar, ProgressStyle};
use sandhopper_scene::scene::Scene;
use sandhopper_sim::recorder::{HopRecord, Progress};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Wall time after which the bar appears.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);
/// Steps between two looks at the clock.
const EVERY: u64 = 64;

/// A bar of simulated time.
pub struct TimeBar {
    t_max_s: f64,
    started: Instant,
    bar: Option<ProgressBar>,
}

impl TimeBar {
    /// A bar on stderr when it is a terminal, else `None`.
    pub fn on_terminal(t_max_s: f64) -> Option<TimeBar> {
        std::io::stderr().is_terminal().then(|| TimeBar {
            t_max_s,
            started: Instant::now(),
            bar: None,
        })
    }
}

/// The bar is cleared when the run ends (its own lines follow).
impl Drop for TimeBar {
    fn drop(&mut self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Progress for TimeBar {
    fn phase(&mut self, _hop: usize, _of: usize, _phase: &str, _recorded: Option<&HopRecord>) {}

    fn step(&mut self, t_s: f64, steps: u64) {
        if !steps.is_multiple_of(EVERY) {
            return;
        }
        let elapsed = self.started.elapsed();
        if self.bar.is_none() && elapsed >= SHOW_AFTER {
            // Milliseconds of simulated time as the bar's units.
            let bar = ProgressBar::new((self.t_max_s * 1e3).ceil().max(1.0) as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "t {pos:>6}/{len} ms {bar:30.cyan/blue} {msg}  {elapsed}",
            ) {
                bar.set_style(style);
            }
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position((t_s * 1e3) as u64);
            bar.set_message(format!(
                "{steps} steps, {:.0} steps/s",
                steps as f64 / elapsed.as_secs_f64().max(1e-9)
            ));
        }
    }
}

/// The bars of a run: per hop for a traverse, of simulated time otherwise.
pub enum Bars {
    Hops(HopBars),
    Time(TimeBar),
}

impl Bars {
    /// The run's bars on a terminal, else `None`.
    pub fn on_terminal(scene: &Scene) -> Option<Bars> {
        if scene.traverse.is_some() {
            HopBars::on_terminal().map(Bars::Hops)
        } else {
            TimeBar::on_terminal(scene.stop.t_max_s).map(Bars::Time)
        }
    }
}

impl Progress for Bars {
    fn phase(&mut self, hop: usize, of: usize, phase: &str, recorded: Option<&HopRecord>) {
        if let Bars::Hops(b) = self {
            b.phase(hop, of, phase, recorded);
        }
    }

    fn step(&mut self, t_s: f64, steps: u64) {
        if let Bars::Time(b) = self {
            b.step(t_s, steps);
        }
    }
}
