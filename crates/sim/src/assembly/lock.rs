//! The spring lock as a component of any prismatic joint of the general world
//! (`joint.lock_at_rest`; the hopper mechanism's own lock is [`crate::run::lock`], of which this
//! is the general form). When the joint reaches its `rest` it is locked there: the seed paper's
//! lock at natural length (Sakamoto et al., Sec. 2; physics.md section 4), a perfectly inelastic
//! collision of the joint's two sides along its axis, realised at once by an impulse.
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | joint axis in the world (the parent's frame's `x`) | `a` | - |
//! | the child's anchor (its joint frame's origin) | `p` | m |
//! | joint position, 0 at t = 0 | `x` | m |
//! | a side: the joint's body with the bodies welded to it by `fixed` joints, as one rigid body | mass `M`, centre `c`, inertia `I` (world, about `c`) | kg, m, kg m^2 |
//! | the anchor's arm on a side | `r = p - c` | m |
//! | relative velocity of the child's side at `p` along `a` | `v_rel` | m/s |
//! | inverse effective mass | `1/mu = sum over both sides of 1/M + (r x a) . I^-1 (r x a)` | 1/kg |
//! | impulse on the parent's side along `+a` (the child's gets `-P a`) | `P = mu v_rel` | N s |
//!
//! A side that holds the world, a `fixed` or a `kinematic` body does not move (its `1/M` and
//! `I^-1` are zero). A side of one body takes rapier's effective inverse mass and inertia, zero
//! along its `locked_axes` (as the hopper's lock); a side of several bodies may not lock axes
//! (refused by [`check_sides`]).
//!
//! **When.** The joint starts at `x = 0` and its spring drives it towards `rest`; after a step
//! from `t0` to `t1` in which the distance to `rest` along that way, `d = (x - rest) s` (`s` the
//! sign of `rest`, `+1` for `rest = 0`), went from `d0 < 0` to `d1 >= 0`, the lock time is
//! interpolated linearly, `t_lock = t0 + dt d0 / (d0 - d1)`.
//!
//! **The exchange** (at `t1`, on rapier's state): `+P a` at `p` on the parent's side, `-P a` at
//! `p` on the child's. Then `v_rel' = v_rel - P / mu = 0`; linear and angular momentum are
//! conserved (equal and opposite impulses on one line), and the kinetic energy drops by
//! `mu v_rel^2 / 2`, booked as the spring's (negative) work. The joint is then held by its
//! limits `[x1, x1]` and its motor removed: with no relative velocity left, the limit carries
//! the constraint force only.

use super::build::{GeneralWorld, PartJoint};
use super::state;
use crate::SimError;
use crate::world::v3;
use rapier3d_f64::glamx::{DMat3, DVec3};
use rapier3d_f64::prelude::*;
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::assembly::{JointKind, PartKind};
use sandhopper_scene::scene::assembly::{LoadedGeneral, LockedAxes};

/// One side of the exchange: the bodies (indices into [`GeneralWorld::parts`]) that move as
/// one with the joint's body.
#[derive(Debug, Clone, PartialEq)]
pub struct Side {
    pub members: Vec<usize>,
    /// The world, a fixed or a kinematic body is on it: it does not move.
    pub immovable: bool,
}

/// The side of body `body` (`None`: the world) of joint `k`: the bodies welded to it by
/// `fixed` joints other than `k`.
pub fn side_of(joints: &[PartJoint], kinds: &[PartKind], k: usize, body: Option<usize>) -> Side {
    let Some(b) = body else {
        return Side {
            members: Vec::new(),
            immovable: true,
        };
    };
    let mut members = vec![b];
    let mut immovable = false;
    let mut i = 0;
    while i < members.len() {
        let m = members[i];
        for (n, j) in joints.iter().enumerate() {
            if n == k || j.kind != JointKind::Fixed {
                continue;
            }
            let other = match (j.parent, j.child) {
                (p, c) if c == m => p,
                (Some(p), c) if p == m => Some(c),
                _ => continue,
            };
            match other {
                None => immovable = true,
                Some(o) if !members.contains(&o) => members.push(o),
                Some(_) => {}
            }
        }
        i += 1;
    }
    immovable |= members.iter().any(|&m| kinds[m] != PartKind::Dynamic);
    members.sort_unstable();
    Side { members, immovable }
}

/// Refuse a lock whose side of several welded bodies (moving as one rigid body) holds a body
/// that locks axes, naming its `locked_axes`.
pub fn check_sides(lg: &LoadedGeneral, gw: &GeneralWorld) -> Result<(), SimError> {
    let sc = &lg.scene;
    let kinds: Vec<PartKind> = gw.parts.iter().map(|p| p.kind).collect();
    for (k, j) in gw.joints.iter().enumerate().filter(|(_, j)| j.lock) {
        for body in [j.parent, Some(j.child)] {
            let side = side_of(&gw.joints, &kinds, k, body);
            let guided = side
                .members
                .iter()
                .find(|&&m| sc.body[m].locked_axes != LockedAxes::None);
            if let (true, Some(&m)) = (side.members.len() > 1, guided) {
                return Err(SceneError::SceneValue {
                    path: lg.path.clone(),
                    key: format!("body.{}.locked_axes", sc.body[m].name),
                    value: format!("{:?}", sc.body[m].locked_axes),
                    allowed: format!(
                        "\"none\" (the body is welded into one side of the lock of joint `{}`, which moves as one rigid body)",
                        j.name
                    ),
                }
                .into());
            }
        }
    }
    Ok(())
}

/// A lock that happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockRecord {
    /// When the joint reached `rest` (interpolated inside the step), s.
    pub t_s: f64,
    /// The joint's position where it is held, m.
    pub position_m: f64,
    /// `v_rel` before the exchange, m/s.
    pub rel_velocity_m_per_s: f64,
    /// `1/mu`, 1/kg.
    pub inv_mass_per_kg: f64,
    /// `P`, N s.
    pub impulse_n_s: f64,
    /// `mu v_rel^2 / 2`, J.
    pub loss_j: f64,
}

/// The lock of one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLock {
    /// The joint (index into [`GeneralWorld::joints`]).
    pub joint: usize,
    /// The parent's side and the child's.
    pub sides: [Side; 2],
    rest_m: f64,
    way: f64,
    prev_m: f64,
    pub locked: Option<LockRecord>,
}

/// The locks of a general world: one for each prismatic joint with `lock_at_rest`.
pub fn locks_of(gw: &GeneralWorld) -> Vec<JointLock> {
    let kinds: Vec<PartKind> = gw.parts.iter().map(|p| p.kind).collect();
    gw.joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.lock && j.kind == JointKind::Prismatic)
        .map(|(k, j)| {
            let rest_m = j.spring.map_or(0.0, |s| s[2]);
            JointLock {
                joint: k,
                sides: [
                    side_of(&gw.joints, &kinds, k, j.parent),
                    side_of(&gw.joints, &kinds, k, Some(j.child)),
                ],
                rest_m,
                way: if rest_m < 0.0 { -1.0 } else { 1.0 },
                prev_m: state::joint_position_raw(gw, j),
                locked: None,
            }
        })
        .collect()
}

/// A side's inverse mass along `a` for an impulse at `p`, and (several bodies) its centre
/// and inverse inertia, to apply one there.
struct Rigid {
    inv_m: f64,
    com: DVec3,
    inv_i: Option<DMat3>,
}

fn rigid(gw: &GeneralWorld, side: &Side, p: DVec3, a: DVec3) -> Option<Rigid> {
    if side.immovable || side.members.is_empty() {
        return None;
    }
    let bodies = &gw.world.phys.bodies;
    if let [m] = side.members[..] {
        let rb = bodies.get(gw.parts[m].handle)?;
        let mp = rb.mass_properties();
        let com = mp.world_com;
        let rxa = (p - com).cross(a);
        let turn = mp.effective_world_inv_inertia * rxa;
        let inv_m = a.dot(mp.effective_inv_mass * a) + rxa.dot(turn);
        return Some(Rigid {
            inv_m,
            com,
            inv_i: None,
        });
    }
    let mut mass = 0.0;
    let mut first = DVec3::ZERO;
    for &m in &side.members {
        let part = &gw.parts[m];
        let rb = bodies.get(part.handle)?;
        mass += part.mass.mass_kg;
        first += (rb.position() * v3(part.mass.center_of_mass_m)) * part.mass.mass_kg;
    }
    let com = first / mass;
    let mut inertia = DMat3::ZERO;
    for &m in &side.members {
        let part = &gw.parts[m];
        let rb = bodies.get(part.handle)?;
        let i = part.mass.inertia_about_com_kg_m2;
        let i_body = DMat3::from_cols(
            v3([i[0][0], i[1][0], i[2][0]]),
            v3([i[0][1], i[1][1], i[2][1]]),
            v3([i[0][2], i[1][2], i[2][2]]),
        );
        let r = DMat3::from_quat(*rb.rotation());
        let d = rb.position() * v3(part.mass.center_of_mass_m) - com;
        let shift = DMat3::from_diagonal(DVec3::splat(d.dot(d)))
            - DMat3::from_cols(d * d.x, d * d.y, d * d.z);
        inertia += r * i_body * r.transpose() + shift * part.mass.mass_kg;
    }
    let inv_i = inertia.inverse();
    let rxa = (p - com).cross(a);
    Some(Rigid {
        inv_m: 1.0 / mass + rxa.dot(inv_i * rxa),
        com,
        inv_i: Some(inv_i),
    })
}

/// Apply the impulse `j` at `p` to a side.
fn push(gw: &mut GeneralWorld, side: &Side, rigid: &Rigid, j: DVec3, p: DVec3) {
    let Some(inv_i) = rigid.inv_i else {
        if let Some(&m) = side.members.first()
            && let Some(rb) = gw.world.phys.bodies.get_mut(gw.parts[m].handle)
        {
            rb.apply_impulse_at_point(j, p, true);
        }
        return;
    };
    let mass: f64 = side.members.iter().map(|&m| gw.parts[m].mass.mass_kg).sum();
    let dv = j / mass;
    let dw = inv_i * (p - rigid.com).cross(j);
    for &m in &side.members {
        let part = &gw.parts[m];
        let Some(rb) = gw.world.phys.bodies.get_mut(part.handle) else {
            continue;
        };
        let c = rb.position() * v3(part.mass.center_of_mass_m);
        let v = rb.linvel() + dv + dw.cross(c - rigid.com);
        let w = rb.angvel() + dw;
        rb.set_linvel(v, true);
        rb.set_angvel(w, true);
    }
}

impl JointLock {
    /// Arm the lock again (a re-arm let go, [`super::rearm`]): it locks when the joint next
    /// reaches `rest` from where it is now.
    pub fn arm(&mut self, gw: &GeneralWorld) {
        self.locked = None;
        self.prev_m = state::joint_position_raw(gw, &gw.joints[self.joint]);
    }

    /// Lock the joint if it reached `rest` in the step of length `dt_s` that ended at `t_s`;
    /// the record of the lock, once.
    pub fn decide(&mut self, gw: &mut GeneralWorld, t_s: f64, dt_s: f64) -> Option<LockRecord> {
        if self.locked.is_some() {
            return None;
        }
        let j = &gw.joints[self.joint];
        let x1 = state::joint_position_raw(gw, j);
        let x0 = std::mem::replace(&mut self.prev_m, x1);
        let (d0, d1) = ((x0 - self.rest_m) * self.way, (x1 - self.rest_m) * self.way);
        if d1 < 0.0 {
            return None;
        }
        let theta = crate::run::lock::crossing_fraction(d0, d1);
        let (a, p, v_rel) = state::joint_axis_and_rate(gw, j);
        let handle = j.handle;
        let parent = rigid(gw, &self.sides[0], p, a);
        let child = rigid(gw, &self.sides[1], p, a);
        let inv_mass =
            parent.as_ref().map_or(0.0, |r| r.inv_m) + child.as_ref().map_or(0.0, |r| r.inv_m);
        let impulse = if inv_mass > 0.0 && inv_mass.is_finite() {
            v_rel / inv_mass
        } else {
            0.0
        };
        if let Some(r) = &parent {
            let side = self.sides[0].clone();
            push(gw, &side, r, a * impulse, p);
        }
        if let Some(r) = &child {
            let side = self.sides[1].clone();
            push(gw, &side, r, -a * impulse, p);
        }
        if let Some(joint) = gw.world.phys.impulse_joints.get_mut(handle, true) {
            joint
                .data
                .set_motor(JointAxis::LinX, 0.0, 0.0, 0.0, 0.0)
                .set_motor_max_force(JointAxis::LinX, 0.0)
                .set_limits(JointAxis::LinX, [x1, x1]);
        }
        let record = LockRecord {
            t_s: t_s - dt_s + theta * dt_s,
            position_m: x1,
            rel_velocity_m_per_s: v_rel,
            inv_mass_per_kg: inv_mass,
            impulse_n_s: impulse,
            loss_j: 0.5 * impulse * v_rel,
        };
        self.locked = Some(record);
        Some(record)
    }
}
