//! Mesh import of broken files: each from a named defect, each message naming the file, the
//! place and what is allowed.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::*;

use sandhopper_scene::mesh_io::*;

// ----- broken files ----------------------------------------------------------------------------

#[test]
fn missing_and_empty_files() {
    let dir = tempfile::tempdir().unwrap();
    let (e, _) = load_err(&dir.path().join("nothing_here.stl"), &strict());
    assert!(matches!(e, MeshError::NotFound { .. }), "{e:?}");

    let p = write_file(dir.path(), "empty.stl", b"");
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::Empty { bytes: 0, .. }), "{e:?}");
    assert!(msg.contains("empty"), "{msg}");

    let p = write_file(dir.path(), "empty.obj", b"# just a comment\nv 0 0 0\n");
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::NoTriangles { .. }), "{e:?}");
    assert!(
        msg.contains("no triangles") && msg.contains("no `f` faces"),
        "{msg}"
    );

    let p = write_file(dir.path(), "header_only.stl", ascii_stl(&[]).as_bytes());
    let (e, _) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::NoTriangles { .. }), "{e:?}");
}

#[test]
fn truncated_binary_stl_says_declared_and_present() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("truncated.stl");
    write_binary_stl(&p, &unit_cube()).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..84 + 50 * 12 - 30]).unwrap();
    let (e, msg) = load_err(&p, &strict());
    assert!(
        matches!(
            e,
            MeshError::TruncatedBinaryStl {
                declared: 12,
                present: 11,
                expected_bytes: 684,
                actual_bytes: 654,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        msg.contains("declares 12 triangles")
            && msg.contains("654 bytes")
            && msg.contains("11 whole"),
        "{msg}"
    );

    let p = write_file(dir.path(), "short.stl", &[1u8, 2, 3, 0, 5]);
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::NotStl { .. }), "{e:?}");
    assert!(msg.contains("84-byte"), "{msg}");

    let p = write_file(
        dir.path(),
        "text.stl",
        b"this is just a note about a mesh\n",
    );
    let (e, _) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::NotStl { .. }), "{e:?}");
}

#[test]
fn nan_vertex_in_ascii_stl() {
    let dir = tempfile::tempdir().unwrap();
    let text = ascii_stl(&soup(&unit_cube()));
    // line 1 solid, then 7 lines per facet: facet 3's vertex 1 is on line 1 + 3*7 + 4 = 26
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    assert!(lines[25].trim_start().starts_with("vertex"));
    lines[25] = "      vertex nan 0 1".into();
    let p = write_file(dir.path(), "nan_vertex.stl", lines.join("\n").as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::NonFiniteVertex { .. }), "{e:?}");
    assert!(
        msg.contains("vertex 1 of triangle 3 (line 26)")
            && msg.contains("non-finite")
            && msg.contains("NaN"),
        "{msg}"
    );

    // finite in the file, infinite after scaling
    let big = scaled(&soup(&unit_cube()), 1e308);
    let p = write_file(dir.path(), "huge.stl", ascii_stl(&big).as_bytes());
    let opts = MeshImportOptions {
        scale: 10.0,
        fix_winding: true,
        require_closed: false,
    };
    let (e, msg) = load_err(&p, &opts);
    assert!(matches!(e, MeshError::NonFiniteVertex { .. }), "{e:?}");
    assert!(msg.contains("after scaling by 10"), "{msg}");
}

#[test]
fn ascii_stl_syntax_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = ascii_stl(&soup(&unit_cube()));
    let bad = text.replacen("      vertex", "      vertx", 5); // 5th vertex: facet 1, line 1 + 7 + 4
    let bad = bad.replacen("      vertx", "      vertex", 4);
    let p = write_file(dir.path(), "typo.stl", bad.as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::StlSyntax { line: 12, .. }), "{e:?}");
    assert!(msg.contains("line 12") && msg.contains("`vertx`"), "{msg}");

    let cut: String = text.lines().take(10).collect::<Vec<_>>().join("\n");
    let p = write_file(dir.path(), "cut.stl", cut.as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::StlSyntax { .. }), "{e:?}");
    assert!(
        msg.contains("end of file inside the facet that starts on line 9"),
        "{msg}"
    );

    let bad = text.replacen("vertex 0.0 0.0 0.0", "vertex 0.0 zero 0.0", 1);
    let p = write_file(dir.path(), "word.stl", bad.as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::StlSyntax { .. }), "{e:?}");
    assert!(
        msg.contains("expected a number") && msg.contains("`zero`"),
        "{msg}"
    );
}

#[test]
fn degenerate_triangles_report_the_first_and_the_count() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris.push([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]); // repeated vertex
    tris.push([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]]); // collinear
    let p = write_file(dir.path(), "degenerate.stl", ascii_stl(&tris).as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(
        matches!(
            e,
            MeshError::Degenerate {
                first: 12,
                count: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        msg.contains("2 degenerate")
            && msg.contains("triangle 12 (line 86)")
            && msg.contains("same vertex"),
        "{msg}"
    );
}

#[test]
fn open_cube_reports_its_boundary() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    tris.drain(8..10); // no top face
    let p = write_file(dir.path(), "open_cube.stl", ascii_stl(&tris).as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(
        matches!(
            e,
            MeshError::OpenMesh {
                boundary_edges: 4,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        msg.contains("not closed") && msg.contains("4 boundary edge(s)"),
        "{msg}"
    );
    if let MeshError::OpenMesh {
        edge_coordinates_m, ..
    } = e
    {
        assert!(edge_coordinates_m.iter().all(|p| p[2] == 1.0)); // on the missing top
    }
}

#[test]
fn three_triangles_on_one_edge_is_non_manifold() {
    let dir = tempfile::tempdir().unwrap();
    let mut tris = soup(&unit_cube());
    // a fin on the bottom front edge (0,0,0)-(1,0,0)
    tris.push([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, -1.0, -0.5]]);
    let p = write_file(dir.path(), "fin.stl", ascii_stl(&tris).as_bytes());
    let (e, msg) = load_err(&p, &strict());
    match &e {
        MeshError::NonManifold {
            edges,
            triangles,
            edge_coordinates_m,
            ..
        } => {
            assert_eq!(*edges, 1);
            assert_eq!(triangles.len(), 3);
            assert!(triangles.contains(&12));
            let mut ends = *edge_coordinates_m;
            ends.sort_by(|a, b| a[0].total_cmp(&b[0]));
            assert_eq!(ends, [[0.0; 3], [1.0, 0.0, 0.0]]);
        }
        _ => panic!("{e:?}"),
    }
    assert!(
        msg.contains("not manifold") && msg.contains("more than two triangles"),
        "{msg}"
    );
}

#[test]
fn unknown_extension_lists_the_allowed_ones() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_file(dir.path(), "cube.ply", b"ply\n");
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::UnknownExtension { .. }), "{e:?}");
    assert!(
        msg.contains("`.ply`") && msg.contains(".stl") && msg.contains(".obj"),
        "{msg}"
    );
    let p = write_file(dir.path(), "cube", b"");
    let (_, msg) = load_err(&p, &strict());
    assert!(msg.contains("no extension"), "{msg}");
}

#[test]
fn obj_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let cube = unit_cube();
    let obj = dir.path().join("cube.obj");
    write_obj(&obj, &cube).unwrap();
    let good = std::fs::read_to_string(&obj).unwrap();
    // header, 24 v lines, then faces from line 26
    let bad = good.replacen("f 1 2 4\n", "f 1 2 99\n", 1);
    assert_ne!(bad, good);
    let p = write_file(dir.path(), "bad_index.obj", bad.as_bytes());
    let (e, msg) = load_err(&p, &strict());
    assert!(
        matches!(
            e,
            MeshError::ObjIndex {
                line: 26,
                index: 99,
                vertex_count: 24,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        msg.contains("line 26") && msg.contains("vertex index 99") && msg.contains("24 vertices"),
        "{msg}"
    );

    let p = write_file(
        dir.path(),
        "zero_index.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    );
    let (e, msg) = load_err(&p, &strict());
    assert!(
        matches!(
            e,
            MeshError::ObjIndex {
                line: 4,
                index: 0,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(msg.contains("start at 1"), "{msg}");

    let p = write_file(
        dir.path(),
        "neg_index.obj",
        b"v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
    );
    let (e, _) = load_err(&p, &strict());
    assert!(
        matches!(
            e,
            MeshError::ObjIndex {
                line: 3,
                index: -3,
                vertex_count: 2,
                ..
            }
        ),
        "{e:?}"
    );

    let p = write_file(dir.path(), "bad_number.obj", b"v 0 0 0\nv 1 two 0\n");
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::ObjSyntax { line: 2, .. }), "{e:?}");
    assert!(msg.contains("`two`"), "{msg}");

    let p = write_file(
        dir.path(),
        "bad_face.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
    );
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::ObjSyntax { line: 4, .. }), "{e:?}");
    assert!(msg.contains("at least 3 vertices"), "{msg}");

    let p = write_file(dir.path(), "garbage.obj", b"v 0 0 0\nhello world\n");
    let (e, msg) = load_err(&p, &strict());
    assert!(matches!(e, MeshError::ObjSyntax { line: 2, .. }), "{e:?}");
    assert!(msg.contains("unknown statement `hello`"), "{msg}");
}

#[test]
fn invalid_scale_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("cube.stl");
    write_binary_stl(&p, &unit_cube()).unwrap();
    for scale in [0.0, -1.0, f64::NAN] {
        let opts = MeshImportOptions {
            scale,
            fix_winding: true,
            require_closed: false,
        };
        let (e, _) = load_err(&p, &opts);
        assert!(matches!(e, MeshError::InvalidScale { .. }), "{e:?}");
    }
}
