//! Shared by the mesh import tests: the unit cube, triangle soups, file writers, the strict
//! import options and the cube's closed-form checks.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::{cross, dot, sub};
use sandhopper_scene::mesh_io::*;

pub type Tri = [[f64; 3]; 3];

pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/meshes")
        .join(name)
}

pub fn shipped_wedge_foot() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/meshes/wedge_foot.stl")
}

pub fn strict() -> MeshImportOptions {
    MeshImportOptions {
        scale: 1.0,
        fix_winding: false,
        require_closed: true,
    }
}

/// Unit cube [0, 1]^3, 12 outward triangles; faces in the order +x, -x, +y, -y, +z, -z
/// (two triangles each, so the top face is triangles 8 and 9).
pub fn unit_cube() -> TriMesh {
    let mut m = TriMesh::subdivided_box([1.0; 3], [1; 3]).unwrap();
    for v in &mut m.vertices {
        *v = v.map(|c| c + 0.5);
    }
    m
}

pub fn soup(m: &TriMesh) -> Vec<Tri> {
    m.triangles
        .iter()
        .map(|t| t.map(|i| m.vertices[i as usize]))
        .collect()
}

pub fn scaled(tris: &[Tri], s: f64) -> Vec<Tri> {
    tris.iter().map(|t| t.map(|p| p.map(|c| c * s))).collect()
}

pub fn flipped(t: Tri) -> Tri {
    [t[0], t[2], t[1]]
}

pub fn ascii_stl(tris: &[Tri]) -> String {
    let mut s = String::from("solid test\n");
    for t in tris {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for p in t {
            writeln!(s, "      vertex {:?} {:?} {:?}", p[0], p[1], p[2]).unwrap();
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid test\n");
    s
}

pub fn mesh_of(tris: &[Tri]) -> TriMesh {
    let vertices: Vec<[f64; 3]> = tris.iter().flatten().copied().collect();
    let triangles = (0..tris.len() as u32)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
    TriMesh::new(vertices, triangles).unwrap()
}

pub fn write_file(dir: &Path, name: &str, content: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

pub fn load_err(path: &Path, opts: &MeshImportOptions) -> (MeshError, String) {
    let e = load_mesh(path, opts).expect_err("the import should fail");
    let msg = e.to_string();
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    assert!(msg.contains(&name), "message does not name the file: {msg}");
    (e, msg)
}

pub fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

pub fn assert_cube(m: &ImportedMesh) {
    assert_eq!(m.vertex_count, 8);
    assert_eq!(m.facet_count, 12);
    assert!(
        (m.volume_m3().unwrap() - 1.0).abs() < 1e-12,
        "volume {}",
        m.volume_m3().unwrap()
    );
    assert_eq!(m.bounding_box_m, ([0.0; 3], [1.0; 3]));
    let p = mass_properties_for_mass(&m.mesh, 1.0).unwrap();
    assert!((p.volume_m3 - 1.0).abs() < 1e-12);
    assert!((p.mass_kg - 1.0).abs() < 1e-12);
    for k in 0..3 {
        assert!((p.center_of_mass_m[k] - 0.5).abs() < 1e-12);
        for j in 0..3 {
            // side 1, mass 1: I = m (a^2 + a^2) / 12 = 1/6 on the diagonal, 0 off it.
            let want = if j == k { 1.0 / 6.0 } else { 0.0 };
            let got = p.inertia_about_com_kg_m2[k][j];
            assert!((got - want).abs() < 1e-12, "I[{k}][{j}] = {got}");
        }
    }
    // Outward: every facet normal points away from the centre.
    for t in &m.mesh.triangles {
        let [a, b, c] = t.map(|i| m.mesh.vertices[i as usize]);
        let n = cross(sub(b, a), sub(c, a));
        let cen = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0 - 0.5);
        assert!(dot(n, cen) > 0.0, "inward facet {t:?}");
    }
}

pub fn solid_volume(m: &ImportedMesh) -> f64 {
    match &m.enclosure {
        Enclosure::Solid { volume_m3 } => *volume_m3,
        Enclosure::NoSolid { reason } => panic!("no solid: {reason}"),
    }
}
