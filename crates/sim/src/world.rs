//! Building the rapier world from a scene.
//!
//! | body | rapier type | frame |
//! |---|---|---|
//! | ground | fixed | world; anchor of the sand joints |
//! | stepper | dynamic (kinematic with `[motion]`) | hopper frame `H`: `z` along the hopper axis, the plate tilted by the slope inside it |
//! | body | dynamic | `H`, origin at its centre of mass, `(0, 0, L - d)` above the stepper's origin |
//!
//! `world_from_H = Rz(yaw) * Rz(azimuth) * Ry(tilt) * Rz(-azimuth)`, then translated so that the
//! stepper's lowest vertex is `initial_sinkage_m` below the surface (on a hillside or a
//! heightfield: its deepest vertex, vertically below the local surface). A heightfield must hold
//! both bodies at the start (else the scene is refused).
//!
//! The spring is a prismatic joint (body 1 = stepper, anchor `(0, 0, L)`; body 2 = body, anchor
//! its centre of mass) whose position motor in `MotorModel::ForceBased` with
//! `motor_position(0, ks, cs)` is an implicit spring-damper; its coordinate `x` is the spring
//! deflection (`x < 0` compressed, `x = -d` at t = 0). At natural length the run's lock stage
//! ([`crate::run::lock`]) removes the relative velocity by a momentum-conserving impulse, then the
//! motor is removed and the limits `[x, x]` lock it. The vertical guide locks the horizontal
//! translations and all rotations of both bodies (exact, inside rapier's mass matrix).

use crate::SimError;
use rapier3d_f64::glamx::{DMat3, DQuat, DVec3};
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::FacetMesh;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_scene::SceneError;
use sandhopper_scene::mesh_io::{self, MeshImportOptions};
use sandhopper_scene::scene::{
    Guide, LawName, LoadedScene, OpenSurface, Shape, stepper_mass_from_scene,
};
use sandhopper_scene::shapes::stepper_shape_mesh;

use crate::inputs::PhysicsInputs;
pub use crate::inputs::hopper_rotation;

/// Damping of the sand joint's velocity motors, N s/m (and N m s/rad): large enough that the
/// motor is a hard velocity constraint up to its force cap.
pub const SAND_MOTOR_DAMPING: f64 = 1e12;

/// The six axes of a sand joint, in the order of the hook's wrench components (linear x, y, z
/// at the centre of mass, then angular x, y, z; world-aligned).
pub const SAND_AXES: [JointAxis; 6] = [
    JointAxis::LinX,
    JointAxis::LinY,
    JointAxis::LinZ,
    JointAxis::AngX,
    JointAxis::AngY,
    JointAxis::AngZ,
];

/// Role of a body in a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Stepper,
    Body,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Stepper => "stepper",
            Role::Body => "body",
        }
    }
}

/// A body of the scene with its geometry and inertia.
#[derive(Debug)]
pub struct SimBody {
    pub role: Role,
    pub handle: RigidBodyHandle,
    /// Surface mesh in the rapier body frame, m.
    pub mesh: TriMesh,
    pub facets: FacetMesh,
    pub mass_kg: f64,
    /// Centre of mass in the body frame, m.
    pub local_com_m: [f64; 3],
    /// Inertia about the centre of mass in body axes, kg m^2.
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Moved at a prescribed velocity (not by forces).
    pub kinematic: bool,
    /// Ground-to-body joint whose velocity motors carry the resistive sand force.
    pub sand_joint: Option<ImpulseJointHandle>,
}

/// The spring mechanism.
#[derive(Debug, Clone)]
pub struct Spring {
    pub handle: ImpulseJointHandle,
    pub stiffness_n_per_m: f64,
    pub damping_n_s_per_m: f64,
    pub lock_at_natural_length: bool,
    pub locked: bool,
    /// The motor's target deflection, m: 0 (natural length) unless a drive moved it
    /// ([`crate::run::drive`]).
    pub target_m: f64,
    /// Axis of the hopper in the stepper frame.
    pub axis_local: [f64; 3],
    pub anchor_on_stepper_m: [f64; 3],
}

/// Everything rapier and the hook need.
pub struct SimWorld {
    pub phys: PhysicsWorld,
    pub ground: RigidBodyHandle,
    /// Stepper first, then the body if there is one.
    pub bodies: Vec<SimBody>,
    pub spring: Option<Spring>,
    /// The scene's physics, resolved once (angles in radians, the law built).
    pub inputs: PhysicsInputs,
}

impl SimWorld {
    /// Fastest linear speed of the dynamic bodies, m/s (0 without any).
    pub fn top_speed_m_per_s(&self) -> f64 {
        self.bodies
            .iter()
            .filter(|b| !b.kinematic)
            .filter_map(|b| self.phys.bodies.get(b.handle))
            .map(|rb| rb.linvel().length())
            .fold(0.0, f64::max)
    }
}

impl std::fmt::Debug for SimWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimWorld")
            .field("bodies", &self.bodies)
            .field("spring", &self.spring)
            .field("inputs", &self.inputs)
            .finish_non_exhaustive()
    }
}

pub(crate) fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::new(a[0], a[1], a[2])
}
pub(crate) fn a3(v: DVec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// World centre of mass from the pose (rapier refreshes its cached value only inside a step).
pub fn com_of(rb: &RigidBody) -> DVec3 {
    rb.position() * rb.local_center_of_mass()
}

/// The stepper mesh in the hopper frame, its import notes, and its mass properties in that
/// frame when the scene gives them (`stepper.center_of_mass_m`, `stepper.inertia_kg_m2`).
#[allow(clippy::type_complexity)]
fn stepper_mesh(
    ls: &LoadedScene,
    attack_rad: f64,
) -> Result<(TriMesh, Vec<String>, Option<mesh_io::MassProperties>), SimError> {
    let (mut mesh, notes, given) = stepper_own_mesh(ls)?;
    // Tilt the stepper: a slope below 90 deg turns it about y.
    let r = DQuat::from_rotation_y(attack_rad);
    for p in &mut mesh.vertices {
        *p = a3(r * v3(*p));
    }
    Ok((mesh, notes, given.map(|g| g.rotated(rows(r)))))
}

/// The stepper mesh in its own frame (a generated shape, or the mesh file scaled, oriented
/// and, with `stepper.open_surface = "thin-shell"`, thickened), before `slope_deg` turns it;
/// its import notes; and the mass properties the scene gives, in that frame. `sandhopper mesh`
/// writes this mesh.
#[allow(clippy::type_complexity)]
pub fn stepper_own_mesh(
    ls: &LoadedScene,
) -> Result<(TriMesh, Vec<String>, Option<mesh_io::MassProperties>), SimError> {
    let s = &ls.scene.stepper;
    if s.shape != Shape::Mesh {
        let mesh = stepper_shape_mesh(s)
            .map_err(|e| SceneError::SceneValue {
                path: ls.path.clone(),
                key: e.key,
                value: e.value,
                allowed: e.allowed,
            })?
            .ok_or_else(|| SceneError::SceneValue {
                path: ls.path.clone(),
                key: "stepper.shape".into(),
                value: format!("{:?}", s.shape),
                allowed: "a generated shape".into(),
            })?;
        let (given, note) = stepper_mass_from_scene(ls, None)?;
        return Ok((mesh, note.into_iter().collect(), given));
    }
    let rel = s.mesh_file.clone().unwrap_or_default();
    let path = ls.base_dir().join(&rel);
    let mesh_err = |source: mesh_io::MeshError| SceneError::Mesh {
        scene: ls.path.clone(),
        source: Box::new(source),
    };
    let mut imported = mesh_io::load_mesh(
        &path,
        &MeshImportOptions {
            scale: s.geometry.mesh_scale,
            fix_winding: true,
            require_closed: false,
        },
    )
    .map_err(mesh_err)?;
    let mut shell_note = None;
    if s.open_surface == OpenSurface::ThinShell {
        match &imported.enclosure {
            mesh_io::Enclosure::NoSolid { reason } => {
                let t = s.shell_thickness_m;
                let shell = mesh_io::thin_shell(&imported.mesh, t).map_err(|why| {
                    SceneError::SceneValue {
                        path: ls.path.clone(),
                        key: "stepper.open_surface".into(),
                        value: format!("\"thin-shell\" (mesh {rel:?}: {reason})"),
                        allowed: format!("\"as-is\" for this mesh: a thin shell needs {why}"),
                    }
                })?;
                let volume_m3 = mesh_io::mass_properties_for_mass(&shell, 1.0)
                    .map_err(mesh_err)?
                    .volume_m3;
                shell_note = Some(format!(
                    "the open surface ({reason}) is thickened into a closed two-sided shell {t:?} m thick: {} facets, volume {volume_m3:e} m^3 (stepper.open_surface = \"thin-shell\")",
                    shell.triangles.len()
                ));
                imported.facet_count = shell.triangles.len();
                imported.vertex_count = shell.vertices.len();
                imported.bounding_box_m = shell.bounding_box();
                imported.mesh = shell;
                imported.enclosure = mesh_io::Enclosure::Solid { volume_m3 };
            }
            mesh_io::Enclosure::Solid { .. } => {
                shell_note = Some(
                    "the mesh bounds a solid: stepper.open_surface = \"thin-shell\" leaves it as it is".into(),
                );
            }
        }
    }
    let (given, note) = stepper_mass_from_scene(ls, Some((&path, &imported)))?;
    let mut notes = imported.notes.clone();
    notes.extend(imported.warnings.iter().map(|w| format!("warning: {w}")));
    notes.extend(shell_note);
    notes.extend(note);
    Ok((imported.mesh, notes, given))
}

/// The plate's sizes and mass, for messages.
fn plate_value(ls: &LoadedScene) -> String {
    let s = &ls.scene.stepper;
    if s.shape != Shape::Plate {
        return format!(
            "a generated {:?} (stepper.shape) from the stepper's keys, stepper.mass_kg = {:?} kg",
            s.shape, s.mass_kg
        );
    }
    format!(
        "a plate {:?} x {:?} x {:?} m (width x height x thickness), stepper.mass_kg = {:?} kg",
        s.geometry.width_m, s.geometry.height_m, s.geometry.thickness_m, s.mass_kg
    )
}

/// A rotation as a row-major matrix.
fn rows(r: DQuat) -> [[f64; 3]; 3] {
    let m = DMat3::from_quat(r);
    [0, 1, 2].map(|i| [m.x_axis[i], m.y_axis[i], m.z_axis[i]])
}

/// Build the world. Returns it with the import notes of the mesh (if any).
pub fn build(ls: &LoadedScene) -> Result<(SimWorld, Vec<String>), SimError> {
    let sc = &ls.scene;
    let inputs = PhysicsInputs::resolve(ls)?;
    let bad = |key: &str, value: String, allowed: &str| {
        SimError::from(SceneError::SceneValue {
            path: ls.path.clone(),
            key: key.into(),
            value,
            allowed: allowed.into(),
        })
    };
    let law = sc.medium.law;
    if law.needs_plate() && sc.stepper.shape != Shape::Plate {
        return Err(bad(
            "medium.law",
            format!("\"{}\"", law.name()),
            &format!(
                "{} for a mesh stepper: `{}` is defined for a flat plate (stepper.shape = \"plate\")",
                LawName::per_facet_names_text(),
                law.name()
            ),
        ));
    }
    if !law.is_resistive() && sc.medium.recoverable_fraction > 0.0 {
        let resistive: Vec<String> = LawName::all()
            .filter(|k| k.is_resistive())
            .map(|k| format!("`{}`", k.name()))
            .collect();
        return Err(bad(
            "medium.recoverable_fraction",
            sc.medium.recoverable_fraction.to_string(),
            &format!(
                "0 with `medium.law = \"{}\"` (an elastic law; the recoverable fraction is an option of the resistive laws {})",
                law.name(),
                resistive.join(", ")
            ),
        ));
    }
    let (step_mesh, notes, given_mp) = stepper_mesh(ls, inputs.slope.attack_rad)?;
    // Sizes and masses that are each valid can still overflow together (a volume of 1e400
    // m^3, an inertia of inf): refuse them here, on the keys that set them.
    let step_keys = match sc.stepper.shape {
        Shape::Mesh => (
            "stepper.mesh_scale",
            format!(
                "{:?} (mesh {:?}, stepper.mass_kg = {:?} kg)",
                sc.stepper.geometry.mesh_scale,
                sc.stepper.mesh_file.as_deref().unwrap_or_default(),
                sc.stepper.mass_kg
            ),
        ),
        _ => ("stepper", plate_value(ls)),
    };
    let from_volume = match given_mp {
        Some(mp) => Ok(mp),
        None => mesh_io::mass_properties_for_mass(&step_mesh, sc.stepper.mass_kg),
    };
    let step_mp = match from_volume {
        Ok(mp) if given_mp.is_some() => mp,
        Ok(mp) => crate::mass::finite_mass_properties(ls, mp, step_keys.0, &step_keys.1)?,
        Err(source) if sc.stepper.shape != Shape::Mesh => {
            return Err(bad(
                step_keys.0,
                step_keys.1,
                &format!("sizes and a mass with finite mass properties: {source}"),
            ));
        }
        Err(source) => {
            return Err(SceneError::Mesh {
                scene: ls.path.clone(),
                source: Box::new(source),
            }
            .into());
        }
    };
    let rot = inputs.world_from_hopper;
    // Lowest point of the stepper in world orientation, relative to its origin.
    let min_z = step_mesh
        .vertices
        .iter()
        .map(|p| (rot * v3(*p)).z)
        .fold(f64::INFINITY, f64::min);
    // The stepper's deepest vertex `initial_sinkage_m` below the surface, vertically below the
    // local surface on a hillside or heightfield (the flat bed as it always was).
    let origin_z = match inputs.terrain.flat_z() {
        Some(surface) => surface - sc.stepper.initial_sinkage_m - min_z,
        None => {
            let t = &inputs.terrain;
            let top = step_mesh
                .vertices
                .iter()
                .map(|p| {
                    let q = rot * v3(*p);
                    t.height_m(q.x, q.y) - q.z
                })
                .fold(f64::NEG_INFINITY, f64::max);
            top - sc.stepper.initial_sinkage_m
        }
    };
    let step_origin = DVec3::new(0.0, 0.0, origin_z);
    let v0 = v3(sc.stepper.initial_velocity_m_per_s);

    let mut phys = PhysicsWorld::new();
    phys.gravity = DVec3::new(0.0, 0.0, -inputs.gravity_m_per_s2);
    phys.integration_parameters.dt = inputs.steps.contact_s;
    phys.integration_parameters.num_solver_iterations = sc.solver.iterations;
    phys.integration_parameters.num_internal_pgs_iterations = sc.solver.joint_sweeps;
    phys.integration_parameters
        .num_internal_stabilization_iterations = sc.solver.stabilization_sweeps;
    let ground = phys.bodies.insert(RigidBodyBuilder::fixed().build());

    let guided = sc
        .hopper
        .as_ref()
        .is_some_and(|h| h.guide == Guide::Vertical);
    let locks = if guided {
        LockedAxes::TRANSLATION_LOCKED_X
            | LockedAxes::TRANSLATION_LOCKED_Y
            | LockedAxes::ROTATION_LOCKED
    } else {
        LockedAxes::empty()
    };
    let kinematic = inputs.motion.is_some();
    let mp = crate::mass::rapier_mass_properties;
    let step_builder = if kinematic {
        let mv = inputs
            .motion
            .as_ref()
            .map(|m| m.velocity_m_per_s)
            .unwrap_or([0.0; 3]);
        RigidBodyBuilder::kinematic_velocity_based().linvel(v3(mv))
    } else {
        RigidBodyBuilder::dynamic().linvel(v0)
    };
    let step_handle = phys.bodies.insert(
        step_builder
            .pose(Pose::from_parts(step_origin, rot))
            .additional_mass_properties(mp(&step_mp))
            .locked_axes(locks)
            .can_sleep(false)
            .build(),
    );
    let mut bodies = vec![SimBody {
        role: Role::Stepper,
        handle: step_handle,
        facets: FacetMesh::from_trimesh(&step_mesh),
        mesh: step_mesh,
        mass_kg: sc.stepper.mass_kg,
        local_com_m: step_mp.center_of_mass_m,
        inertia_kg_m2: step_mp.inertia_about_com_kg_m2,
        kinematic,
        sand_joint: None,
    }];
    let mut spring = None;
    if let (Some(h), Some(b)) = (&sc.hopper, &sc.body) {
        let body_mesh = TriMesh::subdivided_box(b.size_m, [2, 2, 1])
            .map_err(|e| bad("body.size_m", format!("{:?}", b.size_m), &e.to_string()))?;
        let body_value = format!("{:?} m (body.mass_kg = {:?} kg)", b.size_m, b.mass_kg);
        let body_mp = match mesh_io::mass_properties_for_mass(&body_mesh, b.mass_kg) {
            Ok(mp) => crate::mass::finite_mass_properties(ls, mp, "body.size_m", &body_value)?,
            Err(source) => {
                return Err(bad(
                    "body.size_m",
                    body_value,
                    &format!("sizes and a mass with finite mass properties: {source}"),
                ));
            }
        };
        let l = h.natural_length_m;
        let body_origin = step_origin + rot * DVec3::new(0.0, 0.0, l - h.precompression_m);
        let body_handle = phys.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(body_origin, rot))
                .linvel(v0)
                .additional_mass_properties(mp(&body_mp))
                .locked_axes(locks)
                .can_sleep(false)
                .build(),
        );
        bodies.push(SimBody {
            role: Role::Body,
            handle: body_handle,
            facets: FacetMesh::from_trimesh(&body_mesh),
            mesh: body_mesh,
            mass_kg: b.mass_kg,
            local_com_m: body_mp.center_of_mass_m,
            inertia_kg_m2: body_mp.inertia_about_com_kg_m2,
            kinematic: false,
            sand_joint: None,
        });
        let joint = PrismaticJointBuilder::new(DVec3::Z)
            .local_anchor1(DVec3::new(0.0, 0.0, l))
            .local_anchor2(DVec3::ZERO)
            .contacts_enabled(false)
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, h.spring_stiffness_n_per_m, h.damping_n_s_per_m)
            .build();
        let handle = phys
            .impulse_joints
            .insert(step_handle, body_handle, joint, true);
        spring = Some(Spring {
            handle,
            stiffness_n_per_m: h.spring_stiffness_n_per_m,
            damping_n_s_per_m: h.damping_n_s_per_m,
            lock_at_natural_length: h.lock_at_natural_length,
            locked: false,
            target_m: 0.0,
            axis_local: [0.0, 0.0, 1.0],
            anchor_on_stepper_m: [0.0, 0.0, l],
        });
        if h.precompression_m == 0.0 && h.lock_at_natural_length {
            lock_spring(&mut phys, spring.as_mut(), 0.0);
        }
    }
    // Sand joints carry the resistive law's force on dynamic bodies.
    if sc.medium.law.is_resistive() {
        for b in bodies.iter_mut().filter(|b| !b.kinematic) {
            let mut j = GenericJointBuilder::new(JointAxesMask::empty()).contacts_enabled(false);
            for axis in SAND_AXES {
                j = j
                    .motor_model(axis, MotorModel::ForceBased)
                    .motor_velocity(axis, 0.0, SAND_MOTOR_DAMPING)
                    .motor_max_force(axis, 0.0);
            }
            b.sand_joint = Some(
                phys.impulse_joints
                    .insert(ground, b.handle, j.build(), true),
            );
        }
    }
    // A heightfield must hold every body at its start.
    if let Some([lo, hi]) = inputs.terrain.extent_m {
        for b in &bodies {
            let Some(rb) = phys.bodies.get(b.handle) else {
                continue;
            };
            if !inside_extent(rb, b, &inputs.terrain) {
                let c = box_corners(rb, b);
                let span = |k: usize| {
                    let v = c.iter().map(|p| p[k]);
                    let (a, z) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, z), x| {
                        (a.min(x), z.max(x))
                    });
                    format!("[{a:.4}, {z:.4}]")
                };
                let carried = ls.scene.terrain.heightfield_file.is_none();
                if carried {
                    return Err(SceneError::SceneValue {
                        path: ls.path.clone(),
                        key: "terrain.footprint_half_size_m".into(),
                        value: ls.scene.terrain.footprint_half_size().to_string(),
                        allowed: format!(
                            "a square that holds the {} at its start (x in {}, y in {} m): the footprints' grid covers x, y in [{:.4}, {:.4}] m",
                            b.role.name(),
                            span(0),
                            span(1),
                            lo[0],
                            hi[0]
                        ),
                    }
                    .into());
                }
                return Err(SceneError::Terrain {
                    scene: ls.path.clone(),
                    key: "terrain.heightfield_file".into(),
                    file: sandhopper_scene::heightfield_io::heightfield_path(ls).unwrap_or_default(),
                    reason: format!(
                        "too small for the run: its extent x in [{:.4}, {:.4}], y in [{:.4}, {:.4}] m does not hold the {} at its start (x in {}, y in {} m); a larger grid, or terrain.origin_m / terrain.cell_size_m that cover the start",
                        lo[0], hi[0], lo[1], hi[1], b.role.name(), span(0), span(1)
                    ),
                }
                .into());
            }
        }
    }
    let world = SimWorld {
        phys,
        ground,
        bodies,
        spring,
        inputs,
    };
    Ok((world, notes))
}

/// Lock the spring at its current deflection `x_m` (natural length, up to one step's overshoot):
/// motor off, limits `[x_m, x_m]`. The relative velocity must already be zero (see
/// [`crate::run::lock`]), else the limit removes it over the next steps.
pub fn lock_spring(phys: &mut PhysicsWorld, spring: Option<&mut Spring>, x_m: f64) {
    if let Some(s) = spring {
        if let Some(j) = phys.impulse_joints.get_mut(s.handle, true) {
            j.data
                .set_motor(JointAxis::LinX, 0.0, 0.0, 0.0, 0.0)
                .set_motor_max_force(JointAxis::LinX, 0.0)
                .set_limits(JointAxis::LinX, [x_m, x_m]);
        }
        s.locked = true;
    }
}

/// The eight corners of a body's bounding box in the world, m.
pub fn box_corners(rb: &RigidBody, b: &SimBody) -> [[f64; 3]; 8] {
    let (lo, hi) = b.facets.bounding_box();
    let pos = rb.position();
    std::array::from_fn(|i| {
        let p = DVec3::new(
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        );
        a3(pos * p)
    })
}

/// Whether a body's bounding box is inside the terrain's horizontal extent (always, without one).
pub fn inside_extent(
    rb: &RigidBody,
    b: &SimBody,
    terrain: &sandhopper_rft::terrain::Terrain,
) -> bool {
    terrain.extent_m.is_none()
        || box_corners(rb, b)
            .iter()
            .all(|p| terrain.contains_xy(p[0], p[1]))
}
