//! One hop of a traverse as reported (`summary.json`'s `hops`, the recorder's landing spots):
//! a value type of its own, so the summary and the traverse that fills it both point down to it.
//! Signs: `+z` up; distances horizontal, from launch to landing.

use serde::Serialize;

/// One hop of a traverse (see `super::traverse`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HopRecord {
    pub rise_m: f64,
    pub distance_m: f64,
    pub max_sinkage_m: f64,
    pub flight_time_s: f64,
    pub energy_in_j: f64,
    /// The body's centre of mass at launch and at touchdown, m (world).
    pub launch_m: [f64; 3],
    pub landing_m: [f64; 3],
    /// The stepper's centre of mass at touchdown, on the surface below it, m (the footprint).
    pub landing_spot_m: [f64; 3],
    pub launch_time_s: f64,
    pub landing_time_s: Option<f64>,
    /// With `terrain.footprints`: the depth of the crater the hop left, below the surface it
    /// started from, m (`super::crater`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crater_depth_m: Option<f64>,
}
