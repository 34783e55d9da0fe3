//! What the facet loop needs of a call, in the body frame.

use crate::vec3::{cross, sub};

/// What the loop needs of a call, in the body frame.
pub(crate) struct BodyKinematics {
    /// The world's `up` (against gravity) in the body frame: the laws' angles refer to it.
    pub(crate) up: [f64; 3],
    /// Plane surfaces: the depth of the body point `p` is `depth0 - depth_dir . p`; `depth0`
    /// is the depth at the body origin (`surface - t_z` on the flat bed, where `depth_dir` is
    /// `up`). Unused on a heightfield.
    pub(crate) depth0: f64,
    pub(crate) depth_dir: [f64; 3],
    /// `|depth_dir|` (1 on the flat bed, `1 / cos(slope)` on a hillside): how fast depth
    /// changes per metre at most, for the bounding-sphere test.
    pub(crate) depth_dir_norm: f64,
    pub(crate) v_ref: [f64; 3],
    pub(crate) omega: [f64; 3],
    pub(crate) ref_point: [f64; 3],
}

impl BodyKinematics {
    #[inline(always)]
    pub(crate) fn velocity_at(&self, p: [f64; 3]) -> [f64; 3] {
        let c = cross(self.omega, sub(p, self.ref_point));
        [
            self.v_ref[0] + c[0],
            self.v_ref[1] + c[1],
            self.v_ref[2] + c[2],
        ]
    }
}
