//! The benchmark suite: every method and the baselines a user would pick
//! instead, on the same simulated rides, over several seeds.

pub mod car;
pub mod car_sweep;
pub mod gps;
pub mod gps_floor;
pub mod gps_lead;
pub mod imu;
mod imu_markdown;
mod imu_score;
pub mod real;
pub mod split;
pub mod spread;
