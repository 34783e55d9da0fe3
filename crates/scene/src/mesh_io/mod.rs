//! Mesh import: STL (ASCII and binary) and OBJ files into checked, welded, oriented facets
//! ([`TriMesh`]), mass properties of a mesh that bounds a solid, and writers.
//!
//! The per-facet RFT kernel needs only oriented facets: each triangle wound counter-clockwise
//! seen from the side the sand pushes on (the outward normal). It does not need the surface
//! to be closed or manifold, so meshes as people have them (several pieces touching along
//! edges, stray triangles, open sheets, slivers) are used as they are, with a warning that
//! says what was found. A mesh that bounds a solid ([`Enclosure::Solid`]: every edge
//! traversed as often in one direction as in the other, positive volume) also gives the mass
//! properties ([`mass_properties`]); for one that does not, they must come from elsewhere (the
//! scene's `stepper.center_of_mass_m` and `stepper.inertia_kg_m2`). [`load_mesh`] refuses only
//! what cannot be read or oriented:
//!
//! | step | what happens | on failure |
//! |---|---|---|
//! | format | `.stl` / `.obj` (any case) picks the family; STL is ASCII or binary by content | [`MeshError::UnknownExtension`] |
//! | read | the whole file | [`MeshError::NotFound`], [`MeshError::Unreadable`], [`MeshError::Empty`] |
//! | parse | binary STL by the size rule `84 + 50 n`, ASCII STL by its grammar, OBJ `v`/`f` (polygons fan-triangulated) | [`MeshError::TruncatedBinaryStl`], [`MeshError::NotStl`], [`MeshError::StlSyntax`], [`MeshError::ObjSyntax`], [`MeshError::ObjIndex`], [`MeshError::NoTriangles`] |
//! | scale | coordinates times [`MeshImportOptions::scale`] | [`MeshError::InvalidScale`], [`MeshError::NonFiniteVertex`] |
//! | weld | vertices closer than `1e-9` x bounding-box diagonal merge (STL has no shared vertices) | - |
//! | facets | zero area, a repeated vertex or area below `1e-12` x diagonal^2: dropped (a warning); a sliver still joins its neighbours for the winding | [`MeshError::Degenerate`] when every triangle is |
//! | duplicates | a triangle on the three vertices of an earlier one (any order): wound the same way it is the same facet again, merged (a warning with the count), else the sand would push on it twice; wound the other way the pair is a sheet of zero thickness, both kept (a warning): each side faces the sand, the leading one feels it | [`MeshError::DuplicateTriangles`] with `require_closed` |
//! | edges | boundary (one triangle) and non-manifold (more than two) edges: a warning each | - |
//! | winding | neighbours across a manifold edge traverse it in opposite directions (minority flipped, a note); each component that is closed on its own is made to enclose positive volume; an open one keeps the file's winding | [`MeshError::NonOrientable`] (a Moebius-like surface) |
//! | solid | the whole is balanced (closed and oriented) with volume > 0: [`ImportedMesh::enclosure`] | - |
//! | size | bounding-box diagonal between 1 mm and 10 m | a warning in [`ImportedMesh::warnings`] |
//!
//! With [`MeshImportOptions::fix_winding`] off, inconsistent or inward winding is refused
//! ([`MeshError::InconsistentWinding`], [`MeshError::InwardFacing`]); with
//! [`MeshImportOptions::require_closed`] on, what a closed manifold solid would not have is
//! refused ([`MeshError::Degenerate`], [`MeshError::DuplicateTriangles`],
//! [`MeshError::NonManifold`], [`MeshError::OpenMesh`], [`MeshError::ZeroVolume`]).
//!
//! Every warning and error is one line: counts, and at most three example triangles or one
//! example edge, however large the mesh.
//!
//! Vertex and triangle indices in messages are 0-based and refer to the welded mesh (triangles
//! keep their file order; OBJ polygons count one triangle per fan triangle); line numbers are
//! 1-based; OBJ vertex numbers are the file's own 1-based ones.
//!
//! Each connected component that is closed on its own is made to enclose positive volume, so
//! a hollow shell (an outer surface with an inner cavity surface) is not supported: its cavity
//! would be flipped outward.
//!
//! Units: coordinates in the file times `scale` are metres in the body frame.

//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`load_mesh`]: read, pick the parser, scale, weld, check, orient |
//! | `error.rs` | [`MeshError`]: every way a file can be refused, with its message |
//! | `stl.rs`, `obj.rs` | the parsers (line numbers in every syntax message) |
//! | `topology.rs` | welding, degenerate facets, edge use, winding and orientation, balance |
//! | `mass.rs` | [`mass_properties`]: volume, centre of mass, inertia of a solid; given ones turned with the body |
//! | `shell.rs` | [`thin_shell`]: a closed two-sided shell of an open surface |
//! | `write.rs` | STL and OBJ writers |
//! | `foot.rs` | the shipped wedge foot |
//!
//! Why no crate: `stl_io` and `tobj` report no line numbers and stop at the first problem
//! without saying which facet or vertex; the diagnostics here (line, index, coordinates,
//! counts) are what people fix their files by. parry's `TriMesh` topology check reports one
//! bad pair of triangles and fixes no winding; its mass properties would change the last bits
//! of every mesh scene's golden result.

mod error;
mod foot;
mod mass;
mod obj;
mod shell;
mod stl;
mod topology;
mod vec;
mod write;

pub use error::MeshError;
pub use foot::{
    WEDGE_FOOT_HEEL_M, WEDGE_FOOT_LENGTH_M, WEDGE_FOOT_TOE_M, WEDGE_FOOT_WIDTH_M, wedge_foot_mesh,
};
pub use mass::{MassProperties, mass_properties, mass_properties_for_mass};
pub use shell::thin_shell;
pub use write::{write_ascii_stl, write_binary_stl, write_obj};

use std::fs;
use std::io;
use std::path::Path;

use sandhopper_rft::mesh::TriMesh;

use error::{fmt_num, fmt_pairs, fmt_point, fmt_triangles};
use mass::signed_volume;
use obj::parse_obj;
use stl::parse_stl;
use topology::{
    balanced, check_degenerate, edge_use, find_degenerate, find_duplicates, orient, weld,
};
use vec::{bbox, norm, sub};

/// Vertices closer than this times the bounding-box diagonal are merged.
pub const WELD_TOLERANCE_REL: f64 = 1e-9;
/// Triangles with an area below this times the squared bounding-box diagonal are degenerate.
pub const DEGENERATE_AREA_REL: f64 = 1e-12;
/// A bounding-box diagonal above this (m) draws a warning (millimetres read as metres?).
pub const MAX_PLAUSIBLE_DIAGONAL_M: f64 = 10.0;
/// A bounding-box diagonal below this (m) draws a warning (scale applied twice?).
pub const MIN_PLAUSIBLE_DIAGONAL_M: f64 = 1e-3;

/// A closed component whose |signed volume| is below this times diagonal^3 encloses nothing.
const ZERO_VOLUME_REL: f64 = 1e-12;

/// How to import a mesh file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshImportOptions {
    /// Every coordinate of the file is multiplied by this to give metres (e.g. `0.001` for a
    /// file in millimetres). Finite and > 0.
    pub scale: f64,
    /// Re-orient triangles whose winding disagrees with their neighbours and flip components
    /// that face inward (with a note); when `false` such a file is refused.
    pub fix_winding: bool,
    /// Refuse what the per-facet kernel can use but a closed manifold solid would not have
    /// (degenerate and duplicate triangles, boundary and non-manifold edges, closed surfaces
    /// enclosing no volume); when `false` (the default) they are accepted with a warning
    /// (duplicates wound the same way merged).
    pub require_closed: bool,
}

impl Default for MeshImportOptions {
    fn default() -> Self {
        MeshImportOptions {
            scale: 1.0,
            fix_winding: true,
            require_closed: false,
        }
    }
}

/// Whether an imported mesh bounds a solid, so that its mass properties can come from its
/// volume ([`mass_properties`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Enclosure {
    /// Every edge is traversed as often in one direction as in the other (a closed, oriented
    /// surface, touching pieces included) and the enclosed volume is > 0.
    Solid {
        /// Enclosed volume, m^3 (> 0).
        volume_m3: f64,
    },
    /// Open, closed only in parts, or enclosing no volume; the facets are still oriented and
    /// the sand force on them is defined, but mass properties must come from elsewhere (the
    /// scene's `stepper.center_of_mass_m` and `stepper.inertia_kg_m2`).
    NoSolid {
        /// Why, as in "it is open: 4 edges are used by only one triangle".
        reason: String,
    },
}

/// A mesh that passed every check of [`load_mesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedMesh {
    /// The welded, oriented facets in metres (outward where the mesh bounds a solid).
    pub mesh: TriMesh,
    /// What the import changed (re-oriented triangles, merged or dropped vertices).
    pub notes: Vec<String>,
    /// Things that look wrong but were accepted (implausible size, trailing bytes, dropped
    /// degenerate and merged duplicate triangles, two-sided sheets, boundary and non-manifold
    /// edges), one line each.
    pub warnings: Vec<String>,
    /// Number of triangles.
    pub facet_count: usize,
    /// Number of vertices after welding.
    pub vertex_count: usize,
    /// Axis-aligned bounding box `(min, max)`, m.
    pub bounding_box_m: ([f64; 3], [f64; 3]),
    /// Whether it bounds a solid (and its volume).
    pub enclosure: Enclosure,
}

impl ImportedMesh {
    /// The enclosed volume, m^3, if the mesh bounds a solid.
    pub fn volume_m3(&self) -> Option<f64> {
        match self.enclosure {
            Enclosure::Solid { volume_m3 } => Some(volume_m3),
            Enclosure::NoSolid { .. } => None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    Stl,
    Obj,
}

/// Triangle soup (or indexed triangles) as read from a file, before any checks.
#[derive(Debug)]
struct RawMesh {
    family: Family,
    positions: Vec<[f64; 3]>,
    /// 1-based source line of each position, if the format has lines.
    vertex_line: Vec<Option<usize>>,
    triangles: Vec<[usize; 3]>,
    /// 1-based source line of each triangle (`facet` or `f`), if the format has lines.
    triangle_line: Vec<Option<usize>>,
    warnings: Vec<String>,
}

impl RawMesh {
    fn new(family: Family) -> Self {
        RawMesh {
            family,
            positions: Vec::new(),
            vertex_line: Vec::new(),
            triangles: Vec::new(),
            triangle_line: Vec::new(),
            warnings: Vec::new(),
        }
    }

    fn vertex_label(&self, i: usize) -> String {
        let base = match self.family {
            Family::Stl => format!("vertex {} of triangle {}", i % 3, i / 3),
            Family::Obj => format!("vertex {}", i + 1),
        };
        match self.vertex_line.get(i).copied().flatten() {
            Some(l) => format!("{base} (line {l})"),
            None => base,
        }
    }

    fn triangle_label(&self, t: usize) -> String {
        match self.triangle_line.get(t).copied().flatten() {
            Some(l) => format!("triangle {t} (line {l})"),
            None => format!("triangle {t}"),
        }
    }
}

/// Load a mesh file (`.stl` ASCII or binary, `.obj`), weld it, drop its degenerate triangles,
/// wind it consistently (re-orienting it when `opts.fix_winding`; outward where it closes), and
/// return it in metres with what was fixed, what looks suspicious, and whether it bounds a
/// solid.
pub fn load_mesh(path: &Path, opts: &MeshImportOptions) -> Result<ImportedMesh, MeshError> {
    let family = family_of(path)?;
    if !(opts.scale.is_finite() && opts.scale > 0.0) {
        return Err(MeshError::InvalidScale {
            path: path.to_path_buf(),
            scale: opts.scale,
        });
    }
    let bytes = fs::read(path).map_err(|source| {
        if source.kind() == io::ErrorKind::NotFound {
            MeshError::NotFound {
                path: path.to_path_buf(),
            }
        } else {
            MeshError::Unreadable {
                path: path.to_path_buf(),
                source,
            }
        }
    })?;
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(MeshError::Empty {
            path: path.to_path_buf(),
            bytes: bytes.len(),
        });
    }
    let raw = match family {
        Family::Stl => parse_stl(path, &bytes)?,
        Family::Obj => parse_obj(path, &bytes)?,
    };
    finish(path, raw, opts)
}

fn family_of(path: &Path) -> Result<Family, MeshError> {
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned());
    match ext.as_deref() {
        Some(e) if e.eq_ignore_ascii_case("stl") => Ok(Family::Stl),
        Some(e) if e.eq_ignore_ascii_case("obj") => Ok(Family::Obj),
        _ => Err(MeshError::UnknownExtension {
            path: path.to_path_buf(),
            extension: ext,
        }),
    }
}

/// Scale, weld and check a parsed mesh, orient it outward, and measure it.
fn finish(path: &Path, raw: RawMesh, opts: &MeshImportOptions) -> Result<ImportedMesh, MeshError> {
    let scale = opts.scale;
    let mut warnings = raw.warnings.clone();
    let mut notes: Vec<String> = Vec::new();

    // Scale; every vertex (even one no face uses) must be finite.
    let positions: Vec<[f64; 3]> = raw.positions.iter().map(|p| p.map(|c| c * scale)).collect();
    if let Some(i) = positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        let mut location = raw.vertex_label(i);
        if raw.positions[i].iter().all(|c| c.is_finite()) {
            location.push_str(&format!(" (after scaling by {scale})"));
        }
        return Err(MeshError::NonFiniteVertex {
            path: path.to_path_buf(),
            location,
            coordinates: raw.positions[i],
        });
    }

    // Weld the vertices that faces use.
    let mut used = vec![false; positions.len()];
    for t in &raw.triangles {
        for &c in t {
            used[c] = true;
        }
    }
    let used_count = used.iter().filter(|u| **u).count();
    let (lo, hi) = bbox(
        positions
            .iter()
            .zip(&used)
            .filter(|(_, u)| **u)
            .map(|(p, _)| *p),
    );
    let diag = norm(sub(hi, lo));
    let tol = WELD_TOLERANCE_REL * diag;
    let (vertices, map) = weld(&positions, &used, tol, lo);
    if u32::try_from(vertices.len()).is_err() {
        return Err(MeshError::TooLarge {
            path: path.to_path_buf(),
            count: vertices.len(),
        });
    }
    let triangles: Vec<[u32; 3]> = raw
        .triangles
        .iter()
        .map(|t| t.map(|c| map[c] as u32))
        .collect();
    if raw.family == Family::Obj {
        if used_count > vertices.len() {
            notes.push(format!(
                "merged {} coincident vertices (closer than {} m)",
                used_count - vertices.len(),
                fmt_num(tol)
            ));
        }
        if used_count < positions.len() {
            notes.push(format!(
                "dropped {} vertices that no face uses",
                positions.len() - used_count
            ));
        }
    }

    let degenerate = find_degenerate(&raw, &vertices, &triangles, diag);
    check_degenerate(path, &degenerate, triangles.len(), opts.require_closed)?;
    let duplicates = find_duplicates(&triangles, &degenerate.repeated);
    let pairs = |examples: &[(usize, usize)]| -> Vec<(String, String)> {
        examples
            .iter()
            .map(|&(t, u)| (raw.triangle_label(t), raw.triangle_label(u)))
            .collect()
    };
    if opts.require_closed && duplicates.repeats > 0 {
        return Err(MeshError::DuplicateTriangles {
            path: path.to_path_buf(),
            count: duplicates.repeats,
            examples: pairs(&duplicates.repeat_examples),
        });
    }
    // The topology of the triangles with three distinct corners, each facet once, indexed
    // through `kept`.
    let kept: Vec<usize> = (0..triangles.len())
        .filter(|&t| !degenerate.repeated[t] && !duplicates.repeat[t])
        .collect();
    let mut tris: Vec<[u32; 3]> = kept.iter().map(|&t| triangles[t]).collect();
    let label = |i: usize| kept.get(i).copied().unwrap_or(i);
    let topo = edge_use(&tris);
    let edge_at = |e: [u32; 2]| e.map(|v| vertices[v as usize]);
    if opts.require_closed {
        if let Some((edge, ts, uses)) = &topo.nonmanifold_example {
            return Err(MeshError::NonManifold {
                path: path.to_path_buf(),
                edges: topo.nonmanifold_edges,
                edge: *edge,
                edge_coordinates_m: edge_at(*edge),
                triangles: ts.iter().map(|&t| label(t)).collect(),
                uses: *uses,
            });
        }
        if let Some((edge, t)) = topo.boundary_example {
            return Err(MeshError::OpenMesh {
                path: path.to_path_buf(),
                boundary_edges: topo.boundary_edges,
                edge,
                edge_coordinates_m: edge_at(edge),
                triangle: label(t),
            });
        }
    }
    if topo.inconsistent_edges > 0 && !opts.fix_winding {
        let (edge, ts) = topo.inconsistent_example;
        return Err(MeshError::InconsistentWinding {
            path: path.to_path_buf(),
            edges: topo.inconsistent_edges,
            edge,
            edge_coordinates_m: edge_at(edge),
            triangles: ts.map(label),
        });
    }
    let orientation = orient(
        path,
        &vertices,
        &mut tris,
        &topo.adjacency,
        &label,
        opts.fix_winding,
        diag,
        &mut notes,
    )?;
    if let (true, Some(&(triangle, count, v))) = (opts.require_closed, orientation.flat.first()) {
        return Err(MeshError::ZeroVolume {
            path: path.to_path_buf(),
            triangle,
            triangles: count,
            signed_volume_m3: v,
        });
    }
    let name = path.display();
    if let Some((_, detail)) = &degenerate.first {
        warnings.push(format!(
            "`{name}`: dropped {} degenerate triangle(s) (zero area, a repeated vertex, or area below {DEGENERATE_AREA_REL:e} x diagonal^2: no normal, no sand force); the first is {detail}",
            degenerate.count
        ));
    }
    if duplicates.repeats > 0 {
        warnings.push(format!(
            "`{name}`: merged {} duplicate triangle(s) (the same three vertices as an earlier triangle, wound the same way: the same facet again, which the sand would push on twice), e.g. {}; each facet is used once",
            duplicates.repeats,
            fmt_pairs(&pairs(&duplicates.repeat_examples), "repeats"),
        ));
    }
    if duplicates.opposite > 0 {
        warnings.push(format!(
            "`{name}`: {} triangle(s) lie on the three vertices of an earlier triangle wound the other way (e.g. {}); each such pair is kept as a sheet of zero thickness whose two sides both face the sand (the leading side feels it); if the part is a solid, delete one triangle of each pair",
            duplicates.opposite,
            fmt_pairs(&pairs(&duplicates.opposite_examples), "reverses"),
        ));
    }
    if let Some((edge, ts, uses)) = &topo.nonmanifold_example {
        let ts: Vec<usize> = ts.iter().map(|&t| label(t)).collect();
        warnings.push(format!(
            "`{name}`: {} shared by more than two triangles (e.g. the edge between vertex {} {} and vertex {} {}, used by {}); per-facet RFT needs only oriented facets, so the mesh is used as it is",
            edges_are(topo.nonmanifold_edges),
            edge[0],
            fmt_point(vertices[edge[0] as usize]),
            edge[1],
            fmt_point(vertices[edge[1] as usize]),
            fmt_triangles(&ts, *uses),
        ));
    }
    if let Some((edge, t)) = topo.boundary_example {
        warnings.push(format!(
            "`{name}`: the mesh is open: {} used by only one triangle (e.g. the edge between vertex {} {} and vertex {} {} of triangle {}); each facet feels the sand on the side its normal points to, as the file winds it",
            edges_are(topo.boundary_edges),
            edge[0],
            fmt_point(vertices[edge[0] as usize]),
            edge[1],
            fmt_point(vertices[edge[1] as usize]),
            label(t),
        ));
    }
    if let Some(&(t, count, v)) = orientation.flat.first() {
        let n = orientation.flat.len();
        let what = if n == 1 {
            "a closed surface encloses".to_string()
        } else {
            format!("{n} closed surfaces enclose")
        };
        warnings.push(format!(
            "`{name}`: {what} no volume (e.g. the one containing triangle {t}, {count} triangles, signed volume {} m^3: coincident triangles of opposite winding, as where two pieces touch along a face, or a sheet of zero thickness); their facets are used as they are, both sides feel the sand",
            fmt_num(v)
        ));
    }
    // The facets: without the slivers, and without the vertices only degenerate triangles used.
    let mut triangles: Vec<[u32; 3]> = kept
        .iter()
        .zip(&tris)
        .filter(|(t, _)| !degenerate.sliver[**t])
        .map(|(_, tri)| *tri)
        .collect();
    let mut vertices = vertices;
    if degenerate.count > 0 {
        compact(&mut vertices, &mut triangles);
    }
    let balanced_all = balanced(tris.iter());
    let reason = if topo.boundary_edges > 0 {
        Some(format!(
            "it is open: {} used by only one triangle",
            edges_are(topo.boundary_edges)
        ))
    } else if !balanced_all {
        Some(format!(
            "its {} not traversed as often in one direction as in the other, so it is no closed surface",
            if topo.nonmanifold_edges > 0 {
                format!("non-manifold edges ({}) are", topo.nonmanifold_edges)
            } else {
                "edges are".to_string()
            }
        ))
    } else {
        None
    };

    let mesh = TriMesh::new(vertices, triangles).map_err(|source| MeshError::Mesh {
        path: path.to_path_buf(),
        source,
    })?;
    let bounding_box_m = mesh.bounding_box();
    let volume_m3 = signed_volume(&mesh.vertices, &mesh.triangles);
    let zero = ZERO_VOLUME_REL * diag * diag * diag;
    let enclosure = match reason {
        Some(reason) => Enclosure::NoSolid { reason },
        None if volume_m3 > zero => Enclosure::Solid { volume_m3 },
        None => Enclosure::NoSolid {
            reason: format!(
                "it encloses no volume (signed volume {} m^3)",
                fmt_num(volume_m3)
            ),
        },
    };
    let (blo, bhi) = bounding_box_m;
    let ext = sub(bhi, blo);
    let span = format!(
        "{} x {} x {} m",
        fmt_num(ext[0]),
        fmt_num(ext[1]),
        fmt_num(ext[2])
    );
    if diag > MAX_PLAUSIBLE_DIAGONAL_M {
        warnings.push(format!(
            "`{}`: the mesh spans {span} (diagonal {} m, more than {MAX_PLAUSIBLE_DIAGONAL_M} m); was it in millimetres? set scale = 0.001 (stepper.mesh_scale in a scene)",
            path.display(),
            fmt_num(diag)
        ));
    } else if diag < MIN_PLAUSIBLE_DIAGONAL_M {
        warnings.push(format!(
            "`{}`: the mesh spans {span} (diagonal {} m, less than 1 mm); is the scale right? (scale = {scale} was applied: stepper.mesh_scale in a scene)",
            path.display(),
            fmt_num(diag)
        ));
    }
    Ok(ImportedMesh {
        facet_count: mesh.triangles.len(),
        vertex_count: mesh.vertices.len(),
        bounding_box_m,
        enclosure,
        mesh,
        notes,
        warnings,
    })
}

/// `1 edge is`, `163 edges are`.
fn edges_are(n: usize) -> String {
    if n == 1 {
        "1 edge is".into()
    } else {
        format!("{n} edges are")
    }
}

/// Drop the vertices no triangle uses (keeping the order of the others) and renumber.
fn compact(vertices: &mut Vec<[f64; 3]>, triangles: &mut [[u32; 3]]) {
    let mut new_index = vec![u32::MAX; vertices.len()];
    for t in triangles.iter() {
        for &c in t {
            new_index[c as usize] = 0;
        }
    }
    let mut next = 0u32;
    let mut kept = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        if new_index[i] == 0 {
            new_index[i] = next;
            next += 1;
            kept.push(*v);
        }
    }
    for t in triangles.iter_mut() {
        *t = t.map(|c| new_index[c as usize]);
    }
    *vertices = kept;
}
