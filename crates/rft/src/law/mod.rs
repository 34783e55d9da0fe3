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
//! [`registry`]). What every law implements and gives the registry (the trait, the descriptor,
//! the inputs) is in [`descriptor`], which names no law; the registry names the laws.

pub use crate::element::{BATCH, ElementLaw, ElementStress, LawBatch};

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

pub mod descriptor;
pub mod registry;
pub use descriptor::{LawDescriptor, LawInputs, PlateInputs, StressLaw};
pub use registry::LawKind;
