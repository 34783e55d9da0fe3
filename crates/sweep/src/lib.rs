//! Parameter sweeps: many cases of one scene, each with a few values changed, evaluated in
//! parallel by an engine (the 3-D sandbox or the paper's reduced model), resumable, shardable.
//!
//! A sweep is a scene, a list of `--set key=value` overrides applied to every case, and one or
//! more varied keys (`--vary key=LIST_OR_RANGE`, see [`value`]); the cases are the cartesian
//! product of the varied values, the first varied key slowest ([`plan`]).
//!
//! | module | what |
//! |---|---|
//! | [`value`] | the values of a `--vary` spec: ranges `20:90:5` and lists `1,2,4` |
//! | [`plan`] | [`Vary`], [`SweepPlan`] (case numbering, overrides, validation of every case), [`Manifest`] |
//! | [`shard`] | `--shard I/N` |
//! | [`digest`] | what a scene is as content (its values and the files it names), keying the journals |
//! | [`estimate`] | what a sweep will cost, told before it starts; when it waits for `--yes` |
//! | [`engine`] | [`Engine`]: what evaluates a case; [`evaluate`] many cases in case order; the scene-to-reduced-model bridge [`params_of_scene`] |
//! | [`execute`] | parallel execution on a local rayon pool; [`workers`]: never more threads than cores or cases |
//! | [`metrics`] | [`Metrics`] (the result columns, declared once), [`CaseRow`], [`Failure`] |
//! | [`journal`] | `sweep.json` and `cases.jsonl` (append + fsync per case, resume) |
//! | [`results`] | `results.csv` and `results.json` |
//! | [`run`] | [`Sweep`]: a sweep in its directory (prepare, resume, run) |
//! | [`merge`] | joining shard directories |
//! | [`plot`] | the series of a sweep plot |
//! | [`paper`] | the paper's Table 2 angles through both engines |
//! | [`param`] | `KEY=LO:HI` (a searched key and its bounds) and a numeric key's value in a scene |
//!
//! **Outputs**, in the output directory:
//!
//! | file | what |
//! |---|---|
//! | `sweep.json` | the [`Manifest`]: scene path, the scene's digest (its values and the files it names: [`digest`]), varies (with their values), sets, shard |
//! | `cases.jsonl` | one line per finished case, appended and synced as each case finishes, in completion order; numbers are stored as text (Rust's shortest round-trip form) so that they read back bit for bit |
//! | `results.csv` | `case`, the varied keys, then [`Metrics::names`]; in case order whatever the thread count |
//! | `results.json` | the same rows as JSON, with the scene, varies and sets |
//!
//! Without `--out` the directory is [`SweepPlan::default_out_dir`], `sweep-<scene>-<hash>`: the
//! hash is of what makes the sweep what it is (scene content, varies, sets, engine), so another
//! sweep of the scene gets another directory.
//!
//! `results.csv` and `results.json` are written atomically once every case is done: a
//! directory without them holds an unfinished sweep (killed, interrupted), whose
//! `cases.jsonl` says how far it got. Resumed with `resume`, it reads `cases.jsonl` (dropping
//! a truncated last line), checks that the scene's content, varies, sets, shard and engine are
//! the sweep's (the scene's path may be spelt otherwise), skips the finished cases and runs the
//! rest; the result files are then byte-identical to those of an uninterrupted sweep, since
//! every number is printed with Rust's shortest round-trip `{}` format and runs are
//! deterministic.
//!
//! **Shards** ([`Shard`] `I/N`) run the cases `i` with `i % N == I`; [`merge()`] joins the shard
//! directories of one sweep into the files the unsharded sweep would have written.

use sandhopper_sim::cells;
pub mod digest;
pub mod engine;
pub mod engine_kind;
pub mod error;
pub mod estimate;
pub mod execute;
pub mod journal;
mod json_layout;
pub mod merge;
pub mod metrics;
pub mod paper;
pub mod param;
pub mod plan;
pub mod plot;
pub mod results;
pub mod run;
pub mod shard;
pub mod value;

pub use cells::Cell;
pub use engine::{
    Engine, Outcome, evaluate, evaluate_plan, evaluate_scene, params_of_scene, reduced_law,
};
pub use error::{CaseError, SweepError};
pub use estimate::{CONFIRM_CASES, CONFIRM_WALL_S, SweepEstimate};
pub use execute::{cores, workers};
pub use journal::{CASES_FILE, CasesFile, MANIFEST_FILE, read_cases};
pub use merge::merge;
pub use metrics::{CaseRow, Failure, FailureKind, Metrics, RunKind, Shown, Value};
pub use paper::{Table2, Table2Case, table2};
pub use param::{ParamRange, numeric_value, parse_param_range};
pub use plan::{
    LoadedCases, MANIFEST_FORMAT, MAX_CASES, Manifest, PreparedCase, SweepPlan, Vary, check_key,
    parse_vary,
};
pub use plot::{Series, plot_series};
pub use results::{RESULTS_CSV, RESULTS_JSON, results_csv, results_json};
pub use run::{Progress, RecorderFactory, Sweep, SweepOptions, SweepOutcome};
pub use shard::Shard;
pub use value::{expand_values, parse_range};
