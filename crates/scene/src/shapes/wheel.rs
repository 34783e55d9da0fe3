//! The testbed's wheel: a rigid cylinder, its axle along the body's `y`, its centre at the
//! origin, smooth or with grousers (straight ribs across the tread).
//!
//! The rim is a polygon of `segments` sides; each grouser stands on it as a block whose two
//! walls run along radii, `grouser_thickness_m` thick at half its height, its top at
//! `radius_m + grouser_height_m`. The profile is therefore star-shaped about the axle, and each
//! side face is closed by a fan from the axle's point on it. Outward normals (counter-clockwise
//! seen from outside).

use std::f64::consts::PI;

use sandhopper_rft::mesh::TriMesh;

/// What the wheel's mesh is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSpec {
    pub radius_m: f64,
    pub width_m: f64,
    /// Sides of the rim's polygon.
    pub segments: usize,
    pub grousers: usize,
    pub grouser_height_m: f64,
    pub grouser_thickness_m: f64,
}

/// The profile in the body's `x`-`z` plane: `(angle, radius)` pairs, the angle increasing
/// (`x = rho cos a`, `z = rho sin a`).
fn profile(s: &WheelSpec) -> Vec<(f64, f64)> {
    let r = s.radius_m;
    let n = s.segments.max(3);
    let mut pts: Vec<(f64, f64)> = (0..n)
        .map(|k| (2.0 * PI * k as f64 / n as f64, r))
        .collect();
    if s.grousers == 0 || s.grouser_height_m <= 0.0 {
        return pts;
    }
    let top = r + s.grouser_height_m;
    let half = 0.5 * s.grouser_thickness_m / (r + 0.5 * s.grouser_height_m);
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len() + 4 * s.grousers);
    let centres: Vec<f64> = (0..s.grousers)
        .map(|g| 2.0 * PI * (g as f64 + 0.5) / s.grousers as f64)
        .collect();
    let inside = |a: f64| {
        centres.iter().any(|c| {
            let d = (a - c).rem_euclid(2.0 * PI);
            let d = d.min(2.0 * PI - d);
            d <= half * (1.0 + 1e-9)
        })
    };
    pts.retain(|&(a, _)| !inside(a));
    for c in &centres {
        out.push((c - half, r));
        out.push((c - half, top));
        out.push((c + half, top));
        out.push((c + half, r));
    }
    out.extend(pts);
    out.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    // At a block's falling wall (its higher angle) the profile comes back in: top first.
    for c in &centres {
        let hi = c + half;
        if let Some(i) = out.iter().position(|p| p.0 == hi && p.1 == r)
            && out.get(i + 1).is_some_and(|p| p.0 == hi && p.1 == top)
        {
            out.swap(i, i + 1);
        }
    }
    out
}

/// The wheel's closed, outward-oriented mesh.
pub fn wheel_mesh(s: &WheelSpec) -> TriMesh {
    let prof = profile(s);
    let m = prof.len();
    let hw = 0.5 * s.width_m;
    let mut v: Vec<[f64; 3]> = Vec::with_capacity(2 * m + 2);
    for &(a, rho) in &prof {
        v.push([rho * a.cos(), hw, rho * a.sin()]);
    }
    for &(a, rho) in &prof {
        v.push([rho * a.cos(), -hw, rho * a.sin()]);
    }
    let cp = (2 * m) as u32;
    let cm = cp + 1;
    v.push([0.0, hw, 0.0]);
    v.push([0.0, -hw, 0.0]);
    let mut t: Vec<[u32; 3]> = Vec::with_capacity(4 * m);
    for i in 0..m {
        let j = (i + 1) % m;
        let (a, b) = (i as u32, j as u32);
        let (a2, b2) = ((i + m) as u32, (j + m) as u32);
        // The profile turns from +x towards +z, i.e. clockwise seen from +y; the tread's
        // outward normal is radial.
        t.push([a, b, b2]);
        t.push([a, b2, a2]);
        // Side faces: skip the fan triangles on one radius (a wall), which have no area.
        if (prof[i].0 - prof[j].0).abs() > 0.0 {
            t.push([cp, b, a]);
            t.push([cm, a2, b2]);
        }
    }
    fix_orientation(&v, &mut t);
    // The mesh is closed by construction; `new` checks indices only.
    TriMesh::new(v, t).unwrap_or_else(|_| TriMesh {
        vertices: Vec::new(),
        triangles: Vec::new(),
    })
}

/// Flip every triangle if the signed volume came out negative (a profile ordered the other
/// way round), so that normals point outward.
fn fix_orientation(v: &[[f64; 3]], t: &mut [[u32; 3]]) {
    let vol: f64 = t
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| v[i as usize]);
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum();
    if vol < 0.0 {
        for f in t.iter_mut() {
            f.swap(1, 2);
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn volume(m: &TriMesh) -> f64 {
        m.triangles
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| m.vertices[i as usize]);
                (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0]))
                    / 6.0
            })
            .sum()
    }

    fn spec(grousers: usize) -> WheelSpec {
        WheelSpec {
            radius_m: 0.0625,
            width_m: 0.06,
            segments: 720,
            grousers,
            grouser_height_m: 0.005,
            grouser_thickness_m: 0.002,
        }
    }

    #[test]
    fn smooth_wheel_volume_is_the_cylinder_s() {
        let m = wheel_mesh(&spec(0));
        let want = PI * 0.0625f64.powi(2) * 0.06;
        // A regular polygon of n sides has area n r^2 sin(2 pi / n) / 2.
        let n = 720.0;
        let poly = n * 0.0625f64.powi(2) * (2.0 * PI / n).sin() / 2.0 * 0.06;
        assert!((volume(&m) - poly).abs() < 1e-12 * want, "{}", volume(&m));
        assert!((poly - want).abs() / want < 2e-5);
    }

    #[test]
    fn grousers_add_their_blocks_volume() {
        let s = spec(24);
        let smooth = volume(&wheel_mesh(&spec(0)));
        let g = volume(&wheel_mesh(&s));
        // Each block: the annular sector between r and r + h of angle 2 half, times the width
        // (the rim under it is the polygon's, within 1e-5 of the circle's).
        let half = 0.5 * s.grouser_thickness_m / (s.radius_m + 0.5 * s.grouser_height_m);
        let top = s.radius_m + s.grouser_height_m;
        let block = half * (top * top - s.radius_m * s.radius_m) * s.width_m;
        let want = 24.0 * block;
        assert!(
            ((g - smooth) - want).abs() < 0.02 * want,
            "{} {}",
            g - smooth,
            want
        );
        // Lowest point: a grouser's top when one points straight down.
        let zmin = wheel_mesh(&s)
            .vertices
            .iter()
            .map(|p| p[2])
            .fold(f64::INFINITY, f64::min);
        assert!(zmin < -s.radius_m && zmin >= -top - 1e-12);
    }

    #[test]
    fn normals_point_outward() {
        for g in [0, 24] {
            assert!(volume(&wheel_mesh(&spec(g))) > 0.0);
        }
    }
}
