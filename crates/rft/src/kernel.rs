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
//! * Facets are processed in blocks of `BLOCK` (64). A block whose bounding sphere is clear of
//!   the sand is skipped whole; otherwise the corner depths of its facets are computed several
//!   facets wide from the per-corner coordinate arrays, and only the facets with a corner below
//!   the surface are visited (a bit mask).
//! * General motion: a conservative vectorised first test of the leading rule drops clearly
//!   trailing facets (only their area is summed). A block with at least `DENSE_MIN` fully
//!   submerged facets left goes the dense way (`ChunkJob::dense_block`): the velocity at the
//!   centroid, the exact leading test, the whole-facet integrals, the law and the load of all
//!   its 64 lanes, several facets wide, the other lanes masked out of the sums. The rest (the
//!   clipped facets, and sparse blocks) go one by one, and the law runs on batches of
//!   [`BATCH`] of them ([`ElementLaw::element_batch`]; the quasi-static law has no branch in
//!   it, so the processor evaluates several elements side by side either way). (Running every
//!   block the dense way was measured slower: it does the integrals and the law for facets
//!   that the first test drops.)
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
    /// Per facet, its (class) normal `n` and `c x n` with `c` its centroid, body frame: the
    /// normal speed at the centroid is `n . v0 + omega . (c x n)` for the velocity field
    /// `v(p) = v0 + omega x p`, several facets wide (a conservative first test of the leading
    /// rule).
    lead_cols: [Vec<f32>; 6],
    /// Per facet, its class normal, one array per coordinate (read by the dense path, several
    /// facets wide: see `ChunkJob::dense_block`).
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
        for (i, &cl) in fm.class.iter().enumerate() {
            let n = fm.class_normals[cl as usize];
            let c = [0, 1, 2].map(|k| {
                (fm.corners[k][i] + fm.corners[3 + k][i] + fm.corners[6 + k][i]) * (1.0 / 3.0)
            });
            let q = cross(c, n);
            for k in 0..3 {
                fm.normal_cols[k].push(n[k]);
                fm.lead_cols[k].push(n[k] as f32);
                fm.lead_cols[3 + k].push(q[k] as f32);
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
        // Pad the per-facet columns to whole blocks (zero facets, never visited: the loop only
        // visits facets below the surface, and lanes past the end count as above), so that a
        // block's columns can be read as arrays without bounds checks.
        let padded = fm.area.len().next_multiple_of(BLOCK);
        for col in fm.corners.iter_mut().chain(fm.normal_cols.iter_mut()) {
            col.resize(padded, 0.0);
        }
        for col in fm.lead_cols.iter_mut() {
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
        let (f, t) = load_of(s, es, depth_only);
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

/// Force and torque (about the body origin) of a stress on submerged integrals; `depth_only`
/// skips the depth-independent part.
#[inline(always)]
fn load_of(s: &Submerged, es: &ElementStress, depth_only: bool) -> ([f64; 3], [f64; 3]) {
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
    (f, t)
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
#[derive(Default)]
pub struct KernelScratch {
    partial: Vec<Wrench>,
    loads: Vec<Vec<FacetLoad>>,
    /// Per normal class, the element stress when the body only translates.
    class_stress: Vec<Option<ElementStress>>,
    /// Per chunk, per class sums (translation only).
    class_acc: Vec<Vec<ClassAcc>>,
    /// Chunk sums of the loads-only pass (discarded).
    partial_loads_pass: Vec<Wrench>,
    /// Per chunk, the law's batches (general motion), kept between calls so that their
    /// 17 kB are neither cleared nor moved per call (each chunk locks its own: uncontended).
    batches: Vec<std::sync::Mutex<Batch>>,
    /// The widest instruction set the loop may use (`None`: the widest there is).
    isa: Option<Isa>,
}

impl std::fmt::Debug for KernelScratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KernelScratch")
            .field("chunks", &self.partial.len())
            .field("isa", &self.isa)
            .finish_non_exhaustive()
    }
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

/// Facets whose corner depths are computed together (one bit each in the block's mask).
const BLOCK: usize = 64;
const _: () = assert!(BLOCK == u64::BITS as usize);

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

/// A general-motion block with at least this many fully submerged facets not clearly trailing
/// goes the dense way (`ChunkJob::dense_block`).
const DENSE_MIN: u32 = 16;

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
        // Multiplications, not divisions: a divider cycle per facet saved twice.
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

/// Leading candidates waiting for the law (general motion).
struct Batch {
    facet: [u32; BATCH],
    sub: [Submerged; BATCH],
    law: LawBatch,
    /// The law's inputs and outputs of a dense block (`ChunkJob::dense_block`).
    dense: LawBatch,
}

impl Batch {
    fn new() -> Self {
        Batch {
            facet: [0; BATCH],
            sub: [Submerged::default(); BATCH],
            law: LawBatch::default(),
            dense: LawBatch::default(),
        }
    }

    #[inline(always)]
    fn push(&mut self, facet: usize, sub: Submerged, n: [f64; 3], v: [f64; 3]) -> bool {
        let k = self.law.len;
        self.facet[k] = facet as u32;
        self.sub[k] = sub;
        for c in 0..3 {
            self.law.n[c][k] = n[c];
            self.law.v[c][k] = v[c];
        }
        self.law.len = k + 1;
        self.law.len == BATCH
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
    /// General motion: `v0 = v_ref - omega x r_ref` (so `v(p) = v0 + omega x p`) and the
    /// tolerance of the first leading test.
    lead_test: Option<([f64; 3], f64)>,
}

impl<L: ElementLaw> ChunkJob<'_, L> {
    /// Evaluate the law on the batch and add its loads in facet order.
    #[inline(always)]
    fn flush(&self, b: &mut Batch, w: &mut Wrench, mut loads: Option<&mut Vec<FacetLoad>>) {
        let k = b.law.len;
        if k == 0 {
            return;
        }
        self.law.element_batch(self.fr.up, &mut b.law);
        let lb = &b.law;
        // Summed here first (few live values: they stay in registers), then added once.
        let mut sum = Wrench::default();
        for j in 0..k {
            if lb.loaded[j] {
                let es = ElementStress {
                    per_depth: [lb.per_depth[0][j], lb.per_depth[1][j], lb.per_depth[2][j]],
                    per_area: if L::DEPTH_ONLY {
                        [0.0; 3]
                    } else {
                        [lb.per_area[0][j], lb.per_area[1][j], lb.per_area[2][j]]
                    },
                };
                let v = [lb.v[0][j], lb.v[1][j], lb.v[2][j]];
                self.emit(
                    &mut sum,
                    loads.as_deref_mut(),
                    b.facet[j] as usize,
                    &b.sub[j],
                    &es,
                    v,
                );
            }
        }
        w.add(&sum);
        b.law.len = 0;
    }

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

    /// A block (general motion) with many fully submerged facets that may lead: every lane
    /// is evaluated several facets wide (the velocity at the centroid, the exact leading test,
    /// the whole-facet integrals, the law, the load), and lanes that are not fully submerged
    /// leading facets are masked out of the sums. The per-facet arithmetic is that of the
    /// per-facet path (`facet`, `Submerged::whole`, `load_of`), so each facet's load is the
    /// same to the bit; the block's sums are kept in `G` fixed partial sums per quantity and
    /// added in a fixed order, so they depend on the facets and the motion only. The returned
    /// sums include the area of every fully submerged facet not clearly trailing (the caller adds
    /// the others).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn dense_block(
        &self,
        start: usize,
        cb: &[&[f64; BLOCK]; 9],
        ab: &[f64; BLOCK],
        nb: &[&[f64; BLOCK]; 3],
        depth: &[[f64; BLOCK]; 3],
        trailing: &[bool; BLOCK],
        lb: &mut LawBatch,
        loads: Option<&mut Vec<FacetLoad>>,
    ) -> Wrench {
        let fr = self.fr;
        let mut take = [false; BLOCK];
        for l in 0..BLOCK {
            let centroid = [
                (cb[0][l] + cb[3][l] + cb[6][l]) * (1.0 / 3.0),
                (cb[1][l] + cb[4][l] + cb[7][l]) * (1.0 / 3.0),
                (cb[2][l] + cb[5][l] + cb[8][l]) * (1.0 / 3.0),
            ];
            let v = fr.velocity_at(centroid);
            let n = [nb[0][l], nb[1][l], nb[2][l]];
            for c in 0..3 {
                lb.n[c][l] = n[c];
                lb.v[c][l] = v[c];
            }
            let full = depth[0][l] > 0.0 && depth[1][l] > 0.0 && depth[2][l] > 0.0;
            take[l] = full && !trailing[l] && n[0] * v[0] + n[1] * v[1] + n[2] * v[2] > 0.0;
        }
        lb.len = BLOCK;
        self.law.element_batch(fr.up, lb);
        let lb = &*lb;
        // Partial sums: force (3), torque (3), power, loaded area, submerged area, count.
        const G: usize = 8;
        let mut acc = [[0.0f64; G]; 10];
        for g in 0..BLOCK / G {
            for q in 0..G {
                let l = g * G + q;
                let d = [depth[0][l], depth[1][l], depth[2][l]];
                let cand = d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0 && !trailing[l];
                let on = take[l] && lb.loaded[l];
                let c: [f64; 9] = std::array::from_fn(|k| cb[k][l]);
                let a = ab[l];
                let s = Submerged::whole(&c, d, a);
                let es = ElementStress {
                    per_depth: [lb.per_depth[0][l], lb.per_depth[1][l], lb.per_depth[2][l]],
                    per_area: if L::DEPTH_ONLY {
                        [0.0; 3]
                    } else {
                        [lb.per_area[0][l], lb.per_area[1][l], lb.per_area[2][l]]
                    },
                };
                let v = [lb.v[0][l], lb.v[1][l], lb.v[2][l]];
                let (f, t) = load_of(&s, &es, L::DEPTH_ONLY);
                let p = f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
                let vals = [f[0], f[1], f[2], t[0], t[1], t[2], p, a];
                for (k, x) in vals.into_iter().enumerate() {
                    acc[k][q] += if on { x } else { 0.0 };
                }
                acc[8][q] += if cand { a } else { 0.0 };
                acc[9][q] += if on { 1.0 } else { 0.0 };
            }
        }
        let total = acc.map(sum8);
        if let Some(out) = loads {
            let mut sink = Wrench::default();
            for l in (0..BLOCK).filter(|&l| take[l] && lb.loaded[l]) {
                let d = [depth[0][l], depth[1][l], depth[2][l]];
                let c: [f64; 9] = std::array::from_fn(|k| cb[k][l]);
                let s = Submerged::whole(&c, d, ab[l]);
                let es = ElementStress {
                    per_depth: [lb.per_depth[0][l], lb.per_depth[1][l], lb.per_depth[2][l]],
                    per_area: if L::DEPTH_ONLY {
                        [0.0; 3]
                    } else {
                        [lb.per_area[0][l], lb.per_area[1][l], lb.per_area[2][l]]
                    },
                };
                let v = [lb.v[0][l], lb.v[1][l], lb.v[2][l]];
                self.emit(&mut sink, Some(&mut *out), start + l, &s, &es, v);
            }
        }
        Wrench {
            force_n: [total[0], total[1], total[2]],
            torque_n_m: [total[3], total[4], total[5]],
            power_w: total[6],
            loaded_area_m2: total[7],
            submerged_area_m2: total[8],
            loaded_facets: total[9] as u32,
            max_depth_m: 0.0,
        }
    }

    /// One facet with at least one corner below the surface.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn facet(
        &self,
        (i, c, a, cl): (usize, [f64; 9], f64, usize),
        d: [f64; 3],
        w: &mut Wrench,
        batch: Option<&mut Batch>,
        run: &mut ClassRun,
        acc: Option<&mut Vec<ClassAcc>>,
        mut loads: Option<&mut Vec<FacetLoad>>,
    ) -> f64 {
        let (facets, fr) = (self.facets, self.fr);
        // The class normal, so that coplanar facets take the same leading-face decision even
        // when the motion is edge-on (n . v = 0 up to round-off).
        let n = facets.class_normals[cl];
        let cs = self.class_stress;
        let sub = if d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0 {
            if let Some(cs) = cs {
                // Translation only: every facet of a class sees the same stress.
                let Some(es) = cs[cl] else {
                    return a;
                };
                let s = Submerged::whole(&c, d, a);
                match acc {
                    // No per-facet output: only sum the integrals per class.
                    Some(acc) => {
                        // Runs of facets of one class are summed in `run` (registers) and
                        // moved to the class total when the class changes.
                        if run.count > 0 && run.class != cl {
                            run.move_into(acc);
                        }
                        run.class = cl;
                        run.count += 1;
                        run.sums.accumulate(&s);
                    }
                    None => self.emit(w, loads, i, &s, &es, fr.v_ref),
                }
                return a;
            }
            // General motion: the velocity at the centroid; trailing facets leave before any
            // integral.
            let centroid = [
                (c[0] + c[3] + c[6]) * (1.0 / 3.0),
                (c[1] + c[4] + c[7]) * (1.0 / 3.0),
                (c[2] + c[5] + c[8]) * (1.0 / 3.0),
            ];
            let v = fr.velocity_at(centroid);
            if n[0] * v[0] + n[1] * v[1] + n[2] * v[2] > 0.0
                && let Some(batch) = batch
                && batch.push(i, Submerged::whole(&c, d, a), n, v)
            {
                self.flush(batch, w, loads.as_deref_mut());
            }
            return a;
        } else {
            let Some(sub) = submerged(&c, d, a) else {
                return 0.0;
            };
            if let Some(cs) = cs {
                if let Some(es) = cs[cl] {
                    self.emit(w, loads, i, &sub, &es, fr.v_ref);
                }
                return sub.area;
            }
            sub
        };
        // A clipped facet in general motion: the velocity at the centroid of its submerged part.
        let inv_a = 1.0 / sub.area;
        let centroid = [sub.m0[0] * inv_a, sub.m0[1] * inv_a, sub.m0[2] * inv_a];
        let v = fr.velocity_at(centroid);
        if n[0] * v[0] + n[1] * v[1] + n[2] * v[2] > 0.0
            && let Some(batch) = batch
            && batch.push(i, sub, n, v)
        {
            self.flush(batch, w, loads);
        }
        sub.area
    }

    /// One chunk, with the widest instruction set allowed.
    fn run(
        &self,
        range: std::ops::Range<usize>,
        acc: Option<&mut Vec<ClassAcc>>,
        loads: Option<&mut Vec<FacetLoad>>,
        batch: Option<&mut Batch>,
        isa: Isa,
    ) -> Wrench {
        #[cfg(target_arch = "x86_64")]
        {
            #[allow(unsafe_code)]
            match isa {
                // SAFETY: an `Isa` above `Portable` only comes out of `Isa::detect` (or is
                // capped by it in `Isa::at_most`), which checked with
                // `is_x86_feature_detected!` every feature the called function enables.
                Isa::Avx512 => return unsafe { run_avx512(self, range, acc, loads, batch) },
                // SAFETY: as above.
                Isa::Avx2 => return unsafe { run_avx2(self, range, acc, loads, batch) },
                Isa::Portable => {}
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = isa;
        self.run_body(range, acc, loads, batch)
    }

    /// The chunk loop itself, inlined into one copy per instruction set.
    #[inline(always)]
    fn run_body(
        &self,
        range: std::ops::Range<usize>,
        mut acc: Option<&mut Vec<ClassAcc>>,
        mut loads: Option<&mut Vec<FacetLoad>>,
        batch: Option<&mut Batch>,
    ) -> Wrench {
        let (facets, fr) = (self.facets, self.fr);
        let mut w = Wrench::default();
        if let Some(a) = acc.as_deref_mut() {
            a.clear();
            a.resize(facets.class_normals.len(), ClassAcc::default());
        }
        let cs = self.class_stress;
        let u = fr.up;
        // The law's batches (general motion only: a translating body needs none).
        let mut batch = if cs.is_none() { batch } else { None };
        if let Some(b) = batch.as_deref_mut() {
            b.law.len = 0;
        }
        let cols = &facets.corners;
        let mut depth = [[0.0f64; BLOCK]; 3];
        let mut trailing = [false; BLOCK];
        let mut run = ClassRun::default();
        let lead_test = self.lead_test;
        let mut submerged_area = 0.0;
        let mut dense_loads = false;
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
            // The facets with a corner below the surface, as a bit mask (several facets
            // wide; the lanes past the block's end are "above"), then only those, in order.
            let mut mask = 0u64;
            for (j, ((a, b), c)) in depth[0].iter().zip(&depth[1]).zip(&depth[2]).enumerate() {
                mask |= u64::from(*a > 0.0 || *b > 0.0 || *c > 0.0) << j;
            }
            // The block's columns as arrays (padded to whole blocks): the lanes need no
            // bounds checks.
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
            if let Some((v0, tol)) = lead_test
                && let Some(lb) = block_cols(&facets.lead_cols, start)
            {
                // Normal speed at each centroid, several facets wide; a whole facet clearly
                // trailing (beyond any round-off between this form and the exact test in
                // `facet`) is dropped here: only its area counts.
                let om = fr.omega;
                let mut full = 0u64;
                let mut cand = 0u64;
                let mut trailing_area = [0.0f64; 8];
                for g in 0..BLOCK / 8 {
                    for q in 0..8 {
                        let j = 8 * g + q;
                        let x: [f64; 6] = std::array::from_fn(|k| f64::from(lb[k][j]));
                        let vn = x[0] * v0[0]
                            + x[1] * v0[1]
                            + x[2] * v0[2]
                            + om[0] * x[3]
                            + om[1] * x[4]
                            + om[2] * x[5];
                        let t = vn < -tol;
                        trailing[j] = t;
                        let f = depth[0][j] > 0.0 && depth[1][j] > 0.0 && depth[2][j] > 0.0;
                        full |= u64::from(f) << j;
                        cand |= u64::from(f && !t) << j;
                        trailing_area[q] += if f && t { ab[j] } else { 0.0 };
                    }
                }
                submerged_area += sum8(trailing_area);
                mask &= !(full & !cand);
                // A block with many fully submerged facets that may lead goes the dense way;
                // its clipped facets are left to the per-facet loop.
                if cand.count_ones() >= DENSE_MIN
                    && let Some(b) = batch.as_deref_mut()
                    && let Some(nb) = block_cols(&facets.normal_cols, start)
                {
                    let s = self.dense_block(
                        start,
                        &cb,
                        ab,
                        &nb,
                        &depth,
                        &trailing,
                        &mut b.dense,
                        loads.as_deref_mut(),
                    );
                    w.add(&s);
                    dense_loads |= loads.is_some();
                    mask &= !full;
                }
            }
            while mask != 0 {
                let j = (mask.trailing_zeros() as usize) & (BLOCK - 1);
                mask &= mask - 1;
                let i = start + j;
                let d = [depth[0][j], depth[1][j], depth[2][j]];
                let c: [f64; 9] = std::array::from_fn(|k| cb[k][j]);
                submerged_area += self.facet(
                    (i, c, ab[j], clb[j] as usize),
                    d,
                    &mut w,
                    batch.as_deref_mut(),
                    &mut run,
                    acc.as_deref_mut(),
                    loads.as_deref_mut(),
                );
            }
            start = end;
        }
        if let Some(batch) = batch {
            self.flush(batch, &mut w, loads.as_deref_mut());
        }
        // Dense blocks emit their loads at once, ahead of clipped facets still in the batch:
        // back into facet order (each facet appears once).
        if dense_loads && let Some(out) = loads {
            out.sort_by_key(|l| l.facet);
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
            batch: Option<&mut Batch>,
        ) -> Wrench {
            job.run_body(range, acc, loads, batch)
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
    let fr = Frame {
        up,
        depth0: surface_z_m - tr[2],
        v_ref: motion.rotate_to_body(motion.linear_velocity_m_per_s),
        omega: motion.rotate_to_body(motion.angular_velocity_rad_per_s),
        ref_point: motion.rotate_to_body(sub(motion.reference_point_m, tr)),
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
    // General motion: v(p) = v0 + omega x p with v0 = v_ref - omega x r_ref, and a tolerance
    // far above the round-off of either form of the normal speed (once per call).
    let lead_test = (!translating).then(|| {
        let wr = cross(fr.omega, fr.ref_point);
        let v0 = [
            fr.v_ref[0] - wr[0],
            fr.v_ref[1] - wr[1],
            fr.v_ref[2] - wr[2],
        ];
        let om = norm3(fr.omega);
        let scale =
            norm3(v0) + norm3(fr.v_ref) + om * (norm3(fr.ref_point) + 2.0 * facets.radius_m);
        // The columns are stored in f32 (half the memory traffic): their rounding moves the
        // normal speed by at most ~1e-7 of `scale`, far below the tolerance.
        (v0, 1e-5 * scale)
    });
    let job = ChunkJob {
        law,
        facets,
        fr: &fr,
        motion,
        class_stress: translating.then_some(scratch.class_stress.as_slice()),
        lead_test,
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
    if !translating && scratch.batches.len() < chunks {
        scratch
            .batches
            .resize_with(chunks, || std::sync::Mutex::new(Batch::new()));
    }
    let batches = &scratch.batches;
    let run = |c: usize,
               w: &mut Wrench,
               loads: Option<&mut Vec<FacetLoad>>,
               acc: Option<&mut Vec<ClassAcc>>| {
        // Each chunk locks its own batch: never contended (a poisoned lock only means that
        // an earlier call panicked; `run_body` resets the batch).
        let mut guard = (!translating)
            .then(|| {
                batches
                    .get(c)
                    .map(|m| m.lock().unwrap_or_else(|e| e.into_inner()))
            })
            .flatten();
        let batch = guard.as_deref_mut();
        *w = job.run(c * CHUNK..((c + 1) * CHUNK).min(n), acc, loads, batch, isa);
        // This chunk's share of the vertices, for the deepest one (a minimum: the same
        // whatever the split).
        let nv = facets.vertex_cols[0].len();
        let share = c * nv / chunks..(c + 1) * nv / chunks;
        w.max_depth_m = fr.depth0 - lowest_along(&facets.vertex_cols, share, up);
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
    total.max_depth_m = if chunks == 0 {
        fr.depth0 - lowest_along(&facets.vertex_cols, 0..facets.vertex_cols[0].len(), up)
    } else {
        scratch
            .partial
            .iter()
            .map(|w| w.max_depth_m)
            .fold(f64::NEG_INFINITY, |a, b| if b > a { b } else { a })
    };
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
fn lowest_along(cols: &[Vec<f64>; 3], range: std::ops::Range<usize>, up: [f64; 3]) -> f64 {
    const W: usize = 4;
    let mut m = [f64::INFINITY; W];
    let (x, y, z) = (
        &cols[0][range.clone()],
        &cols[1][range.clone()],
        &cols[2][range],
    );
    let n = x.len();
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

/// The block of facets at `start` of each column, as arrays (the columns are padded to whole
/// blocks, so this is `None` only for a block out of range).
#[inline(always)]
fn block_cols<T, const K: usize>(cols: &[Vec<T>; K], start: usize) -> Option<[&[T; BLOCK]; K]> {
    let mut out = [None; K];
    for (o, col) in out.iter_mut().zip(cols) {
        *o = col
            .get(start..start + BLOCK)
            .and_then(|s| <&[T; BLOCK]>::try_from(s).ok());
    }
    if out.iter().any(|o| o.is_none()) {
        return None;
    }
    Some(out.map(|o| o.unwrap_or_else(|| unreachable!())))
}

/// `((p0 + p1) + (p2 + p3)) + ((p4 + p5) + (p6 + p7))`: eight partial sums added in a fixed
/// order.
#[inline(always)]
fn sum8(p: [f64; 8]) -> f64 {
    ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]))
}

#[inline]
fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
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
