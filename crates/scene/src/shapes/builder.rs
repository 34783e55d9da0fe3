//! An indexed triangle mesh under construction: vertices shared by their exact coordinates,
//! quads split into two triangles, triangles with a repeated corner (a quad collapsed onto an
//! axis) left out.

use std::collections::HashMap;

use sandhopper_rft::mesh::TriMesh;

/// Vertices shared by their exact coordinates (the generators compute a shared corner by the
/// same expression, so it has the same bits).
#[derive(Debug, Default)]
pub(crate) struct Builder {
    vertices: Vec<[f64; 3]>,
    index: HashMap<[u64; 3], u32>,
    triangles: Vec<[u32; 3]>,
}

impl Builder {
    /// The index of the vertex at `p` (`-0.0` and `0.0` are the same point).
    pub(crate) fn vertex(&mut self, p: [f64; 3]) -> u32 {
        let p = p.map(|c| c + 0.0);
        let key = p.map(f64::to_bits);
        let next = self.vertices.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.vertices.push(p);
            next
        })
    }

    /// A triangle `a, b, c`, counter-clockwise seen from outside; left out when two corners
    /// are the same vertex.
    pub(crate) fn triangle(&mut self, a: u32, b: u32, c: u32) {
        if a != b && b != c && a != c {
            self.triangles.push([a, b, c]);
        }
    }

    /// A quad `a, b, c, d`, counter-clockwise seen from outside, as `(a, b, c)` and `(a, c, d)`.
    pub(crate) fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }

    /// The same with corner positions.
    pub(crate) fn quad_at(&mut self, q: [[f64; 3]; 4]) {
        let [a, b, c, d] = q.map(|p| self.vertex(p));
        self.quad(a, b, c, d);
    }

    /// The mesh, shifted so that the centre of its bounding box is the origin.
    pub(crate) fn finish_centred(mut self) -> TriMesh {
        let (lo, hi) = bounds(&self.vertices);
        let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
        for p in &mut self.vertices {
            for i in 0..3 {
                p[i] -= c[i];
            }
        }
        TriMesh {
            vertices: self.vertices,
            triangles: self.triangles,
        }
    }
}

fn bounds(v: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in v {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (lo, hi)
}
