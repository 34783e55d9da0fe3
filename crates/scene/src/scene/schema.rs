//! The scene's keys, each declared once.
//!
//! Every key of a section is one entry of a `section!` invocation (the macro is in
//! `declare.rs`) in [`scene`](super): the struct field (name, type, doc) and its [`KeySpec`] (unit, default,
//! allowed values, meaning) side by side. From that one entry follow:
//!
//! | what | from |
//! |---|---|
//! | the field and its serde default | the macro's struct and `Deserialize` impl |
//! | the key lists of `--set` and of messages ([`keys_of`]) | [`SectionSpec::key_names`] |
//! | range checks and their "expected ..." text | [`KeySpec::check`], [`Allowed::describe`] |
//! | the "allowed: ..." text of syntax and `--set` messages | [`allowed_of`] |
//! | which `--set` values are text, which arrays have a fixed length | [`Allowed::is_text`], [`Allowed::fixed_len`] |
//! | the key tables of `scenes/README.md` | [`markdown_table`] (a test compares them) |
//! | values with units in `sandhopper check` | [`value_with_unit`] |
//!
//! Checks that tie two keys together (a mesh file only with `shape = "mesh"`, precompression
//! below the natural length, ...) are in `validate.rs`.

use super::limits::MAX_SPEED_M_PER_S;
use std::path::Path;

use crate::SceneError;

pub use super::table::{markdown_table, toml_text, value_with_unit, values_not_default};

/// One end of a number's allowed interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// No bound (any finite number).
    Open,
    /// The end itself is allowed (`>=` or `<=`).
    Incl(f64),
    /// The end itself is not allowed (`>` or `<`).
    Excl(f64),
}

/// The allowed interval of a number: always finite, and within `lo` and `hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub lo: Bound,
    pub hi: Bound,
}

impl Bounds {
    /// Any finite number.
    pub const FINITE: Bounds = Bounds {
        lo: Bound::Open,
        hi: Bound::Open,
    };
    /// A finite number > 0.
    pub const POSITIVE: Bounds = Bounds {
        lo: Bound::Excl(0.0),
        hi: Bound::Open,
    };
    /// A finite number >= 0.
    pub const NON_NEGATIVE: Bounds = Bounds {
        lo: Bound::Incl(0.0),
        hi: Bound::Open,
    };
    /// `[lo, hi]`.
    pub const fn within(lo: f64, hi: f64) -> Bounds {
        Bounds {
            lo: Bound::Incl(lo),
            hi: Bound::Incl(hi),
        }
    }

    /// Whether `v` is finite and inside.
    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.lo {
            Bound::Open => true,
            Bound::Incl(a) => v >= a,
            Bound::Excl(a) => v > a,
        };
        let hi = match self.hi {
            Bound::Open => true,
            Bound::Incl(b) => v <= b,
            Bound::Excl(b) => v < b,
        };
        v.is_finite() && lo && hi
    }

    /// `finite number > 0`, `number in [0, 90]` (without the article).
    fn phrase(&self, plural: bool) -> String {
        let noun = if plural { "numbers" } else { "number" };
        match (self.lo, self.hi) {
            (Bound::Open, Bound::Open) => format!("finite {noun}"),
            (lo, Bound::Open) => format!("finite {noun} {}", one_side(lo, ">=", ">")),
            (Bound::Open, hi) => format!("finite {noun} {}", one_side(hi, "<=", "<")),
            (lo, hi) => {
                let (lo_incl, a) = end(lo);
                let (hi_incl, b) = end(hi);
                format!(
                    "{noun} in {}{}, {}{}",
                    if lo_incl { '[' } else { '(' },
                    num(a),
                    num(b),
                    if hi_incl { ']' } else { ')' }
                )
            }
        }
    }

    /// The README's short form: `> 0`, `[0, 90]`, `finite`.
    fn short(&self) -> String {
        match (self.lo, self.hi) {
            (Bound::Open, Bound::Open) => "finite".into(),
            (lo, Bound::Open) => one_side(lo, ">=", ">"),
            (Bound::Open, hi) => one_side(hi, "<=", "<"),
            _ => {
                let p = self.phrase(false);
                p.trim_start_matches("number in ").to_string()
            }
        }
    }
}

/// Whether an end is included, and where it is.
fn end(b: Bound) -> (bool, f64) {
    match b {
        Bound::Incl(x) => (true, x),
        Bound::Excl(x) => (false, x),
        Bound::Open => (false, f64::NAN),
    }
}

fn one_side(b: Bound, incl: &str, excl: &str) -> String {
    match b {
        Bound::Incl(x) => format!("{incl} {}", num(x)),
        Bound::Excl(x) => format!("{excl} {}", num(x)),
        Bound::Open => String::new(),
    }
}

/// What a key's value may be: its kind and, for numbers, their interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Allowed {
    /// Any TOML string.
    Text,
    /// One of these strings (a serde enum, or a name looked up elsewhere).
    Choice(&'static [&'static str]),
    /// `true` or `false`.
    Bool,
    /// One number.
    Number(Bounds),
    /// One whole number in `[min, max]`.
    Whole { min: u64, max: u64 },
    /// A fixed number of numbers, each within the bounds.
    Numbers { len: usize, each: Bounds },
    /// A fixed number of whole numbers, each in `[min, max]`.
    Wholes { len: usize, min: u64, max: u64 },
    /// Three finite numbers whose magnitude is at most [`MAX_SPEED_M_PER_S`].
    Velocity,
    /// A path to a mesh file, with `shape = "mesh"`.
    MeshPath,
    /// A path to a heightfield file (CSV of heights, or 16-bit grayscale PNG).
    HeightfieldPath,
    /// Nine finite numbers of a Fourier coefficient set, with `coefficients = "custom"`.
    Coefficients,
    /// An inertia tensor: three principal moments, six or nine tensor entries.
    Inertia,
}

const COUNT_WORDS: [&str; 10] = [
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
];

fn count_word(n: usize) -> String {
    COUNT_WORDS
        .get(n)
        .map_or_else(|| n.to_string(), |w| (*w).to_string())
}

impl Allowed {
    /// What one value (or one element of an array) must be, as in "expected ...":
    /// `a finite number > 0`, `a number in [0, 90]`, `a whole number in [1, 64]`.
    pub fn describe_one(&self) -> String {
        match self {
            Allowed::Number(b) | Allowed::Numbers { each: b, .. } => {
                format!("a {}", b.phrase(false))
            }
            Allowed::Whole { min, max } | Allowed::Wholes { min, max, .. } => {
                format!("a whole number in [{min}, {max}]")
            }
            Allowed::Velocity | Allowed::Coefficients | Allowed::Inertia => {
                "a finite number".into()
            }
            other => other.describe(),
        }
    }

    /// What the whole value must be, without unit: `three finite numbers > 0`,
    /// `"plate" or "mesh"`.
    pub fn describe(&self) -> String {
        match self {
            Allowed::Text => "text (a TOML string)".into(),
            Allowed::Choice(c) => {
                let q: Vec<String> = c.iter().map(|s| format!("\"{s}\"")).collect();
                match q.split_last() {
                    Some((last, rest)) if !rest.is_empty() => {
                        format!("{} or {last}", rest.join(", "))
                    }
                    _ => q.join(""),
                }
            }
            Allowed::Bool => "true or false".into(),
            Allowed::Number(_) | Allowed::Whole { .. } => self.describe_one(),
            Allowed::Numbers { len, each } => format!("{} {}", count_word(*len), each.phrase(true)),
            Allowed::Wholes { len, min, max } => {
                format!("{} whole numbers in [{min}, {max}]", count_word(*len))
            }
            Allowed::Velocity => "three finite numbers".into(),
            Allowed::MeshPath => "a path to an .stl or .obj file".into(),
            Allowed::HeightfieldPath => {
                "a path to a .csv file of heights or a 16-bit grayscale .png".into()
            }
            Allowed::Coefficients => "nine finite numbers".into(),
            Allowed::Inertia => "three, six or nine finite numbers".into(),
        }
    }

    /// What follows the unit in messages (an example, a condition).
    fn tail(&self, default: Option<&str>) -> String {
        match (self, default) {
            (Allowed::Numbers { .. } | Allowed::Wholes { .. }, Some(d)) => format!(", e.g. {d}"),
            (Allowed::Velocity, _) => {
                format!(", a speed of at most {MAX_SPEED_M_PER_S} m/s")
            }
            (Allowed::MeshPath, _) => ", with shape = \"mesh\"".into(),
            (Allowed::Coefficients, _) => ", with coefficients = \"custom\"".into(),
            (Allowed::Inertia, _) => {
                ": [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or nine entries row by row"
                    .into()
            }
            _ => String::new(),
        }
    }

    /// The README's "allowed" column.
    fn short(&self) -> String {
        match self {
            Allowed::Text => "text".into(),
            Allowed::Choice(c) => {
                let q: Vec<String> = c.iter().map(|s| format!("`{s}`")).collect();
                q.join(", ")
            }
            Allowed::Bool => "bool".into(),
            Allowed::Number(b) => b.short(),
            Allowed::Whole { min, max } => format!("whole number in [{min}, {max}]"),
            Allowed::Numbers { each, .. } => {
                format!("each {}", each.short())
            }
            Allowed::Wholes { len, min, max } => {
                format!("{} whole numbers in [{min}, {max}]", count_word(*len))
            }
            Allowed::Velocity => {
                format!("finite, speed <= {MAX_SPEED_M_PER_S} (the run's limit)")
            }
            Allowed::MeshPath => "path to `.stl`/`.obj`".into(),
            Allowed::HeightfieldPath => "path to `.csv`/`.png`".into(),
            Allowed::Coefficients => "nine numbers".into(),
            Allowed::Inertia => "3, 6 or 9 numbers (see meaning)".into(),
        }
    }

    /// A `--set` value for this key is text as written (`scene.name=2024` is "2024").
    pub fn is_text(&self) -> bool {
        matches!(
            self,
            Allowed::Text | Allowed::Choice(_) | Allowed::MeshPath | Allowed::HeightfieldPath
        )
    }

    /// Arrays of a fixed length (serde would read the first elements of a longer one).
    pub fn fixed_len(&self) -> Option<usize> {
        match self {
            Allowed::Numbers { len, .. } | Allowed::Wholes { len, .. } => Some(*len),
            Allowed::Velocity => Some(3),
            Allowed::Coefficients => Some(9),
            _ => None,
        }
    }
}

/// A key's default.
#[derive(Debug, Clone, Copy)]
pub enum KeyDefault {
    /// The key must be given (when its section is present).
    Required,
    /// No value unless given (an `Option` field).
    Absent,
    /// This value (as TOML, for tables and messages; the field's serde default is the same
    /// expression).
    Value(fn() -> Option<toml::Value>),
}

impl KeyDefault {
    /// As the README writes it: `required`, `none`, `9.81`, `` `"rft"` ``, `` `[8, 6]` ``.
    pub fn markdown(&self) -> String {
        match self {
            KeyDefault::Required => "required".into(),
            KeyDefault::Absent => "none".into(),
            KeyDefault::Value(f) => match f() {
                Some(v @ (toml::Value::String(_) | toml::Value::Array(_))) => {
                    format!("`{}`", toml_text(&v))
                }
                Some(v) => toml_text(&v),
                None => "?".into(),
            },
        }
    }

    /// The default as TOML text, if there is one.
    pub fn text(&self) -> Option<String> {
        match self {
            KeyDefault::Value(f) => f().map(|v| toml_text(&v)),
            _ => None,
        }
    }
}

/// One key of a section.
#[derive(Debug, Clone, Copy)]
pub struct KeySpec {
    /// The key as written in the file (the struct field's name).
    pub name: &'static str,
    /// SI unit (`m`, `m/s^2`, `N s/m`), `-` for none.
    pub unit: &'static str,
    pub default: KeyDefault,
    pub allowed: Allowed,
    /// A few words after the unit in messages (`90 = horizontal plate`), may be empty.
    pub note: &'static str,
    /// What it means; the README's last column. A bound that is not obvious says why here.
    pub meaning: &'static str,
}

impl KeySpec {
    /// The full "allowed" text of messages: `a number in [0, 90] (deg; 90 = horizontal plate)`.
    pub fn allowed_text(&self) -> String {
        let mut paren: Vec<&str> = Vec::new();
        if self.unit != "-" {
            paren.push(self.unit);
        }
        if !self.note.is_empty() {
            paren.push(self.note);
        }
        let paren = if paren.is_empty() {
            String::new()
        } else {
            format!(" ({})", paren.join("; "))
        };
        format!(
            "{}{paren}{}",
            self.allowed.describe(),
            self.allowed.tail(self.default.text().as_deref())
        )
    }

    /// The README's "allowed" column.
    pub fn allowed_short(&self) -> String {
        self.allowed.short()
    }

    /// Check a value of this key (`section.name` in messages) against [`KeySpec::allowed`].
    pub fn check(&self, path: &Path, section: &str, v: View<'_>) -> Result<(), SceneError> {
        let key = format!("{section}.{}", self.name);
        let err = |key: String, value: String, allowed: String| SceneError::SceneValue {
            path: path.to_path_buf(),
            key,
            value,
            allowed,
        };
        match (self.allowed, v) {
            (Allowed::Number(b), View::Num(x)) if !b.contains(x) => {
                return Err(err(key, value(x), self.allowed.describe_one()));
            }
            (Allowed::Whole { min, max }, View::Whole(n)) if n < min || n > max => {
                return Err(err(key, n.to_string(), self.allowed.describe_one()));
            }
            (Allowed::Numbers { each, .. }, View::Nums(xs)) => {
                for (i, x) in xs.iter().enumerate() {
                    if !each.contains(*x) {
                        return Err(err(
                            format!("{key}[{i}]"),
                            value(*x),
                            self.allowed.describe_one(),
                        ));
                    }
                }
            }
            (Allowed::Wholes { min, max, .. }, View::Wholes(ns)) => {
                for (i, n) in ns.iter().enumerate() {
                    let n = *n as u64;
                    if n < min || n > max {
                        return Err(err(
                            format!("{key}[{i}]"),
                            n.to_string(),
                            self.allowed.describe_one(),
                        ));
                    }
                }
            }
            (Allowed::Velocity, View::Nums(v)) => {
                for (i, x) in v.iter().enumerate() {
                    if !x.is_finite() {
                        return Err(err(
                            format!("{key}[{i}]"),
                            value(*x),
                            "a finite number".into(),
                        ));
                    }
                }
                let speed = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if speed > MAX_SPEED_M_PER_S {
                    let parts: Vec<String> = v.iter().map(|x| value(*x)).collect();
                    return Err(err(
                        key,
                        format!("[{}] (speed {} m/s)", parts.join(", "), value(speed)),
                        format!(
                            "a speed of at most {MAX_SPEED_M_PER_S} m/s (the run's limit: the run stops a faster body)"
                        ),
                    ));
                }
            }
            // Strings, enums and booleans are checked by serde (their type) and by the
            // cross-key checks; a test checks that every key's view fits its kind.
            _ => {}
        }
        Ok(())
    }
}

/// A field's value as [`KeySpec::check`] sees it.
#[derive(Debug, Clone, Copy)]
pub enum View<'a> {
    Num(f64),
    Whole(u64),
    Nums(&'a [f64]),
    Wholes(&'a [usize]),
    /// Text, enums, booleans, optional values: nothing to check by range.
    Other,
}

/// The [`View`] of a field type.
pub trait AsView {
    fn view(&self) -> View<'_>;
}

impl AsView for f64 {
    fn view(&self) -> View<'_> {
        View::Num(*self)
    }
}
impl AsView for usize {
    fn view(&self) -> View<'_> {
        View::Whole(*self as u64)
    }
}
/// An optional number is checked by range when it is given.
impl AsView for Option<f64> {
    fn view(&self) -> View<'_> {
        match self {
            Some(x) => View::Num(*x),
            None => View::Other,
        }
    }
}
impl<const N: usize> AsView for [f64; N] {
    fn view(&self) -> View<'_> {
        View::Nums(self)
    }
}
impl<const N: usize> AsView for Option<[f64; N]> {
    fn view(&self) -> View<'_> {
        match self {
            Some(a) => View::Nums(a),
            None => View::Other,
        }
    }
}
impl<const N: usize> AsView for [usize; N] {
    fn view(&self) -> View<'_> {
        View::Wholes(self)
    }
}
/// `impl AsView` with [`View::Other`] for types checked elsewhere (text, enums, options).
macro_rules! view_other {
    ($($t:ty),*) => {
        $(
            impl $crate::scene::schema::AsView for $t {
                fn view(&self) -> $crate::scene::schema::View<'_> {
                    $crate::scene::schema::View::Other
                }
            }
        )*
    };
}
pub(crate) use view_other;
view_other!(String, bool, Option<String>, Option<Vec<f64>>);

/// A section: its name and its keys, in declaration order.
#[derive(Debug, Clone, Copy)]
pub struct SectionSpec {
    pub name: &'static str,
    pub keys: &'static [KeySpec],
    pub key_names: &'static [&'static str],
}

impl SectionSpec {
    /// The key named `name`.
    pub fn key(&self, name: &str) -> Option<&'static KeySpec> {
        self.keys.iter().find(|k| k.name == name)
    }

    /// `stepper.mass_kg`, `hopper.spring_stiffness_n_per_m and hopper.precompression_m`.
    pub fn required_keys(&self) -> String {
        let r: Vec<String> = self
            .keys
            .iter()
            .filter(|k| matches!(k.default, KeyDefault::Required))
            .map(|k| format!("{}.{}", self.name, k.name))
            .collect();
        if r.is_empty() {
            "its keys (see scenes/README.md)".into()
        } else {
            r.join(" and ")
        }
    }
}

/// The spec of `section.key`.
pub fn spec_of(section: &str, key: &str) -> Option<&'static KeySpec> {
    section_spec(section).and_then(|s| s.key(key))
}

/// The spec of a section.
pub fn section_spec(section: &str) -> Option<&'static SectionSpec> {
    super::SECTIONS.iter().find(|s| s.name == section)
}

/// The keys of each section, in declaration order (empty for an unknown section).
pub fn keys_of(section: &str) -> &'static [&'static str] {
    section_spec(section).map_or(&[], |s| s.key_names)
}

/// What a key allows (value range and unit), for messages.
pub fn allowed_of(section: &str, key: &str) -> Option<String> {
    spec_of(section, key).map(KeySpec::allowed_text)
}

/// [`allowed_of`], or a pointer to the README.
pub(crate) fn allowed_or_readme(section: &str, key: &str) -> String {
    allowed_of(section, key).unwrap_or_else(|| "see scenes/README.md".into())
}

/// `body.size_m[1]` -> (`body.size_m`, Some(1)).
pub(crate) fn split_index(key: &str) -> (&str, Option<usize>) {
    match key.split_once('[') {
        Some((base, rest)) => (base, rest.trim_end_matches(']').parse().ok()),
        None => (key, None),
    }
}

/// The spec of a dotted key (`section.key` or `section.key[i]`).
pub(crate) fn spec_of_dotted(key: &str) -> Option<&'static KeySpec> {
    let (base, _) = split_index(key);
    let (section, name) = base.split_once('.')?;
    spec_of(section, name)
}

/// Every section's name, in the order of [`SECTIONS`](super::SECTIONS).
pub(crate) const fn section_names<const N: usize>(sections: &[SectionSpec]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = sections[i].name;
        i += 1;
    }
    out
}

/// A limit as people write it: `1e-8` rather than `0.00000001`, `1e4` rather than `10000`.
pub(crate) fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() < 0.05 || x.abs() >= 1e4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A value in a message: short even when huge or tiny (`1e308`, not 309 digits).
pub(crate) fn value(x: f64) -> String {
    if x.is_finite() && x != 0.0 && (x.abs() < 1e-5 || x.abs() >= 1e16) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
