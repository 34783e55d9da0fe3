//! `sandhopper`: the command line. Thin: parse arguments, call the libraries, print.

mod cmd_alpha;
mod cmd_check;
mod cmd_check_general;
mod cmd_compare;
mod cmd_fit;
mod cmd_mesh;
mod cmd_optimize;
mod cmd_paper;
mod cmd_run;
mod cmd_run_general;
mod cmd_run_wheel;
mod cmd_sweep;
mod cmd_validate;
mod exit;
mod hop_progress;
mod run_progress;
mod viz_args;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Sandhopper: robots that push, hop and drag through sand, with Resistive Force Theory.
#[derive(Debug, Parser)]
#[command(name = "sandhopper", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// RFT stress per unit depth alpha(beta, gamma) of a coefficient set, or its maps.
    Alpha(cmd_alpha::AlphaArgs),
    /// The seed paper's reduced hopper model at the Table 2 angles, beside the experiment.
    Paper(cmd_paper::PaperArgs),
    /// Run a 3-D scene (rapier bodies, per-facet RFT) to its stop condition.
    Run(cmd_run::RunArgs),
    /// Validate a scene and its meshes without running it.
    Check(cmd_check::CheckArgs),
    /// Write a scene's stepper as a closed mesh file (.obj or .stl, full precision).
    Mesh(cmd_mesh::MeshArgs),
    /// Run a scene over a grid of parameter values (in parallel, resumable, shardable).
    Sweep(cmd_sweep::SweepArgs),
    /// Join the shard directories of one sweep into one results.csv/json.
    SweepMerge(cmd_sweep::SweepMergeArgs),
    /// Fit scene keys to measurements (default: the seed paper's Table 2 hop heights).
    Fit(cmd_fit::FitArgs),
    /// Search scene keys for the best value of one or two metrics (particle swarm, then
    /// Nelder-Mead; constraints; Pareto front; resumable).
    Optimize(cmd_optimize::OptimizeArgs),
    /// Run several steppers on the same hopper and sand at the Table 2 angles.
    Compare(cmd_compare::CompareArgs),
    /// Run the validation cases against measured sand experiments and write their report.
    Validate(cmd_validate::ValidateArgs),
}

fn main() -> ExitCode {
    exit::quiet_on_closed_pipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Alpha(a) => cmd_alpha::run(&a),
        Command::Paper(a) => cmd_paper::run(&a),
        // A general scene (`[[body]]`, `[[joint]]`, `[[drive]]`) has its own run.
        Command::Run(a) if cmd_run_general::is_general(&a) => cmd_run_general::run(&a),
        Command::Run(a) if cmd_run_wheel::is_wheel(&a) => cmd_run_wheel::run(&a),
        Command::Run(a) => cmd_run::run(&a),
        Command::Check(a) if cmd_check_general::is_general(&a) => cmd_check_general::run(&a),
        Command::Check(a) => cmd_check::run(&a),
        Command::Mesh(a) => cmd_mesh::run(&a),
        Command::Sweep(a) => cmd_sweep::run(&a),
        Command::SweepMerge(a) => cmd_sweep::merge(&a),
        Command::Fit(a) => cmd_fit::run(&a),
        Command::Optimize(a) => cmd_optimize::run(&a),
        Command::Compare(a) => cmd_compare::run(&a),
        Command::Validate(a) => cmd_validate::run(&a),
    };
    exit::finish(result)
}
