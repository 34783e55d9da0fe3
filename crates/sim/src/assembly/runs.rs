//! A general run to its stop rule: `stop.t_max_s`, or with `stop.at = "settle"` every dynamic
//! body slower than `stop.settle_speed_m_per_s` for 50 ms; a hopper mechanism
//! ([`super::hopper`]) through the hopper's own stages ([`super::hop_run`]).

use super::report::GeneralResult;
use super::run::{GeneralOptions, GeneralRun};
use crate::SimError;
use sandhopper_scene::scene::assembly::LoadedGeneral;

/// Run a loaded general scene to its stop rule.
pub fn run_general(lg: &LoadedGeneral, opts: GeneralOptions) -> Result<GeneralResult, SimError> {
    run_general_built(lg, GeneralRun::new(lg)?, opts)
}

/// Run a general world built from `lg` ([`GeneralRun::new`]) to its stop rule (a hopper
/// mechanism through the hopper's stages, [`super::hop_run`]).
pub fn run_general_built(
    lg: &LoadedGeneral,
    run: GeneralRun,
    opts: GeneralOptions,
) -> Result<GeneralResult, SimError> {
    super::watch::run_general_watched(lg, run, opts, &mut |_| {})
}
