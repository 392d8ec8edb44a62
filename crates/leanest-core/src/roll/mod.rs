//! Roll of a two-wheeler from gyros and wheel speed (Boniolo et al. 2008,
//! docs/methods.md section 1), plus the blended estimator the paper leaves open.
//!
//! * [`hf`]: HF roll, the leaky integral of the HF roll rate.
//! * [`speed_lf`], [`warping`], [`tyre`]: speed-based LF roll.
//! * [`lead`]: the lean lead of the speed method, fixed or learnt.
//! * [`gyro_lf`]: gyro-based LF roll with the 45-degree gyros.
//! * [`grade`]: the elevation of the body x axis, for the pitch term of the
//!   roll kinematics.
//! * [`calibration`]: zero rates from a straight window and on-line;
//!   [`straight`] finds the opening straight.
//! * [`boniolo`]: the two complete split estimators `phi_HF + phi_LF`.
//! * [`blend`]: Kalman fusion of both LF methods with the roll-rate gyro;
//!   [`ratio_share`]: the gyro ratio's cross-axis shares it learns;
//!   [`roll_share`]: the roll gyro's share of the pitch rate it learns.
//! * [`validate`]: range checks of [`BlendConfig`] and [`SplitConfig`] for
//!   configurations built from user input.
//!
//! Every estimator implements [`RollEstimator`]: one `update` per
//! [`ImuSample`] with its real `dt`, no allocation, never a NaN.

pub mod blend;
mod blend_config;
pub mod boniolo;
pub mod calibration;
pub mod error;
pub mod grade;
pub mod gyro_delay;
pub mod gyro_lf;
pub mod hf;
mod kalman;
pub mod lead;
pub mod ratio_share;
pub mod roll_share;
pub mod sample;
pub mod speed_lf;
pub mod straight;
pub mod tyre;
pub mod validate;
pub mod warping;

#[cfg(test)]
pub(crate) mod synth;
#[cfg(test)]
pub(crate) mod tests;

pub use blend::{lowpass_delay, BlendConfig, BlendedRoll};
pub use boniolo::{GyroRoll, SpeedRoll, SplitConfig};
pub use calibration::{BiasTracker, GyroZero, StraightCalibration, TrackerConfig};
pub use error::RollError;
pub use gyro_lf::{GyroBasedLf, GyroLfMode};
pub use hf::HfRoll;
pub use lead::{LeadConfig, LeadEstimator, LeanLeadMode};
pub use sample::{CleanSample, ImuSample, RollEstimate, RollEstimator};
pub use speed_lf::SpeedBasedLf;
pub use straight::StraightDetector;
pub use tyre::TyreGeometry;
pub use validate::RollConfigError;
pub use warping::{fit_odd_polynomial, OddPolynomial, PolynomialFit, WarpingFunction};
