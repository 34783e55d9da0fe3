//! The stepper's shape library: closed, outward-wound meshes generated from the scene's
//! `stepper.*` keys, in the stepper's own frame (before `slope_deg` and `yaw_deg` turn it).
//!
//! Frame: `z` along the hopper axis (up), `x` the direction a slope tilts (`height_m`), `y`
//! across (`width_m`). The origin, where the spring mounts, is the centre of the bounding box,
//! on the axis for every shape here (each is symmetric in `x` and `y`); a plate's is its centre,
//! as before.
//!
//! | shape | solid | keys |
//! |---|---|---|
//! | `plate` | box `height_m x width_m x thickness_m`, faces split by `subdivisions` | as before |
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
#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests;

use std::f64::consts::PI;

use sandhopper_rft::mesh::TriMesh;

use crate::scene::{Opening, Shape, Stepper};
use builder::Builder;
use profile::{extrude, revolve, simplify};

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

/// The generated stepper in its own frame (module docs), or `None` for `shape = "mesh"`.
pub fn stepper_shape_mesh(s: &Stepper) -> Result<Option<TriMesh>, ShapeError> {
    let mut b = Builder::default();
    let layers = s.subdivisions[0];
    let (h, w, t) = (s.height_m, s.width_m, s.thickness_m);
    let r = s.radius_m;
    match s.shape {
        Shape::Mesh => return Ok(None),
        Shape::Plate => {
            let [nw, nh] = s.subdivisions;
            return TriMesh::subdivided_box([h, w, t], [nh, nw, 1])
                .map(Some)
                .map_err(|e| ShapeError {
                    key: "stepper".into(),
                    value: format!("a plate {w:?} x {h:?} x {t:?} m (width x height x thickness)"),
                    allowed: format!("a plate whose vertices are finite: {e}"),
                });
        }
        Shape::Disk => revolve(
            &mut b,
            &[[0.0, -0.5 * t], [r, -0.5 * t], [r, 0.5 * t], [0.0, 0.5 * t]],
            s.segments,
        ),
        Shape::Cylinder => {
            let n = s.segments;
            let p: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let a = 2.0 * PI * k as f64 / n as f64 - 0.5 * PI;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            extrude(&mut b, &p, w, layers);
        }
        Shape::Cone => {
            let l = s.length_m;
            revolve(
                &mut b,
                &[[0.0, -0.5 * l], [r, 0.5 * l], [0.0, 0.5 * l]],
                s.segments,
            );
        }
        Shape::Wedge => {
            let l = s.length_m;
            extrude(
                &mut b,
                &[[0.0, -0.5 * l], [0.5 * h, 0.5 * l], [-0.5 * h, 0.5 * l]],
                w,
                layers,
            );
        }
        Shape::Shell => {
            wall_fits(s)?;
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
            extrude(&mut b, &opened(p, s.opening), w, layers);
        }
        Shape::Cup => {
            wall_fits(s)?;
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
            revolve(&mut b, &opened(p, s.opening), s.segments);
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
            extrude(&mut b, &simplify(&p), w, layers);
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
            prongs::build(
                &mut b,
                &prongs::Prongs {
                    plate_m: [h, w, t],
                    count: s.prong_count,
                    width_m: pw,
                    length_m: s.length_m,
                    tip_m: s.prong_tip_m,
                },
            );
        }
    }
    Ok(Some(b.finish_centred()))
}

/// Segments of an arc of `arc_deg` when a full circle gets `segments`.
fn arc_segments(segments: usize, arc_deg: f64) -> usize {
    ((segments as f64 * arc_deg / 360.0).ceil() as usize).max(1)
}

/// The wall of a shell or cup must be thinner than its outer radius.
fn wall_fits(s: &Stepper) -> Result<(), ShapeError> {
    if s.thickness_m >= s.radius_m {
        return Err(bad(
            "thickness_m",
            s.thickness_m,
            format!(
                "less than stepper.radius_m = {:?} m (the wall of a {} inside its outer radius)",
                s.radius_m,
                if s.shape == Shape::Cup {
                    "cup"
                } else {
                    "shell"
                }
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
