//! 3D-RFT (`law::agarwal2023`): physics checks built from symmetry, limits and convergence.
//! The comparison with the public MATLAB implementation KKKobefeng/3D-RFT run under GNU Octave
//! is in `rft3d_octave.rs`.
//!
//! Numbers here come from the physics (a symmetry, a limit, a refinement study); none is pasted
//! output of this code.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod rft3d_common;
use rft3d_common::*;
use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::FacetMesh;
use sandhopper_rft::law::agarwal2023::{Agarwal2023, Rft3dCoefficients, Rft3dMedium, monomials};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::law::{BATCH, ElementLaw, LawBatch};
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::{dot, norm, sub};
use std::f64::consts::{FRAC_PI_2, PI};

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
