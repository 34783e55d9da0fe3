//! What the coupling keeps of one body between steps ([`BodyState`]: the motors' last
//! impulses, caps and targets, the cached probes, each axis's treatment), the constants that
//! decide rest and re-probing, and the bound on a resistive law's explicit part
//! ([`limit_induced`]). Shared by the hook (`mod.rs`) and the planning (`sense.rs`).

use crate::world::{SimBody, a3};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::Wrench;

/// Below this speed (m/s) a linear axis counts as at rest; angular axes use it over the body's
/// radius.
pub const REST_SPEED_M_PER_S: f64 = 1e-5;

/// The difference step of `Sense::damper` as a fraction of the body's speed.
pub const DAMPER_STEP: f64 = 0.05;

/// Probe resistances are recomputed when the body has moved more than this since, m, or more
/// than [`PROBE_TOLERANCE_OF_DEPTH`] of its depth, whichever is larger.
pub const PROBE_TOLERANCE_M: f64 = 1e-6;

/// The probes' tolerance as a fraction of the body's depth (its lowest vertex below the
/// surface). A probe is a holding cap: the motor applies what holds the axis, up to the cap, so
/// the cap's value matters only where the load reaches it (the axis starts to slip). RFT's
/// stress is proportional to depth, so a cap from a pose `dz` away is off by about `dz / D`
/// of the resistance (2-3 `dz / D` for a wedge-shaped submerged part, whose area grows with
/// depth too): 0.1 % of the depth keeps it within 0.3 %, far below the coefficients' own
/// uncertainty. With the absolute 1e-6 m alone, a landed hopper rocking in the sand
/// (0.1-0.5 m/s) re-probed every axis at rest almost every step, 47 % of a traverse's time.
pub const PROBE_TOLERANCE_OF_DEPTH: f64 = 1e-3;

pub(super) const LOCK_BITS: [LockedAxes; 6] = [
    LockedAxes::TRANSLATION_LOCKED_X,
    LockedAxes::TRANSLATION_LOCKED_Y,
    LockedAxes::TRANSLATION_LOCKED_Z,
    LockedAxes::ROTATION_LOCKED_X,
    LockedAxes::ROTATION_LOCKED_Y,
    LockedAxes::ROTATION_LOCKED_Z,
];

#[derive(Debug, Clone, Default)]
pub(super) struct BodyState {
    pub(super) prev_impulse: [f64; 6],
    /// Twist `(v, omega)` at the start of the step, m/s and rad/s (world).
    pub(super) start_twist: [f64; 6],
    pub(super) explicit: [f64; 6],
    pub(super) caps: [f64; 6],
    /// Target velocity and damping of each motor (`(0, SAND_MOTOR_DAMPING)`: a hold).
    pub(super) target: [(f64, f64); 6],
    pub(super) in_sand: bool,
    pub(super) depth_m: f64,
    /// The sand joint was last set with zero caps out of the sand.
    pub(super) joint_idle: bool,
    /// The RFT force of the current motion, N (world; zero at rest).
    pub(super) rft_force_n: [f64; 3],
    /// Pose of the last kernel evaluation (its depth is `depth_m`).
    pub(super) last_pose: Option<([f64; 3], [f64; 4])>,
    pub(super) probe_pose: Option<([f64; 3], [f64; 4])>,
    pub(super) probe: [[Option<f64>; 2]; 6],
    /// How each axis was treated in the last step in the sand ([`AxisMode`]).
    pub(super) mode: [AxisMode; 6],
}

/// How the coupling treated one axis of a body over a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) enum AxisMode {
    /// Out of the sand, locked, or not yet planned.
    #[default]
    Off,
    /// Held at its probe resistance.
    Held,
    /// A motor capped at the law's resistance of the current motion.
    Capped,
    /// The law's force of the current motion, explicit.
    Explicit,
    /// The law's force linearised about the current motion, implicit (a damper).
    Damped,
}

pub(super) fn component(w: &Wrench, i: usize) -> f64 {
    if i < 3 {
        w.force_n[i]
    } else {
        w.torque_n_m[i - 3]
    }
}

/// Bound the explicit part of a resistive law (the forces that motion on other axes induces
/// along an axis, [`Coupling`]'s table) so that over the coming step of length `dt_s` it cannot
/// change the body's velocity along its axis by more than the speed of the motion that induces
/// it: `|E_i| <= m s / dt` on a linear axis, `|E_i| <= I_i (s / r) / dt` on an angular one, with
/// `s = |v| + |omega| r` the body's speed, `r` its radius and `I_i` its moment of inertia about
/// the world axis `i` through its centre of mass.
///
/// Quasi-static RFT is rate-independent: a plate that rocks at 4e-4 rad/s in the sand (its
/// edges at 2e-5 m/s) feels the full stress of the rocking, whose vertical parts do not cancel
/// (penetration resists more than extraction). The split applies that force, 34 N on the
/// paper's 16 g stepper, for a whole step along an axis at rest, and kicks it to 1.3 cm/s,
/// a thousand times the motion that caused it, against the motor that held it; a landed
/// traverse hopper was pumped out of the sand at 6 mm/s in a three-step cycle that never
/// settled (measured, hop 2 of `traverse_flat`), the sand doing positive work. The split's
/// premise, that the inducing motion persists over the step, holds only while the induced
/// velocity change stays below that motion's own speed; the bound is that condition. It grows
/// as `1 / dt`, so it is consistent (no effect as `dt -> 0`), and it leaves real motion alone:
/// the 16 g stepper sliding at 0.1 m/s may take 160 N of lift at the contact step.
pub(super) fn limit_induced(
    st: &mut BodyState,
    rb: &RigidBody,
    b: &SimBody,
    speed: f64,
    r: f64,
    dt_s: f64,
) {
    if dt_s <= 0.0 || st.explicit.iter().all(|e| *e == 0.0) {
        return;
    }
    // The body's own inertia (body axes, about its centre of mass), turned to the world.
    let rot = rb.rotation();
    let inertia = &b.inertia_kg_m2;
    for i in 0..6 {
        if st.explicit[i] == 0.0 {
            continue;
        }
        let scale = if i < 3 {
            b.mass_kg * speed
        } else {
            let mut e = DVec3::ZERO;
            e[i - 3] = 1.0;
            let l = a3(rot.inverse() * e);
            let i_axis: f64 = (0..3)
                .map(|j| l[j] * (0..3).map(|k| inertia[j][k] * l[k]).sum::<f64>())
                .sum();
            i_axis * speed / r
        };
        let bound = scale / dt_s;
        st.explicit[i] = st.explicit[i].clamp(-bound, bound);
    }
}
