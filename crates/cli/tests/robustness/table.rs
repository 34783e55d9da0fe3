//! The table's row type: where a row's scene comes from, which commands it runs, its exit
//! code and the words its message must hold.

/// Where a row's scene comes from.
#[derive(Debug, Clone, Copy)]
pub enum Src {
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
pub enum Cmds {
    Both,
    Check,
    Run,
}

#[derive(Debug)]
pub struct Case {
    pub name: &'static str,
    pub src: Src,
    pub args: &'static [&'static str],
    pub code: i32,
    pub words: &'static [&'static str],
    /// Text whose line `@` refers to.
    pub line_of: Option<&'static str>,
    pub cmds: Cmds,
}

pub const fn case(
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
    pub const fn at(mut self, text: &'static str) -> Case {
        self.line_of = Some(text);
        self
    }
    pub const fn only(mut self, c: Cmds) -> Case {
        self.cmds = c;
        self
    }
}

pub const BLOW_UP: &[&str] = &[
    "--set",
    "medium.law=paper",
    "--set",
    "medium.zeta=1e7",
    "--set",
    "solver.dt_contact_s=1e-3",
];

/// A valid hopper scene the rows edit.
pub const BASE: &str = r#"# base scene of robustness.rs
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
