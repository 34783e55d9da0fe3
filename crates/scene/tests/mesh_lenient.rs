//! Meshes as people have them (non-manifold, touching, open, non-orientable, degenerate) and
//! the mass keys an open mesh needs.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::*;
use std::path::Path;

use sandhopper_rft::vec3::{cross, dot, sub};
use sandhopper_scene::mesh_io::*;

// ----- meshes as people have them --------------------------------------------------------------

fn lenient() -> MeshImportOptions {
    MeshImportOptions::default()
}

/// The fin on a cube edge (three triangles on one edge, two boundary edges): accepted by the
/// default import with a warning naming the count, its facets as in the file, no solid.
#[test]
fn non_manifold_oriented_mesh_is_accepted_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris.push([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, -1.0, -0.5]]);
    let p = write_file(dir.path(), "fin.stl", ascii_stl(&tris).as_bytes());
    let m = load_mesh(&p, &lenient()).unwrap();
    assert_eq!((m.facet_count, m.vertex_count), (13, 9));
    let w = m.warnings.join("\n");
    assert!(
        w.contains("1 edge is shared by more than two triangles")
            && w.contains("per-facet RFT needs only oriented facets, so the mesh is used as it is"),
        "{w}"
    );
    assert!(
        w.contains("the mesh is open: 2 edges are used by only one triangle"),
        "{w}"
    );
    assert!(m.notes.is_empty(), "{:?}", m.notes);
    match &m.enclosure {
        Enclosure::NoSolid { reason } => assert!(reason.contains("open"), "{reason}"),
        e => panic!("{e:?}"),
    }
}

/// Two unit cubes sharing the edge x = 1, y = 1 (every edge there used by four triangles):
/// two closed pieces touching. Accepted with the warning; the union bounds a solid of volume
/// 2 with the centre of mass in the middle, one of them given inward is turned outward.
#[test]
fn touching_components_are_accepted_and_bound_a_solid() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    let second: Vec<Tri> = soup(&unit_cube())
        .into_iter()
        .map(|t| flipped(t.map(|p| [p[0] + 1.0, p[1] + 1.0, p[2]])))
        .collect();
    tris.extend(second);
    let p = write_file(
        dir.path(),
        "two_cubes_edge.stl",
        ascii_stl(&tris).as_bytes(),
    );
    let m = load_mesh(&p, &lenient()).unwrap();
    assert_eq!((m.facet_count, m.vertex_count), (24, 14));
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("1 edge is shared by more than two triangles")),
        "{:?}",
        m.warnings
    );
    assert!((solid_volume(&m) - 2.0).abs() < 1e-12);
    assert!(
        m.notes.iter().any(|n| n.contains("faced inward")),
        "{:?}",
        m.notes
    );
    let mp = mass_properties_for_mass(&m.mesh, 2.0).unwrap();
    for (k, want) in [1.0, 1.0, 0.5].into_iter().enumerate() {
        assert!((mp.center_of_mass_m[k] - want).abs() < 1e-12, "{mp:?}");
    }
    // two cubes of mass 1 at (0.5, 0.5) and (1.5, 1.5): Izz = 2 (1/6) + 2 (0.5^2 + 0.5^2)
    assert!((mp.inertia_about_com_kg_m2[2][2] - (2.0 / 6.0 + 1.0)).abs() < 1e-12);
    // the strict import still refuses it
    let (e, _) = load_err(&p, &strict());
    assert!(
        matches!(e, MeshError::NonManifold { edges: 1, .. }),
        "{e:?}"
    );
}

/// An open cube (top face missing) loads with a warning and bounds no solid; its facets keep
/// the file's (outward) winding.
#[test]
fn open_mesh_loads_without_a_solid() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris.drain(8..10);
    let p = write_file(dir.path(), "open_cube.stl", ascii_stl(&tris).as_bytes());
    let m = load_mesh(&p, &lenient()).unwrap();
    assert_eq!(m.facet_count, 10);
    assert!(m.volume_m3().is_none());
    assert!(
        m.warnings[0].contains("the mesh is open: 4 edges"),
        "{:?}",
        m.warnings
    );
    for t in &m.mesh.triangles {
        let [a, b, c] = t.map(|i| m.mesh.vertices[i as usize]);
        let cen = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0 - 0.5);
        assert!(dot(cross(sub(b, a), sub(c, a)), cen) > 0.0);
    }
}

/// A Moebius strip (a band of 8 quads, half a turn): no consistent winding, refused saying so.
#[test]
fn moebius_strip_is_refused_as_not_orientable() {
    let dir = tempfile::tempdir().unwrap();
    let n = 8;
    let point = |i: usize, s: f64| {
        let u = std::f64::consts::TAU * i as f64 / n as f64;
        let r = 1.0 + 0.3 * s * (u / 2.0).cos();
        [r * u.cos(), r * u.sin(), 0.3 * s * (u / 2.0).sin()]
    };
    let mut tris = Vec::new();
    for i in 0..n {
        let (a, b) = (point(i, -1.0), point(i, 1.0));
        // the last quad joins the band to its own start turned over
        let (c, d) = if i + 1 == n {
            (point(0, 1.0), point(0, -1.0))
        } else {
            (point(i + 1, -1.0), point(i + 1, 1.0))
        };
        tris.push([a, c, d]);
        tris.push([a, d, b]);
    }
    let p = write_file(dir.path(), "moebius.stl", ascii_stl(&tris).as_bytes());
    let (e, msg) = load_err(&p, &lenient());
    assert!(matches!(e, MeshError::NonOrientable { .. }), "{e:?}");
    assert!(
        msg.contains("not orientable")
            && msg.contains("Moebius")
            && msg.contains("which side of its facets faces the sand is not defined"),
        "{msg}"
    );
}

/// Degenerate triangles are dropped with a warning; a file of nothing else is refused.
#[test]
fn degenerate_triangles_are_dropped_unless_they_are_all() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris.push([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]); // repeated vertex
    let p = write_file(dir.path(), "degenerate.stl", ascii_stl(&tris).as_bytes());
    let m = load_mesh(&p, &lenient()).unwrap();
    assert_cube(&m);
    assert!(
        m.warnings[0].contains("dropped 1 degenerate triangle(s)")
            && m.warnings[0].contains("triangle 12 (line 86)"),
        "{:?}",
        m.warnings
    );
    let flat = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
    ];
    let p = write_file(dir.path(), "lines.stl", ascii_stl(&flat).as_bytes());
    let (e, msg) = load_err(&p, &lenient());
    assert!(
        matches!(
            e,
            MeshError::Degenerate {
                count: 2,
                all: true,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(msg.contains("every triangle it has"), "{msg}");
}

// ----- the mass keys -----------------------------------------------------------------------------

fn scene_with(dir: &Path, mesh: &str, extra: &str) -> sandhopper_scene::scene::LoadedScene {
    let text =
        format!("[stepper]\nmass_kg = 0.5\nshape = \"mesh\"\nmesh_file = \"{mesh}\"\n{extra}\n");
    let p = write_file(dir, "scene.toml", text.as_bytes());
    sandhopper_scene::scene::load(&p, &[]).unwrap()
}

/// An open mesh needs `stepper.center_of_mass_m` and `stepper.inertia_kg_m2`: without them the
/// message names both; with them they are used (a note), in the stepper's frame. A closed mesh
/// takes its volume's properties unless the keys are given (then a note says they replace
/// them).
#[test]
fn open_mesh_needs_the_mass_keys_and_closed_mesh_may_take_them() {
    use sandhopper_scene::scene::stepper_mass_from_scene;
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris.drain(8..10);
    let open = write_file(dir.path(), "open.stl", ascii_stl(&tris).as_bytes());
    let closed = write_file(
        dir.path(),
        "closed.stl",
        ascii_stl(&soup(&unit_cube())).as_bytes(),
    );
    let open_m = load_mesh(&open, &lenient()).unwrap();
    let closed_m = load_mesh(&closed, &lenient()).unwrap();

    let ls = scene_with(dir.path(), "open.stl", "");
    let e = stepper_mass_from_scene(&ls, Some((&open, &open_m))).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("open.stl")
            && msg.contains("bounds no solid")
            && msg.contains("it is open")
            && msg.contains("stepper.center_of_mass_m")
            && msg.contains("stepper.inertia_kg_m2"),
        "{msg}"
    );

    let keys =
        "center_of_mass_m = [0.5, 0.5, 0.4]\ninertia_kg_m2 = [0.08, 0.08, 0.07, 0.001, 0, 0]";
    let ls = scene_with(dir.path(), "open.stl", keys);
    let (mp, note) = stepper_mass_from_scene(&ls, Some((&open, &open_m))).unwrap();
    let mp = mp.unwrap();
    assert_eq!(mp.mass_kg, 0.5);
    assert_eq!(mp.center_of_mass_m, [0.5, 0.5, 0.4]);
    assert_eq!(
        mp.inertia_about_com_kg_m2,
        [[0.08, 0.001, 0.0], [0.001, 0.08, 0.0], [0.0, 0.0, 0.07]]
    );
    assert!(note.unwrap().contains("the mesh bounds no solid"));

    let ls = scene_with(dir.path(), "closed.stl", "");
    let (mp, note) = stepper_mass_from_scene(&ls, Some((&closed, &closed_m))).unwrap();
    assert!(mp.is_none() && note.is_none());
    let ls = scene_with(dir.path(), "closed.stl", keys);
    let (mp, note) = stepper_mass_from_scene(&ls, Some((&closed, &closed_m))).unwrap();
    assert!(mp.is_some());
    assert!(
        note.unwrap()
            .contains("replace the mass properties of the mesh's enclosed volume")
    );
}

/// The inertia key: three principal moments, six or nine entries; refused when no body has it.
#[test]
fn inertia_key_forms_and_refusals() {
    use sandhopper_scene::scene::inertia_tensor;
    let d = [[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 4.0]];
    assert_eq!(inertia_tensor(&[2.0, 3.0, 4.0]).unwrap(), d);
    let t6 = inertia_tensor(&[2.0, 3.0, 4.0, 0.5, -0.25, 0.125]).unwrap();
    assert_eq!(
        t6,
        [[2.0, 0.5, -0.25], [0.5, 3.0, 0.125], [-0.25, 0.125, 4.0]]
    );
    let t9 = inertia_tensor(&[2.0, 0.5, -0.25, 0.5, 3.0, 0.125, -0.25, 0.125, 4.0]).unwrap();
    assert_eq!(t9, t6);
    // a thin rod: I1 = 0 is not positive definite; a flat plate has I3 = I1 + I2 (allowed)
    assert!(
        inertia_tensor(&[1.0, 1.0, 0.0])
            .unwrap_err()
            .contains("positive definite")
    );
    assert!(inertia_tensor(&[1.0, 2.0, 3.0]).is_ok());
    assert!(
        inertia_tensor(&[1.0, 1.0, 3.0])
            .unwrap_err()
            .contains("sum of the other two")
    );
    // rotated off the axes, the check is on the principal moments: [1, 1, 2.5] is no body
    let c = std::f64::consts::FRAC_1_SQRT_2;
    let (a, b) = (1.0, 2.5);
    let xx = c * c * (a + b);
    assert!(
        inertia_tensor(&[xx, 1.0, xx, 0.0, c * c * (a - b), 0.0])
            .unwrap_err()
            .contains("sum of the other two")
    );
    assert!(
        inertia_tensor(&[1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0])
            .unwrap_err()
            .contains("symmetric")
    );
    assert!(
        inertia_tensor(&[1.0, 2.0])
            .unwrap_err()
            .contains("got 2 numbers")
    );
    assert!(
        inertia_tensor(&[1.0, f64::NAN, 1.0])
            .unwrap_err()
            .contains("finite")
    );
}

/// Given mass properties turn with the body: `R c`, `R I R^T`.
#[test]
fn given_mass_properties_turn_with_the_body() {
    let mp = MassProperties::given(
        1.0,
        [1.0, 0.0, 0.0],
        [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]],
    );
    // a quarter turn about z: x -> y
    let r = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    let t = mp.rotated(r);
    assert_eq!(t.center_of_mass_m, [0.0, 1.0, 0.0]);
    assert_eq!(
        t.inertia_about_com_kg_m2,
        [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]
    );
}

// ----- duplicate triangles and the size of the messages ----------------------------------------

/// The sand force on a mesh translating straight down at 0.01 m/s with its lowest vertex
/// `depth_m` below a flat surface: the per-facet kernel, quasi-static law `rft` (generic
/// coefficients, `zeta = 2`).
fn force_going_down(m: &ImportedMesh, depth_m: f64) -> [f64; 3] {
    use sandhopper_rft::CoefficientSet;
    use sandhopper_rft::kernel::{BodyMotion, FacetMesh, KernelScratch, Terrain, integrate};
    use sandhopper_rft::law::li2013::Li2013;
    let law = Li2013::new(CoefficientSet::Generic.coefficients(), 2.0);
    let lowest = m
        .mesh
        .vertices
        .iter()
        .map(|v| v[2])
        .fold(f64::INFINITY, f64::min);
    let motion = BodyMotion {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation_m: [0.0, 0.0, -depth_m - lowest],
        reference_point_m: [0.0; 3],
        linear_velocity_m_per_s: [0.0, 0.0, -0.01],
        angular_velocity_rad_per_s: [0.0; 3],
    };
    let w = integrate(
        &law,
        &FacetMesh::from_trimesh(&m.mesh),
        &motion,
        &Terrain::flat(0.0),
        &mut KernelScratch::default(),
        None,
    );
    w.force_n
}

/// The right tetrahedron of legs `l` at the origin, outward: its only face that leads going
/// straight down is the horizontal one (`z = 0`, area `l^2 / 2`).
fn tetrahedron(l: f64) -> Vec<Tri> {
    let (o, x, y, z) = ([0.0; 3], [l, 0.0, 0.0], [0.0, l, 0.0], [0.0, 0.0, l]);
    vec![[o, y, x], [o, x, z], [o, z, y], [x, y, z]]
}

/// Every triangle listed twice (the copies with their corners rotated, so wound the same way) is
/// the same body: the copies are merged with one warning giving their count, and the sand
/// force is that on the tetrahedron once. Closed form: going straight down only the horizontal
/// face `l^2 / 2` at depth `d` leads, with `alpha_z(0, 90 deg) = 1 N/cm^3` (generic), so
/// `F_z = zeta 1e6 d l^2 / 2` = 2e6 x 0.025 x 0.00125 = 62.5 N for `l` = 5 cm, `d` = 2.5 cm.
#[test]
fn a_doubled_tetrahedron_feels_the_force_of_one() {
    let dir = tempfile::tempdir().unwrap();
    let (l, d) = (0.05, 0.025);
    let once = tetrahedron(l);
    let mut twice = once.clone();
    twice.extend(once.iter().map(|t| [t[1], t[2], t[0]]));
    let p1 = write_file(dir.path(), "tetra.stl", ascii_stl(&once).as_bytes());
    let p2 = write_file(dir.path(), "tetra_twice.stl", ascii_stl(&twice).as_bytes());
    let m1 = load_mesh(&p1, &lenient()).unwrap();
    let m2 = load_mesh(&p2, &lenient()).unwrap();
    let closed_form = 2.0e6 * d * l * l / 2.0;
    let f1 = force_going_down(&m1, d);
    assert!(
        close(f1[2], closed_form, 1e-9),
        "{f1:?} against {closed_form}"
    );
    let f2 = force_going_down(&m2, d);
    assert_eq!(
        f2, f1,
        "the doubled mesh feels {f2:?}, the single one {f1:?}"
    );
    assert_eq!((m2.facet_count, m2.vertex_count), (4, 4));
    assert_eq!(m2.mesh, m1.mesh);
    assert!((solid_volume(&m2) - l * l * l / 6.0).abs() < 1e-15);
    assert_eq!(m2.warnings.len(), 1, "{:?}", m2.warnings);
    let w = &m2.warnings[0];
    assert!(
        w.contains("merged 4 duplicate triangle(s)")
            && w.contains("triangle 4 (line 30) repeats triangle 0 (line 2)"),
        "{w}"
    );
    // The strict import refuses the copies, naming them.
    let (e, msg) = load_err(&p2, &strict());
    assert!(
        matches!(e, MeshError::DuplicateTriangles { count: 4, .. }),
        "{e:?}"
    );
    assert!(
        msg.contains("triangle 5 (line 37) repeats triangle 1"),
        "{msg}"
    );
}

/// A triangle and its copy wound the other way: a sheet of zero thickness, both kept, each
/// side facing out. Going straight down only the side facing down leads: the force is that on
/// one horizontal plate, `zeta 1e6 d A` (area `A = l^2 / 2`).
#[test]
fn a_triangle_and_its_reverse_are_a_two_sided_sheet() {
    let dir = tempfile::tempdir().unwrap();
    let (l, d) = (0.05, 0.025);
    let down: Tri = [[0.0; 3], [0.0, l, 0.0], [l, 0.0, 0.0]];
    let p = write_file(
        dir.path(),
        "sheet.stl",
        ascii_stl(&[down, flipped(down)]).as_bytes(),
    );
    let m = load_mesh(&p, &lenient()).unwrap();
    assert_eq!(m.facet_count, 2);
    let w = m.warnings.join("\n");
    assert!(
        w.contains(
            "1 triangle(s) lie on the three vertices of an earlier triangle wound the other way"
        ) && w.contains("triangle 1 (line 9) reverses triangle 0 (line 2)")
            && w.contains("zero thickness"),
        "{w}"
    );
    let f = force_going_down(&m, d);
    assert!(close(f[2], 2.0e6 * d * l * l / 2.0, 1e-9), "{f:?}");
}

/// A fan of `n` triangles on one edge, each listed twice: one warning line per finding, with
/// counts and a few examples, never the list of every triangle (which would be megabytes).
#[test]
fn mesh_messages_stay_short_for_a_large_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let n = 200_000usize;
    let mut obj = String::from("v 0 0 0\nv 1 0 0\n");
    for k in 0..n {
        let a = std::f64::consts::PI * (k as f64 + 0.5) / n as f64;
        obj.push_str(&format!("v 0.5 {:?} {:?}\n", a.cos(), a.sin()));
    }
    let faces: String = (0..n).map(|k| format!("f 1 2 {}\n", k + 3)).collect();
    let p = write_file(dir.path(), "fan.obj", obj.clone().as_bytes());
    std::fs::write(&p, format!("{obj}{faces}")).unwrap();
    let doubled = write_file(
        dir.path(),
        "fan_twice.obj",
        format!("{obj}{faces}{faces}").as_bytes(),
    );
    for path in [&p, &doubled] {
        let m = load_mesh(path, &lenient()).unwrap();
        assert_eq!(m.facet_count, n);
        let w = m.warnings.join("\n");
        assert!(
            w.contains(&format!("used by {n} triangles, among them [0, 1, 2]")),
            "{w}"
        );
        for line in &m.warnings {
            assert!(
                !line.contains('\n') && line.len() < 1000,
                "{} bytes",
                line.len()
            );
        }
        assert!(m.warnings.len() <= 4, "{:?}", m.warnings);
        let (_, msg) = load_err(path, &strict());
        assert!(
            !msg.contains('\n') && msg.len() < 1000,
            "{} bytes: {msg:.300}",
            msg.len()
        );
    }
    let m = load_mesh(&doubled, &lenient()).unwrap();
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains(&format!("merged {n} duplicate triangle(s)"))),
        "{:?}",
        m.warnings
    );
}
