//! Frames of a URDF (`<origin xyz rpy>`) and a link's collision geometries merged into one
//! mesh in the link frame.

use std::path::{Path, PathBuf};

use sandhopper_rft::mesh::TriMesh;

use crate::mesh_io::{self, MeshImportOptions};
use crate::shapes::{capsule_mesh, cylinder_mesh, sphere_mesh};

/// Cells along each edge of a `<box>`'s faces: the `[[body]]` box's (the simulation crate's
/// `BOX_CELLS`), so that a URDF box and a `[[body]]` box are the same facets.
pub const URDF_BOX_CELLS: usize = 4;

/// Sides of the polygon standing for a circle in a `<cylinder>`, `<sphere>` or `<capsule>`:
/// the `[[body]]` default `segments`.
pub const URDF_SEGMENTS: usize = 32;

pub type M3 = [[f64; 3]; 3];

/// A rigid frame: `x_outer = r x_inner + p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub r: M3,
    pub p: [f64; 3],
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`: URDF's `rpy`, and `rotation_deg` in radians.
pub fn rpy_matrix([r, p, y]: [f64; 3]) -> M3 {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The `[roll, pitch, yaw]` (rad) of a rotation matrix, the inverse of [`rpy_matrix`] (at
/// `pitch = +-90 deg`, roll 0 and the whole turn about `z` in yaw).
pub fn matrix_rpy(m: &M3) -> [f64; 3] {
    let sp = (-m[2][0]).clamp(-1.0, 1.0);
    let cp = m[2][1].hypot(m[2][2]);
    if cp < 1e-12 {
        return [0.0, sp.asin(), (-m[0][1]).atan2(m[1][1])];
    }
    [m[2][1].atan2(m[2][2]), sp.atan2(cp), m[1][0].atan2(m[0][0])]
}

pub fn mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

pub fn apply(a: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

pub fn transpose(a: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[j][i]))
}

impl Frame {
    /// A URDF `<origin>`.
    pub fn origin(o: &urdf_rs::Pose) -> Frame {
        Frame {
            r: rpy_matrix(*o.rpy),
            p: *o.xyz,
        }
    }

    /// `self * inner`: the inner frame seen from outside `self`.
    pub fn then(&self, inner: &Frame) -> Frame {
        let q = apply(&self.r, inner.p);
        Frame {
            r: mul(&self.r, &inner.r),
            p: [0, 1, 2].map(|i| self.p[i] + q[i]),
        }
    }

    pub fn point(&self, v: [f64; 3]) -> [f64; 3] {
        let q = apply(&self.r, v);
        [0, 1, 2].map(|i| self.p[i] + q[i])
    }
}

/// Where a `<mesh filename>` is: `package://PKG/REST` in `package_dirs` (`DIR/PKG/REST`, or
/// `DIR/REST` when `DIR` is the package itself), `file://PATH`, or a path relative to the URDF.
/// `Err` lists the places tried.
pub fn resolve_mesh(
    filename: &str,
    urdf_dir: &Path,
    package_dirs: &[PathBuf],
) -> Result<PathBuf, String> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, sub) = rest.split_once('/').unwrap_or((rest, ""));
        let mut tried = Vec::new();
        for d in package_dirs {
            let mut cands = vec![d.join(pkg).join(sub)];
            if d.file_name().is_some_and(|n| n == pkg) {
                cands.push(d.join(sub));
            }
            for c in cands {
                if c.is_file() {
                    return Ok(c);
                }
                tried.push(c.display().to_string());
            }
        }
        return Err(if tried.is_empty() {
            "a `package://` path needs `robot.package_dirs` (directories holding the packages)"
                .into()
        } else {
            format!("not found; tried {}", tried.join(", "))
        });
    }
    let p = match filename.strip_prefix("file://") {
        Some(abs) => PathBuf::from(abs),
        None => urdf_dir.join(filename),
    };
    if p.is_file() {
        Ok(p)
    } else {
        Err(format!("not found at {}", p.display()))
    }
}

/// The mesh of one geometry in its own frame (`Err`: why, for the message).
pub fn geometry_mesh(
    g: &urdf_rs::Geometry,
    urdf_dir: &Path,
    package_dirs: &[PathBuf],
) -> Result<TriMesh, String> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} = {v}: a length > 0"))
        }
    };
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            for (k, v) in size.iter().enumerate() {
                positive(&format!("size[{k}]"), *v)?;
            }
            TriMesh::subdivided_box(**size, [URDF_BOX_CELLS; 3]).map_err(|e| e.to_string())?
        }
        urdf_rs::Geometry::Cylinder { radius, length } => cylinder_mesh(
            positive("radius", *radius)?,
            positive("length", *length)?,
            URDF_SEGMENTS,
        ),
        urdf_rs::Geometry::Capsule { radius, length } => capsule_mesh(
            positive("radius", *radius)?,
            positive("length", *length)?,
            URDF_SEGMENTS,
        ),
        urdf_rs::Geometry::Sphere { radius } => {
            sphere_mesh(positive("radius", *radius)?, URDF_SEGMENTS)
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = resolve_mesh(filename, urdf_dir, package_dirs)
                .map_err(|why| format!("mesh `{filename}`: {why}"))?;
            let s = scale.map_or([1.0; 3], |s| *s);
            for (k, v) in s.iter().enumerate() {
                if !(v.is_finite() && *v != 0.0) {
                    return Err(format!(
                        "mesh `{filename}`: scale[{k}] = {v}: a finite, non-zero factor"
                    ));
                }
            }
            let imported = mesh_io::load_mesh(
                &path,
                &MeshImportOptions {
                    scale: 1.0,
                    fix_winding: true,
                    require_closed: false,
                },
            )
            .map_err(|e| format!("mesh `{filename}` ({}): {e}", path.display()))?;
            let mut m = imported.mesh;
            for v in &mut m.vertices {
                for k in 0..3 {
                    v[k] *= s[k];
                }
            }
            // A mirror (an odd number of negative factors) turns the facets inside out.
            if s.iter().filter(|v| **v < 0.0).count() % 2 == 1 {
                for t in &mut m.triangles {
                    t.swap(1, 2);
                }
            }
            m
        }
    })
}

/// Meshes placed by their frames, merged into one (an empty mesh for none).
pub fn merge(pieces: &[(Frame, TriMesh)]) -> TriMesh {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (f, m) in pieces {
        let base = vertices.len() as u32;
        vertices.extend(m.vertices.iter().map(|v| f.point(*v)));
        triangles.extend(m.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    TriMesh {
        vertices,
        triangles,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// `matrix_rpy` inverts `rpy_matrix`, away from and at the pole.
    #[test]
    fn rpy_round_trips() {
        for a in [
            [0.3, -0.4, 2.0],
            [-1.0, 1.2, -3.0],
            [0.0, std::f64::consts::FRAC_PI_2, 0.7],
        ] {
            let m = rpy_matrix(a);
            let back = rpy_matrix(matrix_rpy(&m));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((m[i][j] - back[i][j]).abs() < 1e-12, "{a:?}");
                }
            }
        }
        // Roll about x first: x stays, y goes to z.
        let m = rpy_matrix([std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
        let y = apply(&m, [0.0, 1.0, 0.0]);
        assert!((y[2] - 1.0).abs() < 1e-15);
    }
}
