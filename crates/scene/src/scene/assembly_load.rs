//! Reading a general scene ([`super::assembly`]): the file, its TOML and its sections, then
//! [`GeneralBuilder`] applies `--set` by entry name (`body.NAME.key`, `joint.NAME.key`,
//! `drive.JOINT.key`) and runs the checks.

use std::path::Path;

use super::GeneralBuilder;
use super::assembly::*;
use crate::SceneError;

/// Whether a scene text is a general scene: `body` is an array of tables (`[[body]]`), or it
/// has `[[joint]]`, `[[drive]]` or `[robot]`. A text that is not TOML is not (its loader says why).
pub fn is_general(text: &str) -> bool {
    let Ok(t) = toml::from_str::<toml::Table>(text) else {
        return false;
    };
    matches!(t.get("body"), Some(toml::Value::Array(_)))
        || t.contains_key("joint")
        || t.contains_key("drive")
        || t.contains_key("robot")
}

/// Read a general scene file, apply `--set` overrides, check it.
pub fn load_general(path: &Path, overrides: &[String]) -> Result<LoadedGeneral, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::SceneRead {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    parse_general(&text, path, overrides)
}

/// The line and column (1-based) of a byte offset.
fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let before = &text[..pos.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Parse a general scene (named `path` in messages), apply overrides, check it.
///
/// `--set` takes `section.key=value` for the shared sections and `body.NAME.key=value`,
/// `joint.NAME.key=value`, `drive.JOINT.key=value` for the entries.
pub fn parse_general(
    text: &str,
    path: &Path,
    overrides: &[String],
) -> Result<LoadedGeneral, SceneError> {
    let syntax = |e: toml::de::Error| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((0, 0));
        SceneError::SceneSyntax {
            path: path.to_path_buf(),
            line,
            column,
            reason: super::message::plain(e.message()),
        }
    };
    let table: toml::Table = toml::from_str(text).map_err(syntax)?;
    for (k, v) in &table {
        let entries = ["body", "joint", "drive"].contains(&k.as_str());
        if entries && !matches!(v, toml::Value::Array(_)) {
            return Err(value_error(
                path,
                k,
                "(a single table)",
                &format!("an array of tables, each written `[[{k}]]`, in a general scene"),
            ));
        }
        let attached = super::robot_attach::is_table(k);
        if attached && !matches!(v, toml::Value::Table(_)) {
            return Err(value_error(
                path,
                k,
                "(not a table)",
                &format!("tables `[{k}.NAME]`, one for each URDF name"),
            ));
        }
        if attached && !table.contains_key("robot") {
            return Err(value_error(
                path,
                k,
                "(present)",
                "with a `[robot]` only: it gives keys to the robot's links and joints",
            ));
        }
        if k == "robot" && !matches!(v, toml::Value::Table(_)) {
            return Err(value_error(
                path,
                k,
                "(not a single table)",
                "one `[robot]` table (one robot per scene)",
            ));
        }
        if k == "locomotion" && !matches!(v, toml::Value::Table(_)) {
            return Err(value_error(
                path,
                k,
                "(not a single table)",
                "one `[locomotion]` table",
            ));
        }
        let single = k == "robot" || k == "locomotion";
        if !entries && !attached && !single && !COMMON_SECTIONS.contains(&k.as_str()) {
            return Err(value_error(
                path,
                k,
                "(present)",
                &format!(
                    "a general scene's sections: {}, [robot] (with [robot_link.LINK], [robot_joint.JOINT]), [locomotion], and [[body]], [[joint]], [[drive]] ([stepper], [hopper], [motion] and [traverse] are the hopper scenes')",
                    COMMON_SECTIONS.join(", ")
                ),
            ));
        }
    }
    // Errors of the file as written carry its line and column.
    let scene: GeneralScene = toml::from_str(text).map_err(syntax)?;
    // A general scene runs to `stop.t_max_s` unless it says otherwise.
    let stop_at_given = table.get("stop").and_then(|s| s.get("at")).is_some();
    // Then each `--set` through the builder, one at a time.
    let mut builder = GeneralBuilder::from_file(scene, stop_at_given);
    for o in overrides {
        builder = builder.set_override(o)?;
    }
    builder.build(path)
}
