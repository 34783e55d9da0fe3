//! Reading a general scene ([`super::assembly`]): the file, its TOML, `--set` by entry name
//! (`body.NAME.key`, `joint.NAME.key`, `drive.JOINT.key`), then the checks.

use std::path::Path;

use super::StopAt;
use super::assembly::*;
use super::schema::SectionSpec;
use crate::SceneError;
use serde::Deserialize;

/// The sections of entries, arrays of tables (`[[body]]`).
const ENTRIES: [&str; 4] = ["body", "joint", "drive", "rearm"];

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
        let reason = e
            .span()
            .and_then(|s| entry_key_at(text, s.start))
            .map_or_else(
                || super::message::plain(e.message()),
                |at| entry_reason(&at, e.message()),
            );
        SceneError::SceneSyntax {
            path: path.to_path_buf(),
            line,
            column,
            reason,
        }
    };
    let mut table: toml::Table = toml::from_str(text).map_err(syntax)?;
    for (k, v) in &table {
        let entries = ENTRIES.contains(&k.as_str());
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
        if k == "traverse" && !matches!(v, toml::Value::Table(_)) {
            return Err(value_error(
                path,
                k,
                "(not a single table)",
                "one `[traverse]` table",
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
        let single = ["robot", "locomotion", "traverse"].contains(&k.as_str());
        if !entries && !attached && !single && !COMMON_SECTIONS.contains(&k.as_str()) {
            return Err(value_error(
                path,
                k,
                "(present)",
                &format!(
                    "a general scene's sections: {}, [robot] (with [robot_link.LINK], [robot_joint.JOINT]), [locomotion], and [[body]], [[joint]], [[drive]], [[rearm]], [traverse] (naming its hopper mechanism's joint) ([stepper], [hopper] and [motion] are the hopper scenes')",
                    COMMON_SECTIONS.join(", ")
                ),
            ));
        }
    }
    // Errors of the file as written carry its line and column.
    let mut scene: GeneralScene = toml::from_str(text).map_err(syntax)?;
    if !overrides.is_empty() {
        for o in overrides {
            general_override(&mut table, o)?;
            scene = GeneralScene::deserialize(toml::Value::Table(table.clone())).map_err(|e| {
                SceneError::Override {
                    spec: o.clone(),
                    reason: super::message::plain(e.message()),
                }
            })?;
        }
    }
    // A general scene runs to `stop.t_max_s` unless it says otherwise.
    let stop_at_given = table.get("stop").and_then(|s| s.get("at")).is_some();
    if !stop_at_given {
        scene.stop.at = StopAt::Time;
    }
    // The robot's links and joints join the scene's bodies and joints.
    let mut robot = None;
    if let Some(r) = &scene.robot {
        r.check_keys(path)?;
        let attached = super::robot::Attached {
            links: &scene.robot_link,
            joints: &scene.robot_joint,
        };
        let lowered = super::robot::lower(r, path, attached)?;
        scene.body.extend(lowered.parts);
        scene.joint.extend(lowered.joints);
        let mut model = lowered.model;
        let capped = super::robot::cap_drives(&model, &mut scene.drive);
        model.notes.extend(capped);
        robot = Some(model);
    }
    let given = |name: &str| robot.as_ref().is_some_and(|m| m.meshes.contains_key(name));
    scene.check_with(path, &given)?;
    if let Some(l) = &scene.locomotion {
        l.check_keys(path)?;
        let names: Vec<String> = scene.body.iter().map(|b| b.name.clone()).collect();
        l.check_names(path, &names)?;
    }
    Ok(LoadedGeneral {
        scene,
        path: path.to_path_buf(),
        robot,
    })
}

/// An entry's key in the file: its section (`body`), the entry's name (`foot`, or `#2` for
/// one without a name) and the key.
struct EntryKey {
    section: &'static str,
    entry: String,
    key: String,
}

/// The entry's key (of `[[body]]`, `[[joint]]`, `[[drive]]` or `[[rearm]]`) whose key or value holds byte
/// `pos` of `text`.
fn entry_key_at(text: &str, pos: usize) -> Option<EntryKey> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    let inside = |s: std::ops::Range<usize>| s.start <= pos && pos < s.end;
    for section in ENTRIES {
        let Some((_, entries)) = doc.get_ref().iter().find(|(k, _)| k.get_ref() == section) else {
            continue;
        };
        let Some(entries) = entries.get_ref().as_array() else {
            continue;
        };
        for (i, e) in entries.iter().enumerate() {
            let Some(t) = e.get_ref().as_table() else {
                continue;
            };
            let Some((k, _)) = t.iter().find(|(k, v)| inside(k.span()) || inside(v.span())) else {
                continue;
            };
            let name_key = if section == "drive" || section == "rearm" {
                "joint"
            } else {
                "name"
            };
            let entry = t
                .iter()
                .find(|(k, _)| k.get_ref() == name_key)
                .and_then(|(_, v)| v.get_ref().as_str())
                .map_or_else(|| format!("#{}", i + 1), str::to_string);
            return Some(EntryKey {
                section,
                entry,
                key: k.get_ref().to_string(),
            });
        }
    }
    None
}

/// serde's message about an entry's key, naming it `body.NAME.key`: an unknown key with the
/// keys its section allows, a value of the wrong type with what the key allows.
fn entry_reason(at: &EntryKey, message: &str) -> String {
    let EntryKey {
        section,
        entry,
        key,
    } = at;
    let spec = general_section(section);
    if super::message::field_in(message, "unknown field ").is_some() {
        let keys = spec.map_or(&[][..], |s| s.key_names);
        return format!(
            "unknown key `{section}.{entry}.{key}`; allowed in [[{section}]]: {}",
            keys.join(", ")
        );
    }
    let plain = super::message::plain(message);
    match spec.and_then(|s| s.key(key)) {
        Some(k) => format!(
            "`{section}.{entry}.{key}`: {plain}; allowed: {}",
            k.allowed_text()
        ),
        None => format!("`{section}.{entry}.{key}`: {plain}"),
    }
}

/// The name an entry of `section` goes by: a body's and a joint's `name`, a drive's and a
/// rearm's `joint`.
fn entry_name(section: &str, entry: &toml::Value) -> Option<String> {
    let key = if section == "drive" || section == "rearm" {
        "joint"
    } else {
        "name"
    };
    entry.get(key).and_then(|v| v.as_str()).map(str::to_string)
}

/// `--set robot.key=value`, `--set locomotion.key=value`: a key of a single-table section.
fn single_override(
    table: &mut toml::Table,
    spec: &str,
    sec: &SectionSpec,
    field: &str,
    raw: &str,
) -> Result<(), SceneError> {
    let name = sec.name;
    let bad = |reason: String| SceneError::Override {
        spec: spec.to_string(),
        reason,
    };
    let Some(kspec) = sec.key(field) else {
        return Err(bad(format!(
            "unknown key `{field}`; allowed in [{name}]: {}",
            sec.key_names.join(", ")
        )));
    };
    let raw = raw.trim();
    let parsed =
        match toml::from_str::<toml::Table>(&format!("v = {raw}")).map(|mut t| t.remove("v")) {
            Ok(Some(v @ (toml::Value::String(_) | toml::Value::Array(_)))) => v,
            Ok(Some(_)) | Err(_) if kspec.allowed.is_text() => toml::Value::String(raw.to_string()),
            Ok(Some(v)) => v,
            Ok(None) => toml::Value::String(raw.to_string()),
            Err(e) => {
                return Err(bad(format!(
                    "`{raw}` is not a TOML value ({}); `{name}.{field}` allows {}",
                    e.message().trim(),
                    kspec.allowed_text()
                )));
            }
        };
    match table.get_mut(name) {
        Some(toml::Value::Table(t)) => {
            t.insert(field.to_string(), parsed);
            Ok(())
        }
        _ => Err(bad(format!("the scene has no [{name}]"))),
    }
}

/// `--set robot_link.LINK.key=value`, `--set robot_joint.JOINT.key=value` (the name is checked
/// against the URDF when the robot is lowered).
fn attached_override(
    table: &mut toml::Table,
    spec: &str,
    section: &str,
    name: &str,
    field: &str,
    raw: &str,
) -> Result<(), SceneError> {
    let bad = |reason: String| SceneError::Override {
        spec: spec.to_string(),
        reason,
    };
    let kspec = super::robot_attach::key_spec(section, field).map_err(|why| {
        bad(format!(
            "unknown key `{field}`; allowed in [{section}.NAME]: {why}"
        ))
    })?;
    if !table.contains_key("robot") {
        return Err(bad("the scene has no [robot]".into()));
    }
    let raw = raw.trim();
    let parsed =
        match toml::from_str::<toml::Table>(&format!("v = {raw}")).map(|mut t| t.remove("v")) {
            Ok(Some(toml::Value::String(s))) => toml::Value::String(s),
            Ok(Some(_)) | Err(_) if kspec.allowed.is_text() => toml::Value::String(raw.to_string()),
            Ok(Some(v)) => v,
            Ok(None) => toml::Value::String(raw.to_string()),
            Err(e) => {
                return Err(bad(format!(
                    "`{raw}` is not a TOML value ({}); `{section}.{name}.{field}` allows {}",
                    e.message().trim(),
                    kspec.allowed_text()
                )));
            }
        };
    let entries = table
        .entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(entries) = entries else {
        return Err(bad(format!("[{section}] is not a table of tables")));
    };
    match entries
        .entry(name.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
    {
        toml::Value::Table(t) => {
            t.insert(field.to_string(), parsed);
            Ok(())
        }
        _ => Err(bad(format!("[{section}.{name}] is not a table"))),
    }
}

/// Apply one `--set` to a general scene's table.
fn general_override(table: &mut toml::Table, spec: &str) -> Result<(), SceneError> {
    let bad = |reason: String| SceneError::Override {
        spec: spec.to_string(),
        reason,
    };
    let Some((key, raw)) = spec.split_once('=') else {
        return Err(bad(
            "expected key=value, e.g. body.foot.mass_kg=0.02 or solver.dt_contact_s=1e-5".into(),
        ));
    };
    let parts: Vec<&str> = key.trim().split('.').collect();
    match parts.as_slice() {
        ["robot", field] => single_override(table, spec, &super::robot::Robot::SPEC, field, raw),
        ["locomotion", field] => single_override(
            table,
            spec,
            &super::locomotion::Locomotion::SPEC,
            field,
            raw,
        ),
        [section, name, field] if super::robot_attach::is_table(section) => {
            attached_override(table, spec, section, name, field, raw)
        }
        [section, _] if COMMON_SECTIONS.contains(section) || *section == "traverse" => {
            super::overrides::apply_override(table, spec).map(|_| ())
        }
        [section, name, field] if ENTRIES.contains(section) => {
            let Some(kspec) = spec_of_general(section, field) else {
                let keys = general_section(section).map_or(&[][..], |s| s.key_names);
                return Err(bad(format!(
                    "unknown key `{field}`; allowed in [[{section}]]: {}",
                    keys.join(", ")
                )));
            };
            let raw = raw.trim();
            let parsed = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
                Ok(mut t) => match t.remove("v") {
                    Some(toml::Value::String(s)) => toml::Value::String(s),
                    Some(_) if kspec.allowed.is_text() => toml::Value::String(raw.to_string()),
                    Some(v) => v,
                    None => toml::Value::String(raw.to_string()),
                },
                Err(_) if kspec.allowed.is_text() => toml::Value::String(raw.to_string()),
                Err(e) => {
                    return Err(bad(format!(
                        "`{raw}` is not a TOML value ({}); `{section}.{name}.{field}` allows {}",
                        e.message().trim(),
                        kspec.allowed_text()
                    )));
                }
            };
            let Some(toml::Value::Array(entries)) = table.get_mut(*section) else {
                return Err(bad(format!("the scene has no [[{section}]] entries")));
            };
            let names: Vec<String> = entries
                .iter()
                .filter_map(|e| entry_name(section, e))
                .collect();
            let Some(entry) = entries
                .iter_mut()
                .find(|e| entry_name(section, e).as_deref() == Some(*name))
            else {
                return Err(bad(format!(
                    "no [[{section}]] named `{name}`; the scene has: {}",
                    if names.is_empty() {
                        "none".to_string()
                    } else {
                        names.join(", ")
                    }
                )));
            };
            match entry {
                toml::Value::Table(t) => {
                    t.insert((*field).to_string(), parsed);
                    Ok(())
                }
                _ => Err(bad(format!("[[{section}]] `{name}` is not a table"))),
            }
        }
        _ => Err(bad(format!(
            "the key must be section.key (sections: {}, robot, locomotion, traverse) or body.NAME.key, joint.NAME.key, drive.JOINT.key, rearm.JOINT.key, robot_link.LINK.key, robot_joint.JOINT.key; got `{}`",
            COMMON_SECTIONS.join(", "),
            key.trim()
        ))),
    }
}
