//! # leanest
//!
//! The canonical log format, scoring against a reference, and the `leanest`
//! command line, over the estimators of `leanest-core`, the simulator of
//! `leanest-sim` and the GPS pipeline of `leanest-track`.
#![warn(missing_docs)]

pub mod bench;
pub mod config;
pub mod evaluate;
pub mod gps_reference;
pub mod imu_pipeline;
pub mod log;
pub mod preset;
pub mod report;
pub mod virtual_torque;
