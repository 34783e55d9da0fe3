//! Facets of a mesh in the body frame, as the kernel reads them (structure of arrays).

use super::bounds::{BodyBox, GROUP, VERTEX_GROUP};
use super::scratch::BLOCK;
use crate::mesh::TriMesh;
use crate::vec3::{cross, norm, sub};

/// Facets of a mesh in the body frame, as structure of arrays.
///
/// The loop reads each facet's three corners from `corners` (one array per coordinate of each
/// corner, indexed by facet: no gather through vertex indices, and the depths of a block of
/// facets are computed several facets wide); the shared vertices and the index triples are
/// kept for callers.
#[derive(Debug, Clone, Default)]
pub struct FacetMesh {
    /// Shared vertices, body frame, m.
    pub(crate) vertices: Vec<[f64; 3]>,
    /// Vertex indices of each facet.
    pub(crate) tri: Vec<[u32; 3]>,
    /// The three corners of the facets, body frame, m: `corners[3 k + c][i]` is coordinate `c`
    /// of corner `k` of facet `i`.
    pub(crate) corners: [Vec<f64>; 9],
    /// Per block of [`BLOCK`] facets, a sphere holding all their corners (centre, radius),
    /// body frame, m: a block whose sphere is clear of the sand is skipped whole.
    pub(crate) block_sphere: Vec<([f64; 3], f64)>,
    /// Per block, and per group of [`GROUP`] facets, a box holding all their corners (the
    /// tests on a plane surface: `kernel/bounds.rs`).
    pub(crate) block_box: Vec<BodyBox>,
    pub(crate) group_box: Vec<BodyBox>,
    /// Per group of [`VERTEX_GROUP`] shared vertices, a box holding them.
    pub(crate) vertex_box: Vec<BodyBox>,
    /// The shared vertices again, one array per coordinate (for the deepest-vertex pass).
    pub(crate) vertex_cols: [Vec<f64>; 3],
    /// Per facet, its (class) normal `n` and `c x n` with `c` its centroid, body frame: the
    /// normal speed at the centroid is `n . v0 + omega . (c x n)` for the velocity field
    /// `v(p) = v0 + omega x p`, several facets wide (a conservative first test of the leading
    /// rule).
    pub(crate) lead_cols: [Vec<f32>; 6],
    /// Per facet, its class normal, one array per coordinate (read by the dense path, several
    /// facets wide: see `ChunkJob::dense_block`).
    pub(crate) normal_cols: [Vec<f64>; 3],
    /// Area of each facet, m^2.
    pub(crate) area: Vec<f64>,
    /// Index of each facet's normal in `class_normals` (facets whose normals agree to 1e-9).
    /// The kernel uses the class normal for every facet (zero for a degenerate facet).
    pub(crate) class: Vec<u32>,
    /// One outward unit normal per class (that of its first facet).
    pub(crate) class_normals: Vec<[f64; 3]>,
    /// Lowest and highest body-frame vertex, for quick rejection by the caller.
    pub(crate) bbox: ([f64; 3], [f64; 3]),
    pub(crate) radius_m: f64,
}

impl FacetMesh {
    /// Convert a triangle mesh; zero-area triangles get a zero normal and never load.
    pub fn from_trimesh(mesh: &TriMesh) -> Self {
        let mut fm = FacetMesh {
            vertices: mesh.vertices.clone(),
            tri: mesh.triangles.clone(),
            bbox: mesh.bounding_box(),
            ..Default::default()
        };
        let mut classes: std::collections::HashMap<[i64; 3], u32> = Default::default();
        for t in &mesh.triangles {
            let p = t.map(|i| mesh.vertices[i as usize]);
            let nn = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let l = norm(nn);
            let n = if l > 0.0 {
                [nn[0] / l, nn[1] / l, nn[2] / l]
            } else {
                [0.0; 3]
            };
            fm.area.push(0.5 * l);
            for (j, col) in fm.corners.iter_mut().enumerate() {
                col.push(p[j / 3][j % 3]);
            }
            let key = n.map(|c| (c * 1e9).round() as i64);
            let next = fm.class_normals.len() as u32;
            let id = *classes.entry(key).or_insert(next);
            if id == next {
                fm.class_normals.push(n);
            }
            fm.class.push(id);
        }
        for (i, &cl) in fm.class.iter().enumerate() {
            let n = fm.class_normals[cl as usize];
            let c = [0, 1, 2].map(|k| {
                (fm.corners[k][i] + fm.corners[3 + k][i] + fm.corners[6 + k][i]) * (1.0 / 3.0)
            });
            let q = cross(c, n);
            for k in 0..3 {
                fm.normal_cols[k].push(n[k]);
                fm.lead_cols[k].push(n[k] as f32);
                fm.lead_cols[3 + k].push(q[k] as f32);
            }
        }
        for b in 0..fm.area.len().div_ceil(BLOCK) {
            let r = b * BLOCK..((b + 1) * BLOCK).min(fm.area.len());
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for i in r.clone() {
                for j in 0..9 {
                    let x = fm.corners[j][i];
                    lo[j % 3] = lo[j % 3].min(x);
                    hi[j % 3] = hi[j % 3].max(x);
                }
            }
            let centre = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
            let mut radius: f64 = 0.0;
            for i in r {
                for k in 0..3 {
                    let p = [0, 1, 2].map(|c| fm.corners[3 * k + c][i]);
                    radius = radius.max(norm(sub(p, centre)));
                }
            }
            // Widened far beyond round-off, so that a skipped block certainly has every
            // corner at or above the surface as the loop would compute it.
            let radius = radius + 1e-9 * (norm(centre) + radius) + 1e-300;
            fm.block_sphere.push((centre, radius));
        }
        let n = fm.area.len();
        let corners_of = |r: std::ops::Range<usize>| {
            let c = &fm.corners;
            r.flat_map(move |i| {
                (0..3).map(move |k| [c[3 * k][i], c[3 * k + 1][i], c[3 * k + 2][i]])
            })
        };
        fm.block_box = (0..n.div_ceil(BLOCK))
            .map(|b| BodyBox::around(corners_of(b * BLOCK..((b + 1) * BLOCK).min(n))))
            .collect();
        fm.group_box = (0..n.next_multiple_of(BLOCK) / GROUP)
            .map(|g| BodyBox::around(corners_of((g * GROUP).min(n)..((g + 1) * GROUP).min(n))))
            .collect();
        fm.vertex_box = mesh
            .vertices
            .chunks(VERTEX_GROUP)
            .map(|vs| BodyBox::around(vs.iter().copied()))
            .collect();
        for v in &mesh.vertices {
            for k in 0..3 {
                fm.vertex_cols[k].push(v[k]);
            }
        }
        // Pad the per-facet columns to whole blocks (zero facets, never visited: the loop only
        // visits facets below the surface, and lanes past the end count as above), so that a
        // block's columns can be read as arrays without bounds checks.
        let padded = fm.area.len().next_multiple_of(BLOCK);
        for col in fm.corners.iter_mut().chain(fm.normal_cols.iter_mut()) {
            col.resize(padded, 0.0);
        }
        for col in fm.lead_cols.iter_mut() {
            col.resize(padded, 0.0);
        }
        fm.area.resize(padded, 0.0);
        fm.class.resize(padded, 0);
        fm.radius_m = mesh.vertices.iter().map(|v| norm(*v)).fold(0.0, f64::max);
        fm
    }

    /// Number of facets.
    pub fn len(&self) -> usize {
        self.tri.len()
    }
    pub fn is_empty(&self) -> bool {
        self.tri.is_empty()
    }
    /// Body-frame bounding box `(min, max)`, m.
    pub fn bounding_box(&self) -> ([f64; 3], [f64; 3]) {
        self.bbox
    }
    /// Largest distance of a vertex from the body origin, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }
    /// Shared vertices in the body frame, m.
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }
    /// Body-frame vertices of facet `i`.
    pub fn facet_vertices(&self, i: usize) -> [[f64; 3]; 3] {
        self.tri[i].map(|k| self.vertices[k as usize])
    }
}
