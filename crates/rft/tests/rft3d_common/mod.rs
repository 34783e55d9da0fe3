//! Shared by the 3D-RFT tests: the law with the MATLAB medium, rotations, motions, the wrench
//! of a mesh, and the meshes of the refinement studies.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use sandhopper_rft::kernel::{
    BodyMotion, FacetLoad, FacetMesh, KernelScratch, Terrain, Wrench, integrate,
};
use sandhopper_rft::law::ElementLaw;
use sandhopper_rft::law::agarwal2023::{Agarwal2023, Rft3dMedium};
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::{norm, sub};
use std::f64::consts::PI;

// ------------------------------------------------------------------ helpers

pub const UP: [f64; 3] = [0.0, 0.0, 1.0];

/// The medium of KKKobefeng/3D-RFT's `main.m` (rho_c 1617 kg/m^3, mu_int 1.07, mu_surf 0.1806).
pub fn matlab_medium() -> (Rft3dMedium, f64) {
    (Rft3dMedium::new(1617.0, 1.07), 0.1806)
}

pub fn law() -> Agarwal2023 {
    let (m, mu_surf) = matlab_medium();
    Agarwal2023::from_medium(m, mu_surf).unwrap()
}

pub fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = norm(a);
    [a[0] / l, a[1] / l, a[2] / l]
}
pub fn rot_x(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}
pub fn rot_y(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}
pub fn rot_z(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}
pub fn matmul(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}
pub fn mv(a: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}
pub const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

pub fn motion(rotation: [[f64; 3]; 3], centre: [f64; 3], v: [f64; 3], w: [f64; 3]) -> BodyMotion {
    BodyMotion {
        rotation,
        translation_m: centre,
        reference_point_m: centre,
        linear_velocity_m_per_s: v,
        angular_velocity_rad_per_s: w,
    }
}

pub fn wrench<L: ElementLaw>(law: &L, mesh: &FacetMesh, m: &BodyMotion) -> Wrench {
    integrate(
        law,
        mesh,
        m,
        &Terrain::flat(0.0),
        &mut KernelScratch::default(),
        None,
    )
}

pub fn wrench_and_loads<L: ElementLaw>(
    law: &L,
    mesh: &FacetMesh,
    m: &BodyMotion,
) -> (Wrench, Vec<FacetLoad>) {
    let mut loads = Vec::new();
    let w = integrate(
        law,
        mesh,
        m,
        &Terrain::flat(0.0),
        &mut KernelScratch::default(),
        Some(&mut loads),
    );
    (w, loads)
}

pub fn transform(mesh: &TriMesh, r: [[f64; 3]; 3], t: [f64; 3]) -> TriMesh {
    let v = mesh
        .vertices
        .iter()
        .map(|p| {
            let q = mv(r, *p);
            [q[0] + t[0], q[1] + t[1], q[2] + t[2]]
        })
        .collect();
    TriMesh::new(v, mesh.triangles.clone()).unwrap()
}

/// A closed cylinder of radius `r` and height `h` along `z`, centred on the origin: `n` facets
/// around, `m` rings along, caps as fans. Outward winding.
pub fn cylinder(r: f64, h: f64, n: usize, m: usize) -> TriMesh {
    let mut v = Vec::new();
    let mut t = Vec::new();
    for j in 0..=m {
        let z = -0.5 * h + h * j as f64 / m as f64;
        for k in 0..n {
            let a = 2.0 * PI * k as f64 / n as f64;
            v.push([r * a.cos(), r * a.sin(), z]);
        }
    }
    let p = |j: usize, k: usize| (j * n + k % n) as u32;
    for j in 0..m {
        for k in 0..n {
            t.push([p(j, k), p(j, k + 1), p(j + 1, k + 1)]);
            t.push([p(j, k), p(j + 1, k + 1), p(j + 1, k)]);
        }
    }
    let top = v.len() as u32;
    v.push([0.0, 0.0, 0.5 * h]);
    let bottom = v.len() as u32;
    v.push([0.0, 0.0, -0.5 * h]);
    for k in 0..n {
        t.push([top, p(m, k), p(m, k + 1)]);
        t.push([bottom, p(0, k + 1), p(0, k)]);
    }
    TriMesh::new(v, t).unwrap()
}

/// A closed cone, apex down at `z = 0`, base of radius `r` at `z = h`: `n` facets around, `m`
/// rings from apex to base, base cap as a fan. Outward winding.
pub fn cone(r: f64, h: f64, n: usize, m: usize) -> TriMesh {
    let mut v = vec![[0.0, 0.0, 0.0]];
    for j in 1..=m {
        let s = j as f64 / m as f64;
        for k in 0..n {
            let a = 2.0 * PI * k as f64 / n as f64;
            v.push([s * r * a.cos(), s * r * a.sin(), s * h]);
        }
    }
    let p = |j: usize, k: usize| (1 + (j - 1) * n + k % n) as u32;
    let mut t = Vec::new();
    for k in 0..n {
        t.push([0, p(1, k + 1), p(1, k)]);
    }
    for j in 1..m {
        for k in 0..n {
            t.push([p(j, k), p(j, k + 1), p(j + 1, k + 1)]);
            t.push([p(j, k), p(j + 1, k + 1), p(j + 1, k)]);
        }
    }
    let c = v.len() as u32;
    v.push([0.0, 0.0, h]);
    for k in 0..n {
        t.push([c, p(m, k), p(m, k + 1)]);
    }
    TriMesh::new(v, t).unwrap()
}

pub fn rel(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(sub(a, b)) / norm(b).max(1e-300)
}
