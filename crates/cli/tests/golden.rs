//! Golden digests and determinism of `sandhopper run`.
//!
//! For every shipped scene (`scenes/*.toml`, plus a fine-mesh variant that crosses the facet
//! kernel's parallel threshold), `sandhopper run SCENE --out DIR --json` runs twice, with
//! `RAYON_NUM_THREADS=1` and `=2`:
//!
//! 1. **Determinism (never regenerated).** `history.csv`, `summary.json` and the JSON printed on
//!    stdout must be byte-identical between the two thread counts, and stdout must equal
//!    `summary.json`. This holds whatever the physics is; a failure here is a bug (an
//!    order-dependent sum, a hash map iteration, a clock), not a reason to update anything.
//!    `summary.json` must not carry wall-clock times.
//! 2. **Golden results, readable.** Each case's `summary.json` is kept as it is written, in
//!    `tests/golden/summaries/NAME.json`, so that a diff shows which number moved; the
//!    history (thousands of rows) is kept as its SHA-256 in `tests/golden/digests.txt` beside
//!    a readable excerpt in `tests/golden/history/NAME.csv` (header, first and last rows, row
//!    count). All three must match byte for byte. When the physics changes on purpose,
//!    regenerate them with
//!
//!    ```sh
//!    SANDHOPPER_UPDATE_GOLDEN=1 cargo test --release -p sandhopper --test golden
//!    ```
//!
//!    and commit the new files with the change that explains it (see `tests/golden/README.md`).
//!
//! Runs use paths relative to the repository root (its working directory), so the digests do
//! not depend on where the repository is checked out. About 10 s in release.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn digests_path() -> PathBuf {
    repo().join("tests/golden/digests.txt")
}

fn summary_path(name: &str) -> PathBuf {
    repo().join(format!("tests/golden/summaries/{name}.json"))
}

fn excerpt_path(name: &str) -> PathBuf {
    repo().join(format!("tests/golden/history/{name}.csv"))
}

/// A readable excerpt of a history: the header, the first and the last row, and the count.
fn history_excerpt(history: &[u8]) -> String {
    let text = String::from_utf8_lossy(history);
    let lines: Vec<&str> = text.lines().collect();
    let mut s = format!(
        "# {} rows after the header; the first and the last\n",
        lines.len().saturating_sub(1)
    );
    for l in [lines.first(), lines.get(1), lines.last()]
        .into_iter()
        .flatten()
    {
        s.push_str(l);
        s.push('\n');
    }
    s
}

/// A golden case: its name, scene (relative to the repository) and extra arguments.
struct Case {
    name: String,
    scene: String,
    args: Vec<String>,
}

fn cases() -> Vec<Case> {
    let mut scenes: Vec<String> = std::fs::read_dir(repo().join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 6, "shipped scenes: {scenes:?}");
    let mut v: Vec<Case> = scenes
        .iter()
        .map(|s| Case {
            name: s.trim_end_matches(".toml").to_string(),
            scene: format!("scenes/{s}"),
            args: Vec::new(),
        })
        .collect();
    // The 3D-RFT law on the scenes whose motion leaves the normals' vertical planes (a yawed
    // drag, a tilted free hop, a meshed foot) and on the paper's hop.
    for (name, scene, yaw) in [
        ("lateral_drag_rft3d_yaw45", "lateral_drag", Some("45")),
        ("oblique_hop_rft3d", "oblique_hop", None),
        ("mesh_foot_rft3d", "mesh_foot", None),
        ("paper_vertical_rft3d", "paper_vertical", None),
    ] {
        let mut args = vec!["--set".to_string(), "medium.law=rft3d".to_string()];
        if let Some(y) = yaw {
            args.extend(["--set".to_string(), format!("stepper.yaw_deg={y}")]);
        }
        v.push(Case {
            name: name.into(),
            scene: format!("scenes/{scene}.toml"),
            args,
        });
    }
    // A flight of minutes: Phobos with the sand as strong as on Earth (the flight step grows
    // as `sqrt(9.81 / g)`).
    v.push(Case {
        name: "phobos_hop_unscaled".into(),
        scene: "scenes/phobos_hop.toml".into(),
        args: ["--set", "medium.scale_with_gravity=false"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
    });
    // More than 8192 facets: the kernel sums in parallel, which must not change a bit.
    v.push(Case {
        name: "paper_vertical_fine".into(),
        scene: "scenes/paper_vertical.toml".into(),
        args: ["--set", "stepper.subdivisions=[64,48]"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
    });
    v
}

struct Outputs {
    history: Vec<u8>,
    summary: Vec<u8>,
    stdout: Vec<u8>,
}

fn run(c: &Case, threads: usize, out: &Path) -> Outputs {
    let o = Command::new(BIN)
        .current_dir(repo())
        .env("RAYON_NUM_THREADS", threads.to_string())
        .arg("run")
        .arg(&c.scene)
        .args(&c.args)
        .arg("--out")
        .arg(out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{} with {threads} thread(s): {}",
        c.name,
        String::from_utf8_lossy(&o.stderr)
    );
    Outputs {
        history: std::fs::read(out.join("history.csv")).unwrap(),
        summary: std::fs::read(out.join("summary.json")).unwrap(),
        stdout: o.stdout,
    }
}

fn sha256(b: &[u8]) -> String {
    format!("{:x}", Sha256::digest(b))
}

/// `name file digest` lines (comments and blank lines skipped).
fn read_digests(path: &Path) -> BTreeMap<(String, String), String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            Some(((w.next()?.into(), w.next()?.into()), w.next()?.into()))
        })
        .collect()
}

fn write_digests(path: &Path, digests: &BTreeMap<(String, String), String>, cases: &[Case]) {
    let mut s = String::from(
        "# SHA-256 of the outputs of `sandhopper run SCENE [ARGS] --out DIR --json`, one line per\n\
         # case and file: NAME FILE DIGEST. Written by crates/cli/tests/golden.rs; regenerate with\n\
         #   SANDHOPPER_UPDATE_GOLDEN=1 cargo test --release -p sandhopper --test golden\n",
    );
    for c in cases.iter().filter(|c| !c.args.is_empty()) {
        s.push_str(&format!("# {}: {} {}\n", c.name, c.scene, c.args.join(" ")));
    }
    for ((name, file), d) in digests {
        s.push_str(&format!("{name} {file} {d}\n"));
    }
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, s).unwrap();
}

/// The lines of `a` and of `b` that the other lacks (a small line diff for the message).
fn changed_lines(a: &[u8], b: &[u8]) -> (String, String) {
    let (a, b) = (String::from_utf8_lossy(a), String::from_utf8_lossy(b));
    let only = |x: &str, y: &str| {
        x.lines()
            .filter(|l| !y.lines().any(|m| m == *l))
            .collect::<Vec<_>>()
            .join("\n")
    };
    (only(&a, &b), only(&b, &a))
}

#[test]
fn runs_are_deterministic_and_match_the_golden_results() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = cases();
    let mut got = BTreeMap::new();
    let mut readable = BTreeMap::new();
    for c in &cases {
        let one = run(c, 1, &tmp.path().join(format!("{}-1", c.name)));
        let two = run(c, 2, &tmp.path().join(format!("{}-2", c.name)));
        // 1. Determinism: independent of the physics, never regenerated.
        assert!(
            one.history == two.history,
            "{}: history.csv differs between 1 and 2 threads",
            c.name
        );
        assert!(
            one.summary == two.summary,
            "{}: summary.json differs between 1 and 2 threads",
            c.name
        );
        assert!(
            one.stdout == two.stdout,
            "{}: --json output differs between 1 and 2 threads",
            c.name
        );
        let printed: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
        let file: serde_json::Value = serde_json::from_slice(&one.summary).unwrap();
        assert_eq!(printed, file, "{}: stdout is not summary.json", c.name);
        let text = String::from_utf8_lossy(&one.summary).to_lowercase();
        assert!(
            !text.contains("wall") && !text.contains("elapsed"),
            "{}: summary.json carries a wall-clock time",
            c.name
        );
        assert_eq!(file["complete"], true, "{}", c.name);
        got.insert((c.name.clone(), "history.csv".into()), sha256(&one.history));
        got.insert(
            (c.name.clone(), "summary.json".into()),
            sha256(&one.summary),
        );
        readable.insert(
            c.name.clone(),
            (one.summary.clone(), history_excerpt(&one.history)),
        );
    }

    // 2. Golden results: regenerate on purpose only.
    let path = digests_path();
    if std::env::var_os("SANDHOPPER_UPDATE_GOLDEN").is_some() {
        write_digests(&path, &got, &cases);
        for (name, (summary, excerpt)) in &readable {
            for (p, bytes) in [
                (summary_path(name), summary.as_slice()),
                (excerpt_path(name), excerpt.as_bytes()),
            ] {
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(&p, bytes).unwrap();
            }
        }
        eprintln!(
            "wrote {} and the summaries and history excerpts beside it",
            path.display()
        );
        return;
    }
    let mut diffs = Vec::new();
    for (name, (summary, excerpt)) in &readable {
        for (p, bytes) in [
            (summary_path(name), summary.as_slice()),
            (excerpt_path(name), excerpt.as_bytes()),
        ] {
            match std::fs::read(&p) {
                Ok(want) if want == bytes => {}
                Ok(want) => {
                    let (gone, new) = changed_lines(&want, bytes);
                    diffs.push(format!(
                        "{}: differs\n--- golden\n{gone}\n+++ now\n{new}",
                        p.display()
                    ));
                }
                Err(_) => diffs.push(format!("{}: no golden file", p.display())),
            }
        }
    }
    let want = read_digests(&path);
    for (k, d) in &got {
        match want.get(k) {
            Some(w) if w == d => {}
            Some(w) => diffs.push(format!("{} {}: {d} (golden {w})", k.0, k.1)),
            None => diffs.push(format!("{} {}: {d} (no golden digest)", k.0, k.1)),
        }
    }
    for k in want.keys().filter(|k| !got.contains_key(*k)) {
        diffs.push(format!(
            "{} {}: golden digest for a case that no longer runs",
            k.0, k.1
        ));
    }
    assert!(
        diffs.is_empty(),
        "outputs differ from {}:\n  {}\nIf the physics changed on purpose, regenerate with \
         SANDHOPPER_UPDATE_GOLDEN=1 cargo test --release -p sandhopper --test golden",
        path.display(),
        diffs.join("\n  ")
    );
}
