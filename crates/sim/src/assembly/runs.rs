//! A general run to its stop rule: `stop.t_max_s`, or with `stop.at = "settle"` every dynamic
//! body slower than `stop.settle_speed_m_per_s` for 50 ms; a hopper mechanism
//! ([`super::hopper`]) through the hopper's own stages ([`super::hop_run`]).

use super::report::GeneralResult;
use super::run::{GeneralOptions, GeneralRun};
use crate::SimError;
use sandhopper_scene::scene::StopAt;
use sandhopper_scene::scene::assembly::{LoadedGeneral, PartKind};

/// How long every dynamic body must stay slow for `stop.at = "settle"`, s.
const SETTLE_HOLD_S: f64 = 0.05;

/// Run a loaded general scene to its stop rule.
pub fn run_general(lg: &LoadedGeneral, opts: GeneralOptions) -> Result<GeneralResult, SimError> {
    run_general_built(lg, GeneralRun::new(lg)?, opts)
}

/// Run a general world built from `lg` ([`GeneralRun::new`]) to its stop rule (a hopper
/// mechanism through the hopper's stages, [`super::hop_run`]).
pub fn run_general_built(
    lg: &LoadedGeneral,
    mut run: GeneralRun,
    opts: GeneralOptions,
) -> Result<GeneralResult, SimError> {
    if run.world.world.spring.is_some()
        && let Some(ls) = lg.hopper_scene()?
    {
        return super::hop_run::run_hop(lg, &ls, run, opts);
    }
    let stop = run.world.world.inputs.stop;
    let sampling = run.world.world.inputs.sampling;
    let columns = run.columns();
    let mut rows = Vec::new();
    if opts.record_history {
        rows.push(run.row());
    }
    let mut next_sample = 0.0;
    let mut slow_since: Option<f64> = None;
    let mut reason = "time";
    while run.t_s < stop.t_max_s {
        let rest = stop.t_max_s - run.t_s;
        let dt = run.step_size();
        // The last step ends at t_max exactly (a remainder within round-off of a step joins it).
        let last = rest <= dt * (1.0 + 1e-9);
        run.step(if last { rest } else { dt });
        if last {
            run.t_s = stop.t_max_s;
        }
        if let Some(name) = run.blown() {
            return Err(SimError::Numerical {
                t_s: run.t_s,
                body: format!("body `{name}`"),
                quantity: "position or velocity is not finite".into(),
                hint: "a smaller solver.dt_contact_s or solver.dt_flight_s, or softer joints and drives".into(),
            });
        }
        if opts.record_history {
            let interval = if dt < run.world.world.inputs.steps.flight_s {
                sampling.contact_s
            } else {
                sampling.flight_s
            };
            if run.t_s + 1e-12 >= next_sample + interval {
                rows.push(run.row());
                next_sample = run.t_s;
            }
        }
        if stop.at == StopAt::Settle {
            let gw = &run.world;
            let slow = gw
                .parts
                .iter()
                .filter(|p| p.kind == PartKind::Dynamic)
                .all(|p| {
                    gw.world
                        .phys
                        .bodies
                        .get(p.handle)
                        .is_none_or(|rb| rb.linvel().length() < stop.settle_speed_m_per_s)
                });
            slow_since = if slow {
                slow_since.or(Some(run.t_s))
            } else {
                None
            };
            if slow_since.is_some_and(|t0| run.t_s - t0 >= SETTLE_HOLD_S) {
                reason = "settle";
                break;
            }
        }
    }
    if opts.record_history && rows.last().is_none_or(|r| r[0] != run.t_s) {
        rows.push(run.row());
    }
    let name = super::run::scene_name(lg);
    Ok(GeneralResult {
        summary: run.summary(&name, reason),
        columns,
        rows,
    })
}
