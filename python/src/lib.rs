//! `interlock._native`: the Rust crates as a Python extension module (PyO3, abi3).
//!
//! Nothing is computed here: each function converts its arguments, calls the crate that does
//! the work (the same calls the CLI makes), and converts the result, records as JSON text that
//! the pure-Python layer (`python/interlock/__init__.py`) turns into objects. Long runs release
//! the GIL and run on a worker thread while the calling thread relays progress to a Python
//! callback and watches for Ctrl-C (`run::supervised`).
//!
//! Errors: [`InputError`] (a `ValueError`) for bad input, the CLI's exit 2; [`TaskError`] (a
//! `RuntimeError`) when the task fails, the CLI's exit 1; `OSError` when a file cannot be read or
//! written.

mod files;
mod puzzle;
mod run;

use pyo3::prelude::*;

pyo3::create_exception!(
    _native,
    InputError,
    pyo3::exceptions::PyValueError,
    "Bad input: a malformed file, an option out of range, a grid or puzzle the tools cannot take."
);
pyo3::create_exception!(
    _native,
    TaskError,
    pyo3::exceptions::PyRuntimeError,
    "The task failed: a graph over its budget, a time limit, a check that fails."
);

/// A bad-input error with `message`.
pub(crate) fn input_error(message: impl std::fmt::Display) -> PyErr {
    InputError::new_err(message.to_string())
}

/// A task failure with `message`.
pub(crate) fn task_error(message: impl std::fmt::Display) -> PyErr {
    TaskError::new_err(message.to_string())
}

/// `time_limit` checked as every front end checks it: seconds above 0 and at most the library's
/// [`interlock_design::MAX_TIME_LIMIT`].
pub(crate) fn seconds(time_limit: f64) -> PyResult<std::time::Duration> {
    let max = interlock_design::MAX_TIME_LIMIT;
    if time_limit.is_finite() && time_limit > 0.0 && time_limit <= max {
        Ok(std::time::Duration::from_secs_f64(time_limit))
    } else {
        Err(input_error(format!("time_limit {time_limit}: give a number of seconds above 0 and at most {max:e}")))
    }
}

/// The deadline `time_limit` seconds from now (`None`: none), or the refusal of a bad limit
/// ([`seconds`]).
pub(crate) fn deadline_in(time_limit: Option<f64>) -> PyResult<Option<std::time::Instant>> {
    time_limit.map(|t| seconds(t).map(|d| std::time::Instant::now() + d)).transpose()
}

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("TaskError", m.py().get_type::<TaskError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<puzzle::Puzzle>()?;
    m.add_function(wrap_pyfunction!(files::read, m)?)?;
    m.add_function(wrap_pyfunction!(files::write, m)?)?;
    m.add_function(wrap_pyfunction!(files::voxelize, m)?)?;
    m.add_function(wrap_pyfunction!(files::export, m)?)?;
    m.add_function(wrap_pyfunction!(run::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(run::design, m)?)?;
    m.add_function(wrap_pyfunction!(run::modify, m)?)?;
    m.add_function(wrap_pyfunction!(run::assemble, m)?)?;
    Ok(())
}
