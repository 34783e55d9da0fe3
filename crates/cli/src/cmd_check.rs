//! `sandhopper check SCENE`: validate a scene and its meshes without running it.

use anyhow::Result;
use clap::Args;
use sandhopper_sim::{scene, world};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Override a scene value: --set stepper.slope_deg=45 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn run(a: &CheckArgs) -> Result<()> {
    let ls = scene::load(&a.scene, &a.set)?;
    let (w, notes) = world::build(&ls)?;
    println!(
        "scene {} ({}): valid",
        a.scene.display(),
        ls.scene.scene.name
    );
    println!(
        "law {:?}, zeta {}, surface at z = {} m",
        ls.scene.medium.law, ls.scene.medium.zeta, w.surface_z_m
    );
    for b in &w.bodies {
        let (lo, hi) = b.mesh.bounding_box();
        println!(
            "{:<8} {} facets, {} vertices, mass {} kg, centre of mass {:?} m, bounding box {:.4} x {:.4} x {:.4} m{}",
            b.role.name(),
            b.mesh.triangles.len(),
            b.mesh.vertices.len(),
            b.mass_kg,
            b.local_com_m,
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
            "spring   ks {} N/m, cs {} N s/m, lock at natural length: {}",
            s.stiffness_n_per_m, s.damping_n_s_per_m, s.lock_at_natural_length
        );
    }
    for n in notes {
        println!("note: {n}");
    }
    Ok(())
}
