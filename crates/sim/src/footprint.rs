//! The stepper's footprint: the area of its shadow on the horizontal plane of the hopper frame
//! (`z` along the hopper axis, vertical under the paper's guide), with the stepper mounted as
//! the run mounts it, tilted by the slope (`attack = 90 deg - stepper.slope_deg` about `y`).
//!
//! This is the ground the foot covers where it meets the sand, seen from above: for the
//! paper's plate (`height_m` along `x`, `width_m` along `y`, `thickness_m` along `z`) it is
//! `w (h sin(phi) + t cos(phi))` (`w h` at `phi = 90 deg`, 36.2 cm^2 at 45 deg); for a disk
//! at 90 deg `pi r^2` (the polygon's `n r^2 sin(2 pi / n) / 2`). At `slope_deg = 90` it is the
//! foot's own plan (its outline seen along its own axis). Overlaps count once: it is the area of
//! the union of the facets' projections, not the sum (a ribbed plate at 90 deg covers `w h`,
//! however deep its ribs).
//!
//! Computed exactly (to rounding) by slabs: between two consecutive event abscissae (every
//! projected vertex, and every crossing of two projected edges) the union's extent in `y` is a
//! linear function of `x`, so its value at the slab's middle times the slab's width is the
//! slab's area.

use crate::SimError;
use crate::world::stepper_own_mesh;
use rapier3d_f64::glamx::{DQuat, DVec3};
use sandhopper_rft::mesh::TriMesh;
use sandhopper_scene::scene::LoadedScene;

/// The footprint of a scene's stepper, m^2: its mesh in the hopper frame at the scene's slope
/// (as [`crate::world::build`] mounts it), projected along `z` (see the module).
pub fn stepper_footprint_area_m2(ls: &LoadedScene) -> Result<f64, SimError> {
    let (mut mesh, _, _) = stepper_own_mesh(ls)?;
    let attack_rad = (90.0 - ls.scene.stepper.slope_deg).to_radians();
    let r = DQuat::from_rotation_y(attack_rad);
    for p in &mut mesh.vertices {
        let q = r * DVec3::new(p[0], p[1], p[2]);
        *p = [q.x, q.y, q.z];
    }
    Ok(projected_area_m2(&mesh))
}

/// The area of the union of the projections of `mesh`'s facets on the `x`-`y` plane, m^2.
pub fn projected_area_m2(mesh: &TriMesh) -> f64 {
    let v = &mesh.vertices;
    // The projected triangles with an area (facets seen edge-on add nothing).
    let tris: Vec<[[f64; 2]; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| [v[i as usize][0], v[i as usize][1]]))
        .filter(|[a, b, c]| {
            let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            cross != 0.0
        })
        .collect();
    if tris.is_empty() {
        return 0.0;
    }
    let mut events = crossings(&tris);
    events.extend(tris.iter().flatten().map(|p| p[0]));
    events.sort_by(f64::total_cmp);
    events.dedup();

    // Triangles by their smallest x, added to the active set as the slabs pass them.
    let span = |t: &[[f64; 2]; 3]| {
        let lo = t[0][0].min(t[1][0]).min(t[2][0]);
        let hi = t[0][0].max(t[1][0]).max(t[2][0]);
        (lo, hi)
    };
    let mut order: Vec<usize> = (0..tris.len()).collect();
    order.sort_by(|&a, &b| span(&tris[a]).0.total_cmp(&span(&tris[b]).0));
    let mut next = 0;
    let mut active: Vec<usize> = Vec::new();
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    let mut area = 0.0;
    for w in events.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        let xm = 0.5 * (x0 + x1);
        if xm <= x0 || xm >= x1 {
            continue;
        }
        while next < order.len() && span(&tris[order[next]]).0 < xm {
            active.push(order[next]);
            next += 1;
        }
        active.retain(|&k| span(&tris[k]).1 > xm);
        intervals.clear();
        for &k in &active {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            let t = &tris[k];
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                if (a[0] < xm) != (b[0] < xm) {
                    let y = a[1] + (b[1] - a[1]) * (xm - a[0]) / (b[0] - a[0]);
                    lo = lo.min(y);
                    hi = hi.max(y);
                }
            }
            if lo < hi {
                intervals.push((lo, hi));
            }
        }
        intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut covered = 0.0;
        let mut cur: Option<(f64, f64)> = None;
        for &(lo, hi) in &intervals {
            cur = match cur {
                Some((c0, c1)) if lo <= c1 => Some((c0, c1.max(hi))),
                Some((c0, c1)) => {
                    covered += c1 - c0;
                    Some((lo, hi))
                }
                None => Some((lo, hi)),
            };
        }
        if let Some((c0, c1)) = cur {
            covered += c1 - c0;
        }
        area += covered * (x1 - x0);
    }
    area
}

/// The abscissae where two projected edges cross inside both (not at an end).
fn crossings(tris: &[[[f64; 2]; 3]]) -> Vec<f64> {
    // Each edge once per triangle, left end first; edges seen edge-on (same x) cross nothing
    // that the vertices' abscissae do not already mark.
    let mut edges: Vec<([f64; 2], [f64; 2])> = tris
        .iter()
        .flat_map(|t| (0..3).map(move |e| (t[e], t[(e + 1) % 3])))
        .filter(|(a, b)| a[0] != b[0])
        .map(|(a, b)| if a[0] < b[0] { (a, b) } else { (b, a) })
        .collect();
    edges.sort_by(|p, q| p.0[0].total_cmp(&q.0[0]));
    let mut out = Vec::new();
    for (i, &(a, b)) in edges.iter().enumerate() {
        let (ylo, yhi) = (a[1].min(b[1]), a[1].max(b[1]));
        for &(c, d) in &edges[i + 1..] {
            if c[0] >= b[0] {
                break;
            }
            if c[1].max(d[1]) < ylo || c[1].min(d[1]) > yhi {
                continue;
            }
            // a + s (b - a) = c + u (d - c), both parameters strictly inside (0, 1).
            let r = [b[0] - a[0], b[1] - a[1]];
            let q = [d[0] - c[0], d[1] - c[1]];
            let den = r[0] * q[1] - r[1] * q[0];
            if den == 0.0 {
                continue;
            }
            let ac = [c[0] - a[0], c[1] - a[1]];
            let s = (ac[0] * q[1] - ac[1] * q[0]) / den;
            let u = (ac[0] * r[1] - ac[1] * r[0]) / den;
            if s > 0.0 && s < 1.0 && u > 0.0 && u < 1.0 {
                out.push(a[0] + s * r[0]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use sandhopper_scene::scene;
    use std::f64::consts::PI;
    use std::path::PathBuf;

    fn paper(set: &[&str]) -> LoadedScene {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml");
        let o: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        scene::load(&path, &o).unwrap()
    }

    /// The paper's plate tilted by the slope covers `w (h sin(phi) + t cos(phi))`.
    #[test]
    fn plate_covers_its_tilted_box() {
        let (w, h, t) = (0.08, 0.06, 0.004);
        for phi in [90.0_f64, 75.0, 45.0, 20.0] {
            let s = format!("stepper.slope_deg={phi}");
            let a = stepper_footprint_area_m2(&paper(&[&s])).unwrap();
            let p = phi.to_radians();
            let exact = w * (h * p.sin() + t * p.cos());
            assert!((a - exact).abs() < 1e-12 * exact, "{phi}: {a} vs {exact}");
        }
    }

    /// A disk end-on covers its polygon, `n r^2 sin(2 pi / n) / 2`, which goes to `pi r^2` at
    /// second order in the segments.
    #[test]
    fn disk_covers_its_circle() {
        let r = 0.04;
        let mut err = Vec::new();
        for n in [16_u32, 32, 64] {
            let ls = paper(&[
                "stepper.shape=disk",
                "stepper.radius_m=0.04",
                "stepper.thickness_m=0.003",
                &format!("stepper.segments={n}"),
            ]);
            let a = stepper_footprint_area_m2(&ls).unwrap();
            let nf = f64::from(n);
            let polygon = 0.5 * nf * r * r * (2.0 * PI / nf).sin();
            assert!(
                (a - polygon).abs() < 1e-12 * polygon,
                "{n}: {a} vs {polygon}"
            );
            err.push(PI * r * r - a);
        }
        for k in 1..err.len() {
            let order = (err[k - 1] / err[k]).log2();
            assert!((order - 2.0).abs() < 0.02, "order {order}");
        }
    }

    /// Overlaps count once: ribs under a plate add nothing at 90 deg; at 45 deg the ribbed
    /// plate, a prism along `y` with one connected cross-section, covers its width times the
    /// `x` extent of its tilted vertices.
    #[test]
    fn ribbed_plate_counts_overlaps_once() {
        let ribs = [
            "stepper.shape=ribbed-plate",
            "stepper.rib_count=4",
            "stepper.rib_height_m=0.01",
            "stepper.rib_thickness_m=0.004",
        ];
        let flat = stepper_footprint_area_m2(&paper(&ribs)).unwrap();
        assert!((flat - 0.08 * 0.06).abs() < 1e-12 * flat, "{flat}");
        let mut tilted = ribs.to_vec();
        tilted.push("stepper.slope_deg=45");
        let ls = paper(&tilted);
        let a = stepper_footprint_area_m2(&ls).unwrap();
        let (m, _, _) = stepper_own_mesh(&ls).unwrap();
        let c = (45.0_f64).to_radians().cos();
        let xs = m.vertices.iter().map(|p| c * (p[0] + p[2]));
        let lo = xs.clone().fold(f64::INFINITY, f64::min);
        let hi = xs.fold(f64::NEG_INFINITY, f64::max);
        let exact = 0.08 * (hi - lo);
        assert!((a - exact).abs() < 1e-12 * exact, "{a} vs {exact}");
    }
}
