//! Placing a general scene's bodies by their sinkage (`body.NAME.sinkage_m`): the body's
//! deepest vertex that far below the surface (vertically below the local surface on a hillside
//! or heightfield), as the hopper's stepper is placed by `stepper.initial_sinkage_m`. The body,
//! every body jointed to it (its group: the bodies linked by joints, the world not counted) and
//! their joints' anchors move vertically by the same `dz`:
//!
//! ```text
//! dz = max over vertices (h(x, y) - z) - sinkage_m      (flat bed: surface - min z - sinkage_m)
//! ```

use crate::SimError;
use rapier3d_f64::prelude::Pose;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::terrain::Terrain;
use sandhopper_scene::SceneError;
use sandhopper_scene::mesh_io::MassProperties;
use sandhopper_scene::scene::WORLD;
use sandhopper_scene::scene::assembly::LoadedGeneral;

use super::files::Series;
use crate::world::v3;

/// A body before it enters the world: its mesh, mass properties, trajectory and pose at t = 0.
pub type Placed = (TriMesh, MassProperties, Option<Series<7>>, Pose);

/// The vertical shift of each body (in the scene's order), m: 0 for a body whose group has no
/// `sinkage_m`. Two bodies of one group with a sinkage are refused.
pub fn sinkage_shifts(
    lg: &LoadedGeneral,
    terrain: &Terrain,
    placed: &[Placed],
) -> Result<Vec<f64>, SimError> {
    let sc = &lg.scene;
    let n = sc.body.len();
    // The groups, by repeated relabelling (the joints form a tree: a few passes suffice).
    let mut group: Vec<usize> = (0..n).collect();
    let index = |name: &str| (name != WORLD).then(|| sc.body.iter().position(|b| b.name == name));
    loop {
        let mut changed = false;
        for j in &sc.joint {
            if let (Some(Some(a)), Some(Some(b))) = (index(&j.parent), index(&j.child)) {
                let g = group[a].min(group[b]);
                for k in [a, b] {
                    if group[k] != g {
                        let old = group[k];
                        group.iter_mut().filter(|x| **x == old).for_each(|x| *x = g);
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    let mut shift_of_group: Vec<Option<(usize, f64)>> = vec![None; n];
    for (k, (b, (mesh, _, _, pose))) in sc.body.iter().zip(placed).enumerate() {
        let Some(s) = b.sinkage_m else { continue };
        if let Some((other, _)) = shift_of_group[group[k]] {
            return Err(SceneError::SceneValue {
                path: lg.path.clone(),
                key: format!("body.{}.sinkage_m", b.name),
                value: s.to_string(),
                allowed: format!(
                    "one sinkage per group of jointed bodies (body `{}` already places this one)",
                    sc.body[other].name
                ),
            }
            .into());
        }
        let top = mesh
            .vertices
            .iter()
            .map(|p| {
                let q = *pose * v3(*p);
                match terrain.flat_z() {
                    Some(surface) => surface - q.z,
                    None => terrain.height_m(q.x, q.y) - q.z,
                }
            })
            .fold(f64::NEG_INFINITY, f64::max);
        shift_of_group[group[k]] = Some((k, top - s));
    }
    Ok((0..n)
        .map(|k| shift_of_group[group[k]].map_or(0.0, |(_, dz)| dz))
        .collect())
}
