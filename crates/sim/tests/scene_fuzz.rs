//! Random mutations of the shipped scenes' text fed to `scene::parse` and `world::build`: they
//! may refuse the text (that is what they are for) but must never panic, and every refusal must
//! be a user-input error that names the scene file or the `--set` argument.
//!
//! Mutations: delete, insert or replace characters; duplicate, delete or swap lines; replace a
//! number by NaN, infinities, huge, tiny, negative or out-of-range values; drop a section.
//! Plus random `--set` overrides of every known key. About 300 cases each (release: seconds).
//! `SANDHOPPER_FUZZ_SHOW=1` prints what each case got (`-- --nocapture`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use proptest::sample::Index;
use sandhopper_scene::scene;
use sandhopper_sim::world;
use std::path::{Path, PathBuf};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// The shipped scenes: path and text.
fn shipped() -> Vec<(PathBuf, String)> {
    let mut v: Vec<(PathBuf, String)> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let t = std::fs::read_to_string(&p).unwrap();
            (p, t)
        })
        // General scenes (`[[body]]`) have their own fuzz test (`general_fuzz.rs`).
        .filter(|(_, t)| !scene::is_general(t))
        // The wheel testbed (`[wheel_testbed]`) is tested in `wheel_testbed.rs`.
        .filter(|(_, t)| !scene::is_wheel_testbed(t))
        .collect();
    v.sort();
    assert!(v.len() >= 6, "shipped scenes: {v:?}");
    v
}

const CHARS: &[char] = &[
    '[', ']', '"', '\'', '=', '\n', '.', '-', '+', 'e', '0', '9', '#', ',', '{', '}', ' ', '_',
    'x', '\t', '\\', 'é', '\u{0}', '\u{feff}',
];

const NUMBERS: &[&str] = &[
    "nan",
    "+nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e300",
    "1e-320",
    "-1",
    "0",
    "-0.0",
    "99999999999999999999",
    "18446744073709551615",
    "2000",
    "2001",
    "-5",
    "1e6",
    "0.5",
    "\"7\"",
    "true",
    "[1, 2]",
];

#[derive(Debug, Clone)]
enum Mutation {
    Delete(Index),
    Insert(Index, Index),
    Replace(Index, Index),
    DuplicateLine(Index),
    DeleteLine(Index),
    SwapLines(Index, Index),
    Number(Index, Index),
    DropSection(Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<Index>().prop_map(Mutation::Delete),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Insert(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Replace(a, b)),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        // Numbers are where most bad input lives: weigh them up.
        3 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Number(a, b)),
        1 => any::<Index>().prop_map(Mutation::DropSection),
    ]
}

/// Byte ranges of the numbers in `text` (runs of digits with sign, dot, exponent).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || ((b[i] == b'-' || b[i] == b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || b[i] == b'.'
                    || b[i] == b'e'
                    || b[i] == b'E'
                    || ((b[i] == b'-' || b[i] == b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &str, m: &Mutation) -> String {
    let chars: Vec<char> = text.chars().collect();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    match m {
        Mutation::Delete(i) if !chars.is_empty() => {
            let mut c = chars;
            c.remove(i.index(c.len()));
            c.into_iter().collect()
        }
        Mutation::Insert(i, ch) => {
            let mut c = chars;
            let at = i.index(c.len() + 1);
            c.insert(at, CHARS[ch.index(CHARS.len())]);
            c.into_iter().collect()
        }
        Mutation::Replace(i, ch) if !chars.is_empty() => {
            let mut c = chars;
            let at = i.index(c.len());
            c[at] = CHARS[ch.index(CHARS.len())];
            c.into_iter().collect()
        }
        Mutation::DuplicateLine(i) if !lines.is_empty() => {
            let mut l = lines;
            let k = i.index(l.len());
            l.insert(k, l[k]);
            l.concat()
        }
        Mutation::DeleteLine(i) if !lines.is_empty() => {
            let mut l = lines;
            l.remove(i.index(l.len()));
            l.concat()
        }
        Mutation::SwapLines(a, b) if !lines.is_empty() => {
            let mut l = lines;
            let (x, y) = (a.index(l.len()), b.index(l.len()));
            l.swap(x, y);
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
        Mutation::DropSection(k) => {
            let starts: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| l.trim_start().starts_with('['))
                .map(|(i, _)| i)
                .collect();
            if starts.is_empty() {
                return text.to_string();
            }
            let j = k.index(starts.len());
            let from = starts[j];
            let to = starts.get(j + 1).copied().unwrap_or(lines.len());
            let mut l = lines;
            l.drain(from..to);
            l.concat()
        }
        _ => text.to_string(),
    }
}

/// Parse and build; refusals must be input errors naming the file or the `--set`.
fn exercise(path: &Path, text: &str, sets: &[String]) -> Result<(), TestCaseError> {
    let show = std::env::var_os("SANDHOPPER_FUZZ_SHOW").is_some();
    match scene::parse(text, path, sets) {
        Err(e) => {
            if show {
                eprintln!("refused: {e}");
            }
            // A `SceneError` is an input error by its type (exit code 2).
            let msg = e.to_string();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            prop_assert!(
                msg.contains(&name) || msg.starts_with("--set "),
                "message names neither the file nor --set: {msg}"
            );
        }
        Ok(ls) => {
            // A plate of 2000 x 2000 cells is valid but takes long to build; the facet count
            // is not what this test is about.
            let [nw, nh] = ls.scene.stepper.geometry.subdivisions;
            if nw * nh > 100_000 {
                return Ok(());
            }
            let built = world::build(&ls);
            if show {
                eprintln!(
                    "accepted{}",
                    built
                        .as_ref()
                        .err()
                        .map(|e| format!(", not built: {e}"))
                        .unwrap_or_default()
                );
            }
            if let Err(e) = built {
                prop_assert!(e.is_input(), "world::build: not an input error: {e}");
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenes_never_panic(
        which in any::<Index>(),
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let scenes = shipped();
        let (path, text) = &scenes[which.index(scenes.len())];
        let mut t = text.clone();
        for m in &mutations {
            t = apply(&t, m);
        }
        exercise(path, &t, &[])?;
    }

    #[test]
    fn random_overrides_never_panic(
        which in any::<Index>(),
        sets in prop::collection::vec((any::<Index>(), any::<Index>(), any::<Index>()), 1..4),
    ) {
        let scenes = shipped();
        let (path, text) = &scenes[which.index(scenes.len())];
        let keys: Vec<(&str, &str)> = scene::SETTABLE_SECTIONS
            .iter()
            .flat_map(|s| scene::keys_of(s).iter().map(move |k| (*s, *k)))
            .collect();
        let values: Vec<&str> = NUMBERS
            .iter()
            .copied()
            .chain(["", "mesh", "plate", "paper", "custom", "free", "[0, 0, 1]", "[1e9, 0, 0]", "{ a = 1 }", "\"x\"", "meshes/wedge_foot.stl", "nope.obj"])
            .collect();
        let sets: Vec<String> = sets
            .iter()
            .map(|(k, v, bad)| {
                let (s, key) = keys[k.index(keys.len())];
                let value = values[v.index(values.len())];
                // Now and then a key that does not exist or no `=`.
                match bad.index(20) {
                    0 => format!("{s}.{key}_typo={value}"),
                    1 => format!("{s}.{key}"),
                    _ => format!("{s}.{key}={value}"),
                }
            })
            .collect();
        exercise(path, text, &sets)?;
    }
}

#[test]
fn numbers_finds_the_numbers() {
    let t = "a = 1.5\nb = [-2, 3e-5]\nname_2 = \"x\"\n";
    let n: Vec<&str> = numbers(t).iter().map(|&(s, e)| &t[s..e]).collect();
    assert_eq!(n, ["1.5", "-2", "3e-5"]);
}

#[test]
fn shipped_scenes_parse_and_build() {
    for (path, text) in shipped() {
        let ls = scene::parse(&text, &path, &[]).unwrap();
        world::build(&ls).unwrap();
    }
}
