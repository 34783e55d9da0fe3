//! `[terrain]` through the binary: every bad heightfield and slope is refused by `check` and
//! `run` with exit 2 and a message naming the scene, the key, the file and what is allowed
//! (and `run` writes nothing); a hopper that leaves a heightfield's extent stops cleanly with
//! the stop reason `left the terrain`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

/// The paper's hopper, free, tilted 15 deg (it travels 7 cm to its apex), to landing.
const HOPPER: &str = r#"
[scene]
name = "terrain_case"
[medium]
law = "rft"
[body]
mass_kg = 0.074
[stepper]
mass_kg = 0.016
subdivisions = [8, 6]
[hopper]
spring_stiffness_n_per_m = 1025.0
precompression_m = 0.037
launch_tilt_deg = 15.0
guide = "free"
[stop]
at = "landing"
"#;

fn sandhopper(args: &[&str], dir: &Path) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run sandhopper")
}

/// A scene `[terrain]` table plus files, written to a temporary directory.
fn setup(terrain: &str, files: &[(&str, Vec<u8>)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("scene.toml"),
        format!("{HOPPER}\n[terrain]\n{terrain}\n"),
    )
    .unwrap();
    for (name, bytes) in files {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    dir
}

fn png(width: u32, height: u32, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut e = png::Encoder::new(&mut out, width, height);
        e.set_color(png::ColorType::Grayscale);
        e.set_depth(depth);
        let mut w = e.write_header().unwrap();
        w.write_image_data(data).unwrap();
    }
    out
}

/// `check` and `run` both exit 2 with every word in stderr, and `run` writes no output.
fn refused(terrain: &str, files: &[(&str, Vec<u8>)], words: &[&str]) {
    let dir = setup(terrain, files);
    for cmd in [
        &["check", "scene.toml"][..],
        &["run", "scene.toml", "--out", "out"][..],
    ] {
        let o = sandhopper(cmd, dir.path());
        let err = String::from_utf8_lossy(&o.stderr);
        if std::env::var_os("SANDHOPPER_SHOW_MESSAGES").is_some() {
            eprintln!("{terrain:?} -> {err}");
        }
        assert_eq!(o.status.code(), Some(2), "{cmd:?} {terrain}: {err}");
        for w in words {
            assert!(err.contains(w), "{cmd:?} {terrain}: `{w}` not in: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!dir.path().join("out").exists(), "run wrote output");
}

fn csv(rows: &[&str]) -> Vec<u8> {
    rows.join("\n").into_bytes()
}

const HF: &str = "heightfield_file = \"h.csv\"\ncell_size_m = 0.1";

#[test]
fn slope_of_90_degrees_or_more_is_refused() {
    for s in ["90", "95.5", "-1"] {
        refused(
            &format!("slope_deg = {s}"),
            &[],
            &["scene.toml", "terrain.slope_deg", "[0, 90)"],
        );
    }
}

#[test]
fn missing_heightfield_file() {
    refused(
        HF,
        &[],
        &[
            "scene.toml",
            "terrain.heightfield_file",
            "h.csv",
            "cannot read",
        ],
    );
}

#[test]
fn ragged_csv() {
    let f = csv(&["0,0,0", "0,0", "0,0,0"]);
    refused(
        HF,
        &[("h.csv", f)],
        &[
            "terrain.heightfield_file",
            "h.csv",
            "line 2",
            "same number",
            "ragged",
        ],
    );
}

#[test]
fn non_finite_and_non_numeric_heights() {
    for bad in ["nan", "inf", "-inf", "abc", ""] {
        let f = csv(&["0,0,0", &format!("0,{bad},0"), "0,0,0"]);
        refused(
            HF,
            &[("h.csv", f)],
            &[
                "terrain.heightfield_file",
                "line 2, column 2",
                "heights in metres",
            ],
        );
    }
}

#[test]
fn heightfield_smaller_than_2_by_2() {
    for rows in [
        &["0,0,0"][..],
        &["0", "0", "0"][..],
        &["# only a comment"][..],
    ] {
        refused(
            HF,
            &[("h.csv", csv(rows))],
            &["terrain.heightfield_file", "too small", "at least 2 x 2"],
        );
    }
}

#[test]
fn heightfield_too_small_for_the_run() {
    // 3 x 3 nodes 1 cm apart: 2 cm square, the 8 x 6 cm plate does not fit on it.
    let t = "heightfield_file = \"h.csv\"\ncell_size_m = 0.01";
    refused(
        t,
        &[("h.csv", csv(&["0,0,0", "0,0,0", "0,0,0"]))],
        &[
            "terrain.heightfield_file",
            "too small for the run",
            "stepper",
            "origin_m",
        ],
    );
}

#[test]
fn unreadable_and_wrong_depth_png() {
    let t = "heightfield_file = \"h.png\"\ncell_size_m = 0.1\npng_height_scale_m = 0.05";
    refused(
        t,
        &[("h.png", b"not a png at all".to_vec())],
        &["terrain.heightfield_file", "h.png", "not a readable PNG"],
    );
    let eight = png(4, 4, png::BitDepth::Eight, &[0u8; 16]);
    refused(
        t,
        &[("h.png", eight)],
        &["terrain.heightfield_file", "8-bit", "16-bit grayscale"],
    );
}

#[test]
fn keys_that_go_together() {
    refused(
        "cell_size_m = 0.1",
        &[],
        &[
            "terrain.cell_size_m",
            "only together with terrain.heightfield_file",
        ],
    );
    refused(
        "heightfield_file = \"h.csv\"",
        &[("h.csv", csv(&["0,0", "0,0"]))],
        &["terrain.cell_size_m", "(missing)"],
    );
    refused(
        "heightfield_file = \"h.png\"\ncell_size_m = 0.1",
        &[],
        &["terrain.png_height_scale_m", "(missing)"],
    );
    refused(
        "heightfield_file = \"h.txt\"\ncell_size_m = 0.1",
        &[],
        &["terrain.heightfield_file", ".csv", ".png"],
    );
    refused(
        &format!("{HF}\npng_height_scale_m = 1.0"),
        &[],
        &["terrain.png_height_scale_m", "with a .csv"],
    );
}

/// A 16-bit PNG ramp and the same heights as CSV give the same run (the PNG's `v / 65535 *
/// scale` with `v` a multiple of 65535 / 5 is exact in both).
#[test]
fn png_and_csv_heightfields_agree() {
    let (n, c) = (21usize, 0.05);
    let levels: Vec<u16> = (0..n * n).map(|k| ((k % n) % 6) as u16 * 13107).collect();
    let bytes: Vec<u8> = levels.iter().flat_map(|v| v.to_be_bytes()).collect();
    let scale = 0.005;
    let rows: Vec<String> = (0..n)
        .map(|j| {
            (0..n)
                .map(|i| format!("{:?}", f64::from(levels[j * n + i]) / 65535.0 * scale))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    let dir = setup(
        &format!("heightfield_file = \"h.png\"\ncell_size_m = {c}\npng_height_scale_m = {scale}"),
        &[
            (
                "h.png",
                png(n as u32, n as u32, png::BitDepth::Sixteen, &bytes),
            ),
            ("h.csv", rows.join("\n").into_bytes()),
        ],
    );
    let a = sandhopper(&["run", "scene.toml", "--out", "a"], dir.path());
    assert_eq!(
        a.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&a.stderr)
    );
    std::fs::write(
        dir.path().join("csv.toml"),
        format!("{HOPPER}\n[terrain]\nheightfield_file = \"h.csv\"\ncell_size_m = {c}\n"),
    )
    .unwrap();
    let b = sandhopper(&["run", "csv.toml", "--out", "b"], dir.path());
    assert_eq!(
        b.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&b.stderr)
    );
    let ha = std::fs::read_to_string(dir.path().join("a/history.csv")).unwrap();
    let hb = std::fs::read_to_string(dir.path().join("b/history.csv")).unwrap();
    assert_eq!(ha, hb);
}

/// The tilted hop on a 30 cm square of flat heightfield lands outside it: the run stops there
/// with `left the terrain`, exit 0, a complete summary.
#[test]
fn leaving_the_heightfield_stops_cleanly() {
    let row = ["0"; 7].join(",");
    let rows: Vec<&str> = (0..7).map(|_| row.as_str()).collect();
    let dir = setup(
        "heightfield_file = \"h.csv\"\ncell_size_m = 0.05",
        &[("h.csv", csv(&rows))],
    );
    let o = sandhopper(&["run", "scene.toml", "--out", "out"], dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["stop_reason"], "left the terrain", "{s}");
    assert_eq!(s["complete"], true);
    // It got past its apex (7 cm out) before the edge at 15 cm (body box half-size 5 cm).
    assert!(s["apex_time_s"].is_number(), "{s}");
}

/// The footprint keys (`terrain.footprints` and the grid it carries over a plane).
#[test]
fn footprint_keys_are_checked() {
    refused(
        "footprints = true",
        &[],
        &["terrain.footprints", "[traverse]"],
    );
    refused(
        "footprint_cell_m = 0.01",
        &[],
        &[
            "terrain.footprint_cell_m",
            "only together with terrain.footprints = true",
        ],
    );
    let traverse = "\n[traverse]\nhops = 1";
    refused(
        &format!(
            "footprints = true\nfootprint_cell_m = 0.0001\nfootprint_half_size_m = 1.0{traverse}"
        ),
        &[],
        &["terrain.footprint_cell_m", "4096 x 4096", "20001"],
    );
    refused(
        &format!("{HF}\nfootprints = true\nfootprint_half_size_m = 1.0{traverse}"),
        &[("h.csv", csv(&["0,0", "0,0"]))],
        &["terrain.footprint_half_size_m", "heightfield_file"],
    );
    for bad in ["0", "90", "-5"] {
        refused(
            &format!("footprints = true\nfootprint_repose_deg = {bad}{traverse}"),
            &[],
            &["terrain.footprint_repose_deg"],
        );
    }
    // A grid smaller than the plate: refused when the world is built, naming the key.
    let dir = setup(
        &format!("footprints = true\nfootprint_half_size_m = 0.01{traverse}"),
        &[],
    );
    for cmd in [&["check"][..], &["run"][..]] {
        let args: Vec<&str> = cmd
            .iter()
            .copied()
            .chain(["scene.toml", "--set", "stop.at=settle"])
            .collect();
        let o = sandhopper(&args, dir.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        for w in ["terrain.footprint_half_size_m", "holds the stepper"] {
            assert!(err.contains(w), "`{w}` not in: {err}");
        }
    }
}
