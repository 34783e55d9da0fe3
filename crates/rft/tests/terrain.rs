//! The kernel under a sloped or uneven surface (docs/physics/terrain.md): depth is measured
//! vertically below the local surface.
//!
//! * A plane hillside: depth is affine in position, so a plate is clipped exactly; a horizontal
//!   plate fully under a slope feels the force of the flat case at the vertical depth of its
//!   centre, with the centre of pressure moved uphill by the closed form; a plate cut by the
//!   slope feels the exact integral over its submerged part.
//! * The flat plane is the flat bed bit for bit, and a heightfield sampling a hillside gives
//!   the hillside's wrench to round-off (a plane is bilinear).
//! * A curved heightfield: the linearly clipped corner depths converge with mesh refinement
//!   (second order) to a fine reference.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{BodyMotion, FacetMesh, KernelScratch, Terrain, Wrench, integrate};
use sandhopper_rft::law::agarwal2023::{Agarwal2023, Rft3dMedium};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::terrain::{Heightfield, Plane};

const ZETA: f64 = 2.0;

fn li() -> Li2013 {
    Li2013::new(Coefficients::GENERIC, ZETA)
}

fn motion(rotation: [[f64; 3]; 3], centre: [f64; 3], v: [f64; 3], w: [f64; 3]) -> BodyMotion {
    BodyMotion {
        rotation,
        translation_m: centre,
        reference_point_m: centre,
        linear_velocity_m_per_s: v,
        angular_velocity_rad_per_s: w,
    }
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn rot_xy(a: f64, b: f64) -> [[f64; 3]; 3] {
    // Rx(a) Ry(b)
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    [
        [cb, 0.0, sb],
        [sa * sb, ca, -sa * cb],
        [-ca * sb, sa, ca * cb],
    ]
}

fn wrench(mesh: &FacetMesh, m: &BodyMotion, t: &Terrain) -> Wrench {
    integrate(&li(), mesh, m, t, &mut KernelScratch::default(), None)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// A horizontal plate pushed down, wholly below a 20-degree hillside: depth varies linearly
/// across it, so `integral(depth dA) = A d(centre)` and the force is the flat case's at the
/// vertical depth of the plate's centre; the centre of pressure moves uphill by
/// `x_cp = k L^2 / (12 d0)` along the slope's gradient `k` (the first moment of a linear
/// depth over a rectangle).
#[test]
fn plate_under_a_hillside_feels_the_flat_force_at_its_centre_depth() {
    let (lx, ly, b) = (0.08, 0.06, 0.004);
    let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([lx, ly, b], [8, 6, 1]).unwrap());
    let d0 = 0.05; // vertical depth of the bottom face's centre
    let slope = 20f64.to_radians();
    for az in [0.0, 0.7, 2.0] {
        let plane = Plane::hillside(0.0, slope, az);
        let m = motion(I3, [0.0, 0.0, -d0 + b / 2.0], [0.0, 0.0, -0.3], [0.0; 3]);
        let flat = wrench(&mesh, &m, &Terrain::flat(0.0));
        let hill = wrench(&mesh, &m, &Terrain::plane(plane));
        let want = ZETA * 1e6 * d0 * lx * ly;
        assert!(rel(flat.force_n[2], want) < 1e-12);
        assert!(
            rel(hill.force_n[2], want) < 1e-12,
            "{} vs {want}",
            hill.force_n[2]
        );
        // Centre of pressure: (kx lx^2, ky ly^2) / (12 d0) with (kx, ky) the depth gradient,
        // which is the surface gradient (the plate is horizontal).
        let g = plane.gradient;
        let cp = [g[0] * lx * lx / (12.0 * d0), g[1] * ly * ly / (12.0 * d0)];
        let fz = hill.force_n[2];
        // T = r x F with F = (0, 0, fz) at r = (x, y, -b/2) from the centre: (y fz, -x fz, 0).
        assert!(
            (hill.torque_n_m[0] - cp[1] * fz).abs() < 1e-9 * fz * lx,
            "{hill:?}"
        );
        assert!(
            (hill.torque_n_m[1] + cp[0] * fz).abs() < 1e-9 * fz * lx,
            "{hill:?}"
        );
    }
}

/// A horizontal plate cut by a hillside going down along `+x`: the surface crosses its
/// bottom face at `x_c = (z0 - z_b) / tan(slope)`, and the submerged part is the strip
/// `x < x_c` with depth `tan(slope) (x_c - x)`: `integral(depth dA) = ly t (x_c + lx/2)^2 / 2`.
/// The clipping is exact (depth is affine), whatever the facets.
#[test]
fn plate_cut_by_a_hillside_gets_the_exact_clipped_integral() {
    let (lx, ly, b) = (0.08, 0.06, 0.002);
    let slope = 10f64.to_radians();
    let t = slope.tan();
    for n in [1, 3, 7] {
        let mesh =
            FacetMesh::from_trimesh(&TriMesh::subdivided_box([lx, ly, b], [n, n, 1]).unwrap());
        let zb = -0.002; // bottom face height
        let m = motion(I3, [0.0, 0.0, zb + b / 2.0], [0.0, 0.0, -0.3], [0.0; 3]);
        let hill = wrench(&mesh, &m, &Terrain::plane(Plane::hillside(0.0, slope, 0.0)));
        let xc = (0.0 - zb) / t;
        assert!(xc < lx / 2.0 && xc > -lx / 2.0);
        let integral = ly * t * (xc + lx / 2.0).powi(2) / 2.0;
        let want = ZETA * 1e6 * integral;
        assert!(
            rel(hill.force_n[2], want) < 1e-11,
            "n = {n}: {} vs {want}",
            hill.force_n[2]
        );
        // Its centre of pressure, the depth-weighted mean of x over the strip: the strip's
        // far edge -lx/2 plus a third of its width.
        let x_cp = -lx / 2.0 + (xc + lx / 2.0) / 3.0;
        let got = -hill.torque_n_m[1] / hill.force_n[2];
        assert!((got - x_cp).abs() < 1e-12, "n = {n}: {got} vs {x_cp}");
    }
}

/// The horizontal plane gives the flat bed's wrench bit for bit (the same operations), in
/// general motion too, with both laws.
#[test]
fn flat_plane_is_the_flat_bed_bit_for_bit() {
    let mesh =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.08, 0.06, 0.01], [9, 7, 2]).unwrap());
    let m = motion(
        rot_xy(0.3, -0.4),
        [0.01, -0.02, 0.005],
        [0.1, -0.2, -0.3],
        [1.0, 2.0, -0.5],
    );
    let flat = Terrain::flat(0.003);
    let same = Terrain::plane(Plane::hillside(0.003, 0.0, 1.2));
    assert_eq!(same.flat_z(), Some(0.003));
    let a = wrench(&mesh, &m, &flat);
    let b = wrench(&mesh, &m, &same);
    assert_eq!(a, b);
    let l3 = Agarwal2023::from_medium(Rft3dMedium::new(1600.0, 0.4), 0.4).unwrap();
    let a3 = integrate(&l3, &mesh, &m, &flat, &mut KernelScratch::default(), None);
    let b3 = integrate(&l3, &mesh, &m, &same, &mut KernelScratch::default(), None);
    assert_eq!(a3, b3);
}

/// A heightfield sampling a hillside at its nodes is the hillside (a plane is bilinear): the
/// wrench agrees to round-off, in general motion, for a body in any pose.
#[test]
fn heightfield_of_a_plane_is_the_plane() {
    let mesh =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.08, 0.06, 0.01], [9, 7, 2]).unwrap());
    let plane = Plane::hillside(0.01, 15f64.to_radians(), 0.4);
    let (n, c, o) = (21, 0.02, [-0.2, -0.2]);
    let h: Vec<f64> = (0..n * n)
        .map(|k| plane.height_m(o[0] + (k % n) as f64 * c, o[1] + (k / n) as f64 * c))
        .collect();
    let field = Terrain::heightfield(Heightfield::new(n, n, c, o, h).unwrap());
    let hill = Terrain::plane(plane);
    for (rot, v, w) in [
        (I3, [0.0, 0.0, -0.3], [0.0; 3]),
        (rot_xy(0.3, -0.4), [0.1, -0.2, -0.3], [1.0, 2.0, -0.5]),
    ] {
        let m = motion(rot, [0.01, -0.02, 0.0], v, w);
        let a = wrench(&mesh, &m, &hill);
        let b = wrench(&mesh, &m, &field);
        let scale = a.force_n.iter().map(|f| f.abs()).fold(0.0, f64::max);
        assert!(scale > 1.0);
        for k in 0..3 {
            assert!(
                (a.force_n[k] - b.force_n[k]).abs() < 1e-9 * scale,
                "{a:?} vs {b:?}"
            );
        }
        assert!((a.max_depth_m - b.max_depth_m).abs() < 1e-12);
    }
}

/// A smooth bump sampled on a 1 cm grid, a horizontal plate partly in it. Refining the plate's
/// facets, the force converges to a fine reference at second order (the linear interpolant
/// of the surface over a facet, and its clipping, err by O(h^2)). Prints the study.
#[test]
fn heightfield_clipping_converges_with_refinement() {
    let (n, c, o) = (41, 0.01, [-0.2, -0.2]);
    let h: Vec<f64> = (0..n * n)
        .map(|k| {
            let (x, y) = (o[0] + (k % n) as f64 * c, o[1] + (k / n) as f64 * c);
            0.01 * (x / 0.05).sin() * (y / 0.07).cos() + 0.1 * x
        })
        .collect();
    let field = Terrain::heightfield(Heightfield::new(n, n, c, o, h).unwrap());
    let (lx, ly, b) = (0.08, 0.06, 0.002);
    let m = motion(I3, [0.003, -0.004, -0.004], [0.0, 0.0, -0.3], [0.0; 3]);
    let f = |k: usize| {
        let mesh =
            FacetMesh::from_trimesh(&TriMesh::subdivided_box([lx, ly, b], [k, k, 1]).unwrap());
        wrench(&mesh, &m, &field).force_n[2]
    };
    let reference = f(1024);
    let mut errs = Vec::new();
    for k in [8, 16, 32, 64, 128] {
        let e = (f(k) - reference).abs() / reference;
        errs.push(e);
        eprintln!("refinement {k:4} x {k:4}: relative error {e:.3e}");
    }
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("observed orders {orders:?}");
    assert!(errs[errs.len() - 1] < 1e-3);
    let mean = orders.iter().sum::<f64>() / orders.len() as f64;
    assert!(mean > 1.7, "mean order {mean}");
}

fn rft3d() -> Agarwal2023 {
    Agarwal2023::from_medium(Rft3dMedium::new(1600.0, 0.4), 0.4).unwrap()
}

fn rot_y(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

fn rot_z(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn mat_vec(r: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

fn mat_mul(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// The launch of `scenes/traverse_slope.toml`: the Table 1 plate (0.08 x 0.06 x 0.004 m),
/// its axis leaning `lean` from the vertical towards uphill `+x` of a 15-degree hillside (so
/// the plate is 30 degrees to the surface), its uphill edge 15 mm below the surface, pushed
/// along its axis into the sand (down and downhill). Returns the wrench for a surface going
/// down towards `downhill_az` and the pose and motion turned about the vertical by `yaw`.
fn traverse_launch<L: sandhopper_rft::law::ElementLaw>(
    law: &L,
    lean_rad: f64,
    yaw_rad: f64,
    mirror: bool,
) -> Wrench {
    let (lx, ly, b) = (0.08, 0.06, 0.004);
    let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([lx, ly, b], [16, 12, 1]).unwrap());
    let slope = 15f64.to_radians();
    let s = if mirror { -1.0 } else { 1.0 };
    // Uphill is +x (the surface goes down towards azimuth pi); mirrored: uphill is -x.
    let downhill_az = if mirror { 0.0 } else { std::f64::consts::PI } + yaw_rad;
    let plane = Plane::hillside(0.0, slope, downhill_az);
    let r = mat_mul(rot_z(yaw_rad), rot_y(s * lean_rad));
    let axis = mat_vec(r, [0.0, 0.0, 1.0]);
    // The deepest corner of the bottom face (uphill edge) 15 mm below the surface above it.
    let corner_local = [s * lx / 2.0, ly / 2.0, -b / 2.0];
    let c0 = mat_vec(r, corner_local);
    let surface_at = |x: f64, y: f64| plane.height_m(x, y);
    // Place the centre at the origin's column, then shift vertically.
    let z = surface_at(c0[0], c0[1]) - 0.015 - c0[2];
    let centre = [0.0, 0.0, z];
    let v = axis.map(|a| -0.4 * a);
    let m = motion(r, centre, v, [0.0; 3]);
    integrate(
        law,
        &mesh,
        &m,
        &Terrain::plane(plane),
        &mut KernelScratch::default(),
        None,
    )
}

/// On a hillside the laws are symmetric: turning the hillside, the body and its motion about
/// the vertical together turns the wrench (gravity, and so the laws' angles and the vertical
/// depth, are unchanged by such a turn), and the uphill/downhill mirror image of the traverse's
/// launch gives the mirrored wrench; both laws push the plate of the traverse's launch uphill
/// (`F_x > 0` along the lean). So a hop that leaves almost vertically and lands downhill of
/// its start does not come from the law's force (`docs/physics/terrain.md`, "A hillside
/// traverse").
#[test]
fn hillside_launch_is_symmetric_and_pushes_uphill() {
    fn check<L: sandhopper_rft::law::ElementLaw>(law: &L, name: &str) {
        let lean = 15f64.to_radians();
        let w0 = traverse_launch(law, lean, 0.0, false);
        let f = w0.force_n;
        let scale = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        assert!(f[2] > 0.0 && f[0] > 0.0, "{name}: {f:?}");
        let tilt_deg = f[0].atan2(f[2]).to_degrees();
        println!("{name}: launch force {f:?} N, {tilt_deg:.1} deg uphill of vertical");
        for yaw in [0.4, 2.0, -1.3] {
            let w = traverse_launch(law, lean, yaw, false);
            let fr = mat_vec(rot_z(yaw), f);
            let tr = mat_vec(rot_z(yaw), w0.torque_n_m);
            for c in 0..3 {
                assert!(
                    (w.force_n[c] - fr[c]).abs() < 1e-9 * scale,
                    "{name} yaw {yaw}"
                );
                assert!(
                    (w.torque_n_m[c] - tr[c]).abs() < 1e-9 * scale,
                    "{name} yaw {yaw}"
                );
            }
        }
        let wm = traverse_launch(law, lean, 0.0, true);
        let fm = [-f[0], f[1], f[2]];
        // A reflection x -> -x: the torque (a pseudovector) becomes (Tx, -Ty, -Tz).
        let tm = [w0.torque_n_m[0], -w0.torque_n_m[1], -w0.torque_n_m[2]];
        for c in 0..3 {
            assert!(
                (wm.force_n[c] - fm[c]).abs() < 1e-9 * scale,
                "{name} mirror F"
            );
            assert!(
                (wm.torque_n_m[c] - tm[c]).abs() < 1e-9 * scale,
                "{name} mirror T"
            );
        }
    }
    check(&li(), "rft");
    check(&rft3d(), "rft3d");
}
