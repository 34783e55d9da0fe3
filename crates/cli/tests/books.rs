//! The energy books of every shipped scene close within 0.5 % of the energy put in.
//!
//! Reads the golden summaries (`tests/golden/summaries/*.json`, which `golden.rs` checks byte
//! for byte against fresh runs of every shipped scene): every `energy` table in a summary (a
//! hop's, a traverse's, a general world's, a testbed's) must have `|residual_j| <= 0.005 E`,
//! with `E` the energy put in:
//!
//! * a general world's `energy_in_j` (the kinetic energy at t = 0, the springs' at t = 0, the
//!   gravitational energy released at most, the drives' and kinematic bodies' positive work);
//! * a hopper's `spring_j` (the precompressed spring), plus `actuator_in_j` (a traverse's
//!   re-arm drive and attitude actuator) where the scene has it.
//!
//! A scene of prescribed motion (a plate dragged at constant velocity) has no energy put in:
//! its books are the sand's work alone and the residual must be zero; a stepper resting in the
//! sand has none either, and its residual is round-off ([`ROUND_OFF_J`]).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::Value;
use std::path::Path;

const SHARE: f64 = 0.005;
/// Round-off of books that sum energies of order 1 J over thousands of steps.
const ROUND_OFF_J: f64 = 1e-12;

/// Every table holding `residual_j`, with its path in the summary.
fn books<'a>(v: &'a Value, at: String, out: &mut Vec<(String, &'a Value)>) {
    match v {
        Value::Object(m) => {
            if m.contains_key("residual_j") {
                out.push((at.clone(), v));
            }
            for (k, x) in m {
                books(x, format!("{at}.{k}"), out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                books(x, format!("{at}[{i}]"), out);
            }
        }
        _ => {}
    }
}

fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64)
}

#[test]
fn every_shipped_scene_closes_its_books_within_half_a_percent() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden/summaries");
    let mut checked = 0;
    let mut failures = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        let mut found = Vec::new();
        books(&v, String::new(), &mut found);
        assert!(!found.is_empty(), "{}: no energy books", path.display());
        for (at, e) in found {
            let residual = num(e, "residual_j").unwrap();
            let put_in = num(e, "energy_in_j")
                .or_else(|| num(e, "spring_j").map(|s| s + num(e, "actuator_in_j").unwrap_or(0.0)));
            checked += 1;
            let ok = match put_in {
                Some(put_in) => residual.abs() <= SHARE * put_in + ROUND_OFF_J,
                None => residual == 0.0,
            };
            if !ok {
                failures.push(format!(
                    "{} {at}: residual {residual} J of {put_in:?} J put in",
                    path.file_name().unwrap().to_string_lossy()
                ));
            }
        }
    }
    assert!(
        checked >= files.len(),
        "{checked} books in {} files",
        files.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
