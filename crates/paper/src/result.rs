//! What [`crate::simulate`] returns and how it is configured: solver options, the hop's
//! outcome, its energy books and its sampled history.
//!
//! | quantity | field | unit |
//! |---|---|---|
//! | hop height (body rise above its start) | [`HopResult::max_body_rise_m`] | m |
//! | time of the lock (release of the body) | [`HopResult::release_time_s`] | s |
//! | deepest stepper sinkage | [`HopResult::max_sinkage_m`] | m |
//! | energies (budget, books, residual) | [`EnergyBooks`] | J |
//! | heights, velocities, sand force | [`HistoryRow`] | m, m/s, N (`+` up) |

use serde::{Deserialize, Serialize};

/// Accuracy and output options of [`simulate`](crate::simulate).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverOptions {
    /// Relative tolerance of the DOPRI5 error control.
    pub rtol: f64,
    /// Absolute tolerance (m, m/s, J for the respective states).
    pub atol: f64,
    /// End time if no apex is reached, s.
    pub t_max_s: f64,
    /// Record [`HopResult::history`].
    pub record_history: bool,
    /// Sampling interval of the history (from the dense output), s.
    pub history_dt_s: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            rtol: 1e-10,
            atol: 1e-12,
            t_max_s: 5.0,
            record_history: false,
            history_dt_s: 1e-4,
        }
    }
}

/// Energy books at the end of a run, J. `potential_j` is relative to `t = 0`.
///
/// `residual_j = (kinetic_j + potential_j + spring_end_j) - spring_j + damper_j + lock_loss_j
/// - sand_work_j`, zero up to the integration error.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EnergyBooks {
    /// Initial spring energy `ks d^2 / 2` (the whole budget: the run starts at rest).
    pub spring_j: f64,
    /// Spring energy at the end, `ks (zb - zj)^2 / 2` (about 0 after the lock).
    pub spring_end_j: f64,
    /// Kinetic energy at the end.
    pub kinetic_j: f64,
    /// Potential energy at the end, `Mb g (zb - zb0) + mj g (zj - zj0)`.
    pub potential_j: f64,
    /// Dissipated in the damper, `∫ cs (vb - vj)^2 dt >= 0`.
    pub damper_j: f64,
    /// Work done **by** the sand on the stepper, `∫ F vj dt` (`<= 0` for the resistive law; for
    /// the paper law it includes the elastic energy stored in the sand).
    pub sand_work_j: f64,
    /// Kinetic energy lost in the lock (perfectly plastic), `>= 0`.
    pub lock_loss_j: f64,
    /// Energy balance residual (see the type docs).
    pub residual_j: f64,
}

/// The lock of the spring (paper: "after the spring length becomes natural length, the spring is
/// fixed").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LockInfo {
    pub time_s: f64,
    /// Body velocity just before the lock, m/s.
    pub body_velocity_m_per_s: f64,
    /// Stepper velocity just before the lock, m/s.
    pub stepper_velocity_m_per_s: f64,
    /// Common velocity after the lock, `(Mb vb + mj vj) / (Mb + mj)`, m/s.
    pub velocity_m_per_s: f64,
    /// `Mb mj (vb - vj)^2 / (2 (Mb + mj))`, J.
    pub loss_j: f64,
}

/// One sample of the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    pub t_s: f64,
    pub body_z_m: f64,
    pub stepper_z_m: f64,
    pub body_v_m_per_s: f64,
    pub stepper_v_m_per_s: f64,
    /// `zb - zj`, m.
    pub spring_deflection_m: f64,
    /// Sand force on the stepper, N (`+` up; the static reaction while stuck).
    pub sand_force_n: f64,
    /// The spring is locked.
    pub locked: bool,
    /// The stepper is stuck in the sand (resistive law).
    pub stuck: bool,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EndReason {
    /// The locked body reached its apex.
    Apex,
    /// [`SolverOptions::t_max_s`] was reached first.
    TimeLimit,
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RunStats {
    pub mode_switches: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub rhs_evals: usize,
}

/// The outcome of [`simulate`](crate::simulate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HopResult {
    /// `max(zb(t) - zb(0))` over the run, m (the paper's hopping height).
    pub max_body_rise_m: f64,
    /// Time at which that maximum is reached, s (the apex time when [`EndReason::Apex`]).
    pub apex_time_s: f64,
    /// Time of the lock (the body's release from the spring), s; `None` if never locked.
    pub release_time_s: Option<f64>,
    pub lock: Option<LockInfo>,
    /// Largest depth `-zj` of the stepper's lowest point reached, m (`>= z0`).
    pub max_sinkage_m: f64,
    pub end: EndReason,
    pub end_time_s: f64,
    pub energy: EnergyBooks,
    /// Samples every [`SolverOptions::history_dt_s`] and at every event, in time order.
    pub history: Option<Vec<HistoryRow>>,
    pub stats: RunStats,
}
