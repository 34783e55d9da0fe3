//! The scene's `[terrain]` resolved into the surface the physics uses
//! ([`sandhopper_rft::terrain::Terrain`]): the hillside, and the heightfield file read from CSV
//! or a 16-bit grayscale PNG.
//!
//! | format | a node's height above `medium.surface_z_m` | layout |
//! |---|---|---|
//! | `.csv` | the number, m | one grid row per line, comma-separated; blank lines and lines starting with `#` are skipped |
//! | `.png` | `v / 65535 * png_height_scale_m` for the pixel value `v` | 16-bit grayscale, image row `j` is grid row `j` |
//!
//! Row `j`, column `i` is the node at `origin_m + (i, j) cell_size_m`. The hillside of
//! `slope_deg` is added to the heights at the nodes (a plane is bilinear, so the sum is the
//! hillside plus the heightfield's surface). Every error names the scene, the key and the file,
//! and says what is allowed.

use crate::SceneError;
use crate::scene::limits::MAX_DISTANCE_M;
use crate::scene::{LoadedScene, Terrain as TerrainKeys};
use sandhopper_rft::terrain::{Heightfield, Plane, Terrain};
use std::path::{Path, PathBuf};

/// Largest grid read, in nodes (a 4096 x 4096 grid; 128 MiB of heights).
pub const MAX_NODES: usize = 4096 * 4096;

/// The free surface of a loaded scene.
pub fn load_terrain(ls: &LoadedScene) -> Result<Terrain, SceneError> {
    if ls.scene.terrain.is_flat_bed() {
        return Ok(Terrain::flat(ls.scene.medium.surface_z_m));
    }
    Ok(match load_heightfield(ls)? {
        Some(hf) => Terrain::heightfield(hf),
        None => Terrain::plane(plane_of(ls)),
    })
}

/// The plane of `[terrain]`: the hillside through `(0, 0, medium.surface_z_m)`, or the flat bed.
fn plane_of(ls: &LoadedScene) -> Plane {
    let (t, z0) = (&ls.scene.terrain, ls.scene.medium.surface_z_m);
    if t.slope_deg == 0.0 {
        return Plane {
            z0_m: z0,
            gradient: [0.0; 2],
        };
    }
    Plane::hillside(
        z0,
        t.slope_deg.to_radians(),
        t.downhill_azimuth_deg.to_radians(),
    )
}

/// The scene's heightfield as a grid: the file's with the hillside added, or, with
/// `terrain.footprints` on a plane, the grid the run carries; `None`: the surface is a plane.
/// (A grid of one height is kept as a grid here; [`Terrain::heightfield`] makes it the plane.)
pub fn load_heightfield(ls: &LoadedScene) -> Result<Option<Heightfield>, SceneError> {
    let sc = &ls.scene;
    let t: &TerrainKeys = &sc.terrain;
    let plane = plane_of(ls);
    let Some(file) = &t.heightfield_file else {
        if t.footprints {
            return carried_grid(ls, plane).map(Some);
        }
        return Ok(None);
    };
    let path = ls.base_dir().join(file);
    let err = |key: &str, reason: String| SceneError::Terrain {
        scene: ls.path.clone(),
        key: format!("terrain.{key}"),
        file: path.clone(),
        reason,
    };
    let grid = if is_png(&path) {
        let scale = t.png_height_scale_m.unwrap_or(f64::NAN);
        read_png(&path, scale).map_err(|r| err("heightfield_file", r))?
    } else {
        read_csv(&path).map_err(|r| err("heightfield_file", r))?
    };
    let cell = t.cell_size_m.unwrap_or(f64::NAN);
    let [nx, ny] = [grid.nx, grid.ny];
    let origin = t.origin_m.unwrap_or([
        -0.5 * (nx.saturating_sub(1)) as f64 * cell,
        -0.5 * (ny.saturating_sub(1)) as f64 * cell,
    ]);
    let heights: Vec<f64> = grid
        .heights_m
        .iter()
        .enumerate()
        .map(|(k, h)| {
            let (x, y) = (
                origin[0] + (k % nx) as f64 * cell,
                origin[1] + (k / nx) as f64 * cell,
            );
            plane.height_m(x, y) + h
        })
        .collect();
    let hf = Heightfield::new(nx, ny, cell, origin, heights)
        .map_err(|e| err("heightfield_file", e.to_string()))?;
    Ok(Some(hf))
}

/// The heightfield a run with footprints carries over a plane: `terrain.footprint_cell_m`
/// spacing, a square of half-side `terrain.footprint_half_size_m` centred on `(0, 0)` (a node
/// there), each node at the plane's height (a plane is bilinear: the surface is the plane, to
/// round-off, until a crater changes it).
fn carried_grid(ls: &LoadedScene, plane: Plane) -> Result<Heightfield, SceneError> {
    let t = &ls.scene.terrain;
    let cell = t.footprint_cell();
    let n = t.footprint_nodes() as usize;
    let o = -0.5 * (n - 1) as f64 * cell;
    let heights: Vec<f64> = (0..n * n)
        .map(|k| plane.height_m(o + (k % n) as f64 * cell, o + (k / n) as f64 * cell))
        .collect();
    Heightfield::new(n, n, cell, [o, o], heights).map_err(|e| SceneError::SceneValue {
        path: ls.path.clone(),
        key: "terrain.footprint_cell_m".into(),
        value: cell.to_string(),
        allowed: format!("a grid the terrain accepts: {e}"),
    })
}

fn is_png(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

/// Heights as read, before the hillside, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub nx: usize,
    pub ny: usize,
    /// Row-major, `nx` per row.
    pub heights_m: Vec<f64>,
}

fn read_bytes(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read the file: {e}"))
}

fn too_small(nx: usize, ny: usize) -> String {
    format!(
        "{nx} x {ny} nodes is too small: a heightfield needs at least 2 x 2 (two rows of at least two heights)"
    )
}

/// A CSV grid of heights in metres.
pub fn read_csv(path: &Path) -> Result<Grid, String> {
    let bytes = read_bytes(path)?;
    let text =
        String::from_utf8(bytes).map_err(|_| "not UTF-8 text (a CSV of numbers)".to_string())?;
    let mut heights = Vec::new();
    let mut nx = None;
    let mut ny = 0usize;
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let row: Vec<&str> = line.split(',').map(str::trim).collect();
        match nx {
            None => nx = Some(row.len()),
            Some(n) if n != row.len() => {
                return Err(format!(
                    "line {}: {} values, but the first row has {n}: every row needs the same number (a ragged grid)",
                    ln + 1,
                    row.len()
                ));
            }
            _ => {}
        }
        for (col, v) in row.iter().enumerate() {
            let h: f64 = v.parse().map_err(|_| {
                format!(
                    "line {}, column {}: `{v}` is not a number (heights in metres)",
                    ln + 1,
                    col + 1
                )
            })?;
            if !h.is_finite() {
                return Err(format!(
                    "line {}, column {}: `{v}` is not a finite number (heights in metres)",
                    ln + 1,
                    col + 1
                ));
            }
            if h.abs() > MAX_DISTANCE_M {
                return Err(format!(
                    "line {}, column {}: height {v} m is beyond the run's limit: allowed heights within [-{MAX_DISTANCE_M}, {MAX_DISTANCE_M}] m (a body farther than {MAX_DISTANCE_M} m from the origin stops the run)",
                    ln + 1,
                    col + 1
                ));
            }
            heights.push(h);
        }
        ny += 1;
        if heights.len() > MAX_NODES {
            return Err(format!("more than {MAX_NODES} nodes (4096 x 4096)"));
        }
    }
    let nx = nx.unwrap_or(0);
    if nx < 2 || ny < 2 {
        return Err(too_small(nx, ny));
    }
    Ok(Grid {
        nx,
        ny,
        heights_m: heights,
    })
}

/// A 16-bit grayscale PNG, `v / 65535 * scale_m` per pixel.
pub fn read_png(path: &Path, scale_m: f64) -> Result<Grid, String> {
    let bytes = read_bytes(path)?;
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("not a readable PNG: {e}"))?;
    let info = reader.info();
    let (w, h) = (info.width as usize, info.height as usize);
    let (depth, color) = (info.bit_depth, info.color_type);
    if color != png::ColorType::Grayscale || depth != png::BitDepth::Sixteen {
        return Err(format!(
            "{}-bit {color:?}; a heightfield PNG must be 16-bit grayscale (one channel, values 0..65535 scaled by terrain.png_height_scale_m)",
            depth as u8
        ));
    }
    if w.saturating_mul(h) > MAX_NODES {
        return Err(format!(
            "{w} x {h} pixels: more than {MAX_NODES} nodes (4096 x 4096)"
        ));
    }
    if w < 2 || h < 2 {
        return Err(too_small(w, h));
    }
    let mut buf = vec![0u8; reader.output_buffer_size()];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("not a readable PNG: {e}"))?;
    let line = frame.line_size;
    let mut heights = Vec::with_capacity(w * h);
    for j in 0..h {
        for i in 0..w {
            let k = j * line + 2 * i;
            let v = u16::from_be_bytes([buf[k], buf[k + 1]]);
            heights.push(f64::from(v) / 65535.0 * scale_m);
        }
    }
    Ok(Grid {
        nx: w,
        ny: h,
        heights_m: heights,
    })
}

/// Where a heightfield file of a scene is (for messages of callers).
pub fn heightfield_path(ls: &LoadedScene) -> Option<PathBuf> {
    ls.scene
        .terrain
        .heightfield_file
        .as_ref()
        .map(|f| ls.base_dir().join(f))
}
