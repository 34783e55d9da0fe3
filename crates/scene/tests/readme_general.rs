//! `scenes/README.md` documents the general world's keys (`[[body]]`, `[[joint]]`,
//! `[[drive]]`) in one table each, generated from their declarations; this test fails when a
//! table differs. Regenerate with
//! `SANDHOPPER_WRITE_README=1 cargo test -p sandhopper-scene --test readme_general`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::assembly::GENERAL_SECTIONS;
use sandhopper_scene::scene::schema;
use std::path::PathBuf;

fn readme_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/README.md")
}

/// Byte range of the table under the line `heading` (its first `|` line to its last).
fn table_range(text: &str, heading: &str) -> Option<std::ops::Range<usize>> {
    let h = text.find(&format!("\n{heading}\n"))? + 1;
    let mut pos = h + text[h..].find('\n')? + 1;
    while pos < text.len() && !text[pos..].starts_with('|') {
        if text[pos..].starts_with("## ") {
            return None;
        }
        pos += text[pos..].find('\n').map_or(text.len() - pos, |n| n + 1);
    }
    let start = pos;
    while pos < text.len() && text[pos..].starts_with('|') {
        pos += text[pos..].find('\n').map_or(text.len() - pos, |n| n + 1);
    }
    Some(start..pos)
}

#[test]
fn readme_tables_are_the_declared_general_keys() {
    let path = readme_path();
    let mut text = std::fs::read_to_string(&path).unwrap();
    let write = std::env::var_os("SANDHOPPER_WRITE_README").is_some();
    let mut stale = Vec::new();
    for s in GENERAL_SECTIONS {
        let h = if s.name == "robot" || s.name == "locomotion" {
            format!("## General world: `[{}]`", s.name)
        } else {
            format!("## General world: `[[{}]]`", s.name)
        };
        let range = table_range(&text, &h)
            .unwrap_or_else(|| panic!("scenes/README.md has no `{h}` heading with a table"));
        let want = schema::markdown_table(s);
        if text[range.clone()] != want {
            if write {
                text.replace_range(range, &want);
            } else {
                stale.push(format!(
                    "[[{}]]\n--- README:\n{}--- declared:\n{want}",
                    s.name, &text[range]
                ));
            }
        }
    }
    if write {
        std::fs::write(&path, &text).unwrap();
    }
    assert!(
        stale.is_empty(),
        "scenes/README.md is out of date (regenerate with SANDHOPPER_WRITE_README=1 cargo test -p sandhopper-scene --test readme_general):\n\n{}",
        stale.join("\n")
    );
}
