//! The lean lead (and smoothing) of the benchmark's `-lead` rows, measured
//! as a user would:
//! once, on a separate ride of the same rider logged with an IMU
//! (`estimate gps --reference imu`, [`crate::gps_reference`]), then passed
//! to the GPS-only rides.
//!
//! The simulated rider leans 0.15 s ahead of the balance and smooths the
//! lean over 0.12 s (the scenario's settings). On a descent the IMU reads
//! a shorter lead than on the flat: the body's yaw rate, which the IMU's
//! balance uses, is not the path's heading rate there. On a slope `sigma`
//! a leaning body's yaw differs from the heading by
//! `asin(tan(phi) tan(sigma))`, whose rate follows the roll rate and so
//! looks like a shorter lead.

use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use leanest_track::clothoid::{CourseFitConfig, FitMethod};
use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
use leanest_track::ocp::Params;

use super::gps::GpsBenchError;
use crate::gps_reference::{validate, LeanLead, ReferenceOptions};
use leanest_io::log::Log;

/// IMU rate of the calibration ride, Hz (a phone logs 100-500 Hz).
const IMU_RATE: f64 = 100.0;

/// Simulate `scenario` with `seed` at the IMU rate, run the phone
/// validation path (the steady method, no lead) and return the lean lead
/// and smoothing it measures. `fit` as in [`super::gps::run_one_dump`].
pub fn calibrate_lean_lead(
    scenario: &str,
    seed: u64,
    fit: &CourseFitConfig,
) -> Result<LeanLead, GpsBenchError> {
    let sc = find(scenario).ok_or_else(|| GpsBenchError::Scenario {
        name: scenario.into(),
    })?;
    let cfg = SimConfig::for_scenario(sc);
    let sim = simulate(sc, &cfg, seed, IMU_RATE, &mut |_| {})?;
    let log = Log::from_columns(scenario, sim.names, sim.columns)?;
    let mut opts = ReferenceOptions::default();
    // The latency search compares headings at the antenna, which sits this
    // far ahead of the rear contact point.
    opts.latency.antenna_ahead = cfg.sensors.mount.gnss_lever_arm[0];
    let config = super::gps::simulated_course_fit(&cfg, fit);
    let params = Params::default();
    let v = validate(&log, &opts, &mut |ride| {
        let course = ride.courses();
        let courses = Courses {
            course: &course,
            config,
        };
        estimate_with_courses(
            ride,
            courses,
            GpsMethod::Steady,
            FitMethod::default(),
            0.5,
            &params,
            &mut |_, _| {},
        )
    })
    .map_err(GpsBenchError::Calibration)?;
    v.report
        .lean_lead
        .ok_or_else(|| GpsBenchError::NoLeadMinimum {
            scenario: scenario.to_string(),
            seed,
        })
}
