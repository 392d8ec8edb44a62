//! # leanest-sim
//!
//! Rides with a ground truth: roads with slope and bank, a two-wheeler that
//! rides them within its lean and grip limits, and virtual sensors that read
//! that ONE kinematic state with the errors of real hardware. Everything is
//! deterministic from a seed.
#![warn(missing_docs)]

pub mod car;
pub mod config;
pub mod drive;
pub mod motion;
pub mod plan;
pub mod population;
pub mod ride;
pub mod road;
pub mod scenario;
pub mod sensors;
pub mod truth;
pub mod vehicle;
pub mod whipple;
