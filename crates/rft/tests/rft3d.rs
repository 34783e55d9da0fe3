//! 3D-RFT (`law::agarwal2023`): physics checks built from symmetry, limits and convergence, and
//! the comparison with the public MATLAB implementation KKKobefeng/3D-RFT run under GNU Octave
//! (figures in `tests/data/rft3d_reference/`, procedure in its README and in
//! `docs/validation/rft3d.md`).
//!
//! Numbers here come from the physics (a symmetry, a limit, a refinement study) or from the
//! stored reference figures; none is pasted output of this code.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{
    BodyMotion, FacetLoad, FacetMesh, KernelScratch, Terrain, Wrench, integrate,
};
use sandhopper_rft::law::agarwal2023::{Agarwal2023, Rft3dCoefficients, Rft3dMedium, monomials};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::law::{BATCH, ElementLaw, LawBatch};
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::{cross, dot, norm, sub};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

// ------------------------------------------------------------------ helpers

const UP: [f64; 3] = [0.0, 0.0, 1.0];

/// The medium of KKKobefeng/3D-RFT's `main.m` (rho_c 1617 kg/m^3, mu_int 1.07, mu_surf 0.1806).
fn matlab_medium() -> (Rft3dMedium, f64) {
    (Rft3dMedium::new(1617.0, 1.07), 0.1806)
}

fn law() -> Agarwal2023 {
    let (m, mu_surf) = matlab_medium();
    Agarwal2023::from_medium(m, mu_surf).unwrap()
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = norm(a);
    [a[0] / l, a[1] / l, a[2] / l]
}
fn rot_x(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}
fn rot_y(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}
fn rot_z(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}
fn matmul(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}
fn mv(a: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}
const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn motion(rotation: [[f64; 3]; 3], centre: [f64; 3], v: [f64; 3], w: [f64; 3]) -> BodyMotion {
    BodyMotion {
        rotation,
        translation_m: centre,
        reference_point_m: centre,
        linear_velocity_m_per_s: v,
        angular_velocity_rad_per_s: w,
    }
}

fn wrench<L: ElementLaw>(law: &L, mesh: &FacetMesh, m: &BodyMotion) -> Wrench {
    integrate(
        law,
        mesh,
        m,
        &Terrain::flat(0.0),
        &mut KernelScratch::default(),
        None,
    )
}

fn wrench_and_loads<L: ElementLaw>(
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

fn transform(mesh: &TriMesh, r: [[f64; 3]; 3], t: [f64; 3]) -> TriMesh {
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
fn cylinder(r: f64, h: f64, n: usize, m: usize) -> TriMesh {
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
fn cone(r: f64, h: f64, n: usize, m: usize) -> TriMesh {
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

fn rel(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(sub(a, b)) / norm(b).max(1e-300)
}

// ------------------------------------------------------------------ the law itself

/// Every entry of SI Table S3 (module doc of `agarwal2023`), and the one entry in which
/// KKKobefeng/3D-RFT differs.
#[test]
fn golden_coefficients() {
    let c = Rft3dCoefficients::PAPER;
    #[rustfmt::skip]
    let table: [[f64; 3]; 20] = [
        [0.00212, -0.06796, -0.02634], [-0.02320, -0.10941, -0.03436],
        [-0.20890, 0.04725, 0.45256], [-0.43083, -0.06914, 0.00835],
        [-0.00259, -0.05835, 0.02553], [0.48872, -0.65880, -1.31290],
        [-0.00415, -0.11985, -0.05532], [0.07204, -0.25739, 0.06790],
        [-0.02750, -0.26834, -0.16404], [-0.08772, 0.02692, 0.02287],
        [0.01992, -0.00736, 0.02927], [-0.45961, 0.63758, 0.95406],
        [0.40799, 0.08997, -0.00131], [-0.10107, 0.21069, -0.11028],
        [-0.06576, 0.04748, 0.01487], [0.05664, 0.20406, -0.02730],
        [-0.09269, 0.18519, 0.10911], [0.01892, 0.04934, -0.04097],
        [0.01033, 0.13527, 0.07881], [0.15120, -0.33207, -0.27519],
    ];
    for (k, row) in table.iter().enumerate() {
        assert_eq!([c.c1[k], c.c2[k], c.c3[k]], *row, "row {}", k + 1);
    }
    let kk = Rft3dCoefficients::KKKOBEFENG;
    for k in 0..20 {
        assert_eq!(kk.c1[k], c.c1[k]);
        assert_eq!(kk.c3[k], c.c3[k]);
        assert_eq!(kk.c2[k], if k == 16 { 0.18589 } else { c.c2[k] });
    }
    // Monomial order of the table: x1 = 2, x2 = 3, x3 = 5 makes every term distinct.
    let t = monomials(2.0, 3.0, 5.0);
    let want = [
        1.0, 2.0, 3.0, 5.0, 4.0, 9.0, 25.0, 6.0, 15.0, 10.0, 8.0, 27.0, 125.0, 18.0, 12.0, 75.0,
        45.0, 20.0, 50.0, 30.0,
    ];
    assert_eq!(t, want);
    // The nested evaluation of `f` is the monomial sum of the table.
    for x1 in [-1.0, -0.4, 0.0, 0.7, 1.0] {
        for x2 in [0.0, 0.3, 0.8, 1.0] {
            for x3 in [-1.0, -0.2, 0.5, 1.0] {
                let t = monomials(x1, x2, x3);
                let f = c.f(x1, x2, x3);
                for (i, row) in [&c.c1, &c.c2, &c.c3].into_iter().enumerate() {
                    let sum: f64 = (0..20).map(|k| row[k] * t[k]).sum();
                    assert!((f[i] - sum).abs() < 1e-14, "f{} at {x1} {x2} {x3}", i + 1);
                }
            }
        }
    }
}

#[test]
fn xi_n_from_the_medium() {
    // mu = 0.5: 894/8 - 386/4 + 89/2 = 111.75 - 96.5 + 44.5 = 59.75.
    let m = Rft3dMedium {
        rho_c_kg_per_m3: 1500.0,
        mu_int: 0.5,
        gravity_m_per_s2: 9.81,
    };
    assert!((m.xi_n_n_per_m3() - 1500.0 * 9.81 * 59.75).abs() < 1e-6);
    // Linear in g (RFT stress scales with rho g).
    let moon = Rft3dMedium {
        gravity_m_per_s2: 1.62,
        ..m
    };
    assert!((moon.xi_n_n_per_m3() / m.xi_n_n_per_m3() - 1.62 / 9.81).abs() < 1e-15);
    assert!(Agarwal2023::from_medium(Rft3dMedium::new(-1.0, 0.4), 0.2).is_err());
    assert!(Agarwal2023::with_xi_n(1e6, f64::NAN).is_err());
    assert!(law().with_v_reg(0.0).is_err());
    let mut bad = Rft3dCoefficients::PAPER;
    bad.c3[4] = f64::INFINITY;
    assert!(law().with_coefficients(bad).is_err());
}

/// A horizontal plate of area `A` at depth `z` pushed straight down: `beta = 0`, `gamma = pi/2`
/// (`x1 = x2 = x3 = 1`), `alpha_gen = -(f1 + f2 + f3) z^`, all normal; `F_z = xi_n p A z` with
/// `p = -(sum of all 60 coefficients)`. Pulled straight up the bottom trails and the top face
/// leads with `x1 = -1`, `x2 = 1`, `x3 = -1`.
#[test]
fn horizontal_plate_closed_form() {
    let c = Rft3dCoefficients::PAPER;
    let p_down = -(c.c1.iter().sum::<f64>() + c.c2.iter().sum::<f64>() + c.c3.iter().sum::<f64>());
    assert!(p_down > 0.0, "the fit must resist vertical penetration");
    let law = law();
    let xi = law.xi_n_n_per_m3;
    let plate =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.1, 0.1, 0.002], [4, 4, 1]).unwrap());
    let z = 0.05;
    let w = wrench(
        &law,
        &plate,
        &motion(IDENTITY, [0.0, 0.0, -z], [0.0, 0.0, -0.1], [0.0; 3]),
    );
    // Bottom (depth z + 0.001) only: the top trails, the edges are edge-on.
    let want = xi * p_down * 0.01 * (z + 0.001);
    assert!(
        (w.force_n[2] / want - 1.0).abs() < 1e-12,
        "{} vs {want}",
        w.force_n[2]
    );
    assert!(w.force_n[0].abs() < 1e-9 * want && w.force_n[1].abs() < 1e-9 * want);
    // Pulled up: [f1, f2, f3] at (-1, 1, -1), alpha_gen = f1 (-z^) + f2 z^ - f3 z^ on n = +z^.
    let [f1, f2, f3] = c.f(-1.0, 1.0, -1.0);
    let p_up = -(-f1 + f2 - f3);
    let w = wrench(
        &law,
        &plate,
        &motion(IDENTITY, [0.0, 0.0, -z], [0.0, 0.0, 0.1], [0.0; 3]),
    );
    let want = -xi * p_up.max(0.0) * 0.01 * (z - 0.001);
    assert!(
        (w.force_n[2] - want).abs() <= 1e-12 * want.abs().max(1.0),
        "{} vs {want}",
        w.force_n[2]
    );
    println!(
        "horizontal plate: alpha_z/xi_n = {p_down:.5} pushed down, {:.5} pulled up (ratio {:.3})",
        -p_up.max(0.0),
        p_up / p_down
    );
}

/// The law never does positive work on an element, and the scalar and batched paths give the
/// same bits (a grid over directions, both signs of every component).
#[test]
fn dissipative_and_batch_equals_scalar() {
    let law = law();
    let mut dirs = Vec::new();
    for i in 0..24 {
        for j in 0..13 {
            let th = 2.0 * PI * i as f64 / 24.0 + 0.01;
            let ph = PI * j as f64 / 12.0 - FRAC_PI_2 + 0.003;
            dirs.push([ph.cos() * th.cos(), ph.cos() * th.sin(), ph.sin()]);
        }
    }
    let mut batch = LawBatch::default();
    let mut expect = Vec::new();
    let mut loaded = 0;
    let (mut pulls, mut along) = (0usize, 0usize);
    for (a, n) in dirs.iter().enumerate() {
        for (b, d) in dirs.iter().enumerate().step_by(3) {
            let v = [0.3 * d[0], 0.3 * d[1], 0.3 * d[2]];
            let s = law.element(*n, v, UP);
            if let Some(s) = s {
                loaded += 1;
                let p = dot(s.per_depth, v);
                assert!(
                    p <= 1e-9 * norm(s.per_depth) * 0.3,
                    "positive work {p} at n {n:?} v {v:?}"
                );
                let (pu, al) = law.guards(*n, v, UP);
                pulls += pu as usize;
                along += al as usize;
            }
            let i = batch.len;
            for c in 0..3 {
                batch.n[c][i] = n[c];
                batch.v[c][i] = v[c];
            }
            batch.len += 1;
            expect.push(s);
            if batch.len == BATCH || (a + 1 == dirs.len() && b + 3 >= dirs.len()) {
                law.element_batch(UP, &mut batch);
                for (i, e) in expect.drain(..).enumerate() {
                    assert_eq!(batch.loaded[i], e.is_some());
                    if let Some(e) = e {
                        for c in 0..3 {
                            assert_eq!(batch.per_depth[c][i].to_bits(), e.per_depth[c].to_bits());
                        }
                    }
                }
                batch.len = 0;
            }
        }
    }
    println!(
        "guards over {loaded} leading (n, v) pairs: tensile normal dropped {pulls} ({:.2} %), \
         component along +v removed {along} ({:.2} %)",
        100.0 * pulls as f64 / loaded as f64,
        100.0 * along as f64 / loaded as f64
    );
    assert!(loaded > 10_000);
}

/// Continuous at rest: below `v_reg` the stress is the full stress times `|v| / v_reg`.
#[test]
fn regularised_near_zero_speed() {
    let law = law().with_v_reg(1e-3).unwrap();
    let n = unit([0.3, -0.2, -0.9]);
    let d = unit([0.5, 0.1, -0.8]);
    let at = |s: f64| {
        law.element(n, [s * d[0], s * d[1], s * d[2]], UP)
            .unwrap()
            .per_depth
    };
    let full = at(1.0);
    assert!(rel(at(1e-3), full) < 1e-14);
    let half = at(0.5e-3);
    for c in 0..3 {
        assert!((half[c] - 0.5 * full[c]).abs() <= 1e-12 * norm(full));
    }
    assert!(norm(at(1e-9)) < 2e-6 * norm(full));
    assert!(law.element(n, [0.0; 3], UP).is_none());
}

/// Frame independence: the same element in a rotated frame (rotated `up`) gives the rotated
/// stress.
#[test]
fn frame_independent() {
    let law = law();
    let r = matmul(rot_z(0.7), matmul(rot_x(-0.4), rot_y(1.1)));
    for (n, v) in [
        ([0.3, -0.2, -0.9], [0.5, 0.1, -0.8]),
        ([0.0, 1.0, 0.0], [0.2, 0.9, 0.1]),
        ([-0.6, 0.0, 0.8], [-0.3, 0.2, 0.9]),
    ] {
        let n = unit(n);
        let s = law.element(n, v, UP).unwrap().per_depth;
        let rs = law
            .element(mv(r, n), mv(r, v), mv(r, UP))
            .unwrap()
            .per_depth;
        assert!(rel(rs, mv(r, s)) < 1e-12);
    }
}

/// The fit's jump across vertical plate orientations (`n.z = 0`, where the plate normal
/// switches between `n` and `-n`): measured and reported, bounded.
#[test]
fn jump_at_vertical_plates_is_small() {
    let law = law();
    let mut worst: f64 = 0.0;
    let mut at = (0.0, 0.0);
    for g in [-1.2f64, -0.6, -0.2, 0.0, 0.3, 0.7, 1.2] {
        for psi in [0.0f64, 0.4, 0.9, 1.3] {
            let v = [g.cos(), 0.0, -g.sin()];
            let nh = [psi.cos(), psi.sin(), 0.0];
            let e = 1e-9;
            let above = law
                .element(unit([nh[0], nh[1], e]), v, UP)
                .unwrap()
                .per_depth;
            let below = law
                .element(unit([nh[0], nh[1], -e]), v, UP)
                .unwrap()
                .per_depth;
            let j = norm(sub(above, below)) / norm(above).max(norm(below));
            if j > worst {
                (worst, at) = (j, (g, psi));
            }
        }
    }
    println!(
        "largest relative jump of the stress across n.z = 0: {worst:.4} at gamma {:.1} rad, \
         psi {:.1} rad",
        at.0, at.1
    );
    assert!(worst < 0.3, "{worst}");
}

// ------------------------------------------------------------------ symmetry and limits

/// A disk (axis vertical) moving obliquely: the force does not depend on the disk's yaw about
/// its axis. Exact (round-off) for yaws by whole sectors; within the faceting error otherwise,
/// and that error falls with refinement.
#[test]
fn disk_forces_do_not_depend_on_yaw() {
    let law = law();
    let v = [0.4, 0.1, -0.3];
    let f = |n: usize, yaw: f64| {
        let disk = FacetMesh::from_trimesh(&cylinder(0.05, 0.01, n, 1));
        wrench(
            &law,
            &disk,
            &motion(rot_z(yaw), [0.0, 0.0, -0.06], v, [0.0; 3]),
        )
        .force_n
    };
    let base = f(64, 0.0);
    for k in [1, 5, 17] {
        let y = 2.0 * PI * k as f64 / 64.0;
        assert!(rel(f(64, y), base) < 1e-9, "sector yaw {k}");
    }
    let spread = |n: usize| {
        let b = f(n, 0.0);
        [0.13, 0.31, 0.77]
            .iter()
            .map(|y| rel(f(n, *y * 2.0 * PI / n as f64), b))
            .fold(0.0, f64::max)
    };
    let (s32, s128) = (spread(32), spread(128));
    println!("disk yaw spread: 32 sectors {s32:.2e}, 128 sectors {s128:.2e}");
    assert!(s128 < 1e-3 && s128 < s32);
}

/// A box symmetric about `y = 0` moving with `v_y` and `-v_y`: mirror images.
#[test]
fn mirror_symmetric() {
    let law = law();
    let b =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.08, 0.06, 0.04], [4, 4, 2]).unwrap());
    let r = rot_y(0.35);
    for (vx, vy, vz) in [(0.5, 0.3, -0.4), (-0.2, 0.6, 0.3), (0.0, 0.4, -0.2)] {
        let a = wrench(
            &law,
            &b,
            &motion(r, [0.0, 0.0, -0.02], [vx, vy, vz], [0.0; 3]),
        );
        let m = wrench(
            &law,
            &b,
            &motion(r, [0.0, 0.0, -0.02], [vx, -vy, vz], [0.0; 3]),
        );
        let s = norm(a.force_n);
        assert!((a.force_n[0] - m.force_n[0]).abs() < 1e-9 * s);
        assert!((a.force_n[1] + m.force_n[1]).abs() < 1e-9 * s);
        assert!((a.force_n[2] - m.force_n[2]).abs() < 1e-9 * s);
        // In the symmetry plane (v_y = 0) there is no side force.
        let p = wrench(
            &law,
            &b,
            &motion(r, [0.0, 0.0, -0.02], [vx, 0.0, vz], [0.0; 3]),
        );
        assert!(p.force_n[1].abs() < 1e-9 * norm(p.force_n));
    }
}

/// A vertical plate dragged along `y`, yawed from face-on (0) to edge-on (90 deg): the drag
/// falls as it turns, and a side force appears in between (the `psi` dependence the planar
/// recipe lacks, physics.md section 2).
#[test]
fn yawed_vertical_plate_drag_falls_and_side_force_appears() {
    let law = law();
    let li = Li2013::new(Coefficients::GENERIC, 2.0);
    // 0.1 m wide (x), 2 mm thick (y), 0.06 m tall, top 0.02 m below the surface.
    let plate =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.1, 0.002, 0.06], [8, 1, 6]).unwrap());
    let v = [0.0, 0.2, 0.0];
    let mut drags = Vec::new();
    println!("yaw deg | rft3d drag N, side N | rft drag N, side N");
    for deg in [0.0f64, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
        let m = motion(rot_z(deg.to_radians()), [0.0, 0.0, -0.05], v, [0.0; 3]);
        let w = wrench(&law, &plate, &m);
        let wl = wrench(&li, &plate, &m);
        println!(
            "{deg:5.0} | {:9.3} {:8.3} | {:9.3} {:8.3}",
            -w.force_n[1], w.force_n[0], -wl.force_n[1], wl.force_n[0]
        );
        assert!(w.power_w <= 0.0);
        drags.push((deg, -w.force_n[1], w.force_n[0]));
    }
    // From 30 deg on the drag falls monotonically to edge-on; below 30 deg it stays within a
    // few per cent of face-on (the fit's own weak dependence on psi near 0, plus the leading
    // 2 mm edge).
    for pair in drags[2..].windows(2) {
        assert!(pair[1].1 < pair[0].1, "drag must fall: {pair:?}");
    }
    let (d0, d90) = (drags[0].1, drags[6].1);
    assert!(drags[1].1 < 1.05 * d0 && drags[2].1 < 1.05 * d0);
    assert!(d90 < 0.1 * d0, "edge-on drag {d90} vs face-on {d0}");
    assert!(drags[0].2.abs() < 1e-9 * d0 && drags[6].2.abs() < 1e-6 * d0);
    for &(deg, d, side) in &drags[1..6] {
        assert!(side.abs() > 0.02 * d, "no side force at {deg} deg");
    }
}

/// Refinement of a cylinder (axis tilted, moving obliquely, fully buried and half buried) and
/// of a cone (tip down, sinking and sliding): successive differences shrink, the finest pair
/// agrees to 1e-3.
#[test]
fn converges_with_mesh_resolution() {
    let law = law();
    type MeshOfResolution = Box<dyn Fn(usize) -> TriMesh>;
    let cases: [(&str, MeshOfResolution, [f64; 3], [f64; 3]); 3] = [
        (
            "cylinder buried",
            Box::new(|n| transform(&cylinder(0.02, 0.06, n, n / 4), rot_y(0.5), [0.0; 3])),
            [0.0, 0.0, -0.1],
            [0.3, 0.2, -0.5],
        ),
        (
            "cylinder half buried",
            Box::new(|n| transform(&cylinder(0.02, 0.06, n, n / 4), rot_y(0.5), [0.0; 3])),
            [0.0, 0.0, 0.0],
            [0.3, 0.2, -0.5],
        ),
        (
            "cone",
            Box::new(|n| cone(0.025, 0.05, n, n / 4)),
            [0.0, 0.0, -0.07],
            [0.2, -0.1, -0.6],
        ),
    ];
    for (name, mesh, centre, v) in cases {
        let fs: Vec<[f64; 3]> = [16usize, 32, 64, 128, 256]
            .iter()
            .map(|&n| {
                let m = FacetMesh::from_trimesh(&mesh(n));
                wrench(&law, &m, &motion(IDENTITY, centre, v, [0.0, 0.0, 1.5])).force_n
            })
            .collect();
        let d: Vec<f64> = fs.windows(2).map(|p| rel(p[0], p[1])).collect();
        println!(
            "{name}: F(256) = {:?} N, successive rel. differences {:?}",
            fs[4],
            d.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>()
        );
        for p in d.windows(2) {
            assert!(p[1] < p[0], "{name}: not converging {d:?}");
        }
        assert!(d[3] < 1e-3, "{name}: {d:?}");
    }
}

/// Motion in the vertical plane of the normal (the only case the planar recipe is exact for):
/// rft3d against li2013 (`rft`), both calibrated on the same vertical penetration of a
/// horizontal plate (`xi_n` chosen so that `alpha_z(0, pi/2)` agrees). Different fits, so
/// only sanity is asserted (both resist the motion); the ratios are reported.
#[test]
fn in_plane_motion_compared_with_li2013() {
    let li = Li2013::new(Coefficients::GENERIC, 2.0);
    let c = Rft3dCoefficients::PAPER;
    let p_down = -(c.c1.iter().sum::<f64>() + c.c2.iter().sum::<f64>() + c.c3.iter().sum::<f64>());
    let xi = 2.0e6 * Coefficients::GENERIC.alpha(0.0, FRAC_PI_2).z / p_down;
    let law = Agarwal2023::with_xi_n(xi, 0.4).unwrap();
    let plate =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.1, 0.05, 0.002], [4, 2, 1]).unwrap());
    println!("tilt deg  gamma deg | rft3d Fx Fz N | rft Fx Fz N | ratio |F3d|/|Frft|");
    let mut ratios = Vec::new();
    for tilt in [0.0f64, 30.0, 60.0, 85.0] {
        for gdeg in [90.0f64, 60.0, 30.0, 0.0, -30.0, -60.0] {
            let g = gdeg.to_radians();
            let v = [0.2 * g.cos(), 0.0, -0.2 * g.sin()];
            // Tilt about y: the normal stays in the x-z plane, the plane of the motion.
            let m = motion(rot_y(tilt.to_radians()), [0.0, 0.0, -0.08], v, [0.0; 3]);
            let a = wrench(&law, &plate, &m);
            let b = wrench(&li, &plate, &m);
            assert!(a.power_w <= 0.0 && b.power_w <= 0.0);
            assert!(
                dot(a.force_n, v) < 0.0,
                "rft3d must resist at tilt {tilt} gamma {gdeg}"
            );
            assert!(
                dot(b.force_n, v) < 0.0,
                "rft must resist at tilt {tilt} gamma {gdeg}"
            );
            assert!(a.force_n[1].abs() < 1e-9 * norm(a.force_n));
            let r = norm(a.force_n) / norm(b.force_n);
            ratios.push(r);
            println!(
                "{tilt:5.0} {gdeg:6.0} | {:8.2} {:8.2} | {:8.2} {:8.2} | {r:.3}",
                a.force_n[0], a.force_n[2], b.force_n[0], b.force_n[2]
            );
        }
    }
    assert!((ratios[0] - 1.0).abs() < 1e-9, "calibration point");
    assert!(ratios.iter().all(|r| r.is_finite() && *r > 0.0));
}

// ------------------------------------------------------------------ the Octave comparison

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rft3d_reference")
}

/// One validation case on a mesh of ours: the mesh (world frame, m) and a rigid motion in the
/// convention of KKKobefeng/3D-RFT's `calcVelocity.m` (translation `speed * dir`, and with
/// `rotation` the velocity `omega x (p - c) + speed * dir` about `c = (0, 0, -0.1) m`).
struct Case {
    name: String,
    mesh: TriMesh,
    dir: [f64; 3],
    speed_m_per_s: f64,
    omega_rad_per_s: Option<[f64; 3]>,
}

const ROTATION_CENTRE_M: [f64; 3] = [0.0, 0.0, -0.1];

/// A motion of the validation: name, direction, angular velocity (rad/s) if it rotates.
type NamedMotion = (&'static str, [f64; 3], Option<[f64; 3]>);

fn our_validation_meshes() -> Vec<(String, TriMesh)> {
    let boxm = TriMesh::subdivided_box([0.08, 0.05, 0.03], [4, 3, 2]).unwrap();
    let cyl = cylinder(0.02, 0.06, 24, 3);
    let con = cone(0.025, 0.05, 32, 4);
    let mut out = Vec::new();
    for (depth_name, dz) in [("d10", -0.10), ("d25", -0.25)] {
        let r = matmul(rot_z(0.4), matmul(rot_y(0.3), rot_x(0.2)));
        out.push((
            format!("box_{depth_name}"),
            transform(&boxm, r, [0.01, -0.02, dz]),
        ));
        out.push((
            format!("cylinder_{depth_name}"),
            transform(&cyl, rot_y(0.5), [0.0, 0.01, dz]),
        ));
        out.push((
            format!("cone_{depth_name}"),
            transform(&con, rot_x(0.25), [-0.01, 0.0, dz - 0.025]),
        ));
    }
    out
}

fn our_validation_cases() -> Vec<Case> {
    let motions: [NamedMotion; 6] = [
        ("down_oblique", [0.6, 0.3, -0.74], None),
        ("up_oblique", [-0.5, 0.8, 0.33], None),
        ("down", [0.0, 0.0, -1.0], None),
        ("sideways", [0.8, -0.6, 0.0], None),
        ("spin_sink", [0.2, -0.1, -0.97], Some([0.0, 0.0, -2.0 * PI])),
        ("tumble", [0.6, 0.3, -0.74], Some([3.0, -1.5, 2.0])),
    ];
    let mut cases = Vec::new();
    for (mname, mesh) in our_validation_meshes() {
        for (name, dir, omega) in motions {
            cases.push(Case {
                name: format!("{mname}_{name}"),
                mesh: mesh.clone(),
                dir: unit(dir),
                speed_m_per_s: 0.05,
                omega_rad_per_s: omega,
            });
        }
    }
    cases
}

fn case_motion(c: &Case) -> BodyMotion {
    BodyMotion {
        rotation: IDENTITY,
        translation_m: [0.0; 3],
        reference_point_m: ROTATION_CENTRE_M,
        linear_velocity_m_per_s: c.dir.map(|d| d * c.speed_m_per_s),
        angular_velocity_rad_per_s: c.omega_rad_per_s.unwrap_or([0.0; 3]),
    }
}

fn write_ascii_stl_mm(path: &Path, mesh: &TriMesh) {
    let mut s = String::from("solid rft3d\n");
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.vertices[i as usize].map(|c| c * 1000.0));
        let n = unit(cross(sub(p[1], p[0]), sub(p[2], p[0])));
        s += &format!(
            "facet normal {:e} {:e} {:e}\nouter loop\n",
            n[0], n[1], n[2]
        );
        for q in p {
            s += &format!("vertex {:.17e} {:.17e} {:.17e}\n", q[0], q[1], q[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s += "endsolid rft3d\n";
    std::fs::write(path, s).unwrap();
}

/// Writes the validation meshes (ASCII STL in mm, the unit of KKKobefeng/3D-RFT) and the case
/// table to `$RFT3D_EXPORT_DIR`, for the Octave run described in the data README.
#[test]
#[ignore = "writes the inputs of the Octave comparison; run by hand"]
fn export_validation_inputs() {
    let dir = PathBuf::from(std::env::var("RFT3D_EXPORT_DIR").unwrap());
    std::fs::create_dir_all(&dir).unwrap();
    for (name, mesh) in our_validation_meshes() {
        write_ascii_stl_mm(&dir.join(format!("{name}.stl")), &mesh);
    }
    let mut table = String::new();
    for c in our_validation_cases() {
        let mesh = c.name.splitn(3, '_').take(2).collect::<Vec<_>>().join("_");
        let w = c.omega_rad_per_s.unwrap_or([0.0; 3]);
        table += &format!(
            "{} {} {:.17e} {:.17e} {:.17e} {:.17e} {} {:.17e} {:.17e} {:.17e}\n",
            c.name,
            mesh,
            c.dir[0],
            c.dir[1],
            c.dir[2],
            c.speed_m_per_s,
            c.omega_rad_per_s.is_some() as u8,
            w[0],
            w[1],
            w[2]
        );
    }
    std::fs::write(dir.join("cases.txt"), table).unwrap();
}

struct RefFacet {
    facet: usize,
    alpha: [f64; 3],
    force: [f64; 3],
    n_dot_vhat: f64,
    /// MATLAB made the normal stress compressive (`findAlpha.m`, fitted normal stress pulling).
    tensile_fix: bool,
    /// MATLAB flipped the tangential stress to oppose the motion.
    tangent_flip: bool,
    /// MATLAB set `psi = 0` because the normal's horizontal part is exactly across `r^`.
    psi_zero: bool,
}

impl RefFacet {
    fn flagged(&self) -> bool {
        self.tensile_fix || self.tangent_flip || self.psi_zero
    }
}

fn read_facets(path: &Path) -> Vec<RefFacet> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            RefFacet {
                facet: f[0] as usize,
                alpha: [f[1], f[2], f[3]],
                force: [f[4], f[5], f[6]],
                n_dot_vhat: f[9],
                tensile_fix: f[10] > 0.0,
                tangent_flip: f[11] > 0.0,
                psi_zero: f[12] > 0.0,
            }
        })
        .collect()
}

/// `name -> [Fx, Fy, Fz, Tx, Ty, Tz]` (N, N m; torque about the origin of the case).
fn read_net(path: &Path) -> std::collections::HashMap<String, [f64; 6]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .map(|l| {
            let mut it = l.split(',');
            let name = it.next().unwrap().to_string();
            let v: Vec<f64> = it.map(|x| x.parse().unwrap()).collect();
            (name, [v[0], v[1], v[2], v[3], v[4], v[5]])
        })
        .collect()
}

/// Our meshes, the MATLAB code run with the centroid as facet point (so that depth and
/// velocity are taken where the kernel takes them): facet by facet, the stress per depth
/// agrees to 1e-6 wherever both formulations are the same law; the facets where they are not
/// (edge-on faces that MATLAB loads, its sign fixes and its `psi = 0` special case) are
/// counted and their share of the net force is bounded.
#[test]
fn octave_reference_our_meshes_facet_by_facet() {
    let law = law()
        .with_coefficients(Rft3dCoefficients::KKKOBEFENG)
        .unwrap();
    let net = read_net(&data_dir().join("ours_centroid_net.csv"));
    let mut worst_alpha: f64 = 0.0;
    let mut worst_net: f64 = 0.0;
    let mut summary = String::new();
    for c in our_validation_cases() {
        let mesh = FacetMesh::from_trimesh(&c.mesh);
        let (w, loads) = wrench_and_loads(&law, &mesh, &case_motion(&c));
        let reference =
            read_facets(&data_dir().join(format!("ours_centroid/{}_facets.csv", c.name)));
        let ours: std::collections::HashMap<usize, &FacetLoad> =
            loads.iter().map(|l| (l.facet as usize, l)).collect();
        let (mut compared, mut excluded) = (0usize, 0usize);
        // Why excluded: edge-on (MATLAB loads n.v = 0), tensile fix, tangent flip, psi = 0.
        let mut why = [0usize; 4];
        let mut f_common = [0.0; 3];
        let mut f_ref_common = [0.0; 3];
        let mut f_excluded = [0.0; 3];
        let mut case_worst: f64 = 0.0;
        for r in &reference {
            let same_law = !r.flagged() && r.n_dot_vhat > 1e-9;
            match (same_law, ours.get(&r.facet)) {
                (true, Some(l)) => {
                    let alpha = l.force_n.map(|f| f / (l.area_m2 * l.mean_depth_m));
                    case_worst = case_worst.max(rel(alpha, r.alpha));
                    for k in 0..3 {
                        f_common[k] += l.force_n[k];
                        f_ref_common[k] += r.force[k];
                    }
                    compared += 1;
                }
                (true, None) => panic!("{}: facet {} leads in MATLAB only", c.name, r.facet),
                (false, _) => {
                    why[0] += (r.n_dot_vhat <= 1e-9) as usize;
                    why[1] += r.tensile_fix as usize;
                    why[2] += r.tangent_flip as usize;
                    why[3] += r.psi_zero as usize;
                    excluded += 1;
                    for k in 0..3 {
                        f_excluded[k] += r.force[k];
                    }
                }
            }
        }
        // Every facet we load is one MATLAB loads too.
        let refset: std::collections::HashSet<usize> = reference.iter().map(|r| r.facet).collect();
        assert!(
            loads.iter().all(|l| refset.contains(&(l.facet as usize))),
            "{}",
            c.name
        );
        let r_net = net[&c.name];
        let ref_force = [r_net[0], r_net[1], r_net[2]];
        let common = rel(f_common, f_ref_common);
        worst_alpha = worst_alpha.max(case_worst);
        worst_net = worst_net.max(common);
        summary += &format!(
            "{:28} facets compared {compared:4}, excluded {excluded:3} {why:?} | max rel alpha {case_worst:.1e} | \
             net(common) {common:.1e} | net all: ours {:?} MATLAB {:?} (excluded share {:.2e})\n",
            c.name,
            w.force_n.map(|x| (x * 1e3).round() / 1e3),
            ref_force.map(|x| (x * 1e3).round() / 1e3),
            norm(f_excluded) / norm(ref_force)
        );
        assert!(compared > 0, "{}", c.name);
        assert!(case_worst < 1e-6, "{}: {case_worst}", c.name);
        assert!(common < 1e-6, "{}: {common}", c.name);
    }
    println!(
        "{summary}worst facet alpha {worst_alpha:.2e}, worst net over common facets {worst_net:.2e}"
    );
}

/// Read a binary STL (mm) into a mesh in m, vertices not merged.
fn read_binary_stl_m(path: &Path) -> TriMesh {
    let b = std::fs::read(path).unwrap();
    let n = u32::from_le_bytes(b[80..84].try_into().unwrap()) as usize;
    assert_eq!(b.len(), 84 + 50 * n, "{}: not a binary STL", path.display());
    let mut v = Vec::with_capacity(3 * n);
    let mut t = Vec::with_capacity(n);
    for i in 0..n {
        let o = 84 + 50 * i + 12;
        for k in 0..3 {
            let p = [0, 1, 2].map(|c| {
                let at = o + 12 * k + 4 * c;
                f64::from(f32::from_le_bytes(b[at..at + 4].try_into().unwrap())) / 1000.0
            });
            v.push(p);
        }
        t.push([3 * i as u32, 3 * i as u32 + 1, 3 * i as u32 + 2]);
    }
    TriMesh::new(v, t).unwrap()
}

/// The cases run on KKKobefeng/3D-RFT's own meshes: `(case, mesh file, bottom depth m,
/// direction, omega or none)`; speed 0.002 m/s as in its `main.m`.
#[allow(clippy::type_complexity)]
fn their_cases() -> Vec<(String, &'static str, f64, [f64; 3], Option<[f64; 3]>)> {
    let meshes = [
        "Cylinder/Models/CylinderVeryRough.stl",
        "Cylinder/Models/CylinderRough.stl",
        "Cylinder/Models/CylinderNormal.stl",
        "robot/Models/s1rough.stl",
        "robot/Models/s1normal.stl",
        "robot/Models/t1rough.stl",
        "robot/Models/t1normal.stl",
        "robot/Models/t3rough.stl",
    ];
    let motions: [NamedMotion; 3] = [
        ("main", [0.0, 0.0, -1.0], Some([0.0, 0.0, -2.0 * PI])),
        ("oblique", [0.6, 0.3, -0.74], None),
        ("lateral", [0.8, -0.6, 0.0], None),
    ];
    let mut out = Vec::new();
    for m in meshes {
        let stem = Path::new(m)
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        for depth in [0.18, 0.3] {
            for (mn, d, w) in motions {
                out.push((
                    format!("{stem}_{mn}_d{:.0}", depth * 100.0),
                    m,
                    depth,
                    unit(d),
                    w,
                ));
            }
        }
    }
    out
}

/// Their meshes (from `$RFT3D_STL_DIR`, the checkout of KKKobefeng/3D-RFT; skipped when unset):
/// net forces against the MATLAB code run unchanged (incenter depth, no clipping). The
/// differences are the formulation's, not the law's (see docs/validation/rft3d.md): depth at
/// the incenter against the exact integral, facets crossing the surface clipped here, edge-on
/// faces. Reported, and bounded where the bodies are fully submerged.
#[test]
fn octave_reference_their_meshes() {
    let Ok(root) = std::env::var("RFT3D_STL_DIR") else {
        println!("RFT3D_STL_DIR not set: skipped (see tests/data/rft3d_reference/README.md)");
        return;
    };
    let net = read_net(&data_dir().join("theirs_net.csv"));
    let net_c = read_net(&data_dir().join("theirs_centroid_net.csv"));
    let law = law()
        .with_coefficients(Rft3dCoefficients::KKKOBEFENG)
        .unwrap();
    let mut last_mesh = ("", None::<(TriMesh, f64)>);
    for (name, file, depth, dir, omega) in their_cases() {
        if last_mesh.0 != file {
            let m = read_binary_stl_m(&Path::new(&root).join(file));
            let minz = m
                .vertices
                .iter()
                .map(|p| p[2])
                .fold(f64::INFINITY, f64::min);
            last_mesh = (file, Some((m, minz)));
        }
        let (mesh, minz) = last_mesh.1.as_ref().unwrap();
        let placed = transform(mesh, IDENTITY, [0.0, 0.0, -minz - depth]);
        let top = placed
            .vertices
            .iter()
            .map(|p| p[2])
            .fold(f64::NEG_INFINITY, f64::max);
        let fm = FacetMesh::from_trimesh(&placed);
        let m = BodyMotion {
            rotation: IDENTITY,
            translation_m: [0.0; 3],
            reference_point_m: ROTATION_CENTRE_M,
            linear_velocity_m_per_s: dir.map(|d| d * 0.002),
            angular_velocity_rad_per_s: omega.unwrap_or([0.0; 3]),
        };
        let w = wrench(&law, &fm, &m);
        let paper = wrench(
            &law.with_coefficients(Rft3dCoefficients::PAPER).unwrap(),
            &fm,
            &m,
        );
        let r = net[&name];
        let rc = net_c[&name];
        let f_ref = [r[0], r[1], r[2]];
        let f_refc = [rc[0], rc[1], rc[2]];
        println!(
            "{name:28} top {:+.3} m | ours {:?} | MATLAB {:?} rel {:.2e} | MATLAB centroid rel {:.2e} \
             | SI table vs K's {:.1e}",
            top,
            w.force_n.map(|x| (x * 1e3).round() / 1e3),
            f_ref.map(|x| (x * 1e3).round() / 1e3),
            rel(w.force_n, f_ref),
            rel(w.force_n, f_refc),
            rel(paper.force_n, w.force_n)
        );
        // Oblique translation into the sand: no face is edge-on and few fitted normal stresses
        // pull, so the two agree closely; the spinning (`main`) and horizontal (`lateral`)
        // cases differ by formulation (docs/validation/rft3d.md) and are reported only.
        if name.contains("_oblique_") {
            assert!(rel(w.force_n, f_refc) < 1e-2, "{name}");
        }
    }
}
