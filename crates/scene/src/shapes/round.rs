//! Round solids of the general world's bodies (`[[body]]`, `shape = "sphere"` or
//! `"capsule"`): solids of revolution about `z` of a polygon inscribed in the half outline, so
//! that every corner lies on the true surface (areas and volumes converge at second order in
//! `segments`, as the stepper's round shapes).

use sandhopper_rft::mesh::TriMesh;

use super::builder::Builder;
use super::profile::revolve;

/// Half outline `(r, z)` of a capsule: two quarter circles of radius `r` joined by the straight
/// side of length `length_m`, counter-clockwise from the bottom pole (`length_m = 0`: a sphere).
fn outline(radius_m: f64, length_m: f64, segments: usize) -> Vec<[f64; 2]> {
    // Corners per quarter circle: a quarter of the sectors around the axis, at least 2.
    let q = (segments / 4).max(2);
    let h = 0.5 * length_m;
    let mut p = Vec::with_capacity(2 * q + 2);
    for k in 0..=q {
        let a = -0.5 * std::f64::consts::PI + 0.5 * std::f64::consts::PI * k as f64 / q as f64;
        p.push([radius_m * a.cos(), radius_m * a.sin() - h]);
    }
    for k in 0..=q {
        let a = 0.5 * std::f64::consts::PI * k as f64 / q as f64;
        let c = [radius_m * a.cos(), radius_m * a.sin() + h];
        if length_m > 0.0 || k > 0 {
            p.push(c);
        }
    }
    // Corners on the axis are exactly on it.
    if let Some(first) = p.first_mut() {
        first[0] = 0.0;
    }
    if let Some(last) = p.last_mut() {
        last[0] = 0.0;
    }
    p
}

/// A sphere of radius `radius_m` centred at the origin, `segments` sectors around `z`.
pub fn sphere_mesh(radius_m: f64, segments: usize) -> TriMesh {
    capsule_mesh(radius_m, 0.0, segments)
}

/// A capsule of axis `z` centred at the origin: a cylinder of radius `radius_m` and length
/// `length_m` with a hemisphere on each end (total length `length_m + 2 radius_m`).
pub fn capsule_mesh(radius_m: f64, length_m: f64, segments: usize) -> TriMesh {
    let mut b = Builder::default();
    revolve(&mut b, &outline(radius_m, length_m, segments), segments);
    b.finish_centred()
}

/// A cylinder of axis `z` centred at the origin, radius `radius_m`, length `length_m` (a URDF
/// `<cylinder>`), `segments` sectors around `z`.
pub fn cylinder_mesh(radius_m: f64, length_m: f64, segments: usize) -> TriMesh {
    let h = 0.5 * length_m;
    let mut b = Builder::default();
    revolve(
        &mut b,
        &[[0.0, -h], [radius_m, -h], [radius_m, h], [0.0, h]],
        segments,
    );
    b.finish_centred()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::mesh_io::mass_properties;
    use std::f64::consts::PI;

    /// The inscribed sphere's volume approaches `4/3 pi r^3` at second order in `segments`:
    /// the error falls about fourfold when `segments` doubles.
    #[test]
    fn the_sphere_converges_to_its_volume() {
        let want = 4.0 / 3.0 * PI;
        let err = |n| {
            let m = sphere_mesh(1.0, n);
            (mass_properties(&m, 1.0).unwrap().volume_m3 - want).abs() / want
        };
        let (e32, e64) = (err(32), err(64));
        assert!(e64 < 0.01, "{e64}");
        assert!((e32 / e64 - 4.0).abs() < 0.5, "ratio {}", e32 / e64);
    }

    /// The cylinder's volume is its inscribed prism's, `segments/2 sin(2 pi/segments) r^2 L`,
    /// to round-off; centred at the origin.
    #[test]
    fn the_cylinder_is_its_inscribed_prism() {
        let (r, l, n) = (0.3, 0.8, 48);
        let mp = mass_properties(&cylinder_mesh(r, l, n), 1.0).unwrap();
        let want = 0.5 * n as f64 * (2.0 * PI / n as f64).sin() * r * r * l;
        assert!(
            (mp.volume_m3 - want).abs() < 1e-12 * want,
            "{} {want}",
            mp.volume_m3
        );
        assert!(mp.center_of_mass_m.iter().all(|c| c.abs() < 1e-12));
    }

    /// A capsule is a cylinder and a sphere: `pi r^2 L + 4/3 pi r^3`, centred at the origin.
    #[test]
    fn the_capsule_is_a_cylinder_and_a_sphere() {
        let (r, l) = (0.5, 2.0);
        let m = capsule_mesh(r, l, 128);
        let mp = mass_properties(&m, 1.0).unwrap();
        let want = PI * r * r * l + 4.0 / 3.0 * PI * r * r * r;
        assert!(
            (mp.volume_m3 - want).abs() / want < 2e-3,
            "{}",
            mp.volume_m3
        );
        assert!(mp.center_of_mass_m.iter().all(|c| c.abs() < 1e-12));
        let (lo, hi) = m.bounding_box();
        assert!((hi[2] - lo[2] - (l + 2.0 * r)).abs() < 1e-12);
    }
}
