//! Worlds for the stages' tests: the Table 1 hopper of `scenes/paper_vertical.toml`.

use crate::world::{self, SimWorld};
use rapier3d_f64::glamx::DVec3;
use sandhopper_scene::scene;
use std::path::Path;

pub const PAPER_VERTICAL: &str = r#"
[scene]
name = "paper_vertical"
[medium]
law = "rft"
zeta = 2.0
[body]
mass_kg = 0.074
size_m = [0.10, 0.10, 0.04]
[stepper]
mass_kg = 0.016
width_m = 0.08
height_m = 0.06
thickness_m = 0.004
subdivisions = [16, 12]
slope_deg = 90.0
initial_sinkage_m = 0.001
[hopper]
spring_stiffness_n_per_m = 1025.0
damping_n_s_per_m = 0.87
precompression_m = 0.037
natural_length_m = 0.08
guide = "vertical"
[stop]
at = "apex"
t_max_s = 3.0
"#;

/// A plate (80 x 60 x 4 mm, 16 g, vertical) resting 5 mm deep in `rft` sand.
pub const RESTING_PLATE: &str = r#"
[scene]
name = "resting"
[medium]
law = "rft"
zeta = 2.0
[stepper]
mass_kg = 0.016
width_m = 0.08
height_m = 0.06
thickness_m = 0.004
subdivisions = [8, 6]
slope_deg = 90.0
initial_sinkage_m = 0.005
"#;

/// A world from scene text with `--set` overrides.
pub fn world_of_text(text: &str, sets: &[&str]) -> SimWorld {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let ls = scene::parse(text, Path::new("test.toml"), &sets).expect("scene");
    world::build(&ls).expect("world").0
}

/// The Table 1 hopper, with `extra` appended to its text and `--set` overrides.
pub fn world_of(extra: &str, sets: &[&str]) -> SimWorld {
    world_of_text(&format!("{PAPER_VERTICAL}{extra}"), sets)
}

/// Raise every body by `dz_m` and give it the vertical velocity `vz_m_per_s`.
pub fn set_motion(w: &mut SimWorld, dz_m: f64, vz_m_per_s: f64) {
    for b in &w.bodies {
        if let Some(rb) = w.phys.bodies.get_mut(b.handle) {
            let p = rb.translation() + DVec3::new(0.0, 0.0, dz_m);
            rb.set_translation(p, false);
            rb.set_linvel(DVec3::new(0.0, 0.0, vz_m_per_s), false);
        }
    }
}
