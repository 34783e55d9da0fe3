//! Messages of the scene reader, and the ties between the declarations and the structs.

use super::*;
use std::path::Path;

const MINIMAL: &str = "[stepper]\nmass_kg = 0.016\n";

fn err(text: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match parse(text, Path::new("s.toml"), &sets) {
        Ok(_) => panic!("accepted: {text} {sets:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn keys_of_match_the_structs_and_have_allowed_text() {
    // A scene with every optional table present, serialised back: its keys are the fields.
    let text = "[body]\nmass_kg = 1\n[stepper]\nmass_kg = 1\n[hopper]\nspring_stiffness_n_per_m = 1\nprecompression_m = 0.01\n";
    let mut ls = parse(text, Path::new("s.toml"), &[]).unwrap();
    ls.scene.stepper.mesh_file = Some("x.stl".into());
    ls.scene.stepper.center_of_mass_m = Some([0.0; 3]);
    ls.scene.stepper.inertia_kg_m2 = Some(vec![1.0; 3]);
    ls.scene.medium.custom_coefficients = Some(vec![0.0; 9]);
    ls.scene.medium.internal_friction = Some(0.5);
    ls.scene.terrain.heightfield_file = Some("h.png".into());
    ls.scene.terrain.cell_size_m = Some(0.01);
    ls.scene.terrain.origin_m = Some([0.0; 2]);
    ls.scene.terrain.png_height_scale_m = Some(0.1);
    ls.scene.terrain.footprint_cell_m = Some(0.005);
    ls.scene.terrain.footprint_half_size_m = Some(2.0);
    ls.scene.motion = Some(Motion {
        velocity_m_per_s: [0.0; 3],
        average_from_s: 0.0,
    });
    ls.scene.traverse = Some(Traverse {
        max_distance_m: Some(1.0),
        joint: Some("spring".into()),
        ..Traverse::default()
    });
    let v = toml::Value::try_from(&ls.scene).unwrap();
    let t = v.as_table().unwrap();
    let mut sections: Vec<&str> = t.keys().map(String::as_str).collect();
    let mut expected = SETTABLE_SECTIONS.to_vec();
    sections.sort_unstable();
    expected.sort_unstable();
    assert_eq!(sections, expected);
    for (s, inner) in t {
        let mut keys: Vec<&str> = inner
            .as_table()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let mut known = keys_of(s).to_vec();
        keys.sort_unstable();
        known.sort_unstable();
        assert_eq!(keys, known, "[{s}]");
        for k in known {
            assert!(allowed_of(s, k).is_some(), "{s}.{k} has no allowed text");
        }
    }
}

#[test]
fn messages_name_line_key_and_allowed() {
    let e = err("[stepper]\nmass_kg = \"heavy\"\n", &[]);
    assert!(e.starts_with("s.toml:2:11: `stepper.mass_kg`"), "{e}");
    assert!(e.contains("> 0 (kg)"), "{e}");
    let e = err("[stepper]\nmass_kg = -1\n", &[]);
    assert!(e.starts_with("s.toml:2:11: `stepper.mass_kg` = -1"), "{e}");
    let e = err("[stepper]\nshape = \"plate\"\n", &[]);
    assert!(
        e.starts_with("s.toml:1:1: `stepper.mass_kg` is required"),
        "{e}"
    );
    let e = err("[world]\ngravity_m_per_s2 = 1\n", &[]);
    assert_eq!(
        e,
        "s.toml: `stepper` = (missing) is not allowed; expected a [stepper] section with at least stepper.mass_kg"
    );
    let e = err(MINIMAL, &["solver.dt_contact_s=1"]);
    assert!(e.contains("expected a number in [1e-8, 1e-2]"), "{e}");
    let e = err("[stepper]\nmass_kg = 1\nfoo = 2\n", &[]);
    assert!(
        e.starts_with("s.toml:3:1: unknown key `stepper.foo`"),
        "{e}"
    );
    assert!(e.contains("slope_deg"), "{e}");
    let e = err("bar = 1\n[stepper]\nmass_kg = 1\n", &[]);
    assert!(
        e.starts_with("s.toml:1:1: unknown top-level key `bar`"),
        "{e}"
    );
    let e = err("stepper = 5\n", &[]);
    assert!(e.contains("must be a table"), "{e}");
    let e = err("[[stepper]]\nmass_kg = 1\n", &[]);
    assert!(e.contains("must be a table"), "{e}");
    let e = err(
        "[body]\nmass_kg = 1\nsize_m = [1, 2, 3, 4]\n[stepper]\nmass_kg = 1\n",
        &[],
    );
    assert!(
        e.starts_with("s.toml:3:10: `body.size_m` has 4 element(s)"),
        "{e}"
    );
    let e = err(
        "[stepper]\nmass_kg = 1\ninitial_velocity_m_per_s = [0, 0, nan]\n",
        &[],
    );
    assert!(
        e.starts_with("s.toml:3:35: `stepper.initial_velocity_m_per_s[2]` = NaN"),
        "{e}"
    );
    let e = err("[medium]\nlaw = 3\n[stepper]\nmass_kg = 1\n", &[]);
    assert!(
        e.starts_with("s.toml:2:7: `medium.law`: ") && e.contains("expected a string"),
        "{e}"
    );
}

#[test]
fn override_messages_name_the_set() {
    let e = err(MINIMAL, &["stepper.mass_kg=heavy"]);
    assert!(e.starts_with("--set stepper.mass_kg=heavy: "), "{e}");
    assert!(e.contains("> 0 (kg)"), "{e}");
    let e = err(MINIMAL, &["stepper.slope_deg=10", "stepper.mass_kg=nan"]);
    assert!(
        e.starts_with("--set stepper.mass_kg=nan: `stepper.mass_kg` = NaN"),
        "{e}"
    );
    let e = err(MINIMAL, &["stepper.slope_deg=100"]);
    assert!(e.starts_with("--set stepper.slope_deg=100: "), "{e}");
    let e = err(MINIMAL, &["stepper.subdivisions=[1,2,3]"]);
    assert!(e.contains("3 element(s)"), "{e}");
    let e = err(MINIMAL, &["hopper.guide=free"]);
    assert!(e.contains("hopper.spring_stiffness_n_per_m"), "{e}");
    let ok = parse(MINIMAL, Path::new("s.toml"), &["scene.name=2024".into()]).unwrap();
    assert_eq!(ok.scene.scene.name, "2024");
}

/// The defaults, written out by hand: the golden results depend on every one of them. A scene
/// that names no law gets 3D-RFT (every shipped scene names its law).
#[test]
fn defaults_are_unchanged() {
    assert_eq!(World::default().gravity_m_per_s2, 9.81);
    let m = Medium::default();
    assert_eq!(m.law, LawName::DEFAULT);
    assert_eq!(m.coefficients, "generic");
    assert_eq!(m.custom_coefficients, None);
    assert_eq!(
        (m.zeta, m.surface_z_m, m.density_kg_per_m3, m.lambda),
        (2.0, 0.0, 1600.0, 1.0)
    );
    let text = "[body]\nmass_kg = 1\n[stepper]\nmass_kg = 2\n[hopper]\nspring_stiffness_n_per_m = 3\nprecompression_m = 0.01\n";
    let sc = parse(text, Path::new("s.toml"), &[]).unwrap().scene;
    let b = sc.body.unwrap();
    assert_eq!((b.mass_kg, b.size_m), (1.0, [0.10, 0.10, 0.04]));
    let s = sc.stepper;
    assert_eq!(s.mass_kg, 2.0);
    assert_eq!(s.shape, Shape::Plate);
    assert_eq!(
        (
            s.geometry.width_m,
            s.geometry.height_m,
            s.geometry.thickness_m
        ),
        (0.08, 0.06, 0.004)
    );
    assert_eq!(s.geometry.subdivisions, [8, 6]);
    assert_eq!((s.mesh_file, s.geometry.mesh_scale), (None, 1.0));
    assert_eq!(
        (s.slope_deg, s.yaw_deg, s.initial_sinkage_m),
        (90.0, 0.0, 0.001)
    );
    assert_eq!(s.initial_velocity_m_per_s, [0.0; 3]);
    let h = sc.hopper.unwrap();
    assert_eq!(
        (h.spring_stiffness_n_per_m, h.damping_n_s_per_m),
        (3.0, 0.0)
    );
    assert_eq!((h.precompression_m, h.natural_length_m), (0.01, 0.08));
    assert!(h.lock_at_natural_length);
    assert_eq!((h.launch_tilt_deg, h.launch_azimuth_deg), (0.0, 0.0));
    assert_eq!(h.guide, Guide::Vertical);
    let so = Solver::default();
    assert_eq!(
        (
            so.dt_contact_s,
            so.dt_flight_s,
            so.flight_margin_m,
            so.iterations
        ),
        (1e-5, 2e-4, 0.005, 1)
    );
    let st = Stop::default();
    assert_eq!(
        (st.at, st.t_max_s, st.settle_speed_m_per_s),
        (StopAt::Apex, 3.0, 1e-3)
    );
    let o = Output::default();
    assert_eq!((o.history_dt_s, o.history_flight_dt_s), (1e-4, 2e-3));
    assert_eq!(SceneInfo::default().name, "");
    let text = "[stepper]\nmass_kg = 1\n[motion]\nvelocity_m_per_s = [1, 0, 0]\n";
    let mo = parse(text, Path::new("s.toml"), &[])
        .unwrap()
        .scene
        .motion
        .unwrap();
    assert_eq!(mo.average_from_s, 0.0);
}

/// Each key's declared kind fits its field's type (a number is a TOML float, a whole number
/// an integer, arrays have the declared length), and every default is allowed.
#[test]
fn declared_kinds_fit_the_fields_and_defaults_are_allowed() {
    use schema::{Allowed, KeyDefault};
    let text = "[body]\nmass_kg = 1\n[stepper]\nmass_kg = 1\nshape = \"mesh\"\nmesh_file = \"x.stl\"\ncenter_of_mass_m = [0.0, 0, 0]\ninertia_kg_m2 = [1e-5, 1e-5, 1e-5]\n[hopper]\nspring_stiffness_n_per_m = 1\nprecompression_m = 0.01\n[medium]\ncoefficients = \"custom\"\ncustom_coefficients = [0.1, 0, 0, 0, 0, 0, 0, 0, 0]\ninternal_friction = 0.5\n[terrain]\nheightfield_file = \"h.png\"\ncell_size_m = 0.01\norigin_m = [0.0, 0.0]\npng_height_scale_m = 0.1\n";
    let plain = parse(text, Path::new("s.toml"), &[]).unwrap().scene;
    // Every default is allowed: the scene uses them for every key it does not set.
    plain.validate(Path::new("s.toml")).unwrap();
    let mut sc = plain.clone();
    sc.terrain.footprint_cell_m = Some(0.005);
    sc.terrain.footprint_half_size_m = Some(2.0);
    sc.motion = Some(Motion {
        velocity_m_per_s: [0.0; 3],
        average_from_s: 0.0,
    });
    sc.traverse = Some(Traverse {
        max_distance_m: Some(1.0),
        joint: Some("spring".into()),
        ..Traverse::default()
    });
    let t = toml::Value::try_from(&sc).unwrap();
    for s in SECTIONS {
        for k in s.keys {
            let v = t
                .get(s.name)
                .and_then(|x| x.get(k.name))
                .unwrap_or_else(|| panic!("{}.{} not in the scene", s.name, k.name));
            let len = v.as_array().map(Vec::len);
            let fits = match k.allowed {
                Allowed::Text
                | Allowed::Choice(_)
                | Allowed::MeshPath
                | Allowed::HeightfieldPath => v.is_str(),
                Allowed::Bool => v.is_bool(),
                Allowed::Number(_) => v.is_float(),
                Allowed::Whole { .. } => v.is_integer(),
                Allowed::Numbers { len: n, .. } => {
                    len == Some(n) && v.as_array().unwrap().iter().all(toml::Value::is_float)
                }
                Allowed::Wholes { len: n, .. } => {
                    len == Some(n) && v.as_array().unwrap().iter().all(toml::Value::is_integer)
                }
                Allowed::Velocity => len == Some(3),
                Allowed::Coefficients => len == Some(9),
                Allowed::Inertia => matches!(len, Some(3 | 6 | 9)),
            };
            assert!(
                fits,
                "{}.{}: {:?} does not fit {v:?}",
                s.name, k.name, k.allowed
            );
            if let KeyDefault::Value(f) = k.default {
                assert!(
                    f().is_some(),
                    "{}.{}: default does not serialise",
                    s.name,
                    k.name
                );
            }
            assert!(
                !k.meaning.is_empty(),
                "{}.{} has no meaning",
                s.name,
                k.name
            );
        }
    }
}

/// The choices of a key are exactly what serde accepts: its "unknown variant" message lists
/// the variants, and the named coefficient sets are those the RFT crate knows.
#[test]
fn choices_are_the_enum_variants() {
    for s in SECTIONS {
        for k in s.keys {
            let schema::Allowed::Choice(choices) = k.allowed else {
                continue;
            };
            let key = format!("{}.{}", s.name, k.name);
            if key == "medium.coefficients" {
                for c in choices.iter().filter(|c| **c != "custom") {
                    assert!(c.parse::<sandhopper_rft::CoefficientSet>().is_ok(), "{c}");
                }
                continue;
            }
            let e = err(MINIMAL, &[&format!("{key}=no-such-choice")]);
            let listed: Vec<String> = choices.iter().map(|c| format!("`{c}`")).collect();
            let expected = match listed.as_slice() {
                [a, b] => format!("expected {a} or {b};"),
                _ => format!("expected one of {};", listed.join(", ")),
            };
            assert!(e.contains(&expected), "{key}: {e}");
        }
    }
}

/// A key's bound is enforced, and its message says what is allowed.
#[test]
fn absurd_finite_values_are_refused() {
    let e = err(MINIMAL, &["world.gravity_m_per_s2=1e300"]);
    assert!(
        e.contains(
            "`world.gravity_m_per_s2` = 1e300 is not allowed; expected a number in [0, 1000]"
        ),
        "{e}"
    );
    let e = err(
        "[world]\ngravity_m_per_s2 = 1001\n[stepper]\nmass_kg = 1\n",
        &[],
    );
    assert!(
        e.starts_with("s.toml:2:20: `world.gravity_m_per_s2` = 1001"),
        "{e}"
    );
    for set in [
        "medium.density_kg_per_m3=3e4",
        "medium.lambda=100",
        "stepper.yaw_deg=-360",
        "stepper.initial_sinkage_m=-10",
        "world.gravity_m_per_s2=1000",
    ] {
        parse(MINIMAL, Path::new("s.toml"), &[set.into()]).unwrap();
    }
    for set in [
        "medium.density_kg_per_m3=30001",
        "medium.lambda=101",
        "stepper.yaw_deg=361",
        "stepper.initial_sinkage_m=10.5",
        "motion.average_from_s=1e5",
    ] {
        let e = err(MINIMAL, &["motion.velocity_m_per_s=[0, 0, 0]", set]);
        assert!(e.contains("expected a number in ["), "{set}: {e}");
    }
}

#[test]
fn the_allowed_text_derives_from_the_declaration() {
    assert_eq!(
        allowed_of("stepper", "slope_deg").unwrap(),
        "a number in [0, 90] (deg; 90 = horizontal plate)"
    );
    assert_eq!(
        allowed_of("body", "size_m").unwrap(),
        "three finite numbers > 0 (m), e.g. [0.1, 0.1, 0.04]"
    );
    assert_eq!(
        allowed_of("stepper", "subdivisions").unwrap(),
        "two whole numbers in [1, 2000], e.g. [8, 6]"
    );
    assert_eq!(
        allowed_of("medium", "law").unwrap(),
        "\"rft\", \"paper\", \"dynamic-rft\" or \"rft3d\""
    );
    assert_eq!(
        allowed_of("stepper", "initial_velocity_m_per_s").unwrap(),
        "three finite numbers (m/s), a speed of at most 300 m/s"
    );
    assert_eq!(allowed_of("stepper", "nope"), None);
    assert_eq!(Stepper::SPEC.required_keys(), "stepper.mass_kg");
    assert_eq!(
        Hopper::SPEC.required_keys(),
        "hopper.spring_stiffness_n_per_m and hopper.precompression_m"
    );
}

#[test]
fn values_print_with_their_units() {
    let sc = parse(MINIMAL, Path::new("s.toml"), &[]).unwrap().scene;
    let v = |s, k| schema::value_with_unit(&sc, s, k);
    assert_eq!(
        v("world", "gravity_m_per_s2").as_deref(),
        Some("9.81 m/s^2")
    );
    assert_eq!(v("stepper", "slope_deg").as_deref(), Some("90 deg"));
    assert_eq!(v("stepper", "subdivisions").as_deref(), Some("[8, 6]"));
    assert_eq!(v("medium", "law").as_deref(), Some("\"rft3d\""));
    assert_eq!(v("solver", "dt_contact_s").as_deref(), Some("1e-5 s"));
    assert_eq!(v("hopper", "guide"), None);
}

#[test]
fn values_not_default_are_those_the_file_changed() {
    let text = "[stepper]\nmass_kg = 0.016\nslope_deg = 90\nyaw_deg = 10\n";
    let sc = parse(
        text,
        Path::new("s.toml"),
        &["solver.dt_contact_s=2e-5".into()],
    )
    .unwrap()
    .scene;
    let v = schema::values_not_default(&sc);
    let keys: Vec<(&str, &str)> = v.iter().map(|(k, x)| (k.as_str(), x.as_str())).collect();
    assert_eq!(
        keys,
        [
            ("stepper.mass_kg", "0.016 kg"),
            ("stepper.yaw_deg", "10 deg"),
            ("solver.dt_contact_s", "2e-5 s")
        ]
    );
}

/// A law is one file and one registration line: the scene's allowed names for `medium.law`
/// are the registry's, and the README's text on it names every registered law with its
/// description (generated from the registry, so the shipped `scenes/README.md` must hold it).
#[test]
fn readme_lists_every_registered_law() {
    let names: Vec<&str> = sandhopper_rft::law::LawKind::all()
        .map(|k| k.name())
        .collect();
    let spec = schema::spec_of("medium", "law").unwrap();
    let schema::Allowed::Choice(choices) = spec.allowed else {
        panic!("medium.law is not a choice");
    };
    assert_eq!(choices.to_vec(), names);
    let text = super::table::meaning_text(spec);
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/README.md"),
    )
    .unwrap();
    for k in sandhopper_rft::law::LawKind::all() {
        let entry = format!("`{}`: {}", k.name(), k.description());
        assert!(text.contains(&entry), "{entry}");
        assert!(readme.contains(&entry), "scenes/README.md lacks {entry}");
    }
}

/// The shape's keys are declared once ([`ShapeGeometry`]) and are the same keys in `[stepper]`,
/// `[[body]]` and `[robot_link.LINK]`: one run of the section's keys, each the declaration
/// itself (name, unit, default, allowed values, note, meaning), found by every lookup.
#[test]
fn the_shape_keys_are_one_declaration_in_every_section() {
    use assembly::{Part, spec_of_general};
    let shared = ShapeGeometry::SPEC.keys;
    assert!(shared.len() >= 16, "{:?}", ShapeGeometry::SPEC.key_names);
    let same = |a: &schema::KeySpec, b: &schema::KeySpec| {
        a.name == b.name
            && a.unit == b.unit
            && a.note == b.note
            && a.meaning == b.meaning
            && a.allowed == b.allowed
            && a.default.markdown() == b.default.markdown()
    };
    for section in [&Stepper::SPEC, &Part::SPEC] {
        let start = section
            .keys
            .iter()
            .position(|k| k.name == shared[0].name)
            .unwrap_or_else(|| panic!("{}: no {}", section.name, shared[0].name));
        let run = &section.keys[start..start + shared.len()];
        for (k, s) in run.iter().zip(shared) {
            assert!(
                same(k, s),
                "{}.{} is not the shared key",
                section.name,
                k.name
            );
        }
        // Each name once in the section, the key names in the same order as the keys.
        let names: Vec<&str> = section.keys.iter().map(|k| k.name).collect();
        assert_eq!(names, section.key_names, "{}", section.name);
        for n in &names {
            assert_eq!(
                names.iter().filter(|m| *m == n).count(),
                1,
                "{}.{n}",
                section.name
            );
        }
    }
    for s in shared {
        let stepper = schema::spec_of("stepper", s.name).unwrap();
        let body = spec_of_general("body", s.name).unwrap();
        let link = robot_attach::key_spec("robot_link", s.name).unwrap();
        assert!(
            same(stepper, s) && same(body, s) && same(link, s),
            "{}",
            s.name
        );
        assert!(keys_of("stepper").contains(&s.name), "{}", s.name);
        assert!(schema::spec_of_dotted(&format!("stepper.{}", s.name)).is_some());
    }
    // The defaults are one too: a stepper and a body that set none have the same geometry.
    let stepper = parse(MINIMAL, Path::new("s.toml"), &[])
        .unwrap()
        .scene
        .stepper;
    assert_eq!(stepper.geometry, ShapeGeometry::default());
}

/// A shape key in `[stepper]` is read into [`Stepper::geometry`], by file and by `--set`, and a
/// misspelt or out-of-range one is refused naming `stepper.key`.
#[test]
fn the_stepper_reads_its_shape_keys_flat() {
    let text = "[stepper]\nmass_kg = 1\nshape = \"cup\"\nradius_m = 0.04\narc_deg = 150\n";
    let s = parse(text, Path::new("s.toml"), &["stepper.segments=40".into()])
        .unwrap()
        .scene
        .stepper;
    assert_eq!(
        (s.geometry.radius_m, s.geometry.arc_deg, s.geometry.segments),
        (0.04, 150.0, 40)
    );
    let e = err(&text.replace("arc_deg", "arc_degs"), &[]);
    assert!(
        e.starts_with("s.toml:5:1: unknown key `stepper.arc_degs`; allowed in [stepper]:")
            && e.contains("arc_deg, opening"),
        "{e}"
    );
    let e = err(text, &["stepper.segments=2"]);
    assert!(e.contains("`stepper.segments` = 2"), "{e}");
    let e = err(&text.replace("150", "351"), &[]);
    assert!(e.starts_with("s.toml:5:11: `stepper.arc_deg` = 351"), "{e}");
    // Serialised back, the keys are flat in the table, as written.
    let t = toml::Value::try_from(&s).unwrap();
    assert_eq!(
        t.get("radius_m").and_then(toml::Value::as_float),
        Some(0.04)
    );
    assert!(t.get("geometry").is_none(), "{t}");
}
