//! The `[terrain]` section: the sand's free surface (docs/physics/terrain.md). Without it, or
//! with its defaults, the bed is flat at `medium.surface_z_m`, as always.

use super::declare::section;
use super::limits::MAX_DISTANCE_M;
use super::schema::{Allowed, Bound, Bounds};

/// `[0, 90)`: a hillside steeper than vertical is no hillside.
const SLOPE: Bounds = Bounds {
    lo: Bound::Incl(0.0),
    hi: Bound::Excl(90.0),
};

/// `(0, 90)`: a heap stands at some angle, short of vertical.
const REPOSE: Bounds = Bounds {
    lo: Bound::Excl(0.0),
    hi: Bound::Excl(90.0),
};

/// `terrain.footprint_cell_m` unset, m.
pub const DEFAULT_FOOTPRINT_CELL_M: f64 = 0.005;
/// `terrain.footprint_half_size_m` unset, m.
pub const DEFAULT_FOOTPRINT_HALF_SIZE_M: f64 = 2.0;

section! {
    default:
    /// The free surface of the sand: a plane hillside, a heightfield, or both (the hillside
    /// added to the heights).
    pub struct Terrain in "terrain" {
        /// Slope of the plane hillside from horizontal, deg.
        pub slope_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(SLOPE),
            note: "0 = flat",
            meaning: "slope of a plane hillside through `(0, 0, medium.surface_z_m)`; 0 is the flat bed. Depth is measured vertically below the local surface and the sand laws keep their angles relative to gravity (docs/physics/terrain.md); a slope near the sand's angle of repose (about 30-35 deg for dry sand) is outside what RFT was measured on",
        }
        /// Direction in which the hillside goes down, deg from `+x`.
        pub downhill_azimuth_deg: f64 = 0.0 {
            unit: "deg",
            allowed: Allowed::Number(Bounds::within(-360.0, 360.0)),
            meaning: "direction the hillside goes down to, from `+x` towards `+y`; at most one turn either way",
        }
        /// A grid of heights above `medium.surface_z_m`, relative to the scene file.
        pub heightfield_file: Option<String> = none {
            unit: "-",
            allowed: Allowed::HeightfieldPath,
            note: "relative to the scene file",
            meaning: "a grid of heights (m) above `medium.surface_z_m`, bilinear between nodes: a `.csv` (one row of the grid per line, comma-separated, `#` comment lines) or a 16-bit grayscale `.png` (with `png_height_scale_m`); row `j`, column `i` is the node at `origin_m + (i, j) cell_size_m`; at least 2 x 2 nodes; the hillside (`slope_deg`) is added to it; a body that leaves its extent ends the run (stop reason `left the terrain`)",
        }
        /// Spacing of the heightfield's nodes, m.
        pub cell_size_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds::POSITIVE),
            note: "with terrain.heightfield_file",
            meaning: "spacing of the heightfield's nodes along `x` and `y` (required with `heightfield_file`)",
        }
        /// World `(x, y)` of the heightfield's first node, m.
        pub origin_m: Option<[f64; 2]> = none {
            unit: "m",
            allowed: Allowed::Numbers { len: 2, each: Bounds::FINITE },
            note: "with terrain.heightfield_file",
            meaning: "world `(x, y)` of the first node (first row, first column); unset: the grid is centred on `(0, 0)`, where the stepper starts",
        }
        /// 16-bit PNG only: the height of the value 65535 above the value 0, m.
        pub png_height_scale_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds { lo: Bound::Excl(0.0), hi: Bound::Incl(MAX_DISTANCE_M) }),
            note: "with a .png heightfield_file",
            meaning: "a 16-bit PNG's pixel value `v` is the height `v / 65535 * png_height_scale_m` (required with a `.png`, refused with a `.csv`)",
        }
        /// Footprints persist between the hops of a traverse.
        pub footprints: bool = false {
            unit: "-",
            allowed: Allowed::Bool,
            note: "with [traverse]",
            meaning: "when a traverse's hop has settled, the sand its bodies displaced (the lower envelope of where they went below the surface, launch to rest) is taken out of the surface and heaped into a rim around the crater, volume conserved, no steeper than `footprint_repose_deg`; the next hop starts in its crater (docs/physics/terrain.md, section 5). On a plane the run carries its own heightfield (`footprint_cell_m`, `footprint_half_size_m`) with the plane's heights at its nodes; with `heightfield_file`, that grid",
        }
        /// Node spacing of the heightfield a run with footprints carries over a plane, m.
        pub footprint_cell_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(1e-4, 1.0)),
            note: "with footprints, no heightfield_file; unset: 0.005",
            meaning: "node spacing of the heightfield a run with `footprints` carries over the flat bed or hillside (the crater is resolved to it); unset: 5 mm; with `heightfield_file` the file's grid carries them",
        }
        /// Half the side of that heightfield, m, centred on `(0, 0)`.
        pub footprint_half_size_m: Option<f64> = none {
            unit: "m",
            allowed: Allowed::Number(Bounds::within(1e-3, 1000.0)),
            note: "with footprints, no heightfield_file; unset: 2",
            meaning: "half the side of the square that heightfield covers, centred on `(0, 0)` where the stepper starts; unset: 2 m; a body that leaves it ends the run (`left the terrain`); at most 4096 x 4096 nodes",
        }
        /// The sand's angle of repose, deg: the steepest the rim of a crater stands.
        pub footprint_repose_deg: f64 = 32.0 {
            unit: "deg",
            allowed: Allowed::Number(REPOSE),
            note: "with footprints",
            meaning: "the sand's angle of repose: the rim's outer flank is no steeper (dry sand about 30-35 deg)",
        }
    }
}

impl Terrain {
    /// Whether the section is all defaults: today's flat bed.
    pub fn is_flat_bed(&self) -> bool {
        self.slope_deg == 0.0 && self.heightfield_file.is_none() && !self.footprints
    }

    /// Node spacing of the heightfield carried over a plane with footprints, m.
    pub fn footprint_cell(&self) -> f64 {
        self.footprint_cell_m.unwrap_or(DEFAULT_FOOTPRINT_CELL_M)
    }

    /// Half the side of that heightfield, m.
    pub fn footprint_half_size(&self) -> f64 {
        self.footprint_half_size_m
            .unwrap_or(DEFAULT_FOOTPRINT_HALF_SIZE_M)
    }

    /// Nodes along a side of that heightfield (odd: a node at the centre).
    pub fn footprint_nodes(&self) -> f64 {
        2.0 * (self.footprint_half_size() / self.footprint_cell()).round() + 1.0
    }
}
