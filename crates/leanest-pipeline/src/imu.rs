//! Two-wheeler roll from gyros and wheel speed (Boniolo et al. 2008): one
//! entry point, [`estimate`], over a log held in memory, and
//! [`run_stream`] for a log streamed from a reader into a writer (memory
//! bounded by the calibration window, never by the log's length).
//!
//! Both run the same [`Pipeline`]: the calibration (a given window, else
//! the standstills found, else the opening straight, else on-line
//! learning), then one `update` per sample.

use leanest_core::roll::{GyroZero, RollConfigError};
use leanest_core::split::DEFAULT_FC_HZ;
use leanest_io::log::Log;
use thiserror::Error;

pub use crate::imu_pipeline::{
    run_stream, CalibrationSource, CalibrationWindow, ImuError, ImuMethod, Pipeline, RunSummary,
    WindowReport, OUTPUT_COLUMNS,
};

/// Everything that decides an IMU estimate besides the log itself (the
/// same struct as [`crate::imu_pipeline::EstimatorOptions`]).
pub type ImuOptions = crate::imu_pipeline::EstimatorOptions;

/// Why [`ImuOptions`] are not usable.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ImuOptionsError {
    /// The frequency-separator cut-off is not a positive number of Hz.
    #[error("fc_hz {0}: give a cut-off in Hz > 0 (Boniolo: 0.1-0.4, default {DEFAULT_FC_HZ})")]
    Cutoff(f64),
    /// The gyros' filter delay is outside 0 to 0.5 s.
    #[error("gyro_delay {0}: give the gyros' filter delay in seconds, 0 to 0.5 (a 10 Hz second-order filter: 0.0225)")]
    GyroDelay(f64),
    /// The elevation filter's time constant is not a number of seconds
    /// from 0 to 600.
    #[error("grade_time {0}: give the elevation filter's time constant in seconds, 0 (no pitch term) to 600")]
    GradeTime(f64),
    /// The estimator configuration the options give has a field outside
    /// its physical range (a fixed lean lead outside 0 to 10 s, say).
    #[error("{0}")]
    Config(RollConfigError),
}

impl crate::imu_pipeline::EstimatorOptions {
    /// Check the options a [`Pipeline`] does not check itself (it checks
    /// the calibration window and the columns against the log).
    pub fn validate(&self) -> Result<(), ImuOptionsError> {
        if !(self.fc_hz.is_finite() && self.fc_hz > 0.0) {
            return Err(ImuOptionsError::Cutoff(self.fc_hz));
        }
        if !(self.gyro_delay.is_finite() && (0.0..=0.5).contains(&self.gyro_delay)) {
            return Err(ImuOptionsError::GyroDelay(self.gyro_delay));
        }
        if !(self.grade_time.is_finite() && (0.0..=600.0).contains(&self.grade_time)) {
            return Err(ImuOptionsError::GradeTime(self.grade_time));
        }
        // The configurations `build` makes, checked field by field (their
        // zero rates come from the calibration, finite by construction).
        let zero = GyroZero::default();
        match self.method {
            ImuMethod::Speed | ImuMethod::Gyro => {
                self.split_config(zero)
                    .validated()
                    .map_err(ImuOptionsError::Config)?;
            }
            ImuMethod::Blend => {
                // `build_level` passes the offset's prior on; check it too.
                leanest_core::roll::BlendConfig {
                    grade_offset_std: self.grade_offset_std,
                    ..self.blend_config(zero)
                }
                .validated()
                .map_err(ImuOptionsError::Config)?;
            }
            _ => {}
        }
        Ok(())
    }
}

/// Why [`estimate`] failed.
#[derive(Debug, Error)]
pub enum ImuEstimateError {
    /// The options are not usable.
    #[error(transparent)]
    Options(#[from] ImuOptionsError),
    /// The pipeline refused the log or failed on it.
    #[error(transparent)]
    Imu(#[from] ImuError),
}

/// An estimate over a whole log.
#[derive(Debug, Clone)]
pub struct ImuEstimate {
    /// The estimate as a log of [`OUTPUT_COLUMNS`] (named after the input).
    pub log: Log,
    /// What the run did: rows, saturation, the calibration used.
    pub summary: RunSummary,
}

/// Roll over every row of `log` with `opts`; see [`estimate_with_progress`].
pub fn estimate(log: &Log, opts: &ImuOptions) -> Result<ImuEstimate, ImuEstimateError> {
    estimate_with_progress(log, opts, &mut |_| {})
}

/// Roll over every row of `log` with `opts`; `progress` gets the rows
/// read so far every 4096 rows (as [`run_stream`] reports them).
pub fn estimate_with_progress(
    log: &Log,
    opts: &ImuOptions,
    progress: &mut dyn FnMut(u64),
) -> Result<ImuEstimate, ImuEstimateError> {
    opts.validate()?;
    let mut pipe = Pipeline::new(*opts, log.names(), log.source())?;
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); OUTPUT_COLUMNS.len()];
    let (mut saturated, mut invalid) = (0u64, 0u64);
    let mut write = |r: &[f64; 12]| -> Result<(), ImuError> {
        invalid += u64::from(r[9] == 0.0);
        saturated += u64::from(r[10] == 1.0);
        for (c, v) in out.iter_mut().zip(r) {
            c.push(*v);
        }
        Ok(())
    };
    let columns = log.columns();
    let mut values = vec![f64::NAN; columns.len()];
    for k in 0..log.len() {
        for (v, c) in values.iter_mut().zip(columns) {
            *v = c[k];
        }
        pipe.push(values[0], &values, &mut write)?;
        let rows = k as u64 + 1;
        if rows.is_multiple_of(4096) {
            progress(rows);
        }
    }
    pipe.finish(&mut write)?;
    let rows_out = out[0].len() as u64;
    let names = OUTPUT_COLUMNS.iter().map(|s| s.to_string()).collect();
    let log_out = Log::from_columns(log.source(), names, out).map_err(ImuError::from)?;
    Ok(ImuEstimate {
        log: log_out,
        summary: RunSummary {
            rows_in: log.len() as u64,
            rows_out,
            saturated,
            invalid,
            window: pipe.window().cloned(),
        },
    })
}
