//! Helpers on column blocks of the facet loop, always inlined into it (plain 3-vector
//! helpers are in [`crate::vec3`]).

use super::bounds::{self, BodyBox, GROUP, Side};
use super::scratch::BLOCK;

/// The block of facets at `start` of each column, as arrays (the columns are padded to whole
/// blocks, so this is `None` only for a block out of range).
#[inline(always)]
pub(crate) fn block_cols<T, const K: usize>(
    cols: &[Vec<T>; K],
    start: usize,
) -> Option<[&[T; BLOCK]; K]> {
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
pub(crate) fn sum8(p: [f64; 8]) -> f64 {
    ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]))
}

/// Corner depths `depth0 - u . p` of the block `start..end` (a plane surface), several facets
/// wide; the lanes past `end` are "above" (`-1`). With `groups` (the block's group boxes), a
/// group clear of the sand is not read: its lanes are "above" too (the box is widened beyond
/// round-off, so that is what its corners would give).
#[inline(always)]
pub(crate) fn plane_depths(
    cols: &[Vec<f64>; 9],
    (start, end): (usize, usize),
    (depth0, u): (f64, [f64; 3]),
    groups: Option<&[BodyBox]>,
    depth: &mut [[f64; BLOCK]; 3],
) {
    let n = end - start;
    for g in 0..BLOCK / GROUP {
        let lanes = g * GROUP..(g + 1) * GROUP;
        let clear =
            g * GROUP >= n || groups.is_some_and(|b| bounds::side(&b[g], depth0, u) == Side::Clear);
        for (k, dk) in depth.iter_mut().enumerate() {
            let dg = &mut dk[lanes.clone()];
            if clear {
                dg.fill(-1.0);
                continue;
            }
            let s = start + g * GROUP;
            let (x, y, z) = (
                &cols[3 * k][s..s + GROUP],
                &cols[3 * k + 1][s..s + GROUP],
                &cols[3 * k + 2][s..s + GROUP],
            );
            for (((d, x), y), z) in dg.iter_mut().zip(x).zip(y).zip(z) {
                *d = depth0 - (u[0] * x + u[1] * y + u[2] * z);
            }
        }
    }
    for dk in depth.iter_mut() {
        for d in dk.iter_mut().skip(n) {
            *d = -1.0;
        }
    }
}

/// The lanes of a block's corner depths with a corner below the surface, as a bit mask.
#[inline(always)]
pub(crate) fn below_mask(depth: &[[f64; BLOCK]; 3]) -> u64 {
    let mut mask = 0u64;
    for (j, ((a, b), c)) in depth[0].iter().zip(&depth[1]).zip(&depth[2]).enumerate() {
        mask |= u64::from(*a > 0.0 || *b > 0.0 || *c > 0.0) << j;
    }
    mask
}
