//! Solids from a plane polygon: extruded along `y` (prisms: cylinder sideways, wedge, C-shell,
//! ribbed plate) or revolved about `z` (disk, cone, cup).
//!
//! A profile is a simple polygon, counter-clockwise in its plane's coordinates (`(x, z)` for an
//! extrusion, `(r, z)` with `r >= 0` for a revolution). Then the outward normal of an edge with
//! direction `(du, dz)` is `(dz, -du)`, and every quad below is wound so that its normal
//! `(b - a) x (c - a)` points out of the solid (the tests check the signed volume).

use super::builder::Builder;

/// A polygon without repeated or collinear consecutive corners (a collinear corner would leave
/// a T-junction between a wall and the triangulated cap).
pub(crate) fn simplify(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for q in points {
        if p.last() != Some(q) {
            p.push(*q);
        }
    }
    while p.len() > 1 && p.first() == p.last() {
        p.pop();
    }
    loop {
        let n = p.len();
        if n < 3 {
            return p;
        }
        let drop = (0..n).find(|&i| {
            let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
            cross2(a, b, c) == 0.0
        });
        match drop {
            Some(i) => {
                p.remove(i);
            }
            None => return p,
        }
    }
}

/// `(b - a) x (c - a)`, twice the signed area of the triangle.
fn cross2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Triangles of a simple counter-clockwise polygon by ear clipping (indices into `p`,
/// counter-clockwise). `O(n^2)`, for the few hundred corners of a profile.
pub(crate) fn triangulate(p: &[[f64; 2]]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..p.len()).collect();
    let mut out = Vec::with_capacity(p.len().saturating_sub(2));
    while idx.len() > 3 {
        let n = idx.len();
        let ear = (0..n).find(|&k| {
            let (i0, i1, i2) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            let (a, b, c) = (p[i0], p[i1], p[i2]);
            cross2(a, b, c) > 0.0
                && idx
                    .iter()
                    .filter(|&&j| j != i0 && j != i1 && j != i2)
                    .all(|&j| !inside_or_on(p[j], a, b, c))
        });
        // A simple polygon always has an ear; without one (round-off on a nearly degenerate
        // profile) the flattest corner is cut.
        let k = ear.unwrap_or(0);
        out.push([idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]]);
        idx.remove(k);
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

fn inside_or_on(q: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    cross2(a, b, q) >= 0.0 && cross2(b, c, q) >= 0.0 && cross2(c, a, q) >= 0.0
}

/// The prism of the counter-clockwise `(x, z)` polygon `p` between `y = -width/2` and
/// `y = width/2`, its walls split into `layers` along `y`; caps triangulated.
pub(crate) fn extrude(b: &mut Builder, p: &[[f64; 2]], width_m: f64, layers: usize) {
    let layers = layers.max(1);
    let ys: Vec<f64> = (0..=layers)
        .map(|k| -0.5 * width_m + width_m * k as f64 / layers as f64)
        .collect();
    let n = p.len();
    let at = |q: [f64; 2], y: f64| [q[0], y, q[1]];
    for i in 0..n {
        let (q0, q1) = (p[i], p[(i + 1) % n]);
        for k in 0..layers {
            let (y0, y1) = (ys[k], ys[k + 1]);
            // a, d, c, b of the edge's quad: outward (module docs).
            b.quad_at([at(q0, y0), at(q0, y1), at(q1, y1), at(q1, y0)]);
        }
    }
    let tris = triangulate(p);
    let (y0, y1) = (ys[0], ys[layers]);
    for t in &tris {
        // -y cap: the polygon's own order faces -y; +y cap reversed.
        let [a, c, d] = t.map(|i| b.vertex(at(p[i], y0)));
        b.triangle(a, c, d);
        let [a, c, d] = t.map(|i| b.vertex(at(p[i], y1)));
        b.triangle(a, d, c);
    }
}

/// The solid of revolution of the counter-clockwise `(r, z)` polygon `p` (`r >= 0`; corners at
/// `r = 0` lie on the axis) about `z`, in `segments` sectors.
pub(crate) fn revolve(b: &mut Builder, p: &[[f64; 2]], segments: usize) {
    let segments = segments.max(3);
    let (sin, cos): (Vec<f64>, Vec<f64>) = (0..segments)
        .map(|j| (std::f64::consts::TAU * j as f64 / segments as f64).sin_cos())
        .unzip();
    let at = |q: [f64; 2], j: usize| {
        if q[0] == 0.0 {
            [0.0, 0.0, q[1]]
        } else {
            [q[0] * cos[j], q[0] * sin[j], q[1]]
        }
    };
    let n = p.len();
    for i in 0..n {
        let (q0, q1) = (p[i], p[(i + 1) % n]);
        if q0[0] == 0.0 && q1[0] == 0.0 {
            continue; // on the axis: sweeps no surface
        }
        for j in 0..segments {
            let j1 = (j + 1) % segments;
            let [a, bb, c, d] = [at(q0, j), at(q1, j), at(q1, j1), at(q0, j1)].map(|v| b.vertex(v));
            // a, d, c, b: outward (module docs); a quad with a corner on the axis is a triangle.
            b.quad(a, d, c, bb);
        }
    }
}
