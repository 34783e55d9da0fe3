//! Mass properties for rapier: each body's centre of mass, mass and inertia matrix (body axes,
//! about the centre of mass, from its mesh) with principal axes found here, since parry's own
//! decomposition swaps the paper plate's `I_x` and `I_y` (parry3d-f64 0.31); and the check that those numbers
//! are finite, on the scene keys that set them.

use crate::SimError;
use rapier3d_f64::glamx::{DMat3, DQuat, DVec3};
use rapier3d_f64::prelude::*;
use sandhopper_scene::SceneError;
use sandhopper_scene::mesh_io;
use sandhopper_scene::scene::LoadedScene;

/// A body's mass properties for rapier, from its centre of mass, mass and inertia matrix (body
/// axes, about the centre of mass), with the principal axes found here.
///
/// Not `MassProperties::with_inertia_matrix`: in parry3d-f64 0.31 it returns, for the paper's
/// plate (`diag(8.55e-6, 4.82e-6, 1.33e-5)` kg m^2, its 80 mm side along `y`), the principal
/// moments in ascending order with a frame that leaves them on `x, y, z`: its
/// `reconstruct_inertia_matrix` gives `diag(4.82e-6, 8.55e-6, ...)`, the plate's `I_x` and `I_y`
/// swapped, and rapier would integrate the stepper's rotation with them (tested:
/// `rapier_gets_the_inertia_it_was_given`).
pub fn rapier_mass_properties(m: &mesh_io::MassProperties) -> MassProperties {
    let (moments, axes) = symmetric_eigen3(m.inertia_about_com_kg_m2);
    let frame = DMat3::from_cols(
        DVec3::new(axes[0][0], axes[1][0], axes[2][0]),
        DVec3::new(axes[0][1], axes[1][1], axes[2][1]),
        DVec3::new(axes[0][2], axes[1][2], axes[2][2]),
    );
    MassProperties::with_principal_inertia_frame(
        DVec3::from_array(m.center_of_mass_m),
        m.mass_kg,
        DVec3::new(
            moments[0].max(0.0),
            moments[1].max(0.0),
            moments[2].max(0.0),
        ),
        DQuat::from_mat3(&frame).normalize(),
    )
}

/// Mass properties whose every number is finite, with a positive inertia (rapier needs both).
pub(crate) fn finite_mass_properties(
    ls: &LoadedScene,
    mp: mesh_io::MassProperties,
    key: &str,
    value: &str,
) -> Result<mesh_io::MassProperties, SimError> {
    let inertia = mp.inertia_about_com_kg_m2;
    let finite = mp.volume_m3.is_finite()
        && mp.volume_m3 > 0.0
        && mp.mass_kg.is_finite()
        && mp.center_of_mass_m.iter().all(|c| c.is_finite())
        && inertia.iter().flatten().all(|c| c.is_finite())
        && (0..3).all(|i| inertia[i][i] > 0.0);
    if finite {
        Ok(mp)
    } else {
        Err(SceneError::SceneValue {
            path: ls.path.clone(),
            key: key.into(),
            value: value.into(),
            allowed: format!(
                "sizes and a mass whose volume, centre of mass and inertia are finite and > 0 (got volume {:e} m^3, inertia diagonal [{:e}, {:e}, {:e}] kg m^2)",
                mp.volume_m3, inertia[0][0], inertia[1][1], inertia[2][2]
            ),
        }
        .into())
    }
}

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: the eigenvalues
/// and a proper rotation `V` (row-major; its columns the eigenvectors) with `A = V diag V^T`.
/// A diagonal matrix gives itself and the identity.
pub fn symmetric_eigen3(a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut a = a;
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let scale: f64 = a.iter().flatten().map(|x| x * x).sum::<f64>();
    for _ in 0..64 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        if off <= 1e-32 * scale {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // The rotation in the (p, q) plane that zeroes a[p][q] (Golub & Van Loan, 8.5).
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = if theta >= 0.0 {
                1.0 / (theta + (theta * theta + 1.0).sqrt())
            } else {
                -1.0 / (-theta + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    if det3(&v) < 0.0 {
        for row in v.iter_mut() {
            row[2] = -row[2];
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// Determinant of a 3x3 matrix (row-major).
fn det3(v: &[[f64; 3]; 3]) -> f64 {
    v[0][0] * (v[1][1] * v[2][2] - v[1][2] * v[2][1])
        - v[0][1] * (v[1][0] * v[2][2] - v[1][2] * v[2][0])
        + v[0][2] * (v[1][0] * v[2][1] - v[1][1] * v[2][0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::{RESTING_PLATE, world_of, world_of_text};

    fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    }

    fn transpose(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut t = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                t[i][j] = a[j][i];
            }
        }
        t
    }

    /// `A = R diag(1, 2, 3) R^T` for a rotation `R` about an oblique axis: the eigenvalues are
    /// 1, 2, 3, `V` is a proper rotation and `V diag V^T` gives `A` back to round-off; a
    /// diagonal matrix (two equal moments included) comes back as itself.
    #[test]
    fn jacobi_eigen_of_a_rotated_diagonal() {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        let r = DMat3::from_quat(q);
        let rm = [
            [r.x_axis.x, r.y_axis.x, r.z_axis.x],
            [r.x_axis.y, r.y_axis.y, r.z_axis.y],
            [r.x_axis.z, r.y_axis.z, r.z_axis.z],
        ];
        let d = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]];
        let a = mat_mul(&mat_mul(&rm, &d), &transpose(&rm));
        let (ev, v) = symmetric_eigen3(a);
        let mut sorted = ev;
        sorted.sort_by(f64::total_cmp);
        for (k, want) in [1.0, 2.0, 3.0].iter().enumerate() {
            assert!((sorted[k] - want).abs() < 1e-13, "{ev:?}");
        }
        let dv = [[ev[0], 0.0, 0.0], [0.0, ev[1], 0.0], [0.0, 0.0, ev[2]]];
        let back = mat_mul(&mat_mul(&v, &dv), &transpose(&v));
        let vtv = mat_mul(&transpose(&v), &v);
        for i in 0..3 {
            for j in 0..3 {
                assert!((back[i][j] - a[i][j]).abs() < 1e-13, "{back:?} vs {a:?}");
                let id = if i == j { 1.0 } else { 0.0 };
                assert!((vtv[i][j] - id).abs() < 1e-13);
            }
        }
        let det = det3(&v);
        assert!((det - 1.0).abs() < 1e-13, "{det}");
        let diag = [[8.5e-6, 0.0, 0.0], [0.0, 4.8e-6, 0.0], [0.0, 0.0, 8.5e-6]];
        let (ev, v) = symmetric_eigen3(diag);
        assert_eq!(ev, [8.5e-6, 4.8e-6, 8.5e-6]);
        assert_eq!(v, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    }

    /// After a step (rapier folds the additional mass properties in then), every body's
    /// inertia in rapier, `reconstruct_inertia_matrix`, is the inertia the world was built with
    /// (`SimBody::inertia_kg_m2`, from the mesh), for the paper's plate (`I_x != I_y`, the
    /// case parry's own decomposition swapped), the plate at 45 deg and the hopper's body.
    #[test]
    fn rapier_gets_the_inertia_it_was_given() {
        let worlds = [
            world_of_text(RESTING_PLATE, &[]),
            world_of("", &["stepper.slope_deg=45"]),
            world_of("", &["stepper.width_m=0.05", "stepper.height_m=0.11"]),
        ];
        for mut w in worlds {
            crate::run::sand::step_rapier(&mut w, 1e-5);
            for b in &w.bodies {
                let rb = w.phys.bodies.get(b.handle).expect("body");
                let got = rb
                    .mass_properties()
                    .local_mprops
                    .reconstruct_inertia_matrix();
                let got = [
                    [got.x_axis.x, got.y_axis.x, got.z_axis.x],
                    [got.x_axis.y, got.y_axis.y, got.z_axis.y],
                    [got.x_axis.z, got.y_axis.z, got.z_axis.z],
                ];
                let want = b.inertia_kg_m2;
                let scale = want.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
                for i in 0..3 {
                    for j in 0..3 {
                        assert!(
                            (got[i][j] - want[i][j]).abs() < 1e-12 * scale,
                            "{:?}: {got:?} vs {want:?}",
                            b.role
                        );
                    }
                }
            }
        }
    }
}
