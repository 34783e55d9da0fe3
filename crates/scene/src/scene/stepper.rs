//! The `[stepper]` section: the foot, a generated shape ([`crate::shapes`]) or a mesh file,
//! with its mass and how it is mounted; and [`ShapeGeometry`], the shape's keys (dimensions,
//! facets, a mesh file's scale) that `[stepper]` and `[[body]]` share, declared once.

use super::declare::section;
use super::limits::MAX_DEPTH_M;
use super::schema::{Allowed, Bounds};
use serde::{Deserialize, Serialize};

/// Stepper geometry: a generated shape ([`crate::shapes`]) or a mesh file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// A flat plate `width x height x thickness`, tilted by `slope_deg`.
    Plate,
    /// A mesh file (STL or OBJ).
    Mesh,
    /// A disk meeting the sand end-on: radius `radius_m`, length `thickness_m` along `z`.
    Disk,
    /// A cylinder lying sideways: radius `radius_m`, length `width_m` along `y`.
    Cylinder,
    /// A cone (spike), apex down: base radius `radius_m`, height `length_m`.
    Cone,
    /// A wedge, edge down along `y`: top `height_m` (x) by `width_m` (y), depth `length_m`.
    Wedge,
    /// A curved shell (C-leg): an arc of a tube, axis along `y`.
    Shell,
    /// A spherical cup.
    Cup,
    /// A plate with grousers (ribs) along `y` under it.
    RibbedPlate,
    /// A plate with a grid of square prongs under it.
    Prongs,
}

impl Shape {
    /// The scene's names, in declaration order.
    pub const NAMES: [&'static str; 10] = [
        "plate",
        "mesh",
        "disk",
        "cylinder",
        "cone",
        "wedge",
        "shell",
        "cup",
        "ribbed-plate",
        "prongs",
    ];
}

/// Which way the hollow side of a shell or cup faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Opening {
    /// Hollow side up: the convex side meets the sand.
    Up,
    /// Hollow side down: the concave side meets the sand.
    Down,
}

/// What to do with a mesh file that bounds no solid (open, single-sided).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OpenSurface {
    /// Use its facets as they are (one-sided); needs the given mass properties.
    AsIs,
    /// Thicken it into a closed two-sided shell of `shell_thickness_m`
    /// ([`crate::mesh_io::thin_shell`]).
    ThinShell,
}

section! {
    pub struct Stepper in "stepper" {
        /// Mass, kg.
        pub mass_kg: f64 = required {
            unit: "kg",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "the stepper `mj`",
        }
        pub shape: Shape = (Shape::Plate) {
            unit: "-",
            allowed: Allowed::Choice(&Shape::NAMES),
            meaning: "a generated shape (`plate`, `disk`: end-on, `cylinder`: sideways, `cone`, `wedge`, `shell`: C-leg arc, `cup`, `ribbed-plate`, `prongs`; each closed and outward, its centre of mass and inertia from its volume at uniform density, its origin (the mount) at the centre of its bounding box; README \"Stepper shapes\"), or a mesh file",
        }
        /// Mesh file, relative to the scene file (shape = "mesh").
        pub mesh_file: Option<String> = none {
            unit: "-",
            allowed: Allowed::MeshPath,
            note: "relative to the scene file",
            meaning: "with `shape = \"mesh\"`: an oriented mesh, relative to the scene file (checked on load; one that bounds no solid, e.g. an open one, needs `center_of_mass_m` and `inertia_kg_m2`)",
        }
        /// A mesh file's scale, and the generated shape's dimensions and facets: the keys of
        /// [`ShapeGeometry`], flat in `[stepper]`.
        #[serde(flatten)]
        pub geometry: ShapeGeometry = flatten
        /// Centre of mass in the stepper's own frame, m (with `inertia_kg_m2`).
        pub center_of_mass_m: Option<[f64; 3]> = none {
            unit: "m",
            allowed: Allowed::Numbers { len: 3, each: Bounds::FINITE },
            note: "stepper frame, with stepper.inertia_kg_m2",
            meaning: "centre of mass in the stepper's own frame (the mesh file's axes in metres, before `slope_deg` and `yaw_deg` turn it; a plate's centre is its origin), with `inertia_kg_m2`; needed for a mesh that bounds no solid (open, or closed only in parts); for a closed mesh or a plate they replace the properties of its volume at uniform density (with a note)",
        }
        /// Inertia about the centre of mass in the stepper's own axes, kg m^2: 3, 6 or 9 numbers.
        pub inertia_kg_m2: Option<Vec<f64>> = none {
            unit: "kg m^2",
            allowed: Allowed::Inertia,
            note: "about the centre of mass, stepper axes, with stepper.center_of_mass_m",
            meaning: "inertia about the centre of mass, same frame, with `center_of_mass_m`: `[Ixx, Iyy, Izz]` (principal moments along the stepper's axes), `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`, or all nine entries row by row; off-diagonal entries are the tensor's (`Ixy = -integral x y dm`); positive definite, no principal moment above the sum of the other two",
        }
        /// The paper's `phi`, deg: 90 = horizontal plate.
        pub slope_deg: f64 = 90.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(0.0, 90.0)),
            note: "90 = horizontal plate",
            meaning: "the paper's `phi`: 90 = horizontal plate; smaller values tilt it about `y` (attack angle `beta = 90 - phi`), lower edge towards `+x`",
        }
        /// Turn of the stepper (and hopper) about the vertical, deg.
        pub yaw_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(-360.0, 360.0)),
            meaning: "turn of the stepper (and hopper) about `z`; at most one turn either way",
        }
        /// Depth of the stepper's lowest point below the surface at t = 0, m (negative: above).
        pub initial_sinkage_m: f64 = 0.001 {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(-MAX_DEPTH_M, MAX_DEPTH_M)),
            note: "negative: above the surface",
            meaning: "depth of the stepper's lowest point at t = 0 (`z0`; negative: above the surface, a drop: a hopper's spring then fires in the air, its apex is where the body stops rising at the lock, and the rise is, as always, the highest centre of mass above its height at t = 0); within 10 m: the run stops a body deeper than 10 m, and a drop from higher is better started lower with `initial_velocity_m_per_s`",
        }
        /// Initial velocity of the stepper (and the whole hopper), m/s.
        pub initial_velocity_m_per_s: [f64; 3] = [0.0, 0.0, 0.0] {
            unit: "m/s",
            allowed: Allowed::Velocity,
            meaning: "initial velocity of the stepper and body",
        }
        pub open_surface: OpenSurface = (OpenSurface::AsIs) {
            unit: "-",
            allowed: Allowed::Choice(&["as-is", "thin-shell"]),
            meaning: "a mesh file that bounds no solid (an open, single-sided CAD surface): `as-is` uses its facets one-sided and needs `center_of_mass_m` and `inertia_kg_m2`; `thin-shell` thickens it into a closed two-sided shell of `shell_thickness_m` (both sides feel the sand; mass properties from its volume)",
        }
        /// Thickness of the shell made of an open surface, m.
        pub shell_thickness_m: f64 = 0.002 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "with `open_surface = \"thin-shell\"`: the shell's thickness, half on each side of the surface",
        }
    }
}

section! {
    embedded:
    /// The keys that set a shape's geometry: a mesh file's scale, and the library shape's
    /// dimensions and facets ([`crate::shapes`]). Declared once here, they are keys of both
    /// `[stepper]` ([`Stepper::geometry`]) and `[[body]]`
    /// ([`Part::geometry`](super::assembly::Part::geometry)), written flat in each table and
    /// named in messages as that section's (`stepper.radius_m`, `body.foot.radius_m`).
    pub struct ShapeGeometry in "geometry" {
        /// Factor from file units to metres (0.001 for millimetres).
        pub mesh_scale: f64 = 1.0 {
            unit: "-",
            allowed: Allowed::Number(Bounds::POSITIVE),
            note: "file units to metres: 0.001 for mm",
            meaning: "with `shape = \"mesh\"`: file units to metres (0.001 for millimetres)",
        }
        /// Plate width `w` (along `y`); the length along `y` of an extruded shape, m.
        pub width_m: f64 = 0.08 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`plate`, `ribbed-plate`, `prongs`: plate width `w` (along `y`); `cylinder`, `wedge`, `shell`: length along `y`",
        }
        /// Plate height `h0` (the side that tilts, along x when horizontal), m.
        pub height_m: f64 = 0.06 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`plate`, `ribbed-plate`, `prongs`: plate height `h0` (along `x`: the side that tilts); `wedge`: its top face along `x`",
        }
        /// Plate thickness `b` (along z); a disk's length; a shell's or cup's wall, m.
        pub thickness_m: f64 = 0.004 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`plate`, `ribbed-plate`, `prongs`: plate thickness `b` (along `z`); `disk`: its length along `z`; `shell`, `cup`: the wall, less than `radius_m`",
        }
        /// Facets of the plate: divisions along width and height (each face of the box); the
        /// first is the layers along `y` of an extruded shape.
        pub subdivisions: [usize; 2] = [8, 6] {
            unit: "-",
            allowed: Allowed::Wholes { len: 2, min: 1, max: 2000 },
            meaning: "`plate`: cells along width and height of each large face (two triangles each); `cylinder`, `wedge`, `shell`, `ribbed-plate`: the first is the walls' layers along `y`",
        }
        /// Radius of a disk, cylinder, cone, sphere or capsule; outer radius of a shell or cup, m.
        pub radius_m: f64 = 0.03 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`disk`, `cylinder`, `cone`: radius; `shell`, `cup`: outer radius (the wall is `thickness_m`, less than it); a body's `sphere`, `capsule`: radius",
        }
        /// Height of a cone or wedge; length of a prong below the plate; a capsule's
        /// cylinder, m.
        pub length_m: f64 = 0.03 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`cone`: apex to base; `wedge`: edge to top face; `prongs`: a prong's square part below the plate; a body's `capsule`: its cylinder between the two hemispheres (along `z`)",
        }
        /// Facets around a full circle (an arc gets its share).
        pub segments: usize = 32 {
            unit: "-",
            allowed: Allowed::Whole { min: 3, max: 4096 },
            meaning: "`disk`, `cylinder`, `cone`, `cup`, a body's `sphere` and `capsule`: sides of the polygon standing for a circle; `shell`, `cup`: an arc of `a` deg gets `ceil(segments a / 360)`",
        }
        /// Angle the arc of a shell (or the opening of a cup) subtends, deg.
        pub arc_deg: f64 = 120.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(1.0, 350.0)),
            meaning: "`shell`: angle of the tube's arc (Li et al. 2013's C-legs: about 180); `cup`: full opening angle of the spherical cap (180: a hemisphere)",
        }
        pub opening: Opening = (Opening::Up) {
            unit: "-",
            allowed: Allowed::Choice(&["up", "down"]),
            meaning: "`shell`, `cup`: `up`: hollow side up, the convex side meets the sand; `down`: the concave side meets it",
        }
        /// Grousers of a ribbed plate.
        pub rib_count: usize = 4 {
            unit: "-",
            allowed: Allowed::Whole { min: 1, max: 1000 },
            meaning: "`ribbed-plate`: ribs along `y` under the plate, centred in `rib_count` equal strips of `height_m`",
        }
        /// Depth of a rib below the plate, m.
        pub rib_height_m: f64 = 0.005 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`ribbed-plate`: how far a rib reaches below the plate",
        }
        /// Thickness of a rib along `x`, m.
        pub rib_thickness_m: f64 = 0.003 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`ribbed-plate`: a rib's thickness along `x`, less than `height_m / rib_count`",
        }
        /// Prongs along `x` and `y`.
        pub prong_count: [usize; 2] = [2, 2] {
            unit: "-",
            allowed: Allowed::Wholes { len: 2, min: 1, max: 100 },
            meaning: "`prongs`: prongs along `x` (`height_m`) and `y` (`width_m`), each centred in its cell of the plate",
        }
        /// Side of a prong's square section, m.
        pub prong_width_m: f64 = 0.006 {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            meaning: "`prongs`: side of a prong's square section, less than its cell",
        }
        /// Height of the pyramid at a prong's end, m (0: flat).
        pub prong_tip_m: f64 = 0.0 {
            unit: "m",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "`prongs`: height of the square pyramid that ends each prong (0: a flat end)",
        }
    }
}
