//! Meshes as people have them: every STL in `$SANDHOPPER_SURVEY_DIR` (e.g. the models shipped
//! by KKKobefeng/3D-RFT, in millimetres) through [`load_mesh`], and the sand force on those
//! that load, from the per-facet kernel with the quasi-static law `rft` (Li et al. 2013,
//! generic coefficients, `zeta = 2`, the scene defaults).
//!
//! Placement and motion: the mesh as in its file (scaled by `$SANDHOPPER_SURVEY_SCALE`,
//! default 0.001), its lowest vertex 0.30 m below the surface, translating straight down at
//! 0.01 m/s. Prints one markdown row per file (`docs/validation/meshes.md` holds the table);
//! skipped when the variable is unset.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use sandhopper_rft::CoefficientSet;
use sandhopper_rft::kernel::{BodyMotion, FacetMesh, KernelScratch, Terrain, integrate};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_scene::mesh_io::{Enclosure, MeshImportOptions, load_mesh};

const DEPTH_M: f64 = 0.30;
const SPEED_M_PER_S: f64 = 0.01;

#[test]
fn survey_meshes_in_a_directory() {
    let Some(dir) = std::env::var_os("SANDHOPPER_SURVEY_DIR") else {
        println!("SANDHOPPER_SURVEY_DIR not set: skipped");
        return;
    };
    let scale: f64 = std::env::var("SANDHOPPER_SURVEY_SCALE")
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.001);
    let mut files: Vec<_> = std::fs::read_dir(Path::new(&dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("stl") || e.eq_ignore_ascii_case("obj"))
        })
        .collect();
    files.sort();
    let law = Li2013::new(CoefficientSet::Generic.coefficients(), 2.0);
    println!("| file | facets in file | loads | facets | solid | F_z (N) | what the import says |");
    println!("|---|---|---|---|---|---|---|");
    for p in files {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&p).unwrap();
        let in_file = if bytes.len() >= 84 {
            u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]).to_string()
        } else {
            "-".into()
        };
        let opts = MeshImportOptions {
            scale,
            ..MeshImportOptions::default()
        };
        match load_mesh(&p, &opts) {
            Ok(m) => {
                let lowest = m
                    .mesh
                    .vertices
                    .iter()
                    .map(|v| v[2])
                    .fold(f64::INFINITY, f64::min);
                let fm = FacetMesh::from_trimesh(&m.mesh);
                let motion = BodyMotion {
                    rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    translation_m: [0.0, 0.0, -DEPTH_M - lowest],
                    reference_point_m: [0.0; 3],
                    linear_velocity_m_per_s: [0.0, 0.0, -SPEED_M_PER_S],
                    angular_velocity_rad_per_s: [0.0; 3],
                };
                let w = integrate(
                    &law,
                    &fm,
                    &motion,
                    &Terrain::flat(0.0),
                    &mut KernelScratch::default(),
                    None,
                );
                let said: Vec<String> = m
                    .warnings
                    .iter()
                    .map(|w| format!("warning: {}", strip(w)))
                    .chain(m.notes.iter().map(|n| format!("note: {}", strip(n))))
                    .collect();
                let solid = match &m.enclosure {
                    Enclosure::Solid { volume_m3 } => format!("{:.3} cm^3", volume_m3 * 1e6),
                    Enclosure::NoSolid { reason } => format!("no: {reason}"),
                };
                println!(
                    "| {name} | {in_file} | yes | {} | {solid} | {:.1} | {} |",
                    m.facet_count,
                    w.force_n[2],
                    if said.is_empty() {
                        "-".to_string()
                    } else {
                        said.join("; ")
                    }
                );
            }
            Err(e) => println!(
                "| {name} | {in_file} | no | - | - | - | {} |",
                strip(&e.to_string())
            ),
        }
    }
}

/// A message without the file's path (the table names the file).
fn strip(s: &str) -> String {
    let Some(rest) = s.strip_prefix('`') else {
        return s.to_string();
    };
    match rest.split_once('`') {
        Some((_, tail)) => tail.trim_start_matches(':').trim_start().to_string(),
        None => s.to_string(),
    }
}
