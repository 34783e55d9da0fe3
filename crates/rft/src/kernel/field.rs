//! Depths under a heightfield: corner depths from the bilinear surface at the corners' world
//! positions (the facet is then clipped linearly between them), and the tests that let the
//! loop skip what is clear of the sand.

use crate::body::BodyMotion;
use crate::terrain::Heightfield;

/// `R p + t`: a body point in the world.
#[inline(always)]
pub(crate) fn world_point(m: &BodyMotion, p: [f64; 3]) -> [f64; 3] {
    let r = &m.rotation;
    let t = m.translation_m;
    [
        r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2] + t[0],
        r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2] + t[1],
        r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + t[2],
    ]
}

/// Vertical depth of the body point `p` below the heightfield, m.
#[inline(always)]
pub(crate) fn depth_at(hf: &Heightfield, m: &BodyMotion, p: [f64; 3]) -> f64 {
    let w = world_point(m, p);
    hf.height_m(w[0], w[1]) - w[2]
}

/// Whether a body-frame sphere is clear of the sand: its lowest point is above the highest
/// node under its horizontal box.
#[inline(always)]
pub(crate) fn sphere_clear(hf: &Heightfield, m: &BodyMotion, centre: [f64; 3], r: f64) -> bool {
    let c = world_point(m, centre);
    hf.max_over([c[0] - r, c[1] - r], [c[0] + r, c[1] + r]) - (c[2] - r) <= 0.0
}

/// The deepest of the vertices `range` of the coordinate arrays (minus infinity without any).
pub(crate) fn deepest(
    hf: &Heightfield,
    m: &BodyMotion,
    cols: &[Vec<f64>; 3],
    range: std::ops::Range<usize>,
) -> f64 {
    range
        .map(|i| depth_at(hf, m, [cols[0][i], cols[1][i], cols[2][i]]))
        .fold(f64::NEG_INFINITY, |a, b| if b > a { b } else { a })
}
