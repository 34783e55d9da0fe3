//! The hopper mechanism in the general syntax: a `prismatic` joint with `lock_at_rest` (the
//! spring lock) between two sand bodies is the seed paper's hopper
//! ([`LoadedGeneral::hopper_scene`] lowers it to the hopper's sections), and builds and runs as
//! the hopper scenes do: the same [`SimWorld`] (the parent first as the stepper, the child as the
//! body, the joint as the [`crate::world::Spring`], the bodies' `locked_axes` as the guide) and
//! the same stages of [`crate::run`] (the step choice, the flight-lag correction, the lock, the
//! hop tracker). The general scene names the parts; its summary gains `hop`, the hopper's.

use super::build::{GeneralWorld, PartBody, PartJoint};
use crate::SimError;
use crate::world::{self, SimWorld};
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::Pose;
use sandhopper_rft::kernel::FacetMesh;
use sandhopper_scene::SceneError;
use sandhopper_scene::mesh_io::MassProperties;
use sandhopper_scene::scene::LoadedScene;
use sandhopper_scene::scene::assembly::{JointKind, LoadedGeneral, Part, PartKind};

/// Build the general world: a hopper mechanism's as the hopper's ([`hopper_world`]), any other
/// scene's by [`super::build::build_parts`].
pub fn build_general(lg: &LoadedGeneral) -> Result<GeneralWorld, SimError> {
    match lg.hopper_scene()? {
        Some(ls) => hopper_world(lg, &ls),
        None => {
            let gw = super::build::build_parts(lg)?;
            super::lock::check_sides(lg, &gw)?;
            Ok(gw)
        }
    }
}

fn part_of(b: &Part, w: &SimWorld, k: usize) -> PartBody {
    let s = &w.bodies[k];
    PartBody {
        name: b.name.clone(),
        kind: PartKind::Dynamic,
        handle: s.handle,
        mesh: s.mesh.clone(),
        facets: FacetMesh::from_trimesh(&s.mesh),
        mass: MassProperties::given(s.mass_kg, s.local_com_m, s.inertia_kg_m2),
        sand: Some(k),
        trajectory: None,
    }
}

/// The general world of a hopper scene lowered by [`hopper_scene`]: the hopper's world, named
/// by the general scene's parts (in its order) and joint (position 0 at the start, `rest` at
/// natural length).
pub fn hopper_world(lg: &LoadedGeneral, ls: &LoadedScene) -> Result<GeneralWorld, SimError> {
    let (world, _notes) = world::build(ls)?;
    let j = &lg.scene.joint[0];
    let stepper_first = lg.scene.body[0].name == j.parent;
    let parts = if stepper_first {
        vec![
            part_of(&lg.scene.body[0], &world, 0),
            part_of(&lg.scene.body[1], &world, 1),
        ]
    } else {
        vec![
            part_of(&lg.scene.body[0], &world, 1),
            part_of(&lg.scene.body[1], &world, 0),
        ]
    };
    let (parent, child) = if stepper_first { (0, 1) } else { (1, 0) };
    let Some(spring) = world.spring.as_ref() else {
        return Err(SceneError::SceneValue {
            path: lg.path.clone(),
            key: format!("joint.{}", j.name),
            value: "-".into(),
            allowed: "a spring".into(),
        }
        .into());
    };
    let h = ls.scene.hopper.as_ref();
    let start = h.map_or(0.0, |h| h.natural_length_m - h.precompression_m);
    let rot = DQuat::from_rotation_arc(DVec3::X, DVec3::Z);
    let joints = vec![PartJoint {
        name: j.name.clone(),
        kind: JointKind::Prismatic,
        parent: Some(parent),
        child,
        handle: spring.handle,
        frame1: Pose::from_parts(DVec3::new(0.0, 0.0, start), rot),
        frame2: Pose::from_parts(DVec3::ZERO, rot),
        spring: Some([j.stiffness, j.damping, j.rest]),
        drive: None,
        // The hopper's own lock ([`crate::run::lock`]).
        lock: false,
        rearm: None,
    }];
    Ok(GeneralWorld {
        world,
        parts,
        joints,
    })
}
