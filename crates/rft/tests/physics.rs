//! Physics checks of the per-facet RFT kernel against closed forms (physics.md section 1).
//!
//! * A horizontal plate of area `A` at depth `z` pushed down feels `F_z = zeta 1e6 z A`
//!   (`alpha_z(0, pi/2) = 1`).
//! * A vertical plate of width `w` buried to depth `d` and dragged sideways feels
//!   `F_x = 0.185e6 zeta w d^2` against the motion (`alpha_x(pi/2, 0) = 0.370`, integrated over
//!   a depth growing linearly from 0 to `d`) and a lift `0.0185e6 zeta w d^2`, plus the
//!   bottom edge's share (edge-on and facing down: `alpha(0, 0)` at depth `d`).
//! * Nothing above the surface; linear in depth, area and `zeta`; mirror and yaw symmetric;
//!   the quasi-static law never does positive work.
//! * A partly buried tilted plate: the clipped kernel reproduces the exact integral of depth
//!   over the submerged trapezoid, and is continuous as the plate crosses the surface.
//! * A spinning, sinking plate (the direction of motion varies over it) converges to the
//!   integral of the stress field, evaluated by independent Gauss-Legendre quadrature.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use sandhopper_rft::kernel::{BodyMotion, FacetLoad, FacetMesh, KernelScratch, Terrain, integrate};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::{Coefficients, N_PER_CM3_TO_N_PER_M3};
use std::f64::consts::{FRAC_PI_2, PI};

const ZETA: f64 = 2.0;

fn law() -> Li2013 {
    Li2013::new(Coefficients::GENERIC, ZETA)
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

fn motion(rotation: [[f64; 3]; 3], centre: [f64; 3], v: [f64; 3], w: [f64; 3]) -> BodyMotion {
    BodyMotion {
        rotation,
        translation_m: centre,
        reference_point_m: centre,
        linear_velocity_m_per_s: v,
        angular_velocity_rad_per_s: w,
    }
}

fn wrench(mesh: &FacetMesh, m: &BodyMotion) -> sandhopper_rft::kernel::Wrench {
    integrate(
        &law(),
        mesh,
        m,
        &Terrain::flat(0.0),
        &mut KernelScratch::default(),
        None,
    )
}

/// The wrench and the per-facet loads.
fn wrench_and_loads(
    mesh: &FacetMesh,
    m: &BodyMotion,
) -> (sandhopper_rft::kernel::Wrench, Vec<FacetLoad>) {
    let mut loads = Vec::new();
    let w = integrate(
        &law(),
        mesh,
        m,
        &Terrain::flat(0.0),
        &mut KernelScratch::default(),
        Some(&mut loads),
    );
    (w, loads)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn horizontal_plate_pushed_down() {
    let (w, h, b) = (0.08, 0.06, 0.004);
    let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([w, h, b], [3, 2, 1]).unwrap());
    let z = 0.02; // depth of the bottom face
    let m = motion(I3, [0.0, 0.0, -z + b / 2.0], [0.0, 0.0, -0.3], [0.0; 3]);
    let f = wrench(&mesh, &m).force_n;
    let expected = ZETA * 1e6 * z * w * h;
    assert!(rel(f[2], expected) < 1e-12, "{} vs {expected}", f[2]);
    assert!(f[0].abs() < 1e-9 * expected && f[1].abs() < 1e-9 * expected);
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[test]
fn vertical_plate_dragged_sideways() {
    // Plate: thickness b along x (the motion), width w along y, height H along z, buried to d.
    let (b, w, big_h, d) = (0.002, 0.08, 0.10, 0.05);
    let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([b, w, big_h], [1, 4, 5]).unwrap());
    let m = motion(I3, [0.0, 0.0, big_h / 2.0 - d], [0.01, 0.0, 0.0], [0.0; 3]);
    let wr = wrench(&mesh, &m);
    // The leading face: drag and lift over a depth growing linearly from 0 to d.
    let drag = 0.185e6 * ZETA * w * d * d;
    let lift = 0.1 * drag;
    // The bottom face (b x w at depth d) is edge-on and faces down: it carries the fit's
    // value at beta = 0, gamma = 0 (`law::li2013::loaded_face`): alpha_x(0, 0) = C11 + C01 +
    // CM11 against the motion, alpha_z(0, 0) = A00 + A10 up.
    let c = Coefficients::GENERIC;
    let k = ZETA * N_PER_CM3_TO_N_PER_M3 * b * w * d;
    let (bottom_drag, bottom_lift) = (k * (c.c11 + c.c01 + c.c_11), k * (c.a00 + c.a10));
    assert!(
        rel(-wr.force_n[0], drag + bottom_drag) < 1e-12,
        "{} vs {drag} + {bottom_drag}",
        wr.force_n[0]
    );
    assert!(
        rel(wr.force_n[2], lift + bottom_lift) < 1e-12,
        "lift {}",
        wr.force_n[2]
    );
    // The leading face's loads act at its centre of pressure, 2/3 of the buried depth down
    // (x = b/2), the bottom face's at its centre (0, 0, -H/2): torque about the box centre
    // (0, 0, H/2 - d).
    let r = [b / 2.0, 0.0, -2.0 * d / 3.0 - (big_h / 2.0 - d)];
    let ty = r[2] * (-drag) - r[0] * lift + (-big_h / 2.0) * (-bottom_drag);
    assert!(
        rel(wr.torque_n_m[1], ty) < 1e-9,
        "{} vs {ty}",
        wr.torque_n_m[1]
    );
    assert!(wr.power_w < 0.0);
}

#[test]
fn nothing_above_the_surface() {
    let mesh =
        FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.1, 0.1, 0.01], [2, 2, 1]).unwrap());
    for v in [[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.3, -0.2, 0.5]] {
        let m = motion(rot_y(0.3), [0.0, 0.0, 0.0801], v, [0.0, 2.0, 1.0]);
        let wr = wrench(&mesh, &m);
        assert_eq!(wr.force_n, [0.0; 3]);
        assert_eq!(wr.torque_n_m, [0.0; 3]);
        assert_eq!(wr.submerged_area_m2, 0.0);
    }
}

/// Exact integral of depth over the submerged part of a plate tilted by `psi` from horizontal
/// (its lowest edge at depth `d_low`, slant length `l`, width `w`).
fn tilted_depth_integral(d_low: f64, psi: f64, l: f64, w: f64) -> f64 {
    let s_max = (d_low / psi.sin()).min(l); // slant length below the surface
    w * (d_low * s_max - 0.5 * psi.sin() * s_max * s_max)
}

#[test]
fn partly_buried_tilted_plate_is_exact_and_continuous() {
    // A thin plate (l x w) tilted by psi about y; moving straight down. Its bottom face has
    // attack angle beta = psi and intrusion angle pi/2.
    let (l, w, b) = (0.06, 0.08, 1e-4);
    let psi = 50f64.to_radians();
    let tm = TriMesh::subdivided_box([l, w, b], [3, 2, 1]).unwrap();
    let mesh = FacetMesh::from_trimesh(&tm);
    let a = Coefficients::GENERIC.alpha(psi, FRAC_PI_2);
    let mut last: Option<f64> = None;
    let half_drop = 0.5 * l * psi.sin() + 0.5 * b * psi.cos();
    for i in 0..=400 {
        // Lowest point from 1 mm above to 40 mm below the surface.
        let d_low = -0.001 + 0.041 * i as f64 / 400.0;
        let centre = [0.0, 0.0, -d_low + half_drop];
        let m = motion(rot_y(psi), centre, [0.0, 0.0, -0.2], [0.0; 3]);
        let f = wrench(&mesh, &m).force_n[2];
        if d_low > 2.0 * b {
            let exp = ZETA * 1e6 * a.z * tilted_depth_integral(d_low, psi, l, w);
            // The thin lower edge face (area w b) adds at most w b d_low stress-depth.
            let edge = ZETA * 1e6 * 1.0 * w * b * d_low;
            assert!((f - exp).abs() <= edge, "d={d_low}: {f} vs {exp}");
        }
        if let Some(p) = last {
            // Lipschitz: the force changes by at most K * dz (K bounded by full-plate stiffness).
            let k = ZETA * 1e6 * 1.1 * l * w;
            assert!(
                (f - p).abs() <= k * 0.041 / 400.0,
                "jump at d={d_low}: {p} -> {f}"
            );
        }
        last = Some(f);
    }
}

fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    // Newton on Legendre polynomials: nodes and weights on [-1, 1].
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

#[test]
fn spinning_sinking_plate_converges_to_quadrature() {
    // A horizontal square plate of side a at depth z sinks at V and spins at Omega about the
    // vertical axis through its centre: at radius r the element moves at gamma =
    // atan2(V, Omega r), so the stress varies over the plate. Reference: the stress field
    // integrated by 120 x 120 Gauss-Legendre with the closed-form alpha.
    let (a, z, vz, om): (f64, f64, f64, f64) = (0.1, 0.03, 0.05, 3.0);
    let c = Coefficients::GENERIC;
    let gl = gauss_legendre(120);
    let mut fz_ref = 0.0;
    for &(xi, wi) in &gl {
        for &(yj, wj) in &gl {
            let (x, y) = (0.5 * a * xi, 0.5 * a * yj);
            let vh = om * (x * x + y * y).sqrt();
            let g = vz.atan2(vh);
            fz_ref += wi * wj * 0.25 * a * a * c.alpha(0.0, g).z;
        }
    }
    fz_ref *= ZETA * N_PER_CM3_TO_N_PER_M3 * z;
    let mut errs = Vec::new();
    for n in [2usize, 4, 8, 16, 32, 64] {
        // Thin enough that the rim faces (leading where the spin sweeps them) are negligible.
        let tm = TriMesh::subdivided_box([a, a, 1e-8], [n, n, 1]).unwrap();
        let mesh = FacetMesh::from_trimesh(&tm);
        let m = motion(I3, [0.0, 0.0, -z + 0.5e-8], [0.0, 0.0, -vz], [0.0, 0.0, om]);
        let f = wrench(&mesh, &m).force_n[2];
        errs.push(rel(f, fz_ref));
    }
    for k in 1..errs.len() {
        assert!(errs[k] < errs[k - 1], "not converging: {errs:?}");
    }
    assert!(errs[errs.len() - 1] < 1e-4, "{errs:?}");
    // Second-order (one point per facet): halving h cuts the error by ~4.
    assert!(errs[4] / errs[5] > 2.5, "{errs:?}");
}

#[test]
fn same_sum_whatever_the_thread_count() {
    let tm = TriMesh::subdivided_box([0.1, 0.08, 0.02], [120, 100, 20]).unwrap();
    let mesh = FacetMesh::from_trimesh(&tm);
    assert!(mesh.len() > 20_000);
    let m = motion(
        matmul(rot_z(0.4), rot_y(0.7)),
        [0.0, 0.0, 0.0],
        [0.2, -0.1, -0.5],
        [1.0, 2.0, -3.0],
    );
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let w1 = one.install(|| wrench(&mesh, &m));
    let w2 = two.install(|| wrench(&mesh, &m));
    assert_eq!(w1, w2);
    let (w3, loads) = wrench_and_loads(&mesh, &m);
    assert_eq!(w1, w3);
    let sum: f64 = loads.iter().map(|l| l.force_n[2]).sum();
    assert!(rel(sum, w1.force_n[2]) < 1e-9);
    assert!(loads.windows(2).all(|p| p[0].facet < p[1].facet));
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (l > 1e-6).then(|| [v[0] / l, v[1] / l, v[2] / l])
}

proptest! {
    /// Quasi-static RFT only resists: per element `stress . v <= 0`, for any normal and motion.
    #[test]
    fn never_positive_work(n in prop::array::uniform3(-1.0f64..1.0), v in prop::array::uniform3(-2.0f64..2.0)) {
        if let Some(s) = unit(n).and_then(|n| law().stress_per_depth(n, v)) {
            let p = s[0] * v[0] + s[1] * v[1] + s[2] * v[2];
            prop_assert!(p <= 1e-9 * (s[0].abs() + s[1].abs() + s[2].abs()));
        }
    }

    /// The raw fit (no dissipation guard) of the generic set is dissipative on its own.
    #[test]
    fn generic_fit_is_dissipative(b in -FRAC_PI_2..FRAC_PI_2, g in -FRAC_PI_2..FRAC_PI_2) {
        let a = Coefficients::GENERIC.alpha(b, g);
        // power per unit speed of the force (-ax e_r + az e_z) on v = (cos g, -sin g)
        prop_assert!(-(a.x * g.cos() + a.z * g.sin()) < 0.0);
    }

    /// Linear in depth, plate area and zeta: for a fully buried plate the force is affine in
    /// the depth of the plate (every point's depth grows with it), proportional to the width
    /// along the horizontal axis, and proportional to zeta.
    #[test]
    fn linear_in_depth_area_zeta(z in 0.001f64..0.2, s in 0.2f64..3.0, k in 0.1f64..10.0,
                                 tilt in -1.2f64..1.2, vx in -1.0f64..1.0) {
        let base = TriMesh::subdivided_box([0.05, 0.04, 1e-3], [2, 2, 1]).unwrap();
        let wide = TriMesh::subdivided_box([0.05, 0.04 * s, 1e-3], [2, 3, 1]).unwrap();
        let v = [vx, 0.0, -0.5];
        let f = |mesh: &TriMesh, depth: f64, zeta: f64| {
            let fm = FacetMesh::from_trimesh(mesh);
            // the plate's highest point `depth` below the surface
            let half = 0.5 * (0.05 * tilt.sin().abs() + 1e-3 * tilt.cos());
            let m = motion(rot_y(tilt), [0.0, 0.0, -depth - half], v, [0.0; 3]);
            integrate(&Li2013::new(Coefficients::GENERIC, zeta), &fm, &m, &Terrain::flat(0.0),
                      &mut KernelScratch::default(), None).force_n
        };
        let f1 = f(&base, z, 2.0);
        let f2 = f(&base, 2.0 * z, 2.0);
        let f3 = f(&base, 3.0 * z, 2.0);
        let fw = f(&wide, z, 2.0);
        let fk = f(&base, z, 2.0 * k);
        let size = f3.iter().map(|x| x.abs()).fold(1e-12, f64::max);
        for c in 0..3 {
            prop_assert!(((f3[c] - f2[c]) - (f2[c] - f1[c])).abs() <= 1e-9 * size);
            prop_assert!((fw[c] - s * f1[c]).abs() <= 1e-9 * s * size);
            prop_assert!((fk[c] - k * f1[c]).abs() <= 1e-9 * k * size);
        }
    }

    /// Mirror symmetry: reflecting the scene in the vertical plane x = 0 reflects the force.
    #[test]
    fn mirror_symmetric(tilt in -1.3f64..1.3, vx in -1.0f64..1.0, vz in -1.0f64..1.0, d in 0.0f64..0.05) {
        let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.06, 0.08, 0.004], [3, 2, 1]).unwrap());
        let a = wrench(&mesh, &motion(rot_y(tilt), [0.0, 0.0, -d], [vx, 0.0, vz], [0.0; 3])).force_n;
        let b = wrench(&mesh, &motion(rot_y(-tilt), [0.0, 0.0, -d], [-vx, 0.0, vz], [0.0; 3])).force_n;
        let s = a.iter().map(|x| x.abs()).fold(1e-12, f64::max);
        prop_assert!((a[0] + b[0]).abs() <= 1e-9 * s);
        prop_assert!((a[1] - b[1]).abs() <= 1e-9 * s);
        prop_assert!((a[2] - b[2]).abs() <= 1e-9 * s);
    }

    /// Yaw invariance: turning body and motion about the vertical turns the force with them.
    #[test]
    fn yaw_invariant(yaw in -PI..PI, tilt in -1.3f64..1.3, vx in -1.0f64..1.0, vz in -1.0f64..1.0) {
        let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([0.06, 0.08, 0.004], [3, 2, 1]).unwrap());
        let v = [vx, 0.3, vz];
        let a = wrench(&mesh, &motion(rot_y(tilt), [0.0, 0.0, -0.02], v, [0.0; 3])).force_n;
        let r = rot_z(yaw);
        let b = wrench(&mesh, &motion(matmul(r, rot_y(tilt)), [0.0, 0.0, -0.02], mv(r, v), [0.0; 3])).force_n;
        let ra = mv(r, a);
        let s = a.iter().map(|x| x.abs()).fold(1e-12, f64::max);
        for c in 0..3 {
            prop_assert!((ra[c] - b[c]).abs() <= 1e-9 * s);
        }
    }
}

/// The translation-only shortcut (one stress per normal class) agrees with the general loop
/// (one evaluation per facet), which a vanishing but non-zero spin forces.
#[test]
fn translation_shortcut_matches_general_loop() {
    let tm = TriMesh::subdivided_box([0.06, 0.08, 0.004], [6, 8, 1]).unwrap();
    let mesh = FacetMesh::from_trimesh(&tm);
    for (tilt, v) in [
        (0.3, [0.2, -0.1, -0.5]),
        (1.2, [0.0, 0.0, 0.4]),
        (-0.7, [1.0, 0.5, 0.0]),
    ] {
        let r = matmul(rot_z(0.4), rot_y(tilt));
        let a = wrench(&mesh, &motion(r, [0.0, 0.0, 0.0], v, [0.0; 3]));
        let b = wrench(&mesh, &motion(r, [0.0, 0.0, 0.0], v, [0.0, 0.0, 1e-200]));
        let s = a.force_n.iter().map(|x| x.abs()).fold(1e-12, f64::max);
        for c in 0..3 {
            assert!(
                (a.force_n[c] - b.force_n[c]).abs() < 1e-8 * s,
                "{a:?} {b:?}"
            );
            assert!(
                (a.torque_n_m[c] - b.torque_n_m[c]).abs() < 1e-8 * s,
                "torque {a:?} {b:?}"
            );
        }
    }
}

/// Asking for the per-facet loads (a viewer watching) does not change the wrench by one bit.
#[test]
fn watching_does_not_change_the_wrench() {
    let tm = TriMesh::subdivided_box([0.06, 0.08, 0.004], [6, 8, 1]).unwrap();
    let mesh = FacetMesh::from_trimesh(&tm);
    for w in [[0.0; 3], [0.3, -1.0, 2.0]] {
        let m = motion(
            matmul(rot_z(0.4), rot_y(0.5)),
            [0.0, 0.0, -0.01],
            [0.2, -0.1, -0.5],
            w,
        );
        let a = wrench(&mesh, &m);
        let (b, loads) = wrench_and_loads(&mesh, &m);
        assert_eq!(a, b);
        let fz: f64 = loads.iter().map(|l| l.force_n[2]).sum();
        assert!((fz - a.force_n[2]).abs() < 1e-9 * a.force_n[2].abs());
    }
}

/// The loop's instruction-set variants (portable, AVX2, AVX-512, as far as this processor has
/// them) give the same wrench and per-facet loads bit for bit: the same IEEE operations in the
/// same order. Spinning and translating, partly buried (clipped facets), dynamic RFT and 3D-RFT
/// too.
#[test]
fn instruction_sets_agree_bit_for_bit() {
    use sandhopper_rft::kernel::Isa;
    use sandhopper_rft::law::agarwal2021::Agarwal2021;
    let tm = TriMesh::subdivided_box([0.1, 0.08, 0.02], [60, 50, 10]).unwrap();
    let mesh = FacetMesh::from_trimesh(&tm);
    let dynamic = Agarwal2021 {
        quasi_static: law(),
        density_kg_per_m3: 1600.0,
        lambda: 1.0,
    };
    // 3D-RFT too: its batch path is its own vectorised loop.
    let rft3d =
        sandhopper_rft::law::agarwal2023::Agarwal2023::with_xi_n(2.0e6 / 0.876, 0.4).unwrap();
    for (w, centre) in [
        ([1.0, 2.0, -3.0], [0.0, 0.0, 0.0]),
        ([0.0; 3], [0.0, 0.0, 0.01]),
        ([0.0, 0.0, 5.0], [0.0, 0.0, -0.1]),
    ] {
        let m = motion(matmul(rot_z(0.4), rot_y(0.7)), centre, [0.2, -0.1, -0.5], w);
        let run = |isa: Isa| {
            let mut loads = Vec::new();
            let a = integrate(
                &law(),
                &mesh,
                &m,
                &Terrain::flat(0.0),
                &mut KernelScratch::with_isa(isa),
                None,
            );
            let b = integrate(
                &law(),
                &mesh,
                &m,
                &Terrain::flat(0.0),
                &mut KernelScratch::with_isa(isa),
                Some(&mut loads),
            );
            let c = integrate(
                &dynamic,
                &mesh,
                &m,
                &Terrain::flat(0.0),
                &mut KernelScratch::with_isa(isa),
                None,
            );
            let mut loads_3d = Vec::new();
            let d = integrate(
                &rft3d,
                &mesh,
                &m,
                &Terrain::flat(0.0),
                &mut KernelScratch::with_isa(isa),
                Some(&mut loads_3d),
            );
            (a, b, loads, c, d, loads_3d)
        };
        let portable = run(Isa::Portable);
        assert!(portable.0.loaded_facets > 100, "{:?}", portable.0);
        for isa in [Isa::Avx2, Isa::Avx512] {
            // Where the processor lacks a set, `with_isa` falls back to a narrower one, and
            // the comparison would test the portable loop against itself: say so instead.
            if isa.at_most() != isa {
                eprintln!(
                    "skipped: this processor lacks {isa:?} (widest here: {:?}); its build is \
                     not compared",
                    Isa::detect()
                );
                let required = std::env::var("SANDHOPPER_REQUIRE_ISA").unwrap_or_default();
                assert!(
                    !required.eq_ignore_ascii_case(&format!("{isa:?}")),
                    "SANDHOPPER_REQUIRE_ISA={required}, but this processor lacks it"
                );
                continue;
            }
            assert_eq!(run(isa), portable, "{isa:?}");
        }
    }
}

/// The deepest vertex, found in shares by the chunks (in parallel above the threshold), is the
/// deepest corner of the tilted box: `d = -z0 + (a/2) sin(t) + (c/2) cos(t)`, whatever the
/// number of threads and whether or not any facet is submerged.
#[test]
fn deepest_vertex_is_the_box_corner() {
    let (a, b, c) = (0.1, 0.08, 0.02);
    for (cells, z0) in [
        ([120, 100, 20], 0.01),
        ([120, 100, 20], 0.2),
        ([3, 2, 1], -0.01),
    ] {
        let mesh = FacetMesh::from_trimesh(&TriMesh::subdivided_box([a, b, c], cells).unwrap());
        let t: f64 = 0.6;
        let m = motion(rot_y(t), [0.0, 0.0, z0], [0.1, 0.0, -0.3], [0.5, 1.0, 0.0]);
        let exact = -z0 + 0.5 * a * t.sin() + 0.5 * c * t.cos();
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let w = pool.install(|| wrench(&mesh, &m));
            assert!(
                (w.max_depth_m - exact).abs() < 1e-12,
                "{cells:?} z0 {z0}: {} vs {exact}",
                w.max_depth_m
            );
        }
    }
}

/// Each facet of a large spinning, sliding, partly buried mesh (its blocks take the kernel's
/// several-facets-wide path as well as the per-facet one) carries the load it carries alone,
/// as a one-facet mesh in the same pose and motion: the wrench is the sum of independent
/// facets, whatever path a facet goes. (The two normals may differ in the last bits: the large
/// mesh uses one normal per class of coplanar facets.)
#[test]
fn each_facet_loads_as_if_alone() {
    let tm = TriMesh::subdivided_box([0.1, 0.08, 0.02], [40, 30, 6]).unwrap();
    let mesh = FacetMesh::from_trimesh(&tm);
    let m = motion(
        matmul(rot_z(0.4), rot_y(0.7)),
        [0.0, 0.0, 0.005],
        [0.2, -0.1, -0.5],
        [1.0, 2.0, -3.0],
    );
    let (w, loads) = wrench_and_loads(&mesh, &m);
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
    let mut next = loads.iter().peekable();
    let (mut clipped, mut fz) = (0, 0.0);
    for (i, t) in tm.triangles.iter().enumerate() {
        let one = TriMesh::new(t.map(|j| tm.vertices[j as usize]).to_vec(), vec![[0, 1, 2]]);
        let one = FacetMesh::from_trimesh(&one.unwrap());
        let (wa, alone) = wrench_and_loads(&one, &m);
        let Some(a) = alone.first() else {
            assert!(next.peek().is_none_or(|l| l.facet != i as u32), "facet {i}");
            continue;
        };
        let b = next.next().unwrap();
        assert_eq!(b.facet, i as u32);
        let s = a.force_n.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for c in 0..3 {
            assert!(
                close(a.force_n[c], b.force_n[c], s),
                "facet {i}: {a:?} {b:?}"
            );
            assert!(
                close(a.point_m[c], b.point_m[c], 0.1),
                "facet {i}: {a:?} {b:?}"
            );
        }
        assert!(close(a.area_m2, b.area_m2, a.area_m2), "facet {i}");
        assert!(close(a.mean_depth_m, b.mean_depth_m, 0.1), "facet {i}");
        let [p, q, r] = one.facet_vertices(0);
        let (u, v) = (
            [0, 1, 2].map(|k| q[k] - p[k]),
            [0, 1, 2].map(|k| r[k] - p[k]),
        );
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let area = 0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        clipped += usize::from(wa.max_depth_m > 0.0 && a.area_m2 < 0.999 * area);
        fz += a.force_n[2];
    }
    assert!(next.next().is_none());
    assert!(
        loads.len() > 1000 && clipped > 50,
        "{} {clipped}",
        loads.len()
    );
    assert!((fz - w.force_n[2]).abs() < 1e-9 * w.force_n[2].abs());
}
