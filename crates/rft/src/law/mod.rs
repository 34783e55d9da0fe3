//! Stress laws behind one trait.
//!
//! A law turns the state of a body (its facets, pose and rigid-body velocity) into the wrench
//! the sand exerts on it. Per-facet laws implement [`ElementLaw`] (the stress on one leading
//! element from its normal and velocity) and get [`StressLaw`] through the clipped facet kernel
//! ([`crate::kernel`]); a lumped law implements [`StressLaw`] directly.
//!
//! | file | source | what it is |
//! |---|---|---|
//! | [`li2013`] | Li, Zhang & Goldman, Science 2013, Eq. 3; 3-D recipe of physics.md section 2 | quasi-static RFT: resists the motion, never pushes a plate back out |
//! | [`paper_lumped`] | Sakamoto et al., Eq. 5 with Eqs. 7-8 | the seed paper's lumped plate: elastic in depth, vertical, one reference point |
//! | [`agarwal2021`] | Agarwal et al., Science Advances 2021 | dynamic RFT: quasi-static plus an inertial `lambda rho (v.n)^2` on leading faces |
//! | [`agarwal2023`] | Agarwal, Goldman & Kamrin, PNAS 2023 (3D-RFT), SI S3/S7, Table S3 | quasi-static RFT in full 3-D: angles `beta, gamma, psi`, fitted `f1, f2, f3`, normal/tangential split with the friction cap `mu_surf`, `xi_n` from `rho_c, mu_int, g` |
//!
//! A new law is a new file here (the law and its `pub const DESCRIPTOR`) and one line: its
//! file's name in the `laws!` list below (the scene, the README, the command line, the
//! simulation, the sweep and the Python binding all take the list from [`LAWS`]; see
//! [`registry`]).

use crate::body::{BodyMotion, FacetLoad, Wrench};
pub use crate::element::{BATCH, ElementLaw, ElementStress, LawBatch};
use crate::kernel::{FacetMesh, KernelScratch};
use crate::terrain::Terrain;

/// A law that gives the whole wrench of the sand on a body.
pub trait StressLaw: Send + Sync + std::fmt::Debug {
    /// Short name used in scenes and outputs.
    fn name(&self) -> &'static str;
    /// Whether the law only resists motion (never does positive work on the body).
    fn is_resistive(&self) -> bool;
    /// Wrench of the sand on the body (force, and torque about `motion.reference_point_m`)
    /// under the free surface `terrain` (depth measured vertically below it).
    /// With `per_facet`, also the load of every loaded facet, in facet order.
    fn wrench(
        &self,
        facets: &FacetMesh,
        motion: &BodyMotion,
        terrain: &Terrain,
        scratch: &mut KernelScratch,
        per_facet: Option<&mut Vec<FacetLoad>>,
    ) -> Wrench;
}

/// Implement [`StressLaw`] for a per-element law through the shared facet kernel.
macro_rules! stress_law_via_kernel {
    ($law:ty, $name:expr) => {
        impl $crate::law::StressLaw for $law {
            fn name(&self) -> &'static str {
                $name
            }
            fn is_resistive(&self) -> bool {
                true
            }
            fn wrench(
                &self,
                facets: &$crate::kernel::FacetMesh,
                motion: &$crate::kernel::BodyMotion,
                terrain: &$crate::terrain::Terrain,
                scratch: &mut $crate::kernel::KernelScratch,
                per_facet: Option<&mut Vec<$crate::kernel::FacetLoad>>,
            ) -> $crate::kernel::Wrench {
                $crate::kernel::integrate(self, facets, motion, terrain, scratch, per_facet)
            }
        }
    };
}
pub(crate) use stress_law_via_kernel;

/// The registration of the laws: each name is a law's file (module), which defines the law and
/// its `DESCRIPTOR` ([`LawDescriptor`]). Declares the modules and lists the
/// descriptors in [`LAWS`], in this order (the order of the scene documentation).
macro_rules! laws {
    ($($file:ident),* $(,)?) => {
        $(pub mod $file;)*
        /// Every registered law's descriptor, in registration order.
        pub const LAWS: [LawDescriptor; [$(stringify!($file)),*].len()] =
            [$($file::DESCRIPTOR),*];
    };
}

laws!(li2013, paper_lumped, agarwal2021, agarwal2023);

pub mod registry;
pub use registry::{LawDescriptor, LawInputs, LawKind, PlateInputs};
