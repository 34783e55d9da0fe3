//! # sandhopper-optimize: design a foot
//!
//! `sandhopper optimize`: a derivative-free search over any numeric scene keys
//! (`--param stepper.width_m=0.04:0.12`) for the best value of one or two metrics of the sweep
//! crate's [`sandhopper_sweep::Metrics`] (any of them, declared once there), under constraints
//! on metrics (`--constraint max_sinkage_m<=0.02`), deterministic for a seed and resumable.
//! `sandhopper compare`: several stepper files on the same hopper, sand and Table 2 angles.
//!
//! | module | what |
//! |---|---|
//! | [`spec`] | `--objective`, `--constraint`; constraints impossible by a metric's definition |
//! | [`problem`] | [`Problem`]: every flag checked, the scene loaded at each key's bounds; unit coordinates to key values |
//! | [`merit`] | the feasibility rule, the Chebyshev scalarisation, the Pareto front |
//! | [`search`] | argmin's particle swarm (global, one batch per generation) and Nelder-Mead (polish): which and why |
//! | [`journal`] | `optimize.json`, `evaluations.jsonl`: resume |
//! | [`run`] | [`optimize`]: batches through `sandhopper_sweep::evaluate`, the [`Report`], the files of `--out` |
//! | [`compare`] | stepper files at the Table 2 angles, the table, the figure |
//!
//! Deterministic: the cases come back in order for any number of threads, the swarm's
//! generator is seeded, and everything else runs on the calling thread, so a search gives the
//! same bits on one thread or many (tested through the binary).

pub mod error;
pub mod merit;
pub mod search;
pub mod spec;

pub use error::OptimizeError;
pub mod journal;
pub mod problem;
pub mod run;
pub use problem::{Problem, ProblemSpec};
pub use run::{OptimizeOptions, Progress, Report, optimize};
pub mod compare;
pub use compare::{Comparison, compare};
