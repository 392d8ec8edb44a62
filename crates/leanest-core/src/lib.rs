//! # leanest-core
//!
//! The allocation-free heart of `leanest`: frames and attitude kinematics,
//! geodesy, and (as they land) the streaming estimators. Everything here is
//! `#![no_std]`, takes plain data in and gives plain data out, and is driven
//! one sample at a time with the sample's real time step.
//!
//! ## One sample at a time
//!
//! A steady right-hand turn at 10 m/s and 0.4 rad/s of yaw, streamed at
//! 100 Hz through the speed-based estimator of Boniolo et al.: its roll
//! settles on the balance `atan(v * yaw_rate / g)` (docs/methods.md
//! section 1.4), leaning right.
//!
//! ```rust
//! use leanest_core::roll::{ImuSample, RollEstimator, SpeedRoll, SplitConfig, WarpingFunction};
//!
//! let (v, yaw_rate) = (10.0, 0.4);
//! let lean = (v * yaw_rate / leanest_core::G).atan();
//! let mut est = SpeedRoll::new(SplitConfig::default(), WarpingFunction::Ideal);
//! let mut roll = 0.0;
//! for k in 0..3000 {
//!     let turning = k >= 1000; // 10 s straight, then the turn
//!     let sample = ImuSample {
//!         dt: 0.01,
//!         gyro_x: 0.0,
//!         gyro_z: Some(if turning { yaw_rate * lean.cos() } else { 0.0 }),
//!         speed: Some(v),
//!         ..ImuSample::default()
//!     };
//!     roll = est.update(&sample).roll;
//! }
//! assert!((roll - lean).abs() < 0.5_f64.to_radians(), "{roll} vs {lean}");
//! ```
//!
//! ## Conventions (binding for the whole project)
//!
//! * World frame: local **NED** (north, east, down). Body frame: **FRD**
//!   (x forward, y right, z down).
//! * Attitude: yaw `psi` (heading, clockwise from north), roll `phi`, pitch
//!   `theta`, composed as `R = Rz(psi) * Rx(phi) * Ry(theta)` (body to world).
//!   Roll is applied before pitch, so a lean of 60 degrees on a slope has no
//!   gimbal problem.
//! * `phi > 0` leans right, `r > 0` turns right, `theta > 0` is nose up.
//! * SI units everywhere: s, m, m/s, rad, rad/s, m/s^2.
#![no_std]
#![warn(missing_docs)]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

pub mod ahrs;
pub mod columns;
pub mod geodesy;
pub mod kinematics;
pub mod math;
pub mod observer;
pub mod roll;
pub mod series;
pub mod split;

/// Standard gravity used throughout the project, m/s^2.
pub const G: f64 = 9.80665;
