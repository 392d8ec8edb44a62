//! Road slope and bank of a car by sliding-mode observers (Jaballah et al.
//! 2009, docs/methods.md section 3), a super-twisting observer beside them, and
//! the baselines a user would pick instead.
//!
//! * [`differentiator`]: the paper's first-order sliding-mode observer used
//!   as a robust differentiator, and the [`Differentiator`] trait.
//! * [`super_twisting`]: Levant's super-twisting differentiator.
//! * [`levant3`]: Levant's second-order (three-state) differentiator, whose
//!   slope state is not the one its sign term drives (less chattering).
//! * [`wheels`]: four wheel speeds to one reference speed, with dropout,
//!   lock and spin detection.
//! * [`slope`]: the three-step slope cascade.
//! * [`reconverge`]: when a cascade slides again after a wheel fault.
//! * [`roll_source`]: where the absolute roll the bank estimator needs comes
//!   from (made explicit: roll-rate gyro HF + lateral kinematics LF).
//! * [`roll_gradient`]: the body's roll gradient learnt from speed changes
//!   inside curves, for the bank estimator's roll model.
//! * [`side_slip`]: the lateral velocity's rate `(v beta)'` of a
//!   single-track model, which the lateral kinematics would read as roll.
//! * [`torque_cal`]: the drive torque's gain and offset learnt online
//!   against the accelerometer (unknown payload, torque offset).
//! * [`bank`]: the two-step bank estimator.
//! * [`accel`], [`kalman`]: slope baselines (accelerometer inclinometer,
//!   Lingman & Schmidtbauer Kalman filter for slope and mass).
//! * [`car`]: everything wired together per [`CarMethod`], one `update` per
//!   [`CarSample`].
//!
//! Sign conventions (project, docs/methods.md sections 0 and 3.1): slope
//! `sigma > 0` uphill, bank `chi > 0` right side low, absolute roll
//! `phi > 0` leaning right, road roll `rho = phi - chi` (the suspension's
//! roll, positive right). The paper's `theta` (body roll relative to the road) is `-rho`
//! and its `theta_x = chi - theta` is our `phi`.

pub mod accel;
pub mod bank;
pub mod car;
pub mod differentiator;
pub mod kalman;
pub mod levant3;
pub mod model;
pub mod reconverge;
pub mod roll_gradient;
pub mod roll_source;
pub mod side_slip;
pub mod slope;
pub mod super_twisting;
pub mod torque_cal;
pub mod wheels;

#[cfg(test)]
mod convergence_tests;
#[cfg(test)]
mod tests;

pub use accel::AccelSlope;
pub use bank::{static_bank, BankEstimate, BankEstimator};
pub use car::{CarEstimate, CarMethod, CarObserver, Tuning, DEFAULT_SLIP_STIFFNESS};
pub use differentiator::{Derivative, Differentiator, FirstOrderSmo};
pub use kalman::{KalmanSlope, KalmanTuning};
pub use levant3::Levant3;
pub use model::{CarColumns, CarModel, CarSample};
pub use roll_gradient::RollGradient;
pub use roll_source::{AbsoluteRoll, StraightZero};
pub use side_slip::LateralVelocity;
pub use slope::{SlopeCascade, SlopeEstimate};
pub use super_twisting::SuperTwisting;
pub use torque_cal::{TorqueCalTuning, TorqueCalibration};
pub use wheels::{WheelCheck, WheelLimits, WheelMonitor, WheelStatus};
