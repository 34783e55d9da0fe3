//! The per-facet 3-D kernel: transform, clip at the surface, evaluate a local law, sum.
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | pose | `world_from_body` (rotation `R`, translation `t`: `p_w = R p_b + t`) | -, m |
//! | reference point (COM in world) | `p_ref` | m |
//! | velocity of the reference point, angular velocity | `v_ref`, `omega` | m/s, rad/s |
//! | element velocity | `v = v_ref + omega x (p - p_ref)` | m/s |
//! | depth | `s(x, y) - z`, vertical, positive below the surface ([`Terrain`]) | m |
//!
//! **Depth.** On a plane surface `s = z0 + g_x x + g_y y` (the flat bed is `g = 0`) the depth
//! of a body point is affine in its body-frame position: `depth = depth0 - a . p` with
//! `depth0 = z0 + g_x t_x + g_y t_y - t_z` and `a = R^T (-g_x, -g_y, 1)` (`a` is the world's
//! `up` in the body frame when the plane is flat, and then the operations are those of the
//! flat-bed depth `depth0 - up . p`). On a heightfield the corner depths come from the bilinear surface at the corners'
//! world positions (`kernel/field.rs`) and the facet is clipped linearly between them. The law
//! always gets the world's `up` (gravity): its angles are relative to gravity, not to the
//! local surface (docs/physics/terrain.md).
//!
//! A facet crossing the surface is clipped to its submerged part (the small triangle at the
//! lone corner, or the facet minus it: see `submerged`). Depth is linear on a triangle (on a
//! plane surface), so the integrals the quasi-static law needs are exact:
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
//! * Facets are processed in blocks of `BLOCK` (64). A block whose bounding sphere (or, on a
//!   plane surface, box) is clear of the sand is skipped whole; otherwise the corner depths of
//!   its facets are computed several facets wide from the per-corner coordinate arrays, and
//!   only the facets with a corner below the surface are visited (a bit mask). On a plane,
//!   boxes around groups of 8 facets skip the groups of a block that are clear, and a block
//!   whose box is wholly under the surface computes no depth until a facet of it is evaluated
//!   (a clearly trailing block never reads its corners; `kernel/bounds.rs`). The deepest
//!   vertex is searched only in the groups of vertices whose box can hold it.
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
//! on one thread and with rayon (used above [`PARALLEL_THRESHOLD`] facets when the pool has
//! more than one thread), so the result is bitwise identical whatever the number of threads.
//! No allocation happens per call once the [`KernelScratch`] has grown.

mod bounds;
mod chunk;
mod clip;
mod columns;
mod facet_mesh;
mod field;
mod isa;
mod kinematics;
mod load;
mod scratch;

pub use crate::body::{BodyMotion, FacetLoad, Wrench};
pub use crate::terrain::{Surface, Terrain};
pub use facet_mesh::FacetMesh;
pub use isa::Isa;
pub use scratch::KernelScratch;

use crate::element::ElementLaw;
use crate::vec3::{cross, norm as norm3, sub};
use bounds::{lowest_along, lowest_vertex};
use chunk::ChunkJob;
use kinematics::BodyKinematics;
use rayon::prelude::*;
use scratch::{Batch, ClassAcc, MAX_CLASSES};

/// Facets per chunk (the unit of work and of summation order).
pub const CHUNK: usize = 2048;
/// Above this many facets the chunks are evaluated in parallel.
pub const PARALLEL_THRESHOLD: usize = 8192;

/// Wrench of a per-element law on a body: the shared facet loop of every [`ElementLaw`].
///
/// `per_facet`, when given, is cleared and filled with the load of every loaded facet in facet
/// order.
pub fn integrate<L: ElementLaw>(
    law: &L,
    facets: &FacetMesh,
    motion: &BodyMotion,
    terrain: &Terrain,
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
    // depth = depth0 - depth_dir . p on a plane (module docs); the flat bed keeps the
    // operations it always had.
    let (depth0, depth_dir, depth_dir_norm, field) = match &terrain.surface {
        Surface::Plane(p) if p.is_flat() => (p.z0_m - tr[2], up, 1.0, None),
        Surface::Plane(p) => {
            let g = p.gradient;
            let a = [0, 1, 2].map(|k| r[2][k] - g[0] * r[0][k] - g[1] * r[1][k]);
            (
                p.z0_m + g[0] * tr[0] + g[1] * tr[1] - tr[2],
                a,
                norm3(a),
                None,
            )
        }
        Surface::Field(h) => (0.0, up, 1.0, Some(h.as_ref())),
    };
    let fr = BodyKinematics {
        up,
        depth0,
        depth_dir,
        depth_dir_norm,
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
        field,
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
    // On a plane, the height below which the lowest vertex lies (`bounds.rs`), once per call.
    let lowest_bound = match field {
        None => bounds::lowest_bound(&facets.vertex_box, depth_dir),
        Some(_) => f64::INFINITY,
    };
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
        // This chunk's share of the vertices, for the deepest one (a maximum: the same
        // whatever the split). On a plane only the vertex groups that can hold it are read.
        w.max_depth_m = match field {
            None => {
                let ng = facets.vertex_box.len();
                let share = c * ng / chunks..(c + 1) * ng / chunks;
                let (boxes, cols) = (&facets.vertex_box, &facets.vertex_cols);
                fr.depth0 - lowest_vertex(cols, boxes, depth_dir, lowest_bound, share)
            }
            Some(h) => {
                let nv = facets.vertex_cols[0].len();
                let share = c * nv / chunks..(c + 1) * nv / chunks;
                field::deepest(h, motion, &facets.vertex_cols, share)
            }
        };
    };
    // A pool of one thread runs the chunks serially on the calling thread (the same order and
    // sums): sent to the pool, they would only add the hand-over to its worker and back (a
    // call from outside the pool, e.g. from Python with `RAYON_NUM_THREADS=1`).
    let parallel = n >= PARALLEL_THRESHOLD && rayon::current_num_threads() > 1;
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
        let all = 0..facets.vertex_cols[0].len();
        match field {
            None => fr.depth0 - lowest_along(&facets.vertex_cols, all, depth_dir),
            Some(h) => field::deepest(h, motion, &facets.vertex_cols, all),
        }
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
