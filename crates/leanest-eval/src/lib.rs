//! # leanest-eval
//!
//! Scoring estimates against a reference ([`evaluate`]), the HTML report
//! ([`report`]), the benchmarks ([`bench`](mod@bench)) and the GPS-against-IMU
//! reference ([`gps_reference`]), lap timing ([`laps`]), and the demo's work apart from its
//! printing ([`demo`]).
//!
//! ```
//! use leanest_eval::evaluate::{evaluate, EvalOptions};
//! use leanest_io::log::Log;
//!
//! let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.1).collect();
//! let mut truth = Log::new("truth", t.clone()).unwrap();
//! truth.push_column("roll_ref", vec![0.2; t.len()]).unwrap();
//! let mut est = Log::new("est", t.clone()).unwrap();
//! est.push_column("roll", vec![0.21; t.len()]).unwrap();
//!
//! let eval = evaluate(&est, &truth, &EvalOptions { warmup: 0.0 }).unwrap();
//! let m = eval.get("roll").and_then(|p| p.metrics).unwrap();
//! assert!((m.rmse - 0.01_f64.to_degrees()).abs() < 1e-9); // angles in degrees
//! ```
#![warn(missing_docs)]

pub mod bench;
pub mod demo;
pub mod evaluate;
pub mod gps_reference;
pub mod laps;
pub mod report;
