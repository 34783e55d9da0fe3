//! The limits of a sensible run, one constant each: the run's guard
//! (`sandhopper_sim::run::stop::guard`) stops a run whose state leaves them, and the scene keys
//! that set a start (speeds, depths, positions) allow no more than them, so that a start beyond
//! a limit is refused as input (exit 2) instead of stopping the run at its first step.
//!
//! | limit | value | keys bounded by it |
//! |---|---|---|
//! | [`MAX_SPEED_M_PER_S`] | 300 m/s | `stepper.initial_velocity_m_per_s`, `motion.velocity_m_per_s` |
//! | [`MAX_DEPTH_M`] | 10 m | `stepper.initial_sinkage_m`; the start of every body below the local surface |
//! | [`MAX_DISTANCE_M`] | 1e4 m | `medium.surface_z_m`, heightfield heights, a motion's travel over `stop.t_max_s` |

/// Rapier's clamp of linear speeds (`IntegrationParameters::max_linear_velocity()`, 400 m/s
/// with a length unit of 1 m); a test in `crates/sim` ties the two.
pub const RAPIER_MAX_SPEED_M_PER_S: f64 = 400.0;

/// Fastest a body may move, m/s: below rapier's clamp, so that the guard stops a run before
/// rapier silently slows a body, and the fastest a scene may set a body moving.
pub const MAX_SPEED_M_PER_S: f64 = 300.0;

const _: () = assert!(MAX_SPEED_M_PER_S < RAPIER_MAX_SPEED_M_PER_S);

/// Deepest a body's lowest point may go below the local surface, m.
pub const MAX_DEPTH_M: f64 = 10.0;

/// Farthest a body may go from the world origin, m.
pub const MAX_DISTANCE_M: f64 = 1e4;
