//! The RFT force hook: before every rapier step, the sand's wrench on each body.
//!
//! Two treatments, by the kind of law:
//!
//! * **Elastic** (`paper`, the seed paper's Eq. 5): the force depends on depth only, so it is
//!   an ordinary external force, evaluated from the pose at the start of the step and added to
//!   the body (`reset_forces`, then `add_force`: rapier keeps user forces between steps).
//! * **Resistive** (`rft`, `dynamic-rft`): quasi-static RFT depends on the *direction* of motion
//!   and jumps at rest, like dry friction. Applied explicitly it chatters (rapier-notes: on and
//!   off thousands of times per hop). So the resistance is made implicit: a joint from the fixed
//!   ground to the body, re-anchored at the body's centre of mass every step with world-aligned
//!   axes, carries a velocity motor on each of its six axes (target 0, damping
//!   [`crate::world::SAND_MOTOR_DAMPING`], `MotorModel::ForceBased`) whose force cap is set to
//!   the sand's resistance along that axis. Rapier's solver then applies at most that force and
//!   exactly what is needed to stop the body: a stepper whose load is below its resistance stays
//!   put, with no chatter and no drift.
//!
//! Per axis `i` (linear x, y, z at the centre of mass, then angular x, y, z), with `u_i` the
//! body's velocity component and `W` the RFT wrench for the body's current motion. The
//! holding rule (`solver.sand_hold`) decides which axes are held at their probe resistance:
//!
//! | state, `per-axis` (default) | cap of motor `i` | explicit part |
//! |---|---|---|
//! | moving along `i` (`|u_i| > eps`), `W_i` opposes `u_i` | `|W_i|` | 0 |
//! | moving along `i`, `W_i` does not oppose `u_i` (lift, thrust from motion on other axes) | 0 | `W_i` |
//! | at rest along `i` (whether or not the body moves on other axes) | resistance to motion along `-sign(P_i)` (a probe of RFT for a unit motion along that axis; for `dynamic-rft` of its quasi-static part, the limit at rest; both ways, the larger, when `P_i = 0`) | `W_i` (induced by the other axes' motion) |
//!
//! | state, `at-rest` | motor `i` | explicit part |
//! |---|---|---|
//! | the body at rest on all six axes | held: cap the probe resistance, as `per-axis` at rest | 0 |
//! | the body moving, `u_i != 0` and `W_i` opposes `u_i` | cap `|W_i|`, target 0 | 0 |
//! | the body moving, otherwise, `c = -dW_i/du_i > 0` | a damper: target `u_i + W_i / c`, damping `c`, cap `|W_i| + c h` (`Sense::damper`) | 0 |
//! | the body moving, otherwise, `c <= 0` | 0 | `W_i` |
//!
//! Quasi-static RFT is rate-independent (`W(lambda u) = W(u)`), so once the body moves the
//! resistance to adding a small motion along an axis is the change of the wrench with the
//! direction of motion, `dW_i/du_i`, of order `|W| / |u|`, not the resistance to a unit motion
//! along that axis alone: `per-axis` holds such an axis with a stiction the law does not have
//! (docs/physics/terrain.md, section 6). `at-rest` applies the law's wrench of the actual
//! motion on every axis; the force an axis with no motion of its own feels is the law
//! linearised about the current motion, `W_i(u) - c (v_i - u_i)`, made implicit as a motor
//! (an explicit `W_i` that the axis's own motion then changes overshoots the balance and
//! chatters, rapier-notes). A guided body with one free axis, or a body at rest, is the same
//! under both rules.
//!
//! Depth, `in sand` and the probes are measured against the scene's free surface
//! ([`Terrain`]: flat, a hillside or a heightfield), vertically.
//!
//! `P_i` is the motor's impulse of the previous step: it tells which way the load pushes, so
//! that a stepper held against sinking (penetration resistance, `alpha_z(0, pi/2)`) is held
//! against extraction with the smaller extraction resistance (`alpha_z(0, -pi/2)`) one step
//! after the load reverses. Probes are cached while the pose does not change. The sand force
//! reported is the explicit part plus the motor impulses over the step.
//!
//! The work booked for a step is the kinetic energy the sand's impulse adds,
//! `dt f . (u_start + u_end) / 2` (exact for constant impulses, so a motor that stops a body
//! books the `m v^2 / 2` it took).
//!
//! With `medium.recoverable_fraction = r > 0` (elasto-plastic RFT, [`crate::elastoplastic`]) a
//! body on its elastic branch gets the elastic force as an explicit force instead of the
//! translational caps and explicit part above; its rotational axes keep the table. `r = 0`
//! skips all of it.

use crate::elastoplastic::Elastoplastic;

mod body_state;
mod geometry;
mod sense;
use crate::world::{SAND_AXES, SimBody, SimWorld, a3, v3};
pub use crate::world::{box_corners, inside_extent};
use body_state::{AxisMode, BodyState, LOCK_BITS};
pub use body_state::{
    DAMPER_STEP, PROBE_TOLERANCE_M, PROBE_TOLERANCE_OF_DEPTH, REST_SPEED_M_PER_S,
};
pub use geometry::{
    body_motion, clearance_m, deepest_vertex_depth_m, lowest_z, lowest_z_bound, within_of_surface,
};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::{FacetLoad, KernelScratch};
use sandhopper_rft::law::StressLaw;
pub use sandhopper_scene::scene::SandHold;
use sense::Sense;
use std::sync::Arc;

/// Sign of rapier's motor impulse as an impulse on body 2 along the joint axis (checked by the
/// `resting_stepper` tests).
const MOTOR_IMPULSE_SIGN: f64 = -1.0;

/// Sign of a motor's target velocity against the body's velocity along the axis (rapier's
/// joint velocity is frame 1's relative to frame 2, the opposite of the body's, as the impulse).
const MOTOR_VELOCITY_SIGN: f64 = MOTOR_IMPULSE_SIGN;

/// A motor holds with room to spare while its impulse is below this fraction of its cap times
/// the step ([`Coupling::held`]).
pub const HELD_FRACTION: f64 = 0.9;

/// What the sand did to one body over the last step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SandLoad {
    /// Force by the sand, N (world).
    pub force_n: [f64; 3],
    /// Torque by the sand about the centre of mass, N m (world).
    pub torque_n_m: [f64; 3],
    /// Work done by the sand on the body during the step, J (<= 0 for a resistive law).
    pub work_j: f64,
    /// Depth of the lowest vertex below the surface, m (negative: above).
    pub depth_m: f64,
    /// Whether any part of the body is below the surface.
    pub in_sand: bool,
    /// Elasto-plastic only: the recoverable energy held by the sand after the step, J.
    pub recoverable_j: f64,
    /// Elasto-plastic only: the work of the elastic force over the step, J (part of `work_j`).
    pub elastic_work_j: f64,
}

/// How often the coupling changed the treatment of an axis between two consecutive steps in
/// the sand ([`Coupling::switches`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Switches {
    /// Body-steps in the sand.
    pub sand_steps: u64,
    /// Axis changes among held, capped and explicit between consecutive steps in the sand.
    pub changes: u64,
    /// The same per axis (linear x, y, z, then angular x, y, z).
    pub by_axis: [u64; 6],
}

/// The hook. One per run.
#[derive(Debug)]
pub struct Coupling {
    law: Arc<dyn StressLaw>,
    /// The law's limit at rest, for the holding probes when it differs from `law`
    /// (`dynamic-rft`: its quasi-static part; see [`Coupling::with_holding_law`]).
    holding: Option<Arc<dyn StressLaw>>,
    resistive: bool,
    scratch: KernelScratch,
    state: Vec<BodyState>,
    /// Elasto-plastic RFT (resistive laws with `r > 0` only).
    ep: Option<Elastoplastic>,
    hold: SandHold,
    switches: Switches,
}

impl Coupling {
    pub fn new(law: Arc<dyn StressLaw>, n_bodies: usize) -> Self {
        let resistive = law.is_resistive();
        Coupling {
            law,
            holding: None,
            resistive,
            scratch: KernelScratch::default(),
            state: vec![BodyState::default(); n_bodies],
            ep: None,
            hold: SandHold::default(),
            switches: Switches::default(),
        }
    }

    /// Which axes the sand joint holds at their probe resistance (`solver.sand_hold`; the
    /// module docs' table).
    pub fn with_hold(mut self, hold: SandHold) -> Self {
        self.hold = hold;
        self
    }

    /// The holding rule.
    pub fn hold(&self) -> SandHold {
        self.hold
    }

    /// How often the treatment of an axis changed between consecutive steps in the sand, over
    /// the run so far (a measure of chatter: an implicit resistance that settles changes
    /// rarely).
    pub fn switches(&self) -> Switches {
        self.switches
    }

    /// The law that holds an axis at rest (its probes), when it is not the law itself: the
    /// law's limit as the speed goes to 0. For `dynamic-rft` that is its quasi-static part,
    /// since the inertial stress `lambda rho (v.n)^2` vanishes at rest; a probe at the unit
    /// speed of [`Coupling`]'s table would hold with `lambda rho A (1 m/s)^2` more than the
    /// sand has. `None`: the law itself (rate-independent laws).
    pub fn with_holding_law(mut self, holding: Option<Arc<dyn StressLaw>>) -> Self {
        self.holding = holding;
        self
    }

    /// Elasto-plastic RFT with the recoverable fraction `r` (no effect for `r = 0` or an
    /// elastic law).
    pub fn with_recoverable_fraction(mut self, r: f64) -> Self {
        self.ep = if self.resistive {
            Elastoplastic::new(r, self.state.len())
        } else {
            None
        };
        self
    }

    /// The elasto-plastic state (`None` when off).
    pub fn elastoplastic(&self) -> Option<&Elastoplastic> {
        self.ep.as_ref()
    }

    pub fn law_name(&self) -> &'static str {
        self.law.name()
    }

    /// Set forces and motor caps for the coming step of length `dt_s`. With `per_facet`, the
    /// per-facet loads of each body are written into `per_facet[body]`.
    pub fn before_step(
        &mut self,
        w: &mut SimWorld,
        dt_s: f64,
        mut per_facet: Option<&mut Vec<Vec<FacetLoad>>>,
    ) {
        let terrain = &w.inputs.terrain;
        let Coupling {
            law,
            holding,
            resistive,
            scratch,
            state,
            ep,
            hold,
            switches,
        } = self;
        for (k, b) in w.bodies.iter().enumerate() {
            let st = &mut state[k];
            let Some(rb) = w.phys.bodies.get(b.handle) else {
                continue;
            };
            let loads = per_facet.as_deref_mut().and_then(|v| v.get_mut(k));
            let sense = Sense {
                law: law.as_ref(),
                holding: holding.as_deref().unwrap_or(law.as_ref()),
                scratch,
                terrain,
                dt_s,
                hold: *hold,
            };
            let before = st.mode;
            sense.plan(st, rb, b, *resistive, loads);
            if let Some(ep) = ep.as_mut()
                && !b.kinematic
            {
                let x = a3(rb.position() * v3(b.local_com_m));
                let free = [0, 1, 2].map(|i| !rb.locked_axes().contains(LOCK_BITS[i]));
                let y = [0, 1, 2].map(|i| if free[i] { st.rft_force_n[i] } else { 0.0 });
                let (m, dt) = (b.mass_kg, w.inputs.steps.contact_s);
                if let Some(f) = ep.plan(k, x, a3(rb.linvel()), st.in_sand, y, m, dt) {
                    st.caps[..3].fill(0.0);
                    st.explicit[..3].copy_from_slice(&f);
                    st.mode[..3].fill(AxisMode::Explicit);
                }
            }
            if st.in_sand && *resistive && !b.kinematic {
                switches.sand_steps += 1;
                for i in 0..6 {
                    if before[i] != AxisMode::Off && before[i] != st.mode[i] {
                        switches.changes += 1;
                        switches.by_axis[i] += 1;
                    }
                }
            }
            apply(&mut w.phys, b, st);
        }
    }

    /// Whether the step of length `dt_s` that just ended left every dynamic body at rest, held
    /// by the sand: a resistive law, at least one body in the sand, every body's speed (linear
    /// plus angular times its radius) at most [`REST_SPEED_M_PER_S`], and on every axis of a
    /// body in the sand the motor's impulse below `HELD_FRACTION` of its cap times `dt_s` (the
    /// resistance holds the load with room to spare, so a larger step holds it the same way).
    pub fn held(&self, w: &SimWorld, dt_s: f64) -> bool {
        // One body only: with a joint between two bodies, a change of step kicks the resting
        // body on it (rapier's joint solve; measured: 3e-4 rad/s after any change, even 1 %),
        // and the next growth kicks it again.
        if !self.resistive || self.ep.is_some() || w.bodies.len() != 1 {
            return false;
        }
        let mut any_in_sand = false;
        for (k, b) in w.bodies.iter().enumerate() {
            if b.kinematic {
                return false;
            }
            let Some(rb) = w.phys.bodies.get(b.handle) else {
                return false;
            };
            let speed = rb.linvel().length() + rb.angvel().length() * b.facets.radius_m();
            if speed > REST_SPEED_M_PER_S {
                return false;
            }
            let st = &self.state[k];
            if !st.in_sand {
                continue;
            }
            any_in_sand = true;
            let locked = rb.locked_axes();
            for i in 0..6 {
                if locked.contains(LOCK_BITS[i]) {
                    continue;
                }
                if st.explicit[i] != 0.0
                    || st.prev_impulse[i].abs() > HELD_FRACTION * st.caps[i] * dt_s
                {
                    return false;
                }
            }
        }
        any_in_sand
    }

    /// After the step: what the sand did (explicit part plus motor impulses).
    pub fn after_step(&mut self, w: &SimWorld, dt_s: f64) -> Vec<SandLoad> {
        let mut out = Vec::with_capacity(w.bodies.len());
        for (k, b) in w.bodies.iter().enumerate() {
            let st = &mut self.state[k];
            let mut imp = [0.0; 6];
            if let Some(jh) = b.sand_joint
                && let Some(j) = w.phys.impulse_joints.get(jh)
            {
                for (i, axis) in SAND_AXES.iter().enumerate() {
                    imp[i] = MOTOR_IMPULSE_SIGN * j.data.motors[*axis as usize].impulse;
                }
            }
            if st.in_sand {
                st.prev_impulse = imp.map(|p| if p.abs() > 0.0 { p } else { 0.0 });
            }
            let mut f = [0.0; 6];
            for i in 0..6 {
                f[i] = st.explicit[i] + imp[i] / dt_s;
            }
            let rb = w.phys.bodies.get(b.handle);
            let (v, om) = rb
                .map(|rb| (a3(rb.linvel()), a3(rb.angvel())))
                .unwrap_or(([0.0; 3], [0.0; 3]));
            // The work of the step's impulse `f dt` is the kinetic energy it adds, `f dt . u_mid`
            // with the mean of the start and end twists (exact for a body under constant
            // impulses: `m (v1^2 - v0^2) / 2 = m (v1 - v0) . (v0 + v1) / 2`).
            let end = [v[0], v[1], v[2], om[0], om[1], om[2]];
            let work = if b.kinematic {
                0.0
            } else {
                0.5 * dt_s
                    * (0..6)
                        .map(|i| f[i] * (st.start_twist[i] + end[i]))
                        .sum::<f64>()
            };
            let mut load = SandLoad {
                force_n: [f[0], f[1], f[2]],
                torque_n_m: [f[3], f[4], f[5]],
                work_j: work,
                depth_m: st.depth_m,
                in_sand: st.in_sand,
                ..SandLoad::default()
            };
            if let Some(ep) = self.ep.as_mut()
                && !b.kinematic
                && let Some(rb) = rb
            {
                let x1 = a3(rb.position() * v3(b.local_com_m));
                let v0 = [st.start_twist[0], st.start_twist[1], st.start_twist[2]];
                (load.recoverable_j, load.elastic_work_j) =
                    ep.after(k, load.force_n, v0, v, dt_s, x1);
            }
            out.push(load);
        }
        out
    }
}

/// Hand the plan of one body to rapier: the explicit part as user force and torque, the caps on
/// its sand joint (re-anchored at the centre of mass, world-aligned).
fn apply(phys: &mut PhysicsWorld, b: &SimBody, st: &mut BodyState) {
    if let Some(rb) = phys.bodies.get_mut(b.handle) {
        rb.reset_forces(false);
        rb.reset_torques(false);
        if !b.kinematic {
            let e = st.explicit;
            rb.add_force(DVec3::new(e[0], e[1], e[2]), false);
            rb.add_torque(DVec3::new(e[3], e[4], e[5]), false);
        }
    }
    // Out of the sand with the caps already at zero: leave the joint alone (touching it makes
    // rapier re-stage its joints).
    let idle = !st.in_sand && st.joint_idle;
    st.joint_idle = !st.in_sand;
    let Some(jh) = b.sand_joint.filter(|_| !idle) else {
        return;
    };
    let com = phys
        .bodies
        .get(b.handle)
        .map(|rb| (rb.position() * v3(b.local_com_m), rb.rotation().inverse()))
        .unwrap_or((DVec3::ZERO, Default::default()));
    if let Some(j) = phys.impulse_joints.get_mut(jh, false) {
        j.data
            .set_local_frame1(Pose::from_translation(com.0))
            .set_local_frame2(Pose::from_parts(v3(b.local_com_m), com.1));
        for (i, axis) in SAND_AXES.iter().enumerate() {
            let (target, damping) = st.target[i];
            j.data
                .set_motor_velocity(*axis, MOTOR_VELOCITY_SIGN * target, damping)
                .set_motor_max_force(*axis, st.caps[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::body_state::limit_induced;
    use super::*;
    use crate::run::sand::step_rapier;
    use crate::run::test_support::{RESTING_PLATE, world_of_text};

    /// The resting plate (80 x 60 mm, 16 g, horizontal) 16 mm deep, rocking about `x` at
    /// `omega` rad/s (its edges 3 cm from the axis at `0.03 omega` m/s), after a step whose
    /// motor impulse on `z` was `p_z` N s: one contact step. Returns the plate's vertical
    /// velocity after it, the sand's work over it, the induced (explicit) vertical force and
    /// the plate's radius.
    fn rock_once(omega: f64, p_z: f64) -> (f64, f64, f64, f64) {
        let mut w = world_of_text(RESTING_PLATE, &["stepper.initial_sinkage_m=0.016"]);
        let mut c =
            Coupling::new(w.inputs.law.clone(), w.bodies.len()).with_hold(SandHold::PerAxis);
        let dt = w.inputs.steps.contact_s;
        let h = w.bodies[0].handle;
        if let Some(rb) = w.phys.bodies.get_mut(h) {
            rb.set_angvel(DVec3::new(omega, 0.0, 0.0), false);
        }
        c.state[0].prev_impulse[2] = p_z;
        c.state[0].in_sand = true;
        c.before_step(&mut w, dt, None);
        let (induced, cap) = (c.state[0].explicit[2], c.state[0].caps[2]);
        step_rapier(&mut w, dt);
        let l = c.after_step(&w, dt);
        let vz = w.phys.bodies.get(h).map(|rb| rb.linvel().z).expect("plate");
        assert!(cap > 0.0, "the z axis is held");
        (vz, l[0].work_j, induced, w.bodies[0].facets.radius_m())
    }

    /// Quasi-static RFT is rate independent: the plate rocking at 4e-4 rad/s (edges at
    /// 1.2e-5 m/s) feels the full stress of the rocking, and its vertical parts do not cancel
    /// (the half going down meets the penetration resistance, the half going up the smaller
    /// extraction resistance), tens of newtons upwards. With the `z` motor holding against
    /// extraction (the load pulled up last step, so its cap is the extraction resistance, below
    /// that force), the unbounded split kicked the 16 g plate upwards at ~2 cm/s in one step,
    /// a thousand times the rocking's speed, with the sand doing positive work. Bounded
    /// ([`limit_induced`]): the plate's vertical velocity changes by at most the rocking's
    /// point speed, and the sand, resistive, does no positive work.
    #[test]
    fn slow_rocking_does_not_lift_the_plate() {
        let omega = 4e-4;
        let (vz, work, induced, radius) = rock_once(omega, -1e-6);
        let speed = omega * radius;
        assert!(induced.abs() > 0.0, "the rocking induces a vertical force");
        assert!(
            vz.abs() <= 1.0001 * speed,
            "vz {vz} against the rocking's {speed} m/s"
        );
        assert!(work <= 1e-15, "the sand did work {work} J");
        // The bound is m s / dt: 16 g at the rocking's speed over 1e-5 s.
        let bound = 0.016 * speed / 1e-5;
        assert!(
            induced.abs() <= bound * (1.0 + 1e-12),
            "{induced} vs {bound}"
        );
    }

    /// The angular bound uses the moment of inertia about the world axis: for the 16 g box
    /// plate with world extents `e` (80 x 60 x 4 mm, lying flat), `I_x = m (e_y^2 + e_z^2) / 12`
    /// and `I_y = m (e_x^2 + e_z^2) / 12`; turned 90 deg about `z` the two swap. An induced
    /// torque of 1 N m on each axis is cut to `I (s / r) / dt`.
    #[test]
    fn the_angular_bound_is_the_inertia_about_the_world_axis() {
        let mut seen = Vec::new();
        for turn in [0.0, std::f64::consts::FRAC_PI_2] {
            let mut w = world_of_text(RESTING_PLATE, &[]);
            let b = &w.bodies[0];
            if let Some(rb) = w.phys.bodies.get_mut(b.handle) {
                let q = rapier3d_f64::glamx::DQuat::from_rotation_z(turn) * rb.rotation();
                rb.set_rotation(q, false);
            }
            let rb = w.phys.bodies.get(b.handle).expect("plate");
            let (mut min, mut max) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for q in box_corners(rb, b) {
                for k in 0..3 {
                    min[k] = min[k].min(q[k]);
                    max[k] = max[k].max(q[k]);
                }
            }
            let e: Vec<f64> = (0..3).map(|k| max[k] - min[k]).collect();
            let mut sorted = e.clone();
            sorted.sort_by(f64::total_cmp);
            assert!((sorted[0] - 0.004).abs() < 1e-12 && (sorted[2] - 0.08).abs() < 1e-12);
            assert!((e[2] - 0.004).abs() < 1e-12, "lies flat: {e:?}");
            let m = b.mass_kg;
            let want = [
                m * (e[1] * e[1] + e[2] * e[2]) / 12.0,
                m * (e[0] * e[0] + e[2] * e[2]) / 12.0,
            ];
            let mut st = BodyState {
                explicit: [0.0, 0.0, 0.0, 1.0, 1.0, 0.0],
                ..BodyState::default()
            };
            let (s, r, dt) = (2e-5, b.facets.radius_m(), 1e-5);
            limit_induced(&mut st, rb, b, s, r, dt);
            for k in 0..2 {
                let bound = want[k] * (s / r) / dt;
                assert!(bound < 1.0, "{bound}");
                assert!(
                    (st.explicit[3 + k] - bound).abs() < 1e-9 * bound,
                    "turn {turn}: axis {k}: {} vs {bound}",
                    st.explicit[3 + k]
                );
            }
            seen.push([st.explicit[3], st.explicit[4]]);
        }
        assert!(
            (seen[0][0] - seen[1][1]).abs() < 1e-9 * seen[0][0],
            "{seen:?}"
        );
        assert!(
            (seen[0][1] - seen[1][0]).abs() < 1e-9 * seen[0][1],
            "{seen:?}"
        );
    }

    /// Real motion is left alone: rocking at 2 rad/s (edges at 6 cm/s) the induced force is
    /// far below the bound `m s / dt` and is applied as RFT gives it.
    #[test]
    fn fast_rocking_keeps_the_full_induced_force() {
        let (_, _, slow, _) = rock_once(4e-4, -1e-6);
        let (_, _, fast, radius) = rock_once(2.0, -1e-6);
        let bound = 0.016 * 2.0 * radius / 1e-5;
        assert!(fast.abs() > 1.0 && fast.abs() < bound, "{fast} vs {bound}");
        assert!(fast.abs() > 100.0 * slow.abs(), "{fast} vs {slow}");
    }
}
