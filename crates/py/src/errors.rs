//! Errors as Python exceptions, with the command line's messages.
//!
//! | Rust error | Python exception | the command line's exit code |
//! |---|---|---|
//! | bad input: a scene, a key, a value, a mesh, an argument | `ValueError` | 2 |
//! | a run that went numerically wrong | `sandhopper.NumericalError` (a `RuntimeError`) | 3 |
//! | anything else (I/O, a thread pool) | `RuntimeError` | 1 |
//!
//! The message is the error and its causes on one line, each cause once, as the command line
//! prints it after `error: ` (`crates/cli/src/exit.rs`), with its flags named by the keywords
//! of the Python call ([`python_words`]: `--set` is `set`, `--vary` `vary`, `--fit` `fit`).

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};

create_exception!(
    _native,
    NumericalError,
    PyRuntimeError,
    "A run that went numerically wrong (the command line's exit code 3); the partial result \
     is in the exception's `result` attribute when there is one."
);

/// The error and its causes on one line, each cause once (the command line's `message`).
pub fn message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut out = String::new();
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(c) = cause {
        let text = c.to_string();
        if !text.is_empty() && !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
        cause = c.source();
    }
    out
}

/// The command line's flags in a message as the keywords of the Python calls that take the
/// same thing (`--set` -> `set`, `--max-evals` -> `max_evals`); other text is kept.
pub fn python_words(msg: &str) -> String {
    const WORDS: &[(&str, &str)] = &[
        ("set", "set"),
        ("vary", "vary"),
        ("fit", "fit"),
        ("data", "data"),
        ("match", "match"),
        ("measure", "measure"),
        ("sd", "sd"),
        ("unweighted", "unweighted"),
        ("exclude", "exclude"),
        ("engine", "engine"),
        ("max-evals", "max_evals"),
        ("no-loo", "loo=False"),
        ("jobs", "jobs"),
        ("rrd", "rrd"),
    ];
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg;
    while let Some(i) = rest.find("--") {
        let before = &rest[..i];
        let after = &rest[i + 2..];
        let word_len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(after.len());
        let word = &after[..word_len];
        let at_start = before
            .chars()
            .next_back()
            .is_none_or(|c| !(c.is_alphanumeric() || c == '-'));
        out.push_str(before);
        match WORDS.iter().find(|(flag, _)| *flag == word) {
            Some((_, kw)) if at_start => out.push_str(kw),
            _ => {
                out.push_str("--");
                out.push_str(word);
            }
        }
        rest = &after[word_len..];
    }
    out.push_str(rest);
    out
}

/// Bad input: `ValueError`, in the Python call's words.
pub fn input(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(python_words(&msg.into()))
}

/// An error of the simulation crate as its exception.
pub fn sim(e: &sandhopper_sim::SimError) -> PyErr {
    if let sandhopper_sim::SimError::Interrupted { .. } = e {
        PyKeyboardInterrupt::new_err(message(e))
    } else if e.is_input() {
        input(message(e))
    } else if e.is_numerical() {
        NumericalError::new_err(message(e))
    } else {
        PyRuntimeError::new_err(message(e))
    }
}

/// A scene error (always the user's input).
pub fn scene(e: &sandhopper_scene::SceneError) -> PyErr {
    input(message(e))
}

/// An error of the sweep crate as its exception.
pub fn sweep(e: &sandhopper_sweep::SweepError) -> PyErr {
    if e.is_input() {
        input(e.to_string())
    } else if e.is_numerical() {
        NumericalError::new_err(python_words(&e.to_string()))
    } else {
        PyRuntimeError::new_err(message(e))
    }
}

/// An error of the fit crate as its exception.
pub fn fit(e: &sandhopper_fit::FitError) -> PyErr {
    if e.is_input() {
        input(e.to_string())
    } else if e.is_numerical() {
        NumericalError::new_err(python_words(&e.to_string()))
    } else {
        PyRuntimeError::new_err(message(e))
    }
}

/// Anything else: `RuntimeError`.
pub fn other(e: &(dyn std::error::Error + 'static)) -> PyErr {
    PyRuntimeError::new_err(message(e))
}
