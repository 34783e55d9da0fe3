//! `alpha`, `Mesh` and `rft_wrench`: the RFT crate on numpy arrays.
//!
//! Conventions are the RFT crate's (`sandhopper_rft`): world `+z` up, sand below
//! `surface_z`, forces and torques by the sand on the body, SI units; `alpha` in N/cm^3
//! before `zeta` (Li et al. 2013, Eq. 3).

use crate::errors;
use crate::values;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray2, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sandhopper_rft::kernel::{BodyMotion, FacetLoad, FacetMesh, KernelScratch, Wrench};
use sandhopper_rft::law::{LawKind, StressLaw};
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::{CoefficientSet, Coefficients};
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{Medium, SceneBuilder, SetValue, Stepper, set_text};
use sandhopper_sim::inputs::PhysicsInputs;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// A coefficient set by name or as the nine numbers of Li et al.'s table.
fn coefficients_of(c: &Bound<'_, PyAny>) -> PyResult<Coefficients> {
    if let Ok(name) = c.extract::<String>() {
        let set: CoefficientSet = name
            .parse()
            .map_err(|e| errors::input(format!("coefficients: {e}")))?;
        return Ok(set.coefficients());
    }
    let v: Vec<f64> = c.extract().map_err(|_| {
        errors::input(
            "coefficients: allowed: generic, lp-poppy, cp-poppy, or the nine numbers A00, A10, B11, B01, B-11, C11, C01, C-11, D10 (N/cm^3)",
        )
    })?;
    let a: [f64; 9] = v.try_into().map_err(|v: Vec<f64>| {
        errors::input(format!(
            "coefficients: nine numbers (A00, A10, B11, B01, B-11, C11, C01, C-11, D10), got {}",
            v.len()
        ))
    })?;
    Coefficients::from_array(a).map_err(|e| errors::input(format!("coefficients: {e}")))
}

/// `alpha(beta, gamma)` of Li et al. (2013), Eq. 3, for every element of the broadcast arrays
/// of angles (degrees): `(alpha_x, alpha_z)` in N/cm^3 before `zeta`.
#[pyfunction]
#[pyo3(signature = (beta_deg, gamma_deg, coefficients = None))]
pub fn alpha<'py>(
    py: Python<'py>,
    beta_deg: PyReadonlyArrayDyn<'py, f64>,
    gamma_deg: PyReadonlyArrayDyn<'py, f64>,
    coefficients: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let c = match coefficients {
        Some(c) => coefficients_of(c)?,
        None => Coefficients::GENERIC,
    };
    let b = beta_deg.as_array();
    let g = gamma_deg.as_array();
    let shape = broadcast_shape(b.shape(), g.shape()).ok_or_else(|| {
        errors::input(format!(
            "beta_deg and gamma_deg: shapes {:?} and {:?} do not broadcast",
            b.shape(),
            g.shape()
        ))
    })?;
    let bb = b
        .broadcast(shape.clone())
        .ok_or_else(|| errors::input("beta_deg: shape"))?;
    let gg = g
        .broadcast(shape.clone())
        .ok_or_else(|| errors::input("gamma_deg: shape"))?;
    let mut ax = numpy::ndarray::ArrayD::<f64>::zeros(shape.clone());
    let mut az = numpy::ndarray::ArrayD::<f64>::zeros(shape);
    numpy::ndarray::Zip::from(&mut ax)
        .and(&mut az)
        .and(&bb)
        .and(&gg)
        .for_each(|x, z, &beta, &gamma| {
            let a = c.alpha_deg(beta, gamma);
            *x = a.x;
            *z = a.z;
        });
    Ok((
        ax.into_pyarray(py).into_any(),
        az.into_pyarray(py).into_any(),
    ))
}

/// numpy's broadcasting of two shapes.
fn broadcast_shape(a: &[usize], b: &[usize]) -> Option<Vec<usize>> {
    let n = a.len().max(b.len());
    let mut out = vec![0; n];
    for i in 0..n {
        let x = if i + a.len() >= n {
            a[i + a.len() - n]
        } else {
            1
        };
        let y = if i + b.len() >= n {
            b[i + b.len() - n]
        } else {
            1
        };
        out[i] = match (x, y) {
            (x, y) if x == y => x,
            (1, y) => y,
            (x, 1) => x,
            _ => return None,
        };
    }
    Some(out)
}

/// Rows of an `(n, 3)` array, read in place when it is C-contiguous.
fn rows3<T: numpy::Element + Copy>(
    name: &str,
    a: &PyReadonlyArray2<'_, T>,
) -> PyResult<Vec<[T; 3]>> {
    let v = a.as_array();
    if v.ncols() != 3 {
        return Err(errors::input(format!(
            "{name}: an array of shape (n, 3), got {:?}",
            v.shape()
        )));
    }
    Ok(match v.as_slice() {
        Some(s) => s.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        None => v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect(),
    })
}

/// `vertices` as rows of three float64 (any numeric array-like; C-contiguous float64 is read
/// in place).
fn vertex_rows(py: Python<'_>, vertices: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 3]>> {
    if let Ok(a) = vertices.extract::<PyReadonlyArray2<'_, f64>>() {
        return rows3("vertices", &a);
    }
    let np = py.import("numpy")?;
    let a = np
        .call_method1("asarray", (vertices, "float64"))
        .map_err(|_| {
            errors::input("vertices: a float64 array of shape (n, 3), or a sandhopper.Mesh")
        })?;
    let a: PyReadonlyArray2<'_, f64> = a.extract().map_err(|_| {
        errors::input(format!(
            "vertices: an array of shape (n, 3), got shape {}",
            shape_text(&a)
        ))
    })?;
    rows3("vertices", &a)
}

fn shape_text(a: &Bound<'_, PyAny>) -> String {
    a.getattr("shape")
        .and_then(|s| s.repr())
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// `triangles` as rows of three indices: an integer array, or floats that are whole numbers
/// (`0.5` is refused, not cut to `0`).
fn index_rows(py: Python<'_>, triangles: &Bound<'_, PyAny>) -> PyResult<Vec<[i64; 3]>> {
    if let Ok(a) = triangles.extract::<PyReadonlyArray2<'_, i64>>() {
        return rows3("triangles", &a);
    }
    let np = py.import("numpy")?;
    let a = np.call_method1("asarray", (triangles,))?;
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    let as_i64 = |a: &Bound<'_, PyAny>| -> PyResult<Vec<[i64; 3]>> {
        let a = a.call_method1("astype", ("int64",))?;
        let a: PyReadonlyArray2<'_, i64> = a.extract().map_err(|_| {
            errors::input(format!(
                "triangles: an integer array of shape (m, 3), got shape {}",
                shape_text(&a)
            ))
        })?;
        rows3("triangles", &a)
    };
    match kind.as_str() {
        "i" | "u" => as_i64(&a),
        "f" => {
            let f = a.call_method1("astype", ("float64",))?;
            let f: PyReadonlyArray2<'_, f64> = f.extract().map_err(|_| {
                errors::input(format!(
                    "triangles: an integer array of shape (m, 3), got shape {}",
                    shape_text(&a)
                ))
            })?;
            let rows = rows3("triangles", &f)?;
            // Beyond 2^53 a float holds no odd integers: the bound check below refuses those.
            if let Some((i, t)) = rows
                .iter()
                .enumerate()
                .find(|(_, t)| t.iter().any(|x| x.fract() != 0.0 || !x.is_finite()))
            {
                return Err(errors::input(format!(
                    "triangles: vertex indices must be whole numbers, triangle {i} is {t:?}"
                )));
            }
            Ok(rows
                .iter()
                .map(|t| t.map(|x| if x.abs() < 9.0e18 { x as i64 } else { -1 }))
                .collect())
        }
        _ => Err(errors::input(format!(
            "triangles: an integer array of shape (m, 3), got dtype {}",
            a.getattr("dtype")?.str()?
        ))),
    }
}

/// A triangle mesh prepared once for the kernel (its facets as structure of arrays).
///
/// `Mesh(vertices, triangles)`: vertices `(n, 3)` float64 in the body frame (m), triangles
/// `(m, 3)` integer indices, counter-clockwise seen from outside (outward normals). Passing a
/// `Mesh` to `rft_wrench` instead of the arrays skips the preparation, which costs more than
/// one kernel call on large meshes.
#[pyclass(module = "sandhopper._native", frozen)]
#[derive(Debug)]
pub struct Mesh {
    pub facets: Arc<FacetMesh>,
    pub scratch: Mutex<KernelScratch>,
}

#[pymethods]
impl Mesh {
    #[new]
    fn py_new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
    ) -> PyResult<Mesh> {
        let v = vertex_rows(py, vertices)?;
        let t = index_rows(py, triangles)?;
        let tri = t
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let idx = t.map(u32::try_from);
                match idx {
                    [Ok(a), Ok(b), Ok(c)] => Ok([a, b, c]),
                    _ => Err(errors::input(format!(
                        "triangles: triangle {i} has an index that is negative or above 2^32: {t:?}"
                    ))),
                }
            })
            .collect::<PyResult<Vec<[u32; 3]>>>()?;
        let mesh = TriMesh::new(v, tri).map_err(|e| errors::input(e.to_string()))?;
        let facets = py.detach(|| FacetMesh::from_trimesh(&mesh));
        Ok(Mesh {
            facets: Arc::new(facets),
            scratch: Mutex::new(KernelScratch::default()),
        })
    }

    /// Number of facets.
    fn __len__(&self) -> usize {
        self.facets.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Mesh({} facets, {} vertices)",
            self.facets.len(),
            self.facets.vertices().len()
        )
    }
}

/// The law of `rft_wrench` from the scene keys of `[medium]`: a typed [`Medium`] (`law`,
/// `zeta`, `coefficients` put in as they are, the `medium` dict's keys by name through
/// [`SceneBuilder::set`], `crate::values`), checked as a scene checks it, resolved once per
/// medium.
fn law_of(
    law: &str,
    coefficients: Option<&Bound<'_, PyAny>>,
    zeta: f64,
    medium_keys: Option<&Bound<'_, PyDict>>,
) -> PyResult<Arc<dyn StressLaw>> {
    if let Some(k) = LawKind::parse(law)
        && k.needs_plate()
    {
        return Err(errors::input(format!(
            "law `{law}` is a plate stepper's law ({}), not a per-facet law; allowed here: {}",
            k.description(),
            LawKind::per_facet_names_text()
        )));
    }
    // Each keyword's value as its scene key's, typed into the medium; what the key refuses
    // is named by the keyword.
    let keyword = |keyword: &str, key: &str, v: &SetValue| {
        set_text(key, v).map_err(|e| match e {
            SceneError::Override { reason, .. } => errors::input(format!("{keyword}: {reason}")),
            other => errors::scene(&other),
        })
    };
    let law = match LawKind::parse(law) {
        Some(k) => k,
        // The key's own refusal (`medium.law` allows ...).
        None => {
            SceneBuilder::new()
                .set("medium.law", law)
                .map_err(|e| errors::scene(&e))?
                .get_medium()
                .law
        }
    };
    keyword("zeta", "medium.zeta", &SetValue::Float(zeta))?;
    let mut medium = Medium {
        law,
        zeta,
        ..Medium::default()
    };
    if let Some(c) = coefficients {
        if let Ok(name) = c.extract::<String>() {
            medium.coefficients = name;
        } else {
            let v: Vec<f64> = c.extract().map_err(|_| {
                errors::input(
                    "coefficients: allowed: generic, lp-poppy, cp-poppy, or the nine numbers A00, A10, B11, B01, B-11, C11, C01, C-11, D10 (N/cm^3)",
                )
            })?;
            keyword(
                "coefficients",
                "medium.custom_coefficients",
                &SetValue::from(v.clone()),
            )?;
            medium.coefficients = "custom".into();
            medium.custom_coefficients = Some(v);
        }
    }
    // The other keys by name, through the builder (their declarations type them).
    let mut b = SceneBuilder::new().name("rft_wrench").medium(medium);
    if let Some(m) = medium_keys {
        for (k, v) in m.iter() {
            let name: String = k
                .extract()
                .map_err(|_| errors::input("medium: the keys are [medium] key names (strings)"))?;
            let key = format!("medium.{name}");
            let value = values::set_value(&key, &v)?;
            b = b.set(&key, value).map_err(|e| errors::scene(&e))?;
        }
    }
    // A loop calling `rft_wrench` with the same law resolves it once (measured on a one-facet
    // mesh: 40 us a call resolving it, 6.5 us without; BENCHMARKS.md "Peer comparison"). The
    // medium's Debug text holds every field, each float with every bit.
    let key = format!("{:?}", b.get_medium());
    let mut cache = LAWS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, law)) = cache.iter().find(|(k, _)| *k == key) {
        return Ok(Arc::clone(law));
    }
    let law = resolve_law(b)?;
    if cache.len() >= LAW_CACHE_LEN {
        cache.remove(0);
    }
    cache.push((key, Arc::clone(&law)));
    Ok(law)
}

/// The laws last resolved, by the medium that defined them (the oldest dropped first). Only
/// laws that resolved are kept, so a bad value is reported on every call.
static LAWS: Mutex<Vec<KeptLaw>> = Mutex::new(Vec::new());
/// A resolved law and the medium (its Debug text) that defined it.
type KeptLaw = (String, Arc<dyn StressLaw>);
const LAW_CACHE_LEN: usize = 16;

/// The law of a scene of the builder's medium (the rest at its defaults, the stepper a
/// 1 kg plate that no law reads), checked as a scene file is.
fn resolve_law(b: SceneBuilder) -> PyResult<Arc<dyn StressLaw>> {
    let stepper = Stepper::with_mass(1.0).map_err(|e| errors::scene(&e))?;
    let ls = b
        .stepper(stepper)
        .build(Path::new("rft_wrench"))
        .map_err(|e| match &e {
            // A keyword's value out of range, in the keyword's name.
            SceneError::SceneValue {
                key,
                value,
                allowed,
                ..
            } => {
                let word = match key.as_str() {
                    "medium.law" => "law",
                    "medium.zeta" => "zeta",
                    "medium.coefficients" | "medium.custom_coefficients" => "coefficients",
                    _ => return errors::scene(&e),
                };
                errors::input(format!(
                    "{word}: `{key}` = {value} is not allowed; expected {allowed}"
                ))
            }
            _ => errors::scene(&e),
        })?;
    let inputs = PhysicsInputs::resolve(&ls).map_err(|e| errors::sim(&e))?;
    Ok(inputs.law)
}

fn arr3(name: &str, v: Vec<f64>) -> PyResult<[f64; 3]> {
    v.try_into()
        .map_err(|v: Vec<f64>| errors::input(format!("{name}: three numbers, got {}", v.len())))
}

fn mat3(r: Vec<Vec<f64>>) -> PyResult<[[f64; 3]; 3]> {
    let rows: Vec<[f64; 3]> = r
        .into_iter()
        .map(|row| arr3("rotation", row))
        .collect::<PyResult<_>>()?;
    rows.try_into().map_err(|v: Vec<[f64; 3]>| {
        errors::input(format!("rotation: a 3 x 3 matrix, got {} rows", v.len()))
    })
}

/// How far from orthonormal a rotation may be: every entry of `R^T R - I` within this (a
/// matrix built from a unit quaternion or by numpy in float64 is within 1e-15).
pub const ROTATION_TOLERANCE: f64 = 1e-9;

/// A proper rotation: `|R^T R - I| <= ROTATION_TOLERANCE` entry by entry and `det R > 0` (a
/// scaled matrix would scale the mesh, and the force with its area and depth).
fn check_rotation(r: &[[f64; 3]; 3]) -> PyResult<()> {
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            worst = worst.max((dot - want).abs());
        }
    }
    let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    if worst > ROTATION_TOLERANCE || det <= 0.0 {
        return Err(errors::input(format!(
            "rotation: a rotation matrix (orthonormal: every entry of R^T R - I within \
             {ROTATION_TOLERANCE:e}, and det R = +1), got R^T R - I up to {worst:.3e} and \
             det R = {det:.6}"
        )));
    }
    Ok(())
}

/// The wrench as a dict (and the per-facet loads as arrays).
fn wrench_dict<'py>(
    py: Python<'py>,
    w: &Wrench,
    loads: Option<Vec<FacetLoad>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("force_n", w.force_n.to_vec().into_pyarray(py))?;
    d.set_item("torque_n_m", w.torque_n_m.to_vec().into_pyarray(py))?;
    d.set_item("loaded_area_m2", w.loaded_area_m2)?;
    d.set_item("submerged_area_m2", w.submerged_area_m2)?;
    d.set_item("power_w", w.power_w)?;
    d.set_item("loaded_facets", w.loaded_facets)?;
    d.set_item("max_depth_m", w.max_depth_m)?;
    if let Some(l) = loads {
        let f = PyDict::new(py);
        let n = l.len();
        let rows = |g: &dyn Fn(&FacetLoad) -> [f64; 3]| -> PyResult<Bound<'py, PyArray2<f64>>> {
            let flat: Vec<f64> = l.iter().flat_map(g).collect();
            flat.into_pyarray(py).reshape([n, 3])
        };
        f.set_item(
            "facet",
            l.iter()
                .map(|x| x.facet)
                .collect::<Vec<u32>>()
                .into_pyarray(py),
        )?;
        f.set_item("point_m", rows(&|x| x.point_m)?)?;
        f.set_item("force_n", rows(&|x| x.force_n)?)?;
        f.set_item(
            "area_m2",
            l.iter()
                .map(|x| x.area_m2)
                .collect::<Vec<f64>>()
                .into_pyarray(py),
        )?;
        f.set_item(
            "mean_depth_m",
            l.iter()
                .map(|x| x.mean_depth_m)
                .collect::<Vec<f64>>()
                .into_pyarray(py),
        )?;
        d.set_item("per_facet", f)?;
    }
    Ok(d)
}

/// The RFT force and torque of the sand on a mesh in a pose and motion (the Rust kernel, on
/// rayon's threads above 8192 facets, with the GIL released). See the stub for the arguments.
#[pyfunction]
#[pyo3(signature = (
    vertices, triangles, position, rotation, velocity, angular_velocity,
    law = "rft", zeta = 2.0, surface_z = 0.0, about = None, per_facet = false,
    coefficients = None, medium = None,
))]
#[allow(clippy::too_many_arguments)]
pub fn rft_wrench<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    triangles: Option<Bound<'py, PyAny>>,
    position: Vec<f64>,
    rotation: Vec<Vec<f64>>,
    velocity: Vec<f64>,
    angular_velocity: Vec<f64>,
    law: &str,
    zeta: f64,
    surface_z: f64,
    about: Option<Vec<f64>>,
    per_facet: bool,
    coefficients: Option<&Bound<'py, PyAny>>,
    medium: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let position = arr3("position", position)?;
    let motion = BodyMotion {
        rotation: mat3(rotation)?,
        translation_m: position,
        reference_point_m: match about {
            Some(a) => arr3("about", a)?,
            None => position,
        },
        linear_velocity_m_per_s: arr3("velocity", velocity)?,
        angular_velocity_rad_per_s: arr3("angular_velocity", angular_velocity)?,
    };
    let all = [
        motion.translation_m,
        motion.reference_point_m,
        motion.linear_velocity_m_per_s,
        motion.angular_velocity_rad_per_s,
    ];
    if !all
        .iter()
        .flatten()
        .chain(motion.rotation.iter().flatten())
        .all(|x| x.is_finite())
        || !surface_z.is_finite()
    {
        return Err(errors::input(
            "position, rotation, velocity, angular_velocity, about and surface_z must be finite numbers",
        ));
    }
    check_rotation(&motion.rotation)?;
    let law = law_of(law, coefficients, zeta, medium.as_ref())?;
    let owned;
    let mesh: &Mesh = if let Ok(m) = vertices.cast::<Mesh>() {
        if triangles.is_some() {
            return Err(errors::input(
                "triangles: give either a Mesh (and no triangles) or vertices and triangles",
            ));
        }
        owned = m.clone().unbind();
        owned.get()
    } else {
        let t = triangles.ok_or_else(|| {
            errors::input("triangles: missing (an integer array of shape (m, 3))")
        })?;
        let m = Bound::new(py, Mesh::py_new(py, vertices, &t)?)?;
        owned = m.unbind();
        owned.get()
    };
    let terrain = sandhopper_rft::terrain::Terrain::flat(surface_z);
    let (w, loads) = py.detach(|| {
        let mut scratch = mesh.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let mut loads = per_facet.then(Vec::new);
        let w = law.wrench(
            &mesh.facets,
            &motion,
            &terrain,
            &mut scratch,
            loads.as_mut(),
        );
        (w, loads)
    });
    wrench_dict(py, &w, loads)
}

/// The law registry (`sandhopper_rft::law::LAWS`), in registration order: per law its `name`,
/// `description`, `resistive` and `needs_plate` (a law with `needs_plate` is not a per-facet
/// law: `rft_wrench` refuses it).
#[pyfunction]
pub fn laws(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    LawKind::all()
        .map(|k| {
            let d = PyDict::new(py);
            d.set_item("name", k.name())?;
            d.set_item("description", k.description())?;
            d.set_item("resistive", k.is_resistive())?;
            d.set_item("needs_plate", k.needs_plate())?;
            Ok(d)
        })
        .collect()
}
