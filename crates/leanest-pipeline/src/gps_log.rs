//! A GPS [`Estimate`] as a canonical [`Log`]: the one layout that
//! `estimate gps -o`, the demo and the library examples all write.

use leanest_core::columns::T_LOG;
use leanest_io::log::{Log, LogError};
use leanest_track::ocp::pipeline::Estimate;

/// The measured columns of [`to_log`], in order after `t` and `t_log`
/// (`source` comes last).
pub const ESTIMATE_COLUMNS: &[&str] = &[
    "lat",
    "lon",
    "s",
    "speed",
    "curvature",
    "roll",
    "roll_steady",
    "acc_long",
    "acc_lat",
    "slope",
];

/// One row per fix of `est`: `t` from the first fix (the estimate's own
/// time), `t_log = t + time_origin` (the ride file's clock, which
/// `evaluate` and `report --truth` line up by), then
/// [`ESTIMATE_COLUMNS`] in SI units and `source` (2 the optimal control, 1 the
/// steady fallback, 0 standing). `source_name` names the log in errors
/// and in a Parquet footer.
pub fn to_log(est: &Estimate, time_origin: f64, source_name: &str) -> Result<Log, LogError> {
    let mut log = Log::new(source_name, est.t.clone())?;
    log.push_column(T_LOG, est.t.iter().map(|t| t + time_origin).collect())?;
    let columns: [&[f64]; 10] = [
        &est.lat,
        &est.lon,
        &est.s,
        &est.speed,
        &est.curvature,
        &est.roll,
        &est.roll_steady,
        &est.acc_long,
        &est.acc_lat,
        &est.slope,
    ];
    for (name, col) in ESTIMATE_COLUMNS.iter().zip(columns) {
        log.push_column(name, col.to_vec())?;
    }
    log.push_column("source", est.source.iter().map(|&s| f64::from(s)).collect())?;
    Ok(log)
}
