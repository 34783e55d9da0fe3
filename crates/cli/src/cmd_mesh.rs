//! `sandhopper mesh SCENE --out FILE`: the scene's stepper as a closed mesh file, in its own
//! frame (before `slope_deg` and `yaw_deg` turn it), that `stepper.shape = "mesh"` loads back.
//!
//! `.obj` and `.stl` (ASCII) keep every coordinate's f64 bits (shortest round-trip digits), so
//! a run with the file (same `slope_deg`, same mass) is the run with the shape.

use anyhow::{Context, Result};
use clap::Args;
use sandhopper_scene::mesh_io::{self, write_ascii_stl, write_obj};
use sandhopper_sim::world;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct MeshArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Override a scene value: --set stepper.shape=cone (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The mesh file to write: `.obj` or `.stl` (ASCII), full precision.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Replace an existing `--out` file (without it an existing file is refused).
    #[arg(long)]
    pub force: bool,
}

pub fn run(a: &MeshArgs) -> Result<()> {
    let ext = a
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let write: fn(&Path, &sandhopper_rft::mesh::TriMesh) -> std::io::Result<()> =
        match ext.as_deref() {
            Some("obj") => write_obj,
            Some("stl") => write_ascii_stl,
            _ => {
                return Err(crate::exit::input(format!(
                    "--out {}: allowed: a file name ending in .obj or .stl",
                    a.out.display()
                )));
            }
        };
    if a.out.is_dir() {
        return Err(crate::exit::input(format!(
            "--out {}: is a directory; allowed: a file name ending in .obj or .stl",
            a.out.display()
        )));
    }
    if a.out.exists() && !a.force {
        return Err(crate::exit::input(format!(
            "--out {}: the file exists; pass --force to replace it, or choose another --out",
            a.out.display()
        )));
    }
    // Every input error (scene, overrides, mesh file) first, as `check` would.
    let (ls, _world, _notes) = crate::cmd_check::load_and_build(&a.scene, &a.set)?;
    let (mesh, notes, _) = world::stepper_own_mesh(&ls)?;
    crate::cmd_check::print_notes(&notes, false);
    // Written beside the target, then renamed: never a half-written file.
    let dir = a
        .out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = a
        .out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(
        ".{name}.partial.{ext}",
        ext = ext.as_deref().unwrap_or("obj")
    ));
    write(&tmp, &mesh).with_context(|| format!("--out {}", a.out.display()))?;
    std::fs::rename(&tmp, &a.out).with_context(|| format!("--out {}", a.out.display()))?;
    let mp = mesh_io::mass_properties_for_mass(&mesh, ls.scene.stepper.mass_kg).ok();
    println!(
        "{}: {} facets, {} vertices, stepper frame, m",
        a.out.display(),
        mesh.triangles.len(),
        mesh.vertices.len()
    );
    if let Some(mp) = mp {
        let c = mp.center_of_mass_m;
        println!(
            "volume {:e} m^3, centre of mass [{:e}, {:e}, {:e}] m at stepper.mass_kg = {} kg",
            mp.volume_m3, c[0], c[1], c[2], ls.scene.stepper.mass_kg
        );
    }
    println!(
        "use it with: stepper.shape = \"mesh\", stepper.mesh_file = {:?} (relative to the scene)",
        a.out.display().to_string()
    );
    Ok(())
}
