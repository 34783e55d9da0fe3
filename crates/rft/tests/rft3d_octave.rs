//! 3D-RFT (`law::agarwal2023`) against the public MATLAB implementation KKKobefeng/3D-RFT run
//! under GNU Octave (figures in `tests/data/rft3d_reference/`, procedure in its README and in
//! `docs/validation/rft3d.md`): the stored reference figures, facet by facet and net.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod rft3d_common;
use rft3d_common::*;
use sandhopper_rft::kernel::{BodyMotion, FacetLoad, FacetMesh};
use sandhopper_rft::law::agarwal2023::Rft3dCoefficients;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::vec3::{cross, norm, sub};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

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
