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
//! A facet crossing the surface is clipped to its submerged part (the small triangle at the
//! lone corner, or the facet minus it: see `submerged`). Depth is linear on a triangle, so
//! the integrals the quasi-static law needs are exact:
//! `D = integral(depth dA) = A (d0+d1+d2)/3` and the depth-weighted first moment
//! `integral(depth r dA) = A/12 (sum d_i r_i + (sum d_i)(sum r_i))`, which places the force at
//! the facet's centre of pressure. The element velocity (and so the direction-dependent stress)
//! is taken at the centroid of the submerged part. The force on a facet is therefore continuous
//! as it crosses the surface, and the net force converges with mesh refinement.
//!
//! **Body frame.** The loop runs in the body frame: the pose is applied once per call to the
//! direction `up` and the twist; force and torque (about the body origin, moved to the
//! reference point once: `T_ref = T_0 - r_ref x F`) are rotated back to the world at the end.
//!
//! **Where the time goes, and what is done about it** (BENCHMARKS.md has the figures):
//! * Facets are processed in blocks of `BLOCK` (64). A block whose bounding sphere is clear of the
//!   sand is skipped whole; otherwise the corner depths of its facets are computed several
//!   facets wide from the per-corner coordinate arrays.
//! * General motion (`ChunkJob::general_block`): for every facet of the block at once, the
//!   velocity at the centroid and the leading test, then the submerged integrals (facets
//!   crossing the surface clipped one by one), then the law on the whole block
//!   ([`ElementLaw::element_batch`]; the quasi-static law has no branch in it), then the loads
//!   summed in `LANES` (8) fixed partial sums, so that every step runs several facets wide.
//! * Translation (every guided hop): the law is evaluated once per normal class and the
//!   integrals of fully submerged facets are summed per class.
//! * The loop is compiled three times, for SSE2, AVX2 and AVX-512, and the widest the
//!   processor has is chosen at run time ([`Isa`]). The arithmetic is the same IEEE operations
//!   in the same order in each, so all three give the same bits (a test checks it).
//!
//! **Batching and determinism.** Facets are stored as structure of arrays ([`FacetMesh`]) and
//! processed in fixed chunks of [`CHUNK`] facets. The order of summation inside a chunk
//! depends on the facets and the motion only, and the chunk sums are added in chunk order, both
//! on one thread and with rayon (used above [`PARALLEL_THRESHOLD`] facets), so the result is
//! bitwise identical whatever the number of threads. No allocation happens per call once the
//! [`KernelScratch`] has grown.

use crate::law::{BATCH, ElementLaw, ElementStress, LawBatch};
use crate::mesh::TriMesh;
use rayon::prelude::*;

/// Facets per chunk (the unit of work and of summation order).
pub const CHUNK: usize = 2048;
/// Above this many facets the chunks are evaluated in parallel.
pub const PARALLEL_THRESHOLD: usize = 8192;

/// Facets of a mesh in the body frame, as structure of arrays.
///
/// The loop reads each facet's three corners from `corners` (one array per coordinate of each
/// corner, indexed by facet: no gather through vertex indices, and the depths of a block of
/// facets are computed several facets wide); the shared vertices and the index triples are
/// kept for callers.
#[derive(Debug, Clone, Default)]
pub struct FacetMesh {
    /// Shared vertices, body frame, m.
    vertices: Vec<[f64; 3]>,
    /// Vertex indices of each facet.
    tri: Vec<[u32; 3]>,
    /// The three corners of the facets, body frame, m: `corners[3 k + c][i]` is coordinate `c`
    /// of corner `k` of facet `i`.
    corners: [Vec<f64>; 9],
    /// Per block of [`BLOCK`] facets, a sphere holding all their corners (centre, radius),
    /// body frame, m: a block whose sphere is clear of the sand is skipped whole.
    block_sphere: Vec<([f64; 3], f64)>,
    /// The shared vertices again, one array per coordinate (for the deepest-vertex pass).
    vertex_cols: [Vec<f64>; 3],
    /// Per facet, its class normal, one array per coordinate (body frame).
    normal_cols: [Vec<f64>; 3],
    /// Area of each facet, m^2.
    area: Vec<f64>,
    /// Index of each facet's normal in `class_normals` (facets whose normals agree to 1e-9).
    /// The kernel uses the class normal for every facet (zero for a degenerate facet).
    class: Vec<u32>,
    /// One outward unit normal per class (that of its first facet).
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
        let mut classes: std::collections::HashMap<[i64; 3], u32> = Default::default();
        for t in &mesh.triangles {
            let p = t.map(|i| mesh.vertices[i as usize]);
            let nn = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let l = crate::mesh::norm(nn);
            let n = if l > 0.0 {
                [nn[0] / l, nn[1] / l, nn[2] / l]
            } else {
                [0.0; 3]
            };
            fm.area.push(0.5 * l);
            for (j, col) in fm.corners.iter_mut().enumerate() {
                col.push(p[j / 3][j % 3]);
            }
            let key = n.map(|c| (c * 1e9).round() as i64);
            let next = fm.class_normals.len() as u32;
            let id = *classes.entry(key).or_insert(next);
            if id == next {
                fm.class_normals.push(n);
            }
            fm.class.push(id);
        }
        for &cl in &fm.class {
            let n = fm.class_normals[cl as usize];
            for k in 0..3 {
                fm.normal_cols[k].push(n[k]);
            }
        }
        for b in 0..fm.area.len().div_ceil(BLOCK) {
            let r = b * BLOCK..((b + 1) * BLOCK).min(fm.area.len());
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for i in r.clone() {
                for j in 0..9 {
                    let x = fm.corners[j][i];
                    lo[j % 3] = lo[j % 3].min(x);
                    hi[j % 3] = hi[j % 3].max(x);
                }
            }
            let centre = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
            let mut radius: f64 = 0.0;
            for i in r {
                for k in 0..3 {
                    let p = [0, 1, 2].map(|c| fm.corners[3 * k + c][i]);
                    radius = radius.max(crate::mesh::norm(sub(p, centre)));
                }
            }
            // Widened far beyond round-off, so that a skipped block certainly has every
            // corner at or above the surface as the loop would compute it.
            let radius = radius + 1e-9 * (crate::mesh::norm(centre) + radius) + 1e-300;
            fm.block_sphere.push((centre, radius));
        }
        for v in &mesh.vertices {
            for k in 0..3 {
                fm.vertex_cols[k].push(v[k]);
            }
        }
        // Pad the per-facet columns to whole blocks (zero facets, never read as facets: their
        // depths are set to "above" in the loop), so that a block's lanes are all in bounds.
        let padded = fm.area.len().next_multiple_of(BLOCK);
        for col in fm.corners.iter_mut().chain(fm.normal_cols.iter_mut()) {
            col.resize(padded, 0.0);
        }
        fm.area.resize(padded, 0.0);
        fm.class.resize(padded, 0);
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
    /// `v_ref - omega x ref_point`: the velocity field is `v(p) = v0 + omega x p`.
    v0: [f64; 3],
    /// Depth at the body origin: `surface - t_z`.
    depth0: f64,
    v_ref: [f64; 3],
    omega: [f64; 3],
    ref_point: [f64; 3],
}

impl Frame {
    #[inline(always)]
    fn velocity_at(&self, p: [f64; 3]) -> [f64; 3] {
        let om = self.omega;
        [
            self.v0[0] + (om[1] * p[2] - om[2] * p[1]),
            self.v0[1] + (om[2] * p[0] - om[0] * p[2]),
            self.v0[2] + (om[0] * p[1] - om[1] * p[0]),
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
    /// Depth of the deepest facet corner below the surface, m (negative when all are above;
    /// minus infinity for a mesh without facets).
    pub max_depth_m: f64,
}

impl Wrench {
    /// Add the load of a stress on submerged integrals (one facet, or a class of facets moving
    /// with one velocity `v`); the torque is taken about the body origin (the caller moves it
    /// to the reference point once). `depth_only` skips the depth-independent part (a law
    /// whose `per_area` is always zero). Returns the force.
    #[inline(always)]
    fn add_load(
        &mut self,
        s: &Submerged,
        es: &ElementStress,
        v: [f64; 3],
        facets: u32,
        depth_only: bool,
    ) -> [f64; 3] {
        let sd = es.per_depth;
        let mut f = [sd[0] * s.d, sd[1] * s.d, sd[2] * s.d];
        // Torque: depth-weighted moment for the per-depth part, area moment for the rest.
        let mut t = cross(s.m1, sd);
        if !depth_only {
            let sa = es.per_area;
            let t0 = cross(s.m0, sa);
            for c in 0..3 {
                f[c] += sa[c] * s.area;
                t[c] += t0[c];
            }
        }
        for c in 0..3 {
            self.force_n[c] += f[c];
            self.torque_n_m[c] += t[c];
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
    /// Per normal class, the element stress when the body only translates.
    class_stress: Vec<Option<ElementStress>>,
    /// Per chunk, per class sums (translation only).
    class_acc: Vec<Vec<ClassAcc>>,
    /// Chunk sums of the loads-only pass (discarded).
    partial_loads_pass: Vec<Wrench>,
    /// The widest instruction set the loop may use (`None`: the widest there is).
    isa: Option<Isa>,
}

impl KernelScratch {
    /// Scratch whose loop uses at most `isa` (for tests and benchmarks of the variants).
    pub fn with_isa(isa: Isa) -> Self {
        KernelScratch {
            isa: Some(isa),
            ..Default::default()
        }
    }
}

/// Sums over the fully submerged facets of one normal class (translation only).
#[derive(Debug, Clone, Copy, Default)]
struct ClassAcc {
    sums: Submerged,
    count: u32,
}

/// Facets whose corner depths are computed together (one law batch).
const BLOCK: usize = 64;
const _: () = assert!(BLOCK == BATCH && BLOCK == u64::BITS as usize);

/// The running sum over consecutive facets of one class (translation only).
#[derive(Debug, Clone, Copy, Default)]
struct ClassRun {
    class: usize,
    count: u32,
    sums: Submerged,
}

impl ClassRun {
    #[inline(always)]
    fn move_into(&mut self, acc: &mut [ClassAcc]) {
        let e = &mut acc[self.class];
        e.count += self.count;
        e.sums.accumulate(&self.sums);
        *self = ClassRun::default();
    }
}

/// At most this many normal classes use the per-class sums (a plate has six).
const MAX_CLASSES: usize = 256;

/// Integrals over the submerged part of one facet (or of several, summed), body frame.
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

impl Submerged {
    /// Integrals over a whole triangle of area `a`, corners `c` and corner depths `d`.
    #[inline(always)]
    fn whole(c: &[f64; 9], d: [f64; 3], a: f64) -> Submerged {
        let sd = d[0] + d[1] + d[2];
        let (a3, a12) = (a * (1.0 / 3.0), a * (1.0 / 12.0));
        let mut s = Submerged {
            area: a,
            m0: [0.0; 3],
            d: a3 * sd,
            m1: [0.0; 3],
        };
        for k in 0..3 {
            let sq = c[k] + c[3 + k] + c[6 + k];
            s.m0[k] = a3 * sq;
            s.m1[k] = a12 * (d[0] * c[k] + d[1] * c[3 + k] + d[2] * c[6 + k] + sd * sq);
        }
        s
    }

    #[inline(always)]
    fn accumulate(&mut self, o: &Submerged) {
        self.area += o.area;
        self.d += o.d;
        for k in 0..3 {
            self.m0[k] += o.m0[k];
            self.m1[k] += o.m1[k];
        }
    }
}

#[inline(always)]
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// Clip the triangle of corners `c`, depths `d` (positive below the surface, at least one
/// positive and one not) and area `a` to its submerged part.
///
/// One corner (the lone corner `L`) is on the other side of the surface from the other two,
/// `j` and `k`. The surface cuts the edges from `L` at `t_j = d_L / (d_L - d_j)` and
/// `t_k = d_L / (d_L - d_k)`; the small triangle at `L` has area `a t_j t_k`, and with depth
/// `d_L` at `L` and zero at the cuts its integrals are closed forms. When `L` is below, that
/// triangle is the submerged part; when `L` is above, the submerged part is the whole facet
/// minus it (depth is linear, so the integrals subtract exactly). No branch depends on which
/// case it is, so a stream of clipped facets costs no mispredictions.
#[inline(always)]
fn submerged(c: &[f64; 9], d: [f64; 3], a: f64) -> Option<Submerged> {
    let below = [d[0] > 0.0, d[1] > 0.0, d[2] > 0.0];
    let l = if below[0] == below[1] {
        2
    } else if below[0] == below[2] {
        1
    } else {
        0
    };
    let (j, k) = ([1, 2, 0][l], [2, 0, 1][l]);
    let corner = |i: usize| [c[3 * i], c[3 * i + 1], c[3 * i + 2]];
    let (pl, pj, pk) = (corner(l), corner(j), corner(k));
    let dl = d[l];
    let tj = dl / (dl - d[j]);
    let tk = dl / (dl - d[k]);
    let qj = lerp(pl, pj, tj);
    let qk = lerp(pl, pk, tk);
    let al = a * tj * tk;
    let (al3, ald12) = (al * (1.0 / 3.0), al * dl * (1.0 / 12.0));
    let mut small = Submerged {
        area: al,
        m0: [0.0; 3],
        d: al3 * dl,
        m1: [0.0; 3],
    };
    for m in 0..3 {
        let sq = pl[m] + qj[m] + qk[m];
        small.m0[m] = al3 * sq;
        small.m1[m] = ald12 * (pl[m] + sq);
    }
    let whole = Submerged::whole(c, d, a);
    let rest = Submerged {
        area: whole.area - small.area,
        m0: [0, 1, 2].map(|m| whole.m0[m] - small.m0[m]),
        d: whole.d - small.d,
        m1: [0, 1, 2].map(|m| whole.m1[m] - small.m1[m]),
    };
    let s = if below[l] { small } else { rest };
    (s.area > 0.0).then_some(s)
}

/// Lanes of the explicit partial sums of a block (fixed, so that every instruction set adds
/// in the same order).
const LANES: usize = 8;

/// The facets of one block in general motion, as structure of arrays (lane = facet - block
/// start).
struct BlockScratch {
    /// Normals and velocities in, stresses out.
    law: LawBatch,
    /// Submerged integrals of each facet: area, integral(depth dA), integral(r dA),
    /// integral(depth r dA).
    area: [f64; BLOCK],
    d: [f64; BLOCK],
    m0: [[f64; BLOCK]; 3],
    m1: [[f64; BLOCK]; 3],
    /// The facet has a submerged part.
    live: [bool; BLOCK],
    /// Force on each facet (for the per-facet output).
    force: [[f64; BLOCK]; 3],
}

impl BlockScratch {
    fn new() -> Self {
        BlockScratch {
            law: LawBatch::default(),
            area: [0.0; BLOCK],
            d: [0.0; BLOCK],
            m0: [[0.0; BLOCK]; 3],
            m1: [[0.0; BLOCK]; 3],
            live: [false; BLOCK],
            force: [[0.0; BLOCK]; 3],
        }
    }
}

/// What a chunk is asked to do.
struct ChunkJob<'a, L> {
    law: &'a L,
    facets: &'a FacetMesh,
    fr: &'a Frame,
    motion: &'a BodyMotion,
    /// Per normal class, the stress when the body only translates.
    class_stress: Option<&'a [Option<ElementStress>]>,
}

impl<L: ElementLaw> ChunkJob<'_, L> {
    /// Add one facet's load to the wrench (and to the per-facet output when asked).
    #[inline(always)]
    fn emit(
        &self,
        w: &mut Wrench,
        loads: Option<&mut Vec<FacetLoad>>,
        facet: usize,
        s: &Submerged,
        es: &ElementStress,
        v: [f64; 3],
    ) {
        let f = w.add_load(s, es, v, 1, L::DEPTH_ONLY);
        if let Some(out) = loads {
            let inv_a = 1.0 / s.area;
            let cop = if s.d > 0.0 {
                [s.m1[0] / s.d, s.m1[1] / s.d, s.m1[2] / s.d]
            } else {
                [s.m0[0] * inv_a, s.m0[1] * inv_a, s.m0[2] * inv_a]
            };
            let m = self.motion;
            let cw = m.rotate_to_world(cop);
            let tr = m.translation_m;
            out.push(FacetLoad {
                facet: facet as u32,
                point_m: [cw[0] + tr[0], cw[1] + tr[1], cw[2] + tr[2]],
                force_n: m.rotate_to_world(f),
                area_m2: s.area,
                mean_depth_m: s.d * inv_a,
            });
        }
    }

    /// One facet with at least one corner below the surface, translating body (`cs`: the
    /// stress per normal class). Returns its submerged area.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn translating_facet(
        &self,
        cs: &[Option<ElementStress>],
        (i, c, a, cl): (usize, [f64; 9], f64, usize),
        d: [f64; 3],
        w: &mut Wrench,
        run: &mut ClassRun,
        acc: Option<&mut Vec<ClassAcc>>,
        loads: Option<&mut Vec<FacetLoad>>,
    ) -> f64 {
        let fr = self.fr;
        if d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0 {
            // Every facet of a class sees the same stress.
            let Some(es) = cs[cl] else {
                return a;
            };
            let s = Submerged::whole(&c, d, a);
            match acc {
                // No per-facet output: only sum the integrals per class. Runs of facets of
                // one class are summed in `run` (registers) and moved to the class total when
                // the class changes.
                Some(acc) => {
                    if run.count > 0 && run.class != cl {
                        run.move_into(acc);
                    }
                    run.class = cl;
                    run.count += 1;
                    run.sums.accumulate(&s);
                }
                None => self.emit(w, loads, i, &s, &es, fr.v_ref),
            }
            a
        } else {
            let Some(sub) = submerged(&c, d, a) else {
                return 0.0;
            };
            if let Some(es) = cs[cl] {
                self.emit(w, loads, i, &sub, &es, fr.v_ref);
            }
            sub.area
        }
    }

    /// One block in general motion, every step several facets wide but the clipping: the
    /// submerged integrals and the velocity at the submerged centroid of every facet, the law
    /// on all of them at once, and the loads summed in [`LANES`] fixed partial sums. Returns
    /// the block's submerged area.
    #[inline(always)]
    fn general_block(
        &self,
        start: usize,
        m: usize,
        depth: &[[f64; BLOCK]; 3],
        b: &mut BlockScratch,
        w: &mut Wrench,
        loads: Option<&mut Vec<FacetLoad>>,
    ) -> f64 {
        let (facets, fr) = (self.facets, self.fr);
        let lanes = m.next_multiple_of(LANES).min(BLOCK);
        let cols = &facets.corners;
        let c: [&[f64]; 9] = std::array::from_fn(|k| &cols[k][start..start + lanes]);
        let nc: [&[f64]; 3] = std::array::from_fn(|k| &facets.normal_cols[k][start..start + lanes]);
        let area = &facets.area[start..start + lanes];
        let (d0, d1, d2) = (&depth[0][..lanes], &depth[1][..lanes], &depth[2][..lanes]);
        let om = fr.omega;
        let v0 = fr.v0;
        // 1. Every lane: the velocity at the centroid, the leading test, the whole facets'
        // area (several facets wide; lanes past the block's end have their depths "above").
        let mut whole_area = [0.0f64; LANES];
        let mut clipped = [false; LANES];
        let mut leading = [false; LANES];
        for g in (0..lanes / LANES).map(|g| g * LANES) {
            for l in 0..LANES {
                let j = g + l;
                let all = d0[j] > 0.0 && d1[j] > 0.0 && d2[j] > 0.0;
                let some = d0[j] > 0.0 || d1[j] > 0.0 || d2[j] > 0.0;
                clipped[l] |= some && !all;
                let centroid = [
                    (c[0][j] + c[3][j] + c[6][j]) * (1.0 / 3.0),
                    (c[1][j] + c[4][j] + c[7][j]) * (1.0 / 3.0),
                    (c[2][j] + c[5][j] + c[8][j]) * (1.0 / 3.0),
                ];
                let v = [
                    v0[0] + (om[1] * centroid[2] - om[2] * centroid[1]),
                    v0[1] + (om[2] * centroid[0] - om[0] * centroid[2]),
                    v0[2] + (om[0] * centroid[1] - om[1] * centroid[0]),
                ];
                let n = [nc[0][j], nc[1][j], nc[2][j]];
                let lead = n[0] * v[0] + n[1] * v[1] + n[2] * v[2] > 0.0;
                for k in 0..3 {
                    b.law.v[k][j] = v[k];
                    b.law.n[k][j] = n[k];
                }
                b.live[j] = all && lead;
                leading[l] |= all && lead;
                whole_area[l] += if all { area[j] } else { 0.0 };
            }
        }
        let any_clipped = clipped.iter().any(|x| *x);
        let mut any_lead = leading.iter().any(|x| *x);
        let mut block_area = sum_lanes(&whole_area);
        // 2. Facets crossing the surface: their submerged part, and the velocity at its
        // centroid.
        if any_clipped {
            for j in 0..m {
                let d = [d0[j], d1[j], d2[j]];
                let all = d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0;
                let some = d[0] > 0.0 || d[1] > 0.0 || d[2] > 0.0;
                if all || !some {
                    continue;
                }
                let cj: [f64; 9] = std::array::from_fn(|k| c[k][j]);
                let Some(s) = submerged(&cj, d, area[j]) else {
                    continue;
                };
                block_area += s.area;
                let inv_a = 1.0 / s.area;
                let v = fr.velocity_at([s.m0[0] * inv_a, s.m0[1] * inv_a, s.m0[2] * inv_a]);
                let n = [nc[0][j], nc[1][j], nc[2][j]];
                if n[0] * v[0] + n[1] * v[1] + n[2] * v[2] <= 0.0 {
                    continue;
                }
                any_lead = true;
                b.area[j] = s.area;
                b.d[j] = s.d;
                for k in 0..3 {
                    b.m0[k][j] = s.m0[k];
                    b.m1[k][j] = s.m1[k];
                    b.law.v[k][j] = v[k];
                }
                b.live[j] = true;
            }
        }
        if !any_lead {
            return block_area;
        }
        // 3. The integrals of the whole facets (several facets wide).
        for j in 0..lanes {
            let all = d0[j] > 0.0 && d1[j] > 0.0 && d2[j] > 0.0;
            if !all {
                continue;
            }
            let d = [d0[j], d1[j], d2[j]];
            let a = area[j];
            let sd = d[0] + d[1] + d[2];
            let (a3, a12) = (a * (1.0 / 3.0), a * (1.0 / 12.0));
            b.area[j] = a;
            b.d[j] = a3 * sd;
            for k in 0..3 {
                let sq = c[k][j] + c[3 + k][j] + c[6 + k][j];
                b.m0[k][j] = a3 * sq;
                b.m1[k][j] =
                    a12 * (d[0] * c[k][j] + d[1] * c[3 + k][j] + d[2] * c[6 + k][j] + sd * sq);
            }
        }
        b.law.len = m;
        self.law.element_batch(fr.up, &mut b.law);
        // Loads of the loaded facets, in LANES partial sums.
        let mut acc = [[0.0f64; LANES]; 9];
        let mut count = [0u32; LANES];
        for g in (0..lanes / LANES).map(|g| g * LANES) {
            for l in 0..LANES {
                let j = g + l;
                let on = b.live[j] && b.law.loaded[j];
                let sd = [
                    b.law.per_depth[0][j],
                    b.law.per_depth[1][j],
                    b.law.per_depth[2][j],
                ];
                let dd = b.d[j];
                let m1 = [b.m1[0][j], b.m1[1][j], b.m1[2][j]];
                let mut f = [sd[0] * dd, sd[1] * dd, sd[2] * dd];
                let mut t = cross(m1, sd);
                if !L::DEPTH_ONLY {
                    let sa = [
                        b.law.per_area[0][j],
                        b.law.per_area[1][j],
                        b.law.per_area[2][j],
                    ];
                    let m0 = [b.m0[0][j], b.m0[1][j], b.m0[2][j]];
                    let t0 = cross(m0, sa);
                    for k in 0..3 {
                        f[k] += sa[k] * b.area[j];
                        t[k] += t0[k];
                    }
                }
                let v = [b.law.v[0][j], b.law.v[1][j], b.law.v[2][j]];
                let p = f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
                for k in 0..3 {
                    acc[k][l] += if on { f[k] } else { 0.0 };
                    acc[3 + k][l] += if on { t[k] } else { 0.0 };
                    b.force[k][j] = f[k];
                }
                acc[6][l] += if on { p } else { 0.0 };
                acc[7][l] += if on { b.area[j] } else { 0.0 };
                count[l] += u32::from(on);
            }
        }
        for k in 0..3 {
            w.force_n[k] += sum_lanes(&acc[k]);
            w.torque_n_m[k] += sum_lanes(&acc[3 + k]);
        }
        w.power_w += sum_lanes(&acc[6]);
        w.loaded_area_m2 += sum_lanes(&acc[7]);
        w.loaded_facets += count.iter().sum::<u32>();
        if let Some(out) = loads {
            let mo = self.motion;
            for j in 0..m {
                if !(b.live[j] && b.law.loaded[j]) {
                    continue;
                }
                let (a, dd) = (b.area[j], b.d[j]);
                let cop = if dd > 0.0 {
                    [b.m1[0][j] / dd, b.m1[1][j] / dd, b.m1[2][j] / dd]
                } else {
                    [b.m0[0][j] / a, b.m0[1][j] / a, b.m0[2][j] / a]
                };
                let cw = mo.rotate_to_world(cop);
                let tr = mo.translation_m;
                out.push(FacetLoad {
                    facet: (start + j) as u32,
                    point_m: [cw[0] + tr[0], cw[1] + tr[1], cw[2] + tr[2]],
                    force_n: mo.rotate_to_world([b.force[0][j], b.force[1][j], b.force[2][j]]),
                    area_m2: a,
                    mean_depth_m: dd / a,
                });
            }
        }
        block_area
    }

    /// One chunk, with the widest instruction set allowed.
    fn run(
        &self,
        range: std::ops::Range<usize>,
        acc: Option<&mut Vec<ClassAcc>>,
        loads: Option<&mut Vec<FacetLoad>>,
        isa: Isa,
    ) -> Wrench {
        #[cfg(target_arch = "x86_64")]
        {
            #[allow(unsafe_code)]
            match isa {
                // SAFETY: an `Isa` above `Portable` only comes out of `Isa::detect` (or is
                // capped by it in `Isa::at_most`), which checked with
                // `is_x86_feature_detected!` every feature the called function enables.
                Isa::Avx512 => return unsafe { run_avx512(self, range, acc, loads) },
                // SAFETY: as above.
                Isa::Avx2 => return unsafe { run_avx2(self, range, acc, loads) },
                Isa::Portable => {}
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = isa;
        self.run_body(range, acc, loads)
    }

    /// The chunk loop itself, inlined into one copy per instruction set.
    #[inline(always)]
    fn run_body(
        &self,
        range: std::ops::Range<usize>,
        mut acc: Option<&mut Vec<ClassAcc>>,
        mut loads: Option<&mut Vec<FacetLoad>>,
    ) -> Wrench {
        let (facets, fr) = (self.facets, self.fr);
        let mut w = Wrench::default();
        if let Some(a) = acc.as_deref_mut() {
            a.clear();
            a.resize(facets.class_normals.len(), ClassAcc::default());
        }
        let cs = self.class_stress;
        let u = fr.up;
        // The block's arrays, for general motion only (a translating body needs none, and
        // their 12 kB are not worth clearing then).
        let mut store;
        let mut block = if cs.is_none() {
            store = BlockScratch::new();
            Some(&mut store)
        } else {
            None
        };
        let cols = &facets.corners;
        let mut depth = [[0.0f64; BLOCK]; 3];
        let mut run = ClassRun::default();
        let mut submerged_area = 0.0;
        let mut start = range.start;
        while start < range.end {
            let end = (start + BLOCK).min(range.end);
            // A block whose bounding sphere is clear of the sand has no facet to evaluate.
            let (centre, radius) = facets.block_sphere[start / BLOCK];
            if fr.depth0 - (u[0] * centre[0] + u[1] * centre[1] + u[2] * centre[2]) + radius <= 0.0
            {
                start = end;
                continue;
            }
            // Corner depths of the block, several facets wide.
            for (k, dk) in depth.iter_mut().enumerate() {
                let (x, y, z) = (
                    &cols[3 * k][start..end],
                    &cols[3 * k + 1][start..end],
                    &cols[3 * k + 2][start..end],
                );
                for (((d, x), y), z) in dk.iter_mut().zip(x).zip(y).zip(z) {
                    *d = fr.depth0 - (u[0] * x + u[1] * y + u[2] * z);
                }
                for d in dk.iter_mut().skip(end - start) {
                    *d = -1.0;
                }
            }
            match (cs, block.as_deref_mut()) {
                (Some(cs), _) => {
                    // The facets with a corner below the surface, as a bit mask (several
                    // facets wide), then only those, in facet order.
                    let mut mask = 0u64;
                    for (j, ((a, b), c)) in
                        depth[0].iter().zip(&depth[1]).zip(&depth[2]).enumerate()
                    {
                        mask |= u64::from(*a > 0.0 || *b > 0.0 || *c > 0.0) << j;
                    }
                    // The block's columns as arrays (padded to whole blocks), so that the
                    // lanes need no bounds checks.
                    let lane_cols = (
                        cols.each_ref()
                            .map(|col| <&[f64; BLOCK]>::try_from(&col[start..start + BLOCK])),
                        <&[f64; BLOCK]>::try_from(&facets.area[start..start + BLOCK]),
                        <&[u32; BLOCK]>::try_from(&facets.class[start..start + BLOCK]),
                    );
                    let (cb, Ok(ab), Ok(clb)) = lane_cols else {
                        start = end;
                        continue;
                    };
                    if cb.iter().any(|r| r.is_err()) {
                        start = end;
                        continue;
                    }
                    let cb: [&[f64; BLOCK]; 9] = cb.map(|r| r.unwrap_or(&[0.0; BLOCK]));
                    while mask != 0 {
                        let j = (mask.trailing_zeros() as usize) & (BLOCK - 1);
                        mask &= mask - 1;
                        let i = start + j;
                        let d = [depth[0][j], depth[1][j], depth[2][j]];
                        let c: [f64; 9] = std::array::from_fn(|k| cb[k][j]);
                        submerged_area += self.translating_facet(
                            cs,
                            (i, c, ab[j], clb[j] as usize),
                            d,
                            &mut w,
                            &mut run,
                            acc.as_deref_mut(),
                            loads.as_deref_mut(),
                        );
                    }
                }
                (None, Some(b)) => {
                    submerged_area += self.general_block(
                        start,
                        end - start,
                        &depth,
                        b,
                        &mut w,
                        loads.as_deref_mut(),
                    );
                }
                (None, None) => {}
            }
            start = end;
        }
        w.submerged_area_m2 += submerged_area;
        if let Some(acc) = acc.as_deref_mut()
            && run.count > 0
        {
            run.move_into(acc);
        }
        if let (Some(cs), Some(acc)) = (cs, acc) {
            for (c, e) in acc.iter().enumerate() {
                let Some(es) = cs[c] else {
                    continue;
                };
                if e.count == 0 {
                    continue;
                }
                w.add_load(&e.sums, &es, fr.v_ref, e.count, L::DEPTH_ONLY);
            }
        }
        w
    }
}

/// The partial sums added in a fixed order.
#[inline(always)]
fn sum_lanes(x: &[f64; LANES]) -> f64 {
    ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7]))
}

/// The instruction set the facet loop runs with. The arithmetic is the same IEEE operations
/// in the same order in every variant (Rust never fuses a multiply and an add on its own), so
/// the result is bit for bit the same; only the speed differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Isa {
    /// Whatever the compilation target guarantees (SSE2 on x86-64).
    Portable,
    /// x86-64 with AVX2 and FMA.
    Avx2,
    /// x86-64 with AVX-512 (F, DQ, VL, BW).
    Avx512,
}

impl Isa {
    /// The widest set this processor has (detected once).
    pub fn detect() -> Isa {
        static DETECTED: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *DETECTED.get_or_init(|| {
            #[cfg(target_arch = "x86_64")]
            {
                if std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512dq")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::arch::is_x86_feature_detected!("avx512bw")
                    && std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
                {
                    return Isa::Avx512;
                }
                if std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
                {
                    return Isa::Avx2;
                }
            }
            Isa::Portable
        })
    }

    /// `self`, but no wider than this processor allows.
    pub fn at_most(self) -> Isa {
        self.min(Isa::detect())
    }
}

/// One copy of the chunk loop compiled with the given target features.
macro_rules! chunk_loop_with_features {
    ($name:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name<L: ElementLaw>(
            job: &ChunkJob<'_, L>,
            range: std::ops::Range<usize>,
            acc: Option<&mut Vec<ClassAcc>>,
            loads: Option<&mut Vec<FacetLoad>>,
        ) -> Wrench {
            job.run_body(range, acc, loads)
        }
    };
}
chunk_loop_with_features!(run_avx512, "avx512f,avx512dq,avx512vl,avx512bw,avx2,fma");
chunk_loop_with_features!(run_avx2, "avx2,fma");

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
    let isa = scratch.isa.unwrap_or(Isa::Avx512).at_most();
    let r = &motion.rotation;
    let up = [r[2][0], r[2][1], r[2][2]];
    let tr = motion.translation_m;
    let omega = motion.rotate_to_body(motion.angular_velocity_rad_per_s);
    let v_ref = motion.rotate_to_body(motion.linear_velocity_m_per_s);
    let ref_point = motion.rotate_to_body(sub(motion.reference_point_m, tr));
    let wr = cross(omega, ref_point);
    let fr = Frame {
        up,
        v0: [v_ref[0] - wr[0], v_ref[1] - wr[1], v_ref[2] - wr[2]],
        depth0: surface_z_m - tr[2],
        v_ref,
        omega,
        ref_point,
    };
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
    let job = ChunkJob {
        law,
        facets,
        fr: &fr,
        motion,
        class_stress: translating.then_some(scratch.class_stress.as_slice()),
    };
    // With per-class sums the wrench is summed in another order than facet by facet, so when
    // per-facet loads are asked for they come from a second pass and the wrench stays the same
    // whether or not anybody watches.
    let use_acc = translating && facets.class_normals.len() <= MAX_CLASSES;
    if use_acc {
        scratch.class_acc.resize_with(chunks, Vec::new);
    }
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
        *w = job.run(c * CHUNK..((c + 1) * CHUNK).min(n), acc, loads, isa);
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
    total.max_depth_m = fr.depth0 - lowest_along(&facets.vertex_cols, up);
    // Torque about the reference point: T_ref = T_origin - r_ref x F (body frame).
    let shift = cross(fr.ref_point, total.force_n);
    for c in 0..3 {
        total.torque_n_m[c] -= shift[c];
    }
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

/// `min over vertices of up . p` (plus infinity without vertices), over the coordinate arrays,
/// with four independent running minima so that the loop is not one long dependency chain and
/// runs several vertices wide. The minimum does not depend on the order, so this is exact and
/// deterministic.
fn lowest_along(cols: &[Vec<f64>; 3], up: [f64; 3]) -> f64 {
    const W: usize = 4;
    let mut m = [f64::INFINITY; W];
    let n = cols[0].len().min(cols[1].len()).min(cols[2].len());
    let (x, y, z) = (&cols[0][..n], &cols[1][..n], &cols[2][..n]);
    let full = n / W * W;
    for ((xs, ys), zs) in x[..full]
        .chunks_exact(W)
        .zip(y[..full].chunks_exact(W))
        .zip(z[..full].chunks_exact(W))
    {
        for l in 0..W {
            let h = up[0] * xs[l] + up[1] * ys[l] + up[2] * zs[l];
            m[l] = if h < m[l] { h } else { m[l] };
        }
    }
    for i in full..n {
        let h = up[0] * x[i] + up[1] * y[i] + up[2] * z[i];
        m[0] = if h < m[0] { h } else { m[0] };
    }
    let a = if m[0] < m[1] { m[0] } else { m[1] };
    let b = if m[2] < m[3] { m[2] } else { m[3] };
    if a < b { a } else { b }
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
