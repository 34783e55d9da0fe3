//! Python values as scene values: `set={"scene.name": "abc"}` puts the string `abc` in the
//! scene, `0.1 + 0.2` every bit of that float, `[0, 0, 1]` an array; nothing a Python value
//! holds is read again as TOML (`sandhopper_scene::scene::set_text`).

use crate::errors;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};
use sandhopper_scene::scene::{SetValue, set_text};

/// What a scene value may be, for messages.
const ALLOWED: &str = "a number, a bool, a string (or a path) or a list of them";

/// A Python value (`bool`, `int`, `float`, `str`, a path, numpy scalars and arrays, lists and
/// tuples of them) as the value of scene key `key`.
pub fn set_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<SetValue> {
    let type_name = || {
        v.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".into())
    };
    // numpy scalars (which have a `shape`) go through `tolist` below, as Python values.
    if v.is_instance_of::<PyBool>() {
        return Ok(SetValue::Bool(v.is_truthy()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(SetValue::Text(v.extract::<String>()?));
    }
    if v.is_instance_of::<PyInt>() || (v.hasattr("__index__")? && !v.hasattr("shape")?) {
        return v.extract::<i64>().map(SetValue::Int).map_err(|_| {
            errors::input(format!(
                "set {key}: {} does not fit a 64-bit integer",
                v.repr().map(|r| r.to_string()).unwrap_or_default()
            ))
        });
    }
    if v.is_instance_of::<PyFloat>() || (v.hasattr("__float__")? && !v.hasattr("shape")?) {
        return Ok(SetValue::Float(v.extract::<f64>()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        return items
            .iter()
            .map(|x| set_value(key, x))
            .collect::<PyResult<Vec<_>>>()
            .map(SetValue::List);
    }
    // A numpy array (or scalar array): its elements as Python values.
    if v.hasattr("tolist")? && v.hasattr("shape")? {
        return set_value(key, &v.call_method0("tolist")?);
    }
    // A path (`pathlib.Path`): its text.
    if v.hasattr("__fspath__")? {
        let p = v.call_method0("__fspath__")?;
        if p.is_instance_of::<PyString>() {
            return Ok(SetValue::Text(p.extract::<String>()?));
        }
    }
    Err(errors::input(format!(
        "set {key}: {ALLOWED}, got {} {}",
        type_name(),
        v.repr().map(|r| r.to_string()).unwrap_or_default()
    )))
}

/// The override text (`key=VALUE`, as `--set` takes it) that gives scene key `key` exactly the
/// Python value `value`; bad keys and values raise `ValueError` naming the key.
#[pyfunction]
pub fn set_text_of(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let v = set_value(key, value)?;
    set_text(key, &v).map_err(|e| errors::scene(&e))
}

/// The value text alone (what follows `key=`).
pub fn value_text(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let text = set_text_of(key, value)?;
    Ok(text
        .split_once('=')
        .map_or(text.as_str(), |(_, v)| v)
        .to_string())
}
