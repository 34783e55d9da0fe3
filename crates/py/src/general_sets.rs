//! `set={...}` of a general scene from Python values: `body.NAME.key`, `joint.NAME.key`,
//! `drive.JOINT.key` checked against their declarations and written as the `--set` text that
//! reads back as exactly the value; the shared sections as for a hopper scene
//! (`crate::values`).

use crate::errors;
use pyo3::prelude::*;
use sandhopper_scene::scene::SetValue;
use sandhopper_scene::scene::assembly::{general_section, spec_of_general};

/// A value as TOML text (floats with every bit: Rust's shortest round-trip form).
fn toml_text(v: &SetValue) -> String {
    match v {
        SetValue::Bool(b) => b.to_string(),
        SetValue::Int(i) => i.to_string(),
        SetValue::Float(x) if x.is_infinite() => (if *x > 0.0 { "inf" } else { "-inf" }).into(),
        SetValue::Float(x) => format!("{x:?}"),
        // A JSON string is a TOML basic string (the same escapes).
        SetValue::Text(s) => serde_json::Value::String(s.clone()).to_string(),
        SetValue::List(l) => format!(
            "[{}]",
            l.iter().map(toml_text).collect::<Vec<_>>().join(", ")
        ),
    }
}

fn has_nan(v: &SetValue) -> bool {
    match v {
        SetValue::Float(x) => x.is_nan(),
        SetValue::List(l) => l.iter().any(has_nan),
        _ => false,
    }
}

/// The override text (`key=VALUE`) that gives the general scene key `key` exactly the Python
/// value `value`: `body.NAME.key`, `joint.NAME.key`, `drive.JOINT.key` checked against their
/// declarations (the entry's name is checked when the scene loads), the shared sections as
/// for a hopper scene.
#[pyfunction]
pub fn general_set_text_of(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let key = key.trim();
    let parts: Vec<&str> = key.split('.').collect();
    let general = matches!(parts.first(), Some(&("body" | "joint" | "drive")));
    if !general {
        return crate::values::set_text_of(key, value);
    }
    let v = crate::values::set_value(key, value)?;
    let [section, _, name] = parts[..] else {
        return Err(errors::input(format!(
            "set {key}: a key of a general entry is {}.NAME.key",
            parts[0]
        )));
    };
    let spec = spec_of_general(section, name).ok_or_else(|| {
        let keys: Vec<&str> = general_section(section)
            .map(|s| s.key_names.to_vec())
            .unwrap_or_default();
        errors::input(format!(
            "set {key}: unknown key `{name}` of [[{section}]]; allowed: {}",
            keys.join(", ")
        ))
    })?;
    if has_nan(&v) {
        return Err(errors::input(format!(
            "set {key}: NaN is not a value; `{key}` allows {}",
            spec.allowed_text()
        )));
    }
    if spec.allowed.is_text() && !matches!(v, SetValue::Text(_)) {
        return Err(errors::input(format!(
            "set {key}: takes text; `{key}` allows {}",
            spec.allowed_text()
        )));
    }
    Ok(format!("{key}={}", toml_text(&v)))
}
