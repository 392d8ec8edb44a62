//! The demo's work, apart from its printing: the summary of a simulated
//! ride, the GPS estimates of the bicycle ride scored against its truth
//! ([`gps::run`]), the blend on the country ride ([`country_blend`]) and
//! the tables the command prints.

pub mod gps;

use leanest_io::log::{Log, LogError};
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuError, ImuMethod};
use leanest_sim::ride::{SimError, SimulatedRide};
use leanest_track::ocp::pipeline::PipelineError;
use leanest_track::ride::RideError;
use serde::Serialize;

use crate::bench::imu::{fit_on_ride, run_on_ride, BenchOptions};
use crate::evaluate::{evaluate, EvalError, EvalOptions, Evaluation};

/// Why a part of the demo failed.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// The simulated ride lacks a column.
    #[error("no column {name}")]
    Column {
        /// The column.
        name: String,
    },
    /// The ride cleaner dropped simulated fixes (their repairs).
    #[error("the ride cleaner changed the simulated fixes: {0:?}")]
    Cleaner(Vec<leanest_track::ride::Repair>),
    /// A GPS estimate failed.
    #[error("GPS estimate ({method}) of {scenario}")]
    Estimate {
        /// `ocp` or `steady`.
        method: &'static str,
        /// The ride's scenario.
        scenario: String,
        /// What the pipeline said.
        source: PipelineError,
    },
    /// No scenario of that name.
    #[error("no scenario named '{name}'")]
    Scenario {
        /// The name looked for.
        name: String,
    },
    /// The simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The IMU pipeline failed.
    #[error(transparent)]
    Imu(#[from] ImuError),
    /// A ride could not be made from the fixes.
    #[error(transparent)]
    Ride(#[from] RideError),
    /// A log could not be built.
    #[error(transparent)]
    Log(#[from] LogError),
    /// Scoring failed.
    #[error(transparent)]
    Eval(#[from] EvalError),
}

/// The blend on the country ride, scored against its truth.
#[derive(Debug, Clone)]
pub struct CountryBlend {
    /// The estimate (`t`, `roll`), named `source`.
    pub est: Log,
    /// The ride's own log (its truth).
    pub truth: Log,
    /// The scores.
    pub eval: Evaluation,
    /// The options the blend ran with (its warping fitted on circles).
    pub opts: EstimatorOptions,
}

/// Fit the warping on `motorcycle-circles` with `bench.warping_seed`, run
/// the blend with it on `country` and score it after `bench.warmup_s`;
/// `source` names the estimate, `truth_source` the truth.
pub fn country_blend(
    country: &SimulatedRide,
    bench: &BenchOptions,
    source: &str,
    truth_source: &str,
) -> Result<CountryBlend, DemoError> {
    let circles =
        leanest_sim::scenario::find("motorcycle-circles").ok_or_else(|| DemoError::Scenario {
            name: "motorcycle-circles".into(),
        })?;
    let circles_ride = leanest_sim::ride::simulate(
        circles,
        &leanest_sim::config::SimConfig::for_scenario(circles),
        bench.warping_seed,
        100.0,
        &mut |_| {},
    )?;
    let fit = fit_on_ride(&circles_ride, Default::default())?;
    let opts = EstimatorOptions {
        method: ImuMethod::Blend,
        warping: fit.warping(),
        ..Default::default()
    };
    let rows = run_on_ride(country, opts)?;
    let mut est = Log::new(source, rows.iter().map(|r| r[0]).collect())?;
    est.push_column("roll", rows.iter().map(|r| r[1]).collect())?;
    let truth = Log::from_columns(truth_source, country.names.clone(), country.columns.clone())?;
    let eval = evaluate(
        &est,
        &truth,
        &EvalOptions {
            warmup: bench.warmup_s,
        },
    )?;
    Ok(CountryBlend {
        est,
        truth,
        eval,
        opts,
    })
}

/// The GPS scores of the bicycle ride, one row per method.
pub fn gps_table(scenario: &str, runs: &[gps::GpsRun]) -> String {
    let g = leanest_core::G;
    let metric = |r: &gps::GpsRun, c: &str| r.eval.get(c).and_then(|p| p.metrics);
    let mut s = String::from(
        "| scenario | method | roll RMSE deg | roll peak deg | acc_long RMSE g | acc_lat RMSE g | fixes | time s | iterations |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in runs {
        let roll = metric(r, "roll");
        let f =
            |m: Option<f64>, k: f64, p: usize| m.map_or("-".into(), |v| format!("{:.*}", p, v * k));
        s.push_str(&format!(
            "| {scenario} | {} | {} | {} | {} | {} | {} | {:.2} | {} |\n",
            r.method,
            f(roll.as_ref().map(|m| m.rmse), 1.0, 2),
            f(roll.as_ref().map(|m| m.peak), 1.0, 1),
            f(metric(r, "acc_long").map(|m| m.rmse), 1.0 / g, 3),
            f(metric(r, "acc_lat").map(|m| m.rmse), 1.0 / g, 3),
            r.est.len(),
            r.seconds,
            match r.solver {
                Some((n, true)) => n.to_string(),
                Some((n, false)) => format!("{n} (not converged)"),
                None => "-".into(),
            }
        ));
    }
    s
}

/// What a ride was like, from its truth columns.
#[derive(Debug, Clone, Serialize)]
pub struct RideSummary {
    /// Scenario.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Rows.
    pub rows: usize,
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Mean speed, m/s.
    pub mean_speed: f64,
    /// Top speed, m/s.
    pub max_speed: f64,
    /// Largest lean either way, degrees.
    pub max_lean_deg: f64,
    /// Largest roll rate, degrees/s.
    pub max_roll_rate_deg_s: f64,
    /// Largest lateral acceleration, g.
    pub max_lateral_g: f64,
    /// Hardest braking, g.
    pub max_braking_g: f64,
    /// Steepest slope either way, %.
    pub max_slope_pct: f64,
    /// Largest bank either way, degrees.
    pub max_bank_deg: f64,
    /// GNSS fixes in the log.
    pub gnss_fixes: usize,
}

fn max_abs(x: Option<&[f64]>) -> f64 {
    x.unwrap_or(&[])
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

impl RideSummary {
    /// Summarise `ride`.
    pub fn of(ride: &SimulatedRide) -> RideSummary {
        let g = leanest_core::G;
        let t = ride.column("t").unwrap_or(&[]);
        let duration_s = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
        let distance_m = ride
            .column("distance_ref")
            .and_then(|d| d.last().copied())
            .unwrap_or(0.0);
        let braking = ride
            .column("acc_long_ref")
            .unwrap_or(&[])
            .iter()
            .fold(0.0f64, |m, a| m.max(-a));
        RideSummary {
            scenario: ride.scenario.clone(),
            seed: ride.seed,
            rows: ride.len(),
            duration_s,
            distance_m,
            mean_speed: if duration_s > 0.0 {
                distance_m / duration_s
            } else {
                0.0
            },
            max_speed: max_abs(ride.column("speed_ref")),
            max_lean_deg: max_abs(ride.column("roll_ref")).to_degrees(),
            max_roll_rate_deg_s: max_abs(ride.column("gyro_x_ref")).to_degrees(),
            max_lateral_g: max_abs(ride.column("acc_lat_ref")) / g,
            max_braking_g: braking / g,
            max_slope_pct: max_abs(ride.column("slope_ref")).tan() * 100.0,
            max_bank_deg: max_abs(ride.column("bank_ref")).to_degrees(),
            gnss_fixes: ride
                .column("lat")
                .unwrap_or(&[])
                .iter()
                .filter(|v| v.is_finite())
                .count(),
        }
    }

    /// A few human lines.
    pub fn to_text(&self) -> String {
        format!(
            "{} (seed {}): {:.0} s, {:.2} km, speed {:.1} m/s mean / {:.1} max, lean up to {:.1} deg \
             (roll rate {:.0} deg/s), lateral {:.2} g, braking {:.2} g, slope up to {:.1} %, bank up to {:.1} deg, \
             {} GNSS fixes",
            self.scenario,
            self.seed,
            self.duration_s,
            self.distance_m / 1000.0,
            self.mean_speed,
            self.max_speed,
            self.max_lean_deg,
            self.max_roll_rate_deg_s,
            self.max_lateral_g,
            self.max_braking_g,
            self.max_slope_pct,
            self.max_bank_deg,
            self.gnss_fixes
        )
    }
}

/// The headline table of the IMU benchmark (RMSE / peak per method and scenario).
pub fn headline(markdown: &str) -> &str {
    markdown
        .split("\nEvery metric")
        .next()
        .unwrap_or(markdown)
        .trim()
}
