//! # leanest-track
//!
//! Everything that turns a GPS ride file into roll and road-plane
//! accelerations (Zignoli 2025): the ride and its cleaning, geodesy to a
//! local plane, clothoid fits and the bike-rider optimal-control tracker. The geodesy it
//! needs already lives in `leanest_core::geodesy`, shared with the simulator;
//! the ride-file readers are in `leanest-io`.
#![warn(missing_docs)]

pub use leanest_core::geodesy;

pub mod antenna;
pub mod baseline;
pub mod clothoid;
pub mod error;
pub mod fix_smoothing;
pub mod handling;
pub mod ocp;
pub mod plane;
pub mod receiver_smoothing;
pub mod ride;
pub mod steady;
pub mod vehicle;
