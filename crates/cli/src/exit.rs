//! Exit codes and error printing, in one place.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | an unexpected failure (I/O, internal) |
//! | 2 | bad input: a flag, a scene, a mesh, a parameter (also clap's usage errors) |
//! | 3 | the run went numerically wrong (non-finite state, energy growth, body out of range); partial outputs are written and marked incomplete |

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

/// Print the error once and map it to the exit code.
pub fn finish(result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", message(&e));
            let code = if e.chain().any(|c| c.is::<NumericalError>()) {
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

/// Library errors that are the user's input are classified here.
fn is_input(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<sandhopper_rft::RftError>()
            || c.is::<sandhopper_paper::ParamError>()
            || c.is::<sandhopper_scene::SceneError>()
            || c.downcast_ref::<sandhopper_sim::SimError>()
                .is_some_and(|s| s.is_input())
    })
}
