//! Baselines a user would pick instead of the Boniolo estimators, on the same
//! streaming [`RollEstimator`](crate::roll::RollEstimator) interface: naive
//! roll-rate integration, an accelerometer inclinometer, and three
//! gravity-referenced AHRS filters with the gains their popular libraries
//! ship. None uses speed, so in a sustained coordinated turn, where the
//! specific force points along the bike's own vertical, all of them are pulled
//! towards upright.

pub mod fusion;
pub mod madgwick;
pub mod mahony;
pub mod quaternion;
pub mod simple;

#[cfg(test)]
mod tests;

pub use fusion::{FusionAhrs, FusionConfig};
pub use madgwick::Madgwick;
pub use mahony::Mahony;
pub use quaternion::Quaternion;
pub use simple::{Inclinometer, NaiveIntegration};
