//! The interface every validation case implements.

use crate::error::ValidateError;
use std::path::PathBuf;

/// What a case is run with.
#[derive(Debug, Clone)]
pub struct Ctx {
    /// The folder that holds `scenes/` and `validation/` (the repository's root).
    pub root: PathBuf,
    /// Run the case's fast subset (CI) instead of every trial.
    pub fast: bool,
    /// Worker threads for cases that run many trials (results identical for any count).
    pub threads: usize,
}

/// One headline error of a case: the sandbox's prediction against the measurement.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Headline {
    /// What is compared, e.g. `"drawbar_n"`, `"peak_force_n"`.
    pub quantity: String,
    /// SI unit of the quantity, e.g. `"N"`, `"m"`.
    pub unit: String,
    /// Root mean square of predicted minus measured, in `unit`.
    pub rms: f64,
    /// Mean of predicted minus measured, in `unit`.
    pub bias: f64,
    /// Pearson correlation of predicted with measured (`None` for a single value).
    pub correlation: Option<f64>,
    /// The published anchor's own RMS error on the same data, where one is published.
    pub anchor_rms: Option<f64>,
    /// The case's stated tolerance on `rms` (CI checks `rms <= tolerance`), if it has one.
    pub tolerance: Option<f64>,
    /// Number of measured points compared.
    pub n: usize,
}

/// One line of a figure: `(x, y)` points.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Series {
    pub label: String,
    pub points: Vec<[f64; 2]>,
    /// Drawn as points (measurements) rather than a line (predictions).
    pub markers: bool,
}

/// A figure of a case, measured against predicted.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Figure {
    /// File name without folder or extension, e.g. `"wheel_drawbar"`.
    pub name: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// What a case returns.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseResult {
    /// The case's section of `report.md` (tables of measured, predicted, error).
    pub markdown: String,
    pub headlines: Vec<Headline>,
    pub figures: Vec<Figure>,
    /// Everything else worth keeping, for `report.json`.
    pub details: serde_json::Value,
}

/// A validation case.
pub trait Case: Send + Sync {
    /// Short name for `--case`, e.g. `"plate-insertion"`.
    fn name(&self) -> &'static str;
    /// One line for the report and `--list`.
    fn title(&self) -> &'static str;
    /// Run it.
    fn run(&self, ctx: &Ctx) -> Result<CaseResult, ValidateError>;
}
