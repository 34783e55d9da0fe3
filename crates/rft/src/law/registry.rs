//! The registry of laws: the one place where a law gets its name and is built.
//!
//! A scene names its law (`medium.law = "rft3d"`); the scene crate parses the name into a
//! [`LawKind`] (its list of allowed names is [`LawKind::NAMES`]), and the simulation builds the
//! law once per run with [`LawKind::build`] from the medium's parameters ([`LawInputs`], SI
//! units).
//!
//! **Adding a law is one file and one line.** The file (in [`crate::law`]) holds the law and its
//! `pub const DESCRIPTOR: LawDescriptor` (name, description, resistive or elastic, whether it
//! needs a plate stepper, its limit at rest, how it is built); the line is its module's name in
//! the `laws!` list of `law/mod.rs`, which declares the module and puts the descriptor in
//! [`super::LAWS`]. Everything else reads the descriptors: the scene schema's allowed names and
//! the README's text on `medium.law`, the simulation's checks (a plate stepper for a law that
//! needs one, sand joints for resistive laws, the recoverable fraction only for resistive
//! laws), the sweep's reduced model (elastic or resistive), the command line and the Python
//! binding's list of per-facet laws (`sandhopper.laws()`). The tests of this module and
//! `crates/scene/src/scene/tests.rs::readme_lists_every_registered_law` check that. What a law
//! gives the registry, and is built from, is in [`super::descriptor`].
//!
//! **`rft3d` calibrated to `zeta`.** `zeta` is, for every law of this crate, the stress per
//! depth (N/cm^3) on a horizontal plate pushed straight down. When the medium's internal
//! friction is not given, `rft3d`'s scale is chosen so that this holds for it too:
//! `xi_n = 1e6 zeta / alpha_z_gen(horizontal plate, straight down)` (0.876 for the fit of SI
//! Table S3), so that `rft` and `rft3d` agree exactly on the seed paper's guided vertical
//! penetration of a horizontal plate and differ only where 3-D RFT differs from the planar
//! recipe. With `internal_friction = Some(mu)`, `xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)`
//! and `zeta` is not used.

use super::LAWS;
use super::descriptor::{LawDescriptor, LawInputs, StressLaw};
use crate::RftError;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A registered law, by its descriptor (compared by name).
#[derive(Clone, Copy)]
pub struct LawKind(&'static LawDescriptor);

impl PartialEq for LawKind {
    fn eq(&self, other: &Self) -> bool {
        self.0.name == other.0.name
    }
}
impl Eq for LawKind {}

impl std::fmt::Debug for LawKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LawKind({:?})", self.0.name)
    }
}

impl Serialize for LawKind {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0.name)
    }
}

impl<'de> Deserialize<'de> for LawKind {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        LawKind::parse(&s).ok_or_else(|| serde::de::Error::unknown_variant(&s, &LawKind::NAMES))
    }
}

const fn names() -> [&'static str; LAWS.len()] {
    let mut a = [""; LAWS.len()];
    let mut i = 0;
    while i < LAWS.len() {
        a[i] = LAWS[i].name;
        i += 1;
    }
    a
}

impl LawKind {
    /// The law of a descriptor.
    pub const fn of(d: &'static LawDescriptor) -> LawKind {
        LawKind(d)
    }

    /// The default law of a scene: `rft3d` (README, "Which sand law").
    pub const DEFAULT: LawKind = LawKind(&super::agarwal2023::DESCRIPTOR);

    /// The names a scene may give, in registration order ([`super::LAWS`]).
    pub const NAMES: [&'static str; LAWS.len()] = names();

    /// Every law, in registration order.
    pub fn all() -> impl Iterator<Item = LawKind> {
        let laws: &'static [LawDescriptor] = &LAWS;
        laws.iter().map(LawKind)
    }

    /// The law's descriptor.
    pub fn descriptor(self) -> &'static LawDescriptor {
        self.0
    }

    /// The name a scene uses.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// The law of a name, `None` for an unknown one.
    pub fn parse(s: &str) -> Option<LawKind> {
        LawKind::all().find(|k| k.name() == s)
    }

    /// One line on what the law is, with its source.
    pub fn description(self) -> &'static str {
        self.0.description
    }

    /// Whether the law needs a plate stepper ([`LawInputs::plate`]).
    pub fn needs_plate(self) -> bool {
        self.0.needs_plate
    }

    /// The law's limit as the speed goes to 0, which holds a body at rest (the law itself for
    /// a rate-independent law).
    pub fn at_rest(self) -> LawKind {
        self.0.at_rest.map_or(self, LawKind)
    }

    /// Whether the law only resists motion (the simulation makes such laws implicit).
    pub fn is_resistive(self) -> bool {
        self.0.resistive
    }

    /// The names of the laws that act on any body (per-facet: resistive, no plate needed), in
    /// registration order, quoted and joined for messages: `"rft", "dynamic-rft" or "rft3d"`.
    pub fn per_facet_names_text() -> String {
        let q: Vec<String> = LawKind::all()
            .filter(|k| !k.needs_plate())
            .map(|k| format!("\"{}\"", k.name()))
            .collect();
        match q.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => q.join(""),
        }
    }

    /// Build the law once (for a run). Fails on parameters the law cannot take, e.g. the
    /// lumped law without a plate.
    pub fn build(self, p: &LawInputs) -> Result<Box<dyn StressLaw>, RftError> {
        if !(p.zeta.is_finite() && p.zeta >= 0.0) {
            return Err(RftError::InvalidZeta { value: p.zeta });
        }
        (self.0.build)(p)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::CoefficientSet;
    use crate::body::BodyMotion;
    use crate::kernel::{FacetMesh, KernelScratch, Terrain};
    use crate::law::PlateInputs;
    use crate::law::agarwal2023::rft3d;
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
        for k in LawKind::all() {
            assert_eq!(LawKind::parse(k.name()), Some(k));
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
            assert_eq!(serde_json::from_str::<LawKind>(&json).unwrap(), k);
        }
        assert_eq!(LawKind::parse("nope"), None);
        let e = serde_json::from_str::<LawKind>("\"nope\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown variant `nope`"), "{e}");
    }

    /// The registry is the list of descriptors: names unique and kebab-case, every law built
    /// from its own descriptor gives a law of that name, the limit at rest is registered and
    /// resistive, and the names are the shipped four in registration order.
    #[test]
    fn descriptors_are_consistent() {
        let mut p = inputs();
        p.plate = Some(PlateInputs {
            slope_rad: 1.0,
            area_m2: 0.01,
        });
        for (i, k) in LawKind::all().enumerate() {
            assert_eq!(LawKind::NAMES[i], k.name());
            assert_eq!(LawKind::NAMES.iter().filter(|n| **n == k.name()).count(), 1);
            assert!(
                k.name()
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
            );
            assert!(!k.description().is_empty());
            let law = k.build(&p).unwrap();
            assert_eq!(law.name(), k.name());
            assert_eq!(law.is_resistive(), k.is_resistive());
            let r = k.at_rest();
            assert!(LawKind::parse(r.name()).is_some() && r.is_resistive() == k.is_resistive());
        }
        assert_eq!(LawKind::NAMES, ["rft", "paper", "dynamic-rft", "rft3d"]);
        assert_eq!(LawKind::DEFAULT.name(), "rft3d");
        assert_eq!(
            LawKind::per_facet_names_text(),
            "\"rft\", \"dynamic-rft\" or \"rft3d\""
        );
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
        let named = |n: &str| LawKind::parse(n).unwrap();
        let (rft, rft3d) = (f(named("rft")), f(named("rft3d")));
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
        let paper = LawKind::parse("paper").unwrap();
        assert!(paper.build(&inputs()).is_err());
        let mut p = inputs();
        p.plate = Some(PlateInputs {
            slope_rad: 1.0,
            area_m2: 0.01,
        });
        assert!(paper.build(&p).is_ok());
        p.zeta = f64::NAN;
        for k in LawKind::all() {
            assert!(k.build(&p).is_err(), "{k:?}");
        }
    }
}
