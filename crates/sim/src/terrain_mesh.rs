//! The free surface as a triangle mesh, for viewers (the viewer crate only logs it).
//!
//! A heightfield is drawn over its whole extent, from its nodes (every `stride`-th node, at most
//! [`MAX_SIDE`] along each side); a hillside as a square patch of `2 half_m` centred under the
//! start, [`PLANE_CELLS`] cells a side. World coordinates, m; triangles wound counter-clockwise
//! seen from above (normals up).

use sandhopper_rft::terrain::{Surface, Terrain};

/// At most this many nodes along a side of a drawn heightfield.
pub const MAX_SIDE: usize = 256;
/// Cells along a side of a drawn hillside patch.
pub const PLANE_CELLS: usize = 20;

/// A surface patch to draw.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TerrainMesh {
    /// World, m.
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

/// A regular grid of `nx x ny` points `(x(i), y(j))` at the surface's height, two triangles
/// per cell.
fn grid(
    t: &Terrain,
    nx: usize,
    ny: usize,
    x: impl Fn(usize) -> f64,
    y: impl Fn(usize) -> f64,
) -> TerrainMesh {
    let mut m = TerrainMesh::default();
    for j in 0..ny {
        for i in 0..nx {
            let (px, py) = (x(i), y(j));
            m.vertices.push([px, py, t.height_m(px, py)]);
        }
    }
    let id = |i: usize, j: usize| (j * nx + i) as u32;
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            m.triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            m.triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    m
}

/// The surface to draw: a heightfield's extent, or a patch of half-size `half_m` centred on
/// `centre` (`x, y`, m) for a plane. `None` for the flat bed (viewers draw it themselves).
pub fn terrain_mesh(t: &Terrain, centre: [f64; 2], half_m: f64) -> Option<TerrainMesh> {
    match &t.surface {
        Surface::Plane(p) if p.is_flat() && t.extent_m.is_none() => None,
        Surface::Field(h) => {
            let [nx, ny] = h.nodes();
            let stride = nx.max(ny).div_ceil(MAX_SIDE).max(1);
            let (o, c) = (h.origin_m(), h.cell_m());
            // Every `stride`-th node, and the last one.
            let pick = |n: usize| -> Vec<usize> {
                let mut v: Vec<usize> = (0..n).step_by(stride).collect();
                if v.last() != Some(&(n - 1)) {
                    v.push(n - 1);
                }
                v
            };
            let (xi, yj) = (pick(nx), pick(ny));
            Some(grid(
                t,
                xi.len(),
                yj.len(),
                |i| o[0] + xi[i] as f64 * c,
                |j| o[1] + yj[j] as f64 * c,
            ))
        }
        Surface::Plane(_) => {
            let [lo, hi] = t.extent_m.unwrap_or([
                [centre[0] - half_m, centre[1] - half_m],
                [centre[0] + half_m, centre[1] + half_m],
            ]);
            let n = PLANE_CELLS + 1;
            let step = |a: f64, b: f64| move |i: usize| a + (b - a) * i as f64 / PLANE_CELLS as f64;
            Some(grid(t, n, n, step(lo[0], hi[0]), step(lo[1], hi[1])))
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use sandhopper_rft::terrain::{Heightfield, Plane};

    /// The flat bed draws nothing; a hillside patch lies on the plane, normals up; a
    /// heightfield's mesh has its nodes.
    #[test]
    fn meshes_follow_the_surface() {
        assert!(terrain_mesh(&Terrain::flat(0.0), [0.0; 2], 1.0).is_none());
        let p = Plane::hillside(0.1, 0.3, 0.5);
        let m = terrain_mesh(&Terrain::plane(p), [0.2, -0.1], 0.5).unwrap();
        assert_eq!(m.vertices.len(), 21 * 21);
        assert_eq!(m.triangles.len(), 2 * 20 * 20);
        for v in &m.vertices {
            assert!((v[2] - p.height_m(v[0], v[1])).abs() < 1e-15);
        }
        let t = m.triangles[0].map(|k| m.vertices[k as usize]);
        let nz =
            (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]);
        assert!(nz > 0.0);
        let hf =
            Heightfield::new(3, 2, 0.1, [0.0, 0.0], vec![0.0, 0.01, 0.02, 0.0, 0.0, 0.03]).unwrap();
        let m = terrain_mesh(&Terrain::heightfield(hf), [0.0; 2], 1.0).unwrap();
        assert_eq!(m.vertices[5], [0.2, 0.1, 0.03]);
        assert_eq!(m.triangles.len(), 4);
    }
}
