//! The summary of a run (`summary.json`), and why it stopped.

use super::hop::HopRecord;
use super::track::Tracker;
use crate::energy::EnergyBooks;
use crate::world::{SimWorld, a3, com_of, v3};
use rapier3d_f64::glamx::DVec3;
use serde::{Serialize, Serializer};

/// Why a run stopped. Serialised (and displayed) as the text of [`StopReason::as_str`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// `stop.t_max_s` reached: `"t_max_s reached"`.
    TimeLimit,
    /// The apex of the hop (`stop.at = "apex"`): `"apex"`.
    Apex,
    /// The first landing after the apex: `"landing"`.
    Landing,
    /// At rest after landing: `"settled"`.
    Settled,
    /// The guard stopped the run (the summary is incomplete): `"numerical error"`.
    NumericalError,
    /// The world lacks the scene's bodies (a bug): `"bodies missing from the world"`.
    BodiesMissing,
    /// A body's bounding box left the heightfield's extent, where the surface is unknown:
    /// `"left the terrain"`. The run up to there is valid (a clean stop, not an error: the
    /// scene's grid was smaller than the way the hopper went).
    LeftTerrain,
    /// A traverse made its `traverse.hops` hops: `"hops done"`.
    HopsDone,
    /// A traverse reached `traverse.max_distance_m`: `"distance reached"`.
    DistanceReached,
    /// A traverse's hop came to rest without leaving the sand: `"stuck"`.
    Stuck,
    /// The body's axis leaned beyond `traverse.topple_tilt_deg`: `"toppled"`.
    Toppled,
}

impl StopReason {
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::TimeLimit => "t_max_s reached",
            StopReason::Apex => "apex",
            StopReason::Landing => "landing",
            StopReason::Settled => "settled",
            StopReason::NumericalError => "numerical error",
            StopReason::BodiesMissing => "bodies missing from the world",
            StopReason::LeftTerrain => "left the terrain",
            StopReason::HopsDone => "hops done",
            StopReason::DistanceReached => "distance reached",
            StopReason::Stuck => "stuck",
            StopReason::Toppled => "toppled",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for StopReason {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// What a run reports.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    pub scene: String,
    pub law: String,
    pub complete: bool,
    pub stop_reason: StopReason,
    /// Body centre of mass: highest height minus height at t = 0, m.
    pub max_body_rise_m: f64,
    pub apex_time_s: Option<f64>,
    /// When the spring locked at natural length (or, without a spring, left the sand), s.
    pub release_time_s: Option<f64>,
    /// Deepest the stepper's lowest point went below the surface, m.
    pub max_sinkage_m: f64,
    /// Horizontal distance of the body's centre of mass at the apex (or end) from its start, m.
    pub horizontal_displacement_m: f64,
    /// Its components along world x and y, m.
    pub horizontal_displacement_xy_m: [f64; 2],
    /// Angle of the body's axis from the vertical at the apex (or end), deg.
    pub body_tilt_at_apex_deg: f64,
    /// The body's axis (its +z) in the world at the apex (or end).
    pub body_axis_at_apex: [f64; 3],
    pub energy: EnergyBooks,
    /// Prescribed motion only: mean sand force on the stepper over the averaging window, N.
    pub mean_sand_force_n: Option<[f64; 3]>,
    /// Prescribed motion only: mean force against the motion, N.
    pub mean_drag_force_n: Option<f64>,
    pub end_time_s: f64,
    pub steps: u64,
    pub notes: Vec<String>,
    /// With `output.foot_loads`: highest compressive pressure on a facet, Pa.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_pressure_pa: Option<f64>,
    /// With `output.foot_loads`: largest mount force magnitude, N.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_mount_force_n: Option<f64>,
    /// With `output.foot_loads`: largest mount moment magnitude (about the mount), N m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_mount_moment_n_m: Option<f64>,
    /// Hop after hop only (`[traverse]`): the hops and what they add up to.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub traverse: Option<TraverseSummary>,
    /// With `hopper.settle_before_fire` ([`super::hold`]): the hold before firing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settle_hold: Option<SettleHold>,
}

/// The hold before firing (`hopper.settle_before_fire`).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct SettleHold {
    /// When the spring was released, s (the rise is counted from the state then).
    pub released_s: f64,
    /// Whether the hopper came to rest (false: released at `hopper.settle_max_s`).
    pub at_rest: bool,
    /// Depth of the stepper's lowest point below the local surface at the release, m.
    pub depth_m: f64,
}

/// What a traverse reports (keys of `summary.json` beside the single hop's).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TraverseSummary {
    /// Per hop (see [`super::traverse`]).
    pub hops: Vec<HopRecord>,
    /// Horizontal distance of the body's centre of mass from its start at the end, m.
    pub total_distance_m: f64,
    /// Energy put in over `m g total_distance_m` (m: body and stepper); none without travel.
    pub cost_of_transport: Option<f64>,
    /// A hop came to rest without leaving the sand.
    pub stuck: bool,
}

impl Summary {
    /// The summary of a run that could not start.
    pub fn failed(scene: &str, law: &str, notes: &[String], why: StopReason) -> Summary {
        Summary {
            scene: scene.into(),
            law: law.into(),
            complete: false,
            stop_reason: why,
            max_body_rise_m: 0.0,
            apex_time_s: None,
            release_time_s: None,
            max_sinkage_m: 0.0,
            horizontal_displacement_m: 0.0,
            horizontal_displacement_xy_m: [0.0; 2],
            body_tilt_at_apex_deg: 0.0,
            body_axis_at_apex: [0.0, 0.0, 1.0],
            energy: EnergyBooks::default(),
            mean_sand_force_n: None,
            mean_drag_force_n: None,
            end_time_s: 0.0,
            steps: 0,
            notes: notes.to_vec(),
            peak_pressure_pa: None,
            peak_mount_force_n: None,
            peak_mount_moment_n_m: None,
            traverse: None,
            settle_hold: None,
        }
    }
}

/// Identity of the run for its summary.
#[derive(Debug, Clone, Copy)]
pub struct RunLabel<'a> {
    pub scene: &'a str,
    pub law: &'a str,
    pub notes: &'a [String],
}

/// Summarise a finished run.
pub fn summarize(
    label: &RunLabel<'_>,
    w: &SimWorld,
    tracker: &Tracker,
    books: &EnergyBooks,
    stop: (StopReason, bool),
    end: (f64, u64),
) -> Summary {
    let start = tracker.start_com_m;
    let (apex_t, apex_com, apex_axis) = match tracker.apex {
        Some(a) => (Some(a.t_s), a.com_m, a.axis),
        None => {
            let tb = w.phys.bodies.get(w.bodies[tracker.tracked].handle);
            (
                None,
                tb.map(com_of).unwrap_or(start),
                tb.map(|r| *r.rotation() * DVec3::Z).unwrap_or(DVec3::Z),
            )
        }
    };
    let dx = apex_com.x - start.x;
    let dy = apex_com.y - start.y;
    let (mean_force, mean_drag) = match (&w.inputs.motion, tracker.drag_time_s > 0.0) {
        (Some(m), true) => {
            let f = tracker.drag_impulse_n_s.map(|s| s / tracker.drag_time_s);
            let v = v3(m.velocity_m_per_s);
            let d = if v.length() > 0.0 {
                -v3(f).dot(v.normalize())
            } else {
                0.0
            };
            (Some(f), Some(d))
        }
        _ => (None, None),
    };
    let mut notes = label.notes.to_vec();
    if let Some(m) = &w.inputs.motion
        && tracker.drag_time_s <= 0.0
    {
        notes.push(format!(
            "no mean sand force: no step fell in the averaging window [motion.average_from_s = {} s, end]; the run ended at t = {:.6} s",
            m.average_from_s, end.0
        ));
    }
    Summary {
        scene: label.scene.to_string(),
        law: label.law.to_string(),
        complete: stop.1,
        stop_reason: stop.0,
        max_body_rise_m: tracker.max_rise_m,
        apex_time_s: apex_t,
        release_time_s: tracker.release_time_s,
        max_sinkage_m: tracker.max_sinkage_m,
        horizontal_displacement_m: (dx * dx + dy * dy).sqrt(),
        horizontal_displacement_xy_m: [dx, dy],
        body_tilt_at_apex_deg: apex_axis.z.clamp(-1.0, 1.0).acos().to_degrees(),
        body_axis_at_apex: a3(apex_axis),
        energy: *books,
        mean_sand_force_n: mean_force,
        mean_drag_force_n: mean_drag,
        end_time_s: end.0,
        steps: end.1,
        notes,
        peak_pressure_pa: None,
        peak_mount_force_n: None,
        peak_mount_moment_n_m: None,
        traverse: None,
        settle_hold: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The typed stop reason serialises to the same text the string field held.
    #[test]
    fn stop_reasons_serialise_to_their_text() {
        for (r, t) in [
            (StopReason::TimeLimit, "t_max_s reached"),
            (StopReason::Apex, "apex"),
            (StopReason::Landing, "landing"),
            (StopReason::Settled, "settled"),
            (StopReason::NumericalError, "numerical error"),
            (StopReason::BodiesMissing, "bodies missing from the world"),
            (StopReason::HopsDone, "hops done"),
            (StopReason::DistanceReached, "distance reached"),
            (StopReason::Stuck, "stuck"),
            (StopReason::Toppled, "toppled"),
        ] {
            assert_eq!(serde_json::to_string(&r).expect("json"), format!("\"{t}\""));
            assert_eq!(r.to_string(), t);
        }
    }
}
