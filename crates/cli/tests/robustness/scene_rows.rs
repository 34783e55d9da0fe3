//! Rows on the scene file: TOML syntax, unknown keys, wrong types, missing values, non-finite
//! numbers, out of range, names, the file itself.

use super::table::Src::*;
use super::table::{Case, case};

pub fn scene_rows() -> Vec<Case> {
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
            &["@", "`medium.surface_z_m` = -inf", "[-1e4, 1e4]"],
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
            &["@", "`solver.iterations` = 0", "[1, 1]"],
        )
        .at("iterations"),
        case(
            "two substeps (the coupling and the books read one)",
            Edit("dt_contact_s = 1e-5", "dt_contact_s = 1e-5\niterations = 2"),
            &[],
            2,
            &["@", "`solver.iterations` = 2", "[1, 1]"],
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
            &["@", "`stepper.initial_velocity_m_per_s`", "at most 300 m/s"],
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
    ]
}
