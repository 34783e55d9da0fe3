//! The hopper mechanism written in the general syntax, as the hopper's sections: a
//! `prismatic` joint with `lock_at_rest` (the spring lock) between two sand bodies is the seed
//! paper's hopper, lowered here to `[stepper]`, `[body]` and `[hopper]` so that it builds and
//! runs as the hopper scenes do (`sandhopper_sim::assembly::hopper`). A lock on any other
//! prismatic joint is a component of the general world (`sandhopper_sim::assembly::lock`), run
//! to `stop.at` = `"time"` or `"settle"` (apex and landing are the hop tracker's).
//!
//! | general key | hopper key |
//! |---|---|
//! | parent body: library shape keys, `mass_kg`, `slope_deg`, `sinkage_m` | `[stepper]` |
//! | child body (a `box`): `size_m`, `mass_kg` | `[body]` |
//! | `joint.stiffness`, `damping` | `hopper.spring_stiffness_n_per_m`, `damping_n_s_per_m` |
//! | `joint.rest` (the spring's compression at the start) | `hopper.precompression_m` |
//! | child's `position_m` above the parent's, plus `rest` | `hopper.natural_length_m` |
//! | both bodies' `rotation_deg` `[0, t, 0]` (the joint's axis `[sin t, 0, cos t]`, the child on it) | `hopper.launch_tilt_deg` = t |
//! | both bodies' `locked_axes`: `translation-xy-rotation` / `none` | `hopper.guide`: `vertical` / `free` |
//! | `[traverse]` (its `joint` the lock's) | `[traverse]` |
//! | both bodies' `velocity_m_per_s` | `stepper.initial_velocity_m_per_s` |
//! | parent's `center_of_mass_m`, `inertia_kg_m2` (body frame) | the stepper's (its own frame, before `slope_deg`) |
//! | child's `center_of_mass_m`, `inertia_kg_m2` | only the box's own (uniform density) |
//! | `joint.limits` | none, or around the stroke `[0, rest]` (they never act) |

use serde::Deserialize;

use super::assembly::{JointKind, LoadedGeneral, LockedAxes, PartKind, PartShape};
use super::{Body, Hopper, LoadedScene, StopAt, Traverse};
use crate::SceneError;

fn refuse(lg: &LoadedGeneral, key: String, value: String, allowed: &str) -> SceneError {
    SceneError::SceneValue {
        path: lg.path.clone(),
        key,
        value,
        allowed: format!(
            "{allowed} (a joint with `lock_at_rest` is the hopper mechanism: two dynamic sand bodies, the parent a library shape placed by `sinkage_m`, the child a box straight above it, one prismatic joint along the bodies' +z, no drive; a lock on any other prismatic joint is the general world's, with `stop.at` = \"time\" or \"settle\")"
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

type M3 = [[f64; 3]; 3];

fn ry(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

fn mul(a: &M3, b: &M3) -> M3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

fn transpose(a: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[j][i]))
}

fn apply(a: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

/// Why the hopper's body (a box of uniform density in the `[body]` section) is not the child
/// `c`, if given mass properties differ from that box's: the centre at its origin and
/// `m (b^2 + c^2) / 12` about its axes, to 1e-9 relative.
fn box_mass_differs(c: &super::assembly::Part) -> Option<String> {
    let (Some(com), Some(inertia)) = (c.center_of_mass_m, &c.inertia_kg_m2) else {
        return None;
    };
    let m = c.mass_kg.unwrap_or_default();
    let [a, b, h] = c.size_m;
    let want = [b * b + h * h, a * a + h * h, a * a + b * b].map(|s| m * s / 12.0);
    let got = match super::inertia_tensor(inertia) {
        Ok(t) => t,
        Err(why) => return Some(why),
    };
    let scale = want.iter().cloned().fold(0.0, f64::max);
    let off = (0..3).any(|i| {
        (0..3).any(|k| {
            let w = if i == k { want[i] } else { 0.0 };
            (got[i][k] - w).abs() > 1e-9 * scale
        })
    });
    (com != [0.0; 3] || off).then(|| {
        format!(
            "the box's own: centre [0, 0, 0], inertia diagonal {want:?} (uniform density; the hopper's body is a `[body]` box)"
        )
    })
}

impl LoadedGeneral {
    /// The hopper scene a general scene with a spring lock stands for (`None`: it has none, or
    /// its lock is not the hopper mechanism and the stop rule needs no hop, `stop.at` =
    /// `"time"` or `"settle"`: the general world's lock, `sandhopper_sim::assembly::lock`).
    /// With `stop.at` = `"apex"` or `"landing"` (the hop tracker's), anything the hopper's
    /// sections cannot express is refused, naming the key.
    ///
    /// A `[traverse]` names the hopper mechanism's joint (`traverse.joint`): then the joint must
    /// be one, and the hopper scene carries the traverse (its `hops`, re-arm and heading).
    pub fn hopper_scene(&self) -> Result<Option<LoadedScene>, SceneError> {
        if let Some(tr) = &self.scene.traverse {
            self.check_traverse_joint(tr)?;
            return self.hopper_pattern().map(Some);
        }
        if !self.scene.joint.iter().any(|j| j.lock_at_rest) {
            return Ok(None);
        }
        match self.hopper_pattern() {
            Ok(ls) => Ok(Some(ls)),
            Err(_) if matches!(self.scene.stop.at, StopAt::Time | StopAt::Settle) => Ok(None),
            Err(why) => Err(why),
        }
    }

    /// `traverse.joint` names the scene's joint with `lock_at_rest`.
    fn check_traverse_joint(&self, tr: &Traverse) -> Result<(), SceneError> {
        let locks: Vec<&str> = self
            .scene
            .joint
            .iter()
            .filter(|j| j.lock_at_rest)
            .map(|j| j.name.as_str())
            .collect();
        match &tr.joint {
            Some(name) if locks.first() == Some(&name.as_str()) => Ok(()),
            given => Err(refuse(
                self,
                "traverse.joint".into(),
                given.clone().unwrap_or_else(|| "(none)".into()),
                &format!(
                    "the name of the scene's joint with `lock_at_rest` ({}), whose hop the traverse repeats",
                    if locks.is_empty() {
                        "none has it".to_string()
                    } else {
                        locks.join(", ")
                    }
                ),
            )),
        }
    }

    /// The hopper scene of the first joint with `lock_at_rest`, or why it is not one.
    fn hopper_pattern(&self) -> Result<LoadedScene, SceneError> {
        let lg = self;
        let sc = &lg.scene;
        let Some(j) = sc.joint.iter().find(|j| j.lock_at_rest) else {
            return Err(refuse(
                lg,
                "joint".into(),
                "(none)".into(),
                "a joint with `lock_at_rest`",
            ));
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
        // The launch tilt: both bodies turned alike about world `y` (`rotation_deg` =
        // `[0, tilt, 0]`), the hopper's `Ry(tilt)` (`hopper.launch_azimuth_deg` 0).
        let tilt_deg = p.rotation_deg[1];
        let (st, ct) = tilt_deg.to_radians().sin_cos();
        let up = [st, 0.0, ct];
        let norm = j.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        let unit = j.axis.map(|a| a / norm);
        let off_axis = (0..3).map(|k| (unit[k] - up[k]).abs()).fold(0.0, f64::max);
        if j.kind != JointKind::Prismatic || off_axis > 1e-12 {
            return Err(refuse(
                lg,
                jkey("axis"),
                fmt(&j.axis),
                &format!(
                    "a prismatic joint along the bodies' +z ([sin t, 0, cos t] for the bodies' `rotation_deg` [0, t, 0], here t = {tilt_deg})"
                ),
            ));
        }
        if sc.rearm.iter().any(|r| r.joint == j.name) {
            return Err(refuse(
                lg,
                format!("rearm.{}.joint", j.name),
                fmt(&j.name),
                "no `[[rearm]]` on it (the hopper mechanism hops again by `[traverse]`)",
            ));
        }
        // The spring drives the joint out from 0 and the lock holds it at `rest`: limits around
        // that stroke never act (a URDF's prismatic joint has them).
        if let Some(l) = j.limits.filter(|l| !(l[0] <= 0.0 && l[1] >= j.rest)) {
            return Err(refuse(
                lg,
                jkey("limits"),
                fmt(&l),
                "none, or limits around the stroke [0, rest] (lo <= 0, hi >= rest)",
            ));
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
            let tilted = b.rotation_deg != [0.0, tilt_deg, 0.0] || tilt_deg.abs() >= 90.0;
            if tilted || b.angular_velocity_rad_per_s != [0.0; 3] {
                return Err(refuse(
                    lg,
                    bkey("rotation_deg"),
                    fmt(&b.rotation_deg),
                    "[0, t, 0] on both bodies (the launch tilt about world y, |t| < 90; the parent's `slope_deg` tilts its shape) and no angular velocity",
                ));
            }
            if b.mass_kg.is_none() {
                return Err(refuse(
                    lg,
                    bkey("mass_kg"),
                    fmt(&b.mass_kg),
                    "a mass (not a density)",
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
            LockedAxes::TranslationXyRotation if tilt_deg == 0.0 => "vertical",
            LockedAxes::None => "free",
            other => {
                return Err(refuse(
                    lg,
                    format!("body.{}.locked_axes", p.name),
                    fmt(&other),
                    "\"translation-xy-rotation\" (the vertical guide, untilted) or \"none\"",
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
        // The child's centre along the axis from the parent's origin (untilted: exactly its
        // height above it).
        let sep = [0, 1, 2].map(|k| c.position_m[k] - p.position_m[k]);
        let along = sep[0] * up[0] + sep[1] * up[1] + sep[2] * up[2];
        let across = (0..3)
            .map(|k| (sep[k] - along * up[k]).abs())
            .fold(0.0, f64::max);
        if p.position_m[0] != 0.0 || p.position_m[1] != 0.0 || across > 1e-12 {
            return Err(refuse(
                lg,
                format!("body.{}.position_m", c.name),
                fmt(&c.position_m),
                "the parent on the z axis (x = y = 0), the child on the joint's axis through it (within 1e-12 m)",
            ));
        }
        let natural = along + j.rest;
        if c.shape != PartShape::Box || along <= 0.0 || j.rest < 0.0 {
            return Err(refuse(
                lg,
                format!("body.{}.position_m", c.name),
                format!("{:?} (shape {:?}, rest {})", c.position_m, c.shape, j.rest),
                "a box above the parent, the joint's rest >= 0",
            ));
        }
        if let Some(why) = box_mass_differs(c) {
            return Err(refuse(
                lg,
                format!("body.{}.inertia_kg_m2", c.name),
                fmt(&c.inertia_kg_m2),
                &why,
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
        // The stepper's mass properties are in its own frame, before `slope_deg` turns it
        // (`Ry(90 - slope)`); a body's are in the body frame, after: `I_s = R^T I R`.
        if let (Some(com), Some(inertia)) = (p.center_of_mass_m, &p.inertia_kg_m2) {
            let r = ry((90.0 - p.slope_deg).to_radians());
            let i = super::inertia_tensor(inertia).map_err(|why| {
                refuse(
                    lg,
                    format!("body.{}.inertia_kg_m2", p.name),
                    fmt(inertia),
                    &why,
                )
            })?;
            let (rt, ir) = (transpose(&r), mul(&i, &r));
            stepper.center_of_mass_m = Some(apply(&rt, com));
            stepper.inertia_kg_m2 = Some(mul(&rt, &ir).iter().flatten().copied().collect());
        }
        let f = toml::Value::Float;
        let de = |e: toml::de::Error| refuse(lg, jkey("stiffness"), e.to_string(), "valid values");
        let hopper = Hopper::deserialize(table_of(&[
            ("spring_stiffness_n_per_m", f(j.stiffness)),
            ("damping_n_s_per_m", f(j.damping)),
            ("precompression_m", f(j.rest)),
            ("natural_length_m", f(natural)),
            ("lock_at_natural_length", toml::Value::Boolean(true)),
            ("launch_tilt_deg", f(tilt_deg)),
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
        scene.traverse = sc.traverse.clone().map(|t| Traverse { joint: None, ..t });
        Ok(LoadedScene {
            scene,
            path: lg.path.clone(),
        })
    }
}
