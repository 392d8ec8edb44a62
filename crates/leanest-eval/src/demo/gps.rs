//! The bicycle half of the demo: roll and road-plane accelerations from the
//! simulated ride's GNSS fixes alone (Zignoli's method and the steady
//! baseline), scored against the simulator's truth.
//!
//! Time base: the estimate's `t` starts at 0 at the first fix, and a fix
//! logged at simulator time `t_i` describes the antenna at `t_i - latency`.
//! The estimate is written on the simulator's clock at the instant each fix
//! describes, `t = t_est + t_first_fix - latency`, so the report and the
//! scores compare it with the truth of that instant.

use super::DemoError;
use crate::evaluate::{evaluate, EvalOptions, Evaluation};
use leanest_io::log::Log;
use leanest_io::ride::{Ride, RideRecord};
use leanest_sim::config::SimConfig;
use leanest_sim::ride::SimulatedRide;
use leanest_track::clothoid::{CourseFitConfig, FitMethod};
use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
use leanest_track::ocp::Params;
use std::time::Instant;

/// One GPS estimate of the simulated ride.
pub struct GpsRun {
    /// `ocp` or `steady`.
    pub method: &'static str,
    /// The estimate on the simulator's clock (see the module docs).
    pub est: Log,
    /// Its scores against the ride's truth.
    pub eval: Evaluation,
    /// Wall time of the estimate, s.
    pub seconds: f64,
    /// Solver iterations and whether it converged (OCP only).
    pub solver: Option<(usize, bool)>,
    /// Warnings of the estimator.
    pub warnings: Vec<String>,
}

/// The fixes of `sim` as a ride (their own time stamps) and the receiver's
/// course at each.
fn fixes(sim: &SimulatedRide) -> Result<(Ride, Vec<f64>), DemoError> {
    let col = |n: &str| {
        sim.column(n).ok_or_else(|| DemoError::Column {
            name: n.to_string(),
        })
    };
    let (t, lat, lon, alt) = (col("t")?, col("lat")?, col("lon")?, col("alt")?);
    let (speed, course) = (col("gnss_speed")?, col("course")?);
    let mut raw = Vec::new();
    let mut cog = Vec::new();
    for i in 0..t.len() {
        if lat[i].is_finite() && lon[i].is_finite() {
            raw.push(RideRecord {
                alt: alt[i].is_finite().then_some(alt[i]),
                speed: speed[i].is_finite().then_some(speed[i]),
                ..RideRecord::at(t[i], lat[i], lon[i])
            });
            cog.push(course[i]);
        }
    }
    let n = raw.len();
    let ride = Ride::from_records(sim.scenario.as_str(), raw, vec![])?;
    // The cleaner may drop a fix (none expected from the simulator); the
    // course must stay one per kept record.
    if ride.records.len() != n {
        return Err(DemoError::Cleaner(ride.repairs));
    }
    Ok((ride, cog))
}

/// Run each of `methods` on the fixes of `sim` and score it against
/// `truth` (the ride's own log); `warmup` s at the start are not scored.
pub fn run(
    sim: &SimulatedRide,
    cfg: &SimConfig,
    truth: &Log,
    methods: &[GpsMethod],
    warmup: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<GpsRun>, DemoError> {
    let (ride, course) = fixes(sim)?;
    let t0 = ride.time_origin - cfg.sensors.gnss.latency;
    let params = Params::default();
    let mut out = Vec::new();
    for (k, &method) in methods.iter().enumerate() {
        let name = match method {
            GpsMethod::Ocp => "ocp",
            GpsMethod::Steady => "steady",
        };
        let started = Instant::now();
        let courses = Courses {
            course: &course,
            // The receiver as simulated: its noise and where it sits.
            config: CourseFitConfig {
                speed_sigma: cfg.sensors.gnss.speed_sigma,
                antenna: crate::bench::gps::simulated_antenna(cfg),
                ..CourseFitConfig::default()
            },
        };
        let share = 1.0 / methods.len() as f64;
        let est = estimate_with_courses(
            &ride,
            courses,
            method,
            FitMethod::default(),
            0.5,
            &params,
            &mut |_, done| progress((k as f64 + done) * share),
        )
        .map_err(|source| DemoError::Estimate {
            method: name,
            scenario: sim.scenario.clone(),
            source,
        })?;
        let seconds = started.elapsed().as_secs_f64();
        let log =
            leanest_pipeline::gps::to_log(&est, t0, &format!("{}-gps-{name}.csv", sim.scenario))?;
        let eval = evaluate(&log, truth, &EvalOptions { warmup })?;
        out.push(GpsRun {
            method: name,
            est: log,
            eval,
            seconds,
            solver: est.convergence.map(|c| (c.iterations, c.converged)),
            warnings: est.warnings.clone(),
        });
    }
    Ok(out)
}
