//! The scene resolved once into typed physics inputs.
//!
//! A [`Scene`](sandhopper_scene::scene::Scene) speaks the user's language (degrees, names of
//! laws and coefficient sets). [`PhysicsInputs::resolve`] turns it, once per run, into what the
//! world, the coupling and the step loop take: angles in radians, the stress law built, the step
//! sizes, the sampling intervals and the stop rule. Nothing downstream converts a unit again.
//!
//! | quantity | symbol | unit | from |
//! |---|---|---|---|
//! | stepper slope (paper's measure, 90 deg = horizontal plate) | `phi` | rad | `stepper.slope_deg` |
//! | plate attack angle from horizontal, `pi/2 - phi` | `beta` | rad | `stepper.slope_deg` |
//! | rotation `world_from_H` of the hopper frame | | unit quaternion | `stepper.yaw_deg`, `hopper.launch_tilt_deg`, `hopper.launch_azimuth_deg` |
//! | gravity (magnitude, along `-z`) | `g` | m/s^2 | `world.gravity_m_per_s2` |
//! | sand surface height | | m | `medium.surface_z_m` |
//! | the free surface (flat, hillside, heightfield) | `s(x, y)` | m | `[terrain]`, `medium.surface_z_m` (`sandhopper_scene::heightfield_io::load_terrain`) |
//! | the stress law (one object per run) | | | `medium.*`, built by the law registry (`sandhopper_rft::law::LawKind::build`) |
//! | elasto-plastic recoverable fraction | `r` | - | `medium.recoverable_fraction` |

use crate::SimError;
use rapier3d_f64::glamx::DQuat;
use sandhopper_rft::law::{LawInputs, PlateInputs, StressLaw};
use sandhopper_rft::terrain::Terrain;
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{LoadedScene, Motion, Shape, StopAt};
use std::sync::Arc;

/// The stepper's tilt, in the seed paper's measure and as an attack angle.
///
/// `slope_rad = pi/2` is a horizontal plate; the plate is turned about the hopper frame's `y`
/// axis by `attack_rad = pi/2 - slope_rad` (positive: its `+x` edge goes down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperSlope {
    /// The paper's slope angle `phi`, rad.
    pub slope_rad: f64,
    /// The attack angle `beta = pi/2 - phi` from horizontal, rad.
    pub attack_rad: f64,
}

/// Step sizes (see [`crate::run`] for how one is chosen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSizes {
    /// Near the sand, with the spring free or with a prescribed motion, s.
    pub contact_s: f64,
    /// In free flight, s.
    pub flight_s: f64,
    /// Distance above the surface within which an approaching body counts as near, m.
    pub flight_margin_m: f64,
}

/// Intervals between history rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// Near the sand, s.
    pub contact_s: f64,
    /// In flight, s.
    pub flight_s: f64,
}

/// When a run ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRule {
    pub at: StopAt,
    /// Hard end, s.
    pub t_max_s: f64,
    /// Below this speed every dynamic body counts as at rest, m/s.
    pub settle_speed_m_per_s: f64,
}

/// The scene's physics, resolved once.
#[derive(Debug, Clone)]
pub struct PhysicsInputs {
    pub slope: StepperSlope,
    /// Rotation `world_from_H` of the hopper frame.
    pub world_from_hopper: DQuat,
    /// Magnitude of gravity (it points along `-z`), m/s^2.
    pub gravity_m_per_s2: f64,
    /// Height of the flat bed, or of the hillside at `x = y = 0`, m (`medium.surface_z_m`).
    pub surface_z_m: f64,
    /// The free surface: depth is measured vertically below it.
    pub terrain: Terrain,
    /// The stress law, built once and shared by the coupling.
    pub law: Arc<dyn StressLaw>,
    pub steps: StepSizes,
    pub sampling: Sampling,
    pub stop: StopRule,
    /// A prescribed stepper motion (kinematic stepper).
    pub motion: Option<Motion>,
    /// Elasto-plastic RFT's recoverable fraction `r` (0: quasi-static RFT exactly; see
    /// [`crate::elastoplastic`]).
    pub recoverable_fraction: f64,
}

impl PhysicsInputs {
    /// Resolve a loaded scene (its coefficient set is checked here).
    pub fn resolve(ls: &LoadedScene) -> Result<Self, SimError> {
        let sc = &ls.scene;
        let slope = StepperSlope {
            slope_rad: sc.stepper.slope_deg.to_radians(),
            attack_rad: (90.0 - sc.stepper.slope_deg).to_radians(),
        };
        let c = sc.coefficients(&ls.path)?;
        let plate = (sc.stepper.shape == Shape::Plate).then_some(PlateInputs {
            slope_rad: slope.slope_rad,
            area_m2: sc.stepper.height_m * sc.stepper.width_m,
        });
        let law_inputs = LawInputs {
            coefficients: c,
            zeta: sc.medium.zeta,
            density_kg_per_m3: sc.medium.density_kg_per_m3,
            lambda: sc.medium.lambda,
            gravity_m_per_s2: sc.world.gravity_m_per_s2,
            internal_friction: sc.medium.internal_friction,
            surface_friction: sc.medium.surface_friction,
            plate,
        };
        let law: Arc<dyn StressLaw> = Arc::from(sc.medium.law.build(&law_inputs).map_err(|e| {
            SimError::from(SceneError::SceneValue {
                path: ls.path.clone(),
                key: "medium.law".into(),
                value: format!("\"{}\"", sc.medium.law.name()),
                allowed: format!("a law its medium keys can build: {e}"),
            })
        })?);
        Ok(PhysicsInputs {
            slope,
            world_from_hopper: hopper_rotation(ls),
            gravity_m_per_s2: sc.world.gravity_m_per_s2,
            surface_z_m: sc.medium.surface_z_m,
            terrain: sandhopper_scene::heightfield_io::load_terrain(ls)?,
            law,
            steps: StepSizes {
                contact_s: sc.solver.dt_contact_s,
                flight_s: sc.solver.dt_flight_s,
                flight_margin_m: sc.solver.flight_margin_m,
            },
            sampling: Sampling {
                contact_s: sc.output.history_dt_s,
                flight_s: sc.output.history_flight_dt_s,
            },
            stop: StopRule {
                at: sc.stop.at,
                t_max_s: sc.stop.t_max_s,
                settle_speed_m_per_s: sc.stop.settle_speed_m_per_s,
            },
            motion: sc.motion.clone(),
            recoverable_fraction: sc.medium.recoverable_fraction,
        })
    }
}

/// Rotation `world_from_H = Rz(yaw) Rz(azimuth) Ry(tilt) Rz(-azimuth)` of the hopper frame.
pub fn hopper_rotation(ls: &LoadedScene) -> DQuat {
    let yaw = ls.scene.stepper.yaw_deg.to_radians();
    let (tilt, az) = ls
        .scene
        .hopper
        .as_ref()
        .map(|h| {
            (
                h.launch_tilt_deg.to_radians(),
                h.launch_azimuth_deg.to_radians(),
            )
        })
        .unwrap_or((0.0, 0.0));
    DQuat::from_rotation_z(yaw)
        * DQuat::from_rotation_z(az)
        * DQuat::from_rotation_y(tilt)
        * DQuat::from_rotation_z(-az)
}
