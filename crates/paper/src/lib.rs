//! # sandhopper-paper: the seed paper's reduced vertical hopper
//!
//! Sakamoto, Otsuki, Kubota & Morino, *RFT-based analysis of mobility performance of hopping
//! rover on soft soil for planetary exploration*: a body `Mb` and a flat stepper `mj` joined by
//! a pre-compressed spring `ks` and a damper `cs`, the stepper resting in sand whose force comes
//! from Resistive Force Theory (paper Eqs. 1–11). This crate
//!
//! * [`params`]: the paper's parameters (Table 1) and [`experiment`]: its measurements
//!   (Table 2), both parsed from the CSV files shipped in `scenes/data/`;
//! * [`sand`]: the lumped sand force, Eq. 5 read literally ([`SandLaw::Paper`]) and a resistive
//!   reading ([`SandLaw::Resistive`]);
//! * [`model`]: the hopper as a hybrid automaton (spring phase, lock, stick and slip),
//!   [`simulate`], returning the [`result`] types with energy books;
//! * [`dopri5`]: the Dormand–Prince 5(4) integrator with dense output and event location it
//!   runs on.
//!
//! ## Conventions
//!
//! | quantity | convention | unit |
//! |---|---|---|
//! | vertical axis | `+z` up, sand surface at `z = 0`, sand below | m |
//! | stepper height `zj` | its lowest point; depth `s = max(0, -zj)` | m |
//! | spring deflection | `zb - zj`, zero at natural length, negative compressed | m |
//! | sand force | on the stepper, `+` up | N |
//! | slope `phi` | the paper's: 90 deg = horizontal plate, attack angle `beta = 90 deg - phi` | deg |
//! | `zeta` | RFT scaling factor, N/cm^3 per unit of the generic `alpha` | - |
//!
//! ```
//! use sandhopper_paper::{simulate, HopperParams, SandLaw, SolverOptions};
//! let r = simulate(&HopperParams::table1(), SandLaw::Paper, &SolverOptions::default())?;
//! assert!(r.max_body_rise_m > 0.3 && r.max_body_rise_m < 0.7);
//! # Ok::<(), sandhopper_paper::SimError>(())
//! ```

mod brent;
pub mod dopri5;
pub mod experiment;
pub mod model;
pub mod params;
pub mod result;
pub mod sand;

pub use experiment::{Measurement, experiment_table2, parse_table2_csv};
pub use model::{
    EndReason, EnergyBooks, HistoryRow, HopResult, LockInfo, RunStats, SimError, SolverOptions,
    simulate,
};
pub use params::{HopperParams, ParamError, ParamKey};
pub use sand::{Branch, SandContact, SandLaw};
