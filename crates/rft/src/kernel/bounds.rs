//! Boxes around groups of facets and of vertices (body frame, axis-aligned): on a plane
//! surface they tell, without reading the corners, that a group is clear of the sand or wholly
//! under it, and which groups of vertices can hold the deepest vertex (and the deepest vertex
//! itself, [`lowest_along`]).
//!
//! On a plane the depth of a body point is `depth0 - u . p` (`kernel` module docs), so over a
//! box of centre `c` and half extents `h`, `u . p` lies in `u . c -+ sum_k |u_k| h_k`. The
//! boxes are widened far beyond round-off (as the blocks' spheres are), so that a group the
//! test calls clear has every corner at or above the surface *as the loop computes it*, and
//! a group it calls submerged has every corner strictly below: the loop then does exactly what
//! it would have done corner by corner, and the results keep their bits.

/// Facets per group of the finer test (a block of `BLOCK` facets has `BLOCK / GROUP` groups).
pub(crate) const GROUP: usize = 8;
/// Vertices per group of the deepest-vertex search.
pub(crate) const VERTEX_GROUP: usize = 64;

/// An axis-aligned box, body frame, m: centre and (widened) half extents.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BodyBox {
    pub(crate) centre: [f64; 3],
    pub(crate) half: [f64; 3],
}

impl BodyBox {
    /// The box around `points`, widened by `1e-9 (|c| + |h|)` (and `1e-300`); no points: a
    /// point box at the origin (callers never test a group without real facets for more than
    /// skipping it).
    pub(crate) fn around(points: impl Iterator<Item = [f64; 3]>) -> BodyBox {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if lo[0] > hi[0] {
            return BodyBox {
                centre: [0.0; 3],
                half: [1e-300; 3],
            };
        }
        let centre = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let half = [0, 1, 2].map(|k| (hi[k] - centre[k]).max(centre[k] - lo[k]));
        let size = crate::vec3::norm(centre) + crate::vec3::norm(half);
        BodyBox {
            centre,
            half: half.map(|h| h + 1e-9 * size + 1e-300),
        }
    }

    /// `(lowest, highest)` of `u . p` over the box.
    #[inline(always)]
    pub(crate) fn span_along(&self, u: [f64; 3]) -> (f64, f64) {
        let (c, h) = (self.centre, self.half);
        let mid = u[0] * c[0] + u[1] * c[1] + u[2] * c[2];
        let ext = u[0].abs() * h[0] + u[1].abs() * h[1] + u[2].abs() * h[2];
        (mid - ext, mid + ext)
    }
}

/// Where a box is against the plane surface `depth = depth0 - u . p`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// Every point at or above the surface.
    Clear,
    /// Every point strictly below it.
    Under,
    /// Either (or the pose is not finite).
    Across,
}

/// Which side of the plane surface the box is on.
#[inline(always)]
pub(crate) fn side(b: &BodyBox, depth0: f64, u: [f64; 3]) -> Side {
    let (lo, hi) = b.span_along(u);
    if depth0 - lo <= 0.0 {
        Side::Clear
    } else if depth0 - hi > 0.0 {
        Side::Under
    } else {
        Side::Across
    }
}

/// The smallest highest `u . p` over the boxes: the lowest vertex is at most this high, so only
/// the groups whose lowest `u . p` is not above it can hold it (plus infinity without boxes).
pub(crate) fn lowest_bound(boxes: &[BodyBox], u: [f64; 3]) -> f64 {
    let mut best_hi = f64::INFINITY;
    for b in boxes {
        let (_, hi) = b.span_along(u);
        best_hi = if hi < best_hi { hi } else { best_hi };
    }
    best_hi
}

/// `min over vertices of up . p` (plus infinity without vertices), over the coordinate arrays,
/// with four independent running minima so that the loop is not one long dependency chain and
/// runs several vertices wide. The minimum does not depend on the order, so this is exact and
/// deterministic.
pub(crate) fn lowest_along(
    cols: &[Vec<f64>; 3],
    range: std::ops::Range<usize>,
    up: [f64; 3],
) -> f64 {
    pub(crate) const W: usize = 4;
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

/// `min of u . p` over the vertices of the groups `groups` (plus infinity without any) that can
/// hold the lowest vertex (`bound`: [`lowest_bound`]), the other groups unread. Over all the
/// groups (in any split) it is the same value as [`lowest_along`] over all the
/// vertices: the minimum does not depend on the order in which it is taken.
pub(crate) fn lowest_vertex(
    cols: &[Vec<f64>; 3],
    boxes: &[BodyBox],
    u: [f64; 3],
    bound: f64,
    groups: std::ops::Range<usize>,
) -> f64 {
    let nv = cols[0].len();
    let mut m = f64::INFINITY;
    for g in groups {
        let (lo, _) = boxes[g].span_along(u);
        if lo > bound {
            continue;
        }
        let range = g * VERTEX_GROUP..((g + 1) * VERTEX_GROUP).min(nv);
        let x = lowest_along(cols, range, u);
        m = if x < m { x } else { m };
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift) of numbers in `[-1, 1)`.
    fn numbers(mut s: u64) -> impl FnMut() -> f64 {
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The verdicts agree with the depths the loop computes corner by corner, also for points
    /// on the surface (a plane through a corner) and far from the origin.
    #[test]
    fn side_agrees_with_every_point() {
        let mut r = numbers(7);
        let (mut clear, mut under) = (0, 0);
        for case in 0..20_000 {
            let scale = [1e-3, 1.0, 1e3][case % 3];
            let off = [r() * scale * 10.0, r() * scale * 10.0, r() * scale * 10.0];
            let pts: Vec<[f64; 3]> = (0..8)
                .map(|_| [0, 1, 2].map(|k| off[k] + r() * scale))
                .collect();
            let u = [r(), r(), r()];
            let b = BodyBox::around(pts.iter().copied());
            let at = |p: &[f64; 3]| u[0] * p[0] + u[1] * p[1] + u[2] * p[2];
            // The surface through a random point of the cloud, or slightly off it.
            let depth0 = at(&pts[case % 8]) + r() * scale * [0.0, 1e-12, 4.0][case % 3];
            let depths: Vec<f64> = pts.iter().map(|p| depth0 - at(p)).collect();
            match side(&b, depth0, u) {
                Side::Clear => {
                    clear += 1;
                    assert!(depths.iter().all(|d| *d <= 0.0), "{depths:?}");
                }
                Side::Under => {
                    under += 1;
                    assert!(depths.iter().all(|d| *d > 0.0), "{depths:?}");
                }
                Side::Across => {}
            }
        }
        assert!(clear > 500 && under > 500, "{clear} {under}");
    }

    /// The pruned search gives the minimum of the full one, bit for bit.
    #[test]
    fn lowest_vertex_is_the_full_minimum() {
        let mut r = numbers(11);
        for n in [0usize, 1, 63, 64, 65, 1000, 5000] {
            let pts: Vec<[f64; 3]> = (0..n)
                .map(|i| [i as f64 * 1e-3 + r() * 1e-4, r() * 0.05, r() * 0.002])
                .collect();
            let cols = [0, 1, 2].map(|k| pts.iter().map(|p| p[k]).collect::<Vec<f64>>());
            let boxes: Vec<BodyBox> = pts
                .chunks(VERTEX_GROUP)
                .map(|c| BodyBox::around(c.iter().copied()))
                .collect();
            for _ in 0..50 {
                let u = [r(), r(), r()];
                let full = lowest_along(&cols, 0..n, u);
                let bound = lowest_bound(&boxes, u);
                let g = boxes.len();
                let whole = lowest_vertex(&cols, &boxes, u, bound, 0..g);
                let a = lowest_vertex(&cols, &boxes, u, bound, 0..g / 3);
                let b = lowest_vertex(&cols, &boxes, u, bound, g / 3..g);
                assert_eq!(whole.to_bits(), full.to_bits());
                assert_eq!(if a < b { a } else { b }.to_bits(), full.to_bits());
            }
        }
    }
}
