//! The leading rule at edge-on faces (`law::li2013::loaded_face`, `docs/physics/edge-on.md`):
//! a face exactly edge-on to the motion that faces down carries the fit's value at
//! `n . v = 0`, so that the force is continuous as the motion tips from into the sand to
//! edge-on; when it tips out of the sand the down-facing faces trail and the force drops by
//! exactly their share (RFT's leading rule, a one-sided limit).
//!
//! * A sole sliding flat (a plate whose top is above the surface) under `rft` and `rft3d`:
//!   the closed form of the bottom's share (Li 2013: `alpha(0, 0)`, generic coefficients;
//!   3D-RFT: SI Table S3 at `x = (0, 1, 0)`), convergence from below at rate `eps`, and the
//!   jump from above equal to the bottom's share.
//! * The same limit reached by tilting the body instead of the motion.
//! * Per element: the stress of a down-facing face as `n . v -> 0+` converges to its value at
//!   `n . v = 0`, for both laws, over normals and motions.
//! * The public mesh `s1rough` (KKKobefeng/3D-RFT) fully buried, dragged at `(0.1, 0, 0)` m/s
//!   and at `(0.1, 0, -1e-9)` m/s (needs `RFT3D_STL_DIR`, like `rft3d_octave.rs`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod rft3d_common;
use rft3d_common::*;
use sandhopper_rft::kernel::FacetMesh;
use sandhopper_rft::law::ElementLaw;
use sandhopper_rft::law::agarwal2023::Rft3dCoefficients;
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::norm;
use sandhopper_rft::{Coefficients, N_PER_CM3_TO_N_PER_M3};
use std::path::Path;

const ZETA: f64 = 2.0;

fn li() -> Li2013 {
    Li2013::new(Coefficients::GENERIC, ZETA)
}

fn diff(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

/// A sole: a plate `W x H x T` (x along the motion) whose bottom is `z` deep and whose top
/// is above the surface (`T > z`).
const SOLE: ([f64; 3], f64) = ([0.08, 0.06, 0.01], 0.004);

fn sole_mesh() -> FacetMesh {
    let (size, _) = SOLE;
    FacetMesh::from_trimesh(&TriMesh::subdivided_box(size, [4, 3, 1]).unwrap())
}

fn sole_force<L: ElementLaw>(law: &L, v: [f64; 3], tilt_rad: f64) -> [f64; 3] {
    let (size, z) = SOLE;
    let m = motion(rot_y(tilt_rad), [0.0, 0.0, size[2] / 2.0 - z], v, [0.0; 3]);
    wrench(law, &sole_mesh(), &m).force_n
}

/// The sole's bottom share in closed form and the leading wall's (depth from 0 to `z` over
/// the wall's width `H`: the integral of depth is `H z^2 / 2`), given the stress per depth on
/// each.
fn sole_closed_form(bottom: [f64; 3], wall: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let ([w, h, _], z) = SOLE;
    (
        bottom.map(|s| s * w * h * z),
        wall.map(|s| s * h * z * z / 2.0),
    )
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Li 2013 at `beta = 0, gamma = 0`: `alpha_x = C11 + C01 + CM11` (against the motion),
/// `alpha_z = A00 + A10` (up), N/m^3 per m of depth; and the vertical leading wall at
/// `beta = pi/2, gamma = 0`: `alpha_x = -C11 + C01 - CM11`, `alpha_z = A00 - A10`.
fn li_closed_form() -> ([f64; 3], [f64; 3]) {
    let c = Coefficients::GENERIC;
    let k = ZETA * N_PER_CM3_TO_N_PER_M3;
    let bottom = [-k * (c.c11 + c.c01 + c.c_11), 0.0, k * (c.a00 + c.a10)];
    let wall = [-k * (-c.c11 + c.c01 - c.c_11), 0.0, k * (c.a00 - c.a10)];
    (bottom, wall)
}

#[test]
fn sole_sliding_flat_under_rft_is_continuous_from_below() {
    let law = li();
    let (bottom_s, wall_s) = li_closed_form();
    // The measured lift of a horizontal plate dragged horizontally (Li 2013, Fig. 2).
    assert!(bottom_s[2] > 0.0 && bottom_s[0] < 0.0);
    let (bottom, wall) = sole_closed_form(bottom_s, wall_s);
    let f0 = sole_force(&law, [0.1, 0.0, 0.0], 0.0);
    let expected = add(bottom, wall);
    assert!(
        diff(f0, expected) < 1e-12 * norm(expected),
        "{f0:?} vs {expected:?}"
    );
    // From below (motion tipped into the sand): converges, at rate eps (the fit is smooth).
    let mut last = f64::INFINITY;
    for eps in [1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-12] {
        let f = sole_force(&law, [0.1, 0.0, -0.1 * eps], 0.0);
        let d = diff(f, f0) / norm(f0);
        assert!(d < 10.0 * eps, "eps {eps}: rel {d}");
        assert!(d <= last, "eps {eps}: rel {d} after {last}");
        last = d;
    }
    // From above (tipped out of the sand): the bottom trails, the top is above the surface;
    // the force drops by exactly the bottom's share.
    for eps in [1e-6, 1e-9] {
        let f = sole_force(&law, [0.1, 0.0, 0.1 * eps], 0.0);
        assert!(diff(f, wall) < 1e-4 * norm(expected), "{f:?} vs {wall:?}");
    }
}

/// SI Table S3 at `(x1, x2, x3) = (0, 1, 0)` (horizontal plate, horizontal motion): the
/// monomials `1, x2, x2^2, x2^3` (entries 1, 3, 6, 12).
fn f_at_0_1_0(c: &Rft3dCoefficients) -> [f64; 3] {
    [&c.c1, &c.c2, &c.c3].map(|r| r[0] + r[2] + r[5] + r[11])
}

#[test]
fn sole_sliding_flat_under_rft3d_is_continuous_from_below() {
    let law = law();
    let xi = law.xi_n_n_per_m3;
    // Bottom face, n = (0, 0, -1), plate normal n~ = n, v^ = x: alpha_gen = (f2, 0, -f1 - f3);
    // normal part pushes (lift -f1 - f3 > 0), tangential part (f2, 0, 0) capped at mu_surf
    // times the normal part (the intruder-surface friction of the main text).
    let [f1, f2, f3] = f_at_0_1_0(&Rft3dCoefficients::PAPER);
    let lift = -f1 - f3;
    assert!(lift > 0.0 && f2 < 0.0, "lift {lift}, f2 {f2}");
    let cap = (law.mu_surf * lift / f2.abs()).min(1.0);
    let bottom_s = [xi * cap * f2, 0.0, xi * lift];
    // The leading wall from the law itself (not edge-on, not what this test is about).
    let wall_s = law
        .element([1.0, 0.0, 0.0], [0.1, 0.0, 0.0], UP)
        .unwrap()
        .per_depth;
    let (bottom, wall) = sole_closed_form(bottom_s, wall_s);
    let f0 = sole_force(&law, [0.1, 0.0, 0.0], 0.0);
    let expected = add(bottom, wall);
    assert!(
        diff(f0, expected) < 1e-12 * norm(expected),
        "{f0:?} vs {expected:?}"
    );
    let mut last = f64::INFINITY;
    for eps in [1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-12] {
        let f = sole_force(&law, [0.1, 0.0, -0.1 * eps], 0.0);
        let d = diff(f, f0) / norm(f0);
        assert!(d < 10.0 * eps, "eps {eps}: rel {d}");
        assert!(d <= last, "eps {eps}: rel {d} after {last}");
        last = d;
    }
    for eps in [1e-6, 1e-9] {
        let f = sole_force(&law, [0.1, 0.0, 0.1 * eps], 0.0);
        assert!(diff(f, wall) < 1e-4 * norm(expected), "{f:?} vs {wall:?}");
    }
}

/// The same limit reached by turning the body: the sole pitched nose-up by `theta` (its
/// bottom faces slightly forward and leads) converges to the flat sole as `theta -> 0+`.
#[test]
fn tilting_the_sole_reaches_the_same_limit() {
    fn check<L: ElementLaw>(law: &L) {
        let v = [0.1, 0.0, 0.0];
        let f0 = sole_force(law, v, 0.0);
        let mut last = f64::INFINITY;
        for theta in [1e-3, 1e-5, 1e-7, 1e-10] {
            // rot_y(-theta) turns the bottom normal (0, 0, -1) towards +x.
            let f = sole_force(law, v, -theta);
            let d = diff(f, f0) / norm(f0);
            assert!(d < 100.0 * theta, "theta {theta}: rel {d}");
            assert!(d <= last);
            last = d;
        }
    }
    check(&li());
    check(&law());
}

/// Per element, over normals that face down and motions: the stress at `n . v^ = +delta`
/// converges to the stress at `n . v^ = 0` as `delta -> 0`, for both laws.
#[test]
fn element_stress_is_continuous_as_a_down_facing_face_turns_edge_on() {
    fn check<L: ElementLaw>(law: &L, name: &str) {
        let mut worst: f64 = 0.0;
        for i in 0..12 {
            // A down-facing normal.
            let a = 0.2 + 0.1 * f64::from(i);
            let n = unit([a.cos() * 0.7, a.sin() * 0.7, -0.5 - 0.04 * f64::from(i)]);
            // A motion direction edge-on to it: e1 x n for a horizontal e1 not along n.
            let e = unit([-n[1], n[0], 0.0]);
            for j in 0..8 {
                let b = 0.7 * f64::from(j);
                let t2 = unit(cross3(n, e));
                let v0 = [0, 1, 2].map(|c| b.cos() * e[c] + b.sin() * t2[c]);
                let at0 = law.element(n, v0, UP).map(|s| s.per_depth);
                let Some(s0) = at0 else {
                    panic!("{name}: an edge-on down-facing face is loaded (n {n:?}, v {v0:?})");
                };
                let scale = norm(s0).max(1.0);
                for delta in [1e-6, 1e-9] {
                    let v = unit([0, 1, 2].map(|c| v0[c] + delta * n[c]));
                    let s = law.element(n, v, UP).unwrap().per_depth;
                    let d = diff(s, s0) / scale;
                    assert!(d < 1e3 * delta, "{name}: delta {delta}: rel {d}");
                    worst = worst.max(d / delta);
                }
            }
        }
        println!("{name}: |s(delta) - s(0)| / |s(0)| <= {worst:.2} delta");
    }
    check(&li(), "rft");
    check(&law(), "rft3d");
}

/// An edge-on face that faces up (the top of a buried body dragged horizontally) and a side
/// wall in its own plane carry nothing: their one-sided limits are the other side's.
#[test]
fn up_facing_and_vertical_edge_on_faces_are_not_loaded() {
    let v = [0.1, 0.0, 0.0];
    for n in [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]] {
        assert!(li().element(n, v, UP).is_none(), "rft {n:?}");
        assert!(law().element(n, v, UP).is_none(), "rft3d {n:?}");
    }
}

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `s1rough` of KKKobefeng/3D-RFT, fully buried (bottom 0.18 m deep), dragged horizontally
/// and with an infinitesimal downward component: the two forces agree to the rate of the
/// perturbation, and both carry the down-facing horizontal faces' share.
#[test]
fn s1rough_dragged_horizontally() {
    let Ok(root) = std::env::var("RFT3D_STL_DIR") else {
        println!("RFT3D_STL_DIR not set: skipped (see tests/data/rft3d_reference/README.md)");
        return;
    };
    let mesh = read_binary_stl_m(&Path::new(&root).join("robot/Models/s1rough.stl"));
    let minz = mesh
        .vertices
        .iter()
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    let placed = transform(&mesh, IDENTITY, [0.0, 0.0, -minz - 0.18]);
    let fm = FacetMesh::from_trimesh(&placed);
    let law = law();
    let at = |v: [f64; 3]| {
        let m = motion(IDENTITY, [0.0, 0.0, -0.1], v, [0.0; 3]);
        wrench(&law, &fm, &m).force_n
    };
    let f0 = at([0.1, 0.0, 0.0]);
    for eps in [1e-6, 1e-9, 1e-12] {
        let f = at([0.1, 0.0, -0.1 * eps]);
        let d = diff(f, f0) / norm(f0);
        println!("s1rough: F(0) {f0:?}, F(-{eps}) {f:?}, rel {d:.2e}");
        assert!(d < 1e3 * eps, "eps {eps}: rel {d}");
    }
}

/// A binary STL in mm, as metres.
fn read_binary_stl_m(path: &Path) -> TriMesh {
    let b = std::fs::read(path).unwrap();
    let n = u32::from_le_bytes(b[80..84].try_into().unwrap()) as usize;
    let mut v = Vec::with_capacity(3 * n);
    let mut t = Vec::with_capacity(n);
    for i in 0..n {
        let o = 84 + 50 * i + 12;
        for k in 0..3 {
            v.push([0, 1, 2].map(|c| {
                let at = o + 12 * k + 4 * c;
                f64::from(f32::from_le_bytes(b[at..at + 4].try_into().unwrap())) / 1000.0
            }));
        }
        t.push([3 * i as u32, 3 * i as u32 + 1, 3 * i as u32 + 2]);
    }
    TriMesh::new(v, t).unwrap()
}
