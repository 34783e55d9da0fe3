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
//! | `lock.rs` | the spring lock on any prismatic joint (`lock_at_rest`): the inelastic exchange between its two sides, each the bodies welded to the joint's body |
//! | `rearm.rs` | the re-arm drive on any prismatic joint with a lock (`[[rearm]]`): after a lock, a servo drives the joint back to its start, lets go, and the spring fires again |
//! | `place.rs` | placing a body (and the bodies jointed to it) by its `sinkage_m` |
//! | `hopper.rs` | the hopper mechanism (a `prismatic` joint with `lock_at_rest`): the hopper's world, named by the general scene |
//! | `hop_run.rs` | the hopper mechanism run through the hopper's stages ([`crate::run::Run`]), reported as a general run plus `hop` |
//! | `run.rs` | the run's stages: step, prescribe, forces, rapier, books, track, sample |
//! | `runs.rs` | a run to the stop rule: `run_general`, `run_general_built` (a hopper mechanism through `hop_run.rs`) |
//! | `access.rs` | a run read and steered between steps: body poses and velocities, per-facet sand loads, joint frames and reactions, drive targets |
//! | `watch.rs` | the run to its stop rule with a watcher called at the history's instants (a viewer) |
//! | `locomotion.rs` | the walking summary of `[locomotion]`: distance, mean speed, cost of transport, foot sinkage |
//! | `report.rs` | the summary (`bodies`, `joints`, the energy books), the history rows, `history.csv` and `summary.json` |

pub mod access;
pub mod build;
pub mod files;
pub mod hop_run;
pub mod hopper;
pub mod lock;
pub mod locomotion;
pub mod place;
pub mod rearm;
pub mod report;
pub mod run;
pub mod runs;
pub mod state;
pub mod watch;
pub mod wheel;

pub use access::DriveError;
pub use build::GeneralWorld;
pub use hopper::build_general;
pub use report::{GeneralBooks, GeneralResult, GeneralSummary, write_general};
pub use run::{GeneralOptions, GeneralRun};
pub use runs::{run_general, run_general_built};
pub use watch::run_general_watched;
pub use wheel::{WheelSummary, build_wheel, run_wheel, run_wheel_recorded};
