//! # sandhopper-rft: Resistive Force Theory for granular media
//!
//! Pure physics: no rigid-body engine, no viewer. The crate provides
//!
//! * [`coefficients`]: the Fourier coefficient sets of Li, Zhang & Goldman (Science 2013);
//! * [`alpha`]: the stress per unit depth `alpha(beta, gamma)` for every angle;
//! * [`law`]: stress laws behind one trait ([`law::StressLaw`]), one file each
//!   ([`law::li2013`], [`law::paper_lumped`], [`law::agarwal2021`]);
//! * [`element`]: the per-element law interface ([`element::ElementLaw`]) the kernel calls;
//! * [`body`]: value types shared by kernel and laws (pose and twist, wrench, facet load);
//! * [`mesh`] and [`kernel`]: the per-facet 3-D evaluation on a triangle mesh in a pose, with
//!   facets crossing the surface clipped to their submerged part;
//! * [`terrain`]: the free surface (flat, a plane hillside, a heightfield) and the depth below it.
//!
//! ## World conventions (used by every module)
//!
//! | quantity | convention | unit |
//! |---|---|---|
//! | world frame | right-handed, `+z` up | m |
//! | sand surface | `z = s(x, y)` ([`terrain::Terrain`]: flat by default, a plane hillside or a heightfield); sand below it | m |
//! | depth | `s(x, y) - z`, measured vertically, positive below the surface | m |
//! | facet normal | outward from the closed body surface, unit length | - |
//! | force, torque | exerted **by the sand on the body**, torque about a given point | N, N m |
//! | stress | force per area of the facet | N/m^2 |

pub mod alpha;
pub mod body;
pub mod coefficients;
pub mod crater;
pub mod element;
pub mod kernel;
pub mod law;
pub mod mesh;
pub mod terrain;
pub mod vec3;

pub use alpha::Alpha;
pub use coefficients::{CoefficientSet, Coefficients, N_PER_CM3_TO_N_PER_M3};

use thiserror::Error;

/// Errors of the RFT crate.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RftError {
    #[error("unknown coefficient set `{name}`; allowed: generic, lp-poppy, cp-poppy")]
    UnknownCoefficientSet { name: String },
    #[error(
        "coefficient number {index} (table order A00, A10, B11, B01, B-11, C11, C01, C-11, D10) is not a finite number"
    )]
    NonFiniteCoefficient { index: usize },
    #[error("`zeta` must be a finite number >= 0, got {value}")]
    InvalidZeta { value: f64 },
    #[error("law `{law}`: {reason}")]
    InvalidLaw { law: &'static str, reason: String },
    #[error("mesh: {reason}")]
    InvalidMesh { reason: String },
    #[error("terrain: {reason}")]
    InvalidTerrain { reason: String },
}
