//! The Rust-only cost of the roll estimators, for the README's benchmark
//! against `ImuRoll.update_batch`: the same estimator over the same
//! samples, built into `ImuSample`s beforehand, timed in the same process
//! and build as the bindings.

use std::time::Instant;

use leanest::core::roll::{GyroZero, ImuSample};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

use crate::columns::slice_of;
use crate::errors::{fail, guard};

/// Nanoseconds per `update` of `method` (default options, zero rates 0)
/// over the samples `(t, gyro_x, gyro_z, speed)`, the best of `rounds`
/// passes (the least disturbed by the machine's other load).
#[pyfunction]
#[pyo3(signature = (method, t, gyro_x, gyro_z, speed, rounds=5))]
pub fn rust_update_ns(
    py: Python<'_>,
    method: &str,
    t: PyReadonlyArray1<'_, f64>,
    gyro_x: PyReadonlyArray1<'_, f64>,
    gyro_z: PyReadonlyArray1<'_, f64>,
    speed: PyReadonlyArray1<'_, f64>,
    rounds: usize,
) -> PyResult<f64> {
    guard(|| {
        let (t, gx, gz, v) = (
            slice_of("t", &t)?,
            slice_of("gyro_x", &gyro_x)?,
            slice_of("gyro_z", &gyro_z)?,
            slice_of("speed", &speed)?,
        );
        if t.len() < 2 || gx.len() != t.len() || gz.len() != t.len() || v.len() != t.len() {
            return fail("rust_update_ns: give arrays of one length >= 2");
        }
        let opts = leanest::imu::ImuOptions {
            method: method.parse().or_else(|e: String| fail(e))?,
            ..Default::default()
        };
        let samples: Vec<ImuSample> = (0..t.len())
            .map(|k| ImuSample {
                dt: if k == 0 { 0.0 } else { t[k] - t[k - 1] },
                gyro_x: gx[k],
                gyro_z: Some(gz[k]),
                speed: Some(v[k]),
                ..Default::default()
            })
            .collect();
        Ok(py.detach(|| {
            let mut best = f64::INFINITY;
            for _ in 0..rounds.max(1) {
                let mut est = opts.build(GyroZero::default());
                let start = Instant::now();
                let mut sink = 0.0;
                for s in &samples {
                    sink += est.update(std::hint::black_box(s)).roll;
                }
                std::hint::black_box(sink);
                best = best.min(start.elapsed().as_nanos() as f64 / samples.len() as f64);
            }
            best
        }))
    })
}
