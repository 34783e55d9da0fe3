//! Bad input, blow-ups and lost work: the `sandhopper` binary on broken scenes, flags and
//! meshes (exit 2, one message naming file, line and column, key and what is allowed, no output
//! written), on runs that blow up (exit 3, outputs written and marked incomplete), and on a run
//! killed mid-way (no truncated file).
//!
//! The table [`cases`] drives most of it: each row is a scene (inline TOML, an edit of [`BASE`],
//! a file under `tests/data/scenes/`, or a shipped scene), extra arguments, the exit code, and
//! words that must appear in stderr. Every row runs through `sandhopper check` and/or
//! `sandhopper run --out DIR`. `@` in the words stands for `scene.toml:LINE:` where LINE is the
//! line of the row's `line_of` text in the scene written for the row.
//!
//! To read every message: `SANDHOPPER_SHOW_MESSAGES=1 cargo test --release -p sandhopper --test
//! robustness broken -- --nocapture`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

/// A valid hopper scene the rows edit.
const BASE: &str = r#"# base scene of robustness.rs
[scene]
name = "base"

[medium]
law = "rft"
coefficients = "generic"
zeta = 2.0

[body]
mass_kg = 0.074
size_m = [0.10, 0.10, 0.04]

[stepper]
mass_kg = 0.016
shape = "plate"
width_m = 0.08
subdivisions = [8, 6]
slope_deg = 90.0

[hopper]
spring_stiffness_n_per_m = 1025.0
precompression_m = 0.037
guide = "vertical"

[solver]
dt_contact_s = 1e-5

[stop]
at = "apex"
"#;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

/// Where a row's scene comes from.
#[derive(Debug, Clone, Copy)]
enum Src {
    /// Scene text, written to `scene.toml` in a temporary directory.
    Inline(&'static str),
    /// [`BASE`] with `find` replaced by `replace` (`find` must occur in it).
    Edit(&'static str, &'static str),
    /// Raw bytes written to `scene.toml`.
    Bytes(&'static [u8]),
    /// A file under `crates/cli/tests/data/`.
    Data(&'static str),
    /// A shipped scene under `scenes/`.
    Shipped(&'static str),
    /// A path that does not exist.
    Missing,
    /// A directory given as the scene.
    Directory,
    /// No scene argument at all (clap's usage errors).
    NoScene,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Cmds {
    Both,
    Check,
    Run,
}

#[derive(Debug)]
struct Case {
    name: &'static str,
    src: Src,
    args: &'static [&'static str],
    code: i32,
    words: &'static [&'static str],
    /// Text whose line `@` refers to.
    line_of: Option<&'static str>,
    cmds: Cmds,
}

const fn case(
    name: &'static str,
    src: Src,
    args: &'static [&'static str],
    code: i32,
    words: &'static [&'static str],
) -> Case {
    Case {
        name,
        src,
        args,
        code,
        words,
        line_of: None,
        cmds: Cmds::Both,
    }
}

impl Case {
    const fn at(mut self, text: &'static str) -> Case {
        self.line_of = Some(text);
        self
    }
    const fn only(mut self, c: Cmds) -> Case {
        self.cmds = c;
        self
    }
}

const BLOW_UP: &[&str] = &[
    "--set",
    "medium.law=paper",
    "--set",
    "medium.zeta=1e7",
    "--set",
    "solver.dt_contact_s=1e-3",
];

fn cases() -> Vec<Case> {
    use Src::*;
    vec![
        // --- TOML syntax -------------------------------------------------------------------
        case(
            "syntax: double =",
            Edit("zeta = 2.0", "zeta = = 2.0"),
            &[],
            2,
            &["@", "TOML syntax error", "zeta = = 2.0"],
        )
        .at("zeta = = 2.0"),
        case(
            "syntax: unclosed array",
            Edit("size_m = [0.10, 0.10, 0.04]", "size_m = [0.10, 0.10"),
            &[],
            2,
            &["@", "TOML syntax error", "comma"],
        )
        .at("[stepper]"), // where the parser notices
        case(
            "syntax: unterminated string",
            Edit("law = \"rft\"", "law = \"rft"),
            &[],
            2,
            &["@", "TOML syntax error"],
        )
        .at("law = \"rft"),
        case(
            "syntax: duplicate key",
            Edit("zeta = 2.0", "zeta = 2.0\nzeta = 3.0"),
            &[],
            2,
            &["@", "duplicate key", "zeta"],
        )
        .at("zeta = 3.0"),
        case(
            "syntax: duplicate section",
            Edit("[solver]", "[stop]\n[solver]"),
            &[],
            2,
            &["duplicate key", "stop"],
        ),
        case(
            "not utf-8",
            Bytes(b"[stepper]\nmass_kg = 0.016\nname = \"\xff\xfe\"\n"),
            &[],
            2,
            &["scene.toml", "cannot read scene", "UTF-8"],
        ),
        case(
            "empty file",
            Inline(""),
            &[],
            2,
            &["scene.toml", "`stepper` = (missing)", "stepper.mass_kg"],
        ),
        // --- unknown keys ------------------------------------------------------------------
        case(
            "unknown top-level key",
            Edit("[scene]", "colour = \"red\"\n[scene]"),
            &[],
            2,
            &[
                "@",
                "unknown top-level key `colour`",
                "allowed sections",
                "stepper",
            ],
        )
        .at("colour"),
        case(
            "unknown section",
            Edit("[stop]", "[stopp]"),
            &[],
            2,
            &["@", "unknown section `stopp`", "stop"],
        )
        .at("[stopp]"),
        case(
            "unknown key in a section",
            Edit("zeta = 2.0", "zeta = 2.0\nzetta = 3.0"),
            &[],
            2,
            &[
                "@",
                "unknown key `medium.zetta`",
                "allowed in [medium]",
                "zeta",
            ],
        )
        .at("zetta"),
        case(
            "unknown key in stepper",
            Edit("slope_deg = 90.0", "slope_deg = 90.0\nslope = 45.0"),
            &[],
            2,
            &["@", "unknown key `stepper.slope`", "slope_deg"],
        )
        .at("slope = 45.0"),
        // --- wrong types --------------------------------------------------------------------
        case(
            "string for a number",
            Edit("mass_kg = 0.016", "mass_kg = \"light\""),
            &[],
            2,
            &["@", "`stepper.mass_kg`", "invalid type: string", "> 0 (kg)"],
        )
        .at("\"light\""),
        case(
            "number for a string",
            Edit("law = \"rft\"", "law = 1"),
            &[],
            2,
            &["@", "`medium.law`", "expected a string", "\"dynamic-rft\""],
        )
        .at("law = 1"),
        case(
            "bool for a number",
            Edit("slope_deg = 90.0", "slope_deg = true"),
            &[],
            2,
            &["@", "`stepper.slope_deg`", "invalid type", "[0, 90]"],
        )
        .at("slope_deg"),
        case(
            "array for a number",
            Edit("zeta = 2.0", "zeta = [2.0]"),
            &[],
            2,
            &["@", "`medium.zeta`", "invalid type"],
        )
        .at("zeta"),
        case(
            "number for an array",
            Edit("size_m = [0.10, 0.10, 0.04]", "size_m = 0.1"),
            &[],
            2,
            &["@", "`body.size_m`", "three finite numbers"],
        )
        .at("size_m"),
        case(
            "array too short",
            Edit("size_m = [0.10, 0.10, 0.04]", "size_m = [0.10, 0.10]"),
            &[],
            2,
            &[
                "@",
                "`body.size_m` has 2 element(s)",
                "three finite numbers > 0",
            ],
        )
        .at("size_m"),
        case(
            "array too long",
            Edit("subdivisions = [8, 6]", "subdivisions = [8, 6, 4]"),
            &[],
            2,
            &[
                "@",
                "`stepper.subdivisions` has 3 element(s)",
                "two whole numbers",
            ],
        )
        .at("subdivisions"),
        case(
            "string in an array",
            Edit(
                "size_m = [0.10, 0.10, 0.04]",
                "size_m = [0.10, \"a\", 0.04]",
            ),
            &[],
            2,
            &["@", "`body.size_m[1]`", "invalid type: string"],
        )
        .at("size_m"),
        case(
            "fraction for a whole number",
            Edit("subdivisions = [8, 6]", "subdivisions = [8.5, 6]"),
            &[],
            2,
            &["@", "`stepper.subdivisions[0]`", "whole number"],
        )
        .at("subdivisions"),
        case(
            "negative whole number",
            Edit("subdivisions = [8, 6]", "subdivisions = [-8, 6]"),
            &[],
            2,
            &["@", "`stepper.subdivisions[0]`", "whole number"],
        )
        .at("subdivisions"),
        case(
            "section as a number",
            Inline("stepper = 5\n"),
            &[],
            2,
            &["scene.toml:1:1:", "`stepper` must be a table"],
        ),
        case(
            "array of tables",
            Inline("[[stepper]]\nmass_kg = 0.016\n"),
            &[],
            2,
            &["scene.toml:1:", "`stepper` must be a table"],
        ),
        // --- missing values -----------------------------------------------------------------
        case(
            "missing stepper.mass_kg",
            Edit("mass_kg = 0.016\n", ""),
            &[],
            2,
            &["@", "`stepper.mass_kg` is required", "> 0 (kg)"],
        )
        .at("[stepper]"),
        case(
            "missing body.mass_kg",
            Edit("mass_kg = 0.074\n", ""),
            &[],
            2,
            &["@", "`body.mass_kg` is required"],
        )
        .at("[body]"),
        case(
            "missing spring stiffness",
            Edit("spring_stiffness_n_per_m = 1025.0\n", ""),
            &[],
            2,
            &[
                "@",
                "`hopper.spring_stiffness_n_per_m` is required",
                "> 0 (N/m)",
            ],
        )
        .at("[hopper]"),
        case(
            "missing precompression",
            Edit("precompression_m = 0.037\n", ""),
            &[],
            2,
            &["@", "`hopper.precompression_m` is required"],
        )
        .at("[hopper]"),
        case(
            "missing [stepper]",
            Inline("[scene]\nname = \"x\"\n"),
            &[],
            2,
            &["scene.toml", "`stepper` = (missing)", "[stepper] section"],
        ),
        case(
            "missing [body] with [hopper]",
            Edit("[body]\nmass_kg = 0.074\nsize_m = [0.10, 0.10, 0.04]\n", ""),
            &[],
            2,
            &["scene.toml", "`body` = (missing)", "[body]"],
        ),
        case(
            "motion without velocity",
            Inline("[stepper]\nmass_kg = 0.016\n[motion]\naverage_from_s = 0.0\n"),
            &[],
            2,
            &["scene.toml:3:", "`motion.velocity_m_per_s` is required"],
        ),
        case(
            "mesh shape without a file",
            Edit("shape = \"plate\"", "shape = \"mesh\""),
            &[],
            2,
            &["@", "`stepper.mesh_file` = (missing)", ".stl or .obj"],
        )
        .at("[stepper]"),
        case(
            "custom set without numbers",
            Edit("coefficients = \"generic\"", "coefficients = \"custom\""),
            &[],
            2,
            &["@", "`medium.coefficients`", "custom_coefficients"],
        )
        .at("coefficients"),
        // --- non-finite numbers -------------------------------------------------------------
        case(
            "nan",
            Edit("zeta = 2.0", "zeta = nan"),
            &[],
            2,
            &["@", "`medium.zeta` = NaN", "finite number >= 0"],
        )
        .at("zeta = nan"),
        case(
            "inf",
            Edit(
                "spring_stiffness_n_per_m = 1025.0",
                "spring_stiffness_n_per_m = inf",
            ),
            &[],
            2,
            &[
                "@",
                "`hopper.spring_stiffness_n_per_m` = inf",
                "finite number > 0",
            ],
        )
        .at("= inf"),
        case(
            "-inf",
            Edit("zeta = 2.0", "zeta = 2.0\nsurface_z_m = -inf"),
            &[],
            2,
            &["@", "`medium.surface_z_m` = -inf", "finite"],
        )
        .at("surface_z_m"),
        case(
            "nan in an array",
            Edit("size_m = [0.10, 0.10, 0.04]", "size_m = [0.10, 0.10, nan]"),
            &[],
            2,
            &["@", "`body.size_m[2]` = NaN"],
        )
        .at("size_m"),
        case(
            "nan dt",
            Edit("dt_contact_s = 1e-5", "dt_contact_s = nan"),
            &[],
            2,
            &["@", "`solver.dt_contact_s` = NaN", "[1e-8, 1e-2]"],
        )
        .at("dt_contact_s"),
        // --- out of range -------------------------------------------------------------------
        case(
            "negative mass",
            Edit("mass_kg = 0.016", "mass_kg = -0.016"),
            &[],
            2,
            &["@", "`stepper.mass_kg` = -0.016", "> 0"],
        )
        .at("-0.016"),
        case(
            "zero body mass",
            Edit("mass_kg = 0.074", "mass_kg = 0.0"),
            &[],
            2,
            &["@", "`body.mass_kg` = 0", "> 0"],
        )
        .at("mass_kg = 0.0"),
        case(
            "negative stiffness",
            Edit(
                "spring_stiffness_n_per_m = 1025.0",
                "spring_stiffness_n_per_m = -1025.0",
            ),
            &[],
            2,
            &["@", "`hopper.spring_stiffness_n_per_m` = -1025", "> 0"],
        )
        .at("-1025"),
        case(
            "negative size",
            Edit(
                "size_m = [0.10, 0.10, 0.04]",
                "size_m = [0.10, -0.10, 0.04]",
            ),
            &[],
            2,
            &["@", "`body.size_m[1]` = -0.1", "> 0"],
        )
        .at("size_m"),
        case(
            "zero width",
            Edit("width_m = 0.08", "width_m = 0.0"),
            &[],
            2,
            &["@", "`stepper.width_m` = 0", "> 0"],
        )
        .at("width_m"),
        case(
            "slope above 90",
            Edit("slope_deg = 90.0", "slope_deg = 95.0"),
            &[],
            2,
            &["@", "`stepper.slope_deg` = 95", "[0, 90]"],
        )
        .at("slope_deg"),
        case(
            "slope below 0",
            Edit("slope_deg = 90.0", "slope_deg = -5"),
            &[],
            2,
            &["@", "`stepper.slope_deg` = -5", "[0, 90]"],
        )
        .at("slope_deg"),
        case(
            "precompression too long",
            Edit("precompression_m = 0.037", "precompression_m = 0.2"),
            &[],
            2,
            &[
                "@",
                "`hopper.precompression_m` = 0.2",
                "less than hopper.natural_length_m",
            ],
        )
        .at("precompression_m"),
        case(
            "tilt with a vertical guide",
            Edit(
                "guide = \"vertical\"",
                "guide = \"vertical\"\nlaunch_tilt_deg = 10.0",
            ),
            &[],
            2,
            &["@", "`hopper.guide`", "\"free\""],
        )
        .at("guide"),
        case(
            "dt too large",
            Edit("dt_contact_s = 1e-5", "dt_contact_s = 1.0"),
            &[],
            2,
            &["@", "`solver.dt_contact_s` = 1", "[1e-8, 1e-2]"],
        )
        .at("dt_contact_s"),
        case(
            "zero iterations",
            Edit("dt_contact_s = 1e-5", "dt_contact_s = 1e-5\niterations = 0"),
            &[],
            2,
            &["@", "`solver.iterations` = 0", "[1, 64]"],
        )
        .at("iterations"),
        case(
            "zero subdivisions",
            Edit("subdivisions = [8, 6]", "subdivisions = [8, 0]"),
            &[],
            2,
            &["@", "`stepper.subdivisions[1]` = 0", "[1, 2000]"],
        )
        .at("subdivisions"),
        case(
            "too fast",
            Edit(
                "slope_deg = 90.0",
                "slope_deg = 90.0\ninitial_velocity_m_per_s = [0, 0, 1000]",
            ),
            &[],
            2,
            &["@", "`stepper.initial_velocity_m_per_s`", "at most 400 m/s"],
        )
        .at("initial_velocity"),
        case(
            "mesh file on a plate",
            Edit(
                "shape = \"plate\"",
                "shape = \"plate\"\nmesh_file = \"foot.stl\"",
            ),
            &[],
            2,
            &["@", "`stepper.mesh_file`", "set shape = \"mesh\""],
        )
        .at("mesh_file"),
        // --- names: laws, coefficient sets, enums ------------------------------------------
        case(
            "unknown law",
            Edit("law = \"rft\"", "law = \"sand\""),
            &[],
            2,
            &["@", "`medium.law`", "unknown variant `sand`", "dynamic-rft"],
        )
        .at("law"),
        case(
            "unknown coefficient set",
            Edit("coefficients = \"generic\"", "coefficients = \"sugar\""),
            &[],
            2,
            &[
                "@",
                "`medium.coefficients` = \"sugar\"",
                "generic, lp-poppy, cp-poppy or custom",
            ],
        )
        .at("coefficients"),
        case(
            "unknown stop",
            Edit("at = \"apex\"", "at = \"never\""),
            &[],
            2,
            &["@", "`stop.at`", "unknown variant `never`", "settle"],
        )
        .at("at = "),
        case(
            "unknown guide",
            Edit("guide = \"vertical\"", "guide = \"rail\""),
            &[],
            2,
            &["@", "`hopper.guide`", "free"],
        )
        .at("guide"),
        // --- the scene file itself ----------------------------------------------------------
        case(
            "missing scene file",
            Missing,
            &[],
            2,
            &["cannot read scene", "no_such_scene.toml", "No such file"],
        ),
        case(
            "scene is a directory",
            Directory,
            &[],
            2,
            &["cannot read scene"],
        ),
        // --- --set overrides ----------------------------------------------------------------
        case(
            "--set unknown key",
            Inline(BASE),
            &["--set", "stepper.bogus=1"],
            2,
            &[
                "--set stepper.bogus=1",
                "unknown key `stepper.bogus`",
                "allowed in [stepper]",
                "slope_deg",
            ],
        ),
        case(
            "--set unknown section",
            Inline(BASE),
            &["--set", "nosuch.key=1"],
            2,
            &["--set nosuch.key=1", "unknown section `nosuch`", "stepper"],
        ),
        case(
            "--set without =",
            Inline(BASE),
            &["--set", "stepper.mass_kg"],
            2,
            &["--set stepper.mass_kg", "key=value"],
        ),
        case(
            "--set without section",
            Inline(BASE),
            &["--set", "mass_kg=1"],
            2,
            &["--set mass_kg=1", "section.name"],
        ),
        case(
            "--set string for a number",
            Inline(BASE),
            &["--set", "stepper.mass_kg=heavy"],
            2,
            &[
                "--set stepper.mass_kg=heavy",
                "not a TOML value",
                "> 0 (kg)",
            ],
        ),
        case(
            "--set fraction for a whole number",
            Inline(BASE),
            &["--set", "solver.iterations=1.5"],
            2,
            &["--set solver.iterations=1.5", "whole number", "[1, 64]"],
        ),
        case(
            "--set string for a bool",
            Inline(BASE),
            &["--set", "hopper.lock_at_natural_length=maybe"],
            2,
            &[
                "--set hopper.lock_at_natural_length=maybe",
                "not a TOML value",
                "true or false",
            ],
        ),
        case(
            "--set unknown law",
            Inline(BASE),
            &["--set", "medium.law=sand"],
            2,
            &["--set medium.law=sand", "unknown variant `sand`"],
        ),
        case(
            "--set array too short",
            Inline(BASE),
            &["--set", "body.size_m=[1,2]"],
            2,
            &["--set body.size_m=[1,2]", "2 element(s)", "three"],
        ),
        case(
            "--set nan",
            Inline(BASE),
            &[
                "--set",
                "stepper.width_m=0.05",
                "--set",
                "stepper.slope_deg=nan",
            ],
            2,
            &[
                "--set stepper.slope_deg=nan",
                "`stepper.slope_deg` = NaN",
                "[0, 90]",
            ],
        ),
        case(
            "--set negative",
            Inline(BASE),
            &["--set", "stepper.mass_kg=-1"],
            2,
            &["--set stepper.mass_kg=-1", "`stepper.mass_kg` = -1", "> 0"],
        ),
        case(
            "--set gravity below 0",
            Inline(BASE),
            &["--set", "world.gravity_m_per_s2=-9.81"],
            2,
            &[
                "--set world.gravity_m_per_s2=-9.81",
                "`world.gravity_m_per_s2` = -9.81",
                "[0, 1000]",
            ],
        ),
        case(
            "--set gravity nan",
            Inline(BASE),
            &["--set", "world.gravity_m_per_s2=nan"],
            2,
            &["`world.gravity_m_per_s2` = NaN", "[0, 1000]"],
        ),
        case(
            "--set gravity inf",
            Inline(BASE),
            &["--set", "world.gravity_m_per_s2=inf"],
            2,
            &["`world.gravity_m_per_s2` = inf", "[0, 1000]"],
        ),
        case(
            "--set gravity absurd",
            Inline(BASE),
            &["--set", "world.gravity_m_per_s2=1e300"],
            2,
            &["`world.gravity_m_per_s2` = 1e300", "[0, 1000]"],
        ),
        case(
            "gravity -inf in the scene",
            Edit("zeta = 2.0", "zeta = 2.0\n[world]\ngravity_m_per_s2 = -inf"),
            &[],
            2,
            &["@", "`world.gravity_m_per_s2` = -inf", "[0, 1000]"],
        )
        .at("gravity_m_per_s2 = -inf"),
        case(
            "--set reference gravity 0",
            Inline(BASE),
            &["--set", "medium.reference_gravity_m_per_s2=0"],
            2,
            &["`medium.reference_gravity_m_per_s2` = 0", "(0, 1000]"],
        ),
        case(
            "--set new section missing a key",
            Shipped("resting_stepper.toml"),
            &["--set", "hopper.guide=free"],
            2,
            &[
                "--set hopper.guide=free",
                "[hopper]",
                "hopper.spring_stiffness_n_per_m",
            ],
        ),
        case(
            "--set mesh that is missing",
            Inline(BASE),
            &[
                "--set",
                "stepper.shape=mesh",
                "--set",
                "stepper.mesh_file=missing_foot.stl",
            ],
            2,
            &[
                "--set stepper.shape=mesh",
                "stepper.mesh_file",
                "missing_foot.stl",
                "does not exist",
            ],
        ),
        case(
            "--set paper law on a mesh",
            Data("scenes/mesh_flipped_face.toml"),
            &["--set", "medium.law=paper"],
            2,
            &["mesh_flipped_face.toml", "`medium.law`", "plate"],
        ),
        // --- flags --------------------------------------------------------------------------
        case("no scene", NoScene, &[], 2, &["SCENE"]),
        case("unknown flag", Inline(BASE), &["--bogus"], 2, &["--bogus"]),
        case(
            "--out is a file",
            Shipped("paper_vertical.toml"),
            &["--out", "scene.toml"],
            2,
            &["--out", "not a directory"],
        )
        .only(Cmds::Run),
        // --- meshes -------------------------------------------------------------------------
        case(
            "mesh: NaN vertex",
            Data("scenes/mesh_nan_vertex.toml"),
            &[],
            2,
            &[
                "mesh_nan_vertex.toml",
                "stepper.mesh_file",
                "nan_vertex.obj",
                "non-finite",
                "line 4",
            ],
        ),
        // Issue 18: a degenerate triangle is dropped with a warning (was exit 2); an open mesh
        // is refused only for want of the mass keys, and with them it runs (was "not closed");
        // a non-manifold one runs with a warning (was "not manifold").
        case(
            "mesh: degenerate (dropped)",
            Data("scenes/mesh_degenerate.toml"),
            &[],
            0,
            &[
                "warning:",
                "degenerate.stl",
                "dropped 1 degenerate triangle",
                "line 30",
                "no sand force",
            ],
        ),
        case(
            "mesh: open, no mass keys",
            Data("scenes/mesh_open_box.toml"),
            &[],
            2,
            &[
                "mesh_open_box.toml",
                "open_box.obj",
                "bounds no solid",
                "it is open: 4 edges are used by only one triangle",
                "stepper.center_of_mass_m",
                "stepper.inertia_kg_m2",
            ],
        ),
        case(
            "mesh: open, with mass keys",
            Data("scenes/mesh_open_box_with_mass.toml"),
            &[],
            0,
            &["warning:", "open_box.obj", "the mesh is open", "4 edges"],
        ),
        case(
            "mesh: non-manifold (used as it is)",
            Data("scenes/mesh_non_manifold.toml"),
            &[],
            0,
            &[
                "warning:",
                "non_manifold.obj",
                "1 edge is shared by more than two triangles",
                "per-facet RFT needs only oriented facets, so the mesh is used as it is",
            ],
        ),
        case(
            "mass keys: centre of mass without inertia",
            Edit(
                "slope_deg = 90.0",
                "slope_deg = 90.0\ncenter_of_mass_m = [0.0, 0.0, 0.0]",
            ),
            &[],
            2,
            &[
                "`stepper.inertia_kg_m2` = (missing)",
                "together with stepper.center_of_mass_m",
            ],
        ),
        case(
            "mass keys: inertia of no real body",
            Edit(
                "slope_deg = 90.0",
                "slope_deg = 90.0\ncenter_of_mass_m = [0.0, 0.0, 0.0]\ninertia_kg_m2 = [1e-6, 1e-6, 3e-6]",
            ),
            &[],
            2,
            &[
                "@",
                "`stepper.inertia_kg_m2`",
                "no principal moment above the sum of the other two",
            ],
        )
        .at("inertia_kg_m2"),
        case(
            "mass keys: wrong count",
            Edit(
                "slope_deg = 90.0",
                "slope_deg = 90.0\ncenter_of_mass_m = [0.0, 0.0, 0.0]\ninertia_kg_m2 = [1e-6, 1e-6]",
            ),
            &[],
            2,
            &["@", "`stepper.inertia_kg_m2`", "got 2 numbers"],
        )
        .at("inertia_kg_m2"),
        case(
            "mesh: OBJ index",
            Data("scenes/mesh_bad_index.toml"),
            &[],
            2,
            &[
                "mesh_bad_index.toml",
                "bad_index.obj",
                "line 15",
                "vertex index 9",
                "only 8 vertices",
            ],
        ),
        case(
            "mesh: STL syntax",
            Data("scenes/mesh_stl_syntax.toml"),
            &[],
            2,
            &[
                "mesh_stl_syntax.toml",
                "stl_syntax.stl",
                "line 12",
                "ASCII STL syntax error",
            ],
        ),
        case(
            "mesh: truncated",
            Data("scenes/mesh_truncated.toml"),
            &[],
            2,
            &[
                "mesh_truncated.toml",
                "truncated.stl",
                "truncated binary STL",
                "declares 12 triangles",
                "3 whole triangles",
            ],
        ),
        case(
            "mesh: empty",
            Data("scenes/mesh_empty.toml"),
            &[],
            2,
            &["mesh_empty.toml", "empty.stl", "is empty"],
        ),
        case(
            "mesh: not an STL",
            Data("scenes/mesh_not_stl.toml"),
            &[],
            2,
            &["mesh_not_stl.toml", "not_stl.stl", "not an STL file"],
        ),
        case(
            "mesh: unknown format",
            Data("scenes/mesh_unsupported.toml"),
            &[],
            2,
            &[
                "mesh_unsupported.toml",
                "unsupported.ply",
                "unknown extension `.ply`",
                ".stl, .obj",
            ],
        ),
        case(
            "mesh: missing",
            Data("scenes/mesh_missing.toml"),
            &[],
            2,
            &[
                "mesh_missing.toml",
                "stepper.mesh_file",
                "no_such_foot.stl",
                "does not exist",
            ],
        ),
        case(
            "mesh: millimetres (warning)",
            Data("scenes/mesh_cube_in_mm.toml"),
            &[],
            0,
            &[
                "warning:",
                "cube_in_mm.obj",
                "millimetres",
                "stepper.mesh_scale",
            ],
        ),
        case(
            "mesh: flipped face (fixed)",
            Data("scenes/mesh_flipped_face.toml"),
            &[],
            0,
            &[],
        ),
        // --- blow-ups -----------------------------------------------------------------------
        case(
            "blow-up: paper law, stiff sand, large dt",
            Shipped("paper_vertical.toml"),
            BLOW_UP,
            3,
            &[
                "the run went wrong at t = 0.001000 s",
                "stepper",
                "sensible range",
                "Hint",
                "solver.dt_contact_s",
                "\"complete\": false",
            ],
        )
        .only(Cmds::Run),
        case(
            "blow-up: absurd spring",
            Shipped("paper_vertical.toml"),
            &["--set", "hopper.spring_stiffness_n_per_m=1e300"],
            3,
            &[
                "the run went wrong at t = ",
                "sensible range",
                "solver.dt_contact_s",
            ],
        )
        .only(Cmds::Run),
        case(
            "blow-up: the sand's wrench turns infinite (zeta 1e308, allowed)",
            Shipped("paper_vertical.toml"),
            &["--set", "medium.law=\"paper\"", "--set", "medium.zeta=1e308"],
            3,
            &[
                "the run went wrong at t = 0.000010 s",
                "stepper",
                "the sand's wrench is not a finite number",
            ],
        )
        .only(Cmds::Run),
        case(
            "blow-up: a NaN in the resistive law's wrench (zeta 1e308)",
            Shipped("paper_vertical.toml"),
            &["--set", "medium.law=\"rft\"", "--set", "medium.zeta=1e308"],
            3,
            &["the sand's wrench is not a finite number", "NaN"],
        )
        .only(Cmds::Run),
        case(
            "blow-up: energy books (a 1 ug stepper)",
            Shipped("paper_vertical.toml"),
            &["--set", "stepper.mass_kg=1e-9"],
            3,
            &[
                "the run went wrong at t = ",
                "system",
                "energy grew beyond its books",
                "Hint",
            ],
        )
        .only(Cmds::Run),
        case(
            "blow-up is fine for check",
            Shipped("paper_vertical.toml"),
            BLOW_UP,
            0,
            &[],
        )
        .only(Cmds::Check),
    ]
}

/// Run the binary in `dir` with `args`.
fn sandhopper(dir: &Path, args: &[&str], threads: Option<usize>) -> Output {
    let mut c = Command::new(BIN);
    c.current_dir(dir).args(args);
    if let Some(n) = threads {
        c.env("RAYON_NUM_THREADS", n.to_string());
    }
    match c.output() {
        Ok(o) => o,
        Err(e) => panic!("cannot start {BIN}: {e}"),
    }
}

/// The scene argument for a row (files written into `dir`), and the scene text if known.
fn prepare(src: Src, dir: &Path) -> (Option<String>, Option<String>) {
    let write = |text: &[u8]| {
        std::fs::write(dir.join("scene.toml"), text).unwrap();
        Some("scene.toml".to_string())
    };
    match src {
        Src::Inline(t) => (write(t.as_bytes()), Some(t.to_string())),
        Src::Edit(find, replace) => {
            assert!(BASE.contains(find), "BASE has no `{find}`");
            let t = BASE.replacen(find, replace, 1);
            (write(t.as_bytes()), Some(t))
        }
        Src::Bytes(b) => (write(b), None),
        Src::Data(rel) => (Some(data(rel).display().to_string()), None),
        Src::Shipped(name) => {
            std::fs::write(dir.join("scene.toml"), "not a scene directory\n").unwrap();
            (
                Some(workspace().join("scenes").join(name).display().to_string()),
                None,
            )
        }
        Src::Missing => (Some("no_such_scene.toml".into()), None),
        Src::Directory => {
            std::fs::create_dir_all(dir.join("a_dir.toml")).unwrap();
            (Some("a_dir.toml".into()), None)
        }
        Src::NoScene => (None, None),
    }
}

/// Every line has the header's number of columns, and the file ends with a newline.
fn assert_csv_well_formed(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(
        text.ends_with('\n'),
        "{} does not end with a newline",
        path.display()
    );
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let n = header.split(',').count();
    assert!(n > 10, "header of {}: {header}", path.display());
    let mut rows = 0;
    for (i, l) in lines.enumerate() {
        assert_eq!(
            l.split(',').count(),
            n,
            "line {} of {}: {l}",
            i + 2,
            path.display()
        );
        for v in l.split(',') {
            assert!(
                v.parse::<f64>().is_ok(),
                "line {} of {}: `{v}`",
                i + 2,
                path.display()
            );
        }
        rows += 1;
    }
    rows
}

fn summary(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn run_case(c: &Case, cmd: &str) -> Result<(), String> {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (scene, text) = prepare(c.src, dir);
    let mut args: Vec<String> = vec![cmd.to_string()];
    args.extend(scene);
    args.extend(c.args.iter().map(|s| s.to_string()));
    let out_dir = dir.join("out").join("run");
    if cmd == "run" && !c.args.contains(&"--out") {
        args.push("--out".into());
        args.push(out_dir.display().to_string());
    }
    let argv: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = sandhopper(dir, &argv, None);
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    let ctx = format!(
        "`sandhopper {}`\nstderr:\n{stderr}\nstdout:\n{stdout}",
        argv.join(" ")
    );
    let code = o.status.code();
    if std::env::var_os("SANDHOPPER_SHOW_MESSAGES").is_some() {
        eprintln!("[{}] {cmd} -> {code:?}\n{stderr}", c.name);
    }
    if code != Some(c.code) {
        return Err(format!("exit {code:?}, expected {}: {ctx}", c.code));
    }
    if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
        return Err(format!("panic: {ctx}"));
    }
    for w in c.words {
        let w = if *w == "@" {
            let text = text.as_deref().ok_or("`@` needs scene text")?;
            let marker = c.line_of.ok_or("`@` needs line_of")?;
            let line = text
                .lines()
                .position(|l| l.contains(marker))
                .ok_or_else(|| format!("`{marker}` is not in the scene"))?
                + 1;
            format!("scene.toml:{line}:")
        } else {
            (*w).to_string()
        };
        if !stderr.contains(&w) {
            return Err(format!("stderr lacks `{w}`: {ctx}"));
        }
    }
    let clap = matches!(c.src, Src::NoScene) || c.args.contains(&"--bogus");
    match c.code {
        2 if !clap => {
            let lines: Vec<&str> = stderr.lines().collect();
            if lines.len() != 1 || !lines[0].starts_with("error: ") {
                return Err(format!("not one `error:` line: {ctx}"));
            }
            if !stdout.is_empty() {
                return Err(format!("output on stdout: {ctx}"));
            }
            if dir.join("out").exists() {
                return Err(format!("an output directory was created: {ctx}"));
            }
        }
        3 => {
            let errors = stderr.lines().filter(|l| l.starts_with("error: ")).count();
            if errors != 1 {
                return Err(format!("{errors} `error:` lines: {ctx}"));
            }
            let s = summary(&out_dir.join("summary.json"));
            if s["complete"] != serde_json::Value::Bool(false) {
                return Err(format!("summary.json not marked incomplete: {s}"));
            }
            if s["stop_reason"] != "numerical error" {
                return Err(format!("stop_reason: {s}"));
            }
            let rows = assert_csv_well_formed(&out_dir.join("history.csv"));
            if rows < 1 {
                return Err(format!("history.csv has no rows: {ctx}"));
            }
        }
        0 if cmd == "run" => {
            let s = summary(&out_dir.join("summary.json"));
            if s["complete"] != serde_json::Value::Bool(true) {
                return Err(format!("summary.json not complete: {s}"));
            }
            assert_csv_well_formed(&out_dir.join("history.csv"));
        }
        _ => {}
    }
    Ok(())
}

#[test]
fn broken_scenes_flags_and_meshes() {
    let cases = cases();
    let mut failures = Vec::new();
    let mut runs = 0;
    for c in &cases {
        let cmds: &[&str] = match c.cmds {
            Cmds::Both => &["check", "run"],
            Cmds::Check => &["check"],
            Cmds::Run => &["run"],
        };
        for cmd in cmds {
            runs += 1;
            if let Err(e) = run_case(c, cmd) {
                failures.push(format!("[{}] {cmd}: {e}", c.name));
            }
        }
    }
    assert!(runs > 150, "{runs} runs");
    assert!(
        failures.is_empty(),
        "{} of {runs} failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn check_prints_bodies_facets_and_mass_properties() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = workspace().join("scenes/mesh_foot.toml");
    let o = sandhopper(tmp.path(), &["check", &scene.display().to_string()], None);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    for w in [
        "mesh_foot.toml (mesh_foot): valid",
        "law rft",
        "wedge_foot.stl",
        "bodies 2",
        "stepper  304 facets, 154 vertices, mass 0.016 kg",
        "body     32 facets",
        "mass 0.074 kg",
        "inertia about the centre of mass (kg m^2)",
        "spring   ks 1025 N/m",
    ] {
        assert!(out.contains(w), "no `{w}` in:\n{out}");
    }
    // A lone plate: one body, its facet count from the subdivisions.
    let scene = workspace().join("scenes/resting_stepper.toml");
    let o = sandhopper(tmp.path(), &["check", &scene.display().to_string()], None);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("bodies 1"), "{out}");
    assert!(!out.contains("spring"), "{out}");
    // The import fixed a face: a note on stdout, exit 0.
    let o = sandhopper(
        tmp.path(),
        &[
            "check",
            &data("scenes/mesh_flipped_face.toml").display().to_string(),
        ],
        None,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("note: flipped"), "{out}");
    assert!(out.contains("stepper  12 facets, 8 vertices"), "{out}");
    // A warning goes to stderr and does not fail.
    let o = sandhopper(
        tmp.path(),
        &[
            "check",
            &data("scenes/mesh_cube_in_mm.toml").display().to_string(),
        ],
        None,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(out.contains("valid"), "{out}");
    assert!(err.starts_with("warning: "), "{err}");
    assert!(err.contains("20 x 20 x 20 m"), "{err}");
}

#[test]
fn blow_up_keeps_the_history_up_to_the_error() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let scene = workspace().join("scenes/paper_vertical.toml");
    let mut args = vec![
        "run".to_string(),
        scene.display().to_string(),
        "--out".into(),
        out.display().to_string(),
        "--json".into(),
    ];
    args.extend(BLOW_UP.iter().map(|s| s.to_string()));
    let argv: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = sandhopper(tmp.path(), &argv, None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap_or_default();
    // Time, body, quantity, hint, where the outputs are.
    for w in [
        "t = 0.001000 s",
        ": stepper: ",
        "speed",
        "Hint: reduce solver.dt_contact_s",
        "history.csv",
        "summary.json",
    ] {
        assert!(line.contains(w), "no `{w}` in `{line}`");
    }
    let s = summary(&out.join("summary.json"));
    assert_eq!(s["complete"], false);
    assert_eq!(s["stop_reason"], "numerical error");
    // The summary on stdout is the one in the file.
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(printed, s);
    let rows = assert_csv_well_formed(&out.join("history.csv"));
    assert!(rows >= 2, "{rows} rows: t = 0 and the step that went wrong");
    let text = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let last = text.lines().last().unwrap_or_default();
    assert!(last.starts_with("0.001,"), "last row: {last}");
    assert_eq!(s["end_time_s"], 0.001);
}

/// Files in `dir` apart from the temporary names `write_atomic` uses.
fn outputs_are_complete(dir: &Path) -> Vec<String> {
    let mut names = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return names;
    };
    for e in entries {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        match name.as_str() {
            "history.csv" => {
                assert_csv_well_formed(&dir.join(&name));
            }
            "summary.json" => {
                let s = summary(&dir.join(&name));
                assert!(s["complete"].is_boolean(), "{s}");
                // summary.json is written last: the history beside it is complete too.
                assert!(dir.join("history.csv").exists());
            }
            n if sandhopper_temp_name(n) => {}
            other => panic!("unexpected file `{other}` in {}", dir.display()),
        }
        names.push(name);
    }
    names.sort();
    names
}

/// `.NAME.tmp-PID-N`, the only thing a kill during a write can leave (hidden).
fn sandhopper_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

fn kill_after(args: &[&str], dir: &Path, after: Duration) -> bool {
    let mut child = Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while t0.elapsed() < after {
        if let Ok(Some(_)) = child.try_wait() {
            return false; // finished before the kill
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
    true
}

#[test]
fn killed_run_leaves_no_truncated_output() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = workspace().join("scenes/paper_vertical.toml");
    let scene = scene.display().to_string();
    let long = ["--set", "stop.at=time", "--set", "stop.t_max_s=5"];

    // Into an empty directory: nothing, or complete files.
    let out = tmp.path().join("fresh");
    let out_s = out.display().to_string();
    let mut args = vec!["run", scene.as_str(), "--out", out_s.as_str()];
    args.extend(long);
    for after_ms in [300, 150] {
        let killed = kill_after(&args, tmp.path(), Duration::from_millis(after_ms));
        assert!(
            killed,
            "the 5 s run finished within {after_ms} ms; make it longer"
        );
        let names = outputs_are_complete(&out);
        assert!(
            names.iter().all(|n| sandhopper_temp_name(n)),
            "a killed run wrote {names:?}"
        );
    }

    // Over the outputs of an earlier run: they stay whole.
    let out = tmp.path().join("earlier");
    let out_s = out.display().to_string();
    let o = sandhopper(
        tmp.path(),
        &["run", scene.as_str(), "--out", out_s.as_str()],
        None,
    );
    assert_eq!(o.status.code(), Some(0));
    let before = std::fs::read(out.join("history.csv")).unwrap();
    let mut args = vec!["run", scene.as_str(), "--out", out_s.as_str()];
    args.extend(long);
    assert!(kill_after(&args, tmp.path(), Duration::from_millis(300)));
    let names = outputs_are_complete(&out);
    assert!(names.contains(&"history.csv".to_string()), "{names:?}");
    assert!(names.contains(&"summary.json".to_string()), "{names:?}");
    assert_eq!(std::fs::read(out.join("history.csv")).unwrap(), before);
}

#[cfg(feature = "rerun")]
#[test]
fn broken_scene_writes_no_recording() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sandhopper(
        tmp.path(),
        &[
            "run",
            &data("scenes/mesh_open_box.toml").display().to_string(),
            "--rrd",
            "run.rrd",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}
