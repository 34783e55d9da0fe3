//! Dynamic RFT (Agarwal, Karsai, Goldman & Kamrin, Science Advances 2021): at speed an
//! inertial stress adds to the quasi-static one on leading faces.
//!
//! | quantity | symbol | unit |
//! |---|---|---|
//! | medium density | `rho` | kg/m^3 |
//! | inertial coefficient | `lambda` | - (order 1) |
//! | inertial stress | `-lambda rho (v.n)^2 n` | N/m^2 |
//!
//! The inertial part pushes a leading face back along its inward normal, grows with the square
//! of the normal speed and does not depend on depth. It always does negative work.

use super::li2013::Li2013;
use crate::element::{ElementLaw, ElementStress};

/// Quasi-static RFT plus the inertial term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agarwal2021 {
    pub quasi_static: Li2013,
    /// Bulk density of the medium, kg/m^3.
    pub density_kg_per_m3: f64,
    /// Inertial coefficient `lambda`.
    pub lambda: f64,
}

impl ElementLaw for Agarwal2021 {
    #[inline(always)]
    fn element(&self, n: [f64; 3], v: [f64; 3], up: [f64; 3]) -> Option<ElementStress> {
        let per_depth = self.quasi_static.stress_per_depth_up(n, v, up)?;
        let vn = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
        let p = self.lambda * self.density_kg_per_m3 * vn * vn;
        Some(ElementStress {
            per_depth,
            per_area: [-p * n[0], -p * n[1], -p * n[2]],
        })
    }
}

super::descriptor::stress_law_via_kernel!(Agarwal2021, DESCRIPTOR.name);

/// The registry's entry ([`super::registry`]): at rest its inertial term vanishes, so the
/// holding law is [`super::li2013`]'s.
pub const DESCRIPTOR: super::descriptor::LawDescriptor = super::descriptor::LawDescriptor {
    name: "dynamic-rft",
    description: "`rft` plus the inertial term `lambda rho (v.n)^2` (Agarwal et al. 2021)",
    resistive: true,
    needs_plate: false,
    at_rest: Some(&super::li2013::DESCRIPTOR),
    build: |p| {
        Ok(Box::new(Agarwal2021 {
            quasi_static: Li2013::new(p.coefficients, p.zeta),
            density_kg_per_m3: p.density_kg_per_m3,
            lambda: p.lambda,
        }))
    },
};
