//! Scene keys and values as people read them: the key tables of `scenes/README.md` and the
//! values with units that `sandhopper check` prints, both from the declarations.

use super::Scene;
use super::schema::{Allowed, KeyDefault, KeySpec, SectionSpec, spec_of};

/// The markdown table of a section's keys, as in `scenes/README.md`.
pub fn markdown_table(section: &SectionSpec) -> String {
    let mut s =
        String::from("| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n");
    for k in section.keys {
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.name,
            k.unit,
            k.default.markdown(),
            k.allowed_short(),
            meaning_text(k)
        ));
    }
    s
}

/// The README's meaning column of a key: its `meaning`, and for the sand law's key (its
/// choices are the law registry's names) each registered law's description, so that a law
/// added to the registry is documented with no edit here.
pub fn meaning_text(k: &KeySpec) -> String {
    let names: &[&str] = &sandhopper_rft::law::LawKind::NAMES;
    match k.allowed {
        Allowed::Choice(c) if c == names => {
            let mut s = k.meaning.to_string();
            for law in sandhopper_rft::law::LawKind::all() {
                s.push_str(&format!("; `{}`: {}", law.name(), law.description()));
            }
            s
        }
        _ => k.meaning.to_string(),
    }
}

/// `section.key`'s value in `scene` with its unit, as `sandhopper check` prints it: `9.81
/// m/s^2`, `"rft"`, `[8, 6]`; `None` if the section or the key is absent.
pub fn value_with_unit(scene: &Scene, section: &str, key: &str) -> Option<String> {
    let spec = spec_of(section, key)?;
    let table = toml::Value::try_from(scene).ok()?;
    let v = table.get(section)?.get(key)?;
    let text = toml_text(v);
    Some(if spec.unit == "-" {
        text
    } else {
        format!("{text} {}", spec.unit)
    })
}

/// TOML text of a value, numbers written as people do (`1e-5`, `90`).
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => short_num(*x),
        toml::Value::Array(a) => {
            let parts: Vec<String> = a.iter().map(toml_text).collect();
            format!("[{}]", parts.join(", "))
        }
        other => other.to_string(),
    }
}

/// A default or a value in a table: `1e-5` rather than `0.00001`, `90` rather than `90.0`.
fn short_num(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The values of `scene` that are not their keys' defaults (required keys, keys set in the
/// file or by `--set` to something else), as `(section.key, value with unit)` in declaration
/// order.
pub fn values_not_default(scene: &Scene) -> Vec<(String, String)> {
    let Ok(table) = toml::Value::try_from(scene) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for s in super::SECTIONS {
        let Some(section) = table.get(s.name) else {
            continue;
        };
        for k in s.keys {
            let Some(v) = section.get(k.name) else {
                continue;
            };
            if let KeyDefault::Value(f) = k.default
                && f().as_ref() == Some(v)
            {
                continue;
            }
            let text = toml_text(v);
            let shown = if k.unit == "-" {
                text
            } else {
                format!("{text} {}", k.unit)
            };
            out.push((format!("{}.{}", s.name, k.name), shown));
        }
    }
    out
}
