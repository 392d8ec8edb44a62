//! Scoring a GPS roll estimate against the IMU roll of the same ride (the
//! phone validation path, docs/methods.md section 2, issue 4 item 8).
//!
//! When a canonical log carries both GNSS (`lat`, `lon`, `gnss_speed`,
//! `course`) and IMU columns (`gyro_x`, `gyro_z`, wheel `speed` or
//! `gnss_speed`):
//!
//! 1. [`imu_roll`]: the reference roll by Boniolo's blend
//!    ([`leanest_pipeline::imu_pipeline`]), or the speed-based HF/LF split on
//!    `gnss_speed` when the log has no wheel speed, and the world yaw rate.
//! 2. [`estimate_latency`]: the GNSS latency from the cross-correlation of
//!    the course changes between fixes with the gyro heading changes,
//!    refined to a fraction of an IMU sample; refused when the peak is weak.
//! 3. [`shifted_ride`]: every fix moved to the instant it describes.
//! 4. [`validate`]: the GPS estimator on those fixes, scored ([`RollScore`])
//!    against the IMU roll, and against the truth `roll_ref` of a simulated
//!    log.
//! 5. [`estimate_lean_lead`]: how far the rider's lean runs ahead of the
//!    steady balance, for `estimate gps --lean-lead` on GPS-only rides.

mod error;
mod imu_roll;
mod latency;
mod lean_lead;
mod score;
mod series;
mod validate;

pub use error::{LatencyOptionError, ReferenceError};
pub use imu_roll::{imu_roll, ImuRoll, SpeedSource};
pub use latency::{estimate_latency, LatencyConfig, LatencyEstimate};
pub use lean_lead::{estimate_lean_lead, LeanLead, LeanLeadConfig};
pub use score::RollScore;
pub use series::{parabola_vertex, pearson};
pub use validate::{
    prepare, shifted_ride, validate, Fixes, Prepared, ReferenceOptions, Validation,
    ValidationReport, GNSS_COLUMNS,
};
