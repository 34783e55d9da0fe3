//! The sand's free surface: a plane (the flat bed, or a hillside) or a heightfield, and the
//! depth below it. One place answers "surface height and depth at (x, y)" for the kernel, the
//! simulation's step control, landing detection and a multi-hop traverse alike.
//!
//! | quantity | symbol | unit | convention |
//! |---|---|---|---|
//! | surface height over the point `(x, y)` | `s(x, y)` | m | world `z`, `+z` up |
//! | depth of a point `p` | `s(p_x, p_y) - p_z` | m | **vertical**, positive below the surface |
//! | plane | `s = z0 + g_x x + g_y y` | m | gradient `(g_x, g_y)`, dimensionless |
//! | heightfield | nodes `h[j][i]` at `(x0 + i c, y0 + j c)` | m | bilinear between nodes |
//!
//! Depth is measured **vertically**, along gravity, not along the surface normal: RFT's
//! stresses are hydrostatic-like, `~ rho g z` with `z` the height of sand above the element
//! (Li et al. 2013; Agarwal et al. 2023, `xi_n = rho_c g f(mu)`), and the column of sand above
//! a point is vertical. `docs/physics/terrain.md` argues this and its limits.
//!
//! On a plane the depth of a point of a body is affine in its position, so the kernel's
//! clipping (linear corner depths) is exact. On a heightfield the kernel takes the depths of a
//! facet's corners from the bilinear surface and clips the facet linearly between them: the
//! error is that of the linear interpolant of `s` over a facet and vanishes with refinement.
//! Outside the heightfield's extent the surface is extended by its nearest edge value; the
//! simulation stops a body before it gets there.

use crate::RftError;
use std::sync::Arc;

/// A plane surface `s(x, y) = z0 + g_x x + g_y y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Height at `x = y = 0`, m.
    pub z0_m: f64,
    /// `(ds/dx, ds/dy)`, dimensionless.
    pub gradient: [f64; 2],
}

impl Plane {
    /// A hillside through `(0, 0, z0)` of slope `slope_rad` from horizontal, going down
    /// towards the azimuth `downhill_azimuth_rad` (from `+x`, counter-clockwise seen from
    /// above): `s = z0 - tan(slope) (cos(az) x + sin(az) y)`.
    pub fn hillside(z0_m: f64, slope_rad: f64, downhill_azimuth_rad: f64) -> Plane {
        let t = slope_rad.tan();
        Plane {
            z0_m,
            gradient: [
                -t * downhill_azimuth_rad.cos(),
                -t * downhill_azimuth_rad.sin(),
            ],
        }
    }

    #[inline(always)]
    pub fn height_m(&self, x: f64, y: f64) -> f64 {
        self.z0_m + self.gradient[0] * x + self.gradient[1] * y
    }

    /// Whether the plane is horizontal (the gradient is exactly zero).
    pub fn is_flat(&self) -> bool {
        self.gradient == [0.0; 2]
    }
}

/// A grid of heights, bilinear between its nodes.
///
/// Node `(i, j)` (`0 <= i < nx`, `0 <= j < ny`) is at `(x0 + i c, y0 + j c)` with height
/// `heights_m[j * nx + i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Heightfield {
    nx: usize,
    ny: usize,
    cell_m: f64,
    origin_m: [f64; 2],
    heights_m: Vec<f64>,
}

impl Heightfield {
    /// A heightfield of `nx` by `ny` nodes (at least 2 by 2), row `j` of `heights_m` (row-major,
    /// `nx` per row) at `y = origin_m[1] + j cell_m`.
    pub fn new(
        nx: usize,
        ny: usize,
        cell_m: f64,
        origin_m: [f64; 2],
        heights_m: Vec<f64>,
    ) -> Result<Heightfield, RftError> {
        let bad = |reason: String| Err(RftError::InvalidTerrain { reason });
        if nx < 2 || ny < 2 {
            return bad(format!(
                "a heightfield needs at least 2 x 2 nodes, got {nx} x {ny}"
            ));
        }
        if nx.checked_mul(ny) != Some(heights_m.len()) {
            return bad(format!(
                "{nx} x {ny} nodes need {} heights, got {}",
                nx.saturating_mul(ny),
                heights_m.len()
            ));
        }
        if !(cell_m.is_finite() && cell_m > 0.0) {
            return bad(format!(
                "the cell size must be a finite number > 0, got {cell_m}"
            ));
        }
        if !origin_m.iter().all(|v| v.is_finite()) {
            return bad(format!("the origin must be finite, got {origin_m:?}"));
        }
        if let Some(k) = heights_m.iter().position(|h| !h.is_finite()) {
            return bad(format!(
                "height at row {}, column {} is not a finite number ({})",
                k / nx + 1,
                k % nx + 1,
                heights_m[k]
            ));
        }
        Ok(Heightfield {
            nx,
            ny,
            cell_m,
            origin_m,
            heights_m,
        })
    }

    pub fn nodes(&self) -> [usize; 2] {
        [self.nx, self.ny]
    }
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }
    pub fn origin_m(&self) -> [f64; 2] {
        self.origin_m
    }
    /// The heights, row-major (`nx` per row), m.
    pub fn heights_m(&self) -> &[f64] {
        &self.heights_m
    }
    /// Height of node `(i, j)`, m.
    pub fn node_m(&self, i: usize, j: usize) -> f64 {
        self.heights_m[j * self.nx + i]
    }
    /// Lowest and highest corner of the extent, `[x, y]`, m.
    pub fn extent_m(&self) -> [[f64; 2]; 2] {
        let o = self.origin_m;
        [
            o,
            [
                o[0] + (self.nx - 1) as f64 * self.cell_m,
                o[1] + (self.ny - 1) as f64 * self.cell_m,
            ],
        ]
    }

    /// Whether every node has the same height (then the surface is that flat plane).
    pub fn constant_height(&self) -> Option<f64> {
        let h0 = self.heights_m[0];
        self.heights_m.iter().all(|h| *h == h0).then_some(h0)
    }

    /// Cell index and offset in `[0, 1]` along one axis (clamped to the extent).
    #[inline(always)]
    fn locate(&self, v: f64, o: f64, n: usize) -> (usize, f64) {
        let f = ((v - o) / self.cell_m).clamp(0.0, (n - 1) as f64);
        let i = (f as usize).min(n - 2);
        (i, f - i as f64)
    }

    /// Bilinear height at `(x, y)`, m (edge values beyond the extent).
    #[inline(always)]
    pub fn height_m(&self, x: f64, y: f64) -> f64 {
        let (i, tx) = self.locate(x, self.origin_m[0], self.nx);
        let (j, ty) = self.locate(y, self.origin_m[1], self.ny);
        let k = j * self.nx + i;
        let h = &self.heights_m;
        let (h00, h10, h01, h11) = (h[k], h[k + 1], h[k + self.nx], h[k + self.nx + 1]);
        let lo = h00 + tx * (h10 - h00);
        let hi = h01 + tx * (h11 - h01);
        lo + ty * (hi - lo)
    }

    /// Highest node over the cells that meet the box `[lo, hi]` (an upper bound of the
    /// bilinear surface there: a bilinear cell lies between its lowest and highest corner).
    pub fn max_over(&self, lo: [f64; 2], hi: [f64; 2]) -> f64 {
        let range = |a: f64, b: f64, o: f64, n: usize| {
            let f = |v: f64| ((v - o) / self.cell_m).clamp(0.0, (n - 1) as f64);
            let i0 = (f(a).floor() as usize).min(n - 2);
            let i1 = (f(b).ceil() as usize).clamp(i0 + 1, n - 1);
            (i0, i1)
        };
        let (i0, i1) = range(lo[0], hi[0], self.origin_m[0], self.nx);
        let (j0, j1) = range(lo[1], hi[1], self.origin_m[1], self.ny);
        let mut m = f64::NEG_INFINITY;
        for j in j0..=j1 {
            for &h in &self.heights_m[j * self.nx + i0..=j * self.nx + i1] {
                m = m.max(h);
            }
        }
        m
    }
}

/// The shape of the surface.
#[derive(Debug, Clone, PartialEq)]
pub enum Surface {
    Plane(Plane),
    Field(Arc<Heightfield>),
}

/// The sand's free surface, and where it ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    pub surface: Surface,
    /// The horizontal extent the surface is known over (`[[x_lo, y_lo], [x_hi, y_hi]]`, m);
    /// `None`: everywhere.
    pub extent_m: Option<[[f64; 2]; 2]>,
}

impl Terrain {
    /// Today's bed: the horizontal plane `z = surface_z_m` everywhere.
    pub fn flat(surface_z_m: f64) -> Terrain {
        Terrain {
            surface: Surface::Plane(Plane {
                z0_m: surface_z_m,
                gradient: [0.0; 2],
            }),
            extent_m: None,
        }
    }

    /// A plane everywhere.
    pub fn plane(p: Plane) -> Terrain {
        Terrain {
            surface: Surface::Plane(p),
            extent_m: None,
        }
    }

    /// A heightfield over its extent. One whose nodes all have the same height is that flat
    /// plane (its bilinear surface is exactly that constant), still bounded by its extent.
    pub fn heightfield(hf: Heightfield) -> Terrain {
        let extent_m = Some(hf.extent_m());
        let surface = match hf.constant_height() {
            Some(h) => Surface::Plane(Plane {
                z0_m: h,
                gradient: [0.0; 2],
            }),
            None => Surface::Field(Arc::new(hf)),
        };
        Terrain { surface, extent_m }
    }

    /// `Some(z)` for a horizontal plane at height `z`.
    pub fn flat_z(&self) -> Option<f64> {
        match &self.surface {
            Surface::Plane(p) if p.is_flat() => Some(p.z0_m),
            _ => None,
        }
    }

    /// Surface height over `(x, y)`, m.
    #[inline]
    pub fn height_m(&self, x: f64, y: f64) -> f64 {
        match &self.surface {
            Surface::Plane(p) => p.height_m(x, y),
            Surface::Field(h) => h.height_m(x, y),
        }
    }

    /// Vertical depth of the world point `p` below the surface, m (negative above).
    #[inline]
    pub fn depth_m(&self, p: [f64; 3]) -> f64 {
        self.height_m(p[0], p[1]) - p[2]
    }

    /// An upper bound of the surface height over the box `[lo, hi]` (exact for a plane).
    pub fn max_height_over(&self, lo: [f64; 2], hi: [f64; 2]) -> f64 {
        match &self.surface {
            Surface::Plane(p) => {
                let x = if p.gradient[0] > 0.0 { hi[0] } else { lo[0] };
                let y = if p.gradient[1] > 0.0 { hi[1] } else { lo[1] };
                p.height_m(x, y)
            }
            Surface::Field(h) => h.max_over(lo, hi),
        }
    }

    /// The least height above the surface of the points `pts` and of their convex hull, or a
    /// lower bound of it (negative: possibly in the sand). Exact on a plane (height above a
    /// plane is affine, so its minimum over the hull is at a point); on a heightfield the
    /// lowest point against the highest node under the points' horizontal box.
    pub fn clearance_lower_bound_m(&self, pts: &[[f64; 3]]) -> f64 {
        match &self.surface {
            Surface::Plane(p) => pts
                .iter()
                .map(|q| q[2] - p.height_m(q[0], q[1]))
                .fold(f64::INFINITY, f64::min),
            Surface::Field(h) => {
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                let mut z = f64::INFINITY;
                for q in pts {
                    for c in 0..2 {
                        lo[c] = lo[c].min(q[c]);
                        hi[c] = hi[c].max(q[c]);
                    }
                    z = z.min(q[2]);
                }
                if pts.is_empty() {
                    return f64::INFINITY;
                }
                z - h.max_over(lo, hi)
            }
        }
    }

    /// Whether the horizontal position `(x, y)` is inside the extent (always, without one).
    pub fn contains_xy(&self, x: f64, y: f64) -> bool {
        self.extent_m
            .is_none_or(|[lo, hi]| x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1])
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// A plane sampled at the nodes is reproduced by the bilinear interpolant (a plane is
    /// bilinear), to round-off.
    #[test]
    fn bilinear_reproduces_a_plane() {
        let p = Plane::hillside(0.1, 15f64.to_radians(), 0.7);
        let (nx, ny, c, o) = (7, 5, 0.25, [-0.8, -0.5]);
        let h: Vec<f64> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| p.height_m(o[0] + i as f64 * c, o[1] + j as f64 * c))
            .collect();
        let hf = Heightfield::new(nx, ny, c, o, h).unwrap();
        for k in 0..200 {
            let (x, y) = (
                -0.8 + 1.5 * (k as f64 * 0.618).fract(),
                -0.5 + (k as f64 * 0.37).fract(),
            );
            assert!((hf.height_m(x, y) - p.height_m(x, y)).abs() < 1e-15);
        }
    }

    /// The bound over a box is at least the surface anywhere inside it.
    #[test]
    fn max_over_bounds_the_surface() {
        let h: Vec<f64> = (0..16).map(|k| ((k * 7) % 5) as f64 * 0.01).collect();
        let hf = Heightfield::new(4, 4, 0.1, [0.0, 0.0], h).unwrap();
        let (lo, hi) = ([0.05, 0.12], [0.13, 0.21]);
        let m = hf.max_over(lo, hi);
        for a in 0..=10 {
            for b in 0..=10 {
                let x = lo[0] + (hi[0] - lo[0]) * a as f64 / 10.0;
                let y = lo[1] + (hi[1] - lo[1]) * b as f64 / 10.0;
                assert!(hf.height_m(x, y) <= m);
            }
        }
    }

    #[test]
    fn bad_grids_are_refused() {
        assert!(Heightfield::new(1, 3, 0.1, [0.0; 2], vec![0.0; 3]).is_err());
        assert!(Heightfield::new(2, 2, 0.1, [0.0; 2], vec![0.0; 3]).is_err());
        assert!(Heightfield::new(2, 2, 0.0, [0.0; 2], vec![0.0; 4]).is_err());
        assert!(Heightfield::new(2, 2, 0.1, [0.0; 2], vec![0.0, f64::NAN, 0.0, 0.0]).is_err());
    }

    /// A constant grid is the flat plane at its height, bounded by the grid's extent.
    #[test]
    fn constant_grid_is_flat() {
        let t = Terrain::heightfield(
            Heightfield::new(3, 2, 0.5, [-0.5, -0.25], vec![0.02; 6]).unwrap(),
        );
        assert_eq!(t.flat_z(), Some(0.02));
        assert_eq!(t.extent_m, Some([[-0.5, -0.25], [0.5, 0.25]]));
        assert!(t.contains_xy(0.5, 0.0) && !t.contains_xy(0.51, 0.0));
    }
}
