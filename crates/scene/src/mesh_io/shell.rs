//! A thin shell from an open surface (`stepper.open_surface = "thin-shell"`): a single-sided
//! sheet (a CAD surface, no thickness) becomes a closed, outward solid of thickness `t`.
//!
//! Each vertex `v` with unit normal `n` (the area-weighted mean of its facets' normals) gives
//! `v + n t/2` on the front sheet and `v - n t/2` on the back sheet; the front keeps the
//! surface's winding, the back is reversed, and each boundary edge gets a wall of two
//! triangles, wound so that every edge of the result is traversed once each way (balanced:
//! closed and oriented). For a flat sheet of area `A` the shell's volume is `A t` exactly;
//! for a curved one it is `A t` up to `O(t^3 / R^2)` (the two sheets are offsets of the
//! surface). `t` must be small beside the surface's radii of curvature and features (else the
//! sheets cross).

use std::collections::HashMap;

use sandhopper_rft::mesh::TriMesh;

use super::vec::{cross, norm, sub};

/// The closed shell of thickness `thickness_m` around the oriented surface `mesh`, or why not
/// (an edge shared by more than two triangles or traversed twice the same way, a vertex whose
/// facets' normals cancel, a surface that is already closed).
pub fn thin_shell(mesh: &TriMesh, thickness_m: f64) -> Result<TriMesh, String> {
    if !(thickness_m.is_finite() && thickness_m > 0.0) {
        return Err(format!(
            "a shell thickness that is finite and > 0, got {thickness_m}"
        ));
    }
    let nv = mesh.vertices.len();
    let mut normal = vec![[0.0f64; 3]; nv];
    let mut uses: HashMap<(u32, u32), i32> = HashMap::new();
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let n = cross(sub(b, a), sub(c, a)); // twice the area times the unit normal
        for &i in t {
            for k in 0..3 {
                normal[i as usize][k] += n[k];
            }
        }
        for k in 0..3 {
            let (p, q) = (t[k], t[(k + 1) % 3]);
            *uses.entry((p, q)).or_default() += 1;
        }
    }
    let mut boundary: Vec<(u32, u32)> = Vec::new();
    for (&(p, q), &n) in &uses {
        let back = uses.get(&(q, p)).copied().unwrap_or(0);
        if n > 1 || back > 1 {
            return Err(format!(
                "an oriented sheet: the edge between vertices {p} and {q} is used by more than two triangles or twice the same way"
            ));
        }
        if back == 0 {
            boundary.push((p, q));
        }
    }
    if boundary.is_empty() {
        return Err("an open surface (this one is closed; it needs no thin shell)".into());
    }
    boundary.sort_unstable();
    let half = 0.5 * thickness_m;
    let mut vertices = Vec::with_capacity(2 * nv);
    for side in [1.0, -1.0] {
        for (i, (v, n)) in mesh.vertices.iter().zip(&normal).enumerate() {
            let l = norm(*n);
            if l.is_nan() || l <= 0.0 {
                return Err(format!(
                    "a surface whose every vertex has a normal (the facets around vertex {i} cancel, or it is in no facet)"
                ));
            }
            vertices.push([0, 1, 2].map(|k| v[k] + side * half * n[k] / l));
        }
    }
    let off = nv as u32;
    let mut triangles = Vec::with_capacity(2 * mesh.triangles.len() + 2 * boundary.len());
    triangles.extend(mesh.triangles.iter().copied());
    triangles.extend(
        mesh.triangles
            .iter()
            .map(|t| [t[1] + off, t[0] + off, t[2] + off]),
    );
    for (p, q) in boundary {
        // The front traverses p -> q, the back q' -> p': the wall q, p, p', q' closes both.
        triangles.push([q, p, p + off]);
        triangles.push([q, p + off, q + off]);
    }
    TriMesh::new(vertices, triangles).map_err(|e| e.to_string())
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::mesh_io::mass::mass_properties;
    use crate::mesh_io::topology::balanced;

    /// A flat `a x b` sheet in the plane z = 0, facing +z, split into `n x n` squares.
    fn sheet(a: f64, b: f64, n: usize) -> TriMesh {
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                v.push([a * i as f64 / n as f64, b * j as f64 / n as f64, 0.0]);
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        TriMesh::new(v, t).unwrap()
    }

    /// A flat sheet of area `A` becomes a closed box of volume `A t` centred on it.
    #[test]
    fn flat_sheet_becomes_a_closed_slab_of_volume_area_times_thickness() {
        let (a, b, t) = (0.06, 0.04, 0.002);
        let s = thin_shell(&sheet(a, b, 4), t).unwrap();
        assert!(balanced(s.triangles.iter()));
        let mp = mass_properties(&s, 1.0).unwrap();
        let v = a * b * t;
        assert!(
            (mp.volume_m3 - v).abs() < 1e-12 * v,
            "{} vs {v}",
            mp.volume_m3
        );
        let c = mp.center_of_mass_m;
        assert!(
            (c[0] - a / 2.0).abs() < 1e-15 && (c[1] - b / 2.0).abs() < 1e-15 && c[2].abs() < 1e-15
        );
        // Inertia of the a x b x t box.
        let izz = v * (a * a + b * b) / 12.0;
        assert!((mp.inertia_about_com_kg_m2[2][2] - izz).abs() < 1e-12 * izz);
    }

    #[test]
    fn closed_surfaces_and_bad_thickness_are_refused() {
        let closed = TriMesh::subdivided_box([0.1, 0.1, 0.1], [1, 1, 1]).unwrap();
        let welded = {
            // Weld the box's repeated corners so that it is closed as an indexed mesh.
            let mut v: Vec<[f64; 3]> = Vec::new();
            let t = closed
                .triangles
                .iter()
                .map(|t| {
                    t.map(|i| {
                        let p = closed.vertices[i as usize];
                        match v.iter().position(|q| *q == p) {
                            Some(k) => k as u32,
                            None => {
                                v.push(p);
                                (v.len() - 1) as u32
                            }
                        }
                    })
                })
                .collect();
            TriMesh::new(v, t).unwrap()
        };
        assert!(thin_shell(&welded, 0.001).unwrap_err().contains("closed"));
        assert!(thin_shell(&sheet(1.0, 1.0, 1), 0.0).is_err());
        assert!(thin_shell(&sheet(1.0, 1.0, 1), f64::NAN).is_err());
    }
}
