//! The reference roll from the log's IMU channels (Boniolo's estimators of
//! [`leanest_pipeline::imu_pipeline`]), and the world yaw rate it implies.
//!
//! The world yaw rate follows from the body rates and the attitude
//! (`R = Rz(yaw) Rx(roll) Ry(pitch)`, [`attitude_rates`]):
//!
//! ```text
//! psi_dot = (cos(theta) (w_z - b_z) - sin(theta) w_x) / cos(phi)
//! ```
//!
//! with `phi` the IMU roll, `b_z` the estimator's yaw-gyro zero and
//! `theta = 0`: the pitch is not estimated, and on a road of slope `beta`
//! the neglected `sin(beta) w_x` term is a few percent of `w_x` (the
//! fraction `sin(beta)`); the latency search below is insensitive to
//! the scale of the rate and only slightly to that term.

use leanest_core::kinematics::{attitude_rates, Attitude, Body};

use super::error::ReferenceError;
use leanest_core::series::interp_within;
use leanest_io::log::Log;
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuMethod, Pipeline};

/// Where the IMU estimator's speed came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedSource {
    /// The wheel-speed column `speed`.
    Wheel,
    /// `gnss_speed`, interpolated between fixes (no wheel speed in the log).
    Gnss,
}

/// The IMU roll at the log's IMU rows.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuRoll {
    /// Log time, s.
    pub t: Vec<f64>,
    /// Roll, rad (positive right).
    pub roll: Vec<f64>,
    /// The estimator's `valid` flag (false: no information yet).
    pub valid: Vec<bool>,
    /// World yaw rate `psi_dot`, rad/s (NaN on rows without `gyro_z`).
    pub yaw_rate: Vec<f64>,
    /// The speed the estimator used, m/s (NaN: none on that row).
    pub speed: Vec<f64>,
    /// The estimator that ran.
    pub method: ImuMethod,
    /// Its speed source.
    pub speed_source: SpeedSource,
}

/// `gnss_speed` at every row, linear between fixes and held beyond the
/// first and last fix (the estimator needs a speed on every row). Its
/// GNSS latency is left in: the speed-based LF roll is low-passed at
/// `fc` (0.15 Hz, a 1 s time constant), so a delay of a few tenths of a
/// second barely moves it.
fn speed_from_gnss(t: &[f64], gs: &[f64]) -> Vec<f64> {
    let (ft, fv): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(gs)
        .filter(|(_, v)| v.is_finite())
        .map(|(t, v)| (*t, *v))
        .unzip();
    t.iter()
        .map(|&x| match (ft.first(), ft.last()) {
            (Some(&a), _) if x < a => fv[0],
            (_, Some(&b)) if x > b => fv[fv.len() - 1],
            _ => interp_within(&ft, &fv, x).unwrap_or(f64::NAN),
        })
        .collect()
}

/// Run the IMU estimator `opts` over `log`. Without a wheel `speed` column
/// the speed comes from `gnss_speed` and the blend falls back to
/// Boniolo's HF/LF split with the speed-based LF ([`ImuMethod::Speed`]).
pub fn imu_roll(log: &Log, opts: EstimatorOptions) -> Result<ImuRoll, ReferenceError> {
    let mut missing: Vec<String> = ["gyro_x", "gyro_z"]
        .iter()
        .filter(|c| !log.has(c))
        .map(|c| c.to_string())
        .collect();
    if !log.has("speed") && !log.has("gnss_speed") {
        missing.push("speed or gnss_speed".into());
    }
    if !missing.is_empty() {
        return Err(ReferenceError::MissingImu {
            file: log.source().to_string(),
            missing,
            has: log.names().to_vec(),
        });
    }
    let mut opts = opts;
    let (speed_source, owned);
    let log = if log.has("speed") {
        speed_source = SpeedSource::Wheel;
        log
    } else {
        speed_source = SpeedSource::Gnss;
        if opts.method == ImuMethod::Blend {
            opts.method = ImuMethod::Speed;
        }
        let gs = log.column("gnss_speed").unwrap_or_default();
        let mut l = log.clone();
        l.push_column("speed", speed_from_gnss(log.t(), gs))?;
        owned = l;
        &owned
    };
    let mut pipe = Pipeline::new(opts, log.names(), log.source())?;
    let (mut t, mut roll, mut bias_z, mut valid) = (vec![], vec![], vec![], vec![]);
    let mut out = |r: &[f64; 12]| {
        t.push(r[0]);
        roll.push(r[1]);
        bias_z.push(if r[7].is_nan() { 0.0 } else { r[7] });
        valid.push(r[9] == 1.0);
        Ok(())
    };
    let cols = log.columns();
    let mut values = vec![0.0; cols.len()];
    for i in 0..log.len() {
        for (v, c) in values.iter_mut().zip(cols) {
            *v = c[i];
        }
        pipe.push(log.t()[i], &values, &mut out)?;
    }
    pipe.finish(&mut out)?;
    // Outputs come in row order, one per IMU row: walk the log alongside.
    let (lt, gx, gz) = (
        log.t(),
        log.column("gyro_x").unwrap_or_default(),
        log.column("gyro_z").unwrap_or_default(),
    );
    let sp = log.column("speed").unwrap_or_default();
    let mut speed = Vec::with_capacity(t.len());
    let mut row = 0;
    let yaw_rate = t
        .iter()
        .zip(&roll)
        .zip(&bias_z)
        .map(|((&ti, &phi), &bz)| {
            while row < lt.len() && lt[row] < ti {
                row += 1;
            }
            speed.push(match sp.get(row) {
                Some(&v) if lt[row] == ti => v,
                _ => f64::NAN,
            });
            let (wx, wz) = match (gx.get(row), gz.get(row)) {
                (Some(&x), Some(&z)) if lt[row] == ti => (if x.is_nan() { 0.0 } else { x }, z),
                _ => (0.0, f64::NAN),
            };
            let att = Attitude {
                roll: phi,
                ..Attitude::default()
            };
            attitude_rates(
                att,
                Body {
                    x: wx,
                    y: 0.0,
                    z: wz - bz,
                },
            )
            .yaw
        })
        .collect();
    Ok(ImuRoll {
        t,
        roll,
        valid,
        yaw_rate,
        speed,
        method: opts.method,
        speed_source,
    })
}
