#![doc = include_str!("../../../README.md")]
#![warn(missing_docs)]

/// The no_std core: kinematics, geodesy and the streaming estimators (one
/// `update(sample)` per sample) for embedded use.
pub use leanest_core as core;
/// Scoring, reports, benchmarks and the GPS-against-IMU reference.
pub use leanest_eval as eval;
/// The canonical log (CSV, Parquet), presets and ride-file readers.
pub use leanest_io as io;
/// The simulator with virtual sensors and ground truth.
pub use leanest_sim as sim;
/// GPS rides, clothoid fits and the bike-rider optimal-control tracker.
pub use leanest_track as track;

pub use leanest_pipeline::{car, gps, imu};

/// What most programs need, in one `use leanest::prelude::*;`.
pub mod prelude {
    pub use crate::car::{CarEstimate, CarMethod, CarOptions};
    pub use crate::eval::evaluate::{evaluate, EvalOptions, Evaluation, Metrics};
    pub use crate::gps::{Estimate as GpsEstimate, GpsMethod, GpsOptions};
    pub use crate::imu::{CalibrationWindow, ImuEstimate, ImuMethod, ImuOptions};
    pub use crate::io::log::{ColumnMapping, Log};
    pub use crate::io::ride::{read_ride, Ride};
}

// The module paths of the crate before the split (`leanest::log`,
// `leanest::imu_pipeline`, ...), so code written against them still builds.
#[doc(hidden)]
pub use leanest_eval::{bench, evaluate, gps_reference, report};
#[doc(hidden)]
pub use leanest_io::{log, preset};
#[doc(hidden)]
pub use leanest_pipeline::{imu_pipeline, virtual_torque};
