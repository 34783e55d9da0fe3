//! The single-wheel testbed (`[wheel_testbed]`): a rigid wheel on a carriage driven along `x`
//! at a set speed, free to sink under a set vertical load (or held at a set sinkage), the
//! wheel driven at the rim speed that gives the set slip, its heading turned from the travel
//! by the slip angle. It is a component of the general world: the section lowers to
//! `[[body]]`, `[[joint]]` and `[[drive]]` entries ([`lower`]), read and checked by the general
//! loader with the file's shared sections (`[scene]`, `[medium]`, `[solver]`, `[stop]`, ...).
//!
//! What it lowers to, in the world frame (travel along `+x`, the undisturbed surface at
//! `medium.surface_z_m`):
//!
//! | entry | what |
//! |---|---|
//! | body `carriage` (free sinkage) | a small kinematic box, no sand, moving along `+x` at `carriage_speed_m_per_s` (its work on the hub through `sink` is in the books as the kinematic bodies') |
//! | body `hub` (free sinkage) | a small box, no sand, on the prismatic joint `sink` along `z` to the carriage (damped); with the wheel it weighs `load_n` |
//! | body `wheel` | the wheel ([`crate::shapes::wheel_mesh`]), its axle along its `y`, turned by `-slip_angle_deg` about `z` (its heading `(cos a, -sin a, 0)`, its axle `(sin a, cos a, 0)`), on the revolute joint `axle` to the hub, its velocity drive at `omega = rim speed / radius_m`; with `sinkage_m` set, the wheel alone, kinematic, at that sinkage, moving at `carriage_speed_m_per_s` and turning at `omega` |
//!
//! The rim speed `u` for the slip `s = (u - v) / max(u, v)`: `u = v / (1 - s)` for `s >= 0`
//! (at `s = 1` the carriage stands and the rim turns at `carriage_speed_m_per_s`), `u = v (1 + s)`
//! for `s < 0`.

use serde::Deserialize;
use std::path::Path;

use super::declare::section;
use super::schema::{Allowed, Bounds, SectionSpec};
use super::{LoadedGeneral, parse_general};
use crate::SceneError;

section! {
    default:
    /// The single-wheel testbed.
    pub struct WheelTestbed in "wheel_testbed" {
        pub slip: f64 = 0.0 {
            unit: "-",
            allowed: Allowed::Number(Bounds::within(-1.0, 1.0)),
            meaning: "slip ratio `(omega r - v) / max(omega r, v)` with `v` the carriage's speed and `omega r` the rim's: the rim is driven at the speed that gives it (1: the carriage stands, the rim turns at `carriage_speed_m_per_s`; -1: the wheel is locked)",
        }
        pub slip_angle_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(-90.0, 90.0)),
            meaning: "the wheel's heading turned from the travel (`+x`) towards `-y` by this angle: heading `(cos a, -sin a, 0)`, axle `(sin a, cos a, 0)`",
        }
        pub carriage_speed_m_per_s: f64 = 0.01 {
            unit: "m/s",
            allowed: Allowed::Number(Bounds::within(1e-5, 10.0)),
            meaning: "the carriage's speed along `+x` (reached after `settle_s`)",
        }
        pub load_n: f64 = 20.0 {
            unit: "N",
            allowed: Allowed::Number(Bounds::within(1e-3, 1e5)),
            meaning: "the vertical load the wheel carries when free to sink: the weight of the wheel and its hub (`world.gravity_m_per_s2` must not be 0); unused with `sinkage_m`",
        }
        pub sinkage_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(0.0, 1.0)),
            meaning: "when set, the wheel is held at this sinkage (its lowest point, the rim or a grouser's tip, below the undisturbed surface) instead of carrying `load_n`",
        }
        pub radius_m: f64 = 0.0625 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(1e-3, 10.0)),
            meaning: "the rim's radius (grousers stand on it)",
        }
        pub width_m: f64 = 0.06 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(1e-3, 10.0)),
            meaning: "the wheel's width along its axle",
        }
        pub segments: usize = 720 {
            unit: "-",
            allowed: Allowed::Whole { min: 12, max: 100000 },
            meaning: "sides of the rim's polygon (the mesh has about 4 facets a side; 720 keeps the forces within 0.1 % of the converged value, `crates/sim/tests/wheel_testbed.rs`)",
        }
        pub grousers: usize = 0 {
            unit: "-",
            allowed: Allowed::Whole { min: 0, max: 1000 },
            meaning: "straight grousers across the tread, evenly spaced (0: a smooth wheel)",
        }
        pub grouser_height_m: f64 = 0.005 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(0.0, 1.0)),
            meaning: "each grouser's height above the rim",
        }
        pub grouser_thickness_m: f64 = 0.002 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(1e-5, 1.0)),
            meaning: "each grouser's thickness along the tread at half its height (its walls run along radii)",
        }
        pub settle_s: f64 = 0.3 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(0.0, 1e4)),
            meaning: "the carriage and the rim stand for this long while the wheel settles under its load; then both speeds ramp up linearly over 0.1 s",
        }
        pub average_from_s: f64 = 1.0 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(0.0, 1e4)),
            meaning: "the summary averages from this time to `stop.t_max_s` (at least `settle_s + 0.1`, less than `stop.t_max_s`)",
        }
    }
}

/// How long the carriage's and the rim's speeds ramp up after `settle_s`, s.
pub const RAMP_S: f64 = 0.1;

/// Rate of the vertical slide's damper per kilogram of the hanging wheel and hub, 1/s: about
/// critical for the sand's vertical stiffness under the default wheel (`2 sqrt(k / m)` with
/// `k ~ 5e3` N/m, `m ~ 2` kg). In steady rolling the slide stands, so it takes no load then.
pub const SINK_DAMPING_PER_KG: f64 = 100.0;

/// The sections of the testbed, for the README and `--set`.
pub const WHEEL_SECTIONS: &[SectionSpec] = &[WheelTestbed::SPEC];

/// A testbed scene: its section and the general scene it lowers to.
#[derive(Debug, Clone)]
pub struct LoadedWheel {
    pub testbed: WheelTestbed,
    pub general: LoadedGeneral,
}

impl WheelTestbed {
    /// The rim speed for the set slip, and the carriage's speed, m/s.
    pub fn speeds_m_per_s(&self) -> (f64, f64) {
        let v = self.carriage_speed_m_per_s;
        let s = self.slip;
        if s >= 1.0 {
            (v, 0.0)
        } else if s >= 0.0 {
            (v / (1.0 - s), v)
        } else {
            (v * (1.0 + s), v)
        }
    }

    /// Depth of the wheel's lowest point below its centre, m.
    pub fn reach_m(&self) -> f64 {
        self.radius_m
            + if self.grousers > 0 {
                self.grouser_height_m
            } else {
                0.0
            }
    }

    /// The wheel's heading and axle in the world (unit vectors).
    pub fn heading_and_axle(&self) -> ([f64; 3], [f64; 3]) {
        let a = self.slip_angle_deg.to_radians();
        ([a.cos(), -a.sin(), 0.0], [a.sin(), a.cos(), 0.0])
    }

    /// The wheel's mesh in its body frame.
    pub fn mesh(&self) -> sandhopper_rft::mesh::TriMesh {
        crate::shapes::wheel_mesh(&crate::shapes::WheelSpec {
            radius_m: self.radius_m,
            width_m: self.width_m,
            segments: self.segments,
            grousers: self.grousers,
            grouser_height_m: self.grouser_height_m,
            grouser_thickness_m: self.grouser_thickness_m,
        })
    }

    fn check(&self, path: &Path, t_max_s: f64) -> Result<(), SceneError> {
        self.check_keys(path)?;
        let err = |key: &str, value: f64, allowed: String| SceneError::SceneValue {
            path: path.to_path_buf(),
            key: format!("wheel_testbed.{key}"),
            value: format!("{value}"),
            allowed,
        };
        let from = self.settle_s + RAMP_S;
        if self.average_from_s < from || self.average_from_s >= t_max_s {
            return Err(err(
                "average_from_s",
                self.average_from_s,
                format!(
                    "at least settle_s + {RAMP_S} = {from} s and less than stop.t_max_s = {t_max_s} s"
                ),
            ));
        }
        if let Some(h) = self.sinkage_m
            && h >= 2.0 * self.reach_m()
        {
            return Err(err(
                "sinkage_m",
                h,
                format!("less than the wheel's height {} m", 2.0 * self.reach_m()),
            ));
        }
        if self.grousers > 0 && self.grouser_height_m > 0.0 {
            let pitch = 2.0 * std::f64::consts::PI * self.radius_m / self.grousers as f64;
            if self.grouser_thickness_m >= pitch {
                return Err(err(
                    "grouser_thickness_m",
                    self.grouser_thickness_m,
                    format!("less than the grousers' pitch on the rim, {pitch} m"),
                ));
            }
        }
        Ok(())
    }
}

/// Whether a scene text is a testbed scene (it has a `[wheel_testbed]` table).
pub fn is_wheel_testbed(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("wheel_testbed"))
}

/// Read a testbed scene file, apply `--set` overrides (`wheel_testbed.KEY=value` and the
/// shared sections'), lower it and check it.
pub fn load_wheel_testbed(path: &Path, overrides: &[String]) -> Result<LoadedWheel, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::SceneRead {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    parse_wheel_testbed(&text, path, overrides)
}

fn f(x: f64) -> toml::Value {
    toml::Value::Float(x)
}

fn fs(x: [f64; 3]) -> toml::Value {
    toml::Value::Array(x.iter().map(|v| f(*v)).collect())
}

fn text(s: &str) -> toml::Value {
    toml::Value::String(s.to_string())
}

fn entry(pairs: &[(&str, toml::Value)]) -> toml::Value {
    toml::Value::Table(
        pairs
            .iter()
            .map(|(k, v)| ((*k).to_string(), v.clone()))
            .collect(),
    )
}

/// The `[[body]]`, `[[joint]]` and `[[drive]]` entries of the testbed (module docs), with the
/// undisturbed surface at `surface_z_m` and gravity `g`.
pub fn lower(w: &WheelTestbed, surface_z_m: f64, g: f64) -> [(String, toml::Value); 3] {
    let held = w.sinkage_m.is_some();
    let zc = surface_z_m + w.reach_m() - w.sinkage_m.unwrap_or(0.0);
    let (rim, v) = w.speeds_m_per_s();
    let (_, axle) = w.heading_and_axle();
    let total_kg = if held { 1.0 } else { w.load_n / g };
    let wheel_kg = 0.25 * total_kg;
    let hub_kg = total_kg - wheel_kg;
    let (r, b) = (w.radius_m, w.width_m);
    let i_axle = 0.5 * wheel_kg * r * r;
    let i_across = wheel_kg * (3.0 * r * r + b * b) / 12.0;
    let small = fs([0.02, 0.02, 0.02]);
    let omega = rim / r;
    let spin = fs(axle.map(|c| c * omega));
    // The wheel's mesh is the generated one (`WheelTestbed::mesh`); the entry's box stands in
    // for it until the world is built, with the wheel's mass properties given outright.
    let mut wheel = vec![
        ("name", text("wheel")),
        ("shape", text("box")),
        ("size_m", fs([2.0 * w.reach_m(), b, 2.0 * w.reach_m()])),
        ("mass_kg", f(wheel_kg)),
        ("center_of_mass_m", fs([0.0, 0.0, 0.0])),
        ("inertia_kg_m2", fs([i_across, i_axle, i_across])),
        ("position_m", fs([0.0, 0.0, zc])),
        ("rotation_deg", fs([0.0, 0.0, -w.slip_angle_deg])),
    ];
    if held {
        wheel.push(("kind", text("kinematic")));
        wheel.push(("velocity_m_per_s", fs([v, 0.0, 0.0])));
        wheel.push(("angular_velocity_rad_per_s", spin));
        return [
            ("body".to_string(), toml::Value::Array(vec![entry(&wheel)])),
            ("joint".to_string(), toml::Value::Array(Vec::new())),
            ("drive".to_string(), toml::Value::Array(Vec::new())),
        ];
    }
    let bodies = vec![
        entry(&[
            ("name", text("carriage")),
            ("kind", text("kinematic")),
            ("shape", text("box")),
            ("size_m", small.clone()),
            ("sand", toml::Value::Boolean(false)),
            ("position_m", fs([0.0, 0.0, zc])),
            ("velocity_m_per_s", fs([v, 0.0, 0.0])),
        ]),
        entry(&[
            ("name", text("hub")),
            ("shape", text("box")),
            ("size_m", small),
            ("mass_kg", f(hub_kg)),
            ("sand", toml::Value::Boolean(false)),
            ("position_m", fs([0.0, 0.0, zc])),
        ]),
        entry(&wheel),
    ];
    let joints = vec![
        entry(&[
            ("name", text("sink")),
            ("kind", text("prismatic")),
            ("parent", text("carriage")),
            ("child", text("hub")),
            ("anchor_m", fs([0.0, 0.0, zc])),
            ("axis", fs([0.0, 0.0, 1.0])),
            ("damping", f(SINK_DAMPING_PER_KG * total_kg)),
        ]),
        entry(&[
            ("name", text("axle")),
            ("kind", text("revolute")),
            ("parent", text("hub")),
            ("child", text("wheel")),
            ("anchor_m", fs([0.0, 0.0, zc])),
            ("axis", fs(axle)),
        ]),
    ];
    let drives = vec![entry(&[
        ("joint", text("axle")),
        ("mode", text("velocity")),
        ("target", f(omega)),
    ])];
    [
        ("body".to_string(), toml::Value::Array(bodies)),
        ("joint".to_string(), toml::Value::Array(joints)),
        ("drive".to_string(), toml::Value::Array(drives)),
    ]
}

/// Parse a testbed scene (named `path` in messages), apply overrides, lower it, check it.
pub fn parse_wheel_testbed(
    src: &str,
    path: &Path,
    overrides: &[String],
) -> Result<LoadedWheel, SceneError> {
    let mut table: toml::Table = toml::from_str(src).map_err(|e| {
        let pos = e.span().map_or(0, |s| s.start);
        let before = &src[..pos.min(src.len())];
        SceneError::SceneSyntax {
            path: path.to_path_buf(),
            line: before.matches('\n').count() + 1,
            column: before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            reason: super::message::plain(e.message()),
        }
    })?;
    let bad = |key: &str, value: &str, allowed: &str| SceneError::SceneValue {
        path: path.to_path_buf(),
        key: key.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    };
    for k in ["body", "joint", "drive"] {
        if table.contains_key(k) {
            return Err(bad(
                k,
                "(present)",
                "no [[body]], [[joint]] or [[drive]] in a testbed scene: [wheel_testbed] makes them",
            ));
        }
    }
    let mut wt = match table.remove("wheel_testbed") {
        Some(toml::Value::Table(t)) => t,
        _ => {
            return Err(bad(
                "wheel_testbed",
                "(not a table)",
                "a [wheel_testbed] table",
            ));
        }
    };
    let mut shared = Vec::new();
    for o in overrides {
        let Some(rest) = o.trim().strip_prefix("wheel_testbed.") else {
            shared.push(o.clone());
            continue;
        };
        let oerr = |reason: String| SceneError::Override {
            spec: o.clone(),
            reason,
        };
        let Some((key, raw)) = rest.split_once('=') else {
            return Err(oerr(
                "expected key=value, e.g. wheel_testbed.slip=0.3".into(),
            ));
        };
        let key = key.trim();
        let Some(spec) = WheelTestbed::SPEC.key(key) else {
            return Err(oerr(format!(
                "unknown key `{key}`; allowed in [wheel_testbed]: {}",
                WheelTestbed::SPEC.key_names.join(", ")
            )));
        };
        let v = toml::from_str::<toml::Table>(&format!("v = {}", raw.trim()))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .ok_or_else(|| {
                oerr(format!(
                    "`{}` is not a number; `wheel_testbed.{key}` allows {}",
                    raw.trim(),
                    spec.allowed_text()
                ))
            })?;
        wt.insert(key.to_string(), v);
    }
    let testbed = WheelTestbed::deserialize(toml::Value::Table(wt)).map_err(|e| {
        let msg = super::message::plain(e.message());
        let key = WheelTestbed::SPEC
            .key_names
            .iter()
            .find(|k| msg.contains(&format!("`{k}`")))
            .map_or_else(
                || "wheel_testbed".to_string(),
                |k| format!("wheel_testbed.{k}"),
            );
        bad(&key, "(as written)", &msg)
    })?;
    testbed.check_keys(path)?;
    // Lower at the file's surface and gravity; if `--set` moved either, lower again at the
    // loaded values.
    let mut surface = table
        .get("medium")
        .and_then(|m| m.get("surface_z_m"))
        .and_then(toml::Value::as_float)
        .unwrap_or(0.0);
    let mut g = 9.81;
    for _ in 0..3 {
        let mut t = table.clone();
        for (k, v) in lower(&testbed, surface, g) {
            t.insert(k, v);
        }
        let text =
            toml::to_string(&t).map_err(|e| bad("wheel_testbed", "(lowered)", &e.to_string()))?;
        let general = parse_general(&text, path, &shared)?;
        let (s, gg) = (
            general.scene.medium.surface_z_m,
            general.scene.world.gravity_m_per_s2,
        );
        if s == surface && gg == g {
            if testbed.sinkage_m.is_none() && g <= 0.0 {
                return Err(bad(
                    "world.gravity_m_per_s2",
                    "0",
                    "above 0 for a wheel free to sink under wheel_testbed.load_n (or set wheel_testbed.sinkage_m)",
                ));
            }
            testbed.check(path, general.scene.stop.t_max_s)?;
            return Ok(LoadedWheel { testbed, general });
        }
        surface = s;
        g = if gg > 0.0 { gg } else { 9.81 };
        if gg <= 0.0 && testbed.sinkage_m.is_none() {
            return Err(bad(
                "world.gravity_m_per_s2",
                "0",
                "above 0 for a wheel free to sink under wheel_testbed.load_n (or set wheel_testbed.sinkage_m)",
            ));
        }
    }
    Err(bad("medium.surface_z_m", "(unsettled)", "a fixed value"))
}
