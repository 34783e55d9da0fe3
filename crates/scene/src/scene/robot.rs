//! `[robot]`: a URDF robot in a general scene, lowered into the same [`Part`]s and [`Joint`]s
//! the `[[body]]` and `[[joint]]` sections give, so that the simulation builds it as any
//! other bodies and joints.
//!
//! | URDF | becomes |
//! |---|---|
//! | `<link>` | a `[[body]]` named `prefix + link name`, its frame the link frame (placed by the joints' origins at zero joint position, the robot by `position_m`, `rotation_deg`) |
//! | `<inertial>` | `mass_kg`, `center_of_mass_m` (its origin) and `inertia_kg_m2` (turned by its `rpy` into the link frame); a moving link needs one |
//! | `<collision>` | the sand mesh: every geometry of the link (box, cylinder, sphere, capsule, mesh with `scale`) placed by its origin and merged into one mesh in the link frame |
//! | `<joint>` | a `[[joint]]`: `revolute` (with its limits), `continuous` (revolute, free), `prismatic`, `fixed`; `anchor_m` the child frame's origin, `axis` turned into the world; `dynamics damping` the joint's damping |
//! | `<limit effort velocity>` | caps of a `[[drive]]` on the joint: `max_force` at most `effort`, a constant `velocity` target within `velocity` |
//! | `<transmission>`, `<gazebo>` | ignored, with a note (a drive is a `[[drive]]`) |
//!
//! The root link is a free body (`fixed_base = false`) or part of the ground
//! (`fixed_base = true`: it and every link welded to it by fixed joints are `fixed` bodies and
//! need no `<inertial>`). Everything else the file holds is refused with its line
//! ([`super::urdf_text`]).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::assembly::{Drive, DriveMode, Joint, Part};
use super::robot_mesh::{
    Frame, apply, geometry_mesh, matrix_rpy, merge, mul, rpy_matrix, transpose,
};
use super::{robot_attach, urdf_text};
use crate::SceneError;

pub use super::robot_model::{JointInfo, LinkInfo, Robot, RobotModel};

/// The parts, joints and model of a robot.
#[derive(Debug)]
pub struct Lowered {
    pub parts: Vec<Part>,
    pub joints: Vec<Joint>,
    pub model: RobotModel,
}

/// The scene's keys for the robot's links and joints, by URDF name ([`super::robot_attach`]).
#[derive(Debug, Clone, Copy)]
pub struct Attached<'a> {
    pub links: &'a BTreeMap<String, toml::Table>,
    pub joints: &'a BTreeMap<String, toml::Table>,
}

/// Read `robot.urdf` (relative to `scene`) and lower it, the scene's `attached` keys laid over
/// its links and joints.
pub fn lower(robot: &Robot, scene: &Path, attached: Attached) -> Result<Lowered, SceneError> {
    let base = scene.parent().map(Path::to_path_buf).unwrap_or_default();
    let urdf = base.join(&robot.urdf);
    let err = |line: Option<usize>, element: &str, reason: String| SceneError::Urdf {
        scene: scene.to_path_buf(),
        urdf: urdf.clone(),
        line,
        element: element.to_string(),
        reason,
    };
    let text = std::fs::read_to_string(&urdf).map_err(|e| SceneError::SceneValue {
        path: scene.to_path_buf(),
        key: "robot.urdf".into(),
        value: format!("{:?}", robot.urdf),
        allowed: format!(
            "a readable URDF file, relative to the scene ({}: {e})",
            urdf.display()
        ),
    })?;
    let els = urdf_text::elements(&text).map_err(|(l, why)| err(Some(l), "robot", why))?;
    let checked = urdf_text::check_elements(&els).map_err(|(l, el, why)| err(Some(l), &el, why))?;
    let idx = urdf_text::index(&els).map_err(|(l, el, why)| err(Some(l), &el, why))?;
    let model = urdf_rs::read_from_string(&text)
        .map_err(|e| err(None, "robot", format!("does not parse: {e}")))?;
    let link_names: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
    let joint_names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    robot_attach::check(scene, "robot_link", attached.links, &link_names)?;
    robot_attach::check(scene, "robot_joint", attached.joints, &joint_names)?;
    let link_line = |n: &str| idx.links.get(n).map(|l| l.line);
    let joint_line = |n: &str| idx.joints.get(n).map(|j| j.0);

    // The tree: each link's parent joint, one root, no cycle.
    let links: BTreeMap<&str, &urdf_rs::Link> =
        model.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut parent_joint: BTreeMap<&str, &urdf_rs::Joint> = BTreeMap::new();
    for j in &model.joints {
        let el = format!("joint name=\"{}\"", j.name);
        for (role, l) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains_key(l.as_str()) {
                let names: Vec<&str> = links.keys().copied().collect();
                return Err(err(
                    joint_line(&j.name),
                    &el,
                    format!(
                        "its {role} link \"{l}\" is not a link of the file ({})",
                        names.join(", ")
                    ),
                ));
            }
        }
        if j.parent.link == j.child.link {
            return Err(err(
                joint_line(&j.name),
                &el,
                "joins a link to itself".into(),
            ));
        }
        if let Some(first) = parent_joint.insert(j.child.link.as_str(), j) {
            return Err(err(
                joint_line(&j.name),
                &el,
                format!(
                    "link \"{}\" already has the parent joint \"{}\": a URDF is a tree (this joint closes a loop)",
                    j.child.link, first.name
                ),
            ));
        }
    }
    let roots: Vec<&str> = links
        .keys()
        .copied()
        .filter(|l| !parent_joint.contains_key(l))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            let j = model.joints.first();
            return Err(err(
                j.and_then(|j| joint_line(&j.name)),
                "joint",
                "the joints form a cycle: every link has a parent joint, none is the root".into(),
            ));
        }
        many => {
            return Err(err(
                link_line(many[1]),
                &format!("link name=\"{}\"", many[1]),
                format!(
                    "links {} have no parent joint: a URDF is one tree with one root",
                    many.join(", ")
                ),
            ));
        }
    };
    // Children in file order, walked from the root: links not reached lie on a cycle.
    let mut order: Vec<&str> = vec![root];
    let mut k = 0;
    while k < order.len() {
        for j in &model.joints {
            if j.parent.link == order[k] {
                order.push(j.child.link.as_str());
            }
        }
        k += 1;
    }
    if order.len() < links.len() {
        let reached: BTreeSet<&str> = order.iter().copied().collect();
        let off = links
            .keys()
            .copied()
            .find(|l| !reached.contains(l))
            .unwrap_or(root);
        let j = parent_joint.get(off).map(|j| j.name.as_str()).unwrap_or("");
        return Err(err(
            joint_line(j),
            &format!("joint name=\"{j}\""),
            format!(
                "the joints through link \"{off}\" form a cycle (it is not reached from the root \"{root}\")"
            ),
        ));
    }

    // Frames at zero joint position, fixed links, sand links.
    let placed = Frame {
        r: rpy_matrix(robot.rotation_deg.map(f64::to_radians)),
        p: robot.position_m,
    };
    let mut world: BTreeMap<&str, Frame> = BTreeMap::new();
    let mut fixed: BTreeSet<&str> = BTreeSet::new();
    for l in &order {
        match parent_joint.get(l) {
            None => {
                world.insert(l, placed);
                if robot.fixed_base {
                    fixed.insert(l);
                }
            }
            Some(j) => {
                let pf = world[j.parent.link.as_str()];
                world.insert(l, pf.then(&Frame::origin(&j.origin)));
                if j.joint_type == urdf_rs::JointType::Fixed
                    && fixed.contains(j.parent.link.as_str())
                {
                    fixed.insert(l);
                }
            }
        }
    }
    let sand: BTreeSet<String> = match &robot.sand_links {
        Some(names) => {
            for n in names {
                if !links.contains_key(n.as_str()) {
                    let all: Vec<&str> = links.keys().copied().collect();
                    return Err(SceneError::SceneValue {
                        path: scene.to_path_buf(),
                        key: "robot.sand_links".into(),
                        value: format!("{n:?}"),
                        allowed: format!("names of the URDF's links ({})", all.join(", ")),
                    });
                }
            }
            names.iter().cloned().collect()
        }
        None => model
            .links
            .iter()
            .filter(|l| !l.collision.is_empty())
            .map(|l| l.name.clone())
            .collect(),
    };
    let urdf_dir = urdf.parent().map(Path::to_path_buf).unwrap_or_default();
    let package_dirs: Vec<PathBuf> = robot.package_dirs.iter().map(|d| base.join(d)).collect();

    let mut parts = Vec::new();
    let mut meshes = BTreeMap::new();
    let mut link_infos = Vec::new();
    for l in &model.links {
        let lines = idx.links.get(&l.name).cloned().unwrap_or_default();
        let el = format!("link name=\"{}\"", l.name);
        let is_fixed = fixed.contains(l.name.as_str());
        let mut pieces = Vec::new();
        for (c, col) in l.collision.iter().enumerate() {
            let m = geometry_mesh(&col.geometry, &urdf_dir, &package_dirs).map_err(|why| {
                err(
                    lines.collisions.get(c).copied().or(Some(lines.line)),
                    &format!("{el} collision"),
                    why,
                )
            })?;
            pieces.push((Frame::origin(&col.origin), m));
        }
        let mesh = merge(&pieces);
        let body = format!("{}{}", robot.prefix, l.name);
        let f = world[l.name.as_str()];
        let mut t = toml::Table::new();
        let mut put = |k: &str, v: toml::Value| {
            t.insert(k.into(), v);
        };
        let arr =
            |v: &[f64]| toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect());
        put("name", toml::Value::String(body.clone()));
        put(
            "kind",
            toml::Value::String(if is_fixed { "fixed" } else { "dynamic" }.into()),
        );
        put("shape", toml::Value::String("mesh".into()));
        put("position_m", arr(&f.p));
        put("rotation_deg", arr(&matrix_rpy(&f.r).map(f64::to_degrees)));
        let on_sand = sand.contains(&l.name) && !mesh.triangles.is_empty();
        put("sand", toml::Value::Boolean(on_sand));
        if lines.inertial {
            let i = &l.inertial;
            let m = i.mass.value;
            if !(m.is_finite() && m > 0.0) {
                return Err(err(
                    Some(lines.line),
                    &format!("{el} inertial mass"),
                    format!("value = {m}: a mass > 0 (kg)"),
                ));
            }
            let inn = &i.inertia;
            let local = [
                [inn.ixx, inn.ixy, inn.ixz],
                [inn.ixy, inn.iyy, inn.iyz],
                [inn.ixz, inn.iyz, inn.izz],
            ];
            let r = rpy_matrix(*i.origin.rpy);
            let turned = mul(&mul(&r, &local), &transpose(&r));
            let mut nine = Vec::with_capacity(9);
            for a in 0..3 {
                for b in 0..3 {
                    nine.push(0.5 * (turned[a][b] + turned[b][a]));
                }
            }
            put("mass_kg", toml::Value::Float(m));
            put("center_of_mass_m", arr(&*i.origin.xyz));
            put("inertia_kg_m2", arr(&nine));
        } else if is_fixed {
            // A fixed body's mass is never used: a unit stand-in.
            put("mass_kg", toml::Value::Float(1.0));
            put("center_of_mass_m", arr(&[0.0; 3]));
            put("inertia_kg_m2", arr(&[1.0, 1.0, 1.0]));
        } else {
            let why = match parent_joint.get(l.name.as_str()) {
                None => "is the floating base".to_string(),
                Some(j) => format!(
                    "moves (its parent joint \"{}\" is {})",
                    j.name,
                    format!("{:?}", j.joint_type).to_lowercase()
                ),
            };
            return Err(err(
                Some(lines.line),
                &el,
                format!(
                    "has no <inertial> but {why}: give it <inertial> with <mass>, <origin> and <inertia> (only a fixed base and the links welded to it by fixed joints may have none)"
                ),
            ));
        }
        let own_shape = robot_attach::own_shape(attached.links, &l.name);
        if own_shape {
            // The library shape the scene gives is the sand's: on the sand if the link is.
            t.insert("sand".into(), toml::Value::Boolean(sand.contains(&l.name)));
        }
        robot_attach::lay_over(&mut t, attached.links, &l.name);
        let part = Part::deserialize(toml::Value::Table(t)).map_err(|e| {
            if attached.links.contains_key(&l.name) {
                return SceneError::SceneValue {
                    path: scene.to_path_buf(),
                    key: format!("robot_link.{}", l.name),
                    value: format!("{:?}", attached.links[&l.name]),
                    allowed: format!("keys of [[body]]: {}", e.message()),
                };
            }
            err(
                Some(lines.line),
                &el,
                format!("does not make a body: {}", e.message()),
            )
        })?;
        parts.push(part);
        if !own_shape {
            meshes.insert(body, mesh);
        }
        link_infos.push(LinkInfo {
            name: l.name.clone(),
            line: lines.line,
            collisions: l.collision.len(),
            sand: on_sand,
            fixed: is_fixed,
        });
    }

    let mut joints = Vec::new();
    let mut joint_infos = Vec::new();
    for j in &model.joints {
        let (line, has_limit) = idx.joints.get(&j.name).copied().unwrap_or((0, false));
        let el = format!("joint name=\"{}\"", j.name);
        let urdf_type = format!("{:?}", j.joint_type).to_lowercase();
        let welded =
            fixed.contains(j.child.link.as_str()) && fixed.contains(j.parent.link.as_str());
        joint_infos.push(JointInfo {
            name: j.name.clone(),
            line,
            urdf_type: urdf_type.clone(),
            effort: j.limit.effort,
            velocity: j.limit.velocity,
            built: !welded,
        });
        if welded {
            continue;
        }
        let cf = world[j.child.link.as_str()];
        let axis_local = *j.axis.xyz;
        let (kind, limits) = match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => {
                let (lo, hi) = (j.limit.lower, j.limit.upper);
                if !has_limit {
                    return Err(err(
                        Some(line),
                        &el,
                        format!(
                            "a {urdf_type} joint needs <limit lower upper effort velocity> (a free revolute joint is `continuous`)"
                        ),
                    ));
                }
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(err(
                        Some(line),
                        &format!("{el} limit"),
                        format!("lower = {lo}, upper = {hi}: finite, lower <= upper"),
                    ));
                }
                let kind = if j.joint_type == urdf_rs::JointType::Revolute {
                    "revolute"
                } else {
                    "prismatic"
                };
                (kind, Some([lo, hi]))
            }
            urdf_rs::JointType::Continuous => ("revolute", None),
            urdf_rs::JointType::Fixed => ("fixed", None),
            _ => {
                return Err(err(
                    Some(line),
                    &el,
                    format!(
                        "type \"{urdf_type}\" is not supported; supported: revolute, continuous, prismatic, fixed"
                    ),
                ));
            }
        };
        let axial = kind != "fixed";
        if axial && axis_local.iter().all(|a| *a == 0.0) {
            return Err(err(
                Some(line),
                &format!("{el} axis"),
                "xyz = \"0 0 0\": a direction of non-zero length".into(),
            ));
        }
        let damping = j.dynamics.as_ref().map_or(0.0, |d| d.damping);
        if !(damping.is_finite() && damping >= 0.0) || (!axial && damping != 0.0) {
            return Err(err(
                Some(line),
                &format!("{el} dynamics"),
                format!("damping = {damping}: >= 0, on a revolute, continuous or prismatic joint"),
            ));
        }
        for (what, v) in [("effort", j.limit.effort), ("velocity", j.limit.velocity)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(err(
                    Some(line),
                    &format!("{el} limit"),
                    format!("{what} = {v}: >= 0"),
                ));
            }
        }
        let mut t = toml::Table::new();
        let arr =
            |v: &[f64]| toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect());
        t.insert(
            "name".into(),
            toml::Value::String(format!("{}{}", robot.prefix, j.name)),
        );
        t.insert("kind".into(), toml::Value::String(kind.into()));
        t.insert(
            "parent".into(),
            toml::Value::String(format!("{}{}", robot.prefix, j.parent.link)),
        );
        t.insert(
            "child".into(),
            toml::Value::String(format!("{}{}", robot.prefix, j.child.link)),
        );
        t.insert("anchor_m".into(), arr(&cf.p));
        let axis = if axial {
            apply(&cf.r, axis_local)
        } else {
            [0.0, 0.0, 1.0]
        };
        t.insert("axis".into(), arr(&axis));
        if let Some(l) = limits {
            t.insert("limits".into(), arr(&l));
        }
        if damping > 0.0 {
            t.insert("damping".into(), toml::Value::Float(damping));
        }
        robot_attach::lay_over(&mut t, attached.joints, &j.name);
        joints.push(Joint::deserialize(toml::Value::Table(t)).map_err(|e| {
            if attached.joints.contains_key(&j.name) {
                return SceneError::SceneValue {
                    path: scene.to_path_buf(),
                    key: format!("robot_joint.{}", j.name),
                    value: format!("{:?}", attached.joints[&j.name]),
                    allowed: format!("keys of [[joint]]: {}", e.message()),
                };
            }
            err(
                Some(line),
                &el,
                format!("does not make a joint: {}", e.message()),
            )
        })?);
    }
    Ok(Lowered {
        parts,
        joints,
        model: RobotModel {
            urdf,
            name: model.name.clone(),
            prefix: robot.prefix.clone(),
            meshes,
            links: link_infos,
            joints: joint_infos,
            notes: checked.notes,
        },
    })
}

/// Cap the drives on the robot's joints by their `<limit effort velocity>`: `max_force` at
/// most `effort` (a torque drive is clipped to it), a constant `velocity` target within
/// `+-velocity`. Returns a note for each cap that changed a drive.
pub fn cap_drives(model: &RobotModel, drives: &mut [Drive]) -> Vec<String> {
    let mut notes = Vec::new();
    for d in drives {
        let Some(j) = model
            .joints
            .iter()
            .find(|j| format!("{}{}", model.prefix, j.name) == d.joint)
        else {
            continue;
        };
        if j.effort > 0.0 && d.max_force.is_none_or(|f| f > j.effort) {
            notes.push(format!(
                "drive.{}.max_force = {} (the URDF's effort limit; was {})",
                d.joint,
                j.effort,
                d.max_force.map_or("unset".to_string(), |f| f.to_string())
            ));
            d.max_force = Some(j.effort);
        }
        if j.velocity > 0.0 && d.mode == DriveMode::Velocity {
            match (d.target, &d.target_file) {
                (Some(v), _) if v.abs() > j.velocity => {
                    let capped = v.clamp(-j.velocity, j.velocity);
                    notes.push(format!(
                        "drive.{}.target = {capped} (the URDF's velocity limit; was {v})",
                        d.joint
                    ));
                    d.target = Some(capped);
                }
                (None, Some(f)) => notes.push(format!(
                    "drive.{}.target_file {f:?}: the URDF's velocity limit {} is not applied to a target file",
                    d.joint, j.velocity
                )),
                _ => {}
            }
        }
    }
    notes
}
