//! The registry of laws: the one place where a law gets its name and is built.
//!
//! A scene names its law (`medium.law = "rft3d"`); the scene crate parses the name into a
//! [`LawKind`] (its list of allowed names is [`LawKind::ALL`]), and the simulation builds the
//! law once per run with [`LawKind::build`] from the medium's parameters ([`LawInputs`], SI
//! units). Adding a law: a new file in [`crate::law`], a variant here with its name and
//! description, and its arm in `build`.
//!
//! | input | unit | used by |
//! |---|---|---|
//! | `coefficients` | N/cm^3 | `rft`, `dynamic-rft`, `paper` (Li et al. 2013, Eq. 3) |
//! | `zeta` | - | `rft`, `dynamic-rft`, `paper`; `rft3d` when `internal_friction` is `None` (see below); already scaled to the world's gravity by the caller (`zeta g / g_ref`) |
//! | `density_kg_per_m3` | kg/m^3 | `dynamic-rft` (Agarwal et al. 2021); `rft3d`'s `rho_c` |
//! | `lambda` | - | `dynamic-rft` |
//! | `gravity_m_per_s2` | m/s^2 | `rft3d`'s `xi_n = rho_c g f(mu)` (Agarwal et al. 2023, SI S4): the world's gravity (the simulation passes its reference gravity when the medium does not scale with gravity) |
//! | `internal_friction` | - | `rft3d`: `mu_int`; `None` calibrates `xi_n` to `zeta` instead |
//! | `surface_friction` | - | `rft3d`: the intruder-surface friction cap `mu_surf` |
//! | `plate` | rad, m^2 | `paper`: the plate's slope `phi` and area (the seed paper's Eq. 5) |
//!
//! **`rft3d` calibrated to `zeta`.** `zeta` is, for every law of this crate, the stress per
//! depth (N/cm^3) on a horizontal plate pushed straight down. When the medium's internal
//! friction is not given, `rft3d`'s scale is chosen so that this holds for it too:
//! `xi_n = 1e6 zeta / alpha_z_gen(horizontal plate, straight down)` (0.876 for the fit of SI
//! Table S3), so that `rft` and `rft3d` agree exactly on the seed paper's guided vertical
//! penetration of a horizontal plate and differ only where 3-D RFT differs from the planar
//! recipe. With `internal_friction = Some(mu)`, `xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)`
//! and `zeta` is not used.

use super::StressLaw;
use super::agarwal2021::Agarwal2021;
use super::agarwal2023::{Agarwal2023, Rft3dMedium};
use super::li2013::Li2013;
use super::paper_lumped::PaperLumped;
use crate::{Coefficients, N_PER_CM3_TO_N_PER_M3, RftError};
use serde::{Deserialize, Serialize};

/// The laws of the crate, by the name a scene uses (`kebab-case`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LawKind {
    /// [`Li2013`]: per-facet quasi-static RFT in the local vertical plane of motion.
    Rft,
    /// [`PaperLumped`]: the seed paper's lumped Eq. 5 on the stepper's lowest point.
    Paper,
    /// [`Agarwal2021`]: `rft` plus the inertial term of dynamic RFT.
    DynamicRft,
    /// [`Agarwal2023`]: 3D-RFT, per facet, for motion at any angle to the facet.
    Rft3d,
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

impl LawKind {
    /// Every law, in the order of the scene documentation.
    pub const ALL: [LawKind; 4] = [
        LawKind::Rft,
        LawKind::Paper,
        LawKind::DynamicRft,
        LawKind::Rft3d,
    ];

    /// The names a scene may give, in the order of [`LawKind::ALL`].
    pub const NAMES: [&'static str; 4] = ["rft", "paper", "dynamic-rft", "rft3d"];

    /// The name a scene uses.
    pub fn name(self) -> &'static str {
        match self {
            LawKind::Rft => Self::NAMES[0],
            LawKind::Paper => Self::NAMES[1],
            LawKind::DynamicRft => Self::NAMES[2],
            LawKind::Rft3d => Self::NAMES[3],
        }
    }

    /// The law of a name, `None` for an unknown one.
    pub fn parse(s: &str) -> Option<LawKind> {
        LawKind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// One line on what the law is, with its source.
    pub fn description(self) -> &'static str {
        match self {
            LawKind::Rft => {
                "per-facet quasi-static RFT (Li et al. 2013) in the local vertical plane of motion; resists motion"
            }
            LawKind::Paper => {
                "the seed paper's lumped Eq. 5 on the stepper's lowest point (elastic, vertical; plate steppers only)"
            }
            LawKind::DynamicRft => {
                "`rft` plus the inertial term `lambda rho (v.n)^2` (Agarwal et al. 2021)"
            }
            LawKind::Rft3d => {
                "per-facet 3D-RFT (Agarwal, Goldman & Kamrin 2023): beta, gamma and psi per facet, surface friction cap; resists motion"
            }
        }
    }

    /// Whether the law needs a plate stepper ([`LawInputs::plate`]).
    pub fn needs_plate(self) -> bool {
        self == LawKind::Paper
    }

    /// The law's limit as the speed goes to 0, which holds a body at rest: `rft` for
    /// `dynamic-rft` (its inertial term `lambda rho (v.n)^2` vanishes at rest), the law itself
    /// for the others (rate-independent: they depend on the direction of motion only).
    pub fn at_rest(self) -> LawKind {
        match self {
            LawKind::DynamicRft => LawKind::Rft,
            k => k,
        }
    }

    /// Whether the law only resists motion (the simulation makes such laws implicit).
    pub fn is_resistive(self) -> bool {
        self != LawKind::Paper
    }

    /// Build the law once (for a run). Fails on parameters the law cannot take, e.g. the
    /// lumped law without a plate.
    pub fn build(self, p: &LawInputs) -> Result<Box<dyn StressLaw>, RftError> {
        if !(p.zeta.is_finite() && p.zeta >= 0.0) {
            return Err(RftError::InvalidZeta { value: p.zeta });
        }
        let li = Li2013::new(p.coefficients, p.zeta);
        Ok(match self {
            LawKind::Rft => Box::new(li),
            LawKind::DynamicRft => Box::new(Agarwal2021 {
                quasi_static: li,
                density_kg_per_m3: p.density_kg_per_m3,
                lambda: p.lambda,
            }),
            LawKind::Paper => {
                let plate = p.plate.ok_or_else(|| RftError::InvalidLaw {
                    law: self.name(),
                    reason: "the lumped law needs a plate stepper".into(),
                })?;
                Box::new(PaperLumped {
                    coefficients: p.coefficients,
                    zeta: p.zeta,
                    slope_rad: plate.slope_rad,
                    plate_area_m2: plate.area_m2,
                })
            }
            LawKind::Rft3d => Box::new(rft3d(p)?),
        })
    }
}

/// `rft3d` from the inputs: `xi_n` from the medium's properties, or calibrated to `zeta`.
pub fn rft3d(p: &LawInputs) -> Result<Agarwal2023, RftError> {
    let bad = |e: super::agarwal2023::Rft3dError| RftError::InvalidLaw {
        law: LawKind::Rft3d.name(),
        reason: e.to_string(),
    };
    match p.internal_friction {
        Some(mu) => Agarwal2023::from_medium(
            Rft3dMedium {
                rho_c_kg_per_m3: p.density_kg_per_m3,
                mu_int: mu,
                gravity_m_per_s2: p.gravity_m_per_s2,
            },
            p.surface_friction,
        )
        .map_err(bad),
        None => {
            let unit = Agarwal2023::with_xi_n(1.0, p.surface_friction).map_err(bad)?;
            let down = [0.0, 0.0, -1.0];
            let alpha_z = unit
                .stress_per_depth_up(down, down, [0.0, 0.0, 1.0])
                .map_or(0.0, |s| s[2]);
            if alpha_z.is_nan() || alpha_z <= 0.0 {
                return Err(RftError::InvalidLaw {
                    law: LawKind::Rft3d.name(),
                    reason: format!(
                        "the fit gives no push on a horizontal plate pushed down ({alpha_z})"
                    ),
                });
            }
            Agarwal2023::with_xi_n(p.zeta * N_PER_CM3_TO_N_PER_M3 / alpha_z, p.surface_friction)
                .map_err(bad)
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::CoefficientSet;
    use crate::body::BodyMotion;
    use crate::kernel::{FacetMesh, KernelScratch, Terrain};
    use crate::mesh::TriMesh;

    fn inputs() -> LawInputs {
        LawInputs {
            coefficients: CoefficientSet::Generic.coefficients(),
            zeta: 2.0,
            density_kg_per_m3: 1600.0,
            lambda: 1.0,
            gravity_m_per_s2: 9.81,
            internal_friction: None,
            surface_friction: 0.4,
            plate: None,
        }
    }

    /// Every name parses back to its law, and the names are those serde reads and writes.
    #[test]
    fn names_round_trip() {
        for k in LawKind::ALL {
            assert_eq!(LawKind::parse(k.name()), Some(k));
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
            assert_eq!(serde_json::from_str::<LawKind>(&json).unwrap(), k);
        }
        assert_eq!(LawKind::parse("nope"), None);
    }

    /// Calibrated to `zeta`, `rft3d` gives a horizontal plate pushed straight down exactly the
    /// stress of `rft` (the definition of `zeta`): `F_z = zeta 1e6 depth A`.
    #[test]
    fn rft3d_calibrated_to_zeta_matches_rft_on_vertical_penetration() {
        let plate = TriMesh::subdivided_box([0.1, 0.08, 0.004], [4, 4, 1]).unwrap();
        let mesh = FacetMesh::from_trimesh(&plate);
        let mut motion = BodyMotion::at_rest();
        motion.translation_m = [0.0, 0.0, -0.05];
        motion.reference_point_m = motion.translation_m;
        let motion = motion.with_twist([0.0, 0.0, -0.3], [0.0; 3]);
        let f = |k: LawKind| {
            let law = k.build(&inputs()).unwrap();
            law.wrench(
                &mesh,
                &motion,
                &Terrain::flat(0.0),
                &mut KernelScratch::default(),
                None,
            )
            .force_n[2]
        };
        let (rft, rft3d) = (f(LawKind::Rft), f(LawKind::Rft3d));
        // Bottom face at depth 0.052 m, area 0.008 m^2: 2e6 * 0.052 * 0.008 = 832 N.
        let closed = 2.0e6 * 0.052 * 0.1 * 0.08;
        assert!(
            (rft - closed).abs() < 1e-9 * closed,
            "rft {rft} vs {closed}"
        );
        assert!(
            (rft3d - closed).abs() < 1e-9 * closed,
            "rft3d {rft3d} vs {closed}"
        );
    }

    /// With the medium's properties, `xi_n = rho_c g f(mu)` scales with gravity.
    #[test]
    fn rft3d_from_properties_scales_with_gravity() {
        let mut p = inputs();
        p.internal_friction = Some(0.4);
        let a = rft3d(&p).unwrap().xi_n_n_per_m3;
        p.gravity_m_per_s2 = 1.62;
        let b = rft3d(&p).unwrap().xi_n_n_per_m3;
        assert!((b / a - 1.62 / 9.81).abs() < 1e-12);
        let f = 894.0 * 0.064 - 386.0 * 0.16 + 89.0 * 0.4;
        assert!((a - 1600.0 * 9.81 * f).abs() < 1e-9 * a);
    }

    /// The lumped law needs a plate; a bad zeta is refused for every law.
    #[test]
    fn bad_inputs_are_refused() {
        assert!(LawKind::Paper.build(&inputs()).is_err());
        let mut p = inputs();
        p.plate = Some(PlateInputs {
            slope_rad: 1.0,
            area_m2: 0.01,
        });
        assert!(LawKind::Paper.build(&p).is_ok());
        p.zeta = f64::NAN;
        for k in LawKind::ALL {
            assert!(k.build(&p).is_err(), "{k:?}");
        }
    }
}
