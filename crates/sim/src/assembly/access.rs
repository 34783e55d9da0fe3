//! A general run read and steered from outside, between steps (a viewer, Python): each body's
//! pose and velocity, the sand's per-facet loads of the current motion, each joint's frame in
//! the world and the forces it carries, the drives' targets.
//!
//! Conventions: world `+z` up, SI units (angles in rad); a body's pose is `world_from_body`
//! (the frame its mesh is in) with its rotation as a unit quaternion `[x, y, z, w]`; its
//! velocity is that of its centre of mass.

use super::run::GeneralRun;
use super::state::{axis_of, motor_impulse};
use crate::coupling::{body_motion, clearance_m};
use crate::recorder::BodyPose;
use rapier3d_f64::glamx::DVec3;
use sandhopper_rft::kernel::{FacetLoad, KernelScratch};
use sandhopper_scene::scene::assembly::DriveMode;

/// A value refused by [`GeneralRun::set_drive_target`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    #[error("joint {0}: no such joint (the world has {1})")]
    NoJoint(usize, usize),
    #[error("joint `{0}` has no drive")]
    NoDrive(String),
    #[error("joint `{joint}`: target {value} is not finite; allowed: a finite number")]
    NotFinite { joint: String, value: f64 },
}

fn a3(v: DVec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl GeneralRun {
    /// Body `k`'s pose now (index in [`super::GeneralWorld::parts`]; `None` out of range).
    pub fn body_pose(&self, k: usize) -> Option<BodyPose> {
        let p = self.world.parts.get(k)?;
        let rb = self.world.world.phys.bodies.get(p.handle)?;
        let com = rb.position() * DVec3::from_array(p.mass.center_of_mass_m);
        Some(BodyPose {
            translation_m: a3(rb.translation()),
            rotation_xyzw: rb.rotation().to_array(),
            com_m: a3(com),
        })
    }

    /// Body `k`'s velocity now: of its centre of mass (m/s) and angular (rad/s), world axes.
    pub fn body_velocity(&self, k: usize) -> Option<([f64; 3], [f64; 3])> {
        let p = self.world.parts.get(k)?;
        let rb = self.world.world.phys.bodies.get(p.handle)?;
        Some((a3(rb.linvel()), a3(rb.angvel())))
    }

    /// The sand's load on each loaded facet of body `k` for its motion now (the law's
    /// per-facet stresses, as the coupling evaluates them before a step); empty for a body
    /// out of the sand or with `sand = false`. Facet indices are those of the body's mesh.
    pub fn facet_loads(&self, k: usize, scratch: &mut KernelScratch) -> Vec<FacetLoad> {
        let mut loads = Vec::new();
        let w = &self.world.world;
        let Some(b) = self
            .world
            .parts
            .get(k)
            .and_then(|p| p.sand)
            .and_then(|s| w.bodies.get(s))
        else {
            return loads;
        };
        let Some(rb) = w.phys.bodies.get(b.handle) else {
            return loads;
        };
        if clearance_m(rb, b, &w.inputs.terrain, 0.0) >= 0.0 {
            return loads;
        }
        let motion = body_motion(rb, b.local_com_m);
        w.inputs.law.wrench(
            &b.facets,
            &motion,
            &w.inputs.terrain,
            scratch,
            Some(&mut loads),
        );
        loads
    }

    /// Joint `k`'s frame on its child in the world now: its anchor (m) and its rotation
    /// `[x, y, z, w]` (the frame's `x` is the joint's axis).
    pub fn joint_frame(&self, k: usize) -> Option<([f64; 3], [f64; 4])> {
        let j = self.world.joints.get(k)?;
        let p = self.world.parts.get(j.child)?;
        let rb = self.world.world.phys.bodies.get(p.handle)?;
        let f = *rb.position() * j.frame2;
        Some((a3(f.translation), f.rotation.to_array()))
    }

    /// The last step's duration, s (rapier's step; 0 before the first).
    fn last_dt_s(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.world.world.phys.integration_parameters.dt
        }
    }

    /// Joint `k`'s constraint reaction over the last step: force (N) and torque (N m) in the
    /// joint's frame on its parent (rapier's impulses over the step; zeros before the first).
    pub fn joint_reaction(&self, k: usize) -> Option<[f64; 6]> {
        let j = self.world.joints.get(k)?;
        let joint = self.world.world.phys.impulse_joints.get(j.handle)?;
        let dt = self.last_dt_s();
        if dt <= 0.0 {
            return Some([0.0; 6]);
        }
        let i = joint.impulses;
        Some([0, 1, 2, 3, 4, 5].map(|n| i[n] / dt))
    }

    /// What joint `k`'s drive applied along (prismatic, N) or about (revolute, N m) its axis
    /// over the last step: a torque drive its clipped target, a position or velocity drive its
    /// motor's impulse over the step. `None` without a drive.
    pub fn drive_effort(&self, k: usize) -> Option<f64> {
        let j = self.world.joints.get(k)?;
        let d = j.drive.as_ref()?;
        let ax = axis_of(j.kind)?;
        Some(match (d.mode, d.handle) {
            (DriveMode::Torque, _) | (_, None) => {
                let cap = d.max_force.unwrap_or(f64::INFINITY);
                d.target.at(self.t_s).clamp(-cap, cap)
            }
            (_, Some(h)) => {
                let dt = self.last_dt_s();
                if dt > 0.0 {
                    motor_impulse(&self.world.world.phys, h, ax) / dt
                } else {
                    0.0
                }
            }
        })
    }

    /// Joint `k`'s drive target now (m, rad, m/s, rad/s, N or N m by its mode).
    pub fn drive_target(&self, k: usize) -> Option<f64> {
        let d = self.world.joints.get(k)?.drive.as_ref()?;
        Some(d.target.at(self.t_s))
    }

    /// Hold joint `k`'s drive target at `value` from the next step on (it replaces the scene's
    /// `target` or `target_file`): a position (m or rad, 0 at t = 0), a velocity (m/s or
    /// rad/s) or a force or torque (N or N m, clipped to `max_force`) by the drive's mode.
    pub fn set_drive_target(&mut self, k: usize, value: f64) -> Result<(), DriveError> {
        let n = self.world.joints.len();
        let j = self
            .world
            .joints
            .get_mut(k)
            .ok_or(DriveError::NoJoint(k, n))?;
        if !value.is_finite() {
            return Err(DriveError::NotFinite {
                joint: j.name.clone(),
                value,
            });
        }
        let (Some(d), Some(ax)) = (j.drive.as_mut(), axis_of(j.kind)) else {
            return Err(DriveError::NoDrive(j.name.clone()));
        };
        d.target = super::build::Target::Constant(value);
        if let Some(h) = d.handle
            && let Some(joint) = self.world.world.phys.impulse_joints.get_mut(h, true)
        {
            match d.mode {
                DriveMode::Position => {
                    joint
                        .data
                        .set_motor_position(ax, value, d.stiffness, d.damping);
                }
                DriveMode::Velocity => {
                    let c = joint.data.motors[ax as usize].damping;
                    joint.data.set_motor_velocity(ax, value, c);
                }
                DriveMode::Torque => {}
            }
        }
        Ok(())
    }

    /// The index of the body named `name` in [`super::GeneralWorld::parts`].
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.world.parts.iter().position(|p| p.name == name)
    }

    /// The index of the joint named `name` in [`super::GeneralWorld::joints`].
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.world.joints.iter().position(|j| j.name == name)
    }
}
