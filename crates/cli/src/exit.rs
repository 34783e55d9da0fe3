//! Exit codes and error printing, in one place.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | an unexpected failure (I/O, internal) |
//! | 2 | bad input: a flag, a scene, a mesh, a parameter (also clap's usage errors) |
//! | 3 | the run went numerically wrong (non-finite state, energy growth, body out of range); partial outputs are written and marked incomplete |
//!
//! A closed standard output or error (`sandhopper paper | head -1`) ends the program at once,
//! quietly and with code 0, as a reader that has seen enough is no failure: see
//! [`quiet_on_closed_pipe`]. Files already written stay whole (they are written atomically).

use std::process::ExitCode;

/// Bad input from the user: exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for InputError {}

/// A run that went numerically wrong: exit code 3.
#[derive(Debug)]
pub struct NumericalError(pub String);

impl std::fmt::Display for NumericalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for NumericalError {}

/// Shorthand: an input error as `anyhow::Error`.
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// `--out DIR` before a command writes into it: a directory or nothing, and holding none of
/// `files` (an earlier output, described as `earlier`) unless `force`. Exit code 2 otherwise,
/// naming the flag, the folder and what is allowed.
pub fn check_out_dir(
    dir: &std::path::Path,
    force: bool,
    files: &[&str],
    earlier: &str,
) -> anyhow::Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(input(format!(
            "--out {}: exists and is not a directory; allowed: a directory (created if missing)",
            dir.display()
        )));
    }
    let found: Vec<&str> = files
        .iter()
        .copied()
        .filter(|f| dir.join(f).exists())
        .collect();
    if !found.is_empty() && !force {
        return Err(input(format!(
            "--out {}: holds {earlier} ({}); pass --force to replace {}, or choose another --out",
            dir.display(),
            found.join(", "),
            if found.len() == 1 { "it" } else { "them" }
        )));
    }
    Ok(())
}

/// A library error that says whether it is the user's input (exit 2) or a run that went
/// numerically wrong (exit 3); everything else exits 1.
pub trait Classified: std::error::Error + Send + Sync + 'static {
    fn input_error(&self) -> bool;
    fn numerical_error(&self) -> bool;
}

macro_rules! classified {
    ($($t:ty),*) => {$(
        impl Classified for $t {
            fn input_error(&self) -> bool {
                self.is_input()
            }
            fn numerical_error(&self) -> bool {
                self.is_numerical()
            }
        }
    )*};
}
classified!(
    sandhopper_sweep::SweepError,
    sandhopper_fit::FitError,
    sandhopper_optimize::OptimizeError
);

/// A library error as `anyhow::Error`, carrying its exit code.
pub fn lift<E: Classified>(e: E) -> anyhow::Error {
    if e.input_error() {
        input(e.to_string())
    } else if e.numerical_error() {
        anyhow::Error::new(NumericalError(e.to_string()))
    } else {
        anyhow::Error::new(e)
    }
}

/// Make a closed stdout or stderr end the program quietly (code 0) for every subcommand.
///
/// `println!` and `eprintln!` panic when the reader of the pipe has gone (Rust ignores
/// `SIGPIPE`, so the write fails with `EPIPE`). The hook recognises std's message for that
/// failure, from any thread, and exits instead of printing a panic; every other panic goes to
/// the default hook.
pub fn quiet_on_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if info.payload_as_str().is_some_and(is_closed_pipe_panic) {
            std::process::exit(0);
        }
        default(info);
    }));
}

/// std's panic message of `print!`/`eprint!` on a pipe whose reader has gone:
/// `failed printing to stdout: Broken pipe (os error 32)` (`EPIPE` is 32 on Linux and macOS).
fn is_closed_pipe_panic(msg: &str) -> bool {
    (msg.starts_with("failed printing to stdout") || msg.starts_with("failed printing to stderr"))
        && (msg.contains("Broken pipe") || msg.contains("os error 32"))
}

/// Whether an error is a write to a closed pipe (a reader that has gone).
fn is_closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Print the error once and map it to the exit code.
pub fn finish(result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_closed_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", message(&e));
            let code = if e.chain().any(|c| c.is::<NumericalError>()) || is_numerical(&e) {
                3
            } else if e.chain().any(|c| c.is::<InputError>()) || is_input(&e) {
                2
            } else {
                1
            };
            ExitCode::from(code)
        }
    }
}

/// The error and its causes on one line, each cause once: library errors often repeat their
/// source in their own message (`{source}` with `#[source]`), which `{:#}` would print twice.
pub fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if text.is_empty() || out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

/// Library errors of a run that went numerically wrong (the reduced model's integrator).
fn is_numerical(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<sandhopper_paper::SimError>()
            .is_some_and(|s| {
                matches!(
                    s,
                    sandhopper_paper::SimError::Integrator(_)
                        | sandhopper_paper::SimError::TooManySwitches { .. }
                        | sandhopper_paper::SimError::Zeno { .. }
                )
            })
    })
}

/// Library errors that are the user's input are classified here.
fn is_input(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<sandhopper_rft::RftError>()
            || c.is::<sandhopper_paper::ParamError>()
            || c.downcast_ref::<sandhopper_paper::SimError>()
                .is_some_and(|s| matches!(s, sandhopper_paper::SimError::Params(_)))
            || c.is::<sandhopper_scene::SceneError>()
            || c.downcast_ref::<sandhopper_sim::SimError>()
                .is_some_and(|s| s.is_input())
    })
}
