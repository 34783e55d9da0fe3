//! The planning of one body for the coming step ([`Sense::plan`]): the law's wrench for its
//! motion, and per axis the treatment of the module table of [`super`] (held at a probe
//! resistance, capped, damped about the motion, or explicit) with the motor caps and targets
//! it sets.

use super::body_state::{
    AxisMode, BodyState, DAMPER_STEP, LOCK_BITS, PROBE_TOLERANCE_M, PROBE_TOLERANCE_OF_DEPTH,
    REST_SPEED_M_PER_S, component, limit_induced,
};
use super::geometry::{body_motion, clearance_m, deepest_vertex_depth_m};
use crate::world::{SAND_MOTOR_DAMPING, SimBody, a3, v3};
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::{BodyMotion, FacetLoad, KernelScratch, Wrench};
use sandhopper_rft::law::StressLaw;
use sandhopper_rft::terrain::Terrain;
use sandhopper_scene::scene::SandHold;

/// What the planning of one body needs besides its own state.
pub(super) struct Sense<'a> {
    pub(super) law: &'a dyn StressLaw,
    /// The law of the holding probes (the law's limit at rest).
    pub(super) holding: &'a dyn StressLaw,
    pub(super) scratch: &'a mut KernelScratch,
    /// The free surface (depth vertical below it).
    pub(super) terrain: &'a Terrain,
    /// The coming step, s.
    pub(super) dt_s: f64,
    pub(super) hold: SandHold,
}

type PoseKey = ([f64; 3], [f64; 4]);

impl Sense<'_> {
    /// Decide the explicit wrench and the motor caps of one body for the coming step.
    pub(super) fn plan(
        mut self,
        st: &mut BodyState,
        rb: &RigidBody,
        b: &SimBody,
        resistive: bool,
        mut loads: Option<&mut Vec<FacetLoad>>,
    ) {
        let terrain = self.terrain;
        let (v0, w0) = (rb.linvel(), rb.angvel());
        st.start_twist = [v0.x, v0.y, v0.z, w0.x, w0.y, w0.z];
        // Height above the local surface (on the flat bed `lowest - surface`: negative when
        // the lowest point is below the surface).
        let clearance = clearance_m(rb, b, terrain, 0.0);
        st.in_sand = clearance < 0.0;
        st.explicit = [0.0; 6];
        st.rft_force_n = [0.0; 3];
        st.caps = [0.0; 6];
        st.target = [(0.0, SAND_MOTOR_DAMPING); 6];
        st.mode = [AxisMode::Off; 6];
        if let Some(l) = loads.as_deref_mut() {
            l.clear();
        }
        if !st.in_sand {
            st.depth_m = -clearance;
            st.last_pose = None;
            st.prev_impulse = [0.0; 6];
            st.probe_pose = None;
            return;
        }
        let motion = body_motion(rb, b.local_com_m);
        let pose = (a3(rb.translation()), rb.rotation().to_array());
        let at_rest = resistive
            && !b.kinematic
            && v3(motion.linear_velocity_m_per_s).length()
                + v3(motion.angular_velocity_rad_per_s).length() * b.facets.radius_m()
                <= REST_SPEED_M_PER_S;
        // A resistive law's wrench of the current motion is only needed while moving (or
        // drawn); at rest only the probes matter, and the depth of an unchanged pose (already in
        // `st.depth_m`).
        let wr = if at_rest && loads.is_none() && st.last_pose == Some(pose) {
            Wrench::default()
        } else {
            let wr = self
                .law
                .wrench(&b.facets, &motion, terrain, self.scratch, loads);
            st.depth_m = if wr.max_depth_m.is_finite() {
                wr.max_depth_m
            } else {
                deepest_vertex_depth_m(rb, b, terrain)
            };
            st.last_pose = Some(pose);
            wr
        };
        st.rft_force_n = wr.force_n;
        if !resistive || b.kinematic {
            for i in 0..6 {
                st.explicit[i] = component(&wr, i);
            }
        } else {
            self.resistive_caps(st, rb, b, &motion, &wr, pose);
        }
    }

    /// The per-axis table of the module docs.
    fn resistive_caps(
        &mut self,
        st: &mut BodyState,
        rb: &RigidBody,
        b: &SimBody,
        motion: &BodyMotion,
        wr: &Wrench,
        pose: PoseKey,
    ) {
        let radius = b.facets.radius_m().max(1e-6);
        let v = motion.linear_velocity_m_per_s;
        let om = motion.angular_velocity_rad_per_s;
        let u: [f64; 6] = [v[0], v[1], v[2], om[0], om[1], om[2]];
        let speed = v3(v).length() + v3(om).length() * radius;
        let moving = speed > REST_SPEED_M_PER_S;
        // Probe caps are reused while the pose stays within the tolerance.
        let tol = PROBE_TOLERANCE_M.max(PROBE_TOLERANCE_OF_DEPTH * st.depth_m);
        let stale = st.probe_pose.is_none_or(|(t0, q0)| {
            let dt = (v3(t0) - v3(pose.0)).length();
            let dq = (0..4)
                .map(|i| (q0[i] - pose.1[i]).abs())
                .fold(0.0, f64::max);
            dt > tol || dq * radius > tol
        });
        if stale {
            st.probe_pose = Some(pose);
            st.probe = [[None; 2]; 6];
        }
        let locked = rb.locked_axes();
        for i in 0..6 {
            if locked.contains(LOCK_BITS[i]) {
                continue;
            }
            let eps = if i < 3 {
                REST_SPEED_M_PER_S
            } else {
                REST_SPEED_M_PER_S / radius
            };
            let wi = if moving { component(wr, i) } else { 0.0 };
            // Per-axis: the law's wrench only on axes that move themselves. At-rest: on every
            // axis of a moving body, and a force that opposes even a slow motion along the
            // axis is a cap (applied explicitly it would overshoot the rest it resists).
            let (law_axis, along) = match self.hold {
                SandHold::PerAxis => {
                    let a = moving && u[i].abs() > eps;
                    (a, a)
                }
                SandHold::AtRest => (moving, u[i] != 0.0),
            };
            if law_axis {
                // The law's wrench of the actual motion: a motor capped at it where it
                // opposes the motion along i, explicit where it does not (lift, thrust) or
                // where there is no motion along i.
                if along && wi * u[i] < 0.0 {
                    st.caps[i] = wi.abs();
                    st.mode[i] = AxisMode::Capped;
                } else if self.hold == SandHold::AtRest
                    && let Some((target, c, cap)) = self.damper(b, motion, wr, i, speed, radius)
                {
                    st.target[i] = (target, c);
                    st.caps[i] = cap;
                    st.mode[i] = AxisMode::Damped;
                } else {
                    st.explicit[i] = wi;
                    st.mode[i] = AxisMode::Explicit;
                }
                continue;
            }
            // At rest along i: forces that motion on other axes induces along i stay explicit,
            // and the motor holds up to the resistance against the way the load pushes.
            st.explicit[i] = wi;
            st.caps[i] = self.holding_cap(st, b, motion, i, radius);
            st.mode[i] = AxisMode::Held;
        }
        limit_induced(st, rb, b, speed, radius, self.dt_s);
    }

    /// The law's force along axis `i` linearised about the current motion `u`:
    /// `W_i(u) - c (v_i - u_i)`, with `c = -dW_i/du_i` from a one-sided difference over
    /// `h = DAMPER_STEP s` (`s` the body's speed; over the radius for a rotation) towards the
    /// way the axis moves (or `W_i` pushes). As a motor: target `u_i + W_i / c`, damping `c`,
    /// capped at `|W_i| + c h` (the range of the linearisation). `None` when `c <= 0` (no
    /// implicit part: explicit).
    fn damper(
        &mut self,
        b: &SimBody,
        motion: &BodyMotion,
        wr: &Wrench,
        i: usize,
        speed: f64,
        radius: f64,
    ) -> Option<(f64, f64, f64)> {
        let v = motion.linear_velocity_m_per_s;
        let om = motion.angular_velocity_rad_per_s;
        let mut u = [v[0], v[1], v[2], om[0], om[1], om[2]];
        let wi = component(wr, i);
        let d = if u[i] != 0.0 {
            u[i].signum()
        } else {
            wi.signum()
        };
        if d == 0.0 {
            return None;
        }
        let h = DAMPER_STEP * speed / if i < 3 { 1.0 } else { radius };
        let ui = u[i];
        u[i] += d * h;
        let pw = self.law.wrench(
            &b.facets,
            &motion.with_twist([u[0], u[1], u[2]], [u[3], u[4], u[5]]),
            self.terrain,
            self.scratch,
            None,
        );
        let c = -(component(&pw, i) - wi) / (d * h);
        (c > 0.0 && c.is_finite()).then(|| (ui + wi / c, c, wi.abs() + c * h))
    }

    /// Cap of an axis at rest: the resistance to motion along `-sign(P_i)` (the way last step's
    /// motor impulse says the load pushes), or the larger of both ways when unknown.
    fn holding_cap(
        &mut self,
        st: &mut BodyState,
        b: &SimBody,
        motion: &BodyMotion,
        i: usize,
        radius: f64,
    ) -> f64 {
        let dirs: &[f64] = if st.prev_impulse[i] > 0.0 {
            &[-1.0]
        } else if st.prev_impulse[i] < 0.0 {
            &[1.0]
        } else {
            &[-1.0, 1.0]
        };
        let mut cap = 0.0f64;
        for &dir in dirs {
            let slot = usize::from(dir > 0.0);
            let r = match st.probe[i][slot] {
                Some(r) => r,
                None => {
                    let r = self.probe(b, motion, i, dir, radius);
                    st.probe[i][slot] = Some(r);
                    r
                }
            };
            cap = cap.max(r);
        }
        cap
    }

    /// RFT's resistance along axis `i` to a unit motion along `dir` (1 m/s, or 1 m/s at the
    /// body's radius for a rotation), >= 0.
    fn probe(&mut self, b: &SimBody, motion: &BodyMotion, i: usize, dir: f64, radius: f64) -> f64 {
        let mut lin = [0.0; 3];
        let mut ang = [0.0; 3];
        if i < 3 {
            lin[i] = dir;
        } else {
            ang[i - 3] = dir / radius;
        }
        let pw = self.holding.wrench(
            &b.facets,
            &motion.with_twist(lin, ang),
            self.terrain,
            self.scratch,
            None,
        );
        (-component(&pw, i) * dir).max(0.0)
    }
}
