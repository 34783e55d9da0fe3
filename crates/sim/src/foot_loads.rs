//! Loads on the foot (`output.foot_loads = true`): per facet of the stepper, the peak pressure
//! and the time-integrated normal and shear impulse; at the mount (the stepper's origin on the
//! hopper axis, where the spring attaches), the force and moment over time and their peaks.
//! Computed only when asked: a run without it evaluates nothing here, so its results and speed
//! are those of the plain run.
//!
//! | quantity | sign, frame | unit |
//! |---|---|---|
//! | facet force `f` | by the sand on the facet, world | N |
//! | pressure `p = -f.n / A` | compressive > 0 (`n` the outward normal, `A` the submerged area) | Pa |
//! | normal impulse `sum -f.n dt`, shear impulse `sum |f - (f.n) n| dt` | per facet | N s |
//! | mount force `F_m`, moment `M_m` | by the rest of the robot on the foot, about the mount, world | N, N m |
//!
//! **Facet forces.** Each step, the per-facet kernel gives the RFT load of every facet for the
//! stepper's motion at the start of the step (the motion the coupling plans with). The
//! coupling's implicit resistance applies exactly what stops the body, up to the RFT
//! resistance ([`crate::coupling`]), so the facet loads are scaled by the one factor `s` that
//! makes their sum along the stepper's free axes equal to the force the sand applied over the
//! step (least squares over those axes; exact with one free axis, as on the vertical guide;
//! `s = 1` while the resistance is saturated). At rest the motion's RFT load is zero; the
//! distribution is then that of a slow motion against the applied force (the coupling's
//! probe), scaled the same way; so is it in the step where the motion reverses (the motion's
//! RFT load then pushes the other way than the applied force). Along locked axes (the guide) the scaled facet forces are the
//! sand's push that the guide carries, and they count in the mount load.
//!
//! **Mount.** Newton-Euler on the stepper over the step, with `a = (v1 - v0)/dt` and
//! `L = I_world omega`: `F_m = m a - m g - F_s` and `M_m = dL/dt - T_s - (r_m - c) x F_m`,
//! `F_s, T_s` the sand's force and torque about the centre of mass `c` (the applied ones on
//! free axes, the scaled facet sums on locked axes), `r_m` the mount. A stepper at rest under
//! a resting body carries `F_m = -M_b g` (the body's weight, pushing down). The spring's lock
//! ([`crate::run::lock`]) is an instantaneous impulse exchanged after a step: it is not in the
//! series (as a force over a step it would be that impulse over `dt`, an artefact of the step).

use crate::coupling::{SandLoad, body_motion};
use crate::world::{Role, SimWorld, a3};
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::{BodyMotion, FacetLoad, KernelScratch};
use sandhopper_rft::vec3::{cross, dot};

const LOCK_BITS: [LockedAxes; 6] = [
    LockedAxes::TRANSLATION_LOCKED_X,
    LockedAxes::TRANSLATION_LOCKED_Y,
    LockedAxes::TRANSLATION_LOCKED_Z,
    LockedAxes::ROTATION_LOCKED_X,
    LockedAxes::ROTATION_LOCKED_Y,
    LockedAxes::ROTATION_LOCKED_Z,
];

/// The mount load at one instant (the end of a step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MountSample {
    pub t_s: f64,
    /// Force by the rest of the robot on the foot at the mount, N (world).
    pub force_n: [f64; 3],
    /// Moment about the mount, N m (world).
    pub moment_n_m: [f64; 3],
}

/// Per-facet accumulators, in the stepper mesh's facet order.
#[derive(Debug, Clone, PartialEq)]
pub struct FacetTotals {
    /// Highest compressive pressure over the run, Pa.
    pub peak_pressure_pa: Vec<f64>,
    /// `sum -f.n dt`, N s.
    pub normal_impulse_n_s: Vec<f64>,
    /// `sum |f_t| dt`, N s.
    pub shear_impulse_n_s: Vec<f64>,
    /// `sum f dt`, N s (world).
    pub impulse_n_s: Vec<[f64; 3]>,
}

/// The loads of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct FootLoadsResult {
    /// Stepper mesh in its body frame (vertices, triangles), for the PLY file.
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    pub facets: FacetTotals,
    pub mount: Vec<MountSample>,
    pub peak_pressure_pa: f64,
    pub peak_mount_force_n: f64,
    pub peak_mount_moment_n_m: f64,
}

/// The state at the start of a step.
#[derive(Debug, Clone, Copy)]
struct Start {
    motion: BodyMotion,
    twist: [f64; 6],
    rotation: [[f64; 3]; 3],
    mount_m: [f64; 3],
}

/// The accumulator, one per run that asks for loads.
#[derive(Debug)]
pub struct FootLoads {
    scratch: KernelScratch,
    buf: Vec<FacetLoad>,
    /// Outward unit normals of the stepper's facets, body frame.
    normals: Vec<[f64; 3]>,
    totals: FacetTotals,
    mount: Vec<MountSample>,
    start: Option<Start>,
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

fn mat_vec(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| dot(r[i], v))
}
/// `R I R^T v`.
fn inertia_world(r: &[[f64; 3]; 3], i: &[[f64; 3]; 3], w: [f64; 3]) -> [f64; 3] {
    let rt_w = [0, 1, 2].map(|k| r[0][k] * w[0] + r[1][k] * w[1] + r[2][k] * w[2]);
    mat_vec(r, mat_vec(i, rt_w))
}

impl FootLoads {
    /// For the stepper of `w` (the first body).
    pub fn new(w: &SimWorld) -> Option<FootLoads> {
        let b = w.bodies.iter().find(|b| b.role == Role::Stepper)?;
        let n = b.mesh.triangles.len();
        let normals = b
            .mesh
            .triangles
            .iter()
            .map(|t| {
                let [p, q, r] = t.map(|i| b.mesh.vertices[i as usize]);
                let c = cross(
                    [q[0] - p[0], q[1] - p[1], q[2] - p[2]],
                    [r[0] - p[0], r[1] - p[1], r[2] - p[2]],
                );
                let l = dot(c, c).sqrt();
                if l > 0.0 { c.map(|x| x / l) } else { [0.0; 3] }
            })
            .collect();
        Some(FootLoads {
            scratch: KernelScratch::default(),
            buf: Vec::new(),
            normals,
            totals: FacetTotals {
                peak_pressure_pa: vec![0.0; n],
                normal_impulse_n_s: vec![0.0; n],
                shear_impulse_n_s: vec![0.0; n],
                impulse_n_s: vec![[0.0; 3]; n],
            },
            mount: Vec::new(),
            start: None,
            vertices: b.mesh.vertices.clone(),
            triangles: b.mesh.triangles.clone(),
        })
    }

    /// Before the step: the stepper's motion and pose.
    pub fn before(&mut self, w: &SimWorld) {
        self.start = w.bodies.first().and_then(|b| {
            let rb = w.phys.bodies.get(b.handle)?;
            let motion = body_motion(rb, b.local_com_m);
            let (v, om) = (rb.linvel(), rb.angvel());
            Some(Start {
                motion,
                twist: [v.x, v.y, v.z, om.x, om.y, om.z],
                rotation: motion.rotation,
                mount_m: a3(rb.translation()),
            })
        });
    }

    /// After the step of `dt_s` ending at `t_s`, with what the sand applied (`load`).
    pub fn after(&mut self, w: &SimWorld, load: &SandLoad, t_s: f64, dt_s: f64) {
        let (Some(st), Some(b)) = (self.start, w.bodies.first()) else {
            return;
        };
        let Some(rb) = w.phys.bodies.get(b.handle) else {
            return;
        };
        let locked = rb.locked_axes();
        let free: [bool; 6] = std::array::from_fn(|i| !locked.contains(LOCK_BITS[i]));
        let terrain = &w.inputs.terrain;
        let applied = [
            load.force_n[0],
            load.force_n[1],
            load.force_n[2],
            load.torque_n_m[0],
            load.torque_n_m[1],
            load.torque_n_m[2],
        ];
        let c0 = st.motion.reference_point_m;
        // Facet forces of the motion, or of a slow push against the applied force at rest.
        let mut sum = [0.0; 6];
        let mut scale = 0.0;
        if load.in_sand {
            let law = &w.inputs.law;
            let mut wr = law.wrench(
                &b.facets,
                &st.motion,
                terrain,
                &mut self.scratch,
                Some(&mut self.buf),
            );
            let free_dot = |f: [f64; 3], g: [f64; 3]| {
                (0..3)
                    .filter(|&i| free[i])
                    .map(|i| f[i] * g[i])
                    .sum::<f64>()
            };
            let a = [applied[0], applied[1], applied[2]];
            let al = dot(a, a).sqrt();
            // The motion's distribution fits unless it is zero (at rest) or pushes the other
            // way than the applied force (the step where the motion reverses): then that of
            // a slow motion against the applied force.
            if al > 0.0 && free_dot(a, wr.force_n) <= 0.0 {
                let dir = a.map(|x| -x / al);
                wr = law.wrench(
                    &b.facets,
                    &st.motion.with_twist(dir, [0.0; 3]),
                    terrain,
                    &mut self.scratch,
                    Some(&mut self.buf),
                );
            }
            let den = free_dot(wr.force_n, wr.force_n);
            if den > 0.0 {
                scale = free_dot(a, wr.force_n) / den;
            }
            for fl in &self.buf {
                let j = fl.facet as usize;
                let Some(nb) = self.normals.get(j) else {
                    continue;
                };
                let f = fl.force_n.map(|x| scale * x);
                let n = mat_vec(&st.rotation, *nb);
                let fnorm = -dot(f, n);
                let ft = [0, 1, 2].map(|k| f[k] + fnorm * n[k]);
                let tq = cross([0, 1, 2].map(|k| fl.point_m[k] - c0[k]), f);
                for k in 0..3 {
                    sum[k] += f[k];
                    sum[3 + k] += tq[k];
                }
                let t = &mut self.totals;
                if fl.area_m2 > 0.0 {
                    t.peak_pressure_pa[j] = t.peak_pressure_pa[j].max(fnorm / fl.area_m2);
                }
                t.normal_impulse_n_s[j] += fnorm * dt_s;
                t.shear_impulse_n_s[j] += dot(ft, ft).sqrt() * dt_s;
                for k in 0..3 {
                    t.impulse_n_s[j][k] += f[k] * dt_s;
                }
            }
        }
        // The sand on the stepper: applied on free axes, the scaled facet sums on locked ones.
        let sand: [f64; 6] = std::array::from_fn(|i| if free[i] { applied[i] } else { sum[i] });
        let m = b.mass_kg;
        let (v1, w1) = (a3(rb.linvel()), a3(rb.angvel()));
        let g = [0.0, 0.0, -w.inputs.gravity_m_per_s2];
        let fm: [f64; 3] = std::array::from_fn(|k| {
            if b.kinematic {
                // Prescribed: no acceleration; what drives it is the mount's.
                -m * g[k] - sand[k]
            } else {
                m * (v1[k] - st.twist[k]) / dt_s - m * g[k] - sand[k]
            }
        });
        let r1 = body_motion(rb, b.local_com_m).rotation;
        let l0 = inertia_world(
            &st.rotation,
            &b.inertia_kg_m2,
            [st.twist[3], st.twist[4], st.twist[5]],
        );
        let l1 = inertia_world(&r1, &b.inertia_kg_m2, w1);
        let arm = [0, 1, 2].map(|k| st.mount_m[k] - c0[k]);
        let am = cross(arm, fm);
        let mm: [f64; 3] = std::array::from_fn(|k| {
            let dl = if b.kinematic {
                0.0
            } else {
                (l1[k] - l0[k]) / dt_s
            };
            dl - sand[3 + k] - am[k]
        });
        self.mount.push(MountSample {
            t_s,
            force_n: fm,
            moment_n_m: mm,
        });
    }

    /// The peaks so far: pressure on any facet, Pa; mount force, N; mount moment, N m.
    pub fn peaks(&self) -> (f64, f64, f64) {
        let norm = |v: [f64; 3]| dot(v, v).sqrt();
        let peak_pressure_pa = self
            .totals
            .peak_pressure_pa
            .iter()
            .copied()
            .fold(0.0, f64::max);
        let peak_mount_force_n = self
            .mount
            .iter()
            .map(|s| norm(s.force_n))
            .fold(0.0, f64::max);
        let peak_mount_moment_n_m = self
            .mount
            .iter()
            .map(|s| norm(s.moment_n_m))
            .fold(0.0, f64::max);
        (peak_pressure_pa, peak_mount_force_n, peak_mount_moment_n_m)
    }

    /// The run's loads.
    pub fn finish(self) -> FootLoadsResult {
        let (peak_pressure_pa, peak_mount_force_n, peak_mount_moment_n_m) = self.peaks();
        FootLoadsResult {
            vertices: self.vertices,
            triangles: self.triangles,
            facets: self.totals,
            mount: self.mount,
            peak_pressure_pa,
            peak_mount_force_n,
            peak_mount_moment_n_m,
        }
    }
}
