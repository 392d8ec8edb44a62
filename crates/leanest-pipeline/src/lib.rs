//! # leanest-pipeline
//!
//! The three systems of leanest from an input to an estimate, one entry
//! point each, with an options struct that has `Default` and `validate()`:
//!
//! * [`imu::estimate`]`(&log, &ImuOptions)`: two-wheeler roll from gyros
//!   and wheel speed (Boniolo et al. 2008);
//! * [`gps::estimate`]`(&ride, &GpsOptions)`: roll from a GPS ride
//!   (Zignoli 2025), by the course fit or the position fit as the ride
//!   allows;
//! * [`car::estimate`]`(&log, &CarOptions)`: car road slope and bank by
//!   sliding-mode observers (Jaballah et al. 2009).
//!
//! Progress is a callback (`&mut dyn FnMut(..)`, as in `leanest-track`),
//! never a terminal bar: the command line draws those.
//!
//! ```
//! use leanest_io::log::Log;
//! use leanest_pipeline::imu::{self, ImuOptions, ImuMethod};
//!
//! // Two seconds of a level, straight ride at 10 m/s, 100 Hz.
//! let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.01).collect();
//! let mut log = Log::new("straight", t.clone()).unwrap();
//! log.push_column("gyro_x", vec![0.0; t.len()]).unwrap();
//! log.push_column("gyro_z", vec![0.0; t.len()]).unwrap();
//! log.push_column("speed", vec![10.0; t.len()]).unwrap();
//!
//! let opts = ImuOptions { method: ImuMethod::Speed, ..ImuOptions::default() };
//! opts.validate().unwrap();
//! let est = imu::estimate(&log, &opts).unwrap();
//! let roll = est.log.column("roll").unwrap();
//! assert!(roll.iter().all(|r| r.abs() < 1e-6));
//! ```
#![warn(missing_docs)]

pub mod car;
pub mod gps;
pub mod gps_log;
pub mod imu;
pub mod imu_pipeline;
pub mod virtual_torque;
