//! Where a rapier body is, in the kernel's terms: its motion, its lowest point, and how far it
//! is above the free surface.

use crate::world::{SimBody, a3, box_corners, v3};
use rapier3d_f64::glamx::{DMat3, DVec3};
use rapier3d_f64::prelude::*;
use sandhopper_rft::kernel::BodyMotion;
use sandhopper_rft::terrain::{Surface, Terrain};

/// Pose and velocity of a rapier body in the kernel's terms.
pub fn body_motion(rb: &RigidBody, local_com_m: [f64; 3]) -> BodyMotion {
    let pos = rb.position();
    let m = DMat3::from_quat(pos.rotation);
    let c = pos * v3(local_com_m);
    BodyMotion {
        rotation: [
            [m.x_axis.x, m.y_axis.x, m.z_axis.x],
            [m.x_axis.y, m.y_axis.y, m.z_axis.y],
            [m.x_axis.z, m.y_axis.z, m.z_axis.z],
        ],
        translation_m: a3(pos.translation),
        reference_point_m: a3(c),
        linear_velocity_m_per_s: a3(rb.linvel()),
        angular_velocity_rad_per_s: a3(rb.angvel()),
    }
}

/// Lowest world `z` of a body's mesh (from its body-frame bounding box corners: cheap, and
/// exact for boxes; a lower bound otherwise).
pub fn lowest_z_bound(rb: &RigidBody, b: &SimBody) -> f64 {
    let (lo, hi) = b.facets.bounding_box();
    let pos = rb.position();
    let mut z = f64::INFINITY;
    for i in 0..8 {
        let p = DVec3::new(
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        );
        z = z.min((pos * p).z);
    }
    z
}

/// Height of a body above the surface, m (negative: in the sand), good enough to decide
/// `clearance < need`:
///
/// * flat bed: `lowest_z_bound - surface`, as it always was;
/// * plane: the least height of the bounding box's corners above it (exact for the box: height
///   above a plane is affine, its minimum over the box is at a corner);
/// * heightfield: the same at the box's corners, and where the box may come within `need` of
///   the surface (its lowest corner against the highest node under it) also at every mesh
///   vertex (the points whose depths the kernel clips with). A heightfield that samples a plane
///   thus gives the plane's value, to round-off.
pub fn clearance_m(rb: &RigidBody, b: &SimBody, terrain: &Terrain, need_m: f64) -> f64 {
    if let Some(z) = terrain.flat_z() {
        return lowest_z_bound(rb, b) - z;
    }
    let c = box_corners(rb, b);
    let at_corners = c
        .iter()
        .map(|q| q[2] - terrain.height_m(q[0], q[1]))
        .fold(f64::INFINITY, f64::min);
    let Surface::Field(_) = terrain.surface else {
        return at_corners;
    };
    if terrain.clearance_lower_bound_m(&c) >= need_m {
        return at_corners;
    }
    let pos = rb.position();
    b.mesh
        .vertices
        .iter()
        .map(|p| -terrain.depth_m(a3(pos * v3(*p))))
        .fold(at_corners, f64::min)
}

/// Whether a body comes within `margin_m` of the surface (on the flat bed the comparison it
/// always was: `lowest_z_bound < surface + margin`).
pub fn within_of_surface(rb: &RigidBody, b: &SimBody, terrain: &Terrain, margin_m: f64) -> bool {
    match terrain.flat_z() {
        Some(z) => lowest_z_bound(rb, b) < z + margin_m,
        None => clearance_m(rb, b, terrain, margin_m) < margin_m,
    }
}

/// Vertical depth of the deepest mesh vertex below the surface, m (negative: above). On the
/// flat bed `surface - lowest_z`.
pub fn deepest_vertex_depth_m(rb: &RigidBody, b: &SimBody, terrain: &Terrain) -> f64 {
    if let Some(z) = terrain.flat_z() {
        return z - lowest_z(rb, b);
    }
    let pos = rb.position();
    b.mesh
        .vertices
        .iter()
        .map(|p| terrain.depth_m(a3(pos * v3(*p))))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Exact lowest world `z` of the mesh vertices.
pub fn lowest_z(rb: &RigidBody, b: &SimBody) -> f64 {
    let pos = rb.position();
    b.mesh
        .vertices
        .iter()
        .map(|p| (pos * v3(*p)).z)
        .fold(f64::INFINITY, f64::min)
}
