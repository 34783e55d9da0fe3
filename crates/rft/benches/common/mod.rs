//! The benchmark case of the facet kernel, shared by the criterion bench `facets` and the
//! quick timer `examples/kernel_timing.rs`, so that both measure the same plate and motion.

use sandhopper_rft::kernel::{BodyMotion, FacetMesh};
use sandhopper_rft::mesh::TriMesh;

/// A thin plate (0.1 x 0.1 x 0.002 m) of about `target` facets: its top and bottom faces carry
/// almost all of them, `4 n^2 ~ target`.
pub fn plate_with_facets(target: usize) -> FacetMesh {
    let n = ((target as f64 / 4.0).sqrt()).round().max(1.0) as usize;
    let tm =
        TriMesh::subdivided_box([0.1, 0.1, 0.002], [n, n, 1]).unwrap_or_else(|e| panic!("{e}"));
    FacetMesh::from_trimesh(&tm)
}

/// `world_from_body = Rz(yaw) Ry(0.5)`, centre `lift_m` above the surface (0: half buried),
/// sinking and sliding at `[0.3, 0.1, -0.8] m/s`, spinning at `[0.5, -1, 2] rad/s` when `spin`.
pub fn motion(yaw_rad: f64, lift_m: f64, spin: bool) -> BodyMotion {
    let (s, c) = 0.5f64.sin_cos();
    let (sy, cy) = yaw_rad.sin_cos();
    let ry = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
    let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| rz[i][k] * ry[k][j]).sum();
        }
    }
    BodyMotion {
        rotation: r,
        translation_m: [0.0, 0.0, lift_m],
        reference_point_m: [0.0, 0.0, 0.0],
        linear_velocity_m_per_s: [0.3, 0.1, -0.8],
        angular_velocity_rad_per_s: if spin { [0.5, -1.0, 2.0] } else { [0.0; 3] },
    }
}
