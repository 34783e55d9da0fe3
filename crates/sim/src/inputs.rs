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
//! | the medium's stress scale at gravity `g` | `zeta g / g_ref` | - | `medium.zeta`, `medium.reference_gravity_m_per_s2`, `medium.scale_with_gravity` ([`MediumGravity`]) |
//! | flight step at gravity `g` | `dt_flight sqrt(9.81 / g)` | s | `solver.dt_flight_s` ([`flight_step_s`]) |
//! | sand surface height | | m | `medium.surface_z_m` |
//! | the free surface (flat, hillside, heightfield) | `s(x, y)` | m | `[terrain]`, `medium.surface_z_m` (`sandhopper_scene::heightfield_io::load_terrain`) |
//! | the stress law (one object per run) | | | `medium.*`, built by the law registry (`sandhopper_rft::law::LawKind::build`) |
//! | elasto-plastic recoverable fraction | `r` | - | `medium.recoverable_fraction` |
//! | which axes of a body in resistive sand are held | | | `solver.sand_hold` |
//! | hop after hop: hops, re-arm, heading, attitude actuator | | SI, rad | `[traverse]`, `hopper.launch_tilt_deg` |

use crate::SimError;
use rapier3d_f64::glamx::DQuat;
use sandhopper_rft::law::{LawInputs, PlateInputs, StressLaw};
use sandhopper_rft::terrain::{Heightfield, Terrain};
use sandhopper_scene::SceneError;
use sandhopper_scene::scene::{LoadedScene, Motion, SandHold, Scene, Shape, StopAt, Traverse};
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

/// Gravity the solver's step sizes are given for (`solver.dt_flight_s`), m/s^2.
pub const STEP_REFERENCE_GRAVITY_M_PER_S2: f64 = 9.81;

/// Largest factor by which low gravity lengthens the flight step ([`flight_step_s`]).
pub const MAX_FLIGHT_STEP_FACTOR: f64 = 100.0;

/// How gravity enters the medium (docs/physics/gravity-scaling.md).
///
/// RFT's stresses are frictional, hence proportional to the lithostatic pressure `rho g z`
/// (3D-RFT: `xi_n = rho_c g f(mu_int)`, Agarwal, Goldman & Kamrin 2023; Slonaker et al. 2017,
/// "General scaling relations for locomotion in granular media", PRE 95, 052901). `zeta` is
/// measured at a reference gravity `g_ref`; at gravity `g` the medium's stress scale is
/// `zeta g / g_ref`. The factor is computed as `g / g_ref`, so at `g = g_ref` it is exactly 1
/// and `zeta` is used bit for bit. `dynamic-rft`'s inertial term `lambda rho (v.n)^2` does not
/// carry `g` and is not scaled: under the scaling law speeds go as `sqrt(g)`, so it scales with
/// `g` by itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MediumGravity {
    /// `g / g_ref` (scaling on) or 1 (off).
    pub zeta_factor: f64,
    /// The gravity `rft3d` with `internal_friction` puts in `xi_n = rho_c g f(mu)`: the world's
    /// (scaling on) or `g_ref` (off), m/s^2.
    pub law_gravity_m_per_s2: f64,
}

impl MediumGravity {
    /// The medium's gravity of a scene.
    pub fn of(sc: &Scene) -> Self {
        let g = sc.world.gravity_m_per_s2;
        let g_ref = sc.medium.reference_gravity_m_per_s2;
        if sc.medium.scale_with_gravity {
            MediumGravity {
                zeta_factor: g / g_ref,
                law_gravity_m_per_s2: g,
            }
        } else {
            MediumGravity {
                zeta_factor: 1.0,
                law_gravity_m_per_s2: g_ref,
            }
        }
    }

    /// `zeta` at the scene's gravity: `zeta * (g / g_ref)` (exactly `zeta` at `g = g_ref` or
    /// with the scaling off). The reduced model takes it from here too.
    pub fn zeta(sc: &Scene) -> f64 {
        sc.medium.zeta * Self::of(sc).zeta_factor
    }
}

/// The flight step under gravity `g`: `dt_flight * sqrt(9.81 / g)`, at most
/// [`MAX_FLIGHT_STEP_FACTOR`] times `dt_flight` (and so for `g = 0`).
///
/// The gravity scaling law (docs/physics/gravity-scaling.md) runs a hop at `g'` as the hop at
/// `g` slowed by `sqrt(g / g')`; the same number of flight steps per hop keeps the flight's
/// relative error (symplectic Euler's position lag `g t dt / 2` over the rise) where it is on
/// Earth. Exactly `dt_flight` at 9.81 m/s^2 (`sqrt(1.0) = 1.0`).
pub fn flight_step_s(dt_flight_s: f64, g_m_per_s2: f64) -> f64 {
    let factor = (STEP_REFERENCE_GRAVITY_M_PER_S2 / g_m_per_s2).sqrt();
    dt_flight_s * factor.min(MAX_FLIGHT_STEP_FACTOR)
}

/// Step sizes (see [`crate::run`] for how one is chosen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSizes {
    /// Near the sand, with the spring free or with a prescribed motion, s.
    pub contact_s: f64,
    /// In free flight, s: `solver.dt_flight_s` at the world's gravity ([`flight_step_s`]).
    pub flight_s: f64,
    /// Distance above the surface within which an approaching body counts as near, m.
    pub flight_margin_m: f64,
    /// Longest step while every body rests held by the sand, s ([`crate::run::step_size`]).
    pub held_s: f64,
    /// `solver.spring_at_start_pose`: the free spring's force from the start pose
    /// ([`crate::run::sand::spring_at_start_pose`]).
    pub spring_at_start_pose: bool,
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
    /// The law's limit at rest when it differs from `law` (`dynamic-rft`: `rft`), which holds
    /// axes at rest (`sandhopper_rft::law::LawKind::at_rest`).
    pub holding_law: Option<Arc<dyn StressLaw>>,
    pub steps: StepSizes,
    pub sampling: Sampling,
    pub stop: StopRule,
    /// A prescribed stepper motion (kinematic stepper).
    pub motion: Option<Motion>,
    /// Elasto-plastic RFT's recoverable fraction `r` (0: quasi-static RFT exactly; see
    /// [`crate::elastoplastic`]).
    pub recoverable_fraction: f64,
    /// Which axes of a body in resistive sand are held at their probe resistance
    /// (`solver.sand_hold`, [`crate::coupling`]).
    pub sand_hold: SandHold,
    /// `hopper.settle_before_fire`: the longest hold before firing, s (`None`: fire at t = 0).
    pub settle_before_fire_max_s: Option<f64>,
    /// Hop after hop (`[traverse]`), see [`crate::run::traverse`].
    pub traverse: Option<TraverseInputs>,
    /// Footprints that persist between hops (`terrain.footprints`), see [`crate::run::crater`].
    pub footprints: Option<FootprintInputs>,
}

/// `terrain.footprints = true`: the grid the craters are dug in and the sand's repose.
#[derive(Debug, Clone, PartialEq)]
pub struct FootprintInputs {
    /// The surface at the start as a grid (the terrain is this grid's surface).
    pub grid: Arc<Heightfield>,
    /// The steepest a rim stands, rad (`terrain.footprint_repose_deg`).
    pub repose_rad: f64,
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
    /// Longest travel of a body point per step while settling, m (0: the contact step).
    pub settle_travel_m: f64,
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
            settle_travel_m: t.settle_travel_m,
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
            area_m2: sc.stepper.geometry.height_m * sc.stepper.geometry.width_m,
        });
        let medium_g = MediumGravity::of(sc);
        let law_inputs = LawInputs {
            coefficients: c,
            zeta: sc.medium.zeta * medium_g.zeta_factor,
            density_kg_per_m3: sc.medium.density_kg_per_m3,
            lambda: sc.medium.lambda,
            gravity_m_per_s2: medium_g.law_gravity_m_per_s2,
            internal_friction: sc.medium.internal_friction,
            surface_friction: sc.medium.surface_friction,
            plate,
        };
        let build = |kind: sandhopper_rft::law::LawKind| -> Result<Arc<dyn StressLaw>, SimError> {
            Ok(Arc::from(kind.build(&law_inputs).map_err(|e| {
                SimError::from(SceneError::SceneValue {
                    path: ls.path.clone(),
                    key: "medium.law".into(),
                    value: format!("\"{}\"", sc.medium.law.name()),
                    allowed: format!("a law its medium keys can build: {e}"),
                })
            })?))
        };
        let law = build(sc.medium.law)?;
        let at_rest = sc.medium.law.at_rest();
        let holding_law = if at_rest == sc.medium.law {
            None
        } else {
            Some(build(at_rest)?)
        };
        Ok(PhysicsInputs {
            slope,
            world_from_hopper: hopper_rotation(ls),
            gravity_m_per_s2: sc.world.gravity_m_per_s2,
            surface_z_m: sc.medium.surface_z_m,
            terrain: sandhopper_scene::heightfield_io::load_terrain(ls)?,
            law,
            holding_law,
            steps: StepSizes {
                contact_s: sc.solver.dt_contact_s,
                flight_s: flight_step_s(sc.solver.dt_flight_s, sc.world.gravity_m_per_s2),
                flight_margin_m: sc.solver.flight_margin_m,
                held_s: sc.solver.dt_held_s,
                spring_at_start_pose: sc.solver.spring_at_start_pose,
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
            sand_hold: sc.solver.sand_hold,
            settle_before_fire_max_s: sc
                .hopper
                .as_ref()
                .filter(|h| h.settle_before_fire)
                .map(|h| h.settle_max_s),
            traverse: match (&sc.traverse, &sc.hopper) {
                (Some(t), Some(h)) => {
                    Some(TraverseInputs::of(t, h.precompression_m, h.launch_tilt_deg))
                }
                _ => None,
            },
            footprints: match sc.terrain.footprints {
                true => sandhopper_scene::heightfield_io::load_heightfield(ls)?.map(|g| {
                    FootprintInputs {
                        grid: Arc::new(g),
                        repose_rad: sc.terrain.footprint_repose_deg.to_radians(),
                    }
                }),
                false => None,
            },
        })
    }
}

impl PhysicsInputs {
    /// Height of the sand's surface above the point `(x, y)`, m: the terrain's (flat bed,
    /// hillside or heightfield; `sandhopper_rft::terrain::Terrain::height_m`).
    pub fn surface_z_at(&self, xy_m: [f64; 2]) -> f64 {
        self.terrain.height_m(xy_m[0], xy_m[1])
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::world_of;

    /// At 9.81 m/s^2 the flight step and `zeta` are the scene's bit for bit; at the Moon's
    /// gravity the step is `sqrt(9.81 / 1.62)` = 2.461 times longer and `zeta` 1.62 / 9.81 of
    /// Earth's; without gravity the step is capped at 100 times and the sand has no strength.
    #[test]
    fn gravity_scales_the_flight_step_and_zeta() {
        let earth = world_of("", &[]).inputs;
        assert_eq!(earth.steps.flight_s, 2e-4);
        assert_eq!(earth.gravity_m_per_s2, STEP_REFERENCE_GRAVITY_M_PER_S2);
        let moon = world_of("", &["world.gravity_m_per_s2=1.62"]).inputs;
        let want = 2e-4 * (9.81f64 / 1.62).sqrt();
        assert!((moon.steps.flight_s - want).abs() < 1e-15 * want);
        assert!((want / 2e-4 - 2.461).abs() < 1e-3);
        assert_eq!(flight_step_s(2e-4, 0.0), 2e-4 * MAX_FLIGHT_STEP_FACTOR);
        let sc = |sets: &[&str]| {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            sandhopper_scene::scene::parse(
                crate::run::test_support::PAPER_VERTICAL,
                std::path::Path::new("t.toml"),
                &sets,
            )
            .expect("scene")
            .scene
        };
        assert_eq!(MediumGravity::zeta(&sc(&[])), 2.0);
        let z = MediumGravity::zeta(&sc(&["world.gravity_m_per_s2=1.62"]));
        assert!((z - 2.0 * 1.62 / 9.81).abs() < 1e-15);
        let off = sc(&[
            "world.gravity_m_per_s2=1.62",
            "medium.scale_with_gravity=false",
        ]);
        assert_eq!(MediumGravity::zeta(&off), 2.0);
        assert_eq!(MediumGravity::of(&off).law_gravity_m_per_s2, 9.81);
        assert_eq!(MediumGravity::zeta(&sc(&["world.gravity_m_per_s2=0"])), 0.0);
    }
}
