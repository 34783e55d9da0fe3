//! The loads on the foot as files (`run --out DIR` with `output.foot_loads = true`), each
//! written atomically:
//!
//! | file | what |
//! |---|---|
//! | `foot_loads.ply` | the stepper mesh (body frame, m) with per-face properties `peak_pressure_pa`, `normal_impulse_n_s`, `shear_impulse_n_s`, `impulse_{x,y,z}_n_s`: ASCII PLY, opened by ParaView and MeshLab |
//! | `foot_loads.csv` | one row per facet: centroid and outward normal (body frame), area, the same values |
//! | `mount.csv` | one row per step: `t_s`, the mount force `force_{x,y,z}_n` and moment `moment_{x,y,z}_n_m` (world, by the rest of the robot on the foot, about the mount), their magnitudes |
//!
//! Numbers are printed with Rust's shortest round-trip form (every bit kept).

use std::fmt::Write as _;
use std::path::Path;

use crate::SimError;
use crate::foot_loads::FootLoadsResult;
use crate::output::write_atomic;

/// PLY text of the loads.
pub fn ply(r: &FootLoadsResult) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "ply\nformat ascii 1.0");
    let _ = writeln!(
        s,
        "comment sandhopper foot loads: stepper body frame, m; per face: peak compressive pressure (Pa), normal and shear impulse (N s), impulse vector (world, N s)"
    );
    let _ = writeln!(s, "element vertex {}", r.vertices.len());
    for c in ["x", "y", "z"] {
        let _ = writeln!(s, "property double {c}");
    }
    let _ = writeln!(s, "element face {}", r.triangles.len());
    let _ = writeln!(s, "property list uchar int vertex_indices");
    for p in FACE_PROPERTIES {
        let _ = writeln!(s, "property double {p}");
    }
    let _ = writeln!(s, "end_header");
    for v in &r.vertices {
        let _ = writeln!(s, "{:?} {:?} {:?}", v[0], v[1], v[2]);
    }
    for (j, t) in r.triangles.iter().enumerate() {
        let vals = face_values(r, j);
        let _ = write!(s, "3 {} {} {}", t[0], t[1], t[2]);
        for v in vals {
            let _ = write!(s, " {v:?}");
        }
        s.push('\n');
    }
    s
}

const FACE_PROPERTIES: [&str; 6] = [
    "peak_pressure_pa",
    "normal_impulse_n_s",
    "shear_impulse_n_s",
    "impulse_x_n_s",
    "impulse_y_n_s",
    "impulse_z_n_s",
];

fn face_values(r: &FootLoadsResult, j: usize) -> [f64; 6] {
    let f = &r.facets;
    let i = f.impulse_n_s[j];
    [
        f.peak_pressure_pa[j],
        f.normal_impulse_n_s[j],
        f.shear_impulse_n_s[j],
        i[0],
        i[1],
        i[2],
    ]
}

/// Per-facet CSV.
pub fn facets_csv(r: &FootLoadsResult) -> String {
    let mut s = String::from(
        "facet,centroid_x_m,centroid_y_m,centroid_z_m,normal_x,normal_y,normal_z,area_m2",
    );
    for p in FACE_PROPERTIES {
        s.push(',');
        s.push_str(p);
    }
    s.push('\n');
    for (j, t) in r.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| r.vertices[i as usize]);
        let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let u = if l > 0.0 { n.map(|x| x / l) } else { [0.0; 3] };
        let cen = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        let _ = write!(
            s,
            "{j},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            cen[0],
            cen[1],
            cen[2],
            u[0],
            u[1],
            u[2],
            0.5 * l
        );
        for v in face_values(r, j) {
            let _ = write!(s, ",{v:?}");
        }
        s.push('\n');
    }
    s
}

/// Mount time series CSV.
pub fn mount_csv(r: &FootLoadsResult) -> String {
    let mut s = String::from(
        "t_s,force_x_n,force_y_n,force_z_n,moment_x_n_m,moment_y_n_m,moment_z_n_m,force_n,moment_n_m\n",
    );
    for m in &r.mount {
        let f = m.force_n;
        let q = m.moment_n_m;
        let _ = writeln!(
            s,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            m.t_s,
            f[0],
            f[1],
            f[2],
            q[0],
            q[1],
            q[2],
            (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt(),
            (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt()
        );
    }
    s
}

/// Write the three files into `dir` (which exists).
pub fn write_foot_loads(dir: &Path, r: &FootLoadsResult) -> Result<(), SimError> {
    write_atomic(&dir.join("foot_loads.ply"), ply(r).as_bytes())?;
    write_atomic(&dir.join("foot_loads.csv"), facets_csv(r).as_bytes())?;
    write_atomic(&dir.join("mount.csv"), mount_csv(r).as_bytes())
}
