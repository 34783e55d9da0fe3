//! The seed paper's lumped sand force (Sakamoto, Otsuki, Kubota & Morino, Eq. 5 with Eqs. 2,
//! 7 and 8), as the paper writes it:
//!
//! `F_RFT = zeta * alpha_z(beta, gamma) * (-z_j) * sin(phi) * A_s` for `z_j < 0`, else 0 (Eq. 9),
//! with `beta = pi/2 - phi` (Eq. 7), `gamma = pi/2` (Eq. 8), `A_s = h0 w` (Eq. 2).
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | stepper slope (paper's measure, 90 deg = horizontal plate) | `phi` | rad |
//! | plate area | `A_s = h0 w` | m^2 |
//! | depth of the stepper's reference point | `-z_j` | m |
//! | force (vertical, up) | `F_RFT` | N |
//!
//! The reference point is the body's lowest vertex in its current pose (on a sloped or uneven
//! surface: its deepest vertex, depth measured vertically below the local surface). The force depends on
//! depth alone, not on the direction of motion: read literally it is an elastic sand spring of
//! stiffness `zeta * 1e6 * alpha_z * sin(phi) * A_s` (N/m), which pushes a stepper back out. It
//! acts vertically through the reference point given to the kernel (the body's centre of
//! mass), so it exerts no torque, as in the paper's one-dimensional model.

use crate::body::{BodyMotion, FacetLoad, Wrench};
use crate::kernel::{FacetMesh, KernelScratch};
use crate::terrain::Terrain;
use crate::{Coefficients, N_PER_CM3_TO_N_PER_M3};
use std::f64::consts::FRAC_PI_2;

/// The lumped law of Eq. 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperLumped {
    pub coefficients: Coefficients,
    pub zeta: f64,
    /// The paper's `phi`, rad (pi/2 = horizontal plate).
    pub slope_rad: f64,
    /// `A_s = h0 * w`, m^2.
    pub plate_area_m2: f64,
}

impl PaperLumped {
    /// Sand stiffness `K = zeta * 1e6 * alpha_z(pi/2 - phi, pi/2) * sin(phi) * A_s`, N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        let beta = FRAC_PI_2 - self.slope_rad;
        let a = self.coefficients.alpha(beta, FRAC_PI_2);
        self.zeta * N_PER_CM3_TO_N_PER_M3 * a.z * self.slope_rad.sin() * self.plate_area_m2
    }

    /// Vertical force at a reference depth (m, positive below the surface), N.
    pub fn force_at_depth_n(&self, depth_m: f64) -> f64 {
        if depth_m > 0.0 {
            self.stiffness_n_per_m() * depth_m
        } else {
            0.0
        }
    }
}

impl super::descriptor::StressLaw for PaperLumped {
    fn name(&self) -> &'static str {
        DESCRIPTOR.name
    }
    fn is_resistive(&self) -> bool {
        DESCRIPTOR.resistive
    }
    fn wrench(
        &self,
        facets: &FacetMesh,
        motion: &BodyMotion,
        terrain: &Terrain,
        _scratch: &mut KernelScratch,
        per_facet: Option<&mut Vec<FacetLoad>>,
    ) -> Wrench {
        let r = &motion.rotation;
        let t = motion.translation_m;
        let world = |p: [f64; 3]| {
            [
                r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2] + t[0],
                r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2] + t[1],
            ]
        };
        let mut lowest_point = t;
        let depth = if let Some(surface_z_m) = terrain.flat_z() {
            // Lowest vertex of the body in its current pose.
            let mut lowest = f64::INFINITY;
            for &p in facets.vertices() {
                let z = r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + t[2];
                if z < lowest {
                    lowest = z;
                    let [x, y] = world(p);
                    lowest_point = [x, y, z];
                }
            }
            surface_z_m - lowest
        } else {
            // Deepest vertex below the local surface.
            let mut deepest = f64::NEG_INFINITY;
            for &p in facets.vertices() {
                let z = r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + t[2];
                let [x, y] = world(p);
                let d = terrain.height_m(x, y) - z;
                if d > deepest {
                    deepest = d;
                    lowest_point = [x, y, z];
                }
            }
            deepest
        };
        let fz = self.force_at_depth_n(depth);
        let mut w = Wrench {
            max_depth_m: depth,
            ..Wrench::default()
        };
        if let Some(out) = per_facet {
            out.clear();
            if fz > 0.0 {
                out.push(FacetLoad {
                    facet: 0,
                    point_m: lowest_point,
                    force_n: [0.0, 0.0, fz],
                    area_m2: self.plate_area_m2,
                    mean_depth_m: depth,
                });
            }
        }
        if fz > 0.0 {
            w.force_n[2] = fz;
            w.power_w = fz * motion.linear_velocity_m_per_s[2];
            w.loaded_area_m2 = self.plate_area_m2;
            w.loaded_facets = 1;
        }
        w
    }
}

/// The registry's entry ([`super::registry`]).
pub const DESCRIPTOR: super::descriptor::LawDescriptor = super::descriptor::LawDescriptor {
    name: "paper",
    description: "the seed paper's lumped Eq. 5 on the stepper's lowest point (elastic, vertical; plate steppers only)",
    resistive: false,
    needs_plate: true,
    at_rest: None,
    build: |p| {
        let plate = p.plate.ok_or_else(|| crate::RftError::InvalidLaw {
            law: DESCRIPTOR.name,
            reason: "the lumped law needs a plate stepper".into(),
        })?;
        Ok(Box::new(PaperLumped {
            coefficients: p.coefficients,
            zeta: p.zeta,
            slope_rad: plate.slope_rad,
            plate_area_m2: plate.area_m2,
        }))
    },
};
