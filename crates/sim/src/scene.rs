//! Scene files (TOML): what a run simulates. Every key, its unit, default and allowed range is
//! documented in `scenes/README.md`; unknown keys are errors.
//!
//! Conventions: world `+z` up, SI units; angles in degrees only here, at the edge where people
//! type them (`*_deg`), radians everywhere inside.
//!
//! `stepper.slope_deg` is the seed paper's `phi`: 90 is a horizontal plate, smaller values tilt
//! it about the world `y` axis (attack angle `beta = 90 - phi` from horizontal), its lower edge
//! towards `+x`.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use crate::SimError;

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    #[serde(default)]
    pub scene: SceneInfo,
    #[serde(default)]
    pub world: World,
    #[serde(default)]
    pub medium: Medium,
    /// The hopper body (needs `[hopper]`).
    #[serde(default)]
    pub body: Option<Body>,
    pub stepper: Stepper,
    /// Joins body and stepper with the spring mechanism.
    #[serde(default)]
    pub hopper: Option<Hopper>,
    /// Prescribed motion of the stepper (drag tests).
    #[serde(default)]
    pub motion: Option<Motion>,
    #[serde(default)]
    pub solver: Solver,
    #[serde(default)]
    pub stop: Stop,
    #[serde(default)]
    pub output: Output,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SceneInfo {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct World {
    /// Magnitude of gravity along `-z`, m/s^2 (>= 0).
    #[serde(default = "d_g")]
    pub gravity_m_per_s2: f64,
}
fn d_g() -> f64 {
    9.81
}
impl Default for World {
    fn default() -> Self {
        World {
            gravity_m_per_s2: d_g(),
        }
    }
}

/// Sand law of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LawName {
    /// Per-facet quasi-static RFT (Li et al. 2013).
    Rft,
    /// The seed paper's lumped Eq. 5 on the stepper's lowest point (elastic).
    Paper,
    /// Per-facet RFT plus the inertial term of Agarwal et al. 2021.
    DynamicRft,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Medium {
    #[serde(default = "d_law")]
    pub law: LawName,
    /// `generic`, `lp-poppy`, `cp-poppy` or `custom` (then `custom_coefficients`).
    #[serde(default = "d_coef")]
    pub coefficients: String,
    /// Nine numbers, N/cm^3, order A00 A10 B11 B01 B-11 C11 C01 C-11 D10.
    #[serde(default)]
    pub custom_coefficients: Option<Vec<f64>>,
    /// Scaling factor of the medium (silica sand of the paper: 2.0), >= 0.
    #[serde(default = "d_zeta")]
    pub zeta: f64,
    /// Height of the free surface, m.
    #[serde(default)]
    pub surface_z_m: f64,
    /// Bulk density, kg/m^3 (dynamic-rft only).
    #[serde(default = "d_rho")]
    pub density_kg_per_m3: f64,
    /// Inertial coefficient (dynamic-rft only).
    #[serde(default = "d_lambda")]
    pub lambda: f64,
}
fn d_law() -> LawName {
    LawName::Rft
}
fn d_coef() -> String {
    "generic".into()
}
fn d_zeta() -> f64 {
    2.0
}
fn d_rho() -> f64 {
    1600.0
}
fn d_lambda() -> f64 {
    1.0
}
impl Default for Medium {
    fn default() -> Self {
        Medium {
            law: d_law(),
            coefficients: d_coef(),
            custom_coefficients: None,
            zeta: d_zeta(),
            surface_z_m: 0.0,
            density_kg_per_m3: d_rho(),
            lambda: d_lambda(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// Full side lengths of the body's box, m (> 0): inertia, drawing and sand contact.
    #[serde(default = "d_body_size")]
    pub size_m: [f64; 3],
}
fn d_body_size() -> [f64; 3] {
    [0.10, 0.10, 0.04]
}

/// Stepper geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// A flat plate `width x height x thickness`, tilted by `slope_deg`.
    Plate,
    /// A mesh file (STL or OBJ).
    Mesh,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stepper {
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    #[serde(default = "d_shape")]
    pub shape: Shape,
    /// Plate width `w` (along world y), m.
    #[serde(default = "d_w")]
    pub width_m: f64,
    /// Plate height `h0` (the side that tilts, along x when horizontal), m.
    #[serde(default = "d_h")]
    pub height_m: f64,
    /// Plate thickness `b`, m.
    #[serde(default = "d_b")]
    pub thickness_m: f64,
    /// Facets of the plate: divisions along width and height (each face of the box).
    #[serde(default = "d_sub")]
    pub subdivisions: [usize; 2],
    /// Mesh file, relative to the scene file (shape = "mesh").
    #[serde(default)]
    pub mesh_file: Option<String>,
    /// Factor from file units to metres (0.001 for millimetres).
    #[serde(default = "d_one")]
    pub mesh_scale: f64,
    /// The paper's `phi`, deg in [0, 90]: 90 = horizontal plate.
    #[serde(default = "d_slope")]
    pub slope_deg: f64,
    /// Turn of the stepper (and hopper) about the vertical, deg.
    #[serde(default)]
    pub yaw_deg: f64,
    /// Depth of the stepper's lowest point below the surface at t = 0, m (negative: above).
    #[serde(default = "d_z0")]
    pub initial_sinkage_m: f64,
    /// Initial velocity of the stepper (and the whole hopper), m/s.
    #[serde(default)]
    pub initial_velocity_m_per_s: [f64; 3],
}
fn d_shape() -> Shape {
    Shape::Plate
}
fn d_w() -> f64 {
    0.08
}
fn d_h() -> f64 {
    0.06
}
fn d_b() -> f64 {
    0.004
}
fn d_sub() -> [usize; 2] {
    [8, 6]
}
fn d_one() -> f64 {
    1.0
}
fn d_slope() -> f64 {
    90.0
}
fn d_z0() -> f64 {
    0.001
}

/// How the hopper body may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Guide {
    /// Vertical translation only, as the paper's one-dimensional model (and rig).
    Vertical,
    /// Free in all six degrees of freedom.
    Free,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hopper {
    /// `ks`, N/m (> 0).
    pub spring_stiffness_n_per_m: f64,
    /// `cs`, N s/m (>= 0).
    #[serde(default)]
    pub damping_n_s_per_m: f64,
    /// `d`, initial compression of the spring, m (>= 0, < natural length).
    pub precompression_m: f64,
    /// Distance from the stepper's origin to the body's centre of mass along the hopper axis
    /// at natural length, m (> precompression).
    #[serde(default = "d_nat")]
    pub natural_length_m: f64,
    /// Lock the spring when it reaches its natural length (the paper's mechanism).
    #[serde(default = "d_true")]
    pub lock_at_natural_length: bool,
    /// Tilt of the hopper axis from the vertical at launch, deg in (-90, 90).
    #[serde(default)]
    pub launch_tilt_deg: f64,
    /// Direction of the tilt (the axis leans towards this azimuth from +x), deg.
    #[serde(default)]
    pub launch_azimuth_deg: f64,
    #[serde(default = "d_guide")]
    pub guide: Guide,
}
fn d_nat() -> f64 {
    0.08
}
fn d_true() -> bool {
    true
}
fn d_guide() -> Guide {
    Guide::Vertical
}

/// A stepper moved at constant velocity (kinematic), e.g. a drag test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// Velocity of the stepper, m/s.
    pub velocity_m_per_s: [f64; 3],
    /// Mean force is reported over `[average_from_s, end]`.
    #[serde(default)]
    pub average_from_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    /// Step while a body is in or near the sand or the spring is free, s.
    #[serde(default = "d_dtc")]
    pub dt_contact_s: f64,
    /// Step in free flight (gravity only, spring locked), s.
    #[serde(default = "d_dtf")]
    pub dt_flight_s: f64,
    /// Distance above the surface within which a body counts as near the sand, m.
    #[serde(default = "d_margin")]
    pub flight_margin_m: f64,
    /// Rapier solver iterations per step (1: the sand force is recomputed every step).
    #[serde(default = "d_iter")]
    pub iterations: usize,
}
fn d_dtc() -> f64 {
    1e-5
}
fn d_dtf() -> f64 {
    2e-4
}
fn d_margin() -> f64 {
    0.005
}
fn d_iter() -> usize {
    1
}
impl Default for Solver {
    fn default() -> Self {
        Solver {
            dt_contact_s: d_dtc(),
            dt_flight_s: d_dtf(),
            flight_margin_m: d_margin(),
            iterations: d_iter(),
        }
    }
}

/// When a run ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopAt {
    /// Apex of the first hop (body centre of mass, after the lock).
    Apex,
    /// The first landing after the apex: a body back at the surface.
    Landing,
    /// At rest in the sand after landing (speeds below `settle_speed_m_per_s`).
    Settle,
    /// At `t_max_s`.
    Time,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    #[serde(default = "d_stop")]
    pub at: StopAt,
    /// Hard end of the run, s (> 0).
    #[serde(default = "d_tmax")]
    pub t_max_s: f64,
    #[serde(default = "d_settle")]
    pub settle_speed_m_per_s: f64,
}
fn d_stop() -> StopAt {
    StopAt::Apex
}
fn d_tmax() -> f64 {
    3.0
}
fn d_settle() -> f64 {
    1e-3
}
impl Default for Stop {
    fn default() -> Self {
        Stop {
            at: d_stop(),
            t_max_s: d_tmax(),
            settle_speed_m_per_s: d_settle(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Sampling interval of the time series while a body is near the sand, s.
    #[serde(default = "d_hdt")]
    pub history_dt_s: f64,
    /// Sampling interval in free flight, s.
    #[serde(default = "d_hfdt")]
    pub history_flight_dt_s: f64,
}
fn d_hdt() -> f64 {
    1e-4
}
fn d_hfdt() -> f64 {
    2e-3
}
impl Default for Output {
    fn default() -> Self {
        Output {
            history_dt_s: d_hdt(),
            history_flight_dt_s: d_hfdt(),
        }
    }
}

/// A scene with the file it came from (for messages and relative mesh paths).
#[derive(Debug, Clone)]
pub struct LoadedScene {
    pub scene: Scene,
    pub path: PathBuf,
}

impl LoadedScene {
    /// Directory that relative paths in the scene refer to.
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }
}

/// Read a scene file, apply `--set key=value` overrides, validate.
pub fn load(path: &Path, overrides: &[String]) -> Result<LoadedScene, SimError> {
    let text = std::fs::read_to_string(path).map_err(|e| SimError::SceneRead {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    parse(&text, path, overrides)
}

/// Parse scene text (named `path` in messages), apply overrides, validate.
pub fn parse(text: &str, path: &Path, overrides: &[String]) -> Result<LoadedScene, SimError> {
    // First the file as written, so that errors carry its line and column.
    let _: Scene = toml::from_str(text).map_err(|e| toml_error(path, text, &e))?;
    let mut table: toml::Table = toml::from_str(text).map_err(|e| toml_error(path, text, &e))?;
    for o in overrides {
        apply_override(&mut table, o)?;
    }
    let scene: Scene = if overrides.is_empty() {
        toml::from_str(text).map_err(|e| toml_error(path, text, &e))?
    } else {
        Scene::deserialize(toml::Value::Table(table)).map_err(|e| SimError::Override {
            spec: overrides.join(" "),
            reason: e.message().to_string(),
        })?
    };
    scene.validate(path)?;
    Ok(LoadedScene {
        scene,
        path: path.to_path_buf(),
    })
}

fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> SimError {
    let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((0, 0));
    SimError::SceneSyntax {
        path: path.to_path_buf(),
        line,
        column,
        reason: e.message().trim().to_string(),
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |i| before.len() - i - 1)
        + 1;
    (line, column)
}

/// Every key that `--set` may name (dotted), for messages and checks.
pub const SETTABLE_SECTIONS: &[&str] = &[
    "scene", "world", "medium", "body", "stepper", "hopper", "motion", "solver", "stop", "output",
];

fn apply_override(table: &mut toml::Table, spec: &str) -> Result<(), SimError> {
    let bad = |reason: String| SimError::Override {
        spec: spec.to_string(),
        reason,
    };
    let (key, value) = spec
        .split_once('=')
        .ok_or_else(|| bad("expected key=value, e.g. stepper.slope_deg=45".into()))?;
    let key = key.trim();
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() != 2 || parts.iter().any(|p| p.is_empty()) {
        return Err(bad(format!(
            "the key must be section.name (sections: {}), got `{key}`",
            SETTABLE_SECTIONS.join(", ")
        )));
    }
    if !SETTABLE_SECTIONS.contains(&parts[0]) {
        return Err(bad(format!(
            "unknown section `{}`; allowed: {}",
            parts[0],
            SETTABLE_SECTIONS.join(", ")
        )));
    }
    let raw = value.trim();
    // A TOML value if it parses as one (numbers, booleans, arrays), else a bare string.
    let parsed: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.to_string()),
    };
    if !known_key(parts[0], parts[1]) {
        return Err(bad(format!(
            "unknown key `{key}`; allowed in [{}]: {}",
            parts[0],
            keys_of(parts[0]).join(", ")
        )));
    }
    let section = table
        .entry(parts[0].to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    match section {
        toml::Value::Table(t) => {
            t.insert(parts[1].to_string(), parsed);
            Ok(())
        }
        _ => Err(bad(format!("`{}` is not a table in the scene", parts[0]))),
    }
}

/// The keys of each section (kept beside the structs above; a test checks they match).
pub fn keys_of(section: &str) -> &'static [&'static str] {
    match section {
        "scene" => &["name", "description"],
        "world" => &["gravity_m_per_s2"],
        "medium" => &[
            "law",
            "coefficients",
            "custom_coefficients",
            "zeta",
            "surface_z_m",
            "density_kg_per_m3",
            "lambda",
        ],
        "body" => &["mass_kg", "size_m"],
        "stepper" => &[
            "mass_kg",
            "shape",
            "width_m",
            "height_m",
            "thickness_m",
            "subdivisions",
            "mesh_file",
            "mesh_scale",
            "slope_deg",
            "yaw_deg",
            "initial_sinkage_m",
            "initial_velocity_m_per_s",
        ],
        "hopper" => &[
            "spring_stiffness_n_per_m",
            "damping_n_s_per_m",
            "precompression_m",
            "natural_length_m",
            "lock_at_natural_length",
            "launch_tilt_deg",
            "launch_azimuth_deg",
            "guide",
        ],
        "motion" => &["velocity_m_per_s", "average_from_s"],
        "solver" => &[
            "dt_contact_s",
            "dt_flight_s",
            "flight_margin_m",
            "iterations",
        ],
        "stop" => &["at", "t_max_s", "settle_speed_m_per_s"],
        "output" => &["history_dt_s", "history_flight_dt_s"],
        _ => &[],
    }
}

fn known_key(section: &str, key: &str) -> bool {
    keys_of(section).contains(&key)
}

struct Check<'a> {
    path: &'a Path,
}

impl Check<'_> {
    fn err(&self, key: &str, value: String, allowed: &str) -> SimError {
        SimError::SceneValue {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            value,
            allowed: allowed.to_string(),
        }
    }
    fn finite(&self, key: &str, v: f64) -> Result<(), SimError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(key, v.to_string(), "a finite number"))
        }
    }
    fn positive(&self, key: &str, v: f64) -> Result<(), SimError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.err(key, v.to_string(), "a finite number > 0"))
        }
    }
    fn non_negative(&self, key: &str, v: f64) -> Result<(), SimError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.err(key, v.to_string(), "a finite number >= 0"))
        }
    }
    fn range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<(), SimError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.err(key, v.to_string(), &format!("a number in [{lo}, {hi}]")))
        }
    }
}

impl Scene {
    /// Check every value against its allowed range.
    pub fn validate(&self, path: &Path) -> Result<(), SimError> {
        let c = Check { path };
        c.non_negative("world.gravity_m_per_s2", self.world.gravity_m_per_s2)?;
        let m = &self.medium;
        c.non_negative("medium.zeta", m.zeta)?;
        c.finite("medium.surface_z_m", m.surface_z_m)?;
        c.non_negative("medium.density_kg_per_m3", m.density_kg_per_m3)?;
        c.non_negative("medium.lambda", m.lambda)?;
        self.coefficients(path)?;
        if let Some(b) = &self.body {
            c.positive("body.mass_kg", b.mass_kg)?;
            for (i, s) in b.size_m.iter().enumerate() {
                c.positive(&format!("body.size_m[{i}]"), *s)?;
            }
        }
        let s = &self.stepper;
        c.positive("stepper.mass_kg", s.mass_kg)?;
        c.positive("stepper.width_m", s.width_m)?;
        c.positive("stepper.height_m", s.height_m)?;
        c.positive("stepper.thickness_m", s.thickness_m)?;
        for (i, n) in s.subdivisions.iter().enumerate() {
            if *n == 0 || *n > 2000 {
                return Err(c.err(
                    &format!("stepper.subdivisions[{i}]"),
                    n.to_string(),
                    "a whole number in [1, 2000]",
                ));
            }
        }
        c.positive("stepper.mesh_scale", s.mesh_scale)?;
        c.range("stepper.slope_deg", s.slope_deg, 0.0, 90.0)?;
        c.finite("stepper.yaw_deg", s.yaw_deg)?;
        c.finite("stepper.initial_sinkage_m", s.initial_sinkage_m)?;
        for (i, v) in s.initial_velocity_m_per_s.iter().enumerate() {
            c.finite(&format!("stepper.initial_velocity_m_per_s[{i}]"), *v)?;
        }
        match (s.shape, &s.mesh_file) {
            (Shape::Mesh, None) => {
                return Err(c.err(
                    "stepper.mesh_file",
                    "(missing)".into(),
                    "a path to an .stl or .obj file, relative to the scene, when shape = \"mesh\"",
                ));
            }
            (Shape::Plate, Some(f)) => {
                return Err(c.err(
                    "stepper.mesh_file",
                    format!("{f:?}"),
                    "no mesh_file when shape = \"plate\" (set shape = \"mesh\" to use it)",
                ));
            }
            _ => {}
        }
        match (&self.hopper, &self.body) {
            (Some(_), None) => {
                return Err(c.err(
                    "body",
                    "(missing)".into(),
                    "a [body] table with mass_kg when [hopper] is present",
                ));
            }
            (None, Some(_)) => {
                return Err(c.err(
                    "hopper",
                    "(missing)".into(),
                    "a [hopper] table joining [body] to the stepper",
                ));
            }
            _ => {}
        }
        if let Some(h) = &self.hopper {
            c.positive(
                "hopper.spring_stiffness_n_per_m",
                h.spring_stiffness_n_per_m,
            )?;
            c.non_negative("hopper.damping_n_s_per_m", h.damping_n_s_per_m)?;
            c.non_negative("hopper.precompression_m", h.precompression_m)?;
            c.positive("hopper.natural_length_m", h.natural_length_m)?;
            if h.precompression_m >= h.natural_length_m {
                return Err(c.err(
                    "hopper.precompression_m",
                    h.precompression_m.to_string(),
                    &format!("less than hopper.natural_length_m = {}", h.natural_length_m),
                ));
            }
            c.range("hopper.launch_tilt_deg", h.launch_tilt_deg, -89.0, 89.0)?;
            c.finite("hopper.launch_azimuth_deg", h.launch_azimuth_deg)?;
            if h.guide == Guide::Vertical && h.launch_tilt_deg != 0.0 {
                return Err(c.err(
                    "hopper.guide",
                    "\"vertical\"".into(),
                    "\"free\" when hopper.launch_tilt_deg is not 0 (a vertical guide cannot hold a tilted hopper)",
                ));
            }
            if self.motion.is_some() {
                return Err(c.err(
                    "motion",
                    "(present)".into(),
                    "no [motion] together with [hopper]: prescribed motion is for a lone stepper",
                ));
            }
        }
        if let Some(mo) = &self.motion {
            for (i, v) in mo.velocity_m_per_s.iter().enumerate() {
                c.finite(&format!("motion.velocity_m_per_s[{i}]"), *v)?;
            }
            c.non_negative("motion.average_from_s", mo.average_from_s)?;
        }
        let so = &self.solver;
        c.range("solver.dt_contact_s", so.dt_contact_s, 1e-8, 1e-2)?;
        c.range("solver.dt_flight_s", so.dt_flight_s, 1e-8, 1e-1)?;
        c.non_negative("solver.flight_margin_m", so.flight_margin_m)?;
        if so.iterations == 0 || so.iterations > 64 {
            return Err(c.err(
                "solver.iterations",
                so.iterations.to_string(),
                "a whole number in [1, 64]",
            ));
        }
        c.range("stop.t_max_s", self.stop.t_max_s, 1e-6, 1e4)?;
        c.positive("stop.settle_speed_m_per_s", self.stop.settle_speed_m_per_s)?;
        c.positive("output.history_dt_s", self.output.history_dt_s)?;
        c.positive(
            "output.history_flight_dt_s",
            self.output.history_flight_dt_s,
        )?;
        Ok(())
    }

    /// The coefficient set named by `medium.coefficients`.
    pub fn coefficients(&self, path: &Path) -> Result<sandhopper_rft::Coefficients, SimError> {
        let m = &self.medium;
        let err = |value: String, allowed: &str| SimError::SceneValue {
            path: path.to_path_buf(),
            key: "medium.coefficients".into(),
            value,
            allowed: allowed.into(),
        };
        if m.coefficients == "custom" {
            let v = m.custom_coefficients.as_ref().ok_or_else(|| {
                err(
                    "\"custom\"".into(),
                    "custom needs medium.custom_coefficients = [nine numbers, N/cm^3]",
                )
            })?;
            let arr: [f64; 9] = v.as_slice().try_into().map_err(|_| SimError::SceneValue {
                path: path.to_path_buf(),
                key: "medium.custom_coefficients".into(),
                value: format!("{} numbers", v.len()),
                allowed: "nine numbers: A00 A10 B11 B01 B-11 C11 C01 C-11 D10 (N/cm^3)".into(),
            })?;
            sandhopper_rft::Coefficients::from_array(arr).map_err(|e| SimError::SceneValue {
                path: path.to_path_buf(),
                key: "medium.custom_coefficients".into(),
                value: format!("{v:?}"),
                allowed: e.to_string(),
            })
        } else {
            if m.custom_coefficients.is_some() {
                return Err(SimError::SceneValue {
                    path: path.to_path_buf(),
                    key: "medium.custom_coefficients".into(),
                    value: "(present)".into(),
                    allowed: "only with medium.coefficients = \"custom\"".into(),
                });
            }
            m.coefficients
                .parse::<sandhopper_rft::CoefficientSet>()
                .map(|s| s.coefficients())
                .map_err(|_| {
                    err(
                        format!("{:?}", m.coefficients),
                        "generic, lp-poppy, cp-poppy or custom",
                    )
                })
        }
    }
}
