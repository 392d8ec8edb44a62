//! The roll estimators of `leanest-core` over a canonical log: column
//! checks, the gyro calibration window, the streaming runner, and the
//! warping-function fit from steady circles.
//!
//! * [`ImuMethod`] names every estimator and says which columns it needs.
//! * [`ImuColumns`] finds those columns in a header and builds one
//!   [`ImuSample`](leanest_core::roll::ImuSample) per row with the real `dt`.
//! * [`Pipeline`] is the streaming core: calibration (a given window, else
//!   the standstills found, else the detected opening straight, else
//!   on-line learning), then one `update` per sample. Memory is
//!   bounded by the calibration window, never by the log's length.
//! * [`run_stream`] drives a [`Pipeline`] from a
//!   [`LogReader`](leanest_io::log::LogReader) into a
//!   [`LogWriter`](leanest_io::log::LogWriter).
//! * [`warping_fit`] fits `W(phi_tilde)` from a steady-circle log.

mod calibration;
mod channels;
mod error;
mod method;
mod pipeline;
mod runner;
mod standstill;
pub mod warping_fit;

pub use calibration::{
    CalibrationSource, CalibrationWindow, StraightDetector, WindowReport, DEFAULT_SEARCH_S,
};
pub use channels::ImuColumns;
pub use error::ImuError;
pub use method::{
    EstimatorOptions, ImuMethod, DEFAULT_GRADE_TIME, DEFAULT_RATIO_SHARE_STD,
    DEFAULT_ROLL_SHARE_STD, MAX_RATIO_SHARE_STD, MAX_ROLL_SHARE_STD, UNCALIBRATED_BIAS_STD,
};
pub use pipeline::{output_row, Pipeline, OUTPUT_COLUMNS};
pub use runner::{run_stream, RunSummary};
pub use standstill::{StandstillConfig, StandstillDetector, StandstillWindow};
