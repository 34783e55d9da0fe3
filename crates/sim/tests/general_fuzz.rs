//! Mutated general scenes (the shipped `[[body]]` scenes with characters, lines and numbers
//! changed) never panic: each is refused with a message naming the file or the `--set`, or
//! loads, builds and runs a few steps (a build error is an input error).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use proptest::sample::Index;
use sandhopper_scene::scene::parse_general;
use sandhopper_sim::assembly::GeneralRun;
use std::path::{Path, PathBuf};

fn scenes() -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    ["drop_box.toml", "pendulum_plow.toml", "cube_hopper.toml"]
        .iter()
        .map(|n| {
            let p = dir.join(n);
            let t = std::fs::read_to_string(&p).unwrap();
            (p, t)
        })
        .collect()
}

const NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "-1",
    "0",
    "-0.0",
    "1e6",
    "0.5",
    "\"7\"",
    "true",
    "[1, 2]",
    "[0, 0, 0]",
    "\"world\"",
    "\"cube\"",
];

/// Byte ranges of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if b[i].is_ascii_digit() && !after_word {
            let s = i;
            while i < b.len() && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'-')) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    Number(Index, Index),
    Word(Index, Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        3 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Number(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Word(a, b)),
    ]
}

const WORDS: &[&str] = &[
    "\"fixed\"",
    "\"kinematic\"",
    "\"sphere\"",
    "\"capsule\"",
    "\"prismatic\"",
    "\"spherical\"",
    "\"velocity\"",
    "\"position\"",
    "\"mesh\"",
    "\"cone\"",
    "\"shell\"",
];

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    match m {
        Mutation::DeleteLine(i) => {
            let mut l = lines;
            l.remove(i.index(l.len()));
            l.concat()
        }
        Mutation::DuplicateLine(i) => {
            let mut l = lines;
            let k = i.index(l.len());
            l.insert(k, l[k]);
            l.concat()
        }
        Mutation::Number(k, v) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[k.index(nums.len())];
            format!(
                "{}{}{}",
                &text[..s],
                NUMBERS[v.index(NUMBERS.len())],
                &text[e..]
            )
        }
        Mutation::Word(k, v) => {
            // Replace the value of a string key (`kind = "..."`, `shape = "..."`, `mode = "..."`).
            let quoted: Vec<usize> = text.match_indices("= \"").map(|(i, _)| i + 2).collect();
            if quoted.is_empty() {
                return text.to_string();
            }
            let s = quoted[k.index(quoted.len())];
            let e = text[s + 1..].find('"').map_or(text.len(), |n| s + n + 2);
            format!(
                "{}{}{}",
                &text[..s],
                WORDS[v.index(WORDS.len())],
                &text[e..]
            )
        }
    }
}

fn exercise(path: &Path, text: &str) -> Result<(), TestCaseError> {
    match parse_general(text, path, &[]) {
        Err(e) => {
            let msg = e.to_string();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            prop_assert!(msg.contains(&name), "message does not name the file: {msg}");
        }
        Ok(lg) => match GeneralRun::new(&lg) {
            Err(e) => prop_assert!(e.is_input(), "build: not an input error: {e}"),
            Ok(mut r) => {
                for _ in 0..20 {
                    let dt = r.step_size();
                    prop_assert!(dt > 0.0 && dt.is_finite(), "step {dt}");
                    r.step(dt);
                }
            }
        },
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn mutated_general_scenes_never_panic(
        which in any::<Index>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let all = scenes();
        let (path, text) = &all[which.index(all.len())];
        let mut t = text.clone();
        for m in &mutations {
            t = apply(&t, m);
        }
        exercise(path, &t)?;
    }
}
