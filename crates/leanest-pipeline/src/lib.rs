//! # leanest-pipeline
//!
//! The three systems of leanest from an input to an estimate.
#![warn(missing_docs)]

pub mod imu_pipeline;
pub mod virtual_torque;
