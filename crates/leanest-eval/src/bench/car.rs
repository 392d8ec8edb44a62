//! Benchmark: every car slope/bank method on every car scenario, over
//! several seeds, with the metrics of issue 5.
//!
//! Per ride and method, after the opening calibration window
//! ([`SCORE_FROM`] s):
//!
//! * RMSE and peak error of slope and bank (degrees);
//! * chattering: total variation of the estimate per second,
//!   `sum |x[k] - x[k-1]| / T` (deg/s), beside the truth's own;
//! * convergence time from a wrong initial state (slope +5 deg, speed
//!   +2 m/s): the first time after which the wrong-start
//!   estimate stays within [`BAND_DEG`] of the right-start one (same ride,
//!   same noise) for [`HOLD`] s. Comparing the two runs isolates the
//!   observer's forgetting of its initial state from its noise floor.

use crate::evaluate::Metrics;
use leanest_core::observer::{CarMethod, CarModel, Tuning};
use leanest_pipeline::car::{run_observer, CarError};
use leanest_sim::car::{self, CAR_SCENARIOS};
use serde::Serialize;

/// Scoring starts here (after the calibration straight), s.
pub const SCORE_FROM: f64 = 10.0;
/// Convergence band between wrong-start and right-start slope, degrees.
pub const BAND_DEG: f64 = 0.5;
/// How long the error must stay in the band, s.
pub const HOLD: f64 = 5.0;

/// Why a car estimate or bench failed.
#[derive(Debug, thiserror::Error)]
pub enum CarBenchError {
    /// A column the estimator needs is missing.
    #[error("the log has no column '{0}' (a car log needs t, wheel_speed_fl/fr/rl/rr, drive_torque, acc_x, acc_y, gyro_x, gyro_z)")]
    Missing(&'static str),
    /// The vehicle parameters are unusable.
    #[error("vehicle parameters are not usable (a mass, radius or stiffness is not positive)")]
    Model,
    /// The estimate failed.
    #[error(transparent)]
    Estimate(#[from] CarError),
    /// The simulation failed.
    #[error(transparent)]
    Sim(#[from] car::CarSimError),
    /// Nothing to score.
    #[error("nothing to score in {scenario}")]
    Empty {
        /// The ride's scenario.
        scenario: String,
    },
}

pub use leanest_pipeline::car::{CarTrace, TRACE_COLUMNS};

/// Run `method` over columns fetched by `get` (log or ride): the
/// observer run of [`leanest_pipeline::car::run_observer`].
pub fn estimate<'a>(
    get: &dyn Fn(&str) -> Option<&'a [f64]>,
    model: CarModel,
    method: CarMethod,
    tuning: Tuning,
    wrong_start: bool,
) -> Result<CarTrace, CarBenchError> {
    Ok(run_observer(get, model, method, tuning, wrong_start)?)
}

/// Total variation per second of `x` over `t` (same unit as `x` per s).
pub fn chattering(t: &[f64], x: &[f64]) -> f64 {
    let tv: f64 = x
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|d| d.is_finite())
        .sum();
    let span = match (t.first(), t.last()) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => return 0.0,
    };
    tv / span
}

/// First time after which `|err| <= band` for `hold` s, or NaN.
pub fn convergence_time(t: &[f64], err: &[f64], band: f64, hold: f64) -> f64 {
    let mut start = f64::NAN;
    for (&ti, &e) in t.iter().zip(err) {
        if e.abs() <= band {
            if start.is_nan() {
                start = ti;
            }
            if ti - start >= hold {
                return start - t.first().copied().unwrap_or(0.0);
            }
        } else {
            start = f64::NAN;
        }
    }
    f64::NAN
}

/// Scores of one method on one ride.
#[derive(Debug, Clone, Serialize)]
pub struct CarScore {
    /// Scenario.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Method name.
    pub method: String,
    /// Slope RMSE, deg.
    pub slope_rmse: f64,
    /// Slope peak error, deg.
    pub slope_peak: f64,
    /// Bank RMSE, deg.
    pub bank_rmse: f64,
    /// Bank peak error, deg.
    pub bank_peak: f64,
    /// Slope total variation per second, deg/s.
    pub slope_chatter: f64,
    /// Bank total variation per second, deg/s.
    pub bank_chatter: f64,
    /// Truth slope total variation per second, deg/s.
    pub slope_chatter_ref: f64,
    /// Truth bank total variation per second, deg/s.
    pub bank_chatter_ref: f64,
    /// Slope convergence time from a wrong start, s (NaN: never).
    pub convergence: f64,
    /// Share of scored samples flagged valid.
    pub valid_share: f64,
}

/// Score one method on one simulated ride.
pub fn score(
    ride: &leanest_sim::ride::SimulatedRide,
    model: CarModel,
    method: CarMethod,
    tuning: Tuning,
) -> Result<CarScore, CarBenchError> {
    let get = |n: &str| ride.column(n);
    let tr = estimate(&get, model, method, tuning, false)?;
    let wrong = estimate(&get, model, method, tuning, true)?;
    let deg = 180.0 / std::f64::consts::PI;
    let need = |n: &'static str| ride.column(n).ok_or(CarBenchError::Missing(n));
    let (slope_ref, bank_ref) = (need("slope_ref")?, need("bank_ref")?);
    let from = tr.t.partition_point(|&t| t < SCORE_FROM);
    let err = |est: &[f64], r: &[f64]| -> Vec<f64> {
        est[from..]
            .iter()
            .zip(&r[from..])
            .map(|(e, r)| e - r)
            .collect()
    };
    let es = err(&tr.slope, slope_ref);
    let eb = err(&tr.bank, bank_ref);
    let ms = Metrics::from_errors(&es, &slope_ref[from..]).map_err(|_| CarBenchError::Empty {
        scenario: ride.scenario.clone(),
    })?;
    let mb = Metrics::from_errors(&eb, &bank_ref[from..]).map_err(|_| CarBenchError::Empty {
        scenario: ride.scenario.clone(),
    })?;
    let ts = &tr.t[from..];
    let ew: Vec<f64> = wrong
        .slope
        .iter()
        .zip(&tr.slope)
        .map(|(e, r)| e - r)
        .collect();
    let valid_share = tr.valid[from..].iter().sum::<f64>() / tr.valid[from..].len().max(1) as f64;
    Ok(CarScore {
        scenario: ride.scenario.clone(),
        seed: ride.seed,
        method: method.name().to_string(),
        slope_rmse: ms.rmse * deg,
        slope_peak: ms.peak * deg,
        bank_rmse: mb.rmse * deg,
        bank_peak: mb.peak * deg,
        slope_chatter: chattering(ts, &tr.slope[from..]) * deg,
        bank_chatter: chattering(ts, &tr.bank[from..]) * deg,
        slope_chatter_ref: chattering(ts, &slope_ref[from..]) * deg,
        bank_chatter_ref: chattering(ts, &bank_ref[from..]) * deg,
        convergence: convergence_time(&wrong.t, &ew, BAND_DEG.to_radians(), HOLD),
        valid_share,
    })
}

/// Every method on every car scenario for seeds `1..=seeds`.
pub fn run(
    seeds: u64,
    rate: f64,
    tuning: Tuning,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Vec<CarScore>, CarBenchError> {
    let mut out = Vec::new();
    let total = (CAR_SCENARIOS.len() as u64 * seeds).max(1) as f64;
    let mut done = 0.0;
    for sc in CAR_SCENARIOS {
        let cfg = car::config_for(sc, None)?;
        let model = cfg.vehicle.model();
        for seed in 1..=seeds {
            progress(sc.name, done / total);
            let ride = car::simulate(sc, &cfg, seed, rate, &mut |_| {})?;
            for m in CarMethod::ALL {
                out.push(score(&ride, model, m, tuning)?);
            }
            done += 1.0;
        }
    }
    progress("done", 1.0);
    Ok(out)
}

/// Mean of each score over seeds, per scenario and method, in run order.
pub fn summarise(scores: &[CarScore]) -> Vec<CarScore> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for s in scores {
        let k = (s.scenario.clone(), s.method.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(sc, m)| {
            let g: Vec<&CarScore> = scores
                .iter()
                .filter(|s| s.scenario == sc && s.method == m)
                .collect();
            let n = g.len().max(1) as f64;
            let mean = |f: &dyn Fn(&CarScore) -> f64| g.iter().map(|s| f(s)).sum::<f64>() / n;
            let max =
                |f: &dyn Fn(&CarScore) -> f64| g.iter().map(|s| f(s)).fold(f64::NAN, f64::max);
            CarScore {
                scenario: sc,
                seed: g.len() as u64,
                method: m,
                slope_rmse: mean(&|s| s.slope_rmse),
                slope_peak: max(&|s| s.slope_peak),
                bank_rmse: mean(&|s| s.bank_rmse),
                bank_peak: max(&|s| s.bank_peak),
                slope_chatter: mean(&|s| s.slope_chatter),
                bank_chatter: mean(&|s| s.bank_chatter),
                slope_chatter_ref: mean(&|s| s.slope_chatter_ref),
                bank_chatter_ref: mean(&|s| s.bank_chatter_ref),
                // NaN (never converged) in any seed makes the mean NaN: shown as "never".
                convergence: mean(&|s| s.convergence),
                valid_share: mean(&|s| s.valid_share),
            }
        })
        .collect()
}

/// Markdown table of summarised scores (`seed` holds the seed count).
pub fn markdown(summary: &[CarScore]) -> String {
    let mut s = String::from(
        "| scenario | method | slope RMSE deg | slope peak deg | bank RMSE deg | bank peak deg | slope TV deg/s (truth) | bank TV deg/s (truth) | convergence s | valid |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in summary {
        let conv = if r.convergence.is_finite() {
            format!("{:.2}", r.convergence)
        } else {
            "never".to_string()
        };
        s.push_str(&format!(
            "| {} | {} | {:.3} | {:.2} | {:.3} | {:.2} | {:.3} ({:.3}) | {:.3} ({:.3}) | {} | {:.0} % |\n",
            r.scenario,
            r.method,
            r.slope_rmse,
            r.slope_peak,
            r.bank_rmse,
            r.bank_peak,
            r.slope_chatter,
            r.slope_chatter_ref,
            r.bank_chatter,
            r.bank_chatter_ref,
            conv,
            100.0 * r.valid_share
        ));
    }
    s
}
