//! What a sweep will cost, told before it starts (and before its cases are loaded, which for a
//! million cases alone takes minutes): the cases, the workers, and a time per case from
//! `sandhopper_sim::cost` (the per-step figure `check` prints).
//!
//! A sweep needs confirmation (`sweep --yes`) when it has more than [`CONFIRM_CASES`] cases or
//! its estimated wall time is over [`CONFIRM_WALL_S`]: beyond what one expects of a command
//! that starts at once.
//!
//! | engine | time per case |
//! |---|---|
//! | 3-D | [`sandhopper_sim::cost::Estimate::s_for`] of [`SAND_S_PER_HOP`] per hop (1, or `traverse.hops`), at most `stop.t_max_s`; none for a mesh-file stepper (its size is known once it is read) |
//! | reduced | [`REDUCED_CASE_S`] |
//!
//! The figures are estimates of the order of magnitude for the reference machine (2 cores), not
//! bounds.

use crate::engine_kind::Engine;
use crate::error::SweepError;
use crate::plan::SweepPlan;
use sandhopper_scene::scene::LoadedScene;

/// Above this many cases a sweep waits for `--yes`.
pub const CONFIRM_CASES: usize = 100_000;
/// Above this estimated wall time, s, a sweep waits for `--yes`: the limit of one run
/// (`sandhopper run`), 30 minutes.
pub const CONFIRM_WALL_S: f64 = sandhopper_sim::cost::CONFIRM_WALL_S;
/// Time in the sand assumed for one hop, s: the push-off of the paper's hopper takes
/// 0.05-0.1 s of simulated time, landings about as long.
pub const SAND_S_PER_HOP: f64 = 0.1;
/// Time of one case of the reduced model, s (the paper's hop: about a millisecond).
pub const REDUCED_CASE_S: f64 = 1e-3;

/// The cost of a sweep (of its shard).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepEstimate {
    /// Cases of this run (shard).
    pub cases: usize,
    /// Worker threads they run on.
    pub workers: usize,
    /// Time of one case on one core, s (`None`: not known before the case is built).
    pub case_s: Option<f64>,
}

impl SweepEstimate {
    /// Core time of all cases, s.
    pub fn cpu_s(&self) -> Option<f64> {
        self.case_s.map(|c| c * self.cases as f64)
    }

    /// Wall time on the workers, s.
    pub fn wall_s(&self) -> Option<f64> {
        self.cpu_s().map(|c| c / self.workers.max(1) as f64)
    }

    /// Why the sweep should wait for `--yes`, if it should.
    pub fn needs_confirmation(&self) -> Option<String> {
        if self.cases > CONFIRM_CASES {
            return Some(format!("{} cases, more than {CONFIRM_CASES}", self.cases));
        }
        match self.wall_s() {
            Some(w) if w > CONFIRM_WALL_S => Some(format!(
                "an estimated {} of wall time, more than {}",
                duration(w),
                duration(CONFIRM_WALL_S)
            )),
            _ => None,
        }
    }

    /// One line for a terminal.
    pub fn describe(&self) -> String {
        let w = if self.workers == 1 {
            "worker"
        } else {
            "workers"
        };
        match (self.case_s, self.wall_s()) {
            (Some(c), Some(wall)) => format!(
                "{} cases on {} {w}, about {} each: about {} of wall time (an estimate for a 2-core machine of the reference kind)",
                self.cases,
                self.workers,
                duration(c),
                duration(wall)
            ),
            _ => format!(
                "{} cases on {} {w} (no time estimate before the stepper's mesh file is read)",
                self.cases, self.workers
            ),
        }
    }
}

/// Time of one case of `engine` on `ls`, s.
pub fn case_s(engine: Engine, ls: &LoadedScene) -> Option<f64> {
    match engine {
        Engine::Reduced => Some(REDUCED_CASE_S),
        Engine::Sandbox => {
            let e = sandhopper_sim::cost::estimate(ls)?;
            let hops = ls.scene.traverse.as_ref().map_or(1, |t| t.hops.max(1));
            let sand_s = (SAND_S_PER_HOP * hops as f64).min(ls.scene.stop.t_max_s);
            Some(e.s_for(sand_s))
        }
    }
}

/// The estimate of `plan` (its shard) on `jobs` workers (0: all cores), from its first and
/// last case alone.
pub fn estimate(plan: &SweepPlan, jobs: usize) -> Result<SweepEstimate, SweepError> {
    let total = plan.total_cases();
    let (cases, first, last) = match plan.shard {
        None => (total, 0, total.saturating_sub(1)),
        Some(s) => {
            let n = total.saturating_sub(s.index).div_ceil(s.count);
            (n, s.index, s.index + n.saturating_sub(1) * s.count)
        }
    };
    let workers = crate::execute::workers(jobs, cases);
    if cases == 0 {
        return Ok(SweepEstimate {
            cases,
            workers,
            case_s: Some(0.0),
        });
    }
    let mut sum = Some(0.0);
    let samples = if first == last {
        vec![first]
    } else {
        vec![first, last]
    };
    for &i in &samples {
        let ls = plan.load_case(i)?;
        sum = sum.zip(case_s(plan.engine, &ls)).map(|(a, b)| a + b);
    }
    Ok(SweepEstimate {
        cases,
        workers,
        case_s: sum.map(|s| s / samples.len() as f64),
    })
}

fn duration(s: f64) -> String {
    if s >= 86_400.0 {
        format!("{:.1} days", s / 86_400.0)
    } else if s >= 3600.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s >= 60.0 {
        format!("{:.1} min", s / 60.0)
    } else if s >= 1.0 {
        format!("{s:.1} s")
    } else {
        format!("{:.0} ms", s * 1e3)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::plan::parse_vary;
    use crate::shard::Shard;
    use std::path::PathBuf;

    fn plan(varies: &[&str], shard: Option<Shard>) -> SweepPlan {
        SweepPlan::new(
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml"),
            varies.iter().map(|v| parse_vary(v).unwrap()).collect(),
            vec![],
            shard,
        )
        .unwrap()
    }

    /// A million cases need confirmation by their number alone; the time is the cases times
    /// the per-case figure over the workers.
    #[test]
    fn a_million_cases_need_confirmation() {
        let p = plan(
            &[
                "medium.zeta=1:1000:1",
                "hopper.damping_n_s_per_m=0:0.999:0.001",
            ],
            None,
        );
        assert_eq!(p.total_cases(), 1_000_000);
        let e = estimate(&p, 1).unwrap();
        assert_eq!((e.cases, e.workers), (1_000_000, 1));
        let c = e.case_s.unwrap();
        assert!(c > 0.0);
        assert!((e.wall_s().unwrap() - 1e6 * c).abs() <= 1e-9 * 1e6 * c);
        let why = e.needs_confirmation().unwrap();
        assert!(why.contains("1000000 cases"), "{why}");
        // Few cases: none.
        let small = estimate(&plan(&["medium.zeta=1,2,4"], None), 0).unwrap();
        assert_eq!(small.cases, 3);
        assert!(small.needs_confirmation().is_none(), "{small:?}");
        // A long estimate needs confirmation too.
        let long = SweepEstimate {
            cases: 10,
            workers: 1,
            case_s: Some(CONFIRM_WALL_S),
        };
        assert!(long.needs_confirmation().unwrap().contains("wall time"));
    }

    /// A shard counts its own cases: 10 cases in 3 shards are 4, 3, 3.
    #[test]
    fn a_shard_counts_its_cases() {
        let n: Vec<usize> = (0..3)
            .map(|i| {
                let s = Shard { index: i, count: 3 };
                estimate(&plan(&["medium.zeta=1:10:1"], Some(s)), 1)
                    .unwrap()
                    .cases
            })
            .collect();
        assert_eq!(n, [4, 3, 3]);
    }
}
