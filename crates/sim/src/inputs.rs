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
//! | the stress law (one object per run) | | | `medium.*`, built by the law registry (`sandhopper_rft::law::LawKind::build`) |
//! | elasto-plastic recoverable fraction | `r` | - | `medium.recoverable_fraction` |
//! | hop after hop: hops, re-arm, heading, attitude actuator | | SI, rad | `[traverse]`, `hopper.launch_tilt_deg` |

use crate::SimError;
use rapier3d_f64::glamx::DQuat;
use sandhopper_rft::law::{LawInputs, PlateInputs, StressLaw};
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{LoadedScene, Motion, Shape, StopAt, Traverse};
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
    pub surface_z_m: f64,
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
    /// Hop after hop (`[traverse]`), see [`crate::run::traverse`].
    pub traverse: Option<TraverseInputs>,
}

/// The traverse's keys in SI units and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraverseInputs {
    pub hops: usize,
    pub max_distance_m: Option<f64>,
    pub rearm_time_s: f64,
    pub drive_stiffness_n_per_m: f64,
    /// Spring compression the drive restores, m (`hopper.precompression_m`).
    pub precompression_m: f64,
    /// Tilt of every launch from the vertical, rad (`hopper.launch_tilt_deg`).
    pub tilt_rad: f64,
    /// Goal heading from `+x` towards `+y`, rad.
    pub heading_rad: f64,
    pub lookahead_m: f64,
    pub attitude_stiffness_n_m_per_rad: f64,
    pub attitude_damping_n_m_s_per_rad: f64,
    pub attitude_max_torque_n_m: f64,
    pub dt_rest_s: f64,
    pub settle_max_s: f64,
    pub topple_tilt_rad: f64,
}

impl TraverseInputs {
    fn of(t: &Traverse, precompression_m: f64, tilt_deg: f64) -> Self {
        TraverseInputs {
            hops: t.hops,
            max_distance_m: t.max_distance_m,
            rearm_time_s: t.rearm_time_s,
            drive_stiffness_n_per_m: t.drive_stiffness_n_per_m,
            precompression_m,
            tilt_rad: tilt_deg.to_radians(),
            heading_rad: t.heading_deg.to_radians(),
            lookahead_m: t.lookahead_m,
            attitude_stiffness_n_m_per_rad: t.attitude_stiffness_n_m_per_rad,
            attitude_damping_n_m_s_per_rad: t.attitude_damping_n_m_s_per_rad,
            attitude_max_torque_n_m: t.attitude_max_torque_n_m,
            dt_rest_s: t.dt_rest_s,
            settle_max_s: t.settle_max_s,
            topple_tilt_rad: t.topple_tilt_deg.to_radians(),
        }
    }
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
            traverse: match (&sc.traverse, &sc.hopper) {
                (Some(t), Some(h)) => {
                    Some(TraverseInputs::of(t, h.precompression_m, h.launch_tilt_deg))
                }
                _ => None,
            },
        })
    }
}

impl PhysicsInputs {
    /// Height of the sand's surface above the point `(x, y)`, m: the one place that says where
    /// the surface is (a flat bed at `medium.surface_z_m` today).
    pub fn surface_z_at(&self, _xy_m: [f64; 2]) -> f64 {
        self.surface_z_m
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
