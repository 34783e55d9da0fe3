//! The `[robot]` section's keys and what a lowered robot keeps besides its bodies and joints
//! (the lowering is `robot.rs`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use sandhopper_rft::mesh::TriMesh;

use super::declare::section;
use super::schema::{Allowed, Bounds};

section! {
    /// A URDF robot of a general scene.
    pub struct Robot in "robot" {
        pub urdf: String = required {
            unit: "-",
            allowed: Allowed::Text,
            note: "relative to the scene file",
            meaning: "the robot's URDF file; its links become bodies, its joints joints (module docs of `robot.rs`); mesh paths in it are relative to it",
        }
        pub position_m: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::within(-1e4, 1e4) },
            meaning: "where the root link's frame is at t = 0 (world)",
        }
        pub rotation_deg: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "deg",
            allowed: Allowed::Numbers { len: 3, each: Bounds::within(-360.0, 360.0) },
            meaning: "the root link's `[roll, pitch, yaw]` at t = 0, as `body.rotation_deg` (about world `x`, then `y`, then `z`)",
        }
        pub fixed_base: bool = false {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "`true`: the root link (and every link welded to it by fixed joints) is part of the ground; `false`: the root is a free body",
        }
        pub sand_links: Option<Vec<String>> = none {
            unit: "-",
            allowed: Allowed::Text,
            note: "a list of URDF link names",
            meaning: "the links the sand acts on (URDF names); unset: every link with a `<collision>`",
        }
        pub package_dirs: Vec<String> = (Vec::new()) {
            unit: "-",
            allowed: Allowed::Text,
            note: "a list of directories, relative to the scene file",
            meaning: "where `package://PKG/...` mesh paths are looked for: `DIR/PKG/...`, or `DIR/...` when the directory is the package",
        }
        pub prefix: String = (String::new()) {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "put before every link's and joint's name (bodies `PREFIXlink`, joints and drives `PREFIXjoint`), to keep them apart from the scene's `[[body]]`s",
        }
    }
}

super::schema::view_other!(Vec<String>, Option<Vec<String>>);

/// A link as built, for `sandhopper check`.
#[derive(Debug, Clone)]
pub struct LinkInfo {
    /// The URDF name (the body is `prefix + name`).
    pub name: String,
    pub line: usize,
    pub collisions: usize,
    pub sand: bool,
    /// A fixed base or a link welded to it.
    pub fixed: bool,
}

/// A joint as built, for `sandhopper check`.
#[derive(Debug, Clone)]
pub struct JointInfo {
    pub name: String,
    pub line: usize,
    /// `revolute`, `continuous`, `prismatic` or `fixed`.
    pub urdf_type: String,
    /// The joint's `<limit effort velocity>` (0: none).
    pub effort: f64,
    pub velocity: f64,
    /// `false`: welded inside the fixed base (no joint built).
    pub built: bool,
}

/// A robot lowered into parts: what the scene crate keeps besides its bodies and joints.
#[derive(Debug, Clone)]
pub struct RobotModel {
    pub urdf: PathBuf,
    pub name: String,
    pub prefix: String,
    /// Each link body's mesh in its link frame, by body name.
    pub meshes: BTreeMap<String, TriMesh>,
    pub links: Vec<LinkInfo>,
    pub joints: Vec<JointInfo>,
    /// What was ignored or capped, one line each.
    pub notes: Vec<String>,
}
