//! `scenes/README.md` documents the wheel testbed's keys (`[wheel_testbed]`) in one table,
//! generated from their declarations; this test fails when it differs. Regenerate with
//! `SANDHOPPER_WRITE_README=1 cargo test -p sandhopper-scene --test readme_wheel`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_scene::scene::schema;
use sandhopper_scene::scene::wheel_testbed::WHEEL_SECTIONS;
use std::path::PathBuf;

#[test]
fn readme_table_is_the_declared_wheel_testbed_keys() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/README.md");
    let mut text = std::fs::read_to_string(&path).unwrap();
    let write = std::env::var_os("SANDHOPPER_WRITE_README").is_some();
    for s in WHEEL_SECTIONS {
        let h = format!("\n## The wheel testbed: `[{}]`\n", s.name);
        let at = text
            .find(&h)
            .expect("scenes/README.md has the testbed's heading")
            + h.len();
        let start = at + text[at..].find("\n|").expect("a table under it") + 1;
        let mut end = start;
        while text[end..].starts_with('|') {
            end += text[end..].find('\n').map_or(text.len() - end, |n| n + 1);
        }
        let want = schema::markdown_table(s);
        if text[start..end] != want {
            assert!(
                write,
                "scenes/README.md is out of date (regenerate with SANDHOPPER_WRITE_README=1 cargo test -p sandhopper-scene --test readme_wheel):\n{want}"
            );
            text.replace_range(start..end, &want);
            std::fs::write(&path, &text).unwrap();
        }
    }
}
