//! A general scene's hopper mechanism ([`super::hopper`]) run through the hopper's stages
//! ([`crate::run::Run`]): every step is the hopper scenes' (step choice, sand, rapier, flight-lag
//! correction, books, lock, tracker, guard, stop rule); after each, the general world's
//! per-body and per-joint tracks (rise, sinkage, sand force and torque, joint position and peak
//! force) are taken from the same state, and its summary gains `hop`, the hopper's summary.

use super::build::GeneralWorld;
use super::report::{
    BodyReport, GeneralBooks, GeneralResult, GeneralRow, GeneralSummary, JointReport,
};
use super::run::{GeneralOptions, GeneralRun};
use super::state;
use crate::SimError;
use crate::coupling::SandLoad;
use crate::energy::EnergyBooks;
use crate::run::{self, Run, RunLabel, RunOptions, StopReason};
use rapier3d_f64::glamx::DVec3;
use sandhopper_scene::scene::LoadedScene;
use sandhopper_scene::scene::assembly::LoadedGeneral;
use std::collections::BTreeMap;
use std::ops::ControlFlow;

/// Per-body tracks of the general summary.
#[derive(Debug, Clone, Copy, Default)]
struct Track {
    z0: f64,
    max_rise_m: f64,
    max_sinkage_m: f64,
    force_dt: [f64; 3],
    torque_dt: [f64; 3],
}

/// The general world's view of a hopper run: its parts and joint, with the hopper run holding
/// the world.
struct View {
    names: GeneralWorld,
    tracks: Vec<Track>,
    peak_force_n: f64,
}

/// The general books of the hopper's energy books (a traverse's actuators, the re-arm drive
/// and the attitude actuator, count as drives: their work `A - B`, their positive part `A`).
fn general_books(b: &EnergyBooks) -> GeneralBooks {
    let mut drive = b.drive_work_j.unwrap_or(0.0);
    let mut drive_in = drive.max(0.0);
    if let (Some(a), Some(absorbed)) = (b.actuator_in_j, b.actuator_absorbed_j) {
        drive += a - absorbed;
        drive_in += a;
    }
    // As the general world books it: the lock's loss is the mechanism's (negative) work, and
    // `damper_j = -spring_work_j - spring_stored_j` (with the loss in it).
    let spring_work = -(b.spring_now_j - b.spring_j) - b.damper_j - b.lock_loss_j;
    GeneralBooks {
        kinetic0_j: 0.0,
        kinetic_j: b.kinetic_j,
        potential_j: b.potential_j,
        sand_work_j: b.sand_work_j,
        drive_work_j: drive,
        drive_in_j: drive_in,
        kinematic_work_j: 0.0,
        kinematic_in_j: 0.0,
        spring_work_j: spring_work,
        spring_stored_j: b.spring_now_j - b.spring_j,
        damper_j: b.damper_j + b.lock_loss_j,
        energy_in_j: b.energy_in_j(),
        residual_j: b.residual_j,
    }
}

impl View {
    /// Put the hopper run's world back into the names for the general state functions, call
    /// `f`, and take it out again.
    fn with<R>(&mut self, hop: &mut Run, f: impl FnOnce(&GeneralWorld, &[SandLoad]) -> R) -> R {
        std::mem::swap(&mut self.names.world, &mut hop.w);
        let r = f(&self.names, &hop.loads);
        std::mem::swap(&mut self.names.world, &mut hop.w);
        r
    }

    fn observe(&mut self, hop: &mut Run, dt_s: f64) {
        let mut tracks = std::mem::take(&mut self.tracks);
        let peak = self.with(hop, |gw, loads| {
            for (p, tr) in gw.parts.iter().zip(tracks.iter_mut()) {
                tr.max_rise_m = tr.max_rise_m.max(state::com(gw, p).z - tr.z0);
                let depth = match p.sand.map(|s| loads[s]) {
                    Some(l) => {
                        for i in 0..3 {
                            tr.force_dt[i] += l.force_n[i] * dt_s;
                            tr.torque_dt[i] += l.torque_n_m[i] * dt_s;
                        }
                        // Out of the sand no vertex is below the surface, and the deepest
                        // so far is at least 0.
                        if l.in_sand { l.depth_m } else { 0.0 }
                    }
                    None => state::deepest_m(gw, p),
                };
                tr.max_sinkage_m = tr.max_sinkage_m.max(depth);
            }
            gw.world
                .phys
                .impulse_joints
                .get(gw.joints[0].handle)
                .map_or(0.0, |j| {
                    DVec3::new(j.impulses[0], j.impulses[1], j.impulses[2]).length() / dt_s
                })
        });
        self.tracks = tracks;
        self.peak_force_n = self.peak_force_n.max(peak);
    }

    fn row(&mut self, hop: &mut Run) -> GeneralRow {
        let t = hop.clock.t_s;
        let books = general_books(&hop.books.now);
        self.with(hop, |gw, loads| {
            let mut r = vec![t];
            for p in &gw.parts {
                let Some(rb) = gw.world.phys.bodies.get(p.handle) else {
                    r.extend([f64::NAN; 17]);
                    continue;
                };
                let l = p.sand.map(|s| loads[s]).unwrap_or_default();
                let (x, q, v) = (rb.translation(), rb.rotation(), rb.linvel());
                r.extend([x.x, x.y, x.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z]);
                r.extend(l.force_n);
                r.extend(l.torque_n_m);
                r.push(if l.in_sand {
                    l.depth_m
                } else {
                    state::deepest_m(gw, p)
                });
            }
            let j = &gw.joints[0];
            r.push(state::joint_position_raw(gw, j));
            r.push(state::joint_axis_and_rate(gw, j).2);
            r.extend([
                books.kinetic_j,
                books.potential_j,
                books.sand_work_j,
                books.drive_work_j,
                books.spring_work_j,
                books.residual_j,
            ]);
            r
        })
    }

    fn summary(&mut self, hop: &mut Run, scene: &str, hop_summary: run::Summary) -> GeneralSummary {
        let (t_end, steps) = (hop.clock.t_s, hop.clock.step);
        let t = t_end.max(f64::MIN_POSITIVE);
        let energy = general_books(&hop.books.now);
        let tracks = self.tracks.clone();
        let peak = self.peak_force_n;
        self.with(hop, |gw, _| {
            let mut bodies = BTreeMap::new();
            for (p, tr) in gw.parts.iter().zip(&tracks) {
                let Some(rb) = gw.world.phys.bodies.get(p.handle) else {
                    continue;
                };
                let (x, v) = (rb.translation(), rb.linvel());
                bodies.insert(
                    p.name.clone(),
                    BodyReport {
                        position_m: [x.x, x.y, x.z],
                        rotation_quat: rb.rotation().to_array(),
                        velocity_m_per_s: [v.x, v.y, v.z],
                        max_rise_m: tr.max_rise_m,
                        max_sinkage_m: tr.max_sinkage_m,
                        mean_sand_force_n: tr.force_dt.map(|f| f / t),
                        mean_sand_torque_n_m: tr.torque_dt.map(|f| f / t),
                    },
                );
            }
            let j = &gw.joints[0];
            let mut joints = BTreeMap::new();
            joints.insert(
                j.name.clone(),
                JointReport {
                    position: state::joint_position_raw(gw, j),
                    velocity: state::joint_axis_and_rate(gw, j).2,
                    peak_force: peak,
                },
            );
            GeneralSummary {
                scene: scene.to_string(),
                law: hop_summary.law.clone(),
                end_time_s: t_end,
                steps,
                stop_reason: hop_summary.stop_reason.as_str().to_string(),
                complete: hop_summary.complete,
                bodies,
                joints,
                energy,
                hop: Some(Box::new(hop_summary)),
                locomotion: None,
            }
        })
    }
}

/// Run a general world built from a hopper mechanism (`ls`: the scene it lowers to) through
/// the hopper's stages.
pub fn run_hop(
    lg: &LoadedGeneral,
    ls: &LoadedScene,
    built: GeneralRun,
    opts: GeneralOptions,
) -> Result<GeneralResult, SimError> {
    let columns = built.columns();
    let mut names = built.into_world();
    let tracks = names
        .parts
        .iter()
        .map(|p| Track {
            z0: state::com(&names, p).z,
            max_sinkage_m: state::deepest_m(&names, p).max(0.0),
            ..Track::default()
        })
        .collect();
    run::stop::check_start(&names.world, ls)?;
    // The world goes to the hopper run; `names` holds an empty one in between.
    let empty = crate::world::SimWorld {
        phys: rapier3d_f64::prelude::PhysicsWorld::new(),
        ground: names.world.ground,
        bodies: Vec::new(),
        spring: None,
        inputs: names.world.inputs.clone(),
    };
    let w = std::mem::replace(&mut names.world, empty);
    let coupling = run::coupling_of(&w);
    let law = coupling.law_name().to_string();
    let mut ropts = RunOptions::default();
    let Some(mut hop) = Run::start(w, coupling, &mut ropts) else {
        return Err(SimError::Numerical {
            t_s: 0.0,
            body: "world".into(),
            quantity: StopReason::BodiesMissing.as_str().into(),
            hint: "report this scene as a bug".into(),
        });
    };
    let mut view = View {
        names,
        tracks,
        peak_force_n: 0.0,
    };
    let sampling = hop.w.inputs.sampling;
    let flight_s = hop.w.inputs.steps.flight_s;
    let mut rows = Vec::new();
    if opts.record_history {
        rows.push(view.row(&mut hop));
    }
    let mut next_sample = 0.0;
    let reason = loop {
        let t0 = hop.clock.t_s;
        if let ControlFlow::Break(reason) = hop.advance(None) {
            break reason;
        }
        let dt = hop.clock.t_s - t0;
        view.observe(&mut hop, dt);
        if opts.record_history {
            let interval = if dt < flight_s {
                sampling.contact_s
            } else {
                sampling.flight_s
            };
            if hop.clock.t_s + 1e-12 >= next_sample + interval {
                rows.push(view.row(&mut hop));
                next_sample = hop.clock.t_s;
            }
        }
    };
    if opts.record_history && rows.last().is_none_or(|r| r[0] != hop.clock.t_s) {
        rows.push(view.row(&mut hop));
    }
    let name = super::run::scene_name(lg);
    let label = RunLabel {
        scene: &name,
        law: &law,
        notes: &[],
    };
    let hop_summary = hop.summary(&label, reason);
    if let Some(e) = hop.error() {
        return Err(SimError::Numerical {
            t_s: hop.clock.t_s,
            body: "the hopper mechanism".into(),
            quantity: e.to_string(),
            hint: "a smaller solver.dt_contact_s or solver.dt_flight_s".into(),
        });
    }
    let summary = view.summary(&mut hop, &name, hop_summary);
    Ok(GeneralResult {
        summary,
        columns,
        rows,
    })
}
