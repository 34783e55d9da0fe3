//! The general world: any number of bodies, joints and drives (a scene with `[[body]]`,
//! `sandhopper_scene::scene::assembly`), the sand acting on every body with `sand = true`
//! through the same coupling as the hopper's stepper, each body with its own implicit
//! resistance joint.
//!
//! | file | what |
//! |---|---|
//! | `build.rs` | the rapier world: bodies (meshes, mass properties, poses), joints (locked axes, spring-damper motors, limits), drives (motor joints; torque drives applied by the run), sand joints |
//! | `files.rs` | a drive's `target_file` and a kinematic body's `trajectory_file`: read, checked, interpolated |
//! | `state.rs` | joint positions and velocities, kinetic and gravitational energy, angular momentum, depths |
//! | `run.rs` | the run's stages: step, prescribe, forces, rapier, books, track, sample |
//! | `locomotion.rs` | the walking summary of `[locomotion]`: distance, mean speed, cost of transport, foot sinkage |
//! | `report.rs` | the summary (`bodies`, `joints`, the energy books), the history rows, `history.csv` and `summary.json` |

pub mod build;
pub mod files;
pub mod locomotion;
pub mod report;
pub mod run;
pub mod state;

pub use build::{GeneralWorld, build_general};
pub use report::{GeneralBooks, GeneralResult, GeneralSummary, write_general};
pub use run::{GeneralOptions, GeneralRun, run_general, run_general_built};
