//! Benchmark: roll and road-plane accelerations from GPS only (Zignoli 2025)
//! on the simulated bicycle scenarios, optimal control against the steady
//! baseline, scored at every 1 Hz fix against the simulator's truth.
//!
//! Both use the receiver's Doppler course for the curvature
//! ([`estimate_with_courses`]). A fix describes the antenna `latency` s
//! before its time stamp (0.2 s for the simulated bicycle receiver, as
//! Zignoli realigned ~0.9 s against the phone's IMU): the estimate at a fix
//! is scored against the truth at the instant the fix describes.

use std::time::Instant;

use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use leanest_track::clothoid::CourseFitConfig;
use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, Method};
use leanest_track::ocp::Params;
use leanest_track::ride::{Ride, RideRecord};

/// One scenario, seed and method.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GpsScore {
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// `ocp` or `steady`.
    pub method: String,
    /// Roll RMSE against `roll_ref`, degrees.
    pub roll_rmse_deg: f64,
    /// acc_long RMSE against `acc_long_ref`, g.
    pub acc_long_rmse_g: f64,
    /// acc_lat RMSE against `acc_lat_ref`, g.
    pub acc_lat_rmse_g: f64,
    /// Wall time of the estimate per km of ride, s/km.
    pub seconds_per_km: f64,
    /// Solver iterations (0 for steady).
    pub iterations: usize,
    /// Whether the solver converged (true for steady).
    pub converged: bool,
}

/// Why a benchmark run failed.
#[derive(Debug, thiserror::Error)]
pub enum GpsBenchError {
    /// Unknown scenario name.
    #[error("unknown scenario {0}")]
    Scenario(String),
    /// The simulator failed.
    #[error("simulation: {0}")]
    Sim(String),
    /// The ride could not be built from the fixes.
    #[error("ride: {0}")]
    Ride(String),
    /// The estimate failed.
    #[error("estimate: {0}")]
    Estimate(String),
}

fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64).sqrt()
}

/// Simulate `scenario` with `seed` at 10 Hz and score both methods.
pub fn run_one(scenario: &str, seed: u64, params: &Params) -> Result<Vec<GpsScore>, GpsBenchError> {
    let sc = find(scenario).ok_or_else(|| GpsBenchError::Scenario(scenario.into()))?;
    let cfg = SimConfig::for_scenario(sc);
    let rate = 10.0;
    let lag = (cfg.sensors.gnss.latency * rate).round() as usize;
    let sim = simulate(sc, &cfg, seed, rate, &mut |_| {})
        .map_err(|e| GpsBenchError::Sim(e.to_string()))?;
    let col = |n: &str| {
        sim.column(n)
            .ok_or_else(|| GpsBenchError::Sim(format!("no column {n}")))
    };
    let (t, lat, lon, alt, gs) = (
        col("t")?,
        col("lat")?,
        col("lon")?,
        col("alt")?,
        col("gnss_speed")?,
    );
    let (roll_ref, ax_ref, ay_ref, dist) = (
        col("roll_ref")?,
        col("acc_long_ref")?,
        col("acc_lat_ref")?,
        col("distance_ref")?,
    );
    let course = col("course")?;
    let rows: Vec<usize> = (lag..t.len())
        .filter(|&i| lat[i].is_finite() && lon[i].is_finite())
        .collect();
    if rows.is_empty() {
        return Err(GpsBenchError::Sim("no GNSS fix".into()));
    }
    let raw: Vec<RideRecord> = rows
        .iter()
        .map(|&i| RideRecord {
            alt: alt[i].is_finite().then_some(alt[i]),
            speed: gs[i].is_finite().then_some(gs[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    let ride = Ride::from_records(scenario, raw, vec![])
        .map_err(|e| GpsBenchError::Ride(e.to_string()))?;
    let course_fix: Vec<f64> = rows.iter().map(|&i| course[i]).collect();
    if ride.records.len() != rows.len() {
        return Err(GpsBenchError::Ride(format!(
            "the cleaner changed the fixes: {:?}",
            ride.repairs
        )));
    }
    let km = dist.last().copied().unwrap_or(0.0) / 1000.0;
    let mut out = Vec::new();
    for (method, name) in [(Method::Ocp, "ocp"), (Method::Steady, "steady")] {
        let t0 = Instant::now();
        let courses = Courses {
            course: &course_fix,
            config: CourseFitConfig {
                speed_sigma: cfg.sensors.gnss.speed_sigma,
                ..CourseFitConfig::default()
            },
        };
        let est = estimate_with_courses(
            &ride,
            courses,
            method,
            FitMethod::default(),
            0.5,
            params,
            &mut |_, _| {},
        )
        .map_err(|e| GpsBenchError::Estimate(e.to_string()))?;
        let secs = t0.elapsed().as_secs_f64();
        // The cleaned ride keeps the fixes in order; match them to rows by time.
        let t_first = t[rows[0]];
        let idx: Vec<usize> = est
            .t
            .iter()
            .filter_map(|&te| {
                rows.iter()
                    .copied()
                    .find(|&i| (t[i] - t_first - te).abs() < 1e-6)
            })
            .collect();
        if idx.len() != est.t.len() {
            return Err(GpsBenchError::Ride(
                "cleaned fixes do not match the simulated rows".into(),
            ));
        }
        // Truth at the instant each fix describes.
        let pick = |c: &[f64]| idx.iter().map(|&i| c[i - lag]).collect::<Vec<f64>>();
        let g = leanest_core::G;
        out.push(GpsScore {
            scenario: scenario.into(),
            seed,
            method: name.into(),
            roll_rmse_deg: rmse(&est.roll, &pick(roll_ref)).to_degrees(),
            acc_long_rmse_g: rmse(&est.acc_long, &pick(ax_ref)) / g,
            acc_lat_rmse_g: rmse(&est.acc_lat, &pick(ay_ref)) / g,
            seconds_per_km: secs / km.max(1e-9),
            iterations: est.convergence.map_or(0, |c| c.iterations),
            converged: est.convergence.is_none_or(|c| c.converged),
        });
    }
    Ok(out)
}

/// Markdown table of `scores`.
pub fn table(scores: &[GpsScore]) -> String {
    let mut s = String::from(
        "| scenario | seed | method | roll RMSE deg | acc_long RMSE g | acc_lat RMSE g | s/km | iterations |\n|---|---:|---|---:|---:|---:|---:|---:|\n",
    );
    for r in scores {
        s.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.3} | {:.3} | {:.3} | {}{} |\n",
            r.scenario,
            r.seed,
            r.method,
            r.roll_rmse_deg,
            r.acc_long_rmse_g,
            r.acc_lat_rmse_g,
            r.seconds_per_km,
            r.iterations,
            if r.converged { "" } else { " (not converged)" }
        ));
    }
    s
}
