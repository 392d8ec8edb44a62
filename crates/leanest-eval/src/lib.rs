//! # leanest-eval
//!
//! Scoring estimates against a reference ([`evaluate`]), the HTML report
//! ([`report`]), the benchmarks ([`bench`]) and the GPS-against-IMU
//! reference ([`gps_reference`]).
#![warn(missing_docs)]

pub mod bench;
pub mod demo;
pub mod evaluate;
pub mod gps_reference;
pub mod report;
