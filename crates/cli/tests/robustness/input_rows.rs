//! Rows on what comes beside the scene: `--set` overrides, flags, meshes, and runs that blow
//! up.

use super::table::Src::*;
use super::table::{BASE, BLOW_UP, Case, Cmds, case};

pub fn input_rows() -> Vec<Case> {
    vec![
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
            &["--set solver.iterations=1.5", "whole number", "[1, 1]"],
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
        // Meshes as people have them: a degenerate triangle is dropped with a warning; an open
        // mesh is refused only for want of the mass keys, and with them it runs; a
        // non-manifold one runs with a warning.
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
        // --- starts beyond the run's limits: input, refused before the run ------------------
        case(
            "start: the body under a 89.9 deg hillside",
            Shipped("slope_hop.toml"),
            &["--set", "terrain.slope_deg=89.9"],
            2,
            &[
                "`terrain.slope_deg` = 89.9",
                "the run's limit of 10 m",
                "body's lowest point starts",
            ],
        ),
        case(
            "start: faster than the run's limit",
            Shipped("paper_vertical.toml"),
            &["--set", "stepper.initial_velocity_m_per_s=[0, 0, -400]"],
            2,
            &["`stepper.initial_velocity_m_per_s`", "at most 300 m/s"],
        ),
        case(
            "start: a surface beyond the run's distance",
            Shipped("paper_vertical.toml"),
            &["--set", "medium.surface_z_m=2e4"],
            2,
            &["`medium.surface_z_m` = 20000", "[-1e4, 1e4]"],
        ),
        case(
            "drag: the averaging window after the run's end",
            Shipped("lateral_drag.toml"),
            &["--set", "motion.average_from_s=1.0"],
            2,
            &["`motion.average_from_s` = 1", "stop.t_max_s = 0.2 s"],
        ),
        case(
            "drag: a motion that leaves the run's distance",
            Shipped("lateral_drag.toml"),
            &[
                "--set",
                "motion.velocity_m_per_s=[300, 0, 0]",
                "--set",
                "stop.t_max_s=100",
            ],
            2,
            &["`stop.t_max_s` = 100", "beyond the run's limit of 10000 m"],
        ),
        case(
            "a trillion steps asks for --yes",
            Shipped("paper_vertical.toml"),
            &[
                "--set",
                "solver.dt_contact_s=1e-8",
                "--set",
                "solver.dt_flight_s=1e-8",
                "--set",
                "stop.at=\"time\"",
                "--set",
                "stop.t_max_s=1e4",
            ],
            2,
            &["1.00e12 steps", "beyond the limit of 1e8 steps", "--yes"],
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
