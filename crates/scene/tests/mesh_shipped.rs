//! The shipped meshes against closed forms: the wedge foot's trapezoidal prism and the
//! intruders of `tools/make_meshes.py` (solids of revolution).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::*;
use std::path::{Path, PathBuf};

use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::{cross, dot, sub};
use sandhopper_scene::mesh_io::*;

// ----- the shipped wedge foot -------------------------------------------------------------------

/// Closed-form geometry of the trapezoidal prism: width w (x), length L (y), heel h1 at
/// y' = 0 tapering to toe h2 at y' = L, flat bottom z' = 0. Returns (V, centroid y', z',
/// central second moments Cxx, Cyy, Czz, Cyz) from one-dimensional integrals of h(y').
fn wedge_closed_form() -> (f64, f64, f64, [f64; 4]) {
    let (w, l, h1, h2): (f64, f64, f64, f64) = (0.08, 0.06, 0.012, 0.002);
    let s = (h2 - h1) / l; // h(y) = h1 + s y
    let v = w * l * (h1 + h2) / 2.0;
    let int_y = w * (h1 * l * l / 2.0 + s * l.powi(3) / 3.0); // int y dV
    let int_yy = w * (h1 * l.powi(3) / 3.0 + s * l.powi(4) / 4.0);
    let int_z = w * (h2.powi(3) - h1.powi(3)) / (3.0 * s) / 2.0; // int h^2/2 dy
    let int_zz = w * (h2.powi(4) - h1.powi(4)) / (4.0 * s) / 3.0; // int h^3/3 dy
    let int_yz = w / 2.0
        * (h1 * h1 * l * l / 2.0 + 2.0 * h1 * s * l.powi(3) / 3.0 + s * s * l.powi(4) / 4.0);
    let (yc, zc) = (int_y / v, int_z / v);
    let cxx = v * w * w / 12.0;
    let cyy = int_yy - v * yc * yc;
    let czz = int_zz - v * zc * zc;
    let cyz = int_yz - v * yc * zc;
    (v, yc, zc, [cxx, cyy, czz, cyz])
}

fn check_wedge_mass(m: &TriMesh, rel: f64, abs_com: f64) {
    let (v, _, _, [cxx, cyy, czz, cyz]) = wedge_closed_form();
    let mass = 0.3;
    let rho = mass / v;
    let p = mass_properties_for_mass(m, mass).unwrap();
    assert!(close(p.volume_m3, v, rel), "volume {}", p.volume_m3);
    assert!(
        p.center_of_mass_m.iter().all(|c| c.abs() < abs_com),
        "{:?}",
        p.center_of_mass_m
    );
    let i = p.inertia_about_com_kg_m2;
    assert!(close(i[0][0], rho * (cyy + czz), rel));
    assert!(close(i[1][1], rho * (czz + cxx), rel));
    assert!(close(i[2][2], rho * (cxx + cyy), rel));
    assert!(close(i[1][2], -rho * cyz, rel) && close(i[2][1], -rho * cyz, rel));
    assert!(i[0][1].abs() < rel * i[0][0] && i[0][2].abs() < rel * i[0][0]);
}

#[test]
fn wedge_foot_generator_matches_closed_form() {
    let m = wedge_foot_mesh();
    assert_eq!(m.triangles.len(), 304);
    assert_eq!(m.vertices.len(), 154);
    check_wedge_mass(&m, 1e-12, 1e-15);
    let (_, yc, zc, _) = wedge_closed_form();
    let (lo, hi) = m.bounding_box();
    let want_lo = [-0.04, -yc, -zc];
    let want_hi = [0.04, 0.06 - yc, 0.012 - zc];
    for k in 0..3 {
        assert!((lo[k] - want_lo[k]).abs() < 1e-15 && (hi[k] - want_hi[k]).abs() < 1e-15);
    }
    // convex and centred on its centroid: every outward normal points away from the origin
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        let cen = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        assert!(dot(cross(sub(b, a), sub(c, a)), cen) > 0.0);
    }
}

/// `scenes/meshes/wedge_foot.stl` is `write_binary_stl(wedge_foot_mesh())`, byte for byte.
/// Regenerate with `SANDHOPPER_WRITE_MESHES=1 cargo test -p sandhopper-sim --test mesh_io`.
#[test]
fn shipped_wedge_foot_is_the_generated_one() {
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("wedge_foot.stl");
    write_binary_stl(&fresh, &wedge_foot_mesh()).unwrap();
    let shipped = shipped_wedge_foot();
    if std::env::var_os("SANDHOPPER_WRITE_MESHES").is_some() {
        std::fs::copy(&fresh, &shipped).unwrap();
    }
    assert_eq!(
        std::fs::read(&fresh).unwrap(),
        std::fs::read(&shipped).unwrap(),
        "{} differs from wedge_foot_mesh()",
        shipped.display()
    );
    let m = load_mesh(&shipped, &strict()).unwrap();
    assert_eq!((m.facet_count, m.vertex_count), (304, 154));
    assert!(m.notes.is_empty() && m.warnings.is_empty(), "{m:?}");
    assert_eq!(std::fs::metadata(&shipped).unwrap().len(), 84 + 50 * 304);
    let (lo, hi) = m.bounding_box_m;
    for (k, s) in [0.08, 0.06, 0.012].into_iter().enumerate() {
        assert!((hi[k] - lo[k] - s).abs() < 1e-8);
    }
    // f32 coordinates: relative 1e-6, centroid within 10 nm of the origin
    check_wedge_mass(&m.mesh, 1e-6, 1e-8);
}

// ----- the shipped intruder meshes (tools/make_meshes.py) ----------------------------------------

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/meshes")
        .join(name)
}

/// Volume of the regular-polygon body of revolution of `profile` in `n` steps: the round
/// body's (a frustum per profile segment) times `n sin(2 pi / n) / (2 pi)`.
fn revolved_volume(profile: &[(f64, f64)], n: usize) -> (f64, f64) {
    let round: f64 = profile
        .windows(2)
        .map(|w| {
            let ((r1, z1), (r2, z2)) = (w[0], w[1]);
            std::f64::consts::PI * (z2 - z1) * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0
        })
        .sum();
    let tau = std::f64::consts::TAU;
    (round, round * n as f64 * (tau / n as f64).sin() / tau)
}

/// The profile of `tools/make_meshes.py`'s ribbed anchor.
fn anchor_profile() -> Vec<(f64, f64)> {
    let (rs, rr) = (0.006, 0.012);
    let mut p = vec![(0.0, 0.0), (rs, 0.015)];
    for k in 0..4 {
        let z0 = 0.015 + 0.005 + k as f64 * 0.015;
        p.extend([
            (rs, z0),
            (rr, z0 + 0.006),
            (rr, z0 + 0.008),
            (rs, z0 + 0.009),
        ]);
    }
    p.extend([(rs, 0.09), (0.0, 0.09)]);
    p
}

/// Each shipped mesh loads strictly (closed, manifold, outward as written: no note, no
/// warning) and has the volume of its polygonal closed form to float32 precision, which is
/// the round body's within the discretisation error `(2 pi / n)^2 / 6`:
/// cone `pi r^2 h / 3`, cylinder `pi r^2 h`, the anchor's frusta.
#[test]
fn shipped_intruder_meshes_are_closed_outward_and_have_their_volume() {
    let cone = [(0.0, 0.0), (0.02, 0.04), (0.0, 0.04)];
    let cylinder = [(0.0, 0.0), (0.015, 0.0), (0.015, 0.06), (0.0, 0.06)];
    let anchor = anchor_profile();
    let pi = std::f64::consts::PI;
    // (file, profile, segments, facets, closed form of the round body or NaN)
    type Case<'a> = (&'a str, &'a [(f64, f64)], usize, usize, f64);
    let cases: [Case; 3] = [
        ("cone.stl", &cone, 64, 128, pi * 0.02 * 0.02 * 0.04 / 3.0),
        (
            "cylinder.stl",
            &cylinder,
            64,
            256,
            pi * 0.015 * 0.015 * 0.06,
        ),
        ("ribbed_anchor.stl", &anchor, 48, 1728, f64::NAN),
    ];
    for (name, profile, n, facets, closed_form) in cases {
        let m = load_mesh(&shipped(name), &strict()).unwrap();
        assert!(m.notes.is_empty() && m.warnings.is_empty(), "{name}: {m:?}");
        assert_eq!(m.facet_count, facets, "{name}");
        let (round, polygonal) = revolved_volume(profile, n);
        if closed_form.is_finite() {
            assert!(close(round, closed_form, 1e-12), "{name}");
        }
        let v = solid_volume(&m);
        assert!(close(v, polygonal, 1e-5), "{name}: {v} vs {polygonal}");
        let disc = (std::f64::consts::TAU / n as f64).powi(2) / 6.0;
        assert!(
            ((v - round) / round).abs() < 1.05 * disc,
            "{name}: {v} vs {round}"
        );
        // the lowest point at z = 0 on the axis
        assert!(m.bounding_box_m.0[2].abs() < 1e-9, "{name}");
    }
}

/// The cone's volume converges to `pi r^2 h / 3` as the polygon refines: the relative error
/// falls by 4 per doubling of the segments (`(2 pi / n)^2 / 6`), through the loader and the
/// mass properties.
#[test]
fn cone_volume_converges_with_resolution() {
    let (r, h) = (0.02, 0.04);
    let exact = std::f64::consts::PI * r * r * h / 3.0;
    let dir = tempfile::tempdir().unwrap();
    let mut errors = Vec::new();
    for n in [8usize, 16, 32, 64, 128] {
        let mut tris = Vec::new();
        let ring = |j: usize| {
            let t = std::f64::consts::TAU * (j % n) as f64 / n as f64;
            [r * t.cos(), r * t.sin(), h]
        };
        for j in 0..n {
            tris.push([[0.0, 0.0, 0.0], ring(j + 1), ring(j)]); // side, tip down
            tris.push([ring(j), ring(j + 1), [0.0, 0.0, h]]); // base, normal +z
        }
        let p = dir.path().join(format!("cone_{n}.stl"));
        write_binary_stl(&p, &mesh_of(&tris)).unwrap();
        let m = load_mesh(&p, &strict()).unwrap();
        assert!(m.notes.is_empty(), "{n}: {:?}", m.notes);
        let mp = mass_properties_for_mass(&m.mesh, 1.0).unwrap();
        // the centroid of a cone is h/4 from its base
        assert!((mp.center_of_mass_m[2] - 0.75 * h).abs() < 1e-6 * h, "{n}");
        errors.push((exact - solid_volume(&m)) / exact);
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.7..4.3).contains(&ratio), "{errors:?}");
    }
    assert!(errors[4] > 0.0 && errors[4] < 5e-4, "{errors:?}");
}
