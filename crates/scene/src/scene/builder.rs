//! [`SceneBuilder`]: a hopper scene ([`Scene`]) put together in code, section by section or
//! key by key, and checked exactly as a scene file is. `--set section.key=value` is one way
//! of filling it ([`SceneBuilder::set_override`]): [`parse`](super::parse) reads the file,
//! hands its sections to a builder, applies each `--set` through it and builds.
//!
//! Units and signs are the sections' own (SI, world `+z` up, sand below
//! `medium.surface_z_m`, angles in degrees only in `*_deg` keys; see [`super`]).

use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;

use super::overrides::{checked_key, override_de_error, read_override};
use super::schema::{spec_of, split_index};
use super::{
    Body, Hopper, LoadedScene, Medium, Motion, Output, Scene, SceneInfo, SetValue, Solver, Stepper,
    Stop, Terrain, Traverse, World, set_text,
};
use crate::SceneError;

/// A hopper scene under construction: each section starts at its declared defaults (the
/// optional ones absent), is replaced whole by its typed setter or key by key by
/// [`set`](Self::set), and [`build`](Self::build) runs every check a scene file's load runs.
///
/// ```
/// use sandhopper_scene::scene::{Medium, LawName, SceneBuilder, SetValue};
/// use std::path::Path;
///
/// // The seed paper's horizontal plate (Sakamoto et al., Table 1) dragged down into `rft` sand
/// // at 1 cm/s, key by key where a section is mostly defaults.
/// let medium = Medium { law: LawName::parse("rft").unwrap(), zeta: 2.0, ..Medium::default() };
/// let loaded = SceneBuilder::new()
///     .name("plate_push")
///     .medium(medium)
///     .set("stepper.mass_kg", 0.016)?
///     .set("stepper.subdivisions", SetValue::List(vec![SetValue::Int(16), SetValue::Int(12)]))?
///     .set("motion.velocity_m_per_s", [0.0, 0.0, -0.01])?
///     .set("stop.at", "time")?
///     .set("stop.t_max_s", 0.5)?
///     .build(Path::new("plate_push.toml"))?;
/// assert_eq!(loaded.scene.stepper.geometry.subdivisions, [16, 12]);
/// assert_eq!(loaded.scene.motion.unwrap().velocity_m_per_s, [0.0, 0.0, -0.01]);
///
/// // A bad value is refused as `--set` refuses it, naming the key and what it allows.
/// let e = SceneBuilder::new().set("medium.zeta", "wet").unwrap_err().to_string();
/// assert!(e.starts_with("--set medium.zeta=\"wet\"") && e.contains("`medium.zeta` allows"));
/// # Ok::<(), sandhopper_scene::SceneError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct SceneBuilder {
    info: SceneInfo,
    world: World,
    medium: Medium,
    terrain: Terrain,
    body: Option<Body>,
    stepper: Option<Stepper>,
    hopper: Option<Hopper>,
    motion: Option<Motion>,
    traverse: Option<Traverse>,
    solver: Solver,
    stop: Stop,
    output: Output,
    /// The `section.key=value` of every key set by name, in order: a value the checks refuse
    /// is blamed on the last of them that set its key.
    sets: Vec<String>,
}

impl From<Scene> for SceneBuilder {
    /// A builder holding every section of `scene`.
    fn from(s: Scene) -> Self {
        SceneBuilder {
            info: s.scene,
            world: s.world,
            medium: s.medium,
            terrain: s.terrain,
            body: s.body,
            stepper: Some(s.stepper),
            hopper: s.hopper,
            motion: s.motion,
            traverse: s.traverse,
            solver: s.solver,
            stop: s.stop,
            output: s.output,
            sets: Vec::new(),
        }
    }
}

/// A typed setter per section: replaces the section and forgets the keys set in it by name.
macro_rules! setters {
    ($( $(#[$doc:meta])* $fn:ident($field:ident: $ty:ty) in $section:literal $(as $wrap:ident)?; )*) => {
        $(
            $(#[$doc])*
            pub fn $fn(mut self, $field: $ty) -> Self {
                self.$field = setters!(@wrap $field $($wrap)?);
                self.forget($section);
                self
            }
        )*
    };
    (@wrap $v:ident) => { $v };
    (@wrap $v:ident Some) => { Some($v) };
}

impl SceneBuilder {
    /// Every section at its defaults; a scene also needs a stepper ([`stepper`](Self::stepper),
    /// or `stepper.mass_kg` by [`set`](Self::set), which makes one of the defaults).
    pub fn new() -> Self {
        Self::default()
    }

    /// A builder whose stepper is the `[stepper]` defaults (a horizontal 0.08 x 0.06 x
    /// 0.004 m plate) of mass `mass_kg` (kg, > 0).
    pub fn with_stepper_mass(mass_kg: f64) -> Result<Self, SceneError> {
        Ok(Self::new().stepper(Stepper::with_mass(mass_kg)?))
    }

    /// `scene.name`, the name used in outputs.
    pub fn name(mut self, name: &str) -> Self {
        self.info.name = name.to_string();
        self.sets.retain(|s| key_of(s) != "scene.name");
        self
    }

    setters! {
        /// `[scene]`: names for outputs.
        info(info: SceneInfo) in "scene";
        /// `[world]`: gravity.
        world(world: World) in "world";
        /// `[medium]`: the sand law and its constants.
        medium(medium: Medium) in "medium";
        /// `[terrain]`: the sand's free surface.
        terrain(terrain: Terrain) in "terrain";
        /// `[body]`: the hopper's body (with [`hopper`](Self::hopper)).
        body(body: Body) in "body" as Some;
        /// `[stepper]`: the foot.
        stepper(stepper: Stepper) in "stepper" as Some;
        /// `[hopper]`: the spring joining body and stepper.
        hopper(hopper: Hopper) in "hopper" as Some;
        /// `[motion]`: the stepper moved at a constant velocity (drag tests).
        motion(motion: Motion) in "motion" as Some;
        /// `[traverse]`: hop after hop (with [`hopper`](Self::hopper)).
        traverse(traverse: Traverse) in "traverse" as Some;
        /// `[solver]`: the steps.
        solver(solver: Solver) in "solver";
        /// `[stop]`: when the run ends.
        stop(stop: Stop) in "stop";
        /// `[output]`: sampling and loads.
        output(output: Output) in "output";
    }

    /// The medium as it stands (e.g. to key a cache of the laws it resolves to).
    pub fn get_medium(&self) -> &Medium {
        &self.medium
    }

    /// Set `section.key` to `value`, by the key's declaration (the same checks as `--set`,
    /// with the same messages: the `--set` named in them is [`set_text`]'s text of the value).
    /// Setting a key of an absent optional section makes one of its defaults, which fails
    /// while a key it requires is missing (as `--set` does).
    pub fn set(self, key: &str, value: impl Into<SetValue>) -> Result<Self, SceneError> {
        let value = value.into();
        let spec = set_text(key, &value)?;
        let bad = |reason: String| SceneError::Override {
            spec: spec.clone(),
            reason,
        };
        let (section, name, _) = checked_key(key.trim(), bad)?;
        self.put(&spec, section, name, value.to_toml())
    }

    /// Apply one `--set section.key=value` (the value read as TOML, a bare word for a text key).
    pub fn set_override(self, spec: &str) -> Result<Self, SceneError> {
        let (section, name, value) = read_override(spec)?;
        self.put(spec, section, name, value)
    }

    /// Put a value read by [`set`](Self::set) or [`set_override`](Self::set_override) into its
    /// section, typed by the section's declarations; `spec` is the `--set` for messages.
    fn put(
        mut self,
        spec: &str,
        section: &str,
        name: &str,
        value: toml::Value,
    ) -> Result<Self, SceneError> {
        let bad = |reason: String| SceneError::Override {
            spec: spec.to_string(),
            reason,
        };
        let key = format!("{section}.{name}");
        let key_spec = spec_of(section, name).ok_or_else(|| bad(format!("unknown key `{key}`")))?;
        if let (Some(n), toml::Value::Array(a)) = (key_spec.allowed.fixed_len(), &value)
            && a.len() != n
        {
            return Err(bad(format!(
                "`{key}` got {} element(s); allowed: {}",
                a.len(),
                key_spec.allowed_text()
            )));
        }
        let typed = match section {
            "scene" => put_key(&mut self.info, name, value),
            "world" => put_key(&mut self.world, name, value),
            "medium" => put_key(&mut self.medium, name, value),
            "terrain" => put_key(&mut self.terrain, name, value),
            "body" => put_optional(&mut self.body, name, value),
            "stepper" => put_optional(&mut self.stepper, name, value),
            "hopper" => put_optional(&mut self.hopper, name, value),
            "motion" => put_optional(&mut self.motion, name, value),
            "traverse" => put_optional(&mut self.traverse, name, value),
            "solver" => put_key(&mut self.solver, name, value),
            "stop" => put_key(&mut self.stop, name, value),
            "output" => put_key(&mut self.output, name, value),
            _ => return Err(bad(format!("unknown section `{section}`"))),
        };
        typed.map_err(|e| override_de_error(spec, section, name, &e))?;
        self.sets.push(spec.to_string());
        Ok(self)
    }

    /// Forget the keys set by name in `section` (a typed setter replaced it).
    fn forget(&mut self, section: &str) {
        self.sets
            .retain(|s| key_of(s).split('.').next() != Some(section));
    }

    /// The scene, checked as a scene file is ([`Scene::validate`]: every key's range, then the
    /// keys that depend on each other). `path` names the scene in messages, and relative paths
    /// in it (`stepper.mesh_file`, `terrain.heightfield_file`) are relative to its directory.
    /// A refused value that a [`set`](Self::set) gave is blamed on that `--set`.
    pub fn build(self, path: &Path) -> Result<LoadedScene, SceneError> {
        let Some(stepper) = self.stepper else {
            return Err(SceneError::SceneValue {
                path: path.to_path_buf(),
                key: "stepper".into(),
                value: "(missing)".into(),
                allowed: format!(
                    "a [stepper] section with at least {}",
                    Stepper::SPEC.required_keys()
                ),
            });
        };
        let scene = Scene {
            scene: self.info,
            world: self.world,
            medium: self.medium,
            terrain: self.terrain,
            body: self.body,
            stepper,
            hopper: self.hopper,
            motion: self.motion,
            traverse: self.traverse,
            solver: self.solver,
            stop: self.stop,
            output: self.output,
        };
        scene
            .validate(path)
            .map_err(|e| blame_set(e, path, &self.sets))?;
        Ok(LoadedScene {
            scene,
            path: path.to_path_buf(),
        })
    }
}

/// A value refused by the checks, blamed on the last `--set` (or [`SceneBuilder::set`]) of
/// its key, or of its section when the section itself is refused.
pub(super) fn blame_set(e: SceneError, path: &Path, sets: &[String]) -> SceneError {
    let SceneError::SceneValue {
        key,
        value,
        allowed,
        ..
    } = &e
    else {
        return e;
    };
    let (base, _) = split_index(key);
    let culprit = sets.iter().rev().find(|o| {
        let k = key_of(o);
        k == base || (!base.contains('.') && k.split('.').next() == Some(base))
    });
    match culprit {
        Some(o) => SceneError::Override {
            spec: o.clone(),
            reason: format!(
                "`{key}` = {value} is not allowed; expected {allowed} (scene `{}`)",
                path.display()
            ),
        },
        None => e,
    }
}

/// The key of a `--set key=value`.
fn key_of(spec: &str) -> &str {
    spec.split_once('=').map_or(spec, |(k, _)| k).trim()
}

/// Set key `name` of a section to `value`: the section written as TOML with the value in
/// place, read back through its declarations (serde's message when the value does not fit).
pub(super) fn put_key<T: Serialize + DeserializeOwned>(
    section: &mut T,
    name: &str,
    value: toml::Value,
) -> Result<(), toml::de::Error> {
    let mut table = table_of(section)?;
    table.insert(name.to_string(), value);
    *section = T::deserialize(toml::Value::Table(table))?;
    Ok(())
}

/// [`put_key`] for an optional section; an absent one is made from its defaults and `value`.
pub(super) fn put_optional<T: Serialize + DeserializeOwned>(
    section: &mut Option<T>,
    name: &str,
    value: toml::Value,
) -> Result<(), toml::de::Error> {
    let mut table = match section {
        Some(s) => table_of(s)?,
        None => toml::Table::new(),
    };
    table.insert(name.to_string(), value);
    *section = Some(T::deserialize(toml::Value::Table(table))?);
    Ok(())
}

/// A section as a TOML table (absent optional keys left out).
fn table_of<T: Serialize>(section: &T) -> Result<toml::Table, toml::de::Error> {
    let custom = <toml::de::Error as serde::de::Error>::custom;
    match toml::Value::try_from(section) {
        Ok(toml::Value::Table(t)) => Ok(t),
        Ok(other) => Err(custom(format!("not a table: {}", other.type_str()))),
        Err(e) => Err(custom(e.to_string())),
    }
}

/// A section from the values of its required keys, every other key at its default.
pub(super) fn from_required<T: DeserializeOwned>(
    section: &str,
    keys: Vec<(&str, toml::Value)>,
) -> Result<T, SceneError> {
    let table: toml::Table = keys.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    T::deserialize(toml::Value::Table(table)).map_err(|e| SceneError::SceneValue {
        path: section.into(),
        key: section.to_string(),
        value: "(its required keys)".into(),
        allowed: super::message::plain(e.message()),
    })
}

impl Stepper {
    /// The `[stepper]` defaults (a horizontal 0.08 x 0.06 x 0.004 m plate) of mass `mass_kg`
    /// (kg, > 0).
    pub fn with_mass(mass_kg: f64) -> Result<Stepper, SceneError> {
        from_required("stepper", vec![("mass_kg", toml::Value::Float(mass_kg))])
    }
}

impl Body {
    /// The hopper's body of mass `mass_kg` (kg, > 0), its box the `[body]` default.
    pub fn with_mass(mass_kg: f64) -> Result<Body, SceneError> {
        from_required("body", vec![("mass_kg", toml::Value::Float(mass_kg))])
    }
}

impl Hopper {
    /// The spring `ks` (N/m, > 0) precompressed by `d` (m, less than the natural length),
    /// every other key at its default (locked at natural length, vertical guide, no tilt).
    pub fn new(spring_stiffness_n_per_m: f64, precompression_m: f64) -> Result<Hopper, SceneError> {
        from_required(
            "hopper",
            vec![
                (
                    "spring_stiffness_n_per_m",
                    toml::Value::Float(spring_stiffness_n_per_m),
                ),
                ("precompression_m", toml::Value::Float(precompression_m)),
            ],
        )
    }
}

impl Motion {
    /// The stepper moved at `velocity_m_per_s` (m/s, world axes; `z < 0` into the sand).
    pub fn new(velocity_m_per_s: [f64; 3]) -> Result<Motion, SceneError> {
        let v = velocity_m_per_s
            .iter()
            .map(|x| toml::Value::Float(*x))
            .collect();
        from_required("motion", vec![("velocity_m_per_s", toml::Value::Array(v))])
    }
}

impl From<bool> for SetValue {
    fn from(b: bool) -> Self {
        SetValue::Bool(b)
    }
}

impl From<i64> for SetValue {
    fn from(i: i64) -> Self {
        SetValue::Int(i)
    }
}

impl From<f64> for SetValue {
    fn from(x: f64) -> Self {
        SetValue::Float(x)
    }
}

impl From<&str> for SetValue {
    fn from(s: &str) -> Self {
        SetValue::Text(s.to_string())
    }
}

impl From<String> for SetValue {
    fn from(s: String) -> Self {
        SetValue::Text(s)
    }
}

impl<const N: usize> From<[f64; N]> for SetValue {
    fn from(a: [f64; N]) -> Self {
        SetValue::List(a.iter().map(|x| SetValue::Float(*x)).collect())
    }
}

impl From<Vec<f64>> for SetValue {
    fn from(v: Vec<f64>) -> Self {
        SetValue::List(v.into_iter().map(SetValue::Float).collect())
    }
}
