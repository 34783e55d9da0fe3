//! The walking summary of a general scene with `[locomotion]`: how far and how fast the base
//! went, what it cost, how deep the feet sank.
//!
//! - `distance_m`: the base's centre of mass from `locomotion.from_s` to the end, along the
//!   horizontal part of `locomotion.forward`;
//! - `mean_speed_m_per_s`: `distance_m` over the time after `from_s`;
//! - `cost_of_transport`: the drives' positive work after `from_s` over `m g distance_m`, with
//!   `m` the mass of every dynamic body (Tucker's dimensionless cost of transport, V. A. Tucker,
//!   "The energetic cost of moving about", American Scientist 63 (1975) 413-419); `null` when
//!   the base did not go forward;
//! - `mean_foot_sinkage_m`: each foot's depth below the surface averaged over the time it is in
//!   the sand after `from_s`, then averaged over the feet that touched the sand.

use super::build::GeneralWorld;
use super::state;
use crate::coupling::SandLoad;
use rapier3d_f64::glamx::DVec3;
use sandhopper_scene::scene::assembly::PartKind;
use sandhopper_scene::scene::locomotion::Locomotion;
use serde::Serialize;

/// The walking summary (keys of the run's summary, module docs).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct LocomotionReport {
    pub distance_m: f64,
    pub mean_speed_m_per_s: f64,
    pub cost_of_transport: Option<f64>,
    pub mean_foot_sinkage_m: f64,
    /// The drives' positive work after `from_s`, J.
    pub drive_in_after_start_j: f64,
    /// The dynamic bodies' mass, kg.
    pub walker_mass_kg: f64,
}

/// The run's state a walk reads: the world, the time, the drives' positive work so far.
pub struct WalkView<'a> {
    pub world: &'a GeneralWorld,
    pub t_s: f64,
    pub drive_in_j: f64,
}

impl std::fmt::Debug for WalkView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WalkView")
            .field("t_s", &self.t_s)
            .field("drive_in_j", &self.drive_in_j)
            .finish_non_exhaustive()
    }
}

/// What the walking summary follows during a run.
#[derive(Debug, Clone)]
pub struct Walk {
    base: usize,
    feet: Vec<usize>,
    forward: DVec3,
    from_s: f64,
    /// The base's centre of mass and the drives' positive work at `from_s` (once reached).
    start: Option<(DVec3, f64, f64)>,
    sink_dt: Vec<f64>,
    in_dt: Vec<f64>,
}

impl Walk {
    /// The walk of a run as `spec` says (`None`: a name is not a body; the loader refuses that).
    pub fn new(run: &WalkView, spec: &Locomotion) -> Option<Self> {
        let parts = &run.world.parts;
        let index = |n: &str| parts.iter().position(|p| p.name == n);
        let base = index(&spec.base)?;
        let feet = spec
            .feet
            .iter()
            .map(|f| index(f))
            .collect::<Option<Vec<_>>>()?;
        let [x, y, _] = spec.forward;
        let forward = DVec3::new(x, y, 0.0).normalize_or_zero();
        let mut w = Walk {
            base,
            sink_dt: vec![0.0; feet.len()],
            in_dt: vec![0.0; feet.len()],
            feet,
            forward,
            from_s: spec.from_s,
            start: None,
        };
        w.mark_start(run);
        Some(w)
    }

    fn mark_start(&mut self, run: &WalkView) {
        if self.start.is_none() && run.t_s + 1e-12 >= self.from_s {
            let c = state::com(run.world, &run.world.parts[self.base]);
            self.start = Some((c, run.drive_in_j, run.t_s));
        }
    }

    /// After each step of length `dt_s`; `load`: each body's sand load over the step (by index
    /// in [`GeneralWorld::parts`]).
    pub fn observe(&mut self, run: &WalkView, load: impl Fn(usize) -> SandLoad, dt_s: f64) {
        if self.start.is_none() {
            self.mark_start(run);
            return;
        }
        for (i, &k) in self.feet.iter().enumerate() {
            let l = load(k);
            if l.in_sand {
                self.sink_dt[i] += l.depth_m.max(0.0) * dt_s;
                self.in_dt[i] += dt_s;
            }
        }
    }

    /// The summary now.
    pub fn report(&self, run: &WalkView) -> LocomotionReport {
        let gw = run.world;
        let mass: f64 = gw
            .parts
            .iter()
            .filter(|p| p.kind == PartKind::Dynamic)
            .map(|p| p.mass.mass_kg)
            .sum();
        let (c0, w0, t0) =
            self.start
                .unwrap_or((state::com(gw, &gw.parts[self.base]), 0.0, run.t_s));
        let c = state::com(gw, &gw.parts[self.base]);
        let distance_m = (c - c0).dot(self.forward);
        let span = run.t_s - t0;
        let drive_in = run.drive_in_j - w0;
        let g = gw.world.inputs.gravity_m_per_s2;
        let touched: Vec<f64> = self
            .sink_dt
            .iter()
            .zip(&self.in_dt)
            .filter(|(_, t)| **t > 0.0)
            .map(|(s, t)| s / t)
            .collect();
        LocomotionReport {
            distance_m,
            mean_speed_m_per_s: if span > 0.0 { distance_m / span } else { 0.0 },
            cost_of_transport: (distance_m > 0.0 && mass * g > 0.0)
                .then(|| drive_in / (mass * g * distance_m)),
            mean_foot_sinkage_m: if touched.is_empty() {
                0.0
            } else {
                touched.iter().sum::<f64>() / touched.len() as f64
            },
            drive_in_after_start_j: drive_in,
            walker_mass_kg: mass,
        }
    }
}
