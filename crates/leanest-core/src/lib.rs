//! # leanest-core
//!
//! The allocation-free heart of `leanest`: frames and attitude kinematics,
//! geodesy, and (as they land) the streaming estimators. Everything here is
//! `#![no_std]`, takes plain data in and gives plain data out, and is driven
//! one sample at a time with the sample's real time step.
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
