//! Footprints that persist: the sand a body displaced, taken out of a heightfield where the body
//! went below the surface and heaped into a rim around the crater, volume conserved
//! (`docs/physics/terrain.md`, section 5).
//!
//! | quantity | symbol | unit | convention |
//! |---|---|---|---|
//! | surface height at node `k` before / after | `h_k`, `h'_k` | m | world `z`, `+z` up |
//! | floor at node `k` | `f_k` | m | lowest height of a body's surface straight above the node over the hop (`+inf`: none) |
//! | crater | `h'_k = f_k` where `f_k < h_k` | m | the lower envelope of the swept bodies |
//! | displaced height sum | `S = sum (h_k - f_k)` | m | the volume is `S c^2` |
//! | rim | `h'_k = h_k + H (1 - (r_k - 1) / K)` for `1 <= r_k < 1 + K` | m | `r_k`: distance to the nearest crater node, in cells |
//! | repose | `theta` | rad | the rim's outer flank `H / (K c) <= tan(theta)` |
//!
//! Only interior nodes change (the boundary rows and columns stay as they are), so the volume
//! under the bilinear surface, `c^2 (sum over interior nodes + half the edges + a quarter of the
//! corners)`, changes by `c^2 (sum h' - sum h)` = `c^2 (H sum w - S)` = 0 to round-off.
//!
//! The rim's width `K c` is the least whole number of cells for which the heap's outer flank is
//! no steeper than the angle of repose: its peak `H = S / sum w(K)` falls as the ring widens
//! (`sum w` grows like the crater's perimeter times `K / 2`), so `K ~ sqrt(2 S c / (P tan theta))`
//! for a crater of perimeter `P`: a heap of granular material stands at its angle of repose
//! (Kleinhans et al. 2011), none steeper.

use crate::RftError;
use crate::terrain::Heightfield;

/// The lowest a body's surface came straight above each node of a heightfield (the floor the
/// next [`dig`] lowers the surface to).
#[derive(Debug, Clone, PartialEq)]
pub struct Imprint {
    nx: usize,
    ny: usize,
    cell_m: f64,
    origin_m: [f64; 2],
    floor_m: Vec<f64>,
    /// Node box `[i0, i1] x [j0, j1]` of the nodes pressed so far, inclusive.
    pressed: Option<[usize; 4]>,
}

/// What a [`dig`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Crater {
    /// Deepest the crater went below the surface before, m (0: nothing displaced).
    pub depth_m: f64,
    /// Volume displaced, and heaped into the rim, m^3.
    pub volume_m3: f64,
    /// Width of the rim beyond the crater's edge, m.
    pub rim_width_m: f64,
    /// Height of the rim at the crater's edge, m.
    pub rim_height_m: f64,
}

impl Imprint {
    /// No floor anywhere on the grid of `hf`.
    pub fn new(hf: &Heightfield) -> Imprint {
        let [nx, ny] = hf.nodes();
        Imprint {
            nx,
            ny,
            cell_m: hf.cell_m(),
            origin_m: hf.origin_m(),
            floor_m: vec![f64::INFINITY; nx * ny],
            pressed: None,
        }
    }

    /// Whether no node has a floor.
    pub fn is_empty(&self) -> bool {
        self.pressed.is_none()
    }

    /// The floor at node `(i, j)`, m (`+inf`: none).
    pub fn floor_m(&self, i: usize, j: usize) -> f64 {
        self.floor_m[j * self.nx + i]
    }

    /// Forget every floor.
    pub fn clear(&mut self) {
        if let Some([i0, i1, j0, j1]) = self.pressed.take() {
            for j in j0..=j1 {
                self.floor_m[j * self.nx + i0..=j * self.nx + i1].fill(f64::INFINITY);
            }
        }
    }

    /// Lower the floor of every interior node under the triangle `a, b, c` (world, m) to the
    /// triangle's height there (linear over the triangle). A triangle seen edge-on from above
    /// covers no node.
    pub fn press_triangle(&mut self, a: [f64; 3], b: [f64; 3], c: [f64; 3]) {
        let area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if area2 == 0.0 || area2.is_nan() {
            return;
        }
        let (lo_x, hi_x) = (a[0].min(b[0]).min(c[0]), a[0].max(b[0]).max(c[0]));
        let (lo_y, hi_y) = (a[1].min(b[1]).min(c[1]), a[1].max(b[1]).max(c[1]));
        // Interior nodes only: 1 ..= n - 2.
        let range = |lo: f64, hi: f64, o: f64, n: usize| -> Option<(usize, usize)> {
            let f0 = ((lo - o) / self.cell_m).ceil().max(1.0);
            let f1 = ((hi - o) / self.cell_m).floor().min((n - 2) as f64);
            (f0 <= f1).then_some((f0 as usize, f1 as usize))
        };
        let (Some((i0, i1)), Some((j0, j1))) = (
            range(lo_x, hi_x, self.origin_m[0], self.nx),
            range(lo_y, hi_y, self.origin_m[1], self.ny),
        ) else {
            return;
        };
        // Barycentric weights, with a tolerance so a node on a shared edge is not missed.
        let tol = -1e-12 * area2.abs();
        for j in j0..=j1 {
            let y = self.origin_m[1] + j as f64 * self.cell_m;
            for i in i0..=i1 {
                let x = self.origin_m[0] + i as f64 * self.cell_m;
                let wa = (b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x);
                let wb = (c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x);
                let wc = area2 - wa - wb;
                let inside = if area2 > 0.0 {
                    wa >= tol && wb >= tol && wc >= tol
                } else {
                    wa <= -tol && wb <= -tol && wc <= -tol
                };
                if !inside {
                    continue;
                }
                let z = (wa * a[2] + wb * b[2] + wc * c[2]) / area2;
                let k = j * self.nx + i;
                if z < self.floor_m[k] {
                    self.floor_m[k] = z;
                    self.pressed = Some(match self.pressed {
                        None => [i, i, j, j],
                        Some([a0, a1, b0, b1]) => [a0.min(i), a1.max(i), b0.min(j), b1.max(j)],
                    });
                }
            }
        }
    }
}

/// The surface after the bodies' imprint: lowered to the floor where the floor is below it,
/// the volume heaped into a rim no steeper than `repose_rad` (module docs). `None` when nothing
/// was below the surface (the field is then unchanged, bit for bit). Errors: `imprint` is not
/// of `hf`'s grid, or `repose_rad` is not in `(0, pi/2)`.
pub fn dig(
    hf: &Heightfield,
    imprint: &Imprint,
    repose_rad: f64,
) -> Result<(Option<Heightfield>, Crater), RftError> {
    let bad = |reason: String| Err(RftError::InvalidTerrain { reason });
    let [nx, ny] = hf.nodes();
    if [imprint.nx, imprint.ny] != [nx, ny]
        || imprint.cell_m != hf.cell_m()
        || imprint.origin_m != hf.origin_m()
    {
        return bad("the imprint is not on the heightfield's grid".into());
    }
    if !(repose_rad > 0.0 && repose_rad < std::f64::consts::FRAC_PI_2) {
        return bad(format!(
            "the angle of repose must be in (0, 90) deg, got {} deg",
            repose_rad.to_degrees()
        ));
    }
    let Some([i0, i1, j0, j1]) = imprint.pressed else {
        return Ok((None, Crater::default()));
    };
    let c = hf.cell_m();
    let h = hf.heights_m();
    let mut new = h.to_vec();
    let mut in_crater = vec![false; nx * ny];
    let (mut sum_m, mut depth_m) = (0.0f64, 0.0f64);
    for j in j0..=j1 {
        for i in i0..=i1 {
            let k = j * nx + i;
            let f = imprint.floor_m[k];
            if f < h[k] {
                sum_m += h[k] - f;
                depth_m = depth_m.max(h[k] - f);
                new[k] = f;
                in_crater[k] = true;
            }
        }
    }
    if sum_m == 0.0 {
        return Ok((None, Crater::default()));
    }
    // The crater's edge: its nodes with a neighbour outside it.
    let mut edge = Vec::new();
    for j in j0..=j1 {
        for i in i0..=i1 {
            let k = j * nx + i;
            let outside = |di: isize, dj: isize| {
                let (a, b) = (i as isize + di, j as isize + dj);
                !in_crater[b as usize * nx + a as usize]
            };
            if in_crater[k] && (outside(1, 0) || outside(-1, 0) || outside(0, 1) || outside(0, -1))
            {
                edge.push((i as f64, j as f64));
            }
        }
    }
    let tan = repose_rad.tan();
    let mut reach = 8usize;
    loop {
        // The interior nodes outside the crater within `reach` cells of its box, with their
        // distance to the crater in cells (only those closer than `reach` are sure to be in the
        // box; the ring of a width below `reach - 1` uses no other).
        let (a0, a1) = (i0.saturating_sub(reach).max(1), (i1 + reach).min(nx - 2));
        let (b0, b1) = (j0.saturating_sub(reach).max(1), (j1 + reach).min(ny - 2));
        let mut ring: Vec<(usize, f64)> = Vec::new();
        for j in b0..=b1 {
            for i in a0..=a1 {
                let k = j * nx + i;
                if in_crater[k] {
                    continue;
                }
                let (x, y) = (i as f64, j as f64);
                let r2 = edge
                    .iter()
                    .map(|(p, q)| (p - x) * (p - x) + (q - y) * (q - y))
                    .fold(f64::INFINITY, f64::min);
                let r = r2.sqrt();
                if r < reach as f64 {
                    ring.push((k, r));
                }
            }
        }
        let whole_grid = a0 == 1 && b0 == 1 && a1 == nx - 2 && b1 == ny - 2;
        let widest = reach - 1;
        for kw in 1..=widest {
            let w = kw as f64;
            let weight = |r: f64| {
                if r < 1.0 + w {
                    1.0 - (r - 1.0) / w
                } else {
                    0.0
                }
            };
            let wsum: f64 = ring.iter().map(|&(_, r)| weight(r)).sum();
            if wsum <= 0.0 {
                continue;
            }
            let peak_m = sum_m / wsum;
            if peak_m <= tan * w * c || (whole_grid && kw == widest) {
                for &(k, r) in &ring {
                    new[k] += peak_m * weight(r);
                }
                let hf2 = Heightfield::new(nx, ny, c, hf.origin_m(), new)?;
                let crater = Crater {
                    depth_m,
                    volume_m3: sum_m * c * c,
                    rim_width_m: w * c,
                    rim_height_m: peak_m,
                };
                return Ok((Some(hf2), crater));
            }
        }
        if whole_grid {
            return bad(
                "the grid has no interior node outside the crater to heap the displaced sand on"
                    .into(),
            );
        }
        reach *= 2;
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn flat(n: usize, c: f64, z: f64) -> Heightfield {
        let o = -0.5 * (n - 1) as f64 * c;
        Heightfield::new(n, n, c, [o, o], vec![z; n * n]).unwrap()
    }

    /// A horizontal square `2 a` a side at height `z`, as two triangles.
    fn press_square(im: &mut Imprint, a: f64, z: f64) {
        let p = [[-a, -a, z], [a, -a, z], [a, a, z], [-a, a, z]];
        im.press_triangle(p[0], p[1], p[2]);
        im.press_triangle(p[0], p[2], p[3]);
    }

    /// A plate pressed `d` into flat sand: the crater floor is the plate, `d` deep, over the
    /// nodes under it; the volume is conserved; the rim's flank is within the repose angle,
    /// and one cell narrower would be steeper.
    #[test]
    fn a_pressed_plate_leaves_its_crater_and_a_rim_of_the_same_volume() {
        let (n, c, z0, d) = (81, 0.005, 0.02, 0.012);
        let hf = flat(n, c, z0);
        let mut im = Imprint::new(&hf);
        // A 4 cm square (the nodes at +-2 cm lie on its edges).
        press_square(&mut im, 0.02, z0 - d);
        let repose = 32f64.to_radians();
        let (after, crater) = dig(&hf, &im, repose).unwrap();
        let after = after.unwrap();
        assert!((crater.depth_m - d).abs() < 1e-15);
        // 9 x 9 nodes under the square (edges included).
        assert!((crater.volume_m3 - 81.0 * d * c * c).abs() < 1e-18);
        for j in 0..n {
            for i in 0..n {
                let (x, y) = (
                    hf.origin_m()[0] + i as f64 * c,
                    hf.origin_m()[1] + j as f64 * c,
                );
                let under = x.abs() <= 0.02 + 1e-12 && y.abs() <= 0.02 + 1e-12;
                if under {
                    assert!((after.node_m(i, j) - (z0 - d)).abs() < 1e-15);
                } else {
                    assert!(after.node_m(i, j) >= z0);
                }
            }
        }
        let before: f64 = hf.heights_m().iter().sum();
        let now: f64 = after.heights_m().iter().sum();
        assert!((now - before).abs() < 1e-12 * 81.0 * d, "{now} vs {before}");
        let flank = crater.rim_height_m / crater.rim_width_m;
        assert!(flank <= repose.tan());
        // A heap of triangular section `H W / 2` around the crater's perimeter `P`, standing at
        // repose (`H = W tan`), holds `V` for `W = sqrt(2 V / (P tan))`: the discrete rim's
        // width is that to within a cell or so (its ring starts a cell out, its corners are round).
        let p = 4.0 * (0.04 + c);
        let w = (2.0 * crater.volume_m3 / (p * repose.tan())).sqrt();
        assert!(
            (crater.rim_width_m - w).abs() <= 1.5 * c,
            "rim {} m, heap estimate {w} m",
            crater.rim_width_m
        );
        assert!(crater.rim_height_m > 0.5 * w * repose.tan());
    }

    /// Pressing above the surface, or exactly at it, displaces nothing: the field is unchanged.
    #[test]
    fn nothing_below_the_surface_changes_nothing() {
        let hf = flat(21, 0.01, 0.0);
        let mut im = Imprint::new(&hf);
        press_square(&mut im, 0.05, 0.0);
        press_square(&mut im, 0.03, 0.004);
        assert!(!im.is_empty());
        let (after, crater) = dig(&hf, &im, 0.5).unwrap();
        assert!(after.is_none());
        assert_eq!(crater, Crater::default());
        let (after, _) = dig(&hf, &Imprint::new(&hf), 0.5).unwrap();
        assert!(after.is_none());
    }

    /// A tilted plane pressed in: the floor at each node is the plane's height there, exactly
    /// the interpolation of the triangle's corners.
    #[test]
    fn the_floor_is_the_triangle_height_at_each_node() {
        let hf = flat(41, 0.01, 0.0);
        let mut im = Imprint::new(&hf);
        let z = |x: f64, y: f64| -0.01 + 0.1 * x - 0.05 * y;
        let (a, b, c) = ([-0.1, -0.1], [0.12, -0.05], [0.0, 0.13]);
        im.press_triangle(
            [a[0], a[1], z(a[0], a[1])],
            [b[0], b[1], z(b[0], b[1])],
            [c[0], c[1], z(c[0], c[1])],
        );
        let mut hits = 0;
        for j in 0..41 {
            for i in 0..41 {
                let f = im.floor_m(i, j);
                if f.is_finite() {
                    let (x, y) = (-0.2 + i as f64 * 0.01, -0.2 + j as f64 * 0.01);
                    assert!((f - z(x, y)).abs() < 1e-15);
                    hits += 1;
                }
            }
        }
        // The triangle's area over a cell's, to within its perimeter in cells.
        let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        let nodes = area / 1e-4;
        assert!(
            (hits as f64 - nodes).abs() < 70.0,
            "{hits} nodes for {nodes}"
        );
    }

    /// Volume conservation on a rough field, with two overlapping imprints.
    #[test]
    fn volume_is_conserved_on_a_rough_field() {
        let (n, c) = (61, 0.004);
        let o = -0.5 * (n - 1) as f64 * c;
        let h: Vec<f64> = (0..n * n)
            .map(|k| 0.003 * ((k % n) as f64 * 0.37).sin() * ((k / n) as f64 * 0.23).cos())
            .collect();
        let hf = Heightfield::new(n, n, c, [o, o], h).unwrap();
        let mut im = Imprint::new(&hf);
        press_square(&mut im, 0.03, -0.004);
        im.press_triangle(
            [-0.05, 0.0, -0.01],
            [0.02, -0.04, 0.001],
            [0.01, 0.05, -0.002],
        );
        let (after, crater) = dig(&hf, &im, 30f64.to_radians()).unwrap();
        let after = after.unwrap();
        let d: f64 = after
            .heights_m()
            .iter()
            .zip(hf.heights_m())
            .map(|(a, b)| a - b)
            .sum();
        assert!(crater.volume_m3 > 0.0);
        assert!(d.abs() * c * c < 1e-12 * crater.volume_m3, "{d}");
        // The boundary rows and columns did not move.
        for i in 0..n {
            for (p, q) in [(i, 0), (i, n - 1), (0, i), (n - 1, i)] {
                assert_eq!(after.node_m(p, q), hf.node_m(p, q));
            }
        }
    }

    #[test]
    fn bad_inputs_are_refused() {
        let hf = flat(11, 0.01, 0.0);
        let other = flat(12, 0.01, 0.0);
        assert!(dig(&hf, &Imprint::new(&other), 0.5).is_err());
        assert!(dig(&hf, &Imprint::new(&hf), 0.0).is_err());
        assert!(dig(&hf, &Imprint::new(&hf), std::f64::consts::FRAC_PI_2).is_err());
    }
}
