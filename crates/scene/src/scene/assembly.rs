//! The general world: any number of bodies (`[[body]]`), joints between them or to the world
//! (`[[joint]]`) and drives on the joints (`[[drive]]`), in the sand of the scene's `[medium]`
//! and `[terrain]`.
//!
//! A general scene is a file with `[[body]]` (an array of tables; `[body]`, a single table,
//! is the hopper's body). It shares the sections `[scene]`, `[world]`, `[medium]`,
//! `[terrain]`, `[solver]`, `[stop]` and `[output]` with the hopper scenes, checked by the
//! same declarations; it has no `[stepper]`, `[hopper]` or `[motion]`, and a `[traverse]` only
//! for a hopper mechanism it names (`traverse.joint`).
//!
//! Every key of `[[body]]`, `[[joint]]` and `[[drive]]` is declared once (unit, default,
//! range, meaning), as the other sections' are: below, but for the shape's keys that
//! `[[body]]` shares with `[stepper]` ([`super::ShapeGeometry`], in `stepper.rs`).
//! `scenes/README.md` has their tables and `tests/readme_general.rs` checks them. Messages
//! name the entry: `body.foot.mass_kg`, `joint.hip.parent`, `drive.wheel.target` (a drive is
//! named by its joint). `--set` reaches them by the same names (`assembly_load.rs`).
//!
//! | file | what |
//! |---|---|
//! | `assembly.rs` | the three sections, [`GeneralScene`] |
//! | `assembly_load.rs` | reading a general scene |
//! | `builder_general.rs` | [`GeneralBuilder`](super::GeneralBuilder): a general scene in code; `--set` by entry name |
//! | `assembly_check.rs` | the checks across entries: names, joints' bodies, cycles, axes, drives |
//! | `assembly_hopper.rs` | the hopper mechanism (a `prismatic` joint with `lock_at_rest`) as the hopper's sections |
//! | `robot.rs` | `[robot]`: a URDF lowered into bodies and joints (`robot_model.rs`: its keys and what it keeps; `robot_mesh.rs`: its frames and meshes; `urdf_text.rs`: its elements and lines; `robot_attach.rs`: `[robot_link.LINK]` and `[robot_joint.JOINT]`, the scene's keys for them) |

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::declare::section;
use super::schema::{Allowed, Bounds, KeySpec, SectionSpec};
use super::{LoadedScene, Medium, Output, Scene, SceneInfo, Solver, Stop, Terrain, World};
use crate::SceneError;

/// What moves a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PartKind {
    /// Moved by forces: gravity, joints, drives, the sand.
    Dynamic,
    /// Does not move (part of the world).
    Fixed,
    /// Moves as prescribed: at its initial velocity, or along `trajectory_file`.
    Kinematic,
}

impl PartKind {
    pub const NAMES: [&'static str; 3] = ["dynamic", "fixed", "kinematic"];
}

/// A body's geometry: a box, a sphere, a capsule, a mesh file, or a shape of the stepper's
/// library ([`crate::shapes`]) from the same keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PartShape {
    Box,
    Sphere,
    Capsule,
    Mesh,
    Plate,
    Disk,
    Cylinder,
    Cone,
    Wedge,
    Shell,
    Cup,
    RibbedPlate,
    Prongs,
}

impl PartShape {
    pub const NAMES: [&'static str; 13] = [
        "box",
        "sphere",
        "capsule",
        "mesh",
        "plate",
        "disk",
        "cylinder",
        "cone",
        "wedge",
        "shell",
        "cup",
        "ribbed-plate",
        "prongs",
    ];

    /// The stepper library's shape of the same name (`None` for box, sphere, capsule, mesh).
    pub fn library(self) -> Option<super::Shape> {
        use super::Shape as S;
        Some(match self {
            PartShape::Box | PartShape::Sphere | PartShape::Capsule | PartShape::Mesh => {
                return None;
            }
            PartShape::Plate => S::Plate,
            PartShape::Disk => S::Disk,
            PartShape::Cylinder => S::Cylinder,
            PartShape::Cone => S::Cone,
            PartShape::Wedge => S::Wedge,
            PartShape::Shell => S::Shell,
            PartShape::Cup => S::Cup,
            PartShape::RibbedPlate => S::RibbedPlate,
            PartShape::Prongs => S::Prongs,
        })
    }
}

/// A joint's kind: which relative motions it leaves free.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointKind {
    /// No relative motion.
    Fixed,
    /// Rotation about `axis` through `anchor_m`.
    Revolute,
    /// Translation along `axis`.
    Prismatic,
    /// Any rotation about `anchor_m` (a ball joint; no spring, no drive).
    Spherical,
}

impl JointKind {
    pub const NAMES: [&'static str; 4] = ["fixed", "revolute", "prismatic", "spherical"];
}

/// Motions a body may not make (rapier's locked axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LockedAxes {
    /// Free in all six degrees of freedom.
    None,
    /// No rotation.
    Rotation,
    /// No translation along world `x` or `y`.
    TranslationXy,
    /// Translation along world `z` only (a vertical guide).
    TranslationXyRotation,
}

impl LockedAxes {
    pub const NAMES: [&'static str; 4] = [
        "none",
        "rotation",
        "translation-xy",
        "translation-xy-rotation",
    ];
}

/// What a drive prescribes along its joint's axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DriveMode {
    /// A servo to the target position: `stiffness (target - x) - damping v`, capped.
    Position,
    /// A servo to the target velocity: `damping (target - v)`, capped.
    Velocity,
    /// The target itself, a force or torque, equal and opposite on the two bodies.
    Torque,
}

impl DriveMode {
    pub const NAMES: [&'static str; 3] = ["position", "velocity", "torque"];
}

section! {
    /// One body of a general scene.
    pub struct Part in "body" {
        pub name: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "the body's name (unique; not `world`): joints, outputs and `--set body.NAME.key` use it",
        }
        pub kind: PartKind = (PartKind::Dynamic) {
            unit: "-",
            allowed: Allowed::Choice(&PartKind::NAMES),
            meaning: "`dynamic`: moved by gravity, joints, drives and the sand; `fixed`: does not move; `kinematic`: moves at its `velocity_m_per_s` and `angular_velocity_rad_per_s`, or along `trajectory_file`, whatever acts on it (no drive on its joints)",
        }
        pub shape: PartShape = (PartShape::Box) {
            unit: "-",
            allowed: Allowed::Choice(&PartShape::NAMES),
            meaning: "`box` (`size_m`), `sphere` (`radius_m`), `capsule` (`radius_m`, `length_m` of its straight part along `z`), `mesh` (`mesh_file`), or a shape of the stepper library from the same keys as `[stepper]`'s (README \"Stepper shapes\"); each closed, its origin at the centre of its bounding box",
        }
        pub size_m: [f64; 3] = [0.1, 0.1, 0.05] {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::POSITIVE },
            meaning: "`box`: full side lengths along the body's `x`, `y`, `z`",
        }
        pub mesh_file: Option<String> = none {
            unit: "-",
            allowed: Allowed::MeshPath,
            note: "relative to the scene file",
            meaning: "with `shape = \"mesh\"`: a closed, oriented STL or OBJ mesh, relative to the scene file",
        }
        /// A mesh file's scale, and the library shape's dimensions and facets (also a
        /// sphere's and a capsule's): the keys of [`ShapeGeometry`](super::ShapeGeometry),
        /// declared once for `[stepper]` and `[[body]]`, flat in `[[body]]`.
        #[serde(flatten)]
        pub geometry: super::ShapeGeometry = flatten
        pub mass_kg: Option<f64> = none {
            unit: "kg",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "the body's mass; a `dynamic` body needs it or `density_kg_per_m3` (not both); the centre of mass and inertia follow from its volume at uniform density unless given",
        }
        pub density_kg_per_m3: Option<f64> = none {
            unit: "kg/m^3",
            allowed: Allowed::Number(Bounds::within(1e-3, 1e5)),
            meaning: "uniform density instead of `mass_kg`",
        }
        pub center_of_mass_m: Option<[f64; 3]> = none {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::FINITE },
            note: "body frame, with inertia_kg_m2",
            meaning: "centre of mass in the body's frame (the shape's axes, origin at the centre of its bounding box), with `inertia_kg_m2`: they replace the volume's",
        }
        pub inertia_kg_m2: Option<Vec<f64>> = none {
            unit: "kg m^2",
            allowed: Allowed::Inertia,
            note: "about the centre of mass, body axes, with center_of_mass_m",
            meaning: "inertia about the centre of mass in body axes, with `center_of_mass_m`: `[Ixx, Iyy, Izz]`, `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` or nine entries row by row; a real body's (as `stepper.inertia_kg_m2`)",
        }
        pub position_m: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::within(-1e4, 1e4) },
            meaning: "where the body's origin is at t = 0 (world)",
        }
        pub rotation_deg: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "deg",
            allowed: Allowed::Numbers { len: 3, each: Bounds::within(-360.0, 360.0) },
            meaning: "`[roll, pitch, yaw]` at t = 0: turns about the world `x`, then `y`, then `z` axis (`R = Rz(yaw) Ry(pitch) Rx(roll)`)",
        }
        pub velocity_m_per_s: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "m/s",
            allowed: Allowed::Velocity,
            meaning: "velocity of the body's origin at t = 0 (a `kinematic` body keeps it)",
        }
        pub angular_velocity_rad_per_s: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "rad/s",
            allowed: Allowed::Numbers { len: 3, each: Bounds::within(-1e4, 1e4) },
            meaning: "angular velocity at t = 0 (world axes)",
        }
        pub sand: bool = true {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "the sand acts on the body (per-facet RFT of `medium.law`, `rft`, `dynamic-rft` or `rft3d`, made implicit through its own resistance joint); `false`: it passes through the sand",
        }
        pub slope_deg: f64 = 90.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(0.0, 180.0)),
            meaning: "library shapes: the shape turned inside the body's frame about its `y` axis by `90 - slope_deg` (as `stepper.slope_deg`, the seed paper's measure: 90 leaves a plate horizontal)",
        }
        pub sinkage_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(-1.0, 1.0)),
            meaning: "place the body's deepest vertex this far below the surface (vertically below the local surface on a hillside or heightfield; < 0: above it): the body, every body jointed to it and their joints' anchors are moved vertically together from `position_m` (as `stepper.initial_sinkage_m`)",
        }
        pub locked_axes: LockedAxes = (LockedAxes::None) {
            unit: "-",
            allowed: Allowed::Choice(&LockedAxes::NAMES),
            meaning: "motions the body may not make, held exactly (inside rapier's mass matrix): `none`; `rotation` (it keeps its orientation); `translation-xy` (no horizontal translation); `translation-xy-rotation` (a vertical guide: it moves along `z` only, as `hopper.guide = \"vertical\"`)",
        }
        pub trajectory_file: Option<String> = none {
            unit: "-",
            allowed: Allowed::Text,
            note: "relative to the scene file",
            meaning: "`kinematic` only: a CSV of rows `t_s, x, y, z, qx, qy, qz, qw` (the origin's position in m and the rotation as a unit quaternion, times increasing), followed linearly in position and by shortest-arc interpolation in rotation, held at the last row after its end",
        }
    }
}

section! {
    /// A joint between two bodies, or a body and the world.
    pub struct Joint in "joint" {
        pub name: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "the joint's name (unique): drives, outputs and `--set joint.NAME.key` use it",
        }
        pub kind: JointKind = required {
            unit: "-",
            allowed: Allowed::Choice(&JointKind::NAMES),
            meaning: "`fixed`, `revolute` (about `axis`), `prismatic` (along `axis`) or `spherical` (a ball joint about `anchor_m`)",
        }
        pub parent: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "a body's name, or `\"world\"` (the fixed ground)",
        }
        pub child: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "a body's name, other than the parent; the joints form a tree (no cycles)",
        }
        pub anchor_m: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::within(-1e4, 1e4) },
            meaning: "the joint's point in the world at t = 0; each body carries it from there",
        }
        pub axis: [f64; 3] = [0.0, 0.0, 1.0] {
            unit: "-",
            allowed: Allowed::Numbers { len: 3, each: Bounds::FINITE },
            meaning: "`revolute`, `prismatic`: the joint's axis in the world at t = 0 (any length but zero; normalised); positions and velocities are counted about or along it, right-handed, child relative to parent",
        }
        pub limits: Option<[f64; 2]> = none {
            unit: "m or rad",
            allowed: Allowed::Numbers { len: 2, each: Bounds::FINITE },
            meaning: "`revolute`, `prismatic`: `[lo, hi]` of the joint's position (rad or m, 0 at t = 0), `lo <= hi`; unset: free",
        }
        pub stiffness: f64 = 0.0 {
            unit: "N/m or N m/rad",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "`revolute`, `prismatic`: a spring along or about the axis towards `rest` (implicit, as the hopper's spring)",
        }
        pub damping: f64 = 0.0 {
            unit: "N s/m or N m s/rad",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "`revolute`, `prismatic`: a damper on the joint's velocity (with or without the spring)",
        }
        pub rest: f64 = 0.0 {
            unit: "m or rad",
            allowed: Allowed::Number(Bounds::FINITE),
            meaning: "the spring's rest position (0: the position at t = 0)",
        }
        pub lock_at_rest: bool = false {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "`prismatic` with a spring: the spring lock (the seed paper's mechanism) — when the joint reaches `rest` the two bodies exchange a momentum-conserving impulse that stops their relative motion along the axis and the joint is locked there; `rest` is then the precompression at the start. Between two sand bodies guided alike (`locked_axes`), the parent a library shape placed by `sinkage_m` and the child a box straight above it along `z`, the pair is the hopper mechanism and runs through the hopper's stages (step choice, flight, lock, hop tracker: README \"The hopper in the general syntax\"); on any other prismatic joint (`stop.at` = `time` or `settle`) each side of the exchange is the joint's body with the bodies welded to it by `fixed` joints (the world, or a `fixed` or `kinematic` body among them, does not move)",
        }
    }
}

section! {
    /// A drive on a joint's axis.
    pub struct Drive in "drive" {
        pub joint: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "the `revolute` or `prismatic` joint it drives (one drive per joint, none on a kinematic body's joint); `--set drive.JOINT.key` names the drive by it",
        }
        pub mode: DriveMode = required {
            unit: "-",
            allowed: Allowed::Choice(&DriveMode::NAMES),
            meaning: "`position`: force `stiffness (target - x) - damping v` (implicit); `velocity`: force `damping (target - v)` (implicit; `damping = 0`: as hard as the solver holds it), both at most `max_force`; `torque`: the target is the force (N) or torque (N m) itself, on the child and equal and opposite on the parent",
        }
        pub target: Option<f64> = none {
            unit: "m, rad, m/s, rad/s, N or N m",
            allowed: Allowed::Number(Bounds::FINITE),
            meaning: "the drive's constant target (position, velocity or force by `mode`); or `target_file`, not both",
        }
        pub target_file: Option<String> = none {
            unit: "-",
            allowed: Allowed::Text,
            note: "relative to the scene file",
            meaning: "a CSV of rows `t_s, value`, times increasing: the target, linear in between, held at the first row's value before it and the last's after",
        }
        pub stiffness: f64 = 0.0 {
            unit: "N/m or N m/rad",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "`position`: the servo's stiffness (> 0)",
        }
        pub damping: f64 = 0.0 {
            unit: "N s/m or N m s/rad",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "`position`, `velocity`: the servo's damping",
        }
        pub max_force: Option<f64> = none {
            unit: "N or N m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "the largest force (prismatic) or torque (revolute) the drive applies; unset: no limit (a `torque` drive is clipped to it)",
        }
    }
}

super::schema::view_other!(PartKind, PartShape, JointKind, DriveMode, LockedAxes);

/// The sections of the general world, for the README and `--set`.
pub const GENERAL_SECTIONS: &[SectionSpec] = &[
    Part::SPEC,
    Joint::SPEC,
    Drive::SPEC,
    super::robot_model::Robot::SPEC,
    super::locomotion::Locomotion::SPEC,
    super::rearm::Rearm::SPEC,
];

/// The declaration of a general section (`body`, `joint`, `drive`).
pub fn general_section(section: &str) -> Option<&'static SectionSpec> {
    GENERAL_SECTIONS.iter().find(|s| s.name == section)
}

/// The declaration of `section.key` of a general section.
pub fn spec_of_general(section: &str, key: &str) -> Option<&'static KeySpec> {
    general_section(section).and_then(|s| s.key(key))
}

/// The sections a general scene shares with the hopper scenes.
pub const COMMON_SECTIONS: &[&str] = &[
    "scene", "world", "medium", "terrain", "solver", "stop", "output",
];

/// A general scene (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralScene {
    #[serde(default)]
    pub scene: SceneInfo,
    #[serde(default)]
    pub world: World,
    #[serde(default)]
    pub medium: Medium,
    #[serde(default)]
    pub terrain: Terrain,
    #[serde(default)]
    pub body: Vec<Part>,
    #[serde(default)]
    pub joint: Vec<Joint>,
    #[serde(default)]
    pub drive: Vec<Drive>,
    /// Re-arm drives on joints with a spring lock.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rearm: Vec<super::rearm::Rearm>,
    /// A URDF robot: its links and joints follow the file's `[[body]]`s and `[[joint]]`s in
    /// [`LoadedGeneral::scene`] once loaded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<super::robot_model::Robot>,
    /// `[robot_link.LINK]`, `[robot_joint.JOINT]`: `[[body]]` and `[[joint]]` keys for the
    /// robot's links and joints by URDF name (`robot_attach.rs`), laid over them when loaded.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub robot_link: BTreeMap<String, toml::Table>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub robot_joint: BTreeMap<String, toml::Table>,
    /// Hop after hop of the hopper mechanism named by `traverse.joint` (`assembly_hopper.rs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub traverse: Option<super::Traverse>,
    /// A walker's base and feet, for the walking summary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub locomotion: Option<super::locomotion::Locomotion>,
    #[serde(default)]
    pub solver: Solver,
    #[serde(default)]
    pub stop: Stop,
    #[serde(default)]
    pub output: Output,
}

/// A general scene with the file it came from.
#[derive(Debug, Clone)]
pub struct LoadedGeneral {
    /// The scene, its `[robot]`'s links and joints appended to its bodies and joints.
    pub scene: GeneralScene,
    pub path: PathBuf,
    /// The `[robot]` as lowered: the links' meshes (by body name), the URDF's names, notes.
    pub robot: Option<super::robot_model::RobotModel>,
}

impl LoadedGeneral {
    /// Directory that relative paths in the scene refer to.
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }

    /// The shared sections as a hopper-less [`LoadedScene`] (its `[stepper]` the section's
    /// defaults, never built): the medium, the terrain, the steps and the sampling resolve
    /// from it exactly as for a hopper scene.
    pub fn common(&self) -> Result<LoadedScene, SceneError> {
        Ok(LoadedScene {
            scene: self.scene.common_scene(&self.path)?,
            path: self.path.clone(),
        })
    }
}

impl GeneralScene {
    /// The shared sections as a [`Scene`] with a default stepper (see [`LoadedGeneral::common`]).
    pub fn common_scene(&self, path: &Path) -> Result<Scene, SceneError> {
        let mut t = toml::Table::new();
        t.insert("mass_kg".into(), toml::Value::Float(1.0));
        let stepper = super::Stepper::deserialize(toml::Value::Table(t)).map_err(|e| {
            SceneError::SceneValue {
                path: path.to_path_buf(),
                key: "stepper".into(),
                value: "(the default)".into(),
                allowed: format!("the section's defaults: {e}"),
            }
        })?;
        Ok(Scene {
            scene: self.scene.clone(),
            world: self.world.clone(),
            medium: self.medium.clone(),
            terrain: self.terrain.clone(),
            body: None,
            stepper,
            hopper: None,
            motion: None,
            traverse: None,
            solver: self.solver.clone(),
            stop: self.stop.clone(),
            output: self.output.clone(),
        })
    }

    /// The body named `name`.
    pub fn part(&self, name: &str) -> Option<&Part> {
        self.body.iter().find(|b| b.name == name)
    }
}

/// A value a general section does not allow, named by its entry's key.
pub(super) fn value_error(path: &Path, key: &str, value: &str, allowed: &str) -> SceneError {
    SceneError::SceneValue {
        path: path.to_path_buf(),
        key: key.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}
