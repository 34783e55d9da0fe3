//! End-to-end tests: figures are written as valid PNG / SVG files, and bad
//! input leaves nothing behind.
#![allow(clippy::unwrap_used)]

use std::fs;
use std::path::Path;

use sandhopper_plot::{
    Heatmap, HeatmapFigure, Line, LinePlot, Markers, PlotError, heatmaps, line_plot,
};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Width and height from the IHDR chunk of a PNG file.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 24, "PNG too short");
    assert_eq!(&bytes[..8], &PNG_SIGNATURE, "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

/// Entries of `dir` (to check that no temporary files are left over).
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Alpha-like maps over beta, gamma in [-90, 90] deg on 5 deg cells.
fn rft_figure() -> HeatmapFigure {
    let n = 36;
    let centre = |i: usize| -90.0 + 5.0 * (i as f64 + 0.5);
    let grid = |f: &dyn Fn(f64, f64) -> f64| -> Vec<Vec<f64>> {
        (0..n)
            .map(|r| (0..n).map(|c| f(centre(c), centre(r))).collect())
            .collect()
    };
    let (s, c) = (|d: f64| d.to_radians().sin(), |d: f64| d.to_radians().cos());
    let alpha_z = grid(&|beta, gamma| 0.2 * c(beta) * c(gamma) + 0.05 * s(2.0 * beta));
    let alpha_x = grid(&|beta, gamma| 0.1 * s(gamma) * c(beta) - 0.02 * s(beta));
    let panel = |title: &str, label: &str, values| Heatmap {
        title: title.into(),
        x_label: "β (deg)".into(),
        y_label: "γ (deg)".into(),
        x_range: (-90.0, 90.0),
        y_range: (-90.0, 90.0),
        values,
        colorbar_label: label.into(),
    };
    HeatmapFigure {
        title: "RFT stress per unit depth".into(),
        panels: vec![
            panel("alpha_z", "alpha_z (N/cm^3)", alpha_z),
            panel("alpha_x", "alpha_x (N/cm^3)", alpha_x),
        ],
    }
}

fn hop_figure() -> LinePlot {
    let angles: Vec<f64> = (0..=18).map(|i| f64::from(i) * 5.0).collect();
    let sim = |k: f64| -> Vec<(f64, f64)> {
        angles
            .iter()
            .map(|&a| (a, k * (a.to_radians() * 2.0).sin().max(0.0) + 1.0))
            .collect()
    };
    LinePlot {
        title: "Hop height vs stepper angle".into(),
        x_label: "stepper angle (deg)".into(),
        y_label: "hop height (cm)".into(),
        x_range: None,
        y_range: None,
        lines: vec![
            Line {
                name: "simulation, loose".into(),
                points: sim(6.0),
            },
            Line {
                name: "simulation, packed".into(),
                points: sim(9.0),
            },
        ],
        markers: vec![Markers {
            name: "experiment".into(),
            points: vec![
                (15.0, 5.0, 0.6),
                (30.0, 7.9, 0.8),
                (45.0, 9.3, 0.5),
                (60.0, 8.2, 0.9),
                (75.0, 4.6, 0.0),
            ],
        }],
    }
}

#[test]
fn heatmap_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let fig = rft_figure();

    let png = dir.path().join("alpha.png");
    heatmaps(&png, &fig).unwrap();
    let bytes = fs::read(&png).unwrap();
    assert_eq!(png_size(&bytes), (1200, 520));

    let svg = dir.path().join("alpha.svg");
    heatmaps(&svg, &fig).unwrap();
    let text = fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    for needle in [
        "RFT stress per unit depth",
        "alpha_z",
        "alpha_x",
        "β (deg)",
        "γ (deg)",
        "alpha_z (N/cm^3)",
    ] {
        assert!(text.contains(needle), "SVG lacks {needle:?}");
    }
    assert_eq!(entries(dir.path()), ["alpha.png", "alpha.svg"]);

    if let Ok(out) = std::env::var("SANDHOPPER_PLOT_KEEP") {
        fs::create_dir_all(&out).unwrap();
        heatmaps(&Path::new(&out).join("heatmaps.png"), &fig).unwrap();
        heatmaps(&Path::new(&out).join("heatmaps.svg"), &fig).unwrap();
    }
}

#[test]
fn single_sequential_panel() {
    let dir = tempfile::tempdir().unwrap();
    let values: Vec<Vec<f64>> = (0..10)
        .map(|r| (0..20).map(|c| f64::from(r * c)).collect())
        .collect();
    let fig = HeatmapFigure {
        title: String::new(),
        panels: vec![Heatmap {
            title: "positive".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x_range: (0.0, 2.0),
            y_range: (0.0, 1.0),
            values,
            colorbar_label: "x y".into(),
        }],
    };
    let png = dir.path().join("one.png");
    heatmaps(&png, &fig).unwrap();
    assert_eq!(png_size(&fs::read(&png).unwrap()), (600, 520));
    if let Ok(out) = std::env::var("SANDHOPPER_PLOT_KEEP") {
        heatmaps(&Path::new(&out).join("sequential.png"), &fig).unwrap();
    }
}

#[test]
fn line_plot_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let fig = hop_figure();

    let png = dir.path().join("hop.png");
    line_plot(&png, &fig).unwrap();
    let bytes = fs::read(&png).unwrap();
    assert_eq!(png_size(&bytes), (900, 600));

    let svg = dir.path().join("hop.svg");
    line_plot(&svg, &fig).unwrap();
    let text = fs::read_to_string(&svg).unwrap();
    for needle in [
        "Hop height vs stepper angle",
        "stepper angle (deg)",
        "hop height (cm)",
        "simulation, loose",
        "experiment",
    ] {
        assert!(text.contains(needle), "SVG lacks {needle:?}");
    }
    assert_eq!(entries(dir.path()), ["hop.png", "hop.svg"]);

    if let Ok(out) = std::env::var("SANDHOPPER_PLOT_KEEP") {
        fs::create_dir_all(&out).unwrap();
        line_plot(&Path::new(&out).join("hop.png"), &fig).unwrap();
        line_plot(&Path::new(&out).join("hop.svg"), &fig).unwrap();
        let mut clipped = fig.clone();
        clipped.x_range = Some((10.0, 70.0));
        clipped.y_range = Some((2.0, 9.0));
        line_plot(&Path::new(&out).join("hop_clipped.png"), &clipped).unwrap();
    }
}

#[test]
fn line_plot_with_fixed_ranges_and_only_markers() {
    let dir = tempfile::tempdir().unwrap();
    let mut fig = hop_figure();
    fig.x_range = Some((10.0, 70.0));
    fig.y_range = Some((2.0, 9.0));
    let png = dir.path().join("clipped.png");
    line_plot(&png, &fig).unwrap();
    assert_eq!(png_size(&fs::read(&png).unwrap()), (900, 600));

    fig.lines.clear();
    fig.x_range = None;
    fig.y_range = None;
    let svg = dir.path().join("markers.svg");
    line_plot(&svg, &fig).unwrap();
    assert!(fs::metadata(&svg).unwrap().len() > 0);
}

#[test]
fn degenerate_but_valid_data_are_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let fig = HeatmapFigure {
        title: "constant".into(),
        panels: vec![Heatmap {
            values: vec![vec![0.0]],
            x_range: (0.0, 1.0),
            y_range: (-1.0, 1.0),
            ..Heatmap::default()
        }],
    };
    heatmaps(&dir.path().join("const.svg"), &fig).unwrap();
    let plot = LinePlot {
        lines: vec![Line {
            name: "single".into(),
            points: vec![(1.0, 2.0)],
        }],
        ..LinePlot::default()
    };
    line_plot(&dir.path().join("single.PNG"), &plot).unwrap();
    assert_eq!(entries(dir.path()), ["const.svg", "single.PNG"]);
}

#[test]
fn bad_extension_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("figure.pdf");
    let err = heatmaps(&target, &rft_figure()).unwrap_err();
    assert!(
        matches!(err, PlotError::UnsupportedFormat { .. }),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("figure.pdf") && msg.contains(".png") && msg.contains(".svg"),
        "{msg}"
    );

    let err = line_plot(&dir.path().join("noext"), &hop_figure()).unwrap_err();
    assert!(
        matches!(err, PlotError::UnsupportedFormat { .. }),
        "{err:?}"
    );
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn nan_data_are_rejected_without_output() {
    let dir = tempfile::tempdir().unwrap();

    let mut fig = rft_figure();
    fig.panels[1].values[3][4] = f64::NAN;
    let target = dir.path().join("alpha.png");
    let err = heatmaps(&target, &fig).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, PlotError::InvalidData { .. }), "{err:?}");
    assert!(
        msg.contains("panel 1") && msg.contains("row 3, column 4"),
        "{msg}"
    );

    let mut plot = hop_figure();
    plot.markers[0].points[2].2 = f64::INFINITY;
    let err = line_plot(&dir.path().join("hop.svg"), &plot).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("experiment") && msg.contains("point 2"),
        "{msg}"
    );

    let mut plot = hop_figure();
    plot.lines[1].points[0].1 = f64::NAN;
    let err = line_plot(&dir.path().join("hop.png"), &plot).unwrap_err();
    assert!(err.to_string().contains("simulation, packed"), "{err}");

    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
}

#[test]
fn empty_and_malformed_data_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("x.svg");

    let empty = HeatmapFigure::default();
    assert!(matches!(
        heatmaps(&target, &empty),
        Err(PlotError::InvalidData { .. })
    ));

    let mut fig = rft_figure();
    fig.panels[0].values.clear();
    assert!(heatmaps(&target, &fig).is_err());

    let mut fig = rft_figure();
    fig.panels[0].values[5].pop();
    let err = heatmaps(&target, &fig).unwrap_err();
    assert!(err.to_string().contains("row 5"), "{err}");

    let mut fig = rft_figure();
    fig.panels[0].x_range = (1.0, 1.0);
    assert!(heatmaps(&target, &fig).is_err());

    assert!(line_plot(&target, &LinePlot::default()).is_err());
    let mut plot = hop_figure();
    plot.lines[0].points.clear();
    assert!(line_plot(&target, &plot).is_err());
    let mut plot = hop_figure();
    plot.markers[0].points[0].2 = -1.0;
    assert!(line_plot(&target, &plot).is_err());
    let mut plot = hop_figure();
    plot.y_range = Some((3.0, f64::NAN));
    assert!(line_plot(&target, &plot).is_err());

    assert!(entries(dir.path()).is_empty());
}

#[test]
fn overwrites_existing_target_and_keeps_it_on_error() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("fig.png");
    fs::write(&target, b"old").unwrap();
    line_plot(&target, &hop_figure()).unwrap();
    let new = fs::read(&target).unwrap();
    assert_eq!(&new[..8], &PNG_SIGNATURE);

    let mut bad = hop_figure();
    bad.lines[0].points[0].0 = f64::NAN;
    assert!(line_plot(&target, &bad).is_err());
    assert_eq!(fs::read(&target).unwrap(), new);
    assert_eq!(entries(dir.path()), ["fig.png"]);
}

#[test]
fn missing_directory_is_an_error_without_leftovers() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("missing").join("fig.svg");
    let err = line_plot(&target, &hop_figure()).unwrap_err();
    assert!(
        matches!(err, PlotError::Draw { .. } | PlotError::Io { .. }),
        "{err:?}"
    );
    assert!(entries(dir.path()).is_empty());
}
