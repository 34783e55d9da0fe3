//! `sandhopper check SCENE`: validate a scene and its meshes without running it.

use anyhow::{Context, Result};
use clap::Args;
use sandhopper_scene::scene;
use sandhopper_scene::scene::schema::{value_with_unit, values_not_default};
use sandhopper_scene::scene::{LawName, LoadedScene, Shape};
use sandhopper_sim::world::SimWorld;
use sandhopper_sim::{cost, world};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Override a scene value: --set stepper.slope_deg=45 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Load and validate a scene with its overrides and build its world, which imports and checks
/// its meshes: every input error surfaces here, before anything is written. Returns the scene,
/// the world and the import notes (warnings start with `warning: `).
pub fn load_and_build(
    path: &Path,
    sets: &[String],
) -> Result<(LoadedScene, SimWorld, Vec<String>)> {
    let ls = scene::load(path, sets)?;
    let mesh_sets: Vec<&str> = sets
        .iter()
        .map(String::as_str)
        .filter(|s| {
            let key = s.split_once('=').map_or(*s, |(k, _)| k).trim();
            matches!(
                key,
                "stepper.shape" | "stepper.mesh_file" | "stepper.mesh_scale"
            )
        })
        .collect();
    // A large generated stepper takes seconds and gigabytes to build: say so first.
    if let Some(e) = cost::estimate(&ls)
        && e.stepper_facets > cost::LARGE_FACETS
    {
        eprintln!("note: large stepper: {}; building it ...", e.describe());
        if let Some(avail) = available_memory_bytes()
            && e.memory_bytes > avail
        {
            eprintln!(
                "warning: the stepper needs about {:.1} GB, more than the {:.1} GB of memory available; reduce stepper.subdivisions or stepper.segments",
                e.memory_bytes / 1e9,
                avail / 1e9
            );
        }
    }
    let built = world::build(&ls);
    let (w, notes) = if mesh_sets.is_empty() {
        built?
    } else {
        built.with_context(|| format!("--set {}", mesh_sets.join(" --set ")))?
    };
    // A start beyond the run's limits is the scene's doing: refused here, not at step 1.
    sandhopper_sim::run::stop::check_start(&w, &ls)?;
    Ok((ls, w, notes))
}

/// Print import notes: warnings on stderr, the rest on stdout.
pub fn print_notes(notes: &[String], to_stdout: bool) {
    for n in notes {
        if let Some(w) = n.strip_prefix("warning: ") {
            eprintln!("warning: {w}");
        } else if to_stdout {
            println!("note: {n}");
        } else {
            eprintln!("note: {n}");
        }
    }
}

/// `MemAvailable` of `/proc/meminfo`, bytes (Linux; `None` elsewhere).
fn available_memory_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

pub fn law_name(l: LawName) -> &'static str {
    l.name()
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{:.6}, {:.6}, {:.6}]", v[0] + 0.0, v[1] + 0.0, v[2] + 0.0)
}

pub fn run(a: &CheckArgs) -> Result<()> {
    let (ls, w, notes) = load_and_build(&a.scene, &a.set)?;
    let sc = &ls.scene;
    // A scene value with its unit from the key's declaration.
    let shown = |section: &str, key: &str| value_with_unit(sc, section, key).unwrap_or_default();
    println!("scene {} ({}): valid", a.scene.display(), sc.scene.name);
    println!(
        "law {}, coefficients {}, zeta {}, surface at z = {}",
        law_name(sc.medium.law),
        sc.medium.coefficients,
        shown("medium", "zeta"),
        shown("medium", "surface_z_m"),
    );
    if sc.stepper.shape == Shape::Mesh
        && let Some(f) = &sc.stepper.mesh_file
    {
        println!(
            "stepper mesh {} (scale {})",
            ls.base_dir().join(f).display(),
            shown("stepper", "mesh_scale")
        );
    }
    if sc.stepper.shape != Shape::Mesh
        && let Ok((mesh, _, None)) = world::stepper_own_mesh(&ls)
        && let Ok(mp) =
            sandhopper_scene::mesh_io::mass_properties_for_mass(&mesh, sc.stepper.mass_kg)
    {
        println!(
            "stepper shape {}: generated, closed, volume {:.6e} m^3, uniform density {:.6e} kg/m^3",
            shown("stepper", "shape"),
            mp.volume_m3,
            sc.stepper.mass_kg / mp.volume_m3
        );
    }
    // The first line names the scene; its description is not a setting.
    let set: Vec<(String, String)> = values_not_default(sc)
        .into_iter()
        .filter(|(k, _)| !k.starts_with("scene."))
        .collect();
    if !set.is_empty() {
        println!("values that are not the defaults (all keys: scenes/README.md):");
        for (key, value) in &set {
            println!("  {key} = {value}");
        }
    }
    println!("bodies {}", w.bodies.len());
    for b in &w.bodies {
        let (lo, hi) = b.mesh.bounding_box();
        println!(
            "{:<8} {} facets, {} vertices, mass {} kg, centre of mass {} m, bounding box {:.4} x {:.4} x {:.4} m{}",
            b.role.name(),
            b.mesh.triangles.len(),
            b.mesh.vertices.len(),
            b.mass_kg,
            vec3(b.local_com_m),
            hi[0] - lo[0],
            hi[1] - lo[1],
            hi[2] - lo[2],
            if b.kinematic {
                ", prescribed motion"
            } else {
                ""
            }
        );
        let i = b.inertia_kg_m2;
        println!(
            "         inertia about the centre of mass (kg m^2): [{:.4e} {:.4e} {:.4e}; {:.4e} {:.4e} {:.4e}; {:.4e} {:.4e} {:.4e}]",
            i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2]
        );
    }
    if let Some(s) = &w.spring {
        println!(
            "spring   ks {}, cs {}, lock at natural length: {}",
            shown("hopper", "spring_stiffness_n_per_m"),
            shown("hopper", "damping_n_s_per_m"),
            s.lock_at_natural_length
        );
    }
    if let Some(b) = w.bodies.first() {
        let facets = b.mesh.triangles.len() as u64;
        let e = cost::estimate_for(&ls, facets);
        println!("estimate: {}", e.describe());
        let whole = cost::run_estimate(&ls, facets);
        println!(
            "estimate of the run: {}{}",
            whole.describe(),
            whole
                .beyond_limit()
                .map(|why| format!("; {why}: `run` asks for --yes"))
                .unwrap_or_default()
        );
    }
    print_notes(&notes, true);
    Ok(())
}
