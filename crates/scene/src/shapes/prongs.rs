//! A plate with a grid of square prongs under it, as one closed surface: the plate's bottom
//! face leaves out the prongs' footprints and the prongs' walls start at their edges, so no
//! facet lies inside the solid.

use super::builder::Builder;

/// Sizes of a pronged plate, m.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Prongs {
    /// Plate extent along `x`, `y`, and its thickness.
    pub plate_m: [f64; 3],
    /// Prongs along `x` and `y`.
    pub count: [usize; 2],
    /// Side of a prong's square section.
    pub width_m: f64,
    /// Length of a prong's square part below the plate.
    pub length_m: f64,
    /// Height of the square pyramid at a prong's end (0: flat end).
    pub tip_m: f64,
}

/// Grid lines along one axis: the plate's ends and each prong's two sides, ascending.
fn lines(extent: f64, count: usize, width: f64) -> (Vec<f64>, Vec<[usize; 2]>) {
    let mut xs = vec![-0.5 * extent];
    let mut feet = Vec::with_capacity(count);
    for i in 0..count {
        let c = -0.5 * extent + extent * (i as f64 + 0.5) / count as f64;
        xs.push(c - 0.5 * width);
        xs.push(c + 0.5 * width);
        feet.push([2 * i + 1, 2 * i + 2]);
    }
    xs.push(0.5 * extent);
    (xs, feet)
}

impl Prongs {
    /// The triangles [`build`] makes: a quad per top cell and per bottom cell off the prongs'
    /// feet (the grid of [`lines`] has `2 c + 1` cells along an axis with `c` prongs), four per
    /// side strip cell, four walls per prong and its end (a quad, or a fan of four).
    pub(crate) fn facet_count(&self) -> u64 {
        let [cx, cy] = self.count.map(|c| c as u64);
        let cells = (2 * cx + 1) * (2 * cy + 1);
        let prongs = cx * cy;
        let quads = 2 * cells - prongs + 2 * (2 * cy + 1) + 2 * (2 * cx + 1) + 4 * prongs;
        if self.tip_m > 0.0 {
            2 * quads + 4 * prongs
        } else {
            2 * (quads + prongs)
        }
    }
}

pub(crate) fn build(b: &mut Builder, p: &Prongs) {
    let [h, w, t] = p.plate_m;
    let (xs, fx) = lines(h, p.count[0], p.width_m);
    let (ys, fy) = lines(w, p.count[1], p.width_m);
    let (zt, zb) = (0.5 * t, -0.5 * t);
    let foot = |i: usize, j: usize| fx.iter().any(|f| f[0] == i) && fy.iter().any(|f| f[0] == j);
    for i in 0..xs.len() - 1 {
        for j in 0..ys.len() - 1 {
            let (x0, x1, y0, y1) = (xs[i], xs[i + 1], ys[j], ys[j + 1]);
            b.quad_at([[x0, y0, zt], [x1, y0, zt], [x1, y1, zt], [x0, y1, zt]]);
            if !foot(i, j) {
                b.quad_at([[x0, y0, zb], [x0, y1, zb], [x1, y1, zb], [x1, y0, zb]]);
            }
        }
    }
    let (xl, xh) = (xs[0], xs[xs.len() - 1]);
    for j in 0..ys.len() - 1 {
        let (y0, y1) = (ys[j], ys[j + 1]);
        b.quad_at([[xl, y0, zb], [xl, y0, zt], [xl, y1, zt], [xl, y1, zb]]);
        b.quad_at([[xh, y0, zb], [xh, y1, zb], [xh, y1, zt], [xh, y0, zt]]);
    }
    let (yl, yh) = (ys[0], ys[ys.len() - 1]);
    for i in 0..xs.len() - 1 {
        let (x0, x1) = (xs[i], xs[i + 1]);
        b.quad_at([[x0, yl, zb], [x1, yl, zb], [x1, yl, zt], [x0, yl, zt]]);
        b.quad_at([[x0, yh, zb], [x0, yh, zt], [x1, yh, zt], [x1, yh, zb]]);
    }
    let zp = zb - p.length_m;
    for f in &fx {
        for g in &fy {
            let (xa, xb, ya, yb) = (xs[f[0]], xs[f[1]], ys[g[0]], ys[g[1]]);
            b.quad_at([[xa, ya, zp], [xa, ya, zb], [xa, yb, zb], [xa, yb, zp]]);
            b.quad_at([[xb, ya, zp], [xb, yb, zp], [xb, yb, zb], [xb, ya, zb]]);
            b.quad_at([[xa, ya, zp], [xb, ya, zp], [xb, ya, zb], [xa, ya, zb]]);
            b.quad_at([[xa, yb, zp], [xa, yb, zb], [xb, yb, zb], [xb, yb, zp]]);
            // The end, wound to face -z: flat, or a fan to the pyramid's apex below it.
            let end = [[xa, ya, zp], [xa, yb, zp], [xb, yb, zp], [xb, ya, zp]];
            if p.tip_m > 0.0 {
                let apex = b.vertex([0.5 * (xa + xb), 0.5 * (ya + yb), zp - p.tip_m]);
                let q = end.map(|v| b.vertex(v));
                for k in 0..4 {
                    b.triangle(q[k], q[(k + 1) % 4], apex);
                }
            } else {
                b.quad_at(end);
            }
        }
    }
}
