//! Python bindings of `leanest` (the `leanest._leanest` extension module).
//!
//! The Rust side takes and gives plain columns (`dict[str, numpy.ndarray]`
//! in, `(names, arrays, attrs)` out); the Python package `leanest` wraps
//! them into pandas DataFrames, so this crate does not depend on pandas.
//!
//! Every entry point runs its Rust body under `errors::guard`: an error becomes
//! `leanest.LeanestError` (a `ValueError`) with the message chain the CLI
//! prints, and a panic becomes one too (never pyo3's `PanicException`,
//! which is a `BaseException` that an `except Exception` does not catch).
#![warn(missing_docs)]

use pyo3::prelude::*;

mod bench;
mod car;
mod columns;
mod errors;
mod gps;
mod imu;
mod imu_batch;
mod imu_stream;
mod io;

pub use errors::LeanestError;

/// The extension module: its classes, functions and the error type.
#[pymodule]
fn _leanest(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("LeanestError", m.py().get_type::<LeanestError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<imu::ImuRoll>()?;
    m.add_class::<imu::RollEstimate>()?;
    m.add_class::<car::CarObserver>()?;
    m.add_class::<gps::Ride>()?;
    m.add_function(wrap_pyfunction!(imu_batch::estimate_imu, m)?)?;
    m.add_function(wrap_pyfunction!(car::estimate_car, m)?)?;
    m.add_function(wrap_pyfunction!(gps::estimate_gps, m)?)?;
    m.add_function(wrap_pyfunction!(gps::read_ride, m)?)?;
    m.add_function(wrap_pyfunction!(gps::read_ride_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(io::read_log, m)?)?;
    m.add_function(wrap_pyfunction!(io::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(io::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(io::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_update_ns, m)?)?;
    Ok(())
}
