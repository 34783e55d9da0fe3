//! The Rust kernel's wrench on a mesh, for the Python tests (`tests/test_rft.py`) to compare
//! `sandhopper.rft_wrench` with: reads one JSON object from stdin (`vertices`, `triangles`,
//! `position`, `rotation` (rows), `velocity`, `angular_velocity`, `about`, `law`, `zeta`,
//! `surface_z`, `density_kg_per_m3`, `lambda`, `surface_friction`, `coefficients` (a set name))
//! and prints the wrench as JSON, every number in Rust's shortest round-trip form.
//!
//! `cargo run --release -p sandhopper-py --example rft_wrench_json < case.json`
#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_rft::CoefficientSet;
use sandhopper_rft::kernel::{BodyMotion, FacetMesh, KernelScratch};
use sandhopper_rft::law::{LawInputs, LawKind};
use sandhopper_rft::mesh::TriMesh;
use serde_json::Value;
use std::io::Read;

fn v3(v: &Value) -> [f64; 3] {
    let a: Vec<f64> = serde_json::from_value(v.clone()).expect("three numbers");
    [a[0], a[1], a[2]]
}

fn main() {
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).expect("stdin");
    let j: Value = serde_json::from_str(&text).expect("JSON");
    let vertices: Vec<[f64; 3]> = serde_json::from_value(j["vertices"].clone()).expect("vertices");
    let triangles: Vec<[u32; 3]> =
        serde_json::from_value(j["triangles"].clone()).expect("triangles");
    let mesh = FacetMesh::from_trimesh(&TriMesh::new(vertices, triangles).expect("mesh"));
    let r: Vec<[f64; 3]> = serde_json::from_value(j["rotation"].clone()).expect("rotation");
    let position = v3(&j["position"]);
    let motion = BodyMotion {
        rotation: [r[0], r[1], r[2]],
        translation_m: position,
        reference_point_m: if j["about"].is_null() {
            position
        } else {
            v3(&j["about"])
        },
        linear_velocity_m_per_s: v3(&j["velocity"]),
        angular_velocity_rad_per_s: v3(&j["angular_velocity"]),
    };
    let num = |k: &str| j[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    let set: CoefficientSet = j["coefficients"]
        .as_str()
        .unwrap_or("generic")
        .parse()
        .expect("coefficient set");
    let law = LawKind::parse(j["law"].as_str().expect("law"))
        .expect("law name")
        .build(&LawInputs {
            coefficients: set.coefficients(),
            zeta: num("zeta"),
            density_kg_per_m3: num("density_kg_per_m3"),
            lambda: num("lambda"),
            gravity_m_per_s2: 9.81,
            internal_friction: None,
            surface_friction: num("surface_friction"),
            plate: None,
        })
        .expect("law");
    let mut scratch = KernelScratch::default();
    let mut loads = Vec::new();
    let w = law.wrench(
        &mesh,
        &motion,
        &sandhopper_rft::terrain::Terrain::flat(num("surface_z")),
        &mut scratch,
        Some(&mut loads),
    );
    let out = serde_json::json!({
        "force_n": w.force_n,
        "torque_n_m": w.torque_n_m,
        "loaded_area_m2": w.loaded_area_m2,
        "submerged_area_m2": w.submerged_area_m2,
        "power_w": w.power_w,
        "loaded_facets": w.loaded_facets,
        "max_depth_m": w.max_depth_m,
        "facets": loads.iter().map(|l| l.facet).collect::<Vec<u32>>(),
    });
    println!("{out}");
}
