//! `LeanestError` and the guard that turns every Rust error and panic
//! into it.

use std::error::Error;
use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::PyErr;

create_exception!(
    leanest,
    LeanestError,
    PyValueError,
    "Bad input or options for a leanest estimator, with the message the CLI prints."
);

/// An error for Python: the message chain of the CLI (`context: cause:
/// cause`), which the CLI prints as `Error: context` and `Caused by:` lines.
pub struct Failure(pub String);

impl<E: Error> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure(chain(&e))
    }
}

/// `e` and its sources, joined by `: ` (a source whose text its parent
/// already holds is not repeated).
pub fn chain(e: &dyn Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let t = s.to_string();
        if !text.contains(&t) {
            text.push_str(": ");
            text.push_str(&t);
        }
        source = s.source();
    }
    text
}

/// A failure with its own message.
pub fn fail<T>(msg: impl Into<String>) -> Result<T, Failure> {
    Err(Failure(msg.into()))
}

/// Add context in front of an error, as the CLI's `with_context` does.
pub trait Context<T> {
    /// `what: the error`.
    fn context(self, what: impl FnOnce() -> String) -> Result<T, Failure>;
}

impl<T, E: Into<Failure>> Context<T> for Result<T, E> {
    fn context(self, what: impl FnOnce() -> String) -> Result<T, Failure> {
        self.map_err(|e| Failure(format!("{}: {}", what(), e.into().0)))
    }
}

/// Run `f`, mapping its failure or a panic to `LeanestError`.
pub fn guard<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, PyErr> {
    protect(f).map_err(|Failure(msg)| LeanestError::new_err(msg))
}

/// Run `f`, a panic becoming a [`Failure`] (also without the GIL).
pub fn protect<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(Failure(format!(
                "internal error in leanest (a bug, please report it with the input): {what}"
            )))
        }
    }
}
