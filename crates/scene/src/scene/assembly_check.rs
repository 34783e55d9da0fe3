//! [`GeneralScene::check`]: every entry's keys against their declarations, then the checks
//! across entries (names, the joints' bodies, cycles, axes, drives), each message naming the
//! entry (`body.foot.mass_kg`, `joint.hip.parent`, `drive.wheel.mode`).

use std::collections::HashMap;
use std::path::Path;

use super::assembly::{
    Drive, DriveMode, GeneralScene, Joint, JointKind, Part, PartKind, PartShape, value_error,
};
use super::{Stepper, StopAt};
use crate::SceneError;

/// The name the parent of a joint to the ground goes by.
pub const WORLD: &str = "world";

/// `body.mass_kg` -> `body.foot.mass_kg` in a range error of an entry's keys.
fn rename(e: SceneError, section: &str, name: &str) -> SceneError {
    match e {
        SceneError::SceneValue {
            path,
            key,
            value,
            allowed,
        } => {
            let rest = key
                .strip_prefix(section)
                .and_then(|r| r.strip_prefix('.'))
                .or_else(|| key.strip_prefix("stepper."))
                .unwrap_or(&key);
            SceneError::SceneValue {
                path,
                key: format!("{section}.{name}.{rest}"),
                value,
                allowed,
            }
        }
        other => other,
    }
}

impl Part {
    /// The entry's name in messages (`#2` for a body without one).
    fn label(&self, i: usize) -> String {
        if self.name.is_empty() {
            format!("#{}", i + 1)
        } else {
            self.name.clone()
        }
    }

    /// A body of a library shape as the `[stepper]` that generates it (its mass is the body's
    /// or 1 kg: the generator does not use it).
    pub fn library_stepper(&self) -> Option<Result<Stepper, String>> {
        let shape = self.shape.library()?;
        let mut t = toml::Table::new();
        t.insert("mass_kg".into(), self.mass_kg.unwrap_or(1.0).into());
        let shape_name = toml::Value::try_from(shape).unwrap_or_else(|_| "plate".into());
        t.insert("shape".into(), shape_name);
        use serde::Deserialize;
        let stepper =
            Stepper::deserialize(toml::Value::Table(t)).map_err(|e| e.message().to_string());
        Some(stepper.map(|s| Stepper {
            geometry: self.geometry.clone(),
            ..s
        }))
    }

    /// `mesh_given`: its mesh is in memory (a `[robot]`'s link), not in `mesh_file`.
    fn check(&self, path: &Path, i: usize, mesh_given: bool) -> Result<(), SceneError> {
        let n = self.label(i);
        self.check_keys(path).map_err(|e| rename(e, "body", &n))?;
        let key = |k: &str| format!("body.{n}.{k}");
        if self.name.is_empty() {
            return Err(value_error(
                path,
                &key("name"),
                "\"\"",
                "a name (text, not empty)",
            ));
        }
        match (self.kind, self.mass_kg, self.density_kg_per_m3) {
            (PartKind::Dynamic, None, None) => {
                return Err(value_error(
                    path,
                    &key("mass_kg"),
                    "(missing)",
                    "a mass (kg > 0), or `density_kg_per_m3`, for a dynamic body",
                ));
            }
            (_, Some(_), Some(d)) => {
                return Err(value_error(
                    path,
                    &key("density_kg_per_m3"),
                    &d.to_string(),
                    "no density together with `mass_kg` (one or the other)",
                ));
            }
            _ => {}
        }
        if self.slope_deg != 90.0 && self.shape.library().is_none() {
            return Err(value_error(
                path,
                &key("slope_deg"),
                &self.slope_deg.to_string(),
                "90 (the default) for a box, sphere, capsule or mesh: `slope_deg` turns a shape of the stepper library (`rotation_deg` turns any body)",
            ));
        }
        match (self.shape, &self.mesh_file) {
            (PartShape::Mesh, None) if !mesh_given => {
                return Err(value_error(
                    path,
                    &key("mesh_file"),
                    "(missing)",
                    "a path to an .stl or .obj file, relative to the scene, when shape = \"mesh\"",
                ));
            }
            (s, Some(f)) if s != PartShape::Mesh => {
                return Err(value_error(
                    path,
                    &key("mesh_file"),
                    &format!("{f:?}"),
                    "no mesh_file with a generated shape (set shape = \"mesh\" to use it)",
                ));
            }
            _ => {}
        }
        match (&self.center_of_mass_m, &self.inertia_kg_m2) {
            (Some(_), None) => {
                return Err(value_error(
                    path,
                    &key("inertia_kg_m2"),
                    "(missing)",
                    "the inertia about the given centre of mass (the two keys go together)",
                ));
            }
            (None, Some(_)) => {
                return Err(value_error(
                    path,
                    &key("center_of_mass_m"),
                    "(missing)",
                    "the centre of mass the given inertia is about (the two keys go together)",
                ));
            }
            (Some(_), Some(v)) => {
                super::inertia_tensor(v).map_err(|why| {
                    value_error(path, &key("inertia_kg_m2"), &format!("{v:?}"), &why)
                })?;
            }
            _ => {}
        }
        if let Some(f) = &self.trajectory_file
            && self.kind != PartKind::Kinematic
        {
            return Err(value_error(
                path,
                &key("trajectory_file"),
                &format!("{f:?}"),
                "a trajectory only for a `kind = \"kinematic\"` body",
            ));
        }
        let moving = self
            .velocity_m_per_s
            .iter()
            .chain(&self.angular_velocity_rad_per_s)
            .any(|v| *v != 0.0);
        if self.kind == PartKind::Fixed && moving {
            return Err(value_error(
                path,
                &key("velocity_m_per_s"),
                &format!("{:?}", self.velocity_m_per_s),
                "no velocity for a fixed body (`kind = \"kinematic\"` moves at it)",
            ));
        }
        if let Some(s) = self.library_stepper() {
            let s = s.map_err(|why| {
                value_error(path, &key("shape"), &format!("{:?}", self.shape), &why)
            })?;
            crate::shapes::stepper_shape_mesh(&s).map_err(|e| {
                rename(
                    SceneError::SceneValue {
                        path: path.to_path_buf(),
                        key: e.key,
                        value: e.value,
                        allowed: e.allowed,
                    },
                    "body",
                    &n,
                )
            })?;
        }
        Ok(())
    }
}

impl Joint {
    fn check(&self, path: &Path, i: usize) -> Result<(), SceneError> {
        let n = if self.name.is_empty() {
            format!("#{}", i + 1)
        } else {
            self.name.clone()
        };
        self.check_keys(path).map_err(|e| rename(e, "joint", &n))?;
        let key = |k: &str| format!("joint.{n}.{k}");
        if self.name.is_empty() {
            return Err(value_error(
                path,
                &key("name"),
                "\"\"",
                "a name (text, not empty)",
            ));
        }
        // The largest component: zero only for the zero vector (the entries are finite).
        let scale = self.axis.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        if scale == 0.0 {
            return Err(value_error(
                path,
                &key("axis"),
                &format!("{:?}", self.axis),
                "a direction of non-zero length",
            ));
        }
        let axial = matches!(self.kind, JointKind::Revolute | JointKind::Prismatic);
        if let Some([lo, hi]) = self.limits {
            if !axial {
                return Err(value_error(
                    path,
                    &key("limits"),
                    &format!("[{lo}, {hi}]"),
                    "limits only on a revolute or prismatic joint",
                ));
            }
            if lo > hi {
                return Err(value_error(
                    path,
                    &key("limits"),
                    &format!("[{lo}, {hi}]"),
                    "[lo, hi] with lo <= hi",
                ));
            }
        }
        if !axial && (self.stiffness != 0.0 || self.damping != 0.0) {
            return Err(value_error(
                path,
                &key("stiffness"),
                &format!("{} (damping {})", self.stiffness, self.damping),
                "a spring-damper only on a revolute or prismatic joint (0 here)",
            ));
        }
        if self.lock_at_rest && (self.kind != JointKind::Prismatic || self.stiffness <= 0.0) {
            return Err(value_error(
                path,
                &key("lock_at_rest"),
                &format!("true (kind {:?}, stiffness {})", self.kind, self.stiffness),
                "the spring lock only on a `prismatic` joint with a spring (`stiffness` > 0)",
            ));
        }
        Ok(())
    }
}

impl Drive {
    fn check(&self, path: &Path) -> Result<(), SceneError> {
        let n = self.joint.clone();
        self.check_keys(path).map_err(|e| rename(e, "drive", &n))?;
        let key = |k: &str| format!("drive.{n}.{k}");
        match (&self.target, &self.target_file) {
            (None, None) => {
                return Err(value_error(
                    path,
                    &key("target"),
                    "(missing)",
                    "a target (a number) or `target_file` (a CSV of `t_s,value` rows)",
                ));
            }
            (Some(t), Some(f)) => {
                return Err(value_error(
                    path,
                    &key("target_file"),
                    &format!("{f:?} (and target = {t})"),
                    "one of `target` and `target_file`, not both",
                ));
            }
            _ => {}
        }
        if self.mode == DriveMode::Position && self.stiffness <= 0.0 {
            return Err(value_error(
                path,
                &key("stiffness"),
                &self.stiffness.to_string(),
                "a stiffness > 0 for a `position` drive",
            ));
        }
        Ok(())
    }
}

impl GeneralScene {
    /// Check the scene: the shared sections as a hopper scene's, every entry's keys, then the
    /// checks across entries.
    pub fn check(&self, path: &Path) -> Result<(), SceneError> {
        self.check_with(path, &|_| false)
    }

    /// [`GeneralScene::check`], the bodies named by `mesh_given` having their mesh in memory
    /// (a `[robot]`'s links).
    pub fn check_with(
        &self,
        path: &Path,
        mesh_given: &dyn Fn(&str) -> bool,
    ) -> Result<(), SceneError> {
        self.common_scene(path)?.validate(path)?;
        let hop = self.joint.iter().any(|j| j.lock_at_rest);
        if !hop && !matches!(self.stop.at, StopAt::Time | StopAt::Settle) {
            return Err(value_error(
                path,
                "stop.at",
                &toml::Value::try_from(self.stop.at)
                    .map(|v| v.to_string())
                    .unwrap_or_default(),
                "\"time\" or \"settle\" in a general scene (apex and landing need a hop: a joint with `lock_at_rest`)",
            ));
        }
        if self.body.is_empty() {
            return Err(value_error(
                path,
                "body",
                "(none)",
                "at least one [[body]] or a [robot]",
            ));
        }
        // Bodies: their own keys, one name each, not the world's.
        let mut index: HashMap<&str, usize> = HashMap::new();
        for (i, b) in self.body.iter().enumerate() {
            b.check(path, i, mesh_given(&b.name))?;
            if b.name == WORLD {
                return Err(value_error(
                    path,
                    &format!("body.{}.name", b.name),
                    "\"world\"",
                    "a name other than `world` (the fixed ground's)",
                ));
            }
            if index.insert(b.name.as_str(), i).is_some() {
                return Err(value_error(
                    path,
                    &format!("body.{}.name", b.name),
                    &format!("{:?} (twice)", b.name),
                    "a name no other body has",
                ));
            }
        }
        // Joints: bodies that exist, and a tree. Fixed bodies are part of the world.
        let mut joints: HashMap<&str, &Joint> = HashMap::new();
        let node = |name: &str| -> Option<usize> {
            if name == WORLD {
                return Some(0);
            }
            let i = *index.get(name)?;
            Some(if self.body[i].kind == PartKind::Fixed {
                0
            } else {
                i + 1
            })
        };
        let mut root: Vec<usize> = (0..=self.body.len()).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        let names: Vec<&str> = self.body.iter().map(|b| b.name.as_str()).collect();
        for (i, j) in self.joint.iter().enumerate() {
            j.check(path, i)?;
            let key = |k: &str| format!("joint.{}.{k}", j.name);
            if joints.insert(j.name.as_str(), j).is_some() {
                return Err(value_error(
                    path,
                    &key("name"),
                    &format!("{:?} (twice)", j.name),
                    "a name no other joint has",
                ));
            }
            let missing = |k: &str, v: &str, world_ok: bool| {
                value_error(
                    path,
                    &key(k),
                    &format!("{v:?}"),
                    &format!(
                        "the name of a body ({}){}",
                        names.join(", "),
                        if world_ok { " or \"world\"" } else { "" }
                    ),
                )
            };
            let p = node(&j.parent).ok_or_else(|| missing("parent", &j.parent, true))?;
            if j.child == WORLD {
                return Err(missing("child", &j.child, false));
            }
            let c = node(&j.child).ok_or_else(|| missing("child", &j.child, false))?;
            if j.child == j.parent {
                return Err(value_error(
                    path,
                    &key("child"),
                    &format!("{:?}", j.child),
                    "a body other than the joint's parent",
                ));
            }
            let (rp, rc) = (find(&mut root, p), find(&mut root, c));
            if rp == rc {
                return Err(value_error(
                    path,
                    &key("child"),
                    &format!("{:?}", j.child),
                    &format!(
                        "a body not yet joined to `{}` through other joints: this joint closes a cycle of joints (the joints must form a tree; fixed bodies count as the world)",
                        j.parent
                    ),
                ));
            }
            root[rp] = rc;
        }
        // Drives: on an axial joint, one each, no kinematic body.
        let mut driven: HashMap<&str, ()> = HashMap::new();
        for d in &self.drive {
            d.check(path)?;
            let key = |k: &str| format!("drive.{}.{k}", d.joint);
            let Some(j) = joints.get(d.joint.as_str()) else {
                let mut js: Vec<&str> = self.joint.iter().map(|j| j.name.as_str()).collect();
                if js.is_empty() {
                    js.push("none");
                }
                return Err(value_error(
                    path,
                    &key("joint"),
                    &format!("{:?}", d.joint),
                    &format!("the name of a joint ({})", js.join(", ")),
                ));
            };
            if !matches!(j.kind, JointKind::Revolute | JointKind::Prismatic) {
                return Err(value_error(
                    path,
                    &key("joint"),
                    &format!(
                        "{:?} (a {} joint)",
                        d.joint,
                        JointKind::NAMES[j.kind as usize]
                    ),
                    "a revolute or prismatic joint (a drive acts along or about its axis)",
                ));
            }
            if driven.insert(d.joint.as_str(), ()).is_some() {
                return Err(value_error(
                    path,
                    &key("joint"),
                    &format!("{:?} (driven twice)", d.joint),
                    "one drive per joint",
                ));
            }
            for b in [&j.parent, &j.child] {
                if let Some(p) = self.part(b)
                    && p.kind == PartKind::Kinematic
                {
                    return Err(value_error(
                        path,
                        &key("joint"),
                        &format!("{:?} (joins the kinematic body `{b}`)", d.joint),
                        "a joint between bodies that forces move: a kinematic body follows its prescribed motion, a drive cannot move it",
                    ));
                }
            }
        }
        super::rearm::Rearm::check_all(&self.rearm, path, &self.joint)
    }
}

impl super::rearm::Rearm {
    /// The rearm's own keys, then its joint: a `prismatic` joint of the scene with a spring and
    /// `lock_at_rest`, re-armed once.
    pub(crate) fn check_all(
        rearms: &[Self],
        path: &Path,
        joints: &[Joint],
    ) -> Result<(), SceneError> {
        let mut seen: HashMap<&str, ()> = HashMap::new();
        for r in rearms {
            let key = format!("rearm.{}.joint", r.joint);
            r.check_keys(path).map_err(|e| match e {
                SceneError::SceneValue {
                    path,
                    key,
                    value,
                    allowed,
                } => SceneError::SceneValue {
                    path,
                    key: key.replacen("rearm.", &format!("rearm.{}.", r.joint), 1),
                    value,
                    allowed,
                },
                other => other,
            })?;
            let Some(j) = joints.iter().find(|j| j.name == r.joint) else {
                let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
                return Err(value_error(
                    path,
                    &key,
                    &format!("{:?}", r.joint),
                    &format!("the name of a joint ({})", names.join(", ")),
                ));
            };
            let why = if j.kind != JointKind::Prismatic {
                Some(format!("a {} joint", JointKind::NAMES[j.kind as usize]))
            } else if !j.lock_at_rest || j.stiffness <= 0.0 {
                Some(format!(
                    "a joint without a spring lock (lock_at_rest = {}, stiffness = {})",
                    j.lock_at_rest, j.stiffness
                ))
            } else {
                None
            };
            if let Some(why) = why {
                return Err(value_error(
                    path,
                    &key,
                    &format!("{:?} ({why})", r.joint),
                    "a `prismatic` joint with a spring (`stiffness` > 0) and `lock_at_rest = true`: the rearm drives it back after its lock",
                ));
            }
            if seen.insert(r.joint.as_str(), ()).is_some() {
                return Err(value_error(
                    path,
                    &key,
                    &format!("{:?} (re-armed twice)", r.joint),
                    "one rearm per joint",
                ));
            }
        }
        Ok(())
    }
}
