//! The phone validation path end to end: IMU roll, GNSS latency, the GPS
//! estimate on latency-corrected fixes, and its score against the IMU roll.

use leanest_track::ocp::pipeline::{Estimate, PipelineError};
use leanest_track::ride::{Ride, RideRecord};

use super::error::ReferenceError;
use super::imu_roll::{imu_roll, ImuRoll, SpeedSource};
use super::latency::{estimate_latency, LatencyConfig, LatencyEstimate};
use super::lean_lead::{estimate_lean_lead, LeanLead, LeanLeadConfig};
use super::score::RollScore;
use leanest_core::series::interp_within;
use leanest_io::log::Log;
use leanest_pipeline::imu_pipeline::EstimatorOptions;

/// GNSS columns the path reads.
pub const GNSS_COLUMNS: [&str; 4] = ["lat", "lon", "gnss_speed", "course"];

/// Everything that decides a validation besides the log.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceOptions {
    /// The IMU estimator (Boniolo's blend by default).
    pub imu: EstimatorOptions,
    /// The latency search.
    pub latency: LatencyConfig,
    /// Use this GNSS latency (s) instead of searching for it.
    pub fixed_latency: Option<f64>,
    /// The lean-lead search.
    pub lean_lead: LeanLeadConfig,
}

/// The fixes of a canonical log: rows with a finite `lat` and `lon`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fixes {
    /// Log time, s.
    pub t: Vec<f64>,
    /// Latitude, deg.
    pub lat: Vec<f64>,
    /// Longitude, deg.
    pub lon: Vec<f64>,
    /// Altitude, m (NaN: none).
    pub alt: Vec<f64>,
    /// Ground speed, m/s.
    pub gnss_speed: Vec<f64>,
    /// Course over ground, rad.
    pub course: Vec<f64>,
}

impl Fixes {
    /// The fixes of `log`; an error names the missing GNSS columns.
    pub fn of(log: &Log) -> Result<Fixes, ReferenceError> {
        let missing: Vec<String> = GNSS_COLUMNS
            .iter()
            .filter(|c| !log.has(c))
            .map(|c| c.to_string())
            .collect();
        if !missing.is_empty() {
            return Err(ReferenceError::MissingGnss {
                file: log.source().to_string(),
                missing,
            });
        }
        let nan = vec![f64::NAN; log.len()];
        let col = |n: &str| log.column(n).unwrap_or(&nan);
        let (lat, lon, alt, gs, co) = (
            col("lat"),
            col("lon"),
            col("alt"),
            col("gnss_speed"),
            col("course"),
        );
        let mut f = Fixes::default();
        for i in (0..log.len()).filter(|&i| lat[i].is_finite() && lon[i].is_finite()) {
            f.t.push(log.t()[i]);
            f.lat.push(lat[i]);
            f.lon.push(lon[i]);
            f.alt.push(alt[i]);
            f.gnss_speed.push(gs[i]);
            f.course.push(co[i]);
        }
        Ok(f)
    }
}

/// The IMU reference and the latency of a log, before any GPS estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The IMU roll.
    pub imu: ImuRoll,
    /// The fixes, on the log clock.
    pub fixes: Fixes,
    /// The latency search (`None` when it was given).
    pub search: Option<LatencyEstimate>,
    /// The latency used, s.
    pub latency: f64,
}

/// IMU roll, fixes and latency of `log` (module docs).
pub fn prepare(log: &Log, opts: &ReferenceOptions) -> Result<Prepared, ReferenceError> {
    let fixes = Fixes::of(log)?;
    let imu = imu_roll(log, opts.imu)?;
    let (search, latency) = match opts.fixed_latency {
        Some(l) if l.is_finite() => (None, l),
        Some(l) => return Err(super::error::LatencyOptionError::Latency(l).into()),
        None => {
            let e = estimate_latency(
                &fixes.t,
                &fixes.course,
                &fixes.gnss_speed,
                &imu.t,
                &imu.yaw_rate,
                &imu.speed,
                &opts.latency,
            )?;
            (Some(e), e.latency)
        }
    };
    Ok(Prepared {
        imu,
        fixes,
        search,
        latency,
    })
}

/// The fixes as a ride with each fix at the instant it describes,
/// `t - latency`. The speed is the wheel's at that instant where the log has
/// one (it is not delayed), else the fix's `gnss_speed` (delayed with the
/// position). Returns the ride and `offset`: log time = ride time + offset.
pub fn shifted_ride(log: &Log, fixes: &Fixes, latency: f64) -> Result<(Ride, f64), ReferenceError> {
    let wheel: Option<(Vec<f64>, Vec<f64>)> = log.column("speed").map(|v| {
        log.t()
            .iter()
            .zip(v)
            .filter(|(_, v)| v.is_finite())
            .map(|(t, v)| (*t, *v))
            .unzip()
    });
    let raw: Vec<RideRecord> = (0..fixes.t.len())
        .map(|k| {
            let t = fixes.t[k] - latency;
            let mut r = RideRecord::at(t, fixes.lat[k], fixes.lon[k]);
            r.alt = Some(fixes.alt[k]).filter(|a| a.is_finite());
            r.course = Some(fixes.course[k]).filter(|c| c.is_finite());
            r.speed = wheel
                .as_ref()
                .and_then(|(wt, wv)| interp_within(wt, wv, t))
                .or(Some(fixes.gnss_speed[k]))
                .filter(|v| v.is_finite());
            r
        })
        .collect();
    let ride = Ride::from_records(log.source(), raw, Vec::new())?;
    let offset = ride.time_origin;
    Ok((ride, offset))
}

/// The scores of a validation (what `--json` prints).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ValidationReport {
    /// Latency used, s.
    pub latency_s: f64,
    /// The search behind it (`None`: given by the user).
    pub latency_search: Option<LatencyEstimate>,
    /// IMU estimator name.
    pub imu_method: String,
    /// Its speed source.
    pub speed_source: SpeedSource,
    /// GPS roll against the IMU roll at the fixes.
    pub gps_vs_imu: Option<RollScore>,
    /// Steady-state roll against the IMU roll at the fixes.
    pub steady_vs_imu: Option<RollScore>,
    /// IMU roll against `roll_ref` at the IMU rows (simulated logs only).
    pub imu_vs_truth: Option<RollScore>,
    /// GPS roll against `roll_ref` at the fixes (simulated logs only).
    pub gps_vs_truth: Option<RollScore>,
    /// How far the rider's lean (the IMU roll) leads the balance of the
    /// IMU's yaw rate and speed: the `lean_lead` to give GPS-only rides;
    /// `None` when the search found no minimum inside its range.
    pub lean_lead: Option<LeanLead>,
}

/// A finished validation.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// The GPS estimate on the shifted fixes (its `t` from the first fix).
    pub estimate: Estimate,
    /// Log time of the estimate's `t = 0`, s.
    pub t_offset: f64,
    /// IMU roll at each estimate point, rad (NaN: none or not yet valid).
    pub roll_imu: Vec<f64>,
    /// `roll - roll_imu`, rad.
    pub roll_err: Vec<f64>,
    /// Scores.
    pub report: ValidationReport,
}

/// Validate a GPS estimator `run` against the IMU of `log`: IMU roll,
/// latency, `run` on the latency-corrected fixes, scores.
pub fn validate(
    log: &Log,
    opts: &ReferenceOptions,
    run: &mut dyn FnMut(&Ride) -> Result<Estimate, PipelineError>,
) -> Result<Validation, ReferenceError> {
    let p = prepare(log, opts)?;
    let (ride, t_offset) = shifted_ride(log, &p.fixes, p.latency)?;
    let estimate = run(&ride)?;
    let imu = &p.imu;
    let valid: Vec<f64> = imu.valid.iter().map(|&v| f64::from(u8::from(v))).collect();
    let imu_at = |t: f64| match interp_within(&imu.t, &valid, t) {
        Some(1.0) => interp_within(&imu.t, &imu.roll, t).unwrap_or(f64::NAN),
        _ => f64::NAN,
    };
    let t_log: Vec<f64> = estimate.t.iter().map(|t| t + t_offset).collect();
    let roll_imu: Vec<f64> = t_log.iter().map(|&t| imu_at(t)).collect();
    let roll_err: Vec<f64> = estimate
        .roll
        .iter()
        .zip(&roll_imu)
        .map(|(a, b)| a - b)
        .collect();
    let imu_valid: Vec<f64> = imu
        .roll
        .iter()
        .zip(&imu.valid)
        .map(|(x, v)| if *v { *x } else { f64::NAN })
        .collect();
    // The balance the IMU's own yaw rate and speed imply, at its rate.
    let balance: Vec<f64> = imu
        .speed
        .iter()
        .zip(&imu.yaw_rate)
        .map(|(v, r)| (v * r / leanest_core::G).atan())
        .collect();
    let lean_lead = estimate_lean_lead(&imu.t, &balance, &imu.t, &imu_valid, &opts.lean_lead);
    let truth = log.column("roll_ref");
    let (imu_vs_truth, gps_vs_truth) = match truth {
        Some(r) => {
            let at = |t: f64| interp_within(log.t(), r, t).unwrap_or(f64::NAN);
            let ref_imu: Vec<f64> = imu.t.iter().map(|&t| at(t)).collect();
            let ref_gps: Vec<f64> = t_log.iter().map(|&t| at(t)).collect();
            (
                RollScore::of(&imu_valid, &ref_imu),
                RollScore::of(&estimate.roll, &ref_gps),
            )
        }
        None => (None, None),
    };
    let report = ValidationReport {
        latency_s: p.latency,
        latency_search: p.search,
        imu_method: imu.method.name().to_string(),
        speed_source: imu.speed_source,
        gps_vs_imu: RollScore::of(&estimate.roll, &roll_imu),
        steady_vs_imu: RollScore::of(&estimate.roll_steady, &roll_imu),
        imu_vs_truth,
        gps_vs_truth,
        lean_lead,
    };
    Ok(Validation {
        estimate,
        t_offset,
        roll_imu,
        roll_err,
        report,
    })
}
