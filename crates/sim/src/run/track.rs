//! Stage 7a: follow the hop (rise, apex, landing, settling, the mean drag of a prescribed
//! motion, whether a body left the terrain's extent).
//!
//! Landing is a body's bounding box touching the local surface (`SandLoad::in_sand`, from the
//! coupling, which measures against the scene's terrain).
//!
//! The tracked body is the body if there is one, else the stepper. The apex is the first step
//! after the lock (or, without a lock, at any time) at which its centre of mass, having risen,
//! stops rising (`v_z` turns from `> 0` to `<= 0`). In free flight it is refined within the
//! step, ballistically from the previous state: `z_apex = z + v_z^2 / (2 g)` at
//! `t_apex = t + v_z / g` (exact: the flight step is exact for the translation,
//! [`super::sand::correct_flight_lag`]), if that state was already in flight with the spring
//! locked. A hopper fired in the air (a drop: `stepper.initial_sinkage_m < 0`) stops rising at
//! the step that locks its spring, whose momentum exchange no extrapolation of the state before
//! it sees: its apex is the higher of the two states, as in the sand. Either way the rise is
//! the highest centre of mass the run reached, above its height at t = 0, as `history.csv`
//! shows it.
//!
//! | quantity | unit |
//! |---|---|
//! | rise of the tracked centre of mass above its start | m |
//! | depth of the stepper's lowest point below the surface | m |
//! | mean sand force over the averaging window of a prescribed motion | N |

use super::books::com_world;
use crate::coupling::{SandLoad, inside_extent};
use crate::world::SimWorld;
use rapier3d_f64::glamx::DVec3;

/// The apex of the hop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Apex {
    pub t_s: f64,
    /// Tracked centre of mass, m.
    pub com_m: DVec3,
    /// The tracked body's axis (its `+z`) in the world.
    pub axis: DVec3,
}

/// What the run has seen so far.
#[derive(Debug, Clone)]
pub struct Tracker {
    /// Index of the tracked body in `SimWorld::bodies`.
    pub tracked: usize,
    pub start_com_m: DVec3,
    pub max_rise_m: f64,
    pub max_sinkage_m: f64,
    /// Spring locked (or, without a spring, stepper out of the sand), s.
    pub release_time_s: Option<f64>,
    pub apex: Option<Apex>,
    pub landed: bool,
    pub settle_since_s: Option<f64>,
    rising_seen: bool,
    prev_vz_m_per_s: f64,
    prev_z_m: f64,
    /// Whether the spring was already locked (or there is no lock to wait for) before the
    /// last step: only then was the previous state in ballistic flight.
    prev_armed: bool,
    /// `sum F dt` and `sum dt` over the averaging window, N s and s.
    pub drag_impulse_n_s: [f64; 3],
    pub drag_time_s: f64,
    /// A body's bounding box is outside the terrain's extent (the run stops).
    pub left_terrain: bool,
}

impl Tracker {
    /// Start tracking at t = 0 (`None` if the world lacks its bodies).
    pub fn start(w: &SimWorld, stepper_depth_m: Option<f64>) -> Option<Tracker> {
        let tracked = w.bodies.len().checked_sub(1)?;
        let tb = w.phys.bodies.get(w.bodies[tracked].handle)?;
        w.phys.bodies.get(w.bodies[0].handle)?;
        let start = com_world(w, tracked)?;
        Some(Tracker {
            tracked,
            start_com_m: start,
            max_rise_m: 0.0,
            max_sinkage_m: stepper_depth_m.unwrap_or(f64::NEG_INFINITY),
            release_time_s: if w.spring.as_ref().is_some_and(|s| s.locked) {
                Some(0.0)
            } else {
                None
            },
            apex: None,
            landed: false,
            settle_since_s: None,
            rising_seen: false,
            prev_vz_m_per_s: tb.linvel().z,
            prev_z_m: start.z,
            prev_armed: armed(w),
            drag_impulse_n_s: [0.0; 3],
            drag_time_s: 0.0,
            left_terrain: false,
        })
    }

    /// Observe the state after step number `step` of length `dt_s`, ending at `t_s`.
    /// `None` if the tracked body is gone.
    pub fn observe(
        &mut self,
        w: &SimWorld,
        t_s: f64,
        step: u64,
        dt_s: f64,
        loads: &[SandLoad],
        settle_speed_m_per_s: f64,
    ) -> Option<()> {
        let tb = w.phys.bodies.get(w.bodies[self.tracked].handle)?;
        let g = w.inputs.gravity_m_per_s2;
        let com = com_world(w, self.tracked).unwrap_or(self.start_com_m);
        let vz = tb.linvel().z;
        self.max_rise_m = self.max_rise_m.max(com.z - self.start_com_m.z);
        self.max_sinkage_m = self.max_sinkage_m.max(loads[0].depth_m);
        let any_in_sand = loads.iter().any(|l| l.in_sand);
        if self.release_time_s.is_none() && w.spring.is_none() && !loads[0].in_sand && step > 1 {
            self.release_time_s = Some(t_s);
        }
        let armed = armed(w);
        if vz > 0.0 {
            self.rising_seen = true;
        }
        let (prev_vz, prev_z) = (self.prev_vz_m_per_s, self.prev_z_m);
        if self.apex.is_none() && armed && self.rising_seen && prev_vz > 0.0 && vz <= 0.0 {
            // The refinement extrapolates the previous state, which is ballistic only if the
            // spring was locked before this step: the step that locks it exchanges momentum
            // between the bodies (a hopper fired in the air stops rising at its lock).
            let ballistic = !any_in_sand && g > 0.0 && self.prev_armed;
            let (z_apex, t_apex) = if ballistic {
                let t = (t_s - dt_s + prev_vz / g).min(t_s);
                (prev_z + prev_vz * prev_vz / (2.0 * g), t)
            } else {
                (com.z.max(prev_z), t_s)
            };
            self.max_rise_m = self.max_rise_m.max(z_apex - self.start_com_m.z);
            self.apex = Some(Apex {
                t_s: t_apex,
                com_m: com,
                axis: *tb.rotation() * DVec3::Z,
            });
        }
        if self.apex.is_some() && !self.landed && any_in_sand {
            self.landed = true;
        }
        if self.landed {
            if w.top_speed_m_per_s() < settle_speed_m_per_s {
                self.settle_since_s.get_or_insert(t_s);
            } else {
                self.settle_since_s = None;
            }
        }
        self.prev_vz_m_per_s = vz;
        self.prev_z_m = com.z;
        self.prev_armed = armed;
        if w.inputs.terrain.extent_m.is_some() {
            self.left_terrain = w.bodies.iter().any(|b| {
                w.phys
                    .bodies
                    .get(b.handle)
                    .is_some_and(|rb| !inside_extent(rb, b, &w.inputs.terrain))
            });
        }
        if let Some(m) = &w.inputs.motion
            && t_s > m.average_from_s
        {
            for c in 0..3 {
                self.drag_impulse_n_s[c] += loads[0].force_n[c] * dt_s;
            }
            self.drag_time_s += dt_s;
        }
        Some(())
    }
}

/// Whether the apex may be taken: the spring is locked, or nothing waits for its lock.
fn armed(w: &SimWorld) -> bool {
    w.spring
        .as_ref()
        .is_none_or(|s| s.locked || !s.lock_at_natural_length)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::test_support::{set_motion, world_of};

    /// A locked hopper thrown up at 2 m/s from 1 m: on the step where `v_z` turns negative the
    /// apex is refined ballistically, `v^2 / (2 g)` above the previous state.
    #[test]
    fn apex_is_refined_ballistically() {
        let mut w = world_of("", &["hopper.precompression_m=0"]);
        set_motion(&mut w, 1.0, 0.01);
        let mut t = Tracker::start(&w, None).expect("bodies");
        let loads = vec![SandLoad::default(); 2];
        t.observe(&w, 0.1, 2, 1e-3, &loads, 0.01).expect("body");
        assert!(t.apex.is_none());
        let z_prev = com_world(&w, 1).expect("body").z;
        set_motion(&mut w, 0.0, -0.001);
        t.observe(&w, 0.2, 3, 1e-3, &loads, 0.01).expect("body");
        let apex = t.apex.expect("apex");
        assert_eq!(apex.t_s, 0.2);
        let g = w.inputs.gravity_m_per_s2;
        let want = z_prev + 0.01 * 0.01 / (2.0 * g) - t.start_com_m.z;
        assert!(
            (t.max_rise_m - want).abs() < 1e-12,
            "{} vs {want}",
            t.max_rise_m
        );
    }
}
