//! The chunk loop: one chunk of facets, per facet, per class or in dense blocks.

use super::bounds::{self, GROUP, Side};
use super::clip::{Submerged, submerged};
use super::columns::{below_mask, block_cols, plane_depths, sum8};
use super::facet_mesh::FacetMesh;
use super::field;
use super::isa::Isa;
use super::kinematics::BodyKinematics;
use super::load::load_of;
use super::scratch::{BLOCK, Batch, ClassAcc, ClassRun, DENSE_MIN};
use crate::body::{BodyMotion, FacetLoad, Wrench};
use crate::element::{ElementLaw, ElementStress, LawBatch};
use crate::terrain::Heightfield;

/// What a chunk is asked to do.
pub(crate) struct ChunkJob<'a, L> {
    pub(crate) law: &'a L,
    pub(crate) facets: &'a FacetMesh,
    pub(crate) fr: &'a BodyKinematics,
    pub(crate) motion: &'a BodyMotion,
    /// A heightfield surface (corner depths from it); `None`: a plane (`fr.depth0`,
    /// `fr.depth_dir`).
    pub(crate) field: Option<&'a Heightfield>,
    /// Per normal class, the stress when the body only translates.
    pub(crate) class_stress: Option<&'a [Option<ElementStress>]>,
    /// General motion: `v0 = v_ref - omega x r_ref` (so `v(p) = v0 + omega x p`) and the
    /// tolerance of the first leading test.
    pub(crate) lead_test: Option<([f64; 3], f64)>,
}

impl<L: ElementLaw> ChunkJob<'_, L> {
    /// Evaluate the law on the batch and add its loads in facet order.
    #[inline(always)]
    pub(crate) fn flush(
        &self,
        b: &mut Batch,
        w: &mut Wrench,
        mut loads: Option<&mut Vec<FacetLoad>>,
    ) {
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
    pub(crate) fn emit(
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
    pub(crate) fn dense_block(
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
            take[l] = full && !trailing[l] && may_load(n, v);
        }
        lb.len = BLOCK;
        self.law.element_batch(fr.up, lb);
        let lb = &*lb;
        // Partial sums: force (3), torque (3), power, loaded area, submerged area, count.
        pub(crate) const G: usize = 8;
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
    pub(crate) fn facet(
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
            if may_load(n, v)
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
        if may_load(n, v)
            && let Some(batch) = batch
            && batch.push(i, sub, n, v)
        {
            self.flush(batch, w, loads);
        }
        sub.area
    }

    /// One chunk, with the widest instruction set allowed.
    pub(crate) fn run(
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
    pub(crate) fn run_body(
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
        let u = fr.depth_dir;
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
            // A block whose bounding sphere (or, on a plane, box) is clear of the sand has no
            // facet to evaluate. On a plane, a block wholly under the surface needs no corner
            // depths for its tests: they are computed only if a facet is evaluated
            // (`depth_ready`).
            let b = start / BLOCK;
            let (centre, radius) = facets.block_sphere[b];
            let side = match self.field {
                None if fr.depth0 - (u[0] * centre[0] + u[1] * centre[1] + u[2] * centre[2])
                    + radius * fr.depth_dir_norm
                    <= 0.0 =>
                {
                    Side::Clear
                }
                None => bounds::side(&facets.block_box[b], fr.depth0, u),
                Some(h) if field::sphere_clear(h, self.motion, centre, radius) => Side::Clear,
                Some(_) => Side::Across,
            };
            if side == Side::Clear {
                start = end;
                continue;
            }
            let under = side == Side::Under && end - start == BLOCK;
            let mut depth_ready = false;
            // The facets with a corner below the surface, as a bit mask (several facets wide;
            // the lanes past the block's end, and the groups clear of the sand, are "above"):
            // only those are visited, in order.
            let mut mask = if under {
                // Placeholders that pass the "below" tests until the depths are computed.
                for dk in depth.iter_mut() {
                    dk.fill(1.0);
                }
                u64::MAX
            } else {
                match self.field {
                    None => plane_depths(
                        cols,
                        (start, end),
                        (fr.depth0, u),
                        Some(&facets.group_box[b * (BLOCK / GROUP)..(b + 1) * (BLOCK / GROUP)]),
                        &mut depth,
                    ),
                    Some(h) => {
                        for (k, dk) in depth.iter_mut().enumerate() {
                            let (x, y, z) = (
                                &cols[3 * k][start..end],
                                &cols[3 * k + 1][start..end],
                                &cols[3 * k + 2][start..end],
                            );
                            for (((d, x), y), z) in dk.iter_mut().zip(x).zip(y).zip(z) {
                                *d = field::depth_at(h, self.motion, [*x, *y, *z]);
                            }
                            for d in dk.iter_mut().skip(end - start) {
                                *d = -1.0;
                            }
                        }
                    }
                }
                depth_ready = true;
                below_mask(&depth)
            };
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
                let mut full_bits = 0u64;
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
                        full_bits |= u64::from(f) << j;
                        cand |= u64::from(f && !t) << j;
                        trailing_area[q] += if f && t { ab[j] } else { 0.0 };
                    }
                }
                submerged_area += sum8(trailing_area);
                mask &= !(full_bits & !cand);
                // A block with many fully submerged facets that may lead goes the dense way;
                // its clipped facets are left to the per-facet loop.
                if cand.count_ones() >= DENSE_MIN
                    && let Some(b) = batch.as_deref_mut()
                    && let Some(nb) = block_cols(&facets.normal_cols, start)
                {
                    if !depth_ready {
                        plane_depths(cols, (start, end), (fr.depth0, u), None, &mut depth);
                        depth_ready = true;
                    }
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
                    mask &= !full_bits;
                }
            }
            if mask != 0 && !depth_ready {
                plane_depths(cols, (start, end), (fr.depth0, u), None, &mut depth);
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

/// The kernel's first, exact test before the law: a face that leads or is edge-on (the law
/// decides which edge-on faces carry stress; the laws' edge-on tolerance is `1e-12` rad, this
/// one is wider so that it passes every face a law may load).
#[inline(always)]
fn may_load(n: [f64; 3], v: [f64; 3]) -> bool {
    const EDGE_ON_EPS: f64 = 1e-11;
    let vn = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
    vn > 0.0 || vn * vn <= EDGE_ON_EPS * EDGE_ON_EPS * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}
