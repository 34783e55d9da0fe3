//! [`MeshError`]: why a mesh file could not be imported, each with a message that names the
//! file, where in it (line, vertex, triangle) and what is wrong, with numbers.

use std::io;
use std::path::PathBuf;

use sandhopper_rft::RftError;
use thiserror::Error;

use super::DEGENERATE_AREA_REL;

/// Why a mesh file could not be imported (or mass properties not computed).
#[derive(Debug, Error)]
pub enum MeshError {
    /// The extension is neither `.stl` nor `.obj`.
    #[error("cannot import mesh `{}`: {}; allowed: .stl, .obj (any case)", .path.display(), describe_extension(.extension.as_deref()))]
    UnknownExtension {
        path: PathBuf,
        extension: Option<String>,
    },
    /// The file does not exist.
    #[error("mesh file `{}` does not exist", .path.display())]
    NotFound { path: PathBuf },
    /// The file exists but cannot be read.
    #[error("cannot read mesh file `{}`: {source}", .path.display())]
    Unreadable {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// The import scale is not a finite number > 0.
    #[error("cannot import mesh `{}`: scale must be a finite number > 0, got {scale}", .path.display())]
    InvalidScale { path: PathBuf, scale: f64 },
    /// The file has no content.
    #[error("mesh file `{}` is empty ({bytes} bytes{}): no triangles to import", .path.display(), if *.bytes > 0 { ", all whitespace" } else { "" })]
    Empty { path: PathBuf, bytes: usize },
    /// The file parsed but holds no triangle.
    #[error("mesh file `{}` contains no triangles: {detail}", .path.display())]
    NoTriangles { path: PathBuf, detail: String },
    /// A binary STL shorter than its header says.
    #[error("`{}` is a truncated binary STL: the header declares {declared} triangles, which need {expected_bytes} bytes, but the file has {actual_bytes} bytes, room for only {present} whole triangles", .path.display())]
    TruncatedBinaryStl {
        path: PathBuf,
        declared: u64,
        present: u64,
        expected_bytes: u64,
        actual_bytes: u64,
    },
    /// Neither an ASCII nor a binary STL.
    #[error("`{}` is not an STL file: {reason}", .path.display())]
    NotStl { path: PathBuf, reason: String },
    /// An ASCII STL that breaks the grammar.
    #[error("`{}` line {line}: ASCII STL syntax error: {message}", .path.display())]
    StlSyntax {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// An OBJ statement that cannot be parsed.
    #[error("`{}` line {line}: OBJ syntax error: {message}", .path.display())]
    ObjSyntax {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// An OBJ face refers to a vertex that does not exist.
    #[error("`{}` line {line}: OBJ face refers to vertex index {index}, but {}", .path.display(), describe_obj_range(*.index, *.vertex_count))]
    ObjIndex {
        path: PathBuf,
        line: usize,
        index: i64,
        vertex_count: usize,
    },
    /// A vertex coordinate is NaN or infinite (in the file or after scaling).
    #[error("`{}`: {location} has a non-finite coordinate {}", .path.display(), fmt_point(*.coordinates))]
    NonFiniteVertex {
        path: PathBuf,
        location: String,
        coordinates: [f64; 3],
    },
    /// Triangles of (nearly) zero area or with a repeated vertex: refused when every triangle
    /// is (or, with `require_closed`, when any is).
    #[error("`{}` has {count} degenerate triangle(s) (zero area, a repeated vertex, or area below {DEGENERATE_AREA_REL:e} x diagonal^2){}; the first is {detail}", .path.display(), if *.all { ", every triangle it has: no facet has a normal for the sand to push on (is it a drawing of lines or points rather than a surface?)" } else { "" })]
    Degenerate {
        path: PathBuf,
        first: usize,
        count: usize,
        /// Every triangle of the file is degenerate.
        all: bool,
        detail: String,
    },
    /// Edges used by only one triangle.
    #[error("`{}` is not closed: {boundary_edges} boundary edge(s) used by only one triangle, e.g. the edge between vertex {} {} and vertex {} {} of triangle {triangle}; RFT needs a closed surface", .path.display(), .edge[0], fmt_point(.edge_coordinates_m[0]), .edge[1], fmt_point(.edge_coordinates_m[1]))]
    OpenMesh {
        path: PathBuf,
        boundary_edges: usize,
        edge: [u32; 2],
        edge_coordinates_m: [[f64; 3]; 2],
        triangle: usize,
    },
    /// Edges used by more than two triangles.
    #[error("`{}` is not manifold: {edges} edge(s) shared by more than two triangles, e.g. the edge between vertex {} {} and vertex {} {} used by {}", .path.display(), .edge[0], fmt_point(.edge_coordinates_m[0]), .edge[1], fmt_point(.edge_coordinates_m[1]), fmt_triangles(.triangles, *.uses))]
    NonManifold {
        path: PathBuf,
        edges: usize,
        edge: [u32; 2],
        edge_coordinates_m: [[f64; 3]; 2],
        /// The first few triangles that use the edge.
        triangles: Vec<usize>,
        /// How many triangles use it.
        uses: usize,
    },
    /// A triangle repeats an earlier one (the same three vertices, wound the same way):
    /// refused with `require_closed` (else merged with a warning).
    #[error("`{}` has {count} duplicate triangle(s) (the same three vertices as an earlier triangle, wound the same way), e.g. {}", .path.display(), fmt_pairs(.examples, "repeats"))]
    DuplicateTriangles {
        path: PathBuf,
        count: usize,
        /// The first few (copy, the earlier triangle it repeats), as `triangle 7 (line 44)`.
        examples: Vec<(String, String)>,
    },
    /// Neighbouring triangles traverse their shared edge in the same direction.
    #[error("`{}` has inconsistent winding: {edges} edge(s) traversed in the same direction by both of their triangles, e.g. vertex {} {} -> vertex {} {} in triangles {} and {}; set fix_winding = true to re-orient them", .path.display(), .edge[0], fmt_point(.edge_coordinates_m[0]), .edge[1], fmt_point(.edge_coordinates_m[1]), .triangles[0], .triangles[1])]
    InconsistentWinding {
        path: PathBuf,
        edges: usize,
        edge: [u32; 2],
        edge_coordinates_m: [[f64; 3]; 2],
        triangles: [usize; 2],
    },
    /// A connected surface with no consistent winding (a Moebius strip, a Klein bottle).
    #[error("`{}` is not orientable: the connected surface containing triangle {triangle} admits no consistent winding (like a Moebius strip, going round it turns a facet over; found after {triangles} of its triangles), so which side of its facets faces the sand is not defined; cut it into pieces that can be wound consistently, or model the part as a solid with a thickness", .path.display())]
    NonOrientable {
        path: PathBuf,
        triangle: usize,
        triangles: usize,
    },
    /// A consistently wound component faces inward and `fix_winding` is off.
    #[error("`{}` faces inward: the closed surface containing triangle {triangle} ({triangles} triangles) has signed volume {} m^3 < 0; set fix_winding = true to flip it", .path.display(), fmt_num(*.signed_volume_m3))]
    InwardFacing {
        path: PathBuf,
        triangle: usize,
        triangles: usize,
        signed_volume_m3: f64,
    },
    /// A closed component that encloses no volume (e.g. a doubly covered sheet).
    #[error("`{}`: the closed surface containing triangle {triangle} ({triangles} triangles) encloses no volume (signed volume {} m^3)", .path.display(), fmt_num(*.signed_volume_m3))]
    ZeroVolume {
        path: PathBuf,
        triangle: usize,
        triangles: usize,
        signed_volume_m3: f64,
    },
    /// More vertices than `u32` indices can address.
    #[error("`{}` has {count} vertices, more than 32-bit indices can address", .path.display())]
    TooLarge { path: PathBuf, count: usize },
    /// The welded mesh was refused by [`TriMesh::new`].
    #[error("`{}`: {source}", .path.display())]
    Mesh {
        path: PathBuf,
        #[source]
        source: RftError,
    },
    /// The mesh bounds no solid and the scene gives no centre of mass and inertia.
    #[error("`{}` bounds no solid ({reason}), so the stepper's centre of mass and inertia cannot come from its volume: set stepper.center_of_mass_m ([x, y, z], m, in the mesh's frame) and stepper.inertia_kg_m2 ([Ixx, Iyy, Izz], or 6 or 9 tensor entries, kg m^2 about the centre of mass) in the scene, or set stepper.open_surface = \"thin-shell\" with stepper.shell_thickness_m (m) to thicken it into a closed two-sided shell whose volume gives them", .path.display())]
    NoSolid { path: PathBuf, reason: String },
    /// Mass properties need positive enclosed volume.
    #[error("mass properties need a closed, outward-oriented mesh with positive volume, got {} m^3", fmt_num(*.volume_m3))]
    NonPositiveVolume { volume_m3: f64 },
    /// Density or mass not a finite number > 0.
    #[error("{what} must be a finite number > 0, got {value}")]
    InvalidMassParameter { what: &'static str, value: f64 },
}

pub(super) fn describe_extension(ext: Option<&str>) -> String {
    match ext {
        Some(e) => format!("unknown extension `.{e}`"),
        None => "the file name has no extension".into(),
    }
}

pub(super) fn describe_obj_range(index: i64, count: usize) -> String {
    if index == 0 {
        "OBJ indices start at 1 (negative ones count back from the last vertex)".into()
    } else if index < 0 {
        format!("only {count} vertices are defined before this line")
    } else {
        format!("the file defines only {count} vertices (indices are 1-based)")
    }
}

/// A number with about 7 significant digits, without trailing zeros.
pub(super) fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..=9).contains(&mag) {
        let s = format!("{x:.6e}");
        return match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        };
    }
    let decimals = (6 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub(super) fn fmt_point(p: [f64; 3]) -> String {
    format!("({}, {}, {})", fmt_num(p[0]), fmt_num(p[1]), fmt_num(p[2]))
}

/// `triangles [3, 8, 9]` or `12 triangles, among them [3, 8, 9]`.
pub(super) fn fmt_triangles(shown: &[usize], total: usize) -> String {
    if shown.len() >= total {
        format!("triangles {shown:?}")
    } else {
        format!("{total} triangles, among them {shown:?}")
    }
}

/// `triangle 7 repeats triangle 2; triangle 9 repeats triangle 4`.
pub(super) fn fmt_pairs(pairs: &[(String, String)], verb: &str) -> String {
    pairs
        .iter()
        .map(|(a, b)| format!("{a} {verb} {b}"))
        .collect::<Vec<_>>()
        .join("; ")
}
