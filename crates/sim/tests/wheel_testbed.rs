//! The wheel testbed (`scenes/wheel_testbed.toml`) against physics: the held wheel's force
//! equals a quadrature of the element law over the exact cylinder's submerged surface, a
//! wheel rolling straight has no side force (mirror symmetry) and a rolling resistance, the
//! free wheel's sand force carries its load, the measured slip is the set one, the force
//! converges in the rim's facets, a grousered wheel runs in the same sand, and bad values are
//! refused naming their key.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_rft::coefficients::Coefficients;
use sandhopper_rft::element::ElementLaw;
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_scene::scene::load_wheel_testbed;
use sandhopper_sim::assembly::{WheelSummary, run_wheel};
use std::path::PathBuf;

fn scene() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wheel_testbed.toml")
}

fn run(sets: &[&str]) -> WheelSummary {
    let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    run_wheel(&load_wheel_testbed(&scene(), &o).unwrap()).unwrap()
}

/// The force of the `rft` law (Li et al. 2013, generic coefficients) on the exact cylinder
/// (radius `r`, width `b`) whose centre is `r - h` above the surface, moving at `v` along `+x`
/// and turning at `omega` about `+y`: the midpoint rule over the tread's submerged arc (`n`
/// points) and over the side faces' submerged segments (`n` by `n`).
fn quadrature(zeta: f64, r: f64, b: f64, h: f64, v: f64, omega: f64, n: usize) -> [f64; 3] {
    let law = Li2013::new(Coefficients::GENERIC, zeta);
    let up = [0.0, 0.0, 1.0];
    let zc = r - h;
    let mut f = [0.0; 3];
    let mut add = |normal: [f64; 3], rho: [f64; 2], depth: f64, area: f64| {
        // Velocity of the point `centre + (rho_x, y, rho_z)`: v x + omega y x rho.
        let vel = [v + omega * rho[1], 0.0, -omega * rho[0]];
        if let Some(s) = law.element(normal, vel, up) {
            for c in 0..3 {
                f[c] += s.per_depth[c] * depth * area;
            }
        }
    };
    // The tread: phi from +x towards +z; submerged where zc + r sin(phi) < 0.
    let half = ((r - h) / r).clamp(-1.0, 1.0).asin(); // sin(phi) < -(r - h) / r
    let (lo, hi) = (-std::f64::consts::PI + half, -half);
    let dphi = (hi - lo) / n as f64;
    for k in 0..n {
        let phi = lo + (k as f64 + 0.5) * dphi;
        let (s, c) = phi.sin_cos();
        let depth = -(zc + r * s);
        if depth > 0.0 {
            add([c, 0.0, s], [r * c, r * s], depth, r * dphi * b);
        }
    }
    // The side faces: the segment of the disk below the surface.
    let dz = h / n as f64;
    for i in 0..n {
        let z = -h + (i as f64 + 0.5) * dz; // world height, below the surface
        let rz = z - zc;
        let w = (r * r - rz * rz).max(0.0).sqrt();
        let dx = 2.0 * w / n as f64;
        for j in 0..n {
            let x = -w + (j as f64 + 0.5) * dx;
            for sign in [1.0, -1.0] {
                add([0.0, sign, 0.0], [x, rz], -z, dx * dz);
            }
        }
    }
    f
}

#[test]
fn held_wheel_force_is_the_rft_integral_of_its_submerged_surface() {
    let (r, b, h, v, zeta) = (0.0625, 0.06, 0.02, 0.01, 1.75);
    for slip in [0.0, 0.5, -0.5] {
        let s = run(&[
            "medium.law=rft",
            &format!("wheel_testbed.slip={slip}"),
            "wheel_testbed.sinkage_m=0.02",
            "wheel_testbed.settle_s=0",
            "wheel_testbed.average_from_s=0.2",
            "stop.t_max_s=1.2",
        ]);
        let rim = if slip >= 0.0 {
            v / (1.0 - slip)
        } else {
            v * (1.0 + slip)
        };
        let q = quadrature(zeta, r, b, h, v, rim / r, 4000);
        assert!(
            (s.load_n - q[2]).abs() < 2e-3 * q[2],
            "slip {slip}: {} vs {}",
            s.load_n,
            q[2]
        );
        assert!(
            (s.drawbar_n - q[0]).abs() < 2e-3 * q[2],
            "slip {slip}: {} vs {}",
            s.drawbar_n,
            q[0]
        );
        assert!(s.side_force_n.abs() < 1e-9 * s.load_n);
        assert!((s.sinkage_m - h).abs() < 1e-6, "{}", s.sinkage_m);
    }
}

#[test]
fn rolling_straight_has_no_side_force_and_a_rolling_resistance() {
    for held in [true, false] {
        let mut sets = vec!["wheel_testbed.slip=0"];
        if held {
            sets.push("wheel_testbed.sinkage_m=0.01");
        }
        let s = run(&sets);
        assert!(s.side_force_n.abs() < 1e-9 * s.load_n, "{s:?}");
        assert!(s.drawbar_n < 0.0, "{s:?}");
    }
}

#[test]
fn free_wheel_carries_its_load_at_the_set_slip() {
    for (slip, angle) in [(0.0, 0.0), (0.3, 30.0), (-0.5, 60.0)] {
        let s = run(&[
            &format!("wheel_testbed.slip={slip}"),
            &format!("wheel_testbed.slip_angle_deg={angle}"),
            "wheel_testbed.load_n=20",
        ]);
        assert!((s.load_n - 20.0).abs() < 0.01 * 20.0, "{s:?}");
        assert!((s.slip - slip).abs() < 0.01, "{s:?}");
        assert!(s.sinkage_m > 0.0, "{s:?}");
        // The side force resists the sideways slip (towards the axle's -side).
        if angle > 0.0 {
            assert!(s.lateral_force_n < 0.0, "{s:?}");
        }
    }
}

/// The joint solve is converged at the scene's sweeps: doubling them moves the free wheel's
/// sinkage, drawbar and load by under 0.5 % (with rapier's default 4 sweeps the sinkage is 44 %
/// off at this condition: `scenes/wheel_testbed.toml`).
#[test]
fn free_wheel_converges_in_the_joint_sweeps() {
    let lw = load_wheel_testbed(&scene(), &[]).unwrap();
    let sweeps = lw.general.scene.solver.joint_sweeps;
    let cond = ["wheel_testbed.slip=0.5", "wheel_testbed.slip_angle_deg=45"];
    let a = run(&cond);
    let doubled = format!("solver.joint_sweeps={}", 2 * sweeps);
    let b = run(&[cond[0], cond[1], &doubled]);
    let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 0.005 * scale;
    assert!(close(a.sinkage_m, b.sinkage_m, b.sinkage_m), "{a:?}\n{b:?}");
    assert!(close(a.load_n, b.load_n, b.load_n), "{a:?}\n{b:?}");
    // The drawbar is a small difference of large tractions: against the load.
    assert!(close(a.drawbar_n, b.drawbar_n, b.load_n), "{a:?}\n{b:?}");
}

#[test]
fn held_wheel_force_converges_in_the_rims_facets() {
    let load = |n: usize| {
        let s = run(&[
            &format!("wheel_testbed.segments={n}"),
            "wheel_testbed.slip=0.3",
            "wheel_testbed.slip_angle_deg=30",
            "wheel_testbed.sinkage_m=0.02",
            "wheel_testbed.settle_s=0",
            "wheel_testbed.average_from_s=0.2",
            "stop.t_max_s=1.2",
        ]);
        [s.load_n, s.longitudinal_force_n, s.lateral_force_n]
    };
    let f: Vec<[f64; 3]> = [90, 180, 360, 720, 1440].iter().map(|n| load(*n)).collect();
    for (n, x) in [90, 180, 360, 720, 1440].iter().zip(&f) {
        println!(
            "segments {n}: load {:.6} N, longitudinal {:.6} N, lateral {:.6} N",
            x[0], x[1], x[2]
        );
    }
    let last = f[4];
    let scale = last[0].abs();
    let err = |x: &[f64; 3]| (0..3).map(|c| (x[c] - last[c]).abs()).fold(0.0, f64::max) / scale;
    // The default 720 is within 0.1 % of twice as many facets, and the error shrinks with them.
    assert!(err(&f[3]) < 1e-3, "{:?}", f);
    assert!(
        err(&f[2]) >= err(&f[3]) && err(&f[1]) >= err(&f[2]),
        "{:?}",
        f
    );
}

#[test]
fn grousered_wheel_runs_in_the_same_sand_and_pulls_harder() {
    let smooth = run(&["wheel_testbed.slip=0.3"]);
    let grousered = run(&[
        "wheel_testbed.slip=0.3",
        "wheel_testbed.grousers=24",
        "wheel_testbed.grouser_height_m=0.005",
    ]);
    assert!((grousered.load_n - 20.0).abs() < 0.2, "{grousered:?}");
    assert!(
        grousered.drawbar_n > smooth.drawbar_n,
        "{grousered:?} {smooth:?}"
    );
}

#[test]
fn bad_values_are_refused_naming_the_key() {
    for (set, key) in [
        ("wheel_testbed.slip=1.5", "wheel_testbed.slip"),
        ("wheel_testbed.radius_m=-1", "wheel_testbed.radius_m"),
        (
            "wheel_testbed.average_from_s=9",
            "wheel_testbed.average_from_s",
        ),
        ("wheel_testbed.sinkage_m=0.5", "wheel_testbed.sinkage_m"),
        ("wheel_testbed.slipp=0.1", "slipp"),
        (
            "wheel_testbed.grousers=500",
            "wheel_testbed.grouser_thickness_m",
        ),
    ] {
        let e = load_wheel_testbed(&scene(), &[set.to_string()]).unwrap_err();
        assert!(e.to_string().contains(key), "{set}: {e}");
    }
}
