//! The [`section!`] macro: a section's struct and its keys' [`KeySpec`](super::schema::KeySpec)s
//! from one declaration per key (see [`schema`](super::schema) for what follows from it).

/// Declare a section's struct and its keys in one place.
///
/// ```text
/// section! {
///     /// docs of the struct
///     pub struct Stepper in "stepper" {
///         /// docs of the field
///         pub slope_deg: f64 = 90.0 {
///             unit: "deg",
///             allowed: Allowed::Number(Bounds::within(0.0, 90.0)),
///             note: "90 = horizontal plate",
///             meaning: "the paper's `phi` ...",
///         }
///         /// keys declared once for several sections, flat in this one's table
///         #[serde(flatten)]
///         pub geometry: ShapeGeometry = flatten
///     }
/// }
/// ```
///
/// The default is one token: `required`, `none` (an `Option` field), a literal, an array
/// literal, or any expression in parentheses. `section! { default: ... }` also implements
/// `Default` from the keys' defaults (every key must have one).
///
/// `flatten` embeds a struct declared with `section! { embedded: ... }` (a `default:` section
/// that other sections share): its keys are this section's keys, written flat in its table, in
/// the embedded struct's order at the field's place; the field needs `#[serde(flatten)]` (for
/// `Serialize`). An embedded struct's keys have no section of their own: they are checked and
/// named in messages as keys of the section that embeds them.
///
/// It generates the struct (`Serialize`), its `Deserialize` (unknown keys are errors naming the
/// allowed ones, missing keys take their default, a missing `required` key is serde's "missing
/// field"), the associated `SPEC: SectionSpec` (the embedded keys in it) and `check_keys`.
macro_rules! section {
    (default: $($rest:tt)*) => {
        section!(@body $($rest)*);
        section!(@check_keys $($rest)*);
        section!(@default $($rest)*);
    };
    (embedded: $($rest:tt)*) => {
        section!(@body $($rest)*);
        section!(@default $($rest)*);
        section!(@take $($rest)*);
    };
    (@default
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal {
            $(
                $(#[$fmeta:meta])*
                pub $field:ident : $ty:ty = $default:tt $({ $($spec:tt)* })?
            )*
        }
    ) => {
        impl Default for $name {
            #[allow(unused_parens)]
            fn default() -> Self {
                Self { $( $field: section!(@value $default), )* }
            }
        }
    };
    (@check_keys
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal { $($fields:tt)* }
    ) => {
        impl $name {
            /// Check every key's value against its [`KeySpec::allowed`], in declaration order.
            pub(crate) fn check_keys(&self, path: &::std::path::Path) -> Result<(), $crate::SceneError> {
                self.check_keys_in(path, $section)
            }
        }
    };
    (@take
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal {
            $(
                $(#[$fmeta:meta])*
                pub $field:ident : $ty:ty = $default:tt $({ $($spec:tt)* })?
            )*
        }
    ) => {
        impl $name {
            /// Read the value of `key` from `map` if it is one of this struct's keys (for the
            /// `Deserialize` of a section that embeds it); `false` if it is not.
            pub(crate) fn take<'de, A: ::serde::de::MapAccess<'de>>(
                &mut self,
                key: &str,
                map: &mut A,
            ) -> Result<bool, A::Error> {
                $( section!(@take_into self, $field, $default, key, map); )*
                Ok(false)
            }
        }
    };
    (@take_into $s:ident, $field:ident, flatten, $key:ident, $map:ident) => {
        if $s.$field.take($key, $map)? {
            return Ok(true);
        }
    };
    (@take_into $s:ident, $field:ident, $d:tt, $key:ident, $map:ident) => {
        if $key == stringify!($field) {
            $s.$field = $map.next_value()?;
            return Ok(true);
        }
    };
    (@value required) => { compile_error!("a section with Default has a required key") };
    (@value none) => { None };
    (@value flatten) => { Default::default() };
    (@value $d:tt) => { $d };
    (@slot $ty:ty, flatten) => { <$ty as Default>::default() };
    (@slot $ty:ty, $d:tt) => { Option::<$ty>::None };
    (@read $field:ident, flatten, $key:ident, $map:ident) => { $field.take(&$key, &mut $map)? };
    (@read $field:ident, $d:tt, $key:ident, $map:ident) => {
        if $key == stringify!($field) {
            $field = Some($map.next_value()?);
            true
        } else {
            false
        }
    };
    (@get $raw:expr, $field:ident, $E:ty, required) => {
        match $raw {
            Some(v) => v,
            None => return Err(<$E as ::serde::de::Error>::missing_field(stringify!($field))),
        }
    };
    (@get $raw:expr, $field:ident, $E:ty, none) => { $raw.unwrap_or(None) };
    (@get $raw:expr, $field:ident, $E:ty, flatten) => { $raw };
    (@get $raw:expr, $field:ident, $E:ty, $d:tt) => {
        match $raw {
            Some(v) => v,
            None => $d,
        }
    };
    (@spec_default $ty:ty, required) => { $crate::scene::schema::KeyDefault::Required };
    (@spec_default $ty:ty, none) => { $crate::scene::schema::KeyDefault::Absent };
    (@spec_default $ty:ty, $d:tt) => {
        $crate::scene::schema::KeyDefault::Value(|| toml::Value::try_from::<$ty>($d).ok())
    };
    (@note) => { "" };
    (@note $note:literal) => { $note };
    // The keys a field contributes to its section's `SPEC`: its own, or the embedded struct's.
    (@keys $field:ident, $ty:ty, flatten) => { <$ty>::SPEC.keys };
    (@keys $field:ident, $ty:ty, $default:tt
        unit: $unit:literal,
        allowed: $allowed:expr,
        $( note: $note:literal, )?
        meaning: $meaning:literal $(,)?
    ) => {
        &[$crate::scene::schema::KeySpec {
            name: stringify!($field),
            unit: $unit,
            default: section!(@spec_default $ty, $default),
            allowed: $allowed,
            note: section!(@note $($note)?),
            meaning: $meaning,
        }]
    };
    (@names $field:ident, $ty:ty, flatten) => { <$ty>::SPEC.key_names };
    (@names $field:ident, $ty:ty, $default:tt) => { &[stringify!($field)] };
    (@check $s:ident, $field:ident, flatten, $path:ident, $section:ident) => {
        $s.$field.check_keys_in($path, $section)?;
    };
    (@check $s:ident, $field:ident, $d:tt, $path:ident, $section:ident) => {
        if let Some(spec) = Self::SPEC.key(stringify!($field)) {
            spec.check($path, $section, $s.$field.view())?;
        }
    };
    (@body
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal {
            $(
                $(#[$fmeta:meta])*
                pub $field:ident : $ty:ty = $default:tt $({ $($spec:tt)* })?
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, ::serde::Serialize)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
        }

        impl<'de> ::serde::Deserialize<'de> for $name {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                // serde's messages (unknown key, wrong type, missing key) and the struct's name
                // in them are those of a derived impl; a key is refused as it is read, so that
                // the message carries the key's place in the file.
                struct Fields;
                impl<'de> ::serde::de::Visitor<'de> for Fields {
                    type Value = $name;
                    fn expecting(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                        f.write_str(concat!("struct ", stringify!($name)))
                    }
                    #[allow(unused_parens)]
                    fn visit_map<A: ::serde::de::MapAccess<'de>>(
                        self,
                        mut map: A,
                    ) -> Result<$name, A::Error> {
                        let names = $name::SPEC.key_names;
                        $( let mut $field = section!(@slot $ty, $default); )*
                        while let Some(key) =
                            map.next_key_seed($crate::scene::declare::KeyIn(names))?
                        {
                            let taken = false $( || section!(@read $field, $default, key, map) )*;
                            if !taken {
                                return Err(<A::Error as ::serde::de::Error>::unknown_field(&key, names));
                            }
                        }
                        Ok($name {
                            $( $field: section!(@get $field, $field, A::Error, $default), )*
                        })
                    }
                }
                d.deserialize_struct(stringify!($name), $name::SPEC.key_names, Fields)
            }
        }

        impl $name {
            /// This section's keys (an embedded struct's among them, at its field's place).
            pub const SPEC: $crate::scene::schema::SectionSpec = {
                use $crate::scene::declare::{count, joined};
                use $crate::scene::schema::KeySpec;
                const PARTS: &[&[KeySpec]] = &[
                    $( section!(@keys $field, $ty, $default $($($spec)*)?), )*
                ];
                const NAME_PARTS: &[&[&str]] = &[ $( section!(@names $field, $ty, $default), )* ];
                const N: usize = count(PARTS);
                const KEYS: [KeySpec; N] = joined(PARTS);
                const NAMES: [&str; N] = joined(NAME_PARTS);
                $crate::scene::schema::SectionSpec {
                    name: $section,
                    keys: &KEYS,
                    key_names: &NAMES,
                }
            };

            /// Check every key's value against its [`KeySpec::allowed`], in declaration order,
            /// naming it `section.key` in messages.
            pub(crate) fn check_keys_in(
                &self,
                path: &::std::path::Path,
                section: &str,
            ) -> Result<(), $crate::SceneError> {
                #[allow(unused_imports)]
                use $crate::scene::schema::AsView;
                $( section!(@check self, $field, $default, path, section); )*
                Ok(())
            }
        }
    };
    ($(#[$meta:meta])* pub struct $($rest:tt)*) => {
        section!(@body $(#[$meta])* pub struct $($rest)*);
        section!(@check_keys $(#[$meta])* pub struct $($rest)*);
    };
}
pub(crate) use section;

/// The number of elements in `parts` (of a section's own keys and the keys it embeds).
pub(crate) const fn count<T>(parts: &[&[T]]) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < parts.len() {
        n += parts[i].len();
        i += 1;
    }
    n
}

/// The elements of `parts` one after the other (`N` of them, at least one): a section's
/// [`SectionSpec::keys`](super::schema::SectionSpec::keys) and
/// [`SectionSpec::key_names`](super::schema::SectionSpec::key_names).
pub(crate) const fn joined<T: Copy, const N: usize>(parts: &[&[T]]) -> [T; N] {
    let mut first = 0;
    while first < parts.len() && parts[first].is_empty() {
        first += 1;
    }
    assert!(first < parts.len(), "a section has keys");
    let mut out = [parts[first][0]; N];
    let (mut n, mut i) = (0, 0);
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            out[n] = parts[i][j];
            n += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(n == N, "N is the number of elements");
    out
}

/// A section's key as serde reads it: refused, naming the allowed keys, unless it is one of
/// them (inside the key's own deserializer, so that the file's line and column are the key's).
pub(crate) struct KeyIn(pub &'static [&'static str]);

impl<'de> serde::de::DeserializeSeed<'de> for KeyIn {
    type Value = String;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<String, D::Error> {
        let key = <String as serde::Deserialize>::deserialize(d)?;
        if self.0.contains(&key.as_str()) {
            Ok(key)
        } else {
            Err(<D::Error as serde::de::Error>::unknown_field(&key, self.0))
        }
    }
}
