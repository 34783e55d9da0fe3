//! What a law is and what it gives the registry: the trait every law implements
//! ([`StressLaw`]), the descriptor each law's file defines as `DESCRIPTOR` ([`LawDescriptor`]),
//! and the inputs a law is built from ([`LawInputs`]). The laws' files and the registry
//! ([`super::registry`]) take these from here; nothing here names a law.
//!
//! | input | unit | used by |
//! |---|---|---|
//! | `coefficients` | N/cm^3 | `rft`, `dynamic-rft`, `paper` (Li et al. 2013, Eq. 3) |
//! | `zeta` | - | `rft`, `dynamic-rft`, `paper`; `rft3d` when `internal_friction` is `None` (calibrated to it: [`super::registry`]); already scaled to the world's gravity by the caller (`zeta g / g_ref`) |
//! | `density_kg_per_m3` | kg/m^3 | `dynamic-rft` (Agarwal et al. 2021); `rft3d`'s `rho_c` |
//! | `lambda` | - | `dynamic-rft` |
//! | `gravity_m_per_s2` | m/s^2 | `rft3d`'s `xi_n = rho_c g f(mu)` (Agarwal et al. 2023, SI S4): the world's gravity (the simulation passes its reference gravity when the medium does not scale with gravity) |
//! | `internal_friction` | - | `rft3d`: `mu_int`; `None` calibrates `xi_n` to `zeta` instead |
//! | `surface_friction` | - | `rft3d`: the intruder-surface friction cap `mu_surf` |
//! | `plate` | rad, m^2 | `paper`: the plate's slope `phi` and area (the seed paper's Eq. 5) |

use crate::body::{BodyMotion, FacetLoad, Wrench};
use crate::kernel::{FacetMesh, KernelScratch};
use crate::terrain::Terrain;
use crate::{Coefficients, RftError};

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

/// What the registry knows of a law: each law's file defines one as `DESCRIPTOR`.
#[derive(Debug, Clone, Copy)]
pub struct LawDescriptor {
    /// The name a scene uses (`kebab-case`), unique.
    pub name: &'static str,
    /// One line on what the law is, with its source (the scene documentation's text).
    pub description: &'static str,
    /// Whether the law only resists motion (the simulation makes such laws implicit, through a
    /// resistance joint per body); `false`: elastic, an ordinary external force.
    pub resistive: bool,
    /// Whether the law is defined for a plate stepper only ([`LawInputs::plate`]).
    pub needs_plate: bool,
    /// The law's limit as the speed goes to 0, which holds a body at rest, when it is another
    /// law (`dynamic-rft`: `rft`); `None`: the law itself (rate-independent).
    pub at_rest: Option<&'static LawDescriptor>,
    /// Build the law once (for a run) from the medium's inputs (`zeta` checked before).
    pub build: fn(&LawInputs) -> Result<Box<dyn StressLaw>, RftError>,
}

/// The plate of a plate stepper (the lumped law needs it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateInputs {
    /// The seed paper's slope angle `phi`, rad (`pi/2`: horizontal plate).
    pub slope_rad: f64,
    /// Plate area `h0 w`, m^2.
    pub area_m2: f64,
}

/// What a law of the registry may be built from (SI units; see the module table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawInputs {
    pub coefficients: Coefficients,
    pub zeta: f64,
    pub density_kg_per_m3: f64,
    pub lambda: f64,
    pub gravity_m_per_s2: f64,
    /// `rft3d`'s internal friction `mu_int`; `None`: `xi_n` calibrated to `zeta`.
    pub internal_friction: Option<f64>,
    /// `rft3d`'s intruder-surface friction `mu_surf`.
    pub surface_friction: f64,
    /// `None` for a stepper that is not a plate.
    pub plate: Option<PlateInputs>,
}
