//! The stepper's shape library: closed, outward-wound meshes generated from the scene's
//! `stepper.*` keys, in the stepper's own frame (before `slope_deg` and `yaw_deg` turn it).
//!
//! Frame: `z` along the hopper axis (up), `x` the direction a slope tilts (`height_m`), `y`
//! across (`width_m`). The origin, where the spring mounts, is the centre of the bounding box,
//! on the axis for every shape here (each is symmetric in `x` and `y`); a plate's is its
//! centre.
//!
//! | shape | solid | keys |
//! |---|---|---|
//! | `plate` | box `height_m x width_m x thickness_m`, faces split by `subdivisions` | `height_m`, `width_m`, `thickness_m`, `subdivisions` |
//! | `disk` | cylinder of axis `z` (end-on): a regular `segments`-gon of circumradius `radius_m`, length `thickness_m` | `radius_m`, `thickness_m`, `segments` |
//! | `cylinder` | cylinder of axis `y` (sideways): the same polygon in `x, z` (a corner at the bottom), length `width_m`, walls split in `subdivisions[0]` along `y` | `radius_m`, `width_m`, `segments`, `subdivisions` |
//! | `cone` | apex down: base `segments`-gon of circumradius `radius_m` at the top, height `length_m` | `radius_m`, `length_m`, `segments` |
//! | `wedge` | triangular prism, edge down along `y`: top face `height_m x width_m`, depth `length_m` | `height_m`, `width_m`, `length_m`, `subdivisions` |
//! | `shell` | arc of a tube of axis `y` (a C-leg): outer radius `radius_m`, wall `thickness_m`, arc `arc_deg` centred on the bottom (`opening = "up"`) or top (`"down"`), length `width_m` | `radius_m`, `thickness_m`, `arc_deg`, `opening`, `width_m`, `segments` |
//! | `cup` | spherical cap shell of axis `z`: outer radius `radius_m`, wall `thickness_m`, full opening angle `arc_deg` | `radius_m`, `thickness_m`, `arc_deg`, `opening`, `segments` |
//! | `ribbed-plate` | plate with `rib_count` ribs along `y` under it (grousers), `rib_thickness_m` thick along `x`, `rib_height_m` deep, centred in equal strips | plate keys, `rib_*` |
//! | `prongs` | plate with `prong_count` square prongs under it (`prong_width_m` square, `length_m` long, a `prong_tip_m` pyramid at the end), centred in equal cells | plate keys, `prong_*`, `length_m` |
//!
//! Curved surfaces are inscribed polygons (corners on the true surface), so areas and volumes
//! converge to the round solid's at second order in `segments` (tests). Planar faces are not
//! subdivided (the kernel's clipping at the surface is exact on a triangle); the plate keeps
//! its `subdivisions`.
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`stepper_shape_mesh`]: the keys checked against each other, the solid built |
//! | `builder.rs` | shared vertices, quads, centring |
//! | `profile.rs` | prisms (extrusion along `y`) and solids of revolution (about `z`) of a polygon |
//! | `prongs.rs` | the pronged plate as one closed surface |

mod builder;
mod profile;
mod prongs;
mod round;
#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests;
mod wheel;

use std::f64::consts::PI;

use sandhopper_rft::mesh::TriMesh;

use crate::scene::{Opening, Shape, ShapeGeometry, Stepper};
use builder::Builder;
use profile::{extrude, revolve, simplify};
pub use round::{capsule_mesh, cylinder_mesh, sphere_mesh};
pub use wheel::{WheelSpec, wheel_mesh};

/// A shape's keys that do not fit together: the key, its value, and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeError {
    /// `stepper.thickness_m`.
    pub key: String,
    pub value: String,
    pub allowed: String,
}

fn bad(key: &str, value: f64, allowed: String) -> ShapeError {
    ShapeError {
        key: format!("stepper.{key}"),
        value: format!("{value:?}"),
        allowed,
    }
}

/// How a generated shape is made: the solid's construction from its keys, before any vertex is
/// placed. [`stepper_shape_mesh`] builds it; [`stepper_facet_count`] counts its triangles
/// without building it (for the memory and time estimate of a large mesh).
enum Form {
    /// `TriMesh::subdivided_box(size, n)`.
    Plate {
        size_m: [f64; 3],
        n: [usize; 3],
    },
    /// A prism of `profile` (simplified: no repeated or collinear corners).
    Extrude {
        profile: Vec<[f64; 2]>,
        width_m: f64,
        layers: usize,
    },
    /// A solid of revolution of `profile`.
    Revolve {
        profile: Vec<[f64; 2]>,
        segments: usize,
    },
    Prongs(prongs::Prongs),
}

impl Form {
    fn build(self) -> Result<TriMesh, ShapeError> {
        let mut b = Builder::default();
        match self {
            Form::Plate { size_m, n } => {
                return TriMesh::subdivided_box(size_m, n).map_err(|e| {
                    let [h, w, t] = size_m;
                    ShapeError {
                        key: "stepper".into(),
                        value: format!(
                            "a plate {w:?} x {h:?} x {t:?} m (width x height x thickness)"
                        ),
                        allowed: format!("a plate whose vertices are finite: {e}"),
                    }
                });
            }
            Form::Extrude {
                profile,
                width_m,
                layers,
            } => extrude(&mut b, &profile, width_m, layers),
            Form::Revolve { profile, segments } => revolve(&mut b, &profile, segments),
            Form::Prongs(p) => prongs::build(&mut b, &p),
        }
        Ok(b.finish_centred())
    }

    /// The triangles [`Form::build`] makes, counted from the construction (a test checks it
    /// against the built mesh for every shape).
    fn facet_count(&self) -> u64 {
        match self {
            // Each of the six faces is an `n_i x n_j` grid of quads (`subdivided_box`).
            Form::Plate { n, .. } => {
                let [a, b, c] = n.map(|k| k.max(1) as u64);
                4 * (a * b + b * c + c * a)
            }
            // The walls: a quad per profile edge and layer; the caps: `corners - 2` each.
            Form::Extrude {
                profile, layers, ..
            } => {
                let n = profile.len() as u64;
                2 * n * (*layers).max(1) as u64 + 2 * n.saturating_sub(2)
            }
            // A quad per edge and sector; an edge with one corner on the axis sweeps
            // triangles, one on the axis sweeps nothing.
            Form::Revolve { profile, segments } => {
                let n = profile.len();
                let per_sector: u64 = (0..n)
                    .map(|i| {
                        let on_axis = [profile[i], profile[(i + 1) % n]]
                            .iter()
                            .filter(|q| q[0] == 0.0)
                            .count();
                        [2, 1, 0][on_axis]
                    })
                    .sum();
                per_sector * (*segments).max(3) as u64
            }
            Form::Prongs(p) => p.facet_count(),
        }
    }
}

/// The generated stepper in its own frame (module docs), or `None` for `shape = "mesh"`.
pub fn stepper_shape_mesh(s: &Stepper) -> Result<Option<TriMesh>, ShapeError> {
    form(s)?.map(Form::build).transpose()
}

/// The number of triangles of the generated stepper, counted without building it (`None` for
/// `shape = "mesh"`): `check` and `run` estimate a large mesh's memory and time from it before
/// they allocate anything.
pub fn stepper_facet_count(s: &Stepper) -> Result<Option<u64>, ShapeError> {
    Ok(form(s)?.map(|f| f.facet_count()))
}

/// The construction of a generated shape from its keys, checked against each other.
fn form(stepper: &Stepper) -> Result<Option<Form>, ShapeError> {
    let (shape, s) = (stepper.shape, &stepper.geometry);
    let layers = s.subdivisions[0];
    let (h, w, t) = (s.height_m, s.width_m, s.thickness_m);
    let r = s.radius_m;
    let extruded = |profile: Vec<[f64; 2]>| Form::Extrude {
        profile,
        width_m: w,
        layers,
    };
    let revolved = |profile: Vec<[f64; 2]>| Form::Revolve {
        profile,
        segments: s.segments,
    };
    Ok(Some(match shape {
        Shape::Mesh => return Ok(None),
        Shape::Plate => {
            let [nw, nh] = s.subdivisions;
            Form::Plate {
                size_m: [h, w, t],
                n: [nh, nw, 1],
            }
        }
        Shape::Disk => revolved(vec![
            [0.0, -0.5 * t],
            [r, -0.5 * t],
            [r, 0.5 * t],
            [0.0, 0.5 * t],
        ]),
        Shape::Cylinder => {
            let n = s.segments;
            let p: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let a = 2.0 * PI * k as f64 / n as f64 - 0.5 * PI;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            extruded(p)
        }
        Shape::Cone => {
            let l = s.length_m;
            revolved(vec![[0.0, -0.5 * l], [r, 0.5 * l], [0.0, 0.5 * l]])
        }
        Shape::Wedge => {
            let l = s.length_m;
            extruded(vec![
                [0.0, -0.5 * l],
                [0.5 * h, 0.5 * l],
                [-0.5 * h, 0.5 * l],
            ])
        }
        Shape::Shell => {
            wall_fits(s, shape)?;
            let half = 0.5 * s.arc_deg.to_radians();
            let n = arc_segments(s.segments, s.arc_deg);
            let ri = r - t;
            let angle = |k: usize| -half + 2.0 * half * k as f64 / n as f64;
            // Outer arc from one end to the other, inner arc back: counter-clockwise with the
            // arc's middle at the bottom (hollow side up).
            let mut p: Vec<[f64; 2]> = (0..=n)
                .map(|k| [r * angle(k).sin(), -r * angle(k).cos()])
                .collect();
            p.extend(
                (0..=n)
                    .rev()
                    .map(|k| [ri * angle(k).sin(), -ri * angle(k).cos()]),
            );
            extruded(opened(p, s.opening))
        }
        Shape::Cup => {
            wall_fits(s, shape)?;
            let half = 0.5 * s.arc_deg.to_radians();
            let n = arc_segments(s.segments, 0.5 * s.arc_deg);
            let ri = r - t;
            let angle = |k: usize| half * k as f64 / n as f64;
            // (r, z): the outer meridian from the bottom pole to the rim, the inner one back.
            let mut p: Vec<[f64; 2]> = (0..=n)
                .map(|k| [r * angle(k).sin(), -r * angle(k).cos()])
                .collect();
            p.extend(
                (0..=n)
                    .rev()
                    .map(|k| [ri * angle(k).sin(), -ri * angle(k).cos()]),
            );
            p[0][0] = 0.0;
            if let Some(last) = p.last_mut() {
                last[0] = 0.0;
            }
            revolved(opened(p, s.opening))
        }
        Shape::RibbedPlate => {
            let n = s.rib_count;
            let (rt, rh) = (s.rib_thickness_m, s.rib_height_m);
            if rt >= h / n as f64 {
                return Err(bad(
                    "rib_thickness_m",
                    rt,
                    format!(
                        "less than stepper.height_m / stepper.rib_count = {:?} m (ribs apart)",
                        h / n as f64
                    ),
                ));
            }
            let (zt, zb) = (0.5 * t, -0.5 * t);
            let mut p = vec![[-0.5 * h, zb]];
            for i in 0..n {
                let c = -0.5 * h + h * (i as f64 + 0.5) / n as f64;
                let (l, rr) = (c - 0.5 * rt, c + 0.5 * rt);
                p.extend([[l, zb], [l, zb - rh], [rr, zb - rh], [rr, zb]]);
            }
            p.extend([[0.5 * h, zb], [0.5 * h, zt], [-0.5 * h, zt]]);
            extruded(simplify(&p))
        }
        Shape::Prongs => {
            let pw = s.prong_width_m;
            for (axis, extent, count) in [
                ("height_m", h, s.prong_count[0]),
                ("width_m", w, s.prong_count[1]),
            ] {
                let cell = extent / count as f64;
                if pw >= cell {
                    return Err(bad(
                        "prong_width_m",
                        pw,
                        format!(
                            "less than stepper.{axis} / prong count = {cell:?} m (prongs apart)"
                        ),
                    ));
                }
            }
            Form::Prongs(prongs::Prongs {
                plate_m: [h, w, t],
                count: s.prong_count,
                width_m: pw,
                length_m: s.length_m,
                tip_m: s.prong_tip_m,
            })
        }
    }))
}

/// Segments of an arc of `arc_deg` when a full circle gets `segments`.
fn arc_segments(segments: usize, arc_deg: f64) -> usize {
    ((segments as f64 * arc_deg / 360.0).ceil() as usize).max(1)
}

/// The wall of a shell or cup must be thinner than its outer radius.
fn wall_fits(s: &ShapeGeometry, shape: Shape) -> Result<(), ShapeError> {
    if s.thickness_m >= s.radius_m {
        return Err(bad(
            "thickness_m",
            s.thickness_m,
            format!(
                "less than stepper.radius_m = {:?} m (the wall of a {} inside its outer radius)",
                s.radius_m,
                if shape == Shape::Cup { "cup" } else { "shell" }
            ),
        ));
    }
    Ok(())
}

/// A counter-clockwise profile drawn hollow side up, turned to `opening` (mirrored in `z` and
/// reversed to stay counter-clockwise).
fn opened(p: Vec<[f64; 2]>, opening: Opening) -> Vec<[f64; 2]> {
    match opening {
        Opening::Up => p,
        Opening::Down => p.into_iter().rev().map(|[u, z]| [u, -z]).collect(),
    }
}
