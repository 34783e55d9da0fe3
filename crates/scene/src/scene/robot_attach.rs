//! `[robot_link.NAME]` and `[robot_joint.NAME]`: what a URDF does not say, given by the scene
//! to a robot's link or joint by its URDF name. A URDF joint has no spring, no rest position and
//! no lock; a URDF link has no sand shape finer than its collision geometry, no placement by
//! sinkage and no guide. These tables take the keys of `[[body]]` and `[[joint]]` (declared
//! once, in `assembly.rs` and, for the shape's, `stepper.rs`), laid over what the URDF gives
//! before the link or joint is built:
//!
//! | table | keys | not allowed (the URDF's) |
//! |---|---|---|
//! | `[robot_link.LINK]` | any `[[body]]` key, e.g. `sinkage_m`, `locked_axes`, `velocity_m_per_s`, `sand`; `shape` and its keys give the sand a library shape in place of the collision mesh (the link's `<inertial>` stays its mass) | `name`, `kind`, `position_m`, `rotation_deg` |
//! | `[robot_joint.JOINT]` | any `[[joint]]` key, e.g. `stiffness`, `damping`, `rest`, `lock_at_rest`, `limits` | `name`, `kind`, `parent`, `child`, `anchor_m`, `axis` |
//!
//! `--set robot_joint.spring.stiffness=800` and `--set robot_link.stepper.slope_deg=45` reach
//! them. A name that is not one of the URDF's links or joints exits 2 naming the table.

use std::collections::BTreeMap;
use std::path::Path;

use super::assembly::{Joint, Part};
use super::schema::{KeySpec, SectionSpec};
use crate::SceneError;

/// The two tables: name, the section whose keys they take, the keys the URDF decides.
pub const TABLES: [(&str, &SectionSpec, &[&str]); 2] = [
    (
        "robot_link",
        &Part::SPEC,
        &["name", "kind", "position_m", "rotation_deg"],
    ),
    (
        "robot_joint",
        &Joint::SPEC,
        &["name", "kind", "parent", "child", "anchor_m", "axis"],
    ),
];

/// Whether `table` is one of the two.
pub fn is_table(table: &str) -> bool {
    TABLES.iter().any(|(t, _, _)| *t == table)
}

/// The declaration of `table.NAME.key`, or what is allowed instead.
pub fn key_spec(table: &str, key: &str) -> Result<&'static KeySpec, String> {
    let Some((_, spec, urdf)) = TABLES.iter().find(|(t, _, _)| *t == table) else {
        return Err(format!("`{table}` is not robot_link or robot_joint"));
    };
    match spec.key(key) {
        Some(k) if !urdf.contains(&key) => Ok(k),
        _ => {
            let allowed: Vec<&str> = spec
                .key_names
                .iter()
                .copied()
                .filter(|k| !urdf.contains(k))
                .collect();
            Err(format!(
                "keys of [[{}]] but {} (the URDF's): {}",
                spec.name,
                urdf.join(", "),
                allowed.join(", ")
            ))
        }
    }
}

fn refuse(path: &Path, key: String, value: String, allowed: String) -> SceneError {
    SceneError::SceneValue {
        path: path.to_path_buf(),
        key,
        value,
        allowed,
    }
}

/// Check every table's names and keys: each name one of `known` (the URDF's links or joints),
/// each key allowed.
pub fn check(
    path: &Path,
    table: &str,
    given: &BTreeMap<String, toml::Table>,
    known: &[&str],
) -> Result<(), SceneError> {
    for (name, keys) in given {
        if !known.contains(&name.as_str()) {
            return Err(refuse(
                path,
                format!("{table}.{name}"),
                format!("{name:?}"),
                format!(
                    "a {} of the robot's URDF ({})",
                    if table == "robot_link" {
                        "link"
                    } else {
                        "joint"
                    },
                    known.join(", ")
                ),
            ));
        }
        for (k, v) in keys {
            key_spec(table, k)
                .map_err(|why| refuse(path, format!("{table}.{name}.{k}"), v.to_string(), why))?;
        }
    }
    Ok(())
}

/// Lay the scene's keys for `name` over a link's or joint's table as the URDF makes it.
pub fn lay_over(t: &mut toml::Table, given: &BTreeMap<String, toml::Table>, name: &str) {
    if let Some(keys) = given.get(name) {
        for (k, v) in keys {
            t.insert(k.clone(), v.clone());
        }
    }
}

/// Whether the scene gives link `name` a shape of its own (the URDF's collision mesh is then
/// not its sand mesh).
pub fn own_shape(given: &BTreeMap<String, toml::Table>, name: &str) -> bool {
    given
        .get(name)
        .and_then(|t| t.get("shape"))
        .and_then(|s| s.as_str())
        .is_some_and(|s| s != "mesh")
}
