//! Scene files (TOML): what a run simulates. Every key is declared once below, with its unit,
//! default, allowed values and meaning ([`schema`]); the tables of `scenes/README.md` are
//! generated from these declarations (a test compares them). Unknown keys are errors.
//!
//! Conventions: world `+z` up, SI units; angles in degrees only here, at the edge where people
//! type them (`*_deg`), radians everywhere inside.
//!
//! `stepper.slope_deg` is the seed paper's `phi`: 90 is a horizontal plate, smaller values tilt
//! it about the world `y` axis (attack angle `beta = 90 - phi` from horizontal), its lower edge
//! towards `+x`.
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | the types: one `section!` per table, [`Scene`], [`LoadedScene`] |
//! | `declare.rs` | the `section!` macro: a struct and its keys' specs from one declaration |
//! | [`schema`] | what a key's declaration says, and what follows from it (checks, messages) |
//! | `table.rs` | the README's key tables and `check`'s values with units |
//! | `load.rs` | [`load`], [`parse`]: TOML with line and column in every message |
//! | `overrides.rs` | `--set section.key=value`: the key, the value read from its text |
//! | `builder.rs` | [`SceneBuilder`]: a hopper scene in code, section by section or key by key (`--set` fills it), checked as a file is |
//! | `builder_general.rs` | [`GeneralBuilder`]: the same for a general scene (`[[body]]`, `[[joint]]`, `[[drive]]`) |
//! | `validate.rs` | [`Scene::validate`]: each key's range, then the checks across keys |
//! | `mass_keys.rs` | the stepper's given centre of mass and inertia, and when they are used |
//! | `solver.rs` | the `[solver]` section: the steps and rapier's solve |
//! | `terrain.rs` | the `[terrain]` section (the free surface: hillside, heightfield) |
//! | [`limits`] | the run's limits (speed, depth, distance), which bound the keys that set a start |
//! | `assembly.rs`, `assembly_check.rs` | the general world: `[[body]]`, `[[joint]]`, `[[drive]]` ([`GeneralScene`]) |
//! | `locomotion.rs` | the general world's `[locomotion]` section (a walker's base and feet) |
//! | `rearm.rs` | the general world's `[[rearm]]` (the re-arm drive of a spring lock) |

pub mod assembly;
mod assembly_check;
mod assembly_hopper;
mod assembly_load;
mod builder;
mod builder_general;
mod declare;
pub mod limits;
mod load;
pub mod locomotion;
mod mass_keys;
mod message;
mod overrides;
pub mod rearm;
pub mod robot;
mod robot_attach;
mod robot_mesh;
mod robot_model;
pub mod schema;
mod solver;
mod stepper;
mod table;
mod terrain;
mod urdf_text;
mod validate;
pub mod wheel_testbed;

pub use assembly::{GeneralScene, LoadedGeneral};
pub use assembly_check::WORLD;
pub use assembly_load::{is_general, load_general, parse_general};
pub use builder::SceneBuilder;
pub use builder_general::GeneralBuilder;
pub use limits::MAX_SPEED_M_PER_S;
pub use load::{load, parse};
pub use mass_keys::{inertia_tensor, stepper_mass_from_scene};
pub use overrides::{SetValue, set_text};
pub use schema::{SectionSpec, allowed_of, keys_of};
pub use solver::Solver;
pub use stepper::{OpenSurface, Opening, Shape, ShapeGeometry, Stepper};
pub use terrain::Terrain;
pub use wheel_testbed::{LoadedWheel, WheelTestbed, is_wheel_testbed, load_wheel_testbed};

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use declare::section;
use schema::{Allowed, Bound, Bounds};

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    #[serde(default)]
    pub scene: SceneInfo,
    #[serde(default)]
    pub world: World,
    #[serde(default)]
    pub medium: Medium,
    /// The sand's free surface (default: flat at `medium.surface_z_m`).
    #[serde(default)]
    pub terrain: Terrain,
    /// The hopper body (needs `[hopper]`).
    #[serde(default)]
    pub body: Option<Body>,
    pub stepper: Stepper,
    /// Joins body and stepper with the spring mechanism.
    #[serde(default)]
    pub hopper: Option<Hopper>,
    /// Prescribed motion of the stepper (drag tests).
    #[serde(default)]
    pub motion: Option<Motion>,
    /// Hop after hop (needs `[hopper]`): settle, re-arm, lean, hop again.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub traverse: Option<Traverse>,
    #[serde(default)]
    pub solver: Solver,
    #[serde(default)]
    pub stop: Stop,
    #[serde(default)]
    pub output: Output,
}

/// Every section, in the order of [`Scene`]'s fields (a test checks that they match).
pub const SECTIONS: &[SectionSpec] = &[
    SceneInfo::SPEC,
    World::SPEC,
    Medium::SPEC,
    Terrain::SPEC,
    Body::SPEC,
    Stepper::SPEC,
    Hopper::SPEC,
    Motion::SPEC,
    Traverse::SPEC,
    Solver::SPEC,
    Stop::SPEC,
    Output::SPEC,
];

/// Every section that `--set section.key=value` may name.
pub const SETTABLE_SECTIONS: &[&str] = &schema::section_names::<{ SECTIONS.len() }>(SECTIONS);

section! {
    default:
    /// Names for outputs.
    pub struct SceneInfo in "scene" {
        pub name: String = (String::new()) {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "name used in outputs",
        }
        pub description: String = (String::new()) {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "free text",
        }
    }
}

section! {
    default:
    pub struct World in "world" {
        /// Magnitude of gravity along `-z`, m/s^2.
        pub gravity_m_per_s2: f64 = 9.81 {
            unit: "m/s^2",
            allowed: Allowed::Number(Bounds::within(0.0, 1000.0)),
            meaning: "gravity along `-z`; at most 1000 (about 100 g, beyond any planet's surface gravity); the medium's stress follows it (`medium.scale_with_gravity`) and so does the flight step (`solver.dt_flight_s`)",
        }
    }
}

/// Sand law of a scene: the law registry's kind (`sandhopper_rft::law::LawKind`), so that a
/// new law is registered in one place and every scene, flag and table takes it from there.
pub use sandhopper_rft::law::LawKind as LawName;

section! {
    default:
    pub struct Medium in "medium" {
        pub law: LawName = (LawName::DEFAULT) {
            unit: "-",
            allowed: Allowed::Choice(&LawName::NAMES),
            // The README adds each registered law's description (`KeySpec::meaning_text`).
            meaning: "default `rft3d` (the one law here that is right for motion at any angle to a facet; see README, \"Which sand law\")",
        }
        /// `generic`, `lp-poppy`, `cp-poppy` or `custom` (then `custom_coefficients`).
        pub coefficients: String = ("generic".to_string()) {
            unit: "-",
            allowed: Allowed::Choice(&["generic", "lp-poppy", "cp-poppy", "custom"]),
            meaning: "Fourier coefficient set",
        }
        /// Nine numbers, N/cm^3, order A00 A10 B11 B01 B-11 C11 C01 C-11 D10.
        pub custom_coefficients: Option<Vec<f64>> = none {
            unit: "N/cm^3",
            allowed: Allowed::Coefficients,
            note: "A00 A10 B11 B01 B-11 C11 C01 C-11 D10",
            meaning: "`A00 A10 B11 B01 B-11 C11 C01 C-11 D10`, with `coefficients = \"custom\"`",
        }
        /// Scaling factor of the medium (silica sand of the paper: 2.0).
        pub zeta: f64 = 2.0 {
            unit: "-",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "scaling factor of the medium (stress per depth of a horizontal plate pushed down, N/cm^3, with the generic set), at `reference_gravity_m_per_s2`",
        }
        /// Gravity at which `zeta` is given, m/s^2.
        pub reference_gravity_m_per_s2: f64 = 9.81 {
            unit: "m/s^2",
            allowed: Allowed::Number(Bounds { lo: Bound::Excl(0.0), hi: Bound::Incl(1000.0) }),
            meaning: "the gravity at which `zeta` holds (where the sand was measured)",
        }
        /// Whether the medium's stress scale follows gravity (`zeta g / g_ref`).
        pub scale_with_gravity: bool = true {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "RFT stress is proportional to `rho g` (3D-RFT's `xi_n = rho_c g f(mu)`, Agarwal et al. 2023; Slonaker et al. 2017): `true` uses `zeta * world.gravity_m_per_s2 / reference_gravity_m_per_s2` and, for `rft3d` with `internal_friction`, the world's gravity; `false` uses `zeta` and `reference_gravity_m_per_s2` whatever the world's gravity (docs/physics/gravity-scaling.md)",
        }
        /// Height of the free surface, m.
        pub surface_z_m: f64 = 0.0 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(-limits::MAX_DISTANCE_M, limits::MAX_DISTANCE_M)),
            meaning: "height of the free surface",
        }
        /// Bulk density, kg/m^3 (dynamic-rft only).
        pub density_kg_per_m3: f64 = 1600.0 {
            unit: "kg/m^3",
            allowed: Allowed::Number(Bounds::within(0.0, 30000.0)),
            meaning: "bulk density (`dynamic-rft`); at most 30000, denser than any solid (osmium: 22590)",
        }
        /// Inertial coefficient (dynamic-rft only).
        pub lambda: f64 = 1.0 {
            unit: "-",
            allowed: Allowed::Number(Bounds::within(0.0, 100.0)),
            meaning: "inertial coefficient (`dynamic-rft`); of order 1 in Agarwal et al. 2021, at most 100",
        }
        /// Internal friction `mu_int` of the medium (rft3d only); none: `xi_n` from `zeta`.
        pub internal_friction: Option<f64> = none {
            unit: "-",
            allowed: Allowed::Number(Bounds::within(0.0, 0.9)),
            meaning: "`rft3d`: the medium's internal friction `mu_int`, with `density_kg_per_m3` and gravity giving `xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)` (Agarwal et al. 2023, fitted over `[0, 0.9]`); unset: `xi_n` is calibrated so that a horizontal plate pushed down feels `zeta` N/cm^3 per depth, as with `rft`",
        }
        /// Intruder-surface friction `mu_surf` (rft3d only).
        pub surface_friction: f64 = 0.4 {
            unit: "-",
            allowed: Allowed::Number(Bounds::within(0.0, 2.0)),
            meaning: "`rft3d`: friction coefficient between the sand and the intruder's surface, the cap `mu_surf` of the tangential stress (0: frictionless; at most 2)",
        }
        /// Recoverable fraction of the work stored by loading (elasto-plastic RFT; 0 = off).
        pub recoverable_fraction: f64 = 0.0 {
            unit: "-",
            allowed: Allowed::Number(Bounds::within(0.0, 1.0)),
            meaning: "elasto-plastic RFT (the resistive laws `rft`, `dynamic-rft`, `rft3d`): fraction `r` of the work stored while a body loads the sand that its elastic unloading gives back; 0 is quasi-static RFT exactly (docs/physics/elastoplastic-study.md)",
        }
    }
}

section! {
    pub struct Body in "body" {
        /// Mass, kg.
        pub mass_kg: f64 = required {
            unit: "kg",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "the hopper body `Mb`",
        }
        /// Full side lengths of the body's box, m: inertia, drawing and sand contact.
        pub size_m: [f64; 3] = [0.10, 0.10, 0.04] {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::POSITIVE },
            meaning: "its box: inertia (uniform density), drawing, sand contact on landing",
        }
    }
}

/// How the hopper body may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Guide {
    /// Vertical translation only, as the paper's one-dimensional model (and rig).
    Vertical,
    /// Free in all six degrees of freedom.
    Free,
}

section! {
    pub struct Hopper in "hopper" {
        /// `ks`, N/m.
        pub spring_stiffness_n_per_m: f64 = required {
            unit: "N/m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`ks`",
        }
        /// `cs`, N s/m.
        pub damping_n_s_per_m: f64 = 0.0 {
            unit: "N s/m",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "`cs`",
        }
        /// `d`, initial compression of the spring, m (< natural length).
        pub precompression_m: f64 = required {
            unit: "m",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            note: "less than hopper.natural_length_m",
            meaning: "`d`, less than `natural_length_m`",
        }
        /// Distance from the stepper's origin to the body's centre of mass along the hopper axis
        /// at natural length, m (> precompression).
        pub natural_length_m: f64 = 0.08 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "stepper origin to body centre of mass along the axis at natural length",
        }
        /// Lock the spring when it reaches its natural length (the paper's mechanism).
        pub lock_at_natural_length: bool = true {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "lock the spring at natural length (momentum conserved), as the paper",
        }
        /// Hold the spring at its precompression while both bodies sink to rest in the sand
        /// under their own weight, then fire.
        pub settle_before_fire: bool = false {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "before firing, hold the spring locked at its precompression until the hopper rests in the sand (`stop.settle_speed_m_per_s` for 50 ms) or `settle_max_s` passed, then release it; the rise is counted from there",
        }
        /// Longest hold of `settle_before_fire`, s.
        pub settle_max_s: f64 = 1.0 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(0.0, 100.0)),
            meaning: "with `settle_before_fire`: release after this long even if not at rest",
        }
        /// Tilt of the hopper axis from the vertical at launch, deg.
        pub launch_tilt_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(-89.0, 89.0)),
            meaning: "tilt of the hopper axis from vertical",
        }
        /// Direction of the tilt (the axis leans towards this azimuth from +x), deg.
        pub launch_azimuth_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(-360.0, 360.0)),
            meaning: "direction the axis leans to, from `+x`; at most one turn either way",
        }
        pub guide: Guide = (Guide::Vertical) {
            unit: "-",
            allowed: Allowed::Choice(&["vertical", "free"]),
            meaning: "`vertical`: both bodies translate along `z` only, no rotation (the paper's 1-D model; needs tilt 0); `free`: six degrees of freedom",
        }
    }
}

section! {
    default:
    /// Hop after hop: after each landing the hopper settles (`stop.settle_speed_m_per_s`), a
    /// drive compresses the spring back to `hopper.precompression_m` over `rearm_time_s`, the
    /// drive lets go; in flight an attitude actuator leans the axis by `hopper.launch_tilt_deg`
    /// towards the azimuth the heading controller picked.
    pub struct Traverse in "traverse" {
        /// The general world's spring lock the traverse re-arms.
        pub joint: Option<String> = none {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "general scenes only (required there): the `prismatic` joint with `lock_at_rest` whose hop the traverse repeats, the hopper mechanism (README \"The hopper in the general syntax\"); a hopper scene's traverse re-arms its `[hopper]` spring and has none",
        }
        /// Number of hops (the first is the scene's precompressed launch).
        pub hops: usize = 5 {
            unit: "-",
            allowed: Allowed::Whole { min: 1, max: 1000 },
            meaning: "hops to make, the first from the scene's precompressed start; fewer if the distance is reached, the hopper is stuck or it topples",
        }
        /// Stop once the body's horizontal travel from its start reaches this, m.
        pub max_distance_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "stop after the hop whose landing takes the body's centre of mass this far (horizontally) from its start; unset: no limit",
        }
        /// Time over which the drive compresses the spring back to its precompression, s.
        pub rearm_time_s: f64 = 0.2 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-3, 100.0)),
            meaning: "time over which the re-arm drive (a position servo between stepper and body, along the axis) compresses the spring from natural length back to `hopper.precompression_m`, at constant speed; then it lets go",
        }
        /// Stiffness of the re-arm drive's position servo, N/m.
        pub drive_stiffness_n_per_m: f64 = 1e6 {
            unit: "N/m",
            allowed: Allowed::Number(Bounds::within(1.0, 1e9)),
            meaning: "stiffness of the re-arm drive's servo (implicit, critically damped with the reduced mass); it lags its target by the spring force over this",
        }
        /// Goal heading of the traverse, deg from `+x` towards `+y`.
        pub heading_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(-360.0, 360.0)),
            meaning: "goal heading from `+x` towards `+y`: the controller keeps the hopper on the line through its start along this heading",
        }
        /// Look-ahead distance of the heading controller (pure pursuit), m.
        pub lookahead_m: f64 = 0.3 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "the controller leans each hop towards the point this far ahead along the goal line from the hopper's foot on it (pure pursuit): drift off the line is steered back",
        }
        /// Stiffness of the attitude actuator's PD law, N m/rad.
        pub attitude_stiffness_n_m_per_rad: f64 = 0.5 {
            unit: "N m/rad",
            allowed: Allowed::Number(Bounds::within(0.0, 1e3)),
            meaning: "attitude actuator (a torque on the body, e.g. a reaction wheel, on in flight): torque `kp (a x a*) - kd omega`, `a` the body axis, `a*` the commanded lean",
        }
        /// Damping of the attitude actuator's PD law, N m s/rad.
        pub attitude_damping_n_m_s_per_rad: f64 = 0.02 {
            unit: "N m s/rad",
            allowed: Allowed::Number(Bounds::within(0.0, 1e3)),
            meaning: "attitude actuator's damping `kd` on the body's angular velocity",
        }
        /// Largest torque of the attitude actuator, N m.
        pub attitude_max_torque_n_m: f64 = 0.1 {
            unit: "N m",
            allowed: Allowed::Number(Bounds::within(0.0, 1e3)),
            meaning: "the attitude actuator's torque is clipped to this magnitude (0: no actuator, the axis stays where landing left it)",
        }
        /// Step while the hopper re-arms at rest in the sand, s.
        pub dt_rest_s: f64 = 1e-4 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-8, 1e-2)),
            meaning: "step while the hopper re-arms at rest in the sand; the sand, spring and drive are implicit motors there (BENCHMARKS.md, the convergence table)",
        }
        /// Longest travel of any point of the bodies in one step while a landed hopper settles, m.
        pub settle_travel_m: f64 = 3e-5 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(0.0, 1e-3)),
            meaning: "while a landed hopper settles, the step is the contact step times the largest power of 2 that keeps every body point's travel per step within this, up to `dt_rest_s` (0: the contact step until the hopper is still; BENCHMARKS.md, the convergence table)",
        }
        /// Longest wait for the hopper to settle after a landing, s.
        pub settle_max_s: f64 = 0.15 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(0.0, 100.0)),
            meaning: "after a landing the hopper re-arms once at rest (`stop.settle_speed_m_per_s` for 50 ms) or after this long, whichever comes first",
        }
        /// Tilt of the body axis from the vertical beyond which the hopper has toppled, deg.
        pub topple_tilt_deg: f64 = 60.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(1.0, 180.0)),
            meaning: "the traverse stops (`toppled`) when the body's axis leans further than this from the vertical",
        }
    }
}

section! {
    /// A stepper moved at constant velocity (kinematic), e.g. a drag test.
    pub struct Motion in "motion" {
        /// Velocity of the stepper, m/s.
        pub velocity_m_per_s: [f64; 3] = required {
            unit: "m/s",
            allowed: Allowed::Velocity,
            meaning: "the stepper moves kinematically at this velocity (drag tests)",
        }
        /// Mean force is reported over `[average_from_s, end]`.
        pub average_from_s: f64 = 0.0 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(0.0, 1e4)),
            meaning: "the mean sand force is reported over `[average_from_s, end]`; less than `stop.t_max_s`, the run's length",
        }
    }
}

/// Which axes of a body in resistive sand the sand joint holds at their probe resistance
/// (`crates/sim/src/coupling/mod.rs`, its module doc's table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SandHold {
    /// Every axis at rest is held at the resistance to a unit motion along it alone, also
    /// while the body moves on other axes.
    #[default]
    PerAxis,
    /// Only a body at rest on all six axes is held; a moving body gets on every axis the
    /// law's wrench for its actual motion.
    AtRest,
}

/// When a run ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopAt {
    /// Apex of the first hop (body centre of mass, after the lock).
    Apex,
    /// The first landing after the apex: a body back at the surface.
    Landing,
    /// At rest in the sand after landing (speeds below `settle_speed_m_per_s`).
    Settle,
    /// At `t_max_s`.
    Time,
}

section! {
    default:
    pub struct Stop in "stop" {
        pub at: StopAt = (StopAt::Apex) {
            unit: "-",
            allowed: Allowed::Choice(&["apex", "landing", "settle", "time"]),
            meaning: "first apex after the lock; first touch of the sand after it; at rest after landing; or `t_max_s`",
        }
        /// Hard end of the run, s.
        pub t_max_s: f64 = 3.0 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-6, 1e4)),
            meaning: "hard end",
        }
        /// Speed below which (for 50 ms) a landed hopper has settled, m/s.
        pub settle_speed_m_per_s: f64 = 1e-3 {
            unit: "m/s",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "speed below which (for 50 ms) a landed hopper has settled",
        }
    }
}

section! {
    default:
    pub struct Output in "output" {
        /// Sampling interval of the time series while a body is near the sand, s.
        pub history_dt_s: f64 = 1e-4 {
            unit: "s",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "time-series sampling near the sand",
        }
        /// Sampling interval in free flight, s.
        pub history_flight_dt_s: f64 = 2e-3 {
            unit: "s",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "time-series sampling in flight",
        }
        /// Loads on the foot: per-facet pressure and impulses, the mount's force and moment.
        pub foot_loads: bool = false {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "compute the loads on the foot: per facet the peak pressure and the normal and shear impulse, at the mount (the stepper's origin, where the spring attaches) the force and moment at every step; `run --out DIR` writes `foot_loads.ply`, `foot_loads.csv` and `mount.csv`, and the summary gains `peak_pressure_pa`, `peak_mount_force_n`, `peak_mount_moment_n_m` (off: the run computes none of it)",
        }
    }
}

schema::view_other!(
    LawName,
    Shape,
    Opening,
    OpenSurface,
    Guide,
    StopAt,
    SandHold
);

/// A scene with the file it came from (for messages and relative mesh paths).
#[derive(Debug, Clone)]
pub struct LoadedScene {
    pub scene: Scene,
    pub path: PathBuf,
}

impl LoadedScene {
    /// Directory that relative paths in the scene refer to.
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests;
