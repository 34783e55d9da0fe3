//! What the general world's names mean in rapier's terms: a body's centre of mass and twist,
//! a joint's position and velocity along or about its axis, the kinetic and potential energy.

use super::build::{GeneralWorld, PartBody, PartJoint};
use crate::world::v3;
use rapier3d_f64::glamx::{DMat3, DVec3};
use rapier3d_f64::prelude::*;
use sandhopper_scene::scene::assembly::{JointKind, PartKind};

/// A body's centre of mass in the world, m.
pub fn com(w: &GeneralWorld, p: &PartBody) -> DVec3 {
    w.world.phys.bodies.get(p.handle).map_or(DVec3::ZERO, |rb| {
        rb.position() * v3(p.mass.center_of_mass_m)
    })
}

/// The world pose of a joint's frame on one side (`None`: the world).
fn frame(w: &GeneralWorld, body: Option<usize>, local: &Pose) -> Pose {
    match body {
        Some(i) => w
            .world
            .phys
            .bodies
            .get(w.parts[i].handle)
            .map_or(*local, |rb| *rb.position() * *local),
        None => *local,
    }
}

/// Velocity of the material point of `body` at `p` (zero for the world), m/s.
fn point_velocity(w: &GeneralWorld, body: Option<usize>, p: DVec3) -> (DVec3, DVec3) {
    let Some(i) = body else {
        return (DVec3::ZERO, DVec3::ZERO);
    };
    let part = &w.parts[i];
    match w.world.phys.bodies.get(part.handle) {
        Some(rb) => {
            let c = rb.position() * v3(part.mass.center_of_mass_m);
            (rb.linvel() + rb.angvel().cross(p - c), rb.angvel())
        }
        None => (DVec3::ZERO, DVec3::ZERO),
    }
}

/// The work over a step of a kinematic body on the dynamic body at the other side of joint
/// `j`, through the joint, J (0 when neither or both sides are kinematic, or the other side is
/// not dynamic).
///
/// Rapier's joint impulses (`impulses`: its constraint rows, along and about the parent's joint
/// frame's axes; `motors`: the spring's or drive's motor, [`motor_impulse`]) are kept as
/// impulses on the parent; their negatives act on the child. On an ideal joint the child's point at the anchor moves as the parent's along every
/// row the joint holds, and the motors' work relative to the parent is booked as the spring's
/// or the drive's; what is left of the joint's work on the dynamic side is its impulse times
/// the kinematic side's velocity at the anchor: `(J + J_m a) . v_k + (L + L_m a) . omega_k`
/// (`a` the joint's axis), with the sign of the side the dynamic body is on.
pub fn kinematic_work_j(w: &GeneralWorld, j: &PartJoint, drive: Option<ImpulseJointHandle>) -> f64 {
    let is = |i: Option<usize>, kind: PartKind| i.is_some_and(|i| w.parts[i].kind == kind);
    let (kinematic, sign) =
        if is(j.parent, PartKind::Kinematic) && is(Some(j.child), PartKind::Dynamic) {
            (j.parent, 1.0)
        } else if is(Some(j.child), PartKind::Kinematic) && is(j.parent, PartKind::Dynamic) {
            (Some(j.child), -1.0)
        } else {
            return 0.0;
        };
    let Some(joint) = w.world.phys.impulse_joints.get(j.handle) else {
        return 0.0;
    };
    let f1 = frame(w, j.parent, &j.frame1);
    let basis = DMat3::from_quat(f1.rotation);
    let i = &joint.impulses;
    // Rapier keeps the rows' impulses as it keeps the motors': with the sign of the parent's.
    let mut lin = basis * DVec3::new(-i[0], -i[1], -i[2]);
    let mut ang = basis * DVec3::new(-i[3], -i[4], -i[5]);
    let axis = f1.rotation * DVec3::X;
    if let Some(ax) = axis_of(j.kind) {
        let m: f64 = std::iter::once(j.handle)
            .chain(drive)
            .map(|h| motor_impulse(&w.world.phys, h, ax))
            .sum();
        match j.kind {
            JointKind::Revolute => ang += axis * m,
            _ => lin += axis * m,
        }
    }
    let (v, omega) = point_velocity(w, kinematic, f1.translation);
    sign * (lin.dot(v) + ang.dot(omega))
}

/// A joint's world axis (the parent's frame's `x`), its anchor on the child, and the child's
/// velocity relative to the parent along or about the axis (m/s or rad/s).
pub fn joint_axis_and_rate(w: &GeneralWorld, j: &PartJoint) -> (DVec3, DVec3, f64) {
    let f1 = frame(w, j.parent, &j.frame1);
    let f2 = frame(w, Some(j.child), &j.frame2);
    let axis = f1.rotation * DVec3::X;
    let anchor = f2.translation;
    let (v1, w1) = point_velocity(w, j.parent, anchor);
    let (v2, w2) = point_velocity(w, Some(j.child), anchor);
    let rate = match j.kind {
        JointKind::Revolute => (w2 - w1).dot(axis),
        JointKind::Prismatic => (v2 - v1).dot(axis),
        _ => 0.0,
    };
    (axis, anchor, rate)
}

/// A joint's position along its axis (m) or its angle about it (rad, in `(-pi, pi]`; the run
/// unwraps it), 0 at t = 0.
pub fn joint_position_raw(w: &GeneralWorld, j: &PartJoint) -> f64 {
    let f1 = frame(w, j.parent, &j.frame1);
    let f2 = frame(w, Some(j.child), &j.frame2);
    match j.kind {
        JointKind::Prismatic => (f2.translation - f1.translation).dot(f1.rotation * DVec3::X),
        JointKind::Revolute => {
            let q = f1.rotation.inverse() * f2.rotation;
            2.0 * q.x.atan2(q.w)
        }
        _ => 0.0,
    }
}

/// The angle `a` brought within `pi` of `near` by whole turns.
pub fn unwrap_near(a: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a + tau * ((near - a) / tau).round()
}

/// Kinetic energy of the dynamic bodies, J.
pub fn kinetic_j(w: &GeneralWorld) -> f64 {
    w.parts
        .iter()
        .filter(|p| p.kind == PartKind::Dynamic)
        .filter_map(|p| {
            let rb = w.world.phys.bodies.get(p.handle)?;
            Some(crate::energy::kinetic_j(
                rb,
                p.mass.mass_kg,
                p.mass.inertia_about_com_kg_m2,
            ))
        })
        .sum()
}

/// Gravitational energy of the dynamic bodies, `sum m g z`, J.
pub fn potential_j(w: &GeneralWorld) -> f64 {
    let g = w.world.inputs.gravity_m_per_s2;
    w.parts
        .iter()
        .filter(|p| p.kind == PartKind::Dynamic)
        .map(|p| p.mass.mass_kg * g * com(w, p).z)
        .sum()
}

/// Total angular momentum of the dynamic bodies about the world origin, kg m^2/s.
pub fn angular_momentum(w: &GeneralWorld) -> DVec3 {
    let mut l = DVec3::ZERO;
    for p in w.parts.iter().filter(|p| p.kind == PartKind::Dynamic) {
        let Some(rb) = w.world.phys.bodies.get(p.handle) else {
            continue;
        };
        let r = DMat3::from_quat(*rb.rotation());
        let i = p.mass.inertia_about_com_kg_m2;
        let i_body = DMat3::from_cols(
            v3([i[0][0], i[1][0], i[2][0]]),
            v3([i[0][1], i[1][1], i[2][1]]),
            v3([i[0][2], i[1][2], i[2][2]]),
        );
        let c = rb.position() * v3(p.mass.center_of_mass_m);
        l += r * i_body * r.transpose() * rb.angvel() + p.mass.mass_kg * c.cross(rb.linvel());
    }
    l
}

/// Depth of a body's deepest vertex below the free surface, m (negative: above).
pub fn deepest_m(w: &GeneralWorld, p: &PartBody) -> f64 {
    let Some(rb) = w.world.phys.bodies.get(p.handle) else {
        return f64::NEG_INFINITY;
    };
    let pos = rb.position();
    let t = &w.world.inputs.terrain;
    p.mesh
        .vertices
        .iter()
        .map(|v| {
            let q = pos * v3(*v);
            t.height_m(q.x, q.y) - q.z
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

pub fn spring_energy(j: &PartJoint, x: f64) -> f64 {
    j.spring
        .map_or(0.0, |[k, _, rest]| 0.5 * k * (x - rest) * (x - rest))
}

/// The free axis of a joint as rapier's.
pub fn axis_of(kind: JointKind) -> Option<JointAxis> {
    match kind {
        JointKind::Revolute => Some(JointAxis::AngX),
        JointKind::Prismatic => Some(JointAxis::LinX),
        _ => None,
    }
}

/// The impulse a joint's motor on `axis` gave the child along it over the last step.
pub fn motor_impulse(phys: &PhysicsWorld, h: ImpulseJointHandle, axis: JointAxis) -> f64 {
    phys.impulse_joints
        .get(h)
        .map_or(0.0, |j| -j.data.motors[axis as usize].impulse)
}

/// The unwrapped angle after a step: the previous unwrapped angle plus the raw change brought
/// within half a turn.
pub fn unwrap_delta(prev: f64, prev_raw: f64, raw: f64) -> f64 {
    prev + unwrap_near(raw - prev_raw, 0.0)
}
