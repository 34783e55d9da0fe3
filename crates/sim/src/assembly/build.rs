//! A general scene built into a rapier world: each `[[body]]` a rapier body with its mesh and
//! mass properties, each `[[joint]]` an impulse joint (its spring-damper a `ForceBased`
//! position motor on the free axis, implicit), each position or velocity `[[drive]]` a second
//! joint between the same bodies with the same frames and only a motor on the axis (as the
//! traverse's re-arm drive), each body with `sand = true` in the coupling's list with its own
//! sand joint.

use super::files::{Series, read_series};
use crate::SimError;
use crate::inputs::PhysicsInputs;
use crate::world::{Role, SAND_AXES, SAND_MOTOR_DAMPING, SimBody, SimWorld, a3, v3};
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::FacetMesh;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_scene::SceneError;
use sandhopper_scene::mesh_io::{self, MassProperties, MeshImportOptions};
use sandhopper_scene::scene::assembly::{
    DriveMode, JointKind, LoadedGeneral, LockedAxes, Part, PartKind, PartShape,
};
use sandhopper_scene::scene::rearm::Rearm;
use sandhopper_scene::scene::{LawName, WORLD, inertia_tensor};
use sandhopper_scene::shapes::{capsule_mesh, sphere_mesh, stepper_shape_mesh};

/// Natural frequency of the joints' constraint regularisation, Hz. Rapier softens a locked
/// axis as a critically damped spring of this frequency; its compliance `cfm ~ 1 / (2 pi f
/// dt)^2` dissipates energy at a rate that grows as the step shrinks (rapier's default 1e6 Hz:
/// a pendulum lost 4e-8 of its energy per swing at any step below 1e-4 s). 1e9 Hz leaves the
/// joint rigid to round-off at every step the solver keys allow.
pub const JOINT_NATURAL_FREQUENCY_HZ: f64 = 1e9;

/// Cells along each edge of a box's faces (two triangles each). The sand law is evaluated at
/// each facet's submerged centroid: a face of two triangles breaks the box's mirror symmetry
/// under rotation (its diagonal), 4 x 4 cells keep it to a few per cent of a face.
pub const BOX_CELLS: usize = 4;

/// One body of the general world.
#[derive(Debug)]
pub struct PartBody {
    pub name: String,
    pub kind: PartKind,
    pub handle: RigidBodyHandle,
    /// Surface mesh in the body frame, m.
    pub mesh: TriMesh,
    pub facets: FacetMesh,
    pub mass: MassProperties,
    /// Its index in the coupling's list ([`SimWorld::bodies`]) when the sand acts on it.
    pub sand: Option<usize>,
    /// A kinematic body's trajectory.
    pub trajectory: Option<Series<7>>,
}

/// What a joint leaves free, as rapier's axis.
fn free_axis(kind: JointKind) -> Option<JointAxis> {
    match kind {
        JointKind::Revolute => Some(JointAxis::AngX),
        JointKind::Prismatic => Some(JointAxis::LinX),
        JointKind::Fixed | JointKind::Spherical => None,
    }
}

/// A drive's target: a constant or a series.
#[derive(Debug, Clone)]
pub enum Target {
    Constant(f64),
    Series(Series<1>),
}

impl Target {
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            Target::Constant(v) => *v,
            Target::Series(s) => s.at(t_s)[0],
        }
    }
}

/// A drive on a joint's axis.
#[derive(Debug)]
pub struct PartDrive {
    pub mode: DriveMode,
    pub target: Target,
    pub stiffness: f64,
    pub damping: f64,
    pub max_force: Option<f64>,
    /// The motor joint (position and velocity drives).
    pub handle: Option<ImpulseJointHandle>,
}

/// One joint of the general world.
#[derive(Debug)]
pub struct PartJoint {
    pub name: String,
    pub kind: JointKind,
    /// Indices into [`GeneralWorld::parts`] (`None`: the world).
    pub parent: Option<usize>,
    pub child: usize,
    pub handle: ImpulseJointHandle,
    /// The joint frame in each body's frame (x along the axis).
    pub frame1: Pose,
    pub frame2: Pose,
    /// Its spring: stiffness, damping, rest.
    pub spring: Option<[f64; 3]>,
    pub drive: Option<PartDrive>,
    /// The spring lock at `rest` (`lock_at_rest`, [`super::lock`]).
    pub lock: bool,
    /// Its re-arm drive (`[[rearm]]`, [`super::rearm`]).
    pub rearm: Option<Rearm>,
}

/// The general world: the rapier world and the coupling's bodies ([`SimWorld`]), and the
/// scene's names for everything in it.
#[derive(Debug)]
pub struct GeneralWorld {
    pub world: SimWorld,
    pub parts: Vec<PartBody>,
    pub joints: Vec<PartJoint>,
}

fn value_err(lg: &LoadedGeneral, key: String, value: String, allowed: String) -> SimError {
    SimError::from(SceneError::SceneValue {
        path: lg.path.clone(),
        key,
        value,
        allowed,
    })
}

/// The rotation of `rotation_deg = [roll, pitch, yaw]`: about world `x`, then `y`, then `z`.
pub fn rotation_of(deg: [f64; 3]) -> DQuat {
    let [r, p, y] = deg.map(f64::to_radians);
    DQuat::from_rotation_z(y) * DQuat::from_rotation_y(p) * DQuat::from_rotation_x(r)
}

/// A body's mesh in its own frame.
fn part_mesh(lg: &LoadedGeneral, b: &Part) -> Result<TriMesh, SimError> {
    let key = |k: &str| format!("body.{}.{k}", b.name);
    // A `[robot]`'s link: its collision geometries, merged in the link frame when loaded.
    if let Some(m) = lg.robot.as_ref().and_then(|r| r.meshes.get(&b.name)) {
        return Ok(m.clone());
    }
    Ok(match b.shape {
        PartShape::Box => TriMesh::subdivided_box(b.size_m, [BOX_CELLS; 3])
            .map_err(|e| value_err(lg, key("size_m"), format!("{:?}", b.size_m), e.to_string()))?,
        PartShape::Sphere => sphere_mesh(b.geometry.radius_m, b.geometry.segments),
        PartShape::Capsule => capsule_mesh(
            b.geometry.radius_m,
            b.geometry.length_m,
            b.geometry.segments,
        ),
        PartShape::Mesh => {
            let rel = b.mesh_file.clone().unwrap_or_default();
            let path = lg.base_dir().join(&rel);
            mesh_io::load_mesh(
                &path,
                &MeshImportOptions {
                    scale: b.geometry.mesh_scale,
                    fix_winding: true,
                    require_closed: b.center_of_mass_m.is_none(),
                },
            )
            .map_err(|source| SceneError::Mesh {
                scene: lg.path.clone(),
                source: Box::new(source),
            })?
            .mesh
        }
        _ => {
            let s = b
                .library_stepper()
                .transpose()
                .map_err(|why| value_err(lg, key("shape"), format!("{:?}", b.shape), why))?;
            let built = s
                .as_ref()
                .map(stepper_shape_mesh)
                .transpose()
                .map_err(|e| {
                    value_err(
                        lg,
                        key(e.key.trim_start_matches("stepper.")),
                        e.value,
                        e.allowed,
                    )
                })?;
            built.flatten().ok_or_else(|| {
                value_err(
                    lg,
                    key("shape"),
                    format!("{:?}", b.shape),
                    "a generated shape".into(),
                )
            })?
        }
    })
}

/// Mass properties rapier can integrate: finite, with finite inverses of the mass and of the
/// principal moments.
fn usable(mp: &MassProperties) -> bool {
    let i = mp.inertia_about_com_kg_m2;
    let finite = (1.0 / mp.mass_kg).is_finite()
        && mp.mass_kg.is_finite()
        && mp.mass_kg > 0.0
        && mp.center_of_mass_m.iter().all(|c| c.is_finite())
        && i.iter().flatten().all(|c| c.is_finite());
    finite && (0..3).all(|k| i[k][k] > 0.0 && (1.0 / i[k][k]).is_finite())
}

/// A body's mass properties: given, or from its volume at its mass or density.
fn part_mass(lg: &LoadedGeneral, b: &Part, mesh: &TriMesh) -> Result<MassProperties, SimError> {
    let key = |k: &str| format!("body.{}.{k}", b.name);
    let from_volume = match (b.mass_kg, b.density_kg_per_m3) {
        (_, Some(d)) => mesh_io::mass_properties(mesh, d),
        (Some(m), None) => mesh_io::mass_properties_for_mass(mesh, m),
        // Fixed and kinematic bodies need no mass: water's density stands in.
        (None, None) => mesh_io::mass_properties(mesh, 1000.0),
    };
    if let (Some(c), Some(i)) = (b.center_of_mass_m, &b.inertia_kg_m2) {
        let t = inertia_tensor(i)
            .map_err(|why| value_err(lg, key("inertia_kg_m2"), format!("{i:?}"), why))?;
        let m = match (b.mass_kg, &from_volume) {
            (Some(m), _) => m,
            (None, Ok(mp)) => mp.mass_kg,
            (None, Err(e)) => {
                return Err(value_err(
                    lg,
                    key("mass_kg"),
                    "(missing)".into(),
                    format!("a mass with the given inertia: {e}"),
                ));
            }
        };
        let mp = MassProperties::given(m, c, t);
        if !usable(&mp) {
            return Err(value_err(
                lg,
                key("inertia_kg_m2"),
                format!("{i:?} (mass {m:e} kg)"),
                "a mass and inertia whose inverses are finite (rapier integrates with them)".into(),
            ));
        }
        return Ok(mp);
    }
    let mp = from_volume.map_err(|e| {
        value_err(
            lg,
            key("shape"),
            format!("{:?}", b.shape),
            format!("a closed shape with finite, positive mass properties: {e}"),
        )
    })?;
    if !usable(&mp) {
        return Err(value_err(
            lg,
            key("mass_kg"),
            format!("{:e} kg", mp.mass_kg),
            "a mass and shape whose inertia is finite and > 0".into(),
        ));
    }
    Ok(mp)
}

/// The sand joint of a body: ground to body, a velocity motor (cap 0 until the coupling sets
/// it) on each of its six world axes.
fn sand_joint(
    phys: &mut PhysicsWorld,
    ground: RigidBodyHandle,
    b: RigidBodyHandle,
) -> ImpulseJointHandle {
    let mut j = GenericJointBuilder::new(JointAxesMask::empty()).contacts_enabled(false);
    for axis in SAND_AXES {
        j = j
            .motor_model(axis, MotorModel::ForceBased)
            .motor_velocity(axis, 0.0, SAND_MOTOR_DAMPING)
            .motor_max_force(axis, 0.0);
    }
    phys.impulse_joints.insert(ground, b, j.build(), true)
}

/// Rapier's locked axes of a body's `locked_axes`.
pub fn locked_axes(l: LockedAxes) -> rapier3d_f64::prelude::LockedAxes {
    use rapier3d_f64::prelude::LockedAxes as R;
    let xy = R::TRANSLATION_LOCKED_X | R::TRANSLATION_LOCKED_Y;
    match l {
        LockedAxes::None => R::empty(),
        LockedAxes::Rotation => R::ROTATION_LOCKED,
        LockedAxes::TranslationXy => xy,
        LockedAxes::TranslationXyRotation => xy | R::ROTATION_LOCKED,
    }
}

/// Build the general world of a scene without a hopper mechanism (every scene goes through
/// [`super::hopper::build_general`], which builds a hopper mechanism's world instead).
pub fn build_parts(lg: &LoadedGeneral) -> Result<GeneralWorld, SimError> {
    let sc = &lg.scene;
    let common = lg.common()?;
    let inputs = PhysicsInputs::resolve(&common)?;
    let any_sand = sc.body.iter().any(|b| b.sand && b.kind != PartKind::Fixed);
    if any_sand && sc.medium.law.needs_plate() {
        return Err(value_err(
            lg,
            "medium.law".into(),
            format!("\"{}\"", sc.medium.law.name()),
            format!(
                "a per-facet law ({}) in a general scene: `{}` is the hopper's flat plate's",
                LawName::per_facet_names_text(),
                sc.medium.law.name()
            ),
        ));
    }
    let mut phys = PhysicsWorld::new();
    phys.gravity = DVec3::new(0.0, 0.0, -inputs.gravity_m_per_s2);
    phys.integration_parameters.dt = inputs.steps.contact_s;
    phys.integration_parameters.num_solver_iterations = sc.solver.iterations;
    phys.integration_parameters.num_internal_pgs_iterations = sc.solver.joint_sweeps;
    phys.integration_parameters
        .num_internal_stabilization_iterations = sc.solver.stabilization_sweeps;
    let ground = phys.bodies.insert(RigidBodyBuilder::fixed().build());
    let mut parts = Vec::with_capacity(sc.body.len());
    let mut sand_bodies = Vec::new();
    let mut placed = Vec::with_capacity(sc.body.len());
    for b in &sc.body {
        let mut mesh = part_mesh(lg, b)?;
        if b.slope_deg != 90.0 {
            // As the stepper's `slope_deg`: the shape turned about its `y` by the attack angle.
            let r = DQuat::from_rotation_y((90.0 - b.slope_deg).to_radians());
            for p in &mut mesh.vertices {
                *p = a3(r * v3(*p));
            }
        }
        let mass = part_mass(lg, b, &mesh)?;
        let trajectory = match &b.trajectory_file {
            Some(f) => Some(read_series::<7>(
                &lg.path,
                &format!("body.{}.trajectory_file", b.name),
                &lg.base_dir().join(f),
            )?),
            None => None,
        };
        let rot = rotation_of(b.rotation_deg);
        let mut pose = Pose::from_parts(v3(b.position_m), rot);
        if let Some(tr) = &trajectory {
            let (p, q) = super::files::pose_at(tr, 0.0);
            pose = Pose::from_parts(p, q);
        }
        placed.push((mesh, mass, trajectory, pose));
    }
    let shifts = super::place::sinkage_shifts(lg, &inputs.terrain, &placed)?;
    for ((b, (mesh, mass, trajectory, mut pose)), dz) in sc.body.iter().zip(placed).zip(&shifts) {
        pose.translation.z += dz;
        let builder = match (b.kind, &trajectory) {
            (PartKind::Fixed, _) => RigidBodyBuilder::fixed(),
            (PartKind::Kinematic, Some(_)) => RigidBodyBuilder::kinematic_position_based(),
            (PartKind::Kinematic, None) => RigidBodyBuilder::kinematic_velocity_based(),
            (PartKind::Dynamic, _) => RigidBodyBuilder::dynamic(),
        };
        // The velocity of the origin given; rapier's is that of the centre of mass.
        let com_world = pose.rotation * v3(mass.center_of_mass_m);
        let omega = v3(b.angular_velocity_rad_per_s);
        let v_com = v3(b.velocity_m_per_s) + omega.cross(com_world);
        let mut builder = builder
            .pose(pose)
            .locked_axes(locked_axes(b.locked_axes))
            .can_sleep(false)
            .additional_mass_properties(crate::mass::rapier_mass_properties(&mass));
        if b.kind != PartKind::Fixed && trajectory.is_none() {
            builder = builder.linvel(v_com).angvel(omega);
        }
        let handle = phys.bodies.insert(builder.build());
        let facets = FacetMesh::from_trimesh(&mesh);
        let sand = (b.sand && b.kind != PartKind::Fixed).then(|| {
            let kinematic = b.kind == PartKind::Kinematic;
            let sand_joint = (!kinematic).then(|| sand_joint(&mut phys, ground, handle));
            sand_bodies.push(SimBody {
                role: Role::Body,
                handle,
                mesh: mesh.clone(),
                facets: facets.clone(),
                mass_kg: mass.mass_kg,
                local_com_m: mass.center_of_mass_m,
                inertia_kg_m2: mass.inertia_about_com_kg_m2,
                kinematic,
                sand_joint,
            });
            sand_bodies.len() - 1
        });
        parts.push(PartBody {
            name: b.name.clone(),
            kind: b.kind,
            handle,
            mesh,
            facets,
            mass,
            sand,
            trajectory,
        });
    }
    let index = |name: &str| -> Option<usize> {
        (name != WORLD)
            .then(|| sc.body.iter().position(|b| b.name == name))
            .flatten()
    };
    let mut joints = Vec::with_capacity(sc.joint.len());
    for j in &sc.joint {
        let key = |k: &str| format!("joint.{}.{k}", j.name);
        let parent = index(&j.parent);
        let child = index(&j.child).ok_or_else(|| {
            value_err(
                lg,
                key("child"),
                format!("{:?}", j.child),
                "the name of a body".into(),
            )
        })?;
        // Scaled by its largest component first: any finite, non-zero axis normalises.
        let scale = j.axis.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let axis = (v3(j.axis) / scale).normalize();
        let anchor = v3(j.anchor_m) + DVec3::new(0.0, 0.0, shifts[child]);
        let world_frame = Pose::from_parts(anchor, DQuat::from_rotation_arc(DVec3::X, axis));
        let body_pose = |i: Option<usize>| -> Pose {
            i.and_then(|i| phys.bodies.get(parts[i].handle))
                .map(|rb| *rb.position())
                .unwrap_or(Pose::IDENTITY)
        };
        let (h1, h2) = (
            parent.map_or(ground, |i| parts[i].handle),
            parts[child].handle,
        );
        let frame1 = body_pose(parent).inverse() * world_frame;
        let frame2 = body_pose(Some(child)).inverse() * world_frame;
        let locked = match j.kind {
            JointKind::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
            JointKind::Revolute => JointAxesMask::LOCKED_REVOLUTE_AXES,
            JointKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
            JointKind::Spherical => JointAxesMask::LOCKED_SPHERICAL_AXES,
        };
        let mut builder = GenericJointBuilder::new(locked)
            .local_frame1(frame1)
            .local_frame2(frame2)
            .softness(SpringCoefficients::new(JOINT_NATURAL_FREQUENCY_HZ, 1.0))
            .contacts_enabled(false);
        let axis_free = free_axis(j.kind);
        let mut spring = None;
        if let Some(ax) = axis_free {
            if let Some(l) = j.limits {
                builder = builder.limits(ax, l);
            }
            if j.stiffness > 0.0 || j.damping > 0.0 {
                builder = builder
                    .motor_model(ax, MotorModel::ForceBased)
                    .motor_position(ax, j.rest, j.stiffness, j.damping);
                spring = Some([j.stiffness, j.damping, j.rest]);
            }
        }
        let handle = phys.impulse_joints.insert(h1, h2, builder.build(), true);
        let mut drive = None;
        if let (Some(d), Some(ax)) = (sc.drive.iter().find(|d| d.joint == j.name), axis_free) {
            let target = match (&d.target, &d.target_file) {
                (Some(v), _) => Target::Constant(*v),
                (None, Some(f)) => Target::Series(read_series::<1>(
                    &lg.path,
                    &format!("drive.{}.target_file", j.name),
                    &lg.base_dir().join(f),
                )?),
                (None, None) => Target::Constant(0.0),
            };
            let t0 = target.at(0.0);
            let motor = match d.mode {
                DriveMode::Torque => None,
                DriveMode::Position => Some(
                    GenericJointBuilder::new(JointAxesMask::empty())
                        .motor_model(ax, MotorModel::ForceBased)
                        .motor_position(ax, t0, d.stiffness, d.damping),
                ),
                DriveMode::Velocity => {
                    let c = if d.damping > 0.0 {
                        d.damping
                    } else {
                        SAND_MOTOR_DAMPING
                    };
                    Some(
                        GenericJointBuilder::new(JointAxesMask::empty())
                            .motor_model(ax, MotorModel::ForceBased)
                            .motor_velocity(ax, t0, c),
                    )
                }
            };
            let handle = motor.map(|m| {
                let m = m
                    .local_frame1(frame1)
                    .local_frame2(frame2)
                    .contacts_enabled(false)
                    .motor_max_force(ax, d.max_force.unwrap_or(f64::MAX));
                phys.impulse_joints.insert(h1, h2, m.build(), true)
            });
            drive = Some(PartDrive {
                mode: d.mode,
                target,
                stiffness: d.stiffness,
                damping: d.damping,
                max_force: d.max_force,
                handle,
            });
        }
        joints.push(PartJoint {
            name: j.name.clone(),
            kind: j.kind,
            parent,
            child,
            handle,
            frame1,
            frame2,
            spring,
            drive,
            lock: j.lock_at_rest,
            rearm: sc.rearm.iter().find(|r| r.joint == j.name).cloned(),
        });
    }
    // A heightfield must hold every sand body at its start.
    if inputs.terrain.extent_m.is_some() {
        for (p, b) in parts.iter().zip(&sc.body) {
            let Some(k) = p.sand else { continue };
            let Some(rb) = phys.bodies.get(p.handle) else {
                continue;
            };
            if !crate::world::inside_extent(rb, &sand_bodies[k], &inputs.terrain) {
                return Err(value_err(
                    lg,
                    format!("body.{}.position_m", b.name),
                    format!("{:?}", b.position_m),
                    "a start inside the heightfield's extent (terrain.heightfield_file)".into(),
                ));
            }
        }
    }
    let _ = a3;
    Ok(GeneralWorld {
        world: SimWorld {
            phys,
            ground,
            bodies: sand_bodies,
            spring: None,
            inputs,
        },
        parts,
        joints,
    })
}
