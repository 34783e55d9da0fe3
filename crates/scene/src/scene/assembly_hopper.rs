//! The hopper mechanism written in the general syntax, as the hopper's sections: a
//! `prismatic` joint with `lock_at_rest` (the spring lock) between two sand bodies is the seed
//! paper's hopper, lowered here to `[stepper]`, `[body]` and `[hopper]` so that it builds and
//! runs as the hopper scenes do (`sandhopper_sim::assembly::hopper`).
//!
//! | general key | hopper key |
//! |---|---|
//! | parent body: library shape keys, `mass_kg`, `slope_deg`, `sinkage_m` | `[stepper]` |
//! | child body (a `box`): `size_m`, `mass_kg` | `[body]` |
//! | `joint.stiffness`, `damping` | `hopper.spring_stiffness_n_per_m`, `damping_n_s_per_m` |
//! | `joint.rest` (the spring's compression at the start) | `hopper.precompression_m` |
//! | child's `position_m` above the parent's, plus `rest` | `hopper.natural_length_m` |
//! | both bodies' `locked_axes`: `translation-xy-rotation` / `none` | `hopper.guide`: `vertical` / `free` |
//! | both bodies' `velocity_m_per_s` | `stepper.initial_velocity_m_per_s` |

use serde::Deserialize;

use super::assembly::{JointKind, LoadedGeneral, LockedAxes, PartKind, PartShape};
use super::{Body, Hopper, LoadedScene};
use crate::SceneError;

fn refuse(lg: &LoadedGeneral, key: String, value: String, allowed: &str) -> SceneError {
    SceneError::SceneValue {
        path: lg.path.clone(),
        key,
        value,
        allowed: format!(
            "{allowed} (a joint with `lock_at_rest` is the hopper mechanism: two dynamic sand bodies, the parent a library shape placed by `sinkage_m`, the child a box straight above it, one prismatic joint along +z, no drive)"
        ),
    }
}

fn table_of(entries: &[(&str, toml::Value)]) -> toml::Value {
    toml::Value::Table(
        entries
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
    )
}

impl LoadedGeneral {
    /// The hopper scene a general scene with a spring lock stands for (`None`: it has none).
    /// Anything the hopper's sections cannot express is refused, naming the key.
    pub fn hopper_scene(&self) -> Result<Option<LoadedScene>, SceneError> {
        let lg = self;
        let sc = &lg.scene;
        let Some(j) = sc.joint.iter().find(|j| j.lock_at_rest) else {
            return Ok(None);
        };
        let jkey = |k: &str| format!("joint.{}.{k}", j.name);
        let fmt = |v: &dyn std::fmt::Debug| format!("{v:?}");
        if sc.joint.len() != 1 || sc.body.len() != 2 || !sc.drive.is_empty() {
            return Err(refuse(
                lg,
                jkey("lock_at_rest"),
                format!(
                    "true ({} bodies, {} joints, {} drives)",
                    sc.body.len(),
                    sc.joint.len(),
                    sc.drive.len()
                ),
                "two bodies, this one joint and no drive",
            ));
        }
        let (Some(p), Some(c)) = (sc.part(&j.parent), sc.part(&j.child)) else {
            return Err(refuse(
                lg,
                jkey("parent"),
                fmt(&j.parent),
                "a body's name (not the world)",
            ));
        };
        if j.kind != JointKind::Prismatic
            || j.axis[0] != 0.0
            || j.axis[1] != 0.0
            || j.axis[2] <= 0.0
        {
            return Err(refuse(
                lg,
                jkey("axis"),
                fmt(&j.axis),
                "a prismatic joint along +z ([0, 0, a], a > 0)",
            ));
        }
        if let Some(l) = j.limits {
            return Err(refuse(lg, jkey("limits"), fmt(&l), "no limits"));
        }
        for b in [p, c] {
            let bkey = |k: &str| format!("body.{}.{k}", b.name);
            if b.kind != PartKind::Dynamic || !b.sand {
                return Err(refuse(
                    lg,
                    bkey("kind"),
                    format!("{:?} (sand = {})", b.kind, b.sand),
                    "a dynamic body in the sand",
                ));
            }
            if b.rotation_deg != [0.0; 3] || b.angular_velocity_rad_per_s != [0.0; 3] {
                return Err(refuse(
                    lg,
                    bkey("rotation_deg"),
                    fmt(&b.rotation_deg),
                    "[0, 0, 0] and no angular velocity (the parent's `slope_deg` tilts its shape)",
                ));
            }
            if b.mass_kg.is_none() || b.center_of_mass_m.is_some() {
                return Err(refuse(
                    lg,
                    bkey("mass_kg"),
                    fmt(&b.mass_kg),
                    "a mass (not a density) and the volume's centre of mass and inertia",
                ));
            }
            if b.velocity_m_per_s != p.velocity_m_per_s || b.locked_axes != p.locked_axes {
                return Err(refuse(
                    lg,
                    bkey("velocity_m_per_s"),
                    format!("{:?} (locked_axes {:?})", b.velocity_m_per_s, b.locked_axes),
                    "the same velocity and locked_axes as the parent's",
                ));
            }
        }
        let guide = match p.locked_axes {
            LockedAxes::TranslationXyRotation => "vertical",
            LockedAxes::None => "free",
            other => {
                return Err(refuse(
                    lg,
                    format!("body.{}.locked_axes", p.name),
                    fmt(&other),
                    "\"translation-xy-rotation\" (the vertical guide) or \"none\"",
                ));
            }
        };
        let Some(sinkage) = p.sinkage_m.filter(|_| c.sinkage_m.is_none()) else {
            return Err(refuse(
                lg,
                format!("body.{}.sinkage_m", p.name),
                fmt(&p.sinkage_m),
                "a sinkage on the parent (and none on the child): the hopper is placed by its stepper",
            ));
        };
        let sep = [0, 1, 2].map(|k| c.position_m[k] - p.position_m[k]);
        if p.position_m[0] != 0.0 || p.position_m[1] != 0.0 || sep[0] != 0.0 || sep[1] != 0.0 {
            return Err(refuse(
                lg,
                format!("body.{}.position_m", c.name),
                fmt(&c.position_m),
                "both bodies on the z axis (x = y = 0)",
            ));
        }
        let natural = sep[2] + j.rest;
        if c.shape != PartShape::Box || sep[2] <= 0.0 || j.rest < 0.0 {
            return Err(refuse(
                lg,
                format!("body.{}.position_m", c.name),
                format!("{:?} (shape {:?}, rest {})", c.position_m, c.shape, j.rest),
                "a box above the parent, the joint's rest >= 0",
            ));
        }
        let mut stepper = match p.library_stepper() {
            Some(Ok(s)) => s,
            Some(Err(why)) => {
                return Err(refuse(lg, format!("body.{}.shape", p.name), why, "a shape"));
            }
            None => {
                return Err(refuse(
                    lg,
                    format!("body.{}.shape", p.name),
                    fmt(&p.shape),
                    "a shape of the stepper library (plate, disk, ...)",
                ));
            }
        };
        stepper.mass_kg = p.mass_kg.unwrap_or_default();
        stepper.slope_deg = p.slope_deg;
        stepper.initial_sinkage_m = sinkage;
        stepper.initial_velocity_m_per_s = p.velocity_m_per_s;
        let f = toml::Value::Float;
        let de = |e: toml::de::Error| refuse(lg, jkey("stiffness"), e.to_string(), "valid values");
        let hopper = Hopper::deserialize(table_of(&[
            ("spring_stiffness_n_per_m", f(j.stiffness)),
            ("damping_n_s_per_m", f(j.damping)),
            ("precompression_m", f(j.rest)),
            ("natural_length_m", f(natural)),
            ("lock_at_natural_length", toml::Value::Boolean(true)),
            ("guide", toml::Value::String(guide.into())),
        ]))
        .map_err(de)?;
        let body = Body::deserialize(table_of(&[
            ("mass_kg", f(c.mass_kg.unwrap_or_default())),
            ("size_m", toml::Value::Array(c.size_m.map(f).to_vec())),
        ]))
        .map_err(de)?;
        let mut scene = sc.common_scene(&lg.path)?;
        scene.stepper = stepper;
        scene.body = Some(body);
        scene.hopper = Some(hopper);
        Ok(Some(LoadedScene {
            scene,
            path: lg.path.clone(),
        }))
    }
}
