//! Reading a scene: TOML syntax, structure (known sections, tables), serde's types, then
//! [`Scene::validate`]; every error names the file with line and column (or the `--set`
//! that caused it), the key, and what the key allows (from the [`schema`](super::schema)).

use std::path::Path;

use super::message::{field_in, plain};
use super::schema::{
    allowed_or_readme, keys_of, section_spec, spec_of, spec_of_dotted, split_index,
};
use super::{LoadedScene, SETTABLE_SECTIONS, Scene, SceneBuilder};
use crate::SceneError;

/// Read a scene file, apply `--set key=value` overrides, validate.
pub fn load(path: &Path, overrides: &[String]) -> Result<LoadedScene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::SceneRead {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    parse(&text, path, overrides)
}

/// Parse scene text (named `path` in messages), apply overrides, validate.
///
/// Every error names the file (with line and column when the value is in it) or the `--set`
/// argument it came from, the key, and what is allowed.
pub fn parse(text: &str, path: &Path, overrides: &[String]) -> Result<LoadedScene, SceneError> {
    if super::assembly_load::is_general(text) {
        return Err(SceneError::SceneValue {
            path: path.to_path_buf(),
            key: "body".into(),
            value: "[[body]] (a general scene)".into(),
            allowed: "a hopper scene ([stepper], with [body] and [hopper]) here; a general scene ([[body]], [[joint]], [[drive]]) runs with `sandhopper run`".into(),
        });
    }
    // The document with the spans of its keys and values, for messages.
    let doc = toml::de::DeTable::parse(text).map_err(|e| syntax_error(path, text, &e))?;
    let doc = doc.get_ref();
    check_structure(path, text, doc)?;
    // First the file as written, so that errors carry its line and column.
    let scene: Scene = toml::from_str(text).map_err(|e| de_error(path, text, doc, &e))?;
    // Then each `--set` through the builder, one at a time, so that a value of the wrong type
    // is blamed on its own `--set`.
    let mut builder = SceneBuilder::from(scene);
    for o in overrides {
        builder = builder.set_override(o)?;
    }
    builder
        .build(path)
        .map_err(|e| locate_value_error(e, path, text, doc, overrides))
}

/// A TOML syntax error (the document does not parse).
fn syntax_error(path: &Path, text: &str, e: &toml::de::Error) -> SceneError {
    let span = e.span();
    let (line, column) = span
        .as_ref()
        .map(|s| line_col(text, s.start))
        .unwrap_or((0, 0));
    let mut reason = format!("TOML syntax error: {}", e.message().trim());
    if let Some(s) = &span {
        let what = text.get(s.clone()).unwrap_or("").trim();
        if reason.ends_with("duplicate key") && !what.is_empty() && what.len() <= 60 {
            reason.push_str(&format!(" `{what}` (each key and section may appear once)"));
        }
    }
    if let Some(l) = text.lines().nth(line.saturating_sub(1)) {
        let l = l.trim();
        if line > 0 && !l.is_empty() && l.chars().count() <= 80 {
            reason.push_str(&format!(", in `{l}`"));
        }
    }
    SceneError::SceneSyntax {
        path: path.to_path_buf(),
        line,
        column,
        reason,
    }
}

/// Sections must be known and be tables (`[stepper]`, not `stepper = 5` or `[[stepper]]`).
fn check_structure(path: &Path, text: &str, doc: &toml::de::DeTable<'_>) -> Result<(), SceneError> {
    for (k, v) in doc.iter() {
        let name = k.get_ref().as_ref();
        let (line, column) = line_col(text, k.span().start);
        let err = |reason: String| SceneError::SceneSyntax {
            path: path.to_path_buf(),
            line,
            column,
            reason,
        };
        if !SETTABLE_SECTIONS.contains(&name) {
            let what = if v.get_ref().is_table() {
                format!("unknown section `{name}`")
            } else {
                format!("unknown top-level key `{name}` (keys go inside a section)")
            };
            return Err(err(format!(
                "{what}; allowed sections: {}",
                SETTABLE_SECTIONS.join(", ")
            )));
        }
        let Some(t) = v.get_ref().as_table() else {
            return Err(err(format!(
                "`{name}` must be a table written `[{name}]` followed by its keys, found {} {}",
                article(v.get_ref().type_str()),
                v.get_ref().type_str()
            )));
        };
        for (kk, vv) in t.iter() {
            let key = kk.get_ref().as_ref();
            if let Some(n) = spec_of(name, key).and_then(|k| k.allowed.fixed_len())
                && let Some(a) = vv.get_ref().as_array()
                && a.len() != n
            {
                let (line, column) = line_col(text, vv.span().start);
                return Err(SceneError::SceneSyntax {
                    path: path.to_path_buf(),
                    line,
                    column,
                    reason: format!(
                        "`{name}.{key}` has {} element(s); allowed: {}",
                        a.len(),
                        allowed_or_readme(name, key)
                    ),
                });
            }
        }
    }
    Ok(())
}

fn article(type_name: &str) -> &'static str {
    if type_name.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// The dotted key (with `[i]` for an array element) whose key or value contains `pos`.
fn key_at(table: &toml::de::DeTable<'_>, pos: usize) -> Option<String> {
    let inside = |s: std::ops::Range<usize>| s.start <= pos && pos < s.end;
    for (k, v) in table.iter() {
        let name = k.get_ref().as_ref();
        if let Some(t) = v.get_ref().as_table()
            && let Some(inner) = key_at(t, pos)
        {
            return Some(format!("{name}.{inner}"));
        }
        if inside(k.span()) || inside(v.span()) {
            if let Some(a) = v.get_ref().as_array()
                && let Some(i) = a.iter().position(|e| inside(e.span()))
            {
                return Some(format!("{name}[{i}]"));
            }
            return Some(name.to_string());
        }
    }
    None
}

/// The span of the value of a dotted key (`section.key`, `section.key[i]` or `section`), or
/// of the deepest part of it that the file has (the section header when the key is missing).
fn span_of(doc: &toml::de::DeTable<'_>, key: &str) -> Option<std::ops::Range<usize>> {
    let (base, index) = split_index(key);
    let mut parts = base.split('.');
    let section = parts.next()?;
    let (_, sv) = doc.iter().find(|(k, _)| k.get_ref().as_ref() == section)?;
    let Some(name) = parts.next() else {
        return Some(sv.span());
    };
    let found = sv
        .get_ref()
        .as_table()
        .and_then(|t| t.iter().find(|(k, _)| k.get_ref().as_ref() == name));
    let Some((_, v)) = found else {
        return Some(sv.span());
    };
    if let (Some(i), Some(a)) = (index, v.get_ref().as_array())
        && let Some(e) = a.get(i)
    {
        return Some(e.span());
    }
    Some(v.span())
}

/// A scene that parses as TOML but does not fit the scene's keys and types.
fn de_error(
    path: &Path,
    text: &str,
    doc: &toml::de::DeTable<'_>,
    e: &toml::de::Error,
) -> SceneError {
    let span = e.span().filter(|s| s.end > s.start);
    let (line, column) = span
        .as_ref()
        .map(|s| line_col(text, s.start))
        .unwrap_or((0, 0));
    let at = span.as_ref().and_then(|s| key_at(doc, s.start));
    let msg = e.message().trim();
    let reason = if let Some(field) = field_in(msg, "missing field ") {
        // The span is the section's header (or nothing for a missing section).
        match at.as_deref() {
            Some(section) => format!(
                "`{section}.{field}` is required but missing from [{section}]; allowed: {}",
                allowed_or_readme(section, &field)
            ),
            None => {
                return SceneError::SceneValue {
                    path: path.to_path_buf(),
                    key: field.clone(),
                    value: "(missing)".into(),
                    allowed: format!(
                        "a [{field}] section with at least {}",
                        section_spec(&field).map_or_else(
                            || "its keys (see scenes/README.md)".to_string(),
                            |s| s.required_keys()
                        )
                    ),
                };
            }
        }
    } else if let Some(field) = field_in(msg, "unknown field ") {
        match at.as_deref().and_then(|k| k.rsplit_once('.')) {
            Some((section, _)) => format!(
                "unknown key `{section}.{field}`; allowed in [{section}]: {}",
                keys_of(section).join(", ")
            ),
            None => format!(
                "unknown key `{field}`; allowed sections: {}",
                SETTABLE_SECTIONS.join(", ")
            ),
        }
    } else {
        match &at {
            Some(key) => match spec_of_dotted(key) {
                Some(spec) => format!("`{key}`: {}; allowed: {}", plain(msg), spec.allowed_text()),
                None => format!("`{key}`: {}", plain(msg)),
            },
            None => plain(msg),
        }
    };
    SceneError::SceneSyntax {
        path: path.to_path_buf(),
        line,
        column,
        reason,
    }
}

/// A value refused by [`Scene::validate`] that no `--set` gave (the builder blames those):
/// with the file's line and column when the key is in the file.
fn locate_value_error(
    e: SceneError,
    path: &Path,
    text: &str,
    doc: &toml::de::DeTable<'_>,
    overrides: &[String],
) -> SceneError {
    let SceneError::SceneValue {
        key,
        value,
        allowed,
        ..
    } = &e
    else {
        return e;
    };
    let what = format!("`{key}` = {value} is not allowed; expected {allowed}");
    let Some(span) = span_of(doc, key) else {
        return e;
    };
    let (line, column) = line_col(text, span.start);
    let applied = if overrides.is_empty() {
        String::new()
    } else {
        format!(" (with --set {} applied)", overrides.join(" --set "))
    };
    SceneError::SceneSyntax {
        path: path.to_path_buf(),
        line,
        column,
        reason: format!("{what}{applied}"),
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.chars().count(), |i| before[i + 1..].chars().count())
        + 1;
    (line, column)
}
