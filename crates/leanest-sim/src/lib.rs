//! # leanest-sim
//!
//! Rides with a ground truth: roads with slope and bank, a two-wheeler that
//! rides them within its lean and grip limits, and virtual sensors that read
//! that ONE kinematic state with the errors of real hardware. Everything is
//! deterministic from a seed.
#![warn(missing_docs)]

pub mod sensors;
pub mod whipple;
