//! Each shape against closed forms: closed and outward (the mesh loader's strictest options
//! accept it), volume, centroid and inertia (exact for the polyhedral shapes, second-order
//! convergence to the round solid for the curved ones), and the RFT force of a disk and a
//! cylinder pushed into the sand.

use super::*;
use crate::mesh_io::{self, MeshImportOptions, mass_properties, write_obj};
use crate::scene::{Opening, Stepper};
use sandhopper_rft::Coefficients;
use sandhopper_rft::element::ElementLaw;
use sandhopper_rft::kernel::{BodyMotion, FacetMesh, KernelScratch, integrate};
use sandhopper_rft::law::li2013::Li2013;

const ZETA: f64 = 2.0;

fn stepper(shape: Shape) -> Stepper {
    let text = format!(
        "[stepper]\nmass_kg = 0.016\nshape = {:?}\n",
        Shape::NAMES[shape as usize]
    );
    let sc = crate::scene::parse(&text, std::path::Path::new("t.toml"), &[]).unwrap();
    sc.scene.stepper
}

fn mesh_of(s: &Stepper) -> TriMesh {
    stepper_shape_mesh(s).unwrap().unwrap()
}

/// Volume, centroid and `integral (|r|^2 1 - r r^T) dV` (inertia at unit density) about it.
#[derive(Debug, Clone, Copy)]
struct Solid {
    v: f64,
    c: [f64; 3],
    i: [[f64; 3]; 3],
}

/// A part with principal axes along x, y, z: volume, centroid, diagonal inertia about it.
fn part(v: f64, c: [f64; 3], d: [f64; 3]) -> Solid {
    Solid {
        v,
        c,
        i: [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]],
    }
}

fn cuboid(size: [f64; 3], c: [f64; 3]) -> Solid {
    let [a, b, h] = size;
    let v = a * b * h;
    part(
        v,
        c,
        [
            v * (b * b + h * h) / 12.0,
            v * (a * a + h * h) / 12.0,
            v * (a * a + b * b) / 12.0,
        ],
    )
}

/// Parts joined: parallel-axis theorem.
fn union(parts: &[Solid]) -> Solid {
    let v: f64 = parts.iter().map(|p| p.v).sum();
    let c = [0, 1, 2].map(|k| parts.iter().map(|p| p.v * p.c[k]).sum::<f64>() / v);
    let mut i = [[0.0; 3]; 3];
    for p in parts {
        let d = [0, 1, 2].map(|k| p.c[k] - c[k]);
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for a in 0..3 {
            for b in 0..3 {
                let delta = if a == b { d2 } else { 0.0 };
                i[a][b] += p.i[a][b] + p.v * (delta - d[a] * d[b]);
            }
        }
    }
    Solid { v, c, i }
}

fn shift(s: Solid, dz: f64) -> Solid {
    Solid {
        c: [s.c[0], s.c[1], s.c[2] + dz],
        ..s
    }
}

/// Largest relative difference of volume, centroid (over the body's size) and inertia.
fn mismatch(mesh: &TriMesh, want: &Solid) -> f64 {
    let got = mass_properties(mesh, 1.0).unwrap();
    let (lo, hi) = mesh.bounding_box();
    let size = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let imax = (0..3).map(|k| want.i[k][k]).fold(0.0, f64::max);
    let mut e = ((got.volume_m3 - want.v) / want.v).abs();
    for k in 0..3 {
        e = e.max((got.center_of_mass_m[k] - want.c[k]).abs() / size);
        for l in 0..3 {
            e = e.max((got.inertia_about_com_kg_m2[k][l] - want.i[k][l]).abs() / imax);
        }
    }
    e
}

/// Closed, manifold, consistently wound and outward: the loader with `require_closed` and
/// without `fix_winding` refuses anything else. Written with full precision and read back.
fn assert_closed_outward(mesh: &TriMesh, shares_vertices: bool) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("shape.obj");
    write_obj(&p, mesh).unwrap();
    let opts = MeshImportOptions {
        scale: 1.0,
        fix_winding: false,
        require_closed: true,
    };
    let m = mesh_io::load_mesh(&p, &opts).unwrap();
    assert!(m.volume_m3().is_some_and(|v| v > 0.0), "{:?}", m.enclosure);
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    if shares_vertices {
        // Shared vertices and no slivers: the loader changes nothing, bit for bit.
        assert_eq!(m.mesh, *mesh, "read back differs");
        assert!(m.notes.is_empty(), "{:?}", m.notes);
    }
}

/// Polar moment `integral (x^2 + y^2) dA` and area of the regular `n`-gon of circumradius `r`.
fn ngon(n: usize, r: f64) -> (f64, f64) {
    let th = 2.0 * PI / n as f64;
    let area = 0.5 * n as f64 * r * r * th.sin();
    (area, area * r * r * (2.0 + th.cos()) / 6.0)
}

#[test]
fn every_shape_is_closed_and_outward() {
    for name in Shape::NAMES {
        if name == "mesh" {
            continue;
        }
        let mut s = stepper(Shape::Plate);
        s.shape = crate::scene::parse(
            &format!("[stepper]\nmass_kg = 1\nshape = {name:?}\n"),
            std::path::Path::new("t.toml"),
            &[],
        )
        .unwrap()
        .scene
        .stepper
        .shape;
        for opening in [Opening::Up, Opening::Down] {
            s.geometry.opening = opening;
            s.geometry.prong_tip_m = if opening == Opening::Up { 0.0 } else { 0.004 };
            let m = mesh_of(&s);
            // The plate (`TriMesh::subdivided_box`) repeats the vertices of its face edges.
            assert_closed_outward(&m, name != "plate");
            let (lo, hi) = m.bounding_box();
            for k in 0..3 {
                assert!(
                    (lo[k] + hi[k]).abs() < 1e-15,
                    "{name}: box centre {lo:?} {hi:?}"
                );
            }
        }
    }
}

#[test]
fn polyhedral_shapes_match_their_closed_forms() {
    // Disk: a regular 32-gon prism along z.
    let s = stepper(Shape::Disk);
    let (a, j) = ngon(s.geometry.segments, s.geometry.radius_m);
    let t = s.geometry.thickness_m;
    let v = a * t;
    let disk = part(
        v,
        [0.0; 3],
        [
            t * j / 2.0 + v * t * t / 12.0,
            t * j / 2.0 + v * t * t / 12.0,
            t * j,
        ],
    );
    let e_disk = mismatch(&mesh_of(&s), &disk);
    // Cylinder sideways: the same polygon in (x, z), length width_m along y.
    let s = stepper(Shape::Cylinder);
    let (a, j) = ngon(s.geometry.segments, s.geometry.radius_m);
    let w = s.geometry.width_m;
    let v = a * w;
    let cyl = part(
        v,
        [0.0; 3],
        [
            w * j / 2.0 + v * w * w / 12.0,
            w * j,
            w * j / 2.0 + v * w * w / 12.0,
        ],
    );
    let e_cyl = mismatch(&mesh_of(&s), &cyl);
    // Cone: a pyramid over the 32-gon, apex down, base at z = L/2; centroid L/4 below the base.
    let s = stepper(Shape::Cone);
    let (a, j) = ngon(s.geometry.segments, s.geometry.radius_m);
    let l = s.geometry.length_m;
    let cone = part(
        a * l / 3.0,
        [0.0, 0.0, l / 4.0],
        [
            j * l / 10.0 + a * l.powi(3) / 80.0,
            j * l / 10.0 + a * l.powi(3) / 80.0,
            j * l / 5.0,
        ],
    );
    let e_cone = mismatch(&mesh_of(&s), &cone);
    // Wedge: triangle (0, -L/2), (+-H/2, L/2) in (x, z), centroid L/6 above the middle.
    let s = stepper(Shape::Wedge);
    let (h, w, l) = (s.geometry.height_m, s.geometry.width_m, s.geometry.length_m);
    let a = 0.5 * h * l;
    let (sxx, szz) = (a * h * h / 24.0, a * l * l / 18.0);
    let wedge = part(
        a * w,
        [0.0, 0.0, l / 6.0],
        [
            w * szz + a * w.powi(3) / 12.0,
            w * (sxx + szz),
            w * sxx + a * w.powi(3) / 12.0,
        ],
    );
    let e_wedge = mismatch(&mesh_of(&s), &wedge);
    // Ribbed plate: plate plus ribs (boxes), centred on the bounding box (z shifted by rh/2).
    let s = stepper(Shape::RibbedPlate);
    let (h, w, t) = (
        s.geometry.height_m,
        s.geometry.width_m,
        s.geometry.thickness_m,
    );
    let (n, rt, rh) = (
        s.geometry.rib_count,
        s.geometry.rib_thickness_m,
        s.geometry.rib_height_m,
    );
    let mut parts = vec![cuboid([h, w, t], [0.0; 3])];
    for i in 0..n {
        let c = -0.5 * h + h * (i as f64 + 0.5) / n as f64;
        parts.push(cuboid([rt, w, rh], [c, 0.0, -0.5 * t - 0.5 * rh]));
    }
    let ribbed = shift(union(&parts), 0.5 * rh);
    let e_ribbed = mismatch(&mesh_of(&s), &ribbed);
    // Prongs with pyramid tips: plate, square prisms, square pyramids.
    let mut s = stepper(Shape::Prongs);
    s.geometry.prong_count = [3, 2];
    s.geometry.prong_tip_m = 0.004;
    let (pw, pl, tip) = (
        s.geometry.prong_width_m,
        s.geometry.length_m,
        s.geometry.prong_tip_m,
    );
    let mut parts = vec![cuboid([h, w, t], [0.0; 3])];
    for i in 0..3 {
        for k in 0..2 {
            let cx = -0.5 * h + h * (i as f64 + 0.5) / 3.0;
            let cy = -0.5 * w + w * (k as f64 + 0.5) / 2.0;
            parts.push(cuboid([pw, pw, pl], [cx, cy, -0.5 * t - 0.5 * pl]));
            let (a4, a2) = (pw.powi(4), pw * pw);
            let ix = a4 * tip / 60.0 + a2 * tip.powi(3) / 80.0;
            parts.push(part(
                a2 * tip / 3.0,
                [cx, cy, -0.5 * t - pl - tip / 4.0],
                [ix, ix, a4 * tip / 30.0],
            ));
        }
    }
    let prongs = shift(union(&parts), 0.5 * (pl + tip));
    let e_prongs = mismatch(&mesh_of(&s), &prongs);
    let all = [e_disk, e_cyl, e_cone, e_wedge, e_ribbed, e_prongs];
    eprintln!(
        "polyhedral closed forms, largest relative error: disk {e_disk:e} cylinder {e_cyl:e} cone {e_cone:e} wedge {e_wedge:e} ribbed {e_ribbed:e} prongs {e_prongs:e}"
    );
    assert!(all.iter().all(|e| *e < 1e-9), "{all:?}");
}

/// Observed order of convergence from errors at n, 2n, 4n.
fn orders(e: &[f64]) -> Vec<f64> {
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// The round solids: an annular sector prism (shell) and a spherical cap shell (cup), exact
/// integrals in polar and spherical coordinates; the lowest point sits at the outer radius.
fn round_shell(s: &Stepper) -> Solid {
    let (ro, ri, w) = (
        s.geometry.radius_m,
        s.geometry.radius_m - s.geometry.thickness_m,
        s.geometry.width_m,
    );
    let a = s.geometry.arc_deg.to_radians();
    let area = 0.5 * a * (ro * ro - ri * ri);
    let zbar = -(ro.powi(3) - ri.powi(3)) / 3.0 * 2.0 * (0.5 * a).sin() / area;
    let q = (ro.powi(4) - ri.powi(4)) / 4.0;
    let sxx = q * (0.5 * a - 0.5 * a.sin());
    let szz = q * (0.5 * a + 0.5 * a.sin()) - area * zbar * zbar;
    // Relative to the lowest point (z = -ro).
    part(
        area * w,
        [0.0, 0.0, zbar + ro],
        [
            w * szz + area * w.powi(3) / 12.0,
            w * (sxx + szz),
            w * sxx + area * w.powi(3) / 12.0,
        ],
    )
}

fn round_cup(s: &Stepper) -> Solid {
    let (ro, ri) = (
        s.geometry.radius_m,
        s.geometry.radius_m - s.geometry.thickness_m,
    );
    let al = 0.5 * s.geometry.arc_deg.to_radians();
    let (c, sn) = (al.cos(), al.sin());
    let v = 2.0 * PI / 3.0 * (ro.powi(3) - ri.powi(3)) * (1.0 - c);
    let zbar = -PI * (ro.powi(4) - ri.powi(4)) * sn * sn / 4.0 / v;
    let k5 = 2.0 * PI * (ro.powi(5) - ri.powi(5)) / 5.0;
    let izz = k5 * (2.0 / 3.0 - c + c.powi(3) / 3.0);
    let zz = k5 * (1.0 - c.powi(3)) / 3.0 - v * zbar * zbar;
    part(
        v,
        [0.0, 0.0, zbar + ro],
        [izz / 2.0 + zz, izz / 2.0 + zz, izz],
    )
}

/// The mesh moved so that its lowest point is at z = 0.
fn from_bottom(mut m: TriMesh) -> TriMesh {
    let (lo, _) = m.bounding_box();
    for p in &mut m.vertices {
        p[2] -= lo[2];
    }
    m
}

#[test]
fn curved_shapes_converge_at_second_order() {
    let mut report = Vec::new();
    for shape in [Shape::Shell, Shape::Cup, Shape::Disk, Shape::Cone] {
        let mut s = stepper(shape);
        s.geometry.thickness_m = 0.004;
        s.geometry.arc_deg = if shape == Shape::Cup { 140.0 } else { 180.0 };
        let errs: Vec<f64> = [32usize, 64, 128, 256]
            .iter()
            .map(|&n| {
                s.geometry.segments = n;
                let m = from_bottom(mesh_of(&s));
                let want = match shape {
                    Shape::Shell => round_shell(&s),
                    Shape::Cup => round_cup(&s),
                    Shape::Disk => {
                        let (r, t) = (s.geometry.radius_m, s.geometry.thickness_m);
                        let v = PI * r * r * t;
                        let ix = v * (3.0 * r * r + t * t) / 12.0;
                        part(v, [0.0, 0.0, t / 2.0], [ix, ix, v * r * r / 2.0])
                    }
                    _ => {
                        let (r, l) = (s.geometry.radius_m, s.geometry.length_m);
                        let v = PI * r * r * l / 3.0;
                        let ix = 3.0 / 20.0 * v * r * r + 3.0 / 80.0 * v * l * l;
                        part(v, [0.0, 0.0, 0.75 * l], [ix, ix, 0.3 * v * r * r])
                    }
                };
                mismatch(&m, &want)
            })
            .collect();
        let o = orders(&errs);
        report.push(format!("{shape:?}: errors {errs:?} orders {o:.3?}"));
        let last = o[o.len() - 1];
        assert!(
            o.iter().all(|p| *p > 1.8) && (last - 2.0).abs() < 0.05,
            "{shape:?}: {errs:?} {o:?}"
        );
    }
    eprintln!("{}", report.join("\n"));
}

fn law() -> Li2013 {
    Li2013::new(Coefficients::GENERIC, ZETA)
}

/// The sand's wrench on `mesh` moving down at 0.1 m/s with its lowest point `depth_m` deep.
fn pushed_down(mesh: &TriMesh, depth_m: f64) -> [f64; 3] {
    let (lo, _) = mesh.bounding_box();
    let fm = FacetMesh::from_trimesh(mesh);
    let m = BodyMotion {
        translation_m: [0.0, 0.0, -depth_m - lo[2]],
        reference_point_m: [0.0, 0.0, -depth_m - lo[2]],
        linear_velocity_m_per_s: [0.0, 0.0, -0.1],
        ..BodyMotion::at_rest()
    };
    integrate(
        &law(),
        &fm,
        &m,
        &sandhopper_rft::terrain::Terrain::flat(0.0),
        &mut KernelScratch::default(),
        None,
    )
    .force_n
}

/// A disk end-on is a horizontal plate: `F_z = zeta 1e6 d A` with the polygon's area (exact),
/// `pi R^2` in the limit.
#[test]
fn disk_pushed_down_is_the_plate_closed_form() {
    let s = stepper(Shape::Disk);
    let d = 0.02;
    let f = pushed_down(&mesh_of(&s), d);
    let (a, _) = ngon(s.geometry.segments, s.geometry.radius_m);
    let want = ZETA * 1e6 * d * a;
    let e = (f[2] - want).abs() / want;
    eprintln!(
        "disk pushed down: F_z {} N, closed form {want} N, relative error {e:e}",
        f[2]
    );
    assert!(
        e < 1e-12 && f[0].abs() < 1e-9 * want && f[1].abs() < 1e-9 * want,
        "{f:?}"
    );
}

/// A cylinder lying sideways, half buried and pushed down, against the independent integral
/// `W integral sigma_z(n(theta)) depth(theta) R dtheta` over the buried half of the round
/// cylinder (the law evaluated directly, midpoint rule on 200 000 points); the polygons
/// converge to it.
#[test]
fn sideways_cylinder_converges_to_the_round_integral() {
    let mut s = stepper(Shape::Cylinder);
    let (r, w) = (s.geometry.radius_m, s.geometry.width_m);
    let law = law();
    let n_q = 200_000;
    let mut want = 0.0;
    for k in 0..n_q {
        let th = PI + PI * (k as f64 + 0.5) / n_q as f64;
        let n = [th.cos(), 0.0, th.sin()];
        let depth = -r * th.sin();
        if let Some(st) = law.element(n, [0.0, 0.0, -0.1], [0.0, 0.0, 1.0]) {
            want += st.per_depth[2] * depth * r * PI / n_q as f64;
        }
    }
    want *= w;
    let errs: Vec<f64> = [32usize, 64, 128, 256]
        .iter()
        .map(|&n| {
            s.geometry.segments = n;
            let f = pushed_down(&mesh_of(&s), r);
            (f[2] - want).abs() / want
        })
        .collect();
    let o = orders(&errs);
    eprintln!(
        "sideways cylinder half buried: round integral {want} N, errors {errs:?}, orders {o:.3?}"
    );
    assert!(
        errs[3] < 1e-3 && o.iter().all(|p| *p > 1.5),
        "{errs:?} {o:?}"
    );
}

#[test]
fn keys_that_do_not_fit_are_refused_with_the_key() {
    let mut s = stepper(Shape::Shell);
    s.geometry.thickness_m = s.geometry.radius_m;
    assert_eq!(
        stepper_shape_mesh(&s).unwrap_err().key,
        "stepper.thickness_m"
    );
    let mut s = stepper(Shape::RibbedPlate);
    s.geometry.rib_thickness_m = s.geometry.height_m / s.geometry.rib_count as f64;
    assert_eq!(
        stepper_shape_mesh(&s).unwrap_err().key,
        "stepper.rib_thickness_m"
    );
    let mut s = stepper(Shape::Prongs);
    s.geometry.prong_width_m = s.geometry.width_m / 2.0;
    assert_eq!(
        stepper_shape_mesh(&s).unwrap_err().key,
        "stepper.prong_width_m"
    );
}

/// The counted triangles equal the built ones, for every generated shape over its resolution
/// keys (both openings, flat and pointed prongs): the estimate of a large mesh counts what
/// would be built.
#[test]
fn facet_count_is_the_built_count() {
    let sets: &[&[&str]] = &[
        &[],
        &["stepper.subdivisions=[1,1]"],
        &["stepper.subdivisions=[7,3]", "stepper.segments=5"],
        &[
            "stepper.subdivisions=[2,9]",
            "stepper.segments=61",
            "stepper.opening=\"down\"",
        ],
        &[
            "stepper.segments=3",
            "stepper.arc_deg=30",
            "stepper.prong_tip_m=0",
        ],
        &[
            "stepper.prong_count=[1,4]",
            "stepper.rib_count=1",
            "stepper.arc_deg=350",
        ],
    ];
    let mut checked = 0;
    for name in Shape::NAMES {
        if name == "mesh" {
            continue;
        }
        for set in sets {
            let text = format!("[stepper]\nmass_kg = 0.016\nshape = {name:?}\n");
            let set: Vec<String> = set.iter().map(|x| x.to_string()).collect();
            let sc = crate::scene::parse(&text, std::path::Path::new("t.toml"), &set).unwrap();
            let s = &sc.scene.stepper;
            let built = mesh_of(s).triangles.len() as u64;
            let counted = stepper_facet_count(s).unwrap().unwrap();
            assert_eq!(counted, built, "{name} with {set:?}");
            checked += 1;
        }
    }
    assert_eq!(checked, 9 * sets.len());
}
