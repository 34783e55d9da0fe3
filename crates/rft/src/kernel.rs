//! The per-facet 3-D kernel: transform, clip at the surface, evaluate a local law, sum.
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | pose | `world_from_body` (rotation `R`, translation `t`: `p_w = R p_b + t`) | -, m |
//! | reference point (COM in world) | `p_ref` | m |
//! | velocity of the reference point, angular velocity | `v_ref`, `omega` | m/s, rad/s |
//! | element velocity | `v = v_ref + omega x (p - p_ref)` | m/s |
//! | depth | `surface_z_m - z`, positive below the surface | m |
//!
//! A facet crossing the surface is clipped to its submerged polygon (one or two triangles).
//! Depth is linear on a triangle, so the integrals the quasi-static law needs are exact:
//! `D = integral(depth dA) = A (d0+d1+d2)/3` and the depth-weighted first moment
//! `integral(depth r dA) = A/12 (sum d_i r_i + (sum d_i)(sum r_i))`, which places the force at
//! the facet's centre of pressure. The element velocity (and so the direction-dependent stress)
//! is taken at the centroid of the submerged part. The force on a facet is therefore continuous
//! as it crosses the surface, and the net force converges with mesh refinement.
//!
//! **Body frame.** The loop runs in the body frame: the pose is applied once per call to the
//! direction `up` and the twist, each shared vertex's depth is computed once, and the summed
//! force and torque are rotated back to the world at the end. A facet entirely above the
//! surface costs three loads and compares.
//!
//! **Batching and determinism.** Facets are stored as structure of arrays ([`FacetMesh`]) and
//! processed in fixed chunks of [`CHUNK`] facets. Each chunk is summed in facet order and the
//! chunk sums are added in chunk order, both on one thread and with rayon (used above
//! [`PARALLEL_THRESHOLD`] facets), so the result is bitwise identical whatever the number of
//! threads. No allocation happens per call once the [`KernelScratch`] has grown.

use crate::law::{ElementLaw, ElementStress};
use crate::mesh::TriMesh;
use rayon::prelude::*;

/// Facets per chunk (the unit of work and of summation order).
pub const CHUNK: usize = 2048;
/// Above this many facets the chunks are evaluated in parallel.
pub const PARALLEL_THRESHOLD: usize = 8192;

/// Facets of a mesh in the body frame, as structure of arrays.
#[derive(Debug, Clone, Default)]
pub struct FacetMesh {
    /// Shared vertices, body frame, m.
    vertices: Vec<[f64; 3]>,
    /// Vertex indices of each facet.
    tri: Vec<[u32; 3]>,
    /// Outward unit normal of each facet (zero for a degenerate facet), body frame.
    normal: Vec<[f64; 3]>,
    /// Area of each facet, m^2.
    area: Vec<f64>,
    /// Centroid of each facet, body frame, m.
    centroid: Vec<[f64; 3]>,
    /// Index of each facet's normal in `class_normals` (facets whose normals agree to 1e-9).
    /// The kernel uses the class normal for every facet.
    class: Vec<u32>,
    /// One normal per class (that of its first facet).
    class_normals: Vec<[f64; 3]>,
    /// Lowest and highest body-frame vertex, for quick rejection by the caller.
    bbox: ([f64; 3], [f64; 3]),
    radius_m: f64,
}

impl FacetMesh {
    /// Convert a triangle mesh; zero-area triangles get a zero normal and never load.
    pub fn from_trimesh(mesh: &TriMesh) -> Self {
        let mut fm = FacetMesh {
            vertices: mesh.vertices.clone(),
            tri: mesh.triangles.clone(),
            bbox: mesh.bounding_box(),
            ..Default::default()
        };
        for t in &mesh.triangles {
            let p = t.map(|i| mesh.vertices[i as usize]);
            let nn = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let l = crate::mesh::norm(nn);
            fm.normal.push(if l > 0.0 {
                [nn[0] / l, nn[1] / l, nn[2] / l]
            } else {
                [0.0; 3]
            });
            fm.area.push(0.5 * l);
            fm.centroid
                .push([0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0));
        }
        let mut classes: std::collections::HashMap<[i64; 3], u32> = Default::default();
        for n in &fm.normal {
            let key = n.map(|c| (c * 1e9).round() as i64);
            let next = fm.class_normals.len() as u32;
            let id = *classes.entry(key).or_insert(next);
            if id == next {
                fm.class_normals.push(*n);
            }
            fm.class.push(id);
        }
        fm.radius_m = mesh
            .vertices
            .iter()
            .map(|v| crate::mesh::norm(*v))
            .fold(0.0, f64::max);
        fm
    }

    /// Number of facets.
    pub fn len(&self) -> usize {
        self.tri.len()
    }
    pub fn is_empty(&self) -> bool {
        self.tri.is_empty()
    }
    /// Body-frame bounding box `(min, max)`, m.
    pub fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        self.bbox
    }
    /// Largest distance of a vertex from the body origin, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }
    /// Shared vertices in the body frame, m.
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }
    /// Body-frame vertices of facet `i`.
    pub fn facet_vertices(&self, i: usize) -> [[f64; 3]; 3] {
        self.tri[i].map(|k| self.vertices[k as usize])
    }
}

/// Pose and rigid-body velocity of a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Rotation part of `world_from_body`, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation part of `world_from_body`, m.
    pub translation_m: [f64; 3],
    /// Point whose velocity is given and about which torque is returned (world), m.
    pub reference_point_m: [f64; 3],
    /// Velocity of the reference point, m/s.
    pub linear_velocity_m_per_s: [f64; 3],
    /// Angular velocity, rad/s (world).
    pub angular_velocity_rad_per_s: [f64; 3],
}

impl BodyMotion {
    /// A body at rest in the identity pose, reference point at the origin.
    pub fn at_rest() -> Self {
        BodyMotion {
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            translation_m: [0.0; 3],
            reference_point_m: [0.0; 3],
            linear_velocity_m_per_s: [0.0; 3],
            angular_velocity_rad_per_s: [0.0; 3],
        }
    }
    /// The same pose moving with another twist.
    pub fn with_twist(&self, linear: [f64; 3], angular: [f64; 3]) -> Self {
        BodyMotion {
            linear_velocity_m_per_s: linear,
            angular_velocity_rad_per_s: angular,
            ..*self
        }
    }
    /// Rotate a world vector into the body frame (`R^T v`).
    #[inline]
    fn rotate_to_body(&self, v: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        [
            r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
            r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
            r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
        ]
    }
    /// Rotate a body vector into the world (`R v`).
    #[inline]
    fn rotate_to_world(&self, v: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        [
            r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
        ]
    }
}

/// What the loop needs of a call, in the body frame.
struct Frame {
    up: [f64; 3],
    /// Depth at the body origin: `surface - t_z`.
    depth0: f64,
    v_ref: [f64; 3],
    omega: [f64; 3],
    ref_point: [f64; 3],
}

impl Frame {
    #[inline(always)]
    fn velocity_at(&self, p: [f64; 3]) -> [f64; 3] {
        let c = cross(self.omega, sub(p, self.ref_point));
        [
            self.v_ref[0] + c[0],
            self.v_ref[1] + c[1],
            self.v_ref[2] + c[2],
        ]
    }
}

/// Net load of the sand on a body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force by the sand on the body, N.
    pub force_n: [f64; 3],
    /// Torque by the sand about the reference point, N m.
    pub torque_n_m: [f64; 3],
    /// Submerged area of the loaded (leading) facets, m^2.
    pub loaded_area_m2: f64,
    /// Submerged area of all facets, m^2.
    pub submerged_area_m2: f64,
    /// Power of the sand on the body, `sum F_f . v_f`, W (<= 0 for a resistive law).
    pub power_w: f64,
    /// Number of facets that carried load.
    pub loaded_facets: u32,
    /// Depth of the deepest vertex below the surface, m (negative when all are above).
    pub max_depth_m: f64,
}

impl Wrench {
    /// Add the load of a stress on submerged integrals (one facet, or a class of facets moving
    /// with one velocity `v`) with torque about `rp`; returns the force.
    #[inline(always)]
    fn add_load(
        &mut self,
        s: &Submerged,
        es: &ElementStress,
        rp: [f64; 3],
        v: [f64; 3],
        facets: u32,
    ) -> [f64; 3] {
        let (sd, sa) = (es.per_depth, es.per_area);
        let f = [
            sd[0] * s.d + sa[0] * s.area,
            sd[1] * s.d + sa[1] * s.area,
            sd[2] * s.d + sa[2] * s.area,
        ];
        // Torque: depth-weighted moment for the per-depth part, area moment for the rest.
        let a1 = [
            s.m1[0] - s.d * rp[0],
            s.m1[1] - s.d * rp[1],
            s.m1[2] - s.d * rp[2],
        ];
        let a0 = [
            s.m0[0] - s.area * rp[0],
            s.m0[1] - s.area * rp[1],
            s.m0[2] - s.area * rp[2],
        ];
        let t1 = cross(a1, sd);
        let t0 = cross(a0, sa);
        for c in 0..3 {
            self.force_n[c] += f[c];
            self.torque_n_m[c] += t1[c] + t0[c];
        }
        self.power_w += f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
        self.loaded_area_m2 += s.area;
        self.loaded_facets += facets;
        f
    }

    fn add(&mut self, o: &Wrench) {
        for c in 0..3 {
            self.force_n[c] += o.force_n[c];
            self.torque_n_m[c] += o.torque_n_m[c];
        }
        self.loaded_area_m2 += o.loaded_area_m2;
        self.submerged_area_m2 += o.submerged_area_m2;
        self.power_w += o.power_w;
        self.loaded_facets += o.loaded_facets;
    }
}

/// The load on one facet (for visualisation and tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacetLoad {
    /// Facet index in the mesh.
    pub facet: u32,
    /// Centre of pressure in the world, m.
    pub point_m: [f64; 3],
    /// Force by the sand on the facet, N.
    pub force_n: [f64; 3],
    /// Submerged area, m^2.
    pub area_m2: f64,
    /// Mean depth of the submerged part, m.
    pub mean_depth_m: f64,
}

/// Reusable buffers of the kernel (chunk sums and per-facet output per chunk).
#[derive(Debug, Default)]
pub struct KernelScratch {
    partial: Vec<Wrench>,
    loads: Vec<Vec<FacetLoad>>,
    depth: Vec<f64>,
    /// Per normal class, the element stress when the body only translates.
    class_stress: Vec<Option<ElementStress>>,
    /// Per chunk, per class sums (translation only).
    class_acc: Vec<Vec<ClassAcc>>,
    /// Chunk sums of the loads-only pass (discarded).
    partial_loads_pass: Vec<Wrench>,
}

/// Sums over the fully submerged facets of one normal class (translation only).
#[derive(Debug, Clone, Copy, Default)]
struct ClassAcc {
    sums: Submerged,
    count: u32,
}

/// At most this many normal classes use the per-class sums (a plate has six).
const MAX_CLASSES: usize = 256;

/// Integrals over the submerged part of one facet (or of several, summed).
#[derive(Debug, Clone, Copy, Default)]
struct Submerged {
    area: f64,
    /// integral(r dA)
    m0: [f64; 3],
    /// integral(depth dA)
    d: f64,
    /// integral(depth r dA)
    m1: [f64; 3],
}

#[inline]
fn tri_integrals(q: [[f64; 3]; 3], e: [f64; 3], n: [f64; 3], acc: &mut Submerged) {
    let c = cross(sub(q[1], q[0]), sub(q[2], q[0]));
    let area = 0.5 * (c[0] * n[0] + c[1] * n[1] + c[2] * n[2]).abs();
    let se = e[0] + e[1] + e[2];
    acc.area += area;
    acc.d += area * se / 3.0;
    for k in 0..3 {
        let sq = q[0][k] + q[1][k] + q[2][k];
        acc.m0[k] += area * sq / 3.0;
        acc.m1[k] += area / 12.0 * (e[0] * q[0][k] + e[1] * q[1][k] + e[2] * q[2][k] + se * sq);
    }
}

#[inline]
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// Clip triangle `p` with depths `d` (positive below the surface) to its submerged part.
#[inline]
fn submerged(p: [[f64; 3]; 3], d: [f64; 3], n: [f64; 3]) -> Option<Submerged> {
    let below = [d[0] > 0.0, d[1] > 0.0, d[2] > 0.0];
    let count = below.iter().filter(|b| **b).count();
    let mut acc = Submerged {
        area: 0.0,
        m0: [0.0; 3],
        d: 0.0,
        m1: [0.0; 3],
    };
    match count {
        0 => return None,
        3 => tri_integrals(p, d, n, &mut acc),
        1 => {
            let i = below.iter().position(|b| *b).unwrap_or(0);
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let pij = lerp(p[i], p[j], d[i] / (d[i] - d[j]));
            let pik = lerp(p[i], p[k], d[i] / (d[i] - d[k]));
            tri_integrals([p[i], pij, pik], [d[i], 0.0, 0.0], n, &mut acc);
        }
        _ => {
            // Two below: the emerged vertex k, the quad (i, j, pjk, pki).
            let k = below.iter().position(|b| !*b).unwrap_or(0);
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let pjk = lerp(p[j], p[k], d[j] / (d[j] - d[k]));
            let pik = lerp(p[i], p[k], d[i] / (d[i] - d[k]));
            tri_integrals([p[i], p[j], pjk], [d[i], d[j], 0.0], n, &mut acc);
            tri_integrals([p[i], pjk, pik], [d[i], 0.0, 0.0], n, &mut acc);
        }
    }
    if acc.area > 0.0 { Some(acc) } else { None }
}

#[allow(clippy::too_many_arguments)]
fn chunk_wrench<L: ElementLaw>(
    law: &L,
    facets: &FacetMesh,
    depth: &[f64],
    class_stress: Option<&[Option<ElementStress>]>,
    mut acc: Option<&mut Vec<ClassAcc>>,
    fr: &Frame,
    motion: &BodyMotion,
    range: std::ops::Range<usize>,
    mut loads: Option<&mut Vec<FacetLoad>>,
) -> Wrench {
    let mut w = Wrench::default();
    let rp = fr.ref_point;
    if let Some(a) = acc.as_deref_mut() {
        a.clear();
        a.resize(facets.class_normals.len(), ClassAcc::default());
    }
    for i in range {
        let t = facets.tri[i];
        let d = [
            depth[t[0] as usize],
            depth[t[1] as usize],
            depth[t[2] as usize],
        ];
        if d[0] <= 0.0 && d[1] <= 0.0 && d[2] <= 0.0 {
            continue;
        }
        let p = t.map(|k| facets.vertices[k as usize]);
        // The class normal, so that coplanar facets take the same leading-face decision even
        // when the motion is edge-on (n . v = 0 up to round-off).
        let n = facets.class_normals[facets.class[i] as usize];
        let (s, v, es) = if d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0 {
            // Fully submerged: test the leading rule before any integral.
            let a = facets.area[i];
            w.submerged_area_m2 += a;
            let centroid = facets.centroid[i];
            if let (Some(cs), Some(acc)) = (class_stress, acc.as_deref_mut()) {
                // Translation, no per-facet output: only sum the integrals per class.
                let c = facets.class[i] as usize;
                if cs[c].is_none() {
                    continue;
                }
                let sd = d[0] + d[1] + d[2];
                let e = &mut acc[c];
                e.count += 1;
                let e = &mut e.sums;
                e.area += a;
                e.d += a * sd / 3.0;
                for k in 0..3 {
                    e.m0[k] += a * centroid[k];
                    e.m1[k] += a / 12.0
                        * (d[0] * p[0][k]
                            + d[1] * p[1][k]
                            + d[2] * p[2][k]
                            + sd * 3.0 * centroid[k]);
                }
                continue;
            }
            let (v, es) = match class_stress {
                // Translation only: every facet of a class sees the same stress.
                Some(cs) => (fr.v_ref, cs[facets.class[i] as usize]),
                None => {
                    let v = fr.velocity_at(centroid);
                    (v, law.element(n, v, fr.up))
                }
            };
            let Some(es) = es else {
                continue;
            };
            let sd = d[0] + d[1] + d[2];
            let mut sub = Submerged {
                area: a,
                m0: [0.0; 3],
                d: a * sd / 3.0,
                m1: [0.0; 3],
            };
            for k in 0..3 {
                sub.m0[k] = a * centroid[k];
                sub.m1[k] = a / 12.0
                    * (d[0] * p[0][k] + d[1] * p[1][k] + d[2] * p[2][k] + sd * 3.0 * centroid[k]);
            }
            (sub, v, es)
        } else {
            let Some(sub) = submerged(p, d, n) else {
                continue;
            };
            w.submerged_area_m2 += sub.area;
            let inv_a = 1.0 / sub.area;
            let centroid = [sub.m0[0] * inv_a, sub.m0[1] * inv_a, sub.m0[2] * inv_a];
            let v = fr.velocity_at(centroid);
            let Some(es) = law.element(n, v, fr.up) else {
                continue;
            };
            (sub, v, es)
        };
        let inv_a = 1.0 / s.area;
        let f = w.add_load(&s, &es, rp, v, 1);
        if let Some(out) = loads.as_deref_mut() {
            let cop = if s.d > 0.0 {
                [s.m1[0] / s.d, s.m1[1] / s.d, s.m1[2] / s.d]
            } else {
                [s.m0[0] * inv_a, s.m0[1] * inv_a, s.m0[2] * inv_a]
            };
            let cw = motion.rotate_to_world(cop);
            let tr = motion.translation_m;
            out.push(FacetLoad {
                facet: i as u32,
                point_m: [cw[0] + tr[0], cw[1] + tr[1], cw[2] + tr[2]],
                force_n: motion.rotate_to_world(f),
                area_m2: s.area,
                mean_depth_m: s.d * inv_a,
            });
        }
    }
    if let (Some(cs), Some(acc)) = (class_stress, acc) {
        for (c, e) in acc.iter().enumerate() {
            let Some(es) = cs[c] else {
                continue;
            };
            if e.count == 0 {
                continue;
            }
            w.add_load(&e.sums, &es, rp, fr.v_ref, e.count);
        }
    }
    w
}

/// Wrench of a per-element law on a body: the shared facet loop of every [`ElementLaw`].
///
/// `per_facet`, when given, is cleared and filled with the load of every loaded facet in facet
/// order.
pub fn integrate<L: ElementLaw>(
    law: &L,
    facets: &FacetMesh,
    motion: &BodyMotion,
    surface_z_m: f64,
    scratch: &mut KernelScratch,
    per_facet: Option<&mut Vec<FacetLoad>>,
) -> Wrench {
    let n = facets.len();
    let chunks = n.div_ceil(CHUNK);
    let want_loads = per_facet.is_some();
    let r = &motion.rotation;
    let up = [r[2][0], r[2][1], r[2][2]];
    let tr = motion.translation_m;
    let fr = Frame {
        up,
        depth0: surface_z_m - tr[2],
        v_ref: motion.rotate_to_body(motion.linear_velocity_m_per_s),
        omega: motion.rotate_to_body(motion.angular_velocity_rad_per_s),
        ref_point: motion.rotate_to_body(sub(motion.reference_point_m, tr)),
    };
    let nv = facets.vertices.len();
    scratch.depth.resize(nv, 0.0);
    let fill = |(d, p): (&mut f64, &[f64; 3])| {
        *d = fr.depth0 - (up[0] * p[0] + up[1] * p[1] + up[2] * p[2]);
    };
    if nv >= PARALLEL_THRESHOLD {
        scratch
            .depth
            .par_iter_mut()
            .zip(facets.vertices.par_iter())
            .for_each(fill);
    } else {
        scratch
            .depth
            .iter_mut()
            .zip(facets.vertices.iter())
            .for_each(fill);
    }
    let translating = fr.omega == [0.0; 3];
    if translating {
        scratch.class_stress.clear();
        scratch.class_stress.extend(
            facets
                .class_normals
                .iter()
                .map(|n| law.element(*n, fr.v_ref, fr.up)),
        );
    }
    let class_stress = translating.then_some(scratch.class_stress.as_slice());
    // With per-class sums the wrench is summed in another order than facet by facet, so when
    // per-facet loads are asked for they come from a second pass and the wrench stays the same
    // whether or not anybody watches.
    let use_acc = translating && facets.class_normals.len() <= MAX_CLASSES;
    if use_acc {
        scratch.class_acc.resize_with(chunks, Vec::new);
    }
    let depth = &scratch.depth;
    scratch.partial.clear();
    scratch.partial.resize(chunks, Wrench::default());
    if want_loads {
        scratch.loads.resize_with(chunks, Vec::new);
        for l in scratch.loads.iter_mut() {
            l.clear();
        }
    }
    let run = |c: usize,
               w: &mut Wrench,
               loads: Option<&mut Vec<FacetLoad>>,
               acc: Option<&mut Vec<ClassAcc>>| {
        let range = c * CHUNK..((c + 1) * CHUNK).min(n);
        *w = chunk_wrench(
            law,
            facets,
            depth,
            class_stress,
            acc,
            &fr,
            motion,
            range,
            loads,
        );
    };
    let parallel = n >= PARALLEL_THRESHOLD;
    // Pass 1: the wrench (with the per-facet loads in the same pass unless per-class sums
    // are used).
    let partial = &mut scratch.partial;
    if use_acc {
        let acc = &mut scratch.class_acc;
        if parallel {
            partial
                .par_iter_mut()
                .zip(acc.par_iter_mut())
                .enumerate()
                .for_each(|(c, (w, a))| run(c, w, None, Some(a)));
        } else {
            for (c, (w, a)) in partial.iter_mut().zip(acc.iter_mut()).enumerate() {
                run(c, w, None, Some(a));
            }
        }
    } else if !want_loads {
        if parallel {
            partial
                .par_iter_mut()
                .enumerate()
                .for_each(|(c, w)| run(c, w, None, None));
        } else {
            for (c, w) in partial.iter_mut().enumerate() {
                run(c, w, None, None);
            }
        }
    }
    // Pass 2 (or the only pass): per-facet loads.
    if want_loads {
        let target = if use_acc {
            scratch.partial_loads_pass.clear();
            scratch.partial_loads_pass.resize(chunks, Wrench::default());
            &mut scratch.partial_loads_pass
        } else {
            &mut scratch.partial
        };
        let loads = &mut scratch.loads;
        if parallel {
            target
                .par_iter_mut()
                .zip(loads.par_iter_mut())
                .enumerate()
                .for_each(|(c, (w, l))| run(c, w, Some(l), None));
        } else {
            for (c, (w, l)) in target.iter_mut().zip(loads.iter_mut()).enumerate() {
                run(c, w, Some(l), None);
            }
        }
    }
    let mut total = Wrench::default();
    for w in &scratch.partial {
        total.add(w);
    }
    total.max_depth_m = scratch
        .depth
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    // Back to the world: force, and torque about the reference point.
    total.force_n = motion.rotate_to_world(total.force_n);
    total.torque_n_m = motion.rotate_to_world(total.torque_n_m);
    if let Some(out) = per_facet {
        out.clear();
        for l in scratch.loads.iter().take(chunks) {
            out.extend_from_slice(l);
        }
    }
    total
}

#[inline]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
