//! Why the IMU reference or the latency could not be had.

use thiserror::Error;

use leanest_io::log::LogError;
use leanest_pipeline::imu_pipeline::ImuError;
use leanest_track::ocp::pipeline::PipelineError;
use leanest_track::ride::RideError;

/// Errors of the phone validation path; each says what to do about it.
#[derive(Debug, Error)]
pub enum ReferenceError {
    /// The log lacks the GNSS columns.
    #[error("{file}: --reference imu needs the GNSS columns t, lat, lon, gnss_speed and course; missing {}", missing.join(", "))]
    MissingGnss {
        /// Log name.
        file: String,
        /// The missing columns.
        missing: Vec<String>,
    },
    /// The log lacks the IMU columns.
    #[error("{file}: --reference imu needs IMU columns gyro_x and gyro_z and a speed (wheel `speed` or `gnss_speed`); missing {}; the file has {}. Give a canonical log with the phone's gyros under the canonical column names", missing.join(", "), has.join(", "))]
    MissingImu {
        /// Log name.
        file: String,
        /// The missing columns.
        missing: Vec<String>,
        /// The columns the log has.
        has: Vec<String>,
    },
    /// The IMU roll estimator failed.
    #[error(transparent)]
    Imu(#[from] ImuError),
    /// Reading the log failed.
    #[error(transparent)]
    Log(#[from] LogError),
    /// Too few GNSS fix pairs overlap the IMU record while moving.
    #[error("latency: only {found} pairs of consecutive fixes above {min_speed} m/s inside the IMU record (need {need}); the ride is too short or too slow to correlate")]
    TooFewPairs {
        /// Usable pairs.
        found: usize,
        /// Pairs needed.
        need: usize,
        /// Speed threshold, m/s.
        min_speed: f64,
    },
    /// The correlation peak is too weak to trust.
    #[error("latency: the best correlation of GNSS course changes with the gyro heading changes is {peak:.3} (at {lag:.3} s), below the {min:.2} required: the course does not follow the IMU (wrong log pairing, or a ride without turns); give --latency SECONDS")]
    WeakCorrelation {
        /// Peak correlation.
        peak: f64,
        /// Lag of the peak, s.
        lag: f64,
        /// Threshold.
        min: f64,
    },
    /// The correlation peaks at the edge of the searched lags.
    #[error("latency: the correlation peaks at the edge of the searched range ({lag:.3} s of +-{max_lag} s); the true latency may lie outside it: widen the range")]
    PeakAtEdge {
        /// Lag of the peak, s.
        lag: f64,
        /// Searched range, s.
        max_lag: f64,
    },
    /// A latency option is not usable.
    #[error("latency option: {0}")]
    BadOption(#[from] LatencyOptionError),
    /// The shifted fixes do not form a ride.
    #[error(transparent)]
    Ride(#[from] RideError),
    /// The GPS estimate failed.
    #[error(transparent)]
    Estimate(#[from] PipelineError),
}

/// Which latency option is unusable, and its value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LatencyOptionError {
    /// The searched lag range is not a positive time.
    #[error("max_lag {0} must be > 0 s")]
    MaxLag(f64),
    /// The searched lag range is more than half the IMU record.
    #[error("max_lag {max_lag} s is more than half the IMU record ({span:.1} s)")]
    MaxLagOverRecord {
        /// The range, s.
        max_lag: f64,
        /// The IMU record's span, s.
        span: f64,
    },
    /// The minimum correlation is outside `[-1, 1]`.
    #[error("min_corr {0} must be a correlation in [-1, 1]")]
    MinCorr(f64),
    /// The antenna's distance ahead is not a number.
    #[error("antenna_ahead {0} m is not a finite distance")]
    AntennaAhead(f64),
    /// A fixed latency that is not a number.
    #[error("latency {0} s is not a finite time")]
    Latency(f64),
}
