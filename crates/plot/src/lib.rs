//! Static figures for sandhopper, written as PNG or SVG.
//!
//! Two figure kinds are provided; the output format is chosen from the file
//! extension of the target path (`.png` or `.svg`, case-insensitive, anything
//! else is a [`PlotError::UnsupportedFormat`]):
//!
//! * [`heatmaps`] draws one or more heat maps side by side (for example the
//!   `alpha_z` and `alpha_x` maps of Li et al. 2013, Fig. 2, over the
//!   intruder angles beta and gamma). Each panel has its own title, labelled
//!   axes with ticks, and a colour bar with ticks and a label. Data with both
//!   signs use a blue-white-red diverging colour map symmetric about zero;
//!   one-signed data use a sequential (viridis-like) map over their range.
//!   A PNG is 600 x 520 px per panel (1200 x 520 px for two panels).
//! * [`line_plot`] draws lines (one distinct colour each) together with
//!   measured points drawn as filled squares with vertical error bars (for
//!   example simulated hop height vs. stepper angle next to the measured
//!   points of the paper's Fig. 11, or parameter sweeps). It has a title,
//!   labelled axes with ticks and grid lines, and a legend placed in the
//!   emptiest corner. Axis ranges are taken from the data with a 5 % margin
//!   unless given; data outside a given range are clipped. A PNG is
//!   900 x 600 px.
//!
//! Files are written atomically: the figure is drawn into a hidden temporary
//! file in the target's directory (`.NAME.tmp-PID-N.png`) that is renamed
//! over the target only when drawing succeeded. On any error the temporary
//! file is removed and the target is left untouched.
//!
//! All input is validated before anything is written: empty figures or
//! series, ragged heat-map rows, non-finite values and empty or inverted
//! ranges are reported as [`PlotError::InvalidData`] naming the offending
//! panel or series.
//!
//! Text is rendered with the embedded DejaVu Sans font (registered with
//! plotters once per process), so no system fonts are needed.

mod colormap;
mod heatmap;
mod line;
mod output;
mod ticks;

use std::path::PathBuf;

pub use heatmap::heatmaps;
pub use line::line_plot;

/// Errors of the figure functions. Every variant names the target path.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The target's extension is not one of the supported output formats.
    #[error("cannot write figure {}: unsupported file extension (allowed: {allowed})", .path.display())]
    UnsupportedFormat {
        /// The requested target path.
        path: PathBuf,
        /// The allowed extensions, e.g. `".png, .svg"`.
        allowed: &'static str,
    },
    /// The figure data are unusable (empty, non-finite, ragged, bad range).
    #[error("invalid data for figure {}: {series}: {reason}", .path.display())]
    InvalidData {
        /// The requested target path.
        path: PathBuf,
        /// Which part of the figure is at fault (panel or series name).
        series: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The drawing backend or the font renderer failed.
    #[error("drawing figure {} failed: {reason}", .path.display())]
    Draw {
        /// The requested target path.
        path: PathBuf,
        /// The backend's error message.
        reason: String,
    },
    /// Renaming the temporary file over the target (or a similar file
    /// operation) failed.
    #[error("file error for figure {}: {source}", .path.display())]
    Io {
        /// The file the operation was about.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// A figure made of heat-map panels placed side by side.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeatmapFigure {
    /// Figure title drawn above all panels (may be empty).
    pub title: String,
    /// The panels, left to right. Must not be empty.
    pub panels: Vec<Heatmap>,
}

/// One heat-map panel.
///
/// The grid of cells spans `x_range` and `y_range` exactly: with `nx`
/// columns, column `j` covers `[x0 + j dx, x0 + (j + 1) dx]` where
/// `dx = (x1 - x0) / nx`, and likewise for rows. If your values are samples
/// at grid points including both ends, widen the ranges by half a step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Heatmap {
    /// Panel title.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Horizontal extent of the cell grid, `x_range.0 < x_range.1`.
    pub x_range: (f64, f64),
    /// Vertical extent of the cell grid, `y_range.0 < y_range.1`.
    pub y_range: (f64, f64),
    /// Cell values: `values[row][col]`, rows from `y_range.0` upward,
    /// columns from `x_range.0` rightward. All rows must have equal,
    /// non-zero length and all values must be finite.
    pub values: Vec<Vec<f64>>,
    /// Label of the colour bar.
    pub colorbar_label: String,
}

/// A line plot with optional measured points with error bars.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinePlot {
    /// Plot title (may be empty).
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Horizontal axis range; `None` fits the data with a small margin.
    pub x_range: Option<(f64, f64)>,
    /// Vertical axis range (including error bars); `None` fits the data
    /// with a small margin.
    pub y_range: Option<(f64, f64)>,
    /// Lines, each in its own colour.
    pub lines: Vec<Line>,
    /// Point sets drawn as squares with vertical error bars.
    pub markers: Vec<Markers>,
}

/// A polyline series of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Line {
    /// Legend entry (an empty name is left out of the legend).
    pub name: String,
    /// `(x, y)` points, joined in the given order. Must not be empty.
    pub points: Vec<(f64, f64)>,
}

/// A set of measured points of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Markers {
    /// Legend entry (an empty name is left out of the legend).
    pub name: String,
    /// `(x, y, error half-width)`; a half-width of 0 draws no error bar,
    /// negative half-widths are an error. Must not be empty.
    pub points: Vec<(f64, f64, f64)>,
}
