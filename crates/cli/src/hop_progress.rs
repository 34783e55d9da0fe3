//! `run`'s progress bar per hop of a traverse, on a terminal only (nothing on a pipe, so test
//! and script output stays clean).

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use sandhopper_sim::recorder::{HopRecord, Progress};
use std::io::IsTerminal;

/// One bar per hop: its phases (hop, settling, re-arm), then its record.
pub struct HopBars {
    multi: MultiProgress,
    bar: Option<ProgressBar>,
    hop: usize,
}

impl HopBars {
    /// Bars on stderr when it is a terminal, else `None`.
    pub fn on_terminal() -> Option<HopBars> {
        std::io::stderr().is_terminal().then(|| HopBars {
            multi: MultiProgress::new(),
            bar: None,
            hop: 0,
        })
    }

    fn new_bar(&mut self, hop: usize, of: usize) {
        let bar = self.multi.add(ProgressBar::new(3));
        if let Ok(style) =
            ProgressStyle::with_template("hop {prefix:>4} {bar:20.cyan/blue} {msg}  {elapsed}")
        {
            bar.set_style(style);
        }
        bar.set_prefix(format!("{hop}/{of}"));
        bar.set_message("launch and flight");
        self.bar = Some(bar);
        self.hop = hop;
    }
}

fn finished(bar: &ProgressBar, h: &HopRecord) {
    bar.set_position(3);
    bar.finish_with_message(format!(
        "rise {:.3} m, distance {:.3} m, sinkage {:.1} mm, flight {:.3} s, energy in {:.3} J",
        h.rise_m,
        h.distance_m,
        1e3 * h.max_sinkage_m,
        h.flight_time_s,
        h.energy_in_j
    ));
}

impl Progress for HopBars {
    fn phase(&mut self, hop: usize, of: usize, phase: &str, recorded: Option<&HopRecord>) {
        if let (Some(bar), Some(h)) = (&self.bar, recorded) {
            finished(bar, h);
        }
        match phase {
            "done" => {
                if let (Some(bar), Some(h)) = (&self.bar, recorded)
                    && !bar.is_finished()
                {
                    finished(bar, h);
                }
                if let Some(bar) = &self.bar
                    && !bar.is_finished()
                {
                    bar.abandon_with_message("stopped");
                }
            }
            "hop" if hop != self.hop || self.bar.is_none() => self.new_bar(hop, of),
            "settling" => {
                if let Some(bar) = &self.bar {
                    bar.set_position(1);
                    bar.set_message("settling");
                }
            }
            "re-arm" => {
                // The hop just recorded is finished; the re-arm belongs to the next one.
                self.new_bar(hop, of);
                if let Some(bar) = &self.bar {
                    bar.set_message("re-arm");
                }
            }
            _ => {}
        }
        if self.bar.is_none() {
            self.new_bar(hop.max(1), of);
        }
    }
}
