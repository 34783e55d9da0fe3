//! Mesh import: every number below comes from geometry (unit cube, boxes, the unit
//! tetrahedron), every broken file from a named defect. Good files and winding here; broken
//! files in `mesh_broken.rs`, meshes as people have them and the mass keys in
//! `mesh_lenient.rs`, the shipped meshes in `mesh_shipped.rs`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::*;

use sandhopper_rft::mesh::TriMesh;
use sandhopper_scene::mesh_io::*;

// ----- good files ------------------------------------------------------------------------------

#[test]
fn unit_cube_in_all_three_formats() {
    let dir = tempfile::tempdir().unwrap();
    let cube = unit_cube();
    let ascii = write_file(
        dir.path(),
        "cube_ascii.stl",
        ascii_stl(&soup(&cube)).as_bytes(),
    );
    let binary = dir.path().join("cube_binary.STL");
    write_binary_stl(&binary, &cube).unwrap();
    let obj = dir.path().join("cube.obj");
    write_obj(&obj, &cube).unwrap();
    for (p, obj_notes) in [(&ascii, false), (&binary, false), (&obj, true)] {
        let m = load_mesh(p, &strict()).unwrap();
        assert_cube(&m);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        if obj_notes {
            // subdivided_box gives every face its own 4 vertices: 24 -> 8.
            assert_eq!(m.notes.len(), 1, "{:?}", m.notes);
            assert!(m.notes[0].contains("merged 16 coincident vertices"));
        } else {
            assert!(m.notes.is_empty(), "{:?}", m.notes);
        }
    }
    assert_eq!(std::fs::metadata(&binary).unwrap().len(), 84 + 50 * 12);
}

#[test]
fn binary_stl_whose_header_starts_with_solid_is_read_as_binary() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("solid_header.stl");
    write_binary_stl(&p, &unit_cube()).unwrap();
    let mut bytes = std::fs::read(&p).unwrap();
    bytes[..16].copy_from_slice(b"solid cube      ");
    std::fs::write(&p, &bytes).unwrap();
    let m = load_mesh(&p, &strict()).unwrap();
    assert_cube(&m);
}

#[test]
fn box_round_trips_with_closed_form_volume_and_inertia() {
    let (a, b, c) = (0.08, 0.06, 0.004);
    let mass = 0.25;
    let original = TriMesh::subdivided_box([a, b, c], [4, 3, 2]).unwrap();
    // closed form: V = abc, I = m diag(b^2 + c^2, c^2 + a^2, a^2 + b^2) / 12 about the centre.
    let v = a * b * c;
    let want = [
        mass * (b * b + c * c) / 12.0,
        mass * (c * c + a * a) / 12.0,
        mass * (a * a + b * b) / 12.0,
    ];
    let check = |p: &MassProperties, rel: f64, what: &str| {
        assert!(close(p.volume_m3, v, rel), "{what}: volume {}", p.volume_m3);
        for k in 0..3 {
            assert!(
                close(p.inertia_about_com_kg_m2[k][k], want[k], rel),
                "{what}: I{k}{k}"
            );
            assert!(p.center_of_mass_m[k].abs() < rel * a, "{what}: com");
            for j in 0..3 {
                if j != k {
                    assert!(
                        p.inertia_about_com_kg_m2[k][j].abs() < rel * want[0],
                        "{what}"
                    );
                }
            }
        }
    };
    check(
        &mass_properties_for_mass(&original, mass).unwrap(),
        1e-12,
        "original",
    );
    // density route: rho = 7800 kg/m^3 gives m = rho V
    let steel = mass_properties(&original, 7800.0).unwrap();
    assert!(close(steel.mass_kg, 7800.0 * v, 1e-12));

    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("box.obj");
    write_obj(&obj, &original).unwrap();
    let ascii = dir.path().join("box_ascii.stl");
    write_ascii_stl(&ascii, &original).unwrap();
    let binary = dir.path().join("box_binary.stl");
    write_binary_stl(&binary, &original).unwrap();
    // f64 text formats round-trip exactly; binary STL stores f32 (relative 6e-8 per coordinate).
    for (p, rel) in [(&obj, 1e-12), (&ascii, 1e-12), (&binary, 1e-6)] {
        let m = load_mesh(p, &strict()).unwrap();
        // (4+1)(3+1)(2+1) lattice points minus the 3 x 2 x 1 interior ones
        assert_eq!(m.vertex_count, 54);
        // 2 triangles x 2 sides x (3*2 + 2*4 + 4*3) rectangles
        assert_eq!(m.facet_count, 104);
        assert!(close(m.volume_m3().unwrap(), v, rel));
        check(
            &mass_properties_for_mass(&m.mesh, mass).unwrap(),
            rel,
            "reloaded",
        );
        let (lo, hi) = m.bounding_box_m;
        for (k, s) in [a, b, c].into_iter().enumerate() {
            assert!(close(hi[k] - lo[k], s, rel));
        }
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    }
}

/// Hand-written ASCII STL: upper-case keywords, tabs, exponents, two `solid` blocks.
/// Unit tetrahedron (0, e1, e2, e3): V = 1/6, centroid 1/4; with the simplex integrals
/// int x^2 = 2!/5! = 1/60 and int xy = 1/5! = 1/120 the central second moments are
/// 1/60 - V/16 = 1/160 and 1/120 - V/16 = -1/480, so for mass m: Ixx = 6m(2/160) = 3m/40,
/// Ixy = +6m/480 = m/80.
#[test]
fn hand_written_ascii_tetrahedron() {
    let m = load_mesh(&data("tetra_ascii.stl"), &strict()).unwrap();
    assert_eq!((m.vertex_count, m.facet_count), (4, 4));
    assert!((m.volume_m3().unwrap() - 1.0 / 6.0).abs() < 1e-15);
    let mass = 2.0;
    let p = mass_properties_for_mass(&m.mesh, mass).unwrap();
    for k in 0..3 {
        assert!((p.center_of_mass_m[k] - 0.25).abs() < 1e-15);
        for j in 0..3 {
            let want = if j == k {
                3.0 * mass / 40.0
            } else {
                mass / 80.0
            };
            assert!((p.inertia_about_com_kg_m2[k][j] - want).abs() < 1e-14);
        }
    }
    assert!(m.notes.is_empty() && m.warnings.is_empty());
}

/// OBJ cube of side 20 mm with quads, `v/vt/vn` references, negative indices, comments.
#[test]
fn obj_quads_in_millimetres() {
    let path = data("cube_quads_mm.obj");
    let mm = MeshImportOptions {
        scale: 0.001,
        fix_winding: false,
        require_closed: true,
    };
    let m = load_mesh(&path, &mm).unwrap();
    assert_eq!((m.vertex_count, m.facet_count), (8, 12)); // 6 quads fanned
    assert!(close(m.volume_m3().unwrap(), 0.02f64.powi(3), 1e-12));
    let (lo, hi) = m.bounding_box_m;
    assert!(
        lo == [0.0; 3] && hi.iter().all(|&h| close(h, 0.02, 1e-15)),
        "{hi:?}"
    );
    assert!(m.notes.is_empty() && m.warnings.is_empty(), "{m:?}");

    // the same file read as metres: 20 x 20 x 20 m draws the millimetre warning
    let m = load_mesh(&path, &strict()).unwrap();
    assert_eq!(m.warnings.len(), 1);
    let w = &m.warnings[0];
    assert!(
        w.contains("20 x 20 x 20 m") && w.contains("millimetres") && w.contains("scale = 0.001"),
        "{w}"
    );
}

#[test]
fn mesh_in_millimetres_warns_with_its_bounding_box() {
    let dir = tempfile::tempdir().unwrap();
    let cube50 = scaled(&soup(&unit_cube()), 50.0);
    let p = write_file(dir.path(), "cube_50mm.stl", ascii_stl(&cube50).as_bytes());
    let m = load_mesh(&p, &strict()).unwrap();
    assert!(close(m.volume_m3().unwrap(), 125_000.0, 1e-12));
    assert_eq!(m.warnings.len(), 1);
    let w = &m.warnings[0];
    assert!(w.contains("the mesh spans 50 x 50 x 50 m"), "{w}");
    assert!(
        w.contains("was it in millimetres? set scale = 0.001"),
        "{w}"
    );
    let opts = MeshImportOptions {
        scale: 0.001,
        fix_winding: false,
        require_closed: true,
    };
    let m = load_mesh(&p, &opts).unwrap();
    assert!(m.warnings.is_empty());
    assert!(close(m.volume_m3().unwrap(), 1.25e-4, 1e-12));

    // 0.5 mm cube: too small
    let tiny = scaled(&soup(&unit_cube()), 0.0005);
    let p = write_file(dir.path(), "tiny.stl", ascii_stl(&tiny).as_bytes());
    let m = load_mesh(&p, &strict()).unwrap();
    assert!(
        m.warnings[0].contains("0.0005 x 0.0005 x 0.0005 m"),
        "{:?}",
        m.warnings
    );
    assert!(m.warnings[0].contains("less than 1 mm"));
}

#[test]
fn two_cubes_one_inward_is_fixed_per_component() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    let second: Vec<Tri> = soup(&unit_cube())
        .into_iter()
        .map(|t| flipped(t.map(|p| [p[0] + 3.0, p[1], p[2]])))
        .collect();
    tris.extend(second);
    let p = write_file(dir.path(), "two_cubes.stl", ascii_stl(&tris).as_bytes());
    let m = load_mesh(&p, &MeshImportOptions::default()).unwrap();
    assert_eq!((m.vertex_count, m.facet_count), (16, 24));
    assert!((m.volume_m3().unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(m.notes.len(), 1, "{:?}", m.notes);
    assert!(m.notes[0].contains("closed surface 2 of 2") && m.notes[0].contains("faced inward"));
    let p2 = mass_properties_for_mass(&m.mesh, 2.0).unwrap();
    assert!((p2.center_of_mass_m[0] - 2.0).abs() < 1e-12);
}

// ----- winding ---------------------------------------------------------------------------------

#[test]
fn one_flipped_face_is_fixed_with_a_note_or_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris[8] = flipped(tris[8]);
    tris[9] = flipped(tris[9]);
    let p = write_file(
        dir.path(),
        "one_face_flipped.stl",
        ascii_stl(&tris).as_bytes(),
    );

    let m = load_mesh(&p, &MeshImportOptions::default()).unwrap();
    assert_cube(&m);
    assert_eq!(
        m.notes,
        vec!["flipped 2 of 12 triangles to make the winding consistent".to_string()]
    );

    let (e, msg) = load_err(&p, &strict());
    // the top face's 4 rim edges disagree with the side faces; its diagonal does not
    assert!(
        matches!(e, MeshError::InconsistentWinding { edges: 4, .. }),
        "{e:?}"
    );
    assert!(
        msg.contains("inconsistent winding") && msg.contains("fix_winding = true"),
        "{msg}"
    );
}

#[test]
fn all_inward_cube_is_flipped_with_a_note_or_refused() {
    let dir = tempfile::tempdir().unwrap();
    let tris: Vec<Tri> = soup(&unit_cube()).into_iter().map(flipped).collect();
    let p = write_file(dir.path(), "inward.stl", ascii_stl(&tris).as_bytes());
    let m = load_mesh(&p, &MeshImportOptions::default()).unwrap();
    assert_cube(&m);
    assert_eq!(m.notes.len(), 1);
    assert!(
        m.notes[0]
            .contains("the surface faced inward (signed volume -1 m^3): flipped all 12 triangles"),
        "{:?}",
        m.notes
    );

    let (e, msg) = load_err(&p, &strict());
    assert!(
        matches!(e, MeshError::InwardFacing { triangles: 12, .. }),
        "{e:?}"
    );
    assert!(msg.contains("faces inward"), "{msg}");
    // and its mass properties are refused
    let inward = mesh_of(&tris);
    assert!(matches!(
        mass_properties(&inward, 1000.0),
        Err(MeshError::NonPositiveVolume { .. })
    ));
    assert!(matches!(
        mass_properties(&unit_cube(), -1.0),
        Err(MeshError::InvalidMassParameter { .. })
    ));
}
