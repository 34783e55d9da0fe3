//! The general world's run: one pass per step, in stages, to `stop.t_max_s` (or, with
//! `stop.at = "settle"`, until every dynamic body has been slower than
//! `stop.settle_speed_m_per_s` for 50 ms).
//!
//! | stage | what |
//! |---|---|
//! | step | `solver.dt_contact_s` while a sand body is within `solver.flight_margin_m` (plus two flight steps of its travel) of the surface, `dt_flight_s` otherwise |
//! | prescribe | kinematic trajectories' next pose; the drives' targets at the step's end |
//! | forces | every user force reset; the sand coupling on the sand bodies ([`crate::coupling`], each with its own resistance joint); torque drives, equal and opposite on the joint's two bodies at the child's anchor |
//! | rapier | one rapier step |
//! | re-arm | before the forces: each re-arm drive in after its wait, its servo's target at the step's end, out when its time is over ([`super::rearm`]) |
//! | lock | a hopper mechanism's spring lock ([`crate::run::lock`]; its exchange's loss booked as the spring's work); any other prismatic joint's ([`super::lock`], after the joints' books of the step). [`run_general_built`] runs a hopper mechanism through the hopper's own stages instead ([`super::hop_run`]); [`GeneralRun::step`] is for stepping from outside |
//! | books | the sand's work, each motor's work `J (u_start + u_end) / 2` (drives, re-arm servos, joint springs), torque drives' `tau dt (u_start + u_end) / 2`, kinetic and gravitational energy |
//! | track | each body's rise and sinkage, its sand force and torque summed over time, each joint's peak force |
//! | sample | a history row every `output.history_dt_s` near the sand, `history_flight_dt_s` away |
//!
//! The books: `residual = (T - T0) + (V - V0) - W_sand - W_drives - W_springs - W_kinematic`,
//! zero for exact books (the work of the joints' constraints, which is zero for ideal joints, is
//! what is left); `W_kinematic` is the kinematic bodies' work on the dynamic ones through their
//! joints ([`state::kinematic_work_j`]: a carriage pulling a wheel); the energy put in is `T0`
//! plus the gravitational energy released at most, the drives' and the kinematic bodies'
//! positive work and the springs' energy at t = 0.

use super::build::GeneralWorld;
use super::hopper::build_general;
use super::locomotion::WalkView;
use super::report::{BodyReport, GeneralBooks, GeneralRow, GeneralSummary, JointReport};
use super::state::{self, axis_of, motor_impulse, spring_energy, unwrap_delta};
use crate::coupling::{Coupling, SandLoad, clearance_m};
use crate::{SimError, run::coupling_of};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::*;
use sandhopper_scene::scene::assembly::{DriveMode, JointKind, LoadedGeneral, PartKind};
use std::collections::BTreeMap;

/// Largest rotation of a body in one step, rad: rapier clamps angular velocities to a quarter
/// turn per step (`pi / 4 / dt`), which breaks the conservation of angular momentum silently;
/// a step that turns a body by at most 0.05 rad keeps far from it (and from the error of
/// integrating a rotation by its angular velocity over a step).
pub const MAX_TURN_PER_STEP_RAD: f64 = 0.05;

/// Per-joint bookkeeping.
#[derive(Debug, Clone, Copy, Default)]
struct JointTrack {
    position: f64,
    last_raw: f64,
    rate0: f64,
    peak_force: f64,
    torque: f64,
}

/// Per-body bookkeeping.
#[derive(Debug, Clone, Copy, Default)]
struct BodyTrack {
    z0: f64,
    max_rise_m: f64,
    max_sinkage_m: f64,
    force_dt: [f64; 3],
    torque_dt: [f64; 3],
    load: SandLoad,
}

/// A general world and its run state.
pub struct GeneralRun {
    pub world: GeneralWorld,
    coupling: Coupling,
    pub t_s: f64,
    pub steps: u64,
    books: GeneralBooks,
    potential0_j: f64,
    spring0_j: f64,
    joints: Vec<JointTrack>,
    bodies: Vec<BodyTrack>,
    /// The spring lock of a hopper mechanism ([`super::hopper`]).
    lock: Option<crate::run::lock::LockWatch>,
    /// The spring locks of any other prismatic joints ([`super::lock`]).
    locks: Vec<super::lock::JointLock>,
    /// Their re-arm drives ([`super::rearm`]).
    rearms: Vec<super::rearm::JointRearm>,
}

impl std::fmt::Debug for GeneralRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GeneralRun")
            .field("t_s", &self.t_s)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

impl GeneralRun {
    /// Build the world of a loaded general scene and set its books at t = 0.
    pub fn new(lg: &LoadedGeneral) -> Result<Self, SimError> {
        let world = build_general(lg)?;
        Ok(Self::of(world))
    }

    /// The world, its run state dropped.
    pub fn into_world(self) -> GeneralWorld {
        self.world
    }

    /// Start a run of a built world.
    pub fn of(world: GeneralWorld) -> Self {
        let coupling = coupling_of(&world.world);
        let bodies = world
            .parts
            .iter()
            .map(|p| BodyTrack {
                z0: state::com(&world, p).z,
                max_sinkage_m: state::deepest_m(&world, p).max(0.0),
                ..BodyTrack::default()
            })
            .collect();
        let joints = world.joints.iter().map(|_| JointTrack::default()).collect();
        let spring0_j = world.joints.iter().map(|j| spring_energy(j, 0.0)).sum();
        let kinetic0_j = state::kinetic_j(&world);
        let potential0_j = state::potential_j(&world);
        let lock = world
            .world
            .spring
            .as_ref()
            .map(|_| crate::run::lock::LockWatch::new(&world.world));
        let locks = super::lock::locks_of(&world);
        GeneralRun {
            lock,
            rearms: super::rearm::rearms_of(&world, &locks),
            locks,
            coupling,
            t_s: 0.0,
            steps: 0,
            books: GeneralBooks {
                kinetic0_j,
                kinetic_j: kinetic0_j,
                energy_in_j: kinetic0_j + spring0_j,
                ..GeneralBooks::default()
            },
            potential0_j,
            spring0_j,
            joints,
            bodies,
            world,
        }
    }

    /// The next step: the contact step near the sand, the flight step away from it; never
    /// one in which a body turns by more than [`MAX_TURN_PER_STEP_RAD`].
    pub fn step_size(&self) -> f64 {
        let w = &self.world.world;
        let spin = self
            .world
            .parts
            .iter()
            .filter_map(|p| w.phys.bodies.get(p.handle))
            .map(|rb| rb.angvel().length())
            .fold(0.0, f64::max);
        let dt = self.step_by_sand();
        if spin * dt > MAX_TURN_PER_STEP_RAD {
            MAX_TURN_PER_STEP_RAD / spin
        } else {
            dt
        }
    }

    fn step_by_sand(&self) -> f64 {
        let w = &self.world.world;
        let steps = w.inputs.steps;
        for b in &w.bodies {
            let Some(rb) = w.phys.bodies.get(b.handle) else {
                continue;
            };
            let speed = rb.linvel().length() + rb.angvel().length() * b.facets.radius_m();
            let g = w.inputs.gravity_m_per_s2;
            let need = steps.flight_margin_m
                + 2.0 * steps.flight_s * speed
                + g * steps.flight_s * steps.flight_s;
            if clearance_m(rb, b, &w.inputs.terrain, need) < need {
                return steps.contact_s;
            }
        }
        steps.flight_s
    }

    /// Advance one step of length `dt_s`.
    pub fn step(&mut self, dt_s: f64) {
        let t1 = self.t_s + dt_s;
        let gw = &mut self.world;
        // Prescribe: kinematic trajectories, drive targets.
        for p in &gw.parts {
            if let (Some(tr), Some(rb)) = (&p.trajectory, gw.world.phys.bodies.get_mut(p.handle)) {
                let (x, q) = super::files::pose_at(tr, t1);
                rb.set_next_kinematic_position(Pose::from_parts(x, q));
            }
        }
        for j in &gw.joints {
            let (Some(d), Some(ax)) = (&j.drive, axis_of(j.kind)) else {
                continue;
            };
            let (Some(h), super::build::Target::Series(_)) = (d.handle, &d.target) else {
                continue;
            };
            let target = d.target.at(t1);
            if let Some(joint) = gw.world.phys.impulse_joints.get_mut(h, false) {
                match d.mode {
                    DriveMode::Position => {
                        joint
                            .data
                            .set_motor_position(ax, target, d.stiffness, d.damping);
                    }
                    DriveMode::Velocity => {
                        let c = joint.data.motors[ax as usize].damping;
                        joint.data.set_motor_velocity(ax, target, c);
                    }
                    DriveMode::Torque => {}
                }
            }
        }
        // The re-arm drives: in, their targets, out.
        for r in &mut self.rearms {
            r.prescribe(gw, &mut self.locks, self.t_s, t1);
        }
        // Forces: reset, sand, torque drives.
        for p in &gw.parts {
            if let Some(rb) = gw.world.phys.bodies.get_mut(p.handle) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        self.coupling.before_step(&mut gw.world, dt_s, None);
        let t0 = self.t_s;
        for (k, j) in gw.joints.iter().enumerate() {
            let (axis, anchor, rate) = state::joint_axis_and_rate(gw, j);
            self.joints[k].rate0 = rate;
            self.joints[k].torque = 0.0;
            let Some(d) = j.drive.as_ref().filter(|d| d.mode == DriveMode::Torque) else {
                continue;
            };
            let cap = d.max_force.unwrap_or(f64::INFINITY);
            let tau = d.target.at(t0).clamp(-cap, cap);
            self.joints[k].torque = tau;
            let mut push = |body: Option<usize>, sign: f64| {
                let Some(i) = body else { return };
                let Some(rb) = gw.world.phys.bodies.get_mut(gw.parts[i].handle) else {
                    return;
                };
                if j.kind == JointKind::Revolute {
                    rb.add_torque(axis * (sign * tau), false);
                } else {
                    rb.add_force_at_point(axis * (sign * tau), anchor, false);
                }
            };
            push(Some(j.child), 1.0);
            push(j.parent, -1.0);
        }
        // Rapier.
        gw.world.phys.integration_parameters.dt = dt_s;
        gw.world.phys.step();
        let loads = self.coupling.after_step(&gw.world, dt_s);
        // The spring lock: its exchange's loss is the mechanism's (negative) work.
        let lock_loss_j = self
            .lock
            .as_mut()
            .and_then(|l| l.decide(&mut gw.world, t1, dt_s))
            .map_or(0.0, |ev| ev.exchange.loss_j);
        self.t_s = t1;
        self.steps += 1;
        // Books and tracks.
        let b = &mut self.books;
        b.spring_work_j -= lock_loss_j;
        // The sand's work on the dynamic bodies (a kinematic body's motion is prescribed: what
        // the sand does to it is not in the books).
        b.sand_work_j += gw
            .parts
            .iter()
            .filter(|p| p.kind == PartKind::Dynamic)
            .filter_map(|p| p.sand.map(|s| loads[s].work_j))
            .sum::<f64>();
        for (k, j) in gw.joints.iter().enumerate() {
            let tr = &mut self.joints[k];
            let (_, _, rate1) = state::joint_axis_and_rate(gw, j);
            let mean = 0.5 * (tr.rate0 + rate1);
            if let Some(ax) = axis_of(j.kind) {
                if j.spring.is_some() {
                    b.spring_work_j += motor_impulse(&gw.world.phys, j.handle, ax) * mean;
                }
                for r in self.rearms.iter_mut().filter(|r| r.joint == k) {
                    let w = r.work_j(&gw.world.phys, tr.rate0, rate1);
                    b.drive_work_j += w;
                    b.drive_in_j += w.max(0.0);
                }
                if let Some(d) = &j.drive {
                    let w = match d.handle {
                        Some(h) => motor_impulse(&gw.world.phys, h, ax) * mean,
                        None => tr.torque * dt_s * mean,
                    };
                    b.drive_work_j += w;
                    b.drive_in_j += w.max(0.0);
                }
                let raw = state::joint_position_raw(gw, j);
                tr.position = if j.kind == JointKind::Revolute {
                    let a = unwrap_delta(tr.position, tr.last_raw, raw);
                    tr.last_raw = raw;
                    a
                } else {
                    raw
                };
            }
            let kw = state::kinematic_work_j(gw, j, j.drive.as_ref().and_then(|d| d.handle));
            b.kinematic_work_j += kw;
            b.kinematic_in_j += kw.max(0.0);
            if let Some(joint) = gw.world.phys.impulse_joints.get(j.handle) {
                let f = DVec3::new(joint.impulses[0], joint.impulses[1], joint.impulses[2])
                    .length()
                    / dt_s;
                tr.peak_force = tr.peak_force.max(f);
            }
        }
        // The locks of prismatic joints, after the springs' work of the step is booked on the
        // rates rapier left: the exchange's loss is the spring's (negative) work.
        for (i, l) in self.locks.iter_mut().enumerate() {
            if let Some(ev) = l.decide(gw, t1, dt_s) {
                b.spring_work_j -= ev.loss_j;
                for r in &mut self.rearms {
                    r.locked(i, ev);
                }
            }
        }
        for (k, p) in gw.parts.iter().enumerate() {
            let tr = &mut self.bodies[k];
            let rise = state::com(gw, p).z - tr.z0;
            tr.max_rise_m = tr.max_rise_m.max(rise);
            let depth = match p.sand {
                Some(s) => {
                    let l = loads[s];
                    tr.load = l;
                    for i in 0..3 {
                        tr.force_dt[i] += l.force_n[i] * dt_s;
                        tr.torque_dt[i] += l.torque_n_m[i] * dt_s;
                    }
                    if l.in_sand {
                        l.depth_m
                    } else {
                        state::deepest_m(gw, p)
                    }
                }
                None => state::deepest_m(gw, p),
            };
            tr.max_sinkage_m = tr.max_sinkage_m.max(depth);
        }
        b.kinetic_j = state::kinetic_j(gw);
        b.potential_j = state::potential_j(gw) - self.potential0_j;
        let stored: f64 = gw
            .joints
            .iter()
            .zip(&self.joints)
            .map(|(j, tr)| spring_energy(j, tr.position))
            .sum();
        b.spring_stored_j = stored - self.spring0_j;
        b.damper_j = -b.spring_work_j - b.spring_stored_j;
        let released = (-b.potential_j).max(0.0);
        b.energy_in_j = b
            .energy_in_j
            .max(b.kinetic0_j + self.spring0_j + b.drive_in_j + b.kinematic_in_j + released);
        b.residual_j = b.kinetic_j - b.kinetic0_j + b.potential_j
            - b.sand_work_j
            - b.drive_work_j
            - b.spring_work_j
            - b.kinematic_work_j;
    }

    /// The spring locks of the prismatic joints ([`super::lock`]), each with its record once
    /// locked.
    pub fn locks(&self) -> &[super::lock::JointLock] {
        &self.locks
    }

    /// The re-arm drives ([`super::rearm`]), each with its locks and re-arms so far.
    pub fn rearms(&self) -> &[super::rearm::JointRearm] {
        &self.rearms
    }

    /// The books so far.
    pub fn books(&self) -> GeneralBooks {
        self.books
    }

    /// A joint's position and velocity now (by index in [`GeneralWorld::joints`]).
    pub fn joint_state(&self, k: usize) -> (f64, f64) {
        let j = &self.world.joints[k];
        (
            self.joints[k].position,
            state::joint_axis_and_rate(&self.world, j).2,
        )
    }

    /// The last step's sand load on a body (by index in [`GeneralWorld::parts`]).
    pub fn sand_load(&self, k: usize) -> SandLoad {
        self.bodies[k].load
    }

    /// What a `[locomotion]` walk reads of the run.
    pub fn walk_view(&self) -> WalkView<'_> {
        WalkView {
            world: &self.world,
            t_s: self.t_s,
            drive_in_j: self.books.drive_in_j,
        }
    }

    /// Names of the history's columns.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec!["t_s".to_string()];
        for p in &self.world.parts {
            for s in [
                "x_m",
                "y_m",
                "z_m",
                "qx",
                "qy",
                "qz",
                "qw",
                "vx_m_per_s",
                "vy_m_per_s",
                "vz_m_per_s",
                "sand_fx_n",
                "sand_fy_n",
                "sand_fz_n",
                "sand_tx_n_m",
                "sand_ty_n_m",
                "sand_tz_n_m",
                "depth_m",
            ] {
                c.push(format!("{}.{s}", p.name));
            }
        }
        for j in &self.world.joints {
            for s in ["position", "velocity"] {
                c.push(format!("{}.{s}", j.name));
            }
        }
        for s in [
            "kinetic_j",
            "potential_j",
            "sand_work_j",
            "drive_work_j",
            "spring_work_j",
            "residual_j",
        ] {
            c.push(s.to_string());
        }
        c
    }

    /// The history row now.
    pub fn row(&self) -> GeneralRow {
        let gw = &self.world;
        let mut r = vec![self.t_s];
        for (k, p) in gw.parts.iter().enumerate() {
            let Some(rb) = gw.world.phys.bodies.get(p.handle) else {
                r.extend([f64::NAN; 17]);
                continue;
            };
            let x = rb.translation();
            let q = rb.rotation();
            let v = rb.linvel();
            let l = self.bodies[k].load;
            r.extend([x.x, x.y, x.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z]);
            r.extend(l.force_n);
            r.extend(l.torque_n_m);
            r.push(match p.sand {
                Some(_) if l.in_sand => l.depth_m,
                _ => state::deepest_m(gw, p),
            });
        }
        for k in 0..gw.joints.len() {
            let (x, v) = self.joint_state(k);
            r.extend([x, v]);
        }
        let b = &self.books;
        r.extend([
            b.kinetic_j,
            b.potential_j,
            b.sand_work_j,
            b.drive_work_j,
            b.spring_work_j,
            b.residual_j,
        ]);
        r
    }

    /// The summary now.
    pub fn summary(&self, scene: &str, stop_reason: &str) -> GeneralSummary {
        let gw = &self.world;
        let t = self.t_s.max(f64::MIN_POSITIVE);
        let mut bodies = BTreeMap::new();
        for (k, p) in gw.parts.iter().enumerate() {
            let Some(rb) = gw.world.phys.bodies.get(p.handle) else {
                continue;
            };
            let tr = &self.bodies[k];
            let x = rb.translation();
            let v = rb.linvel();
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
        let mut joints = BTreeMap::new();
        for (k, j) in gw.joints.iter().enumerate() {
            let (position, velocity) = self.joint_state(k);
            joints.insert(
                j.name.clone(),
                JointReport {
                    position,
                    velocity,
                    peak_force: self.joints[k].peak_force,
                },
            );
        }
        GeneralSummary {
            scene: scene.to_string(),
            law: self.coupling.law_name().to_string(),
            end_time_s: self.t_s,
            steps: self.steps,
            stop_reason: stop_reason.to_string(),
            complete: true,
            bodies,
            joints,
            energy: self.books,
            hop: None,
            locomotion: None,
        }
    }

    /// Whether any number of the state is not finite (the run went wrong).
    pub(super) fn blown(&self) -> Option<String> {
        let gw = &self.world;
        for p in &gw.parts {
            let Some(rb) = gw.world.phys.bodies.get(p.handle) else {
                continue;
            };
            let ok =
                rb.translation().is_finite() && rb.linvel().is_finite() && rb.angvel().is_finite();
            if !ok {
                return Some(p.name.clone());
            }
        }
        None
    }
}

/// Options of a general run.
#[derive(Debug, Clone, Copy, Default)]
pub struct GeneralOptions {
    /// Keep the history rows.
    pub record_history: bool,
}

/// The scene's name (its file's stem when `scene.name` is empty).
pub fn scene_name(lg: &LoadedGeneral) -> String {
    if lg.scene.scene.name.is_empty() {
        lg.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        lg.scene.scene.name.clone()
    }
}
