//! # leanest-io
//!
//! Files in and out of leanest: the canonical log ([`log`], CSV and
//! Parquet, with column mappings and unit conversion), the presets that
//! read foreign exports (phone apps, RaceChrono, comma2k19) into it
//! ([`preset`]), and the ride-file readers (FIT, GPX, TCX, canonical CSV,
//! SpeedAngle, VBO) that give the GPS pipeline its [`ride::Ride`].
//!
//! ```
//! use leanest_io::log::{ColumnMapping, Log};
//!
//! let csv = "t,gyro_x,speed\n0.0,0.01,10\n0.01,0.02,10.1\n";
//! let log = Log::from_reader(csv.as_bytes(), "inline.csv", &ColumnMapping::identity()).unwrap();
//! assert_eq!(log.len(), 2);
//! assert_eq!(log.column("speed"), Some(&[10.0, 10.1][..]));
//! ```
#![warn(missing_docs)]

pub mod log;
pub mod preset;
pub mod ride;
