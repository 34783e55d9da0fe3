//! README's measured tables agree with the commands that measure them:
//! `tools/readme_tables.py --check` runs this build's binary for the cheap rows (the gravity
//! table, the reduced-model fits: a few seconds) and compares every cell but the wall times;
//! the 3-D fits (about 10 s each) are checked for their place and width only. Regenerate all
//! with `python3 tools/readme_tables.py` after a change that moves a figure.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

#[test]
fn readme_tables_are_what_the_commands_print() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = Command::new("python3")
        .arg(root.join("tools/readme_tables.py"))
        .args(["--check", "--bin", BIN])
        .output();
    let out = match out {
        Ok(o) => o,
        Err(e) => panic!("cannot run python3 (needed for tools/readme_tables.py): {e}"),
    };
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
