//! `bench imu`: every roll method and baseline on every motorcycle scenario
//! over several seeds, scored against the simulator's truth with Boniolo's
//! metrics (RMSE, peak error, ESR).
//!
//! Protocol (the same for every method):
//!
//! * each scenario x seed is simulated once at `rate_hz` with the scenario's
//!   default sensor errors (turn-on gyro biases uniform in +-1 deg/s,
//!   misalignment, scale, noise, random walk, 10 Hz bandwidth) and the ride
//!   is shared by every method;
//! * every method runs through the same streaming [`Pipeline`] a user gets
//!   from `leanest estimate imu`, with the calibration it finds (the
//!   standstills at the city's lights, the opening straight elsewhere);
//! * the first `warmup_s` seconds (the calibration straight) are not scored;
//! * the speed method and the blend use a warping polynomial fitted on
//!   `motorcycle-circles` with a seed outside the test set (the paper's
//!   steering-pad identification); `speed-ideal` shows the ideal
//!   `asin(tan(.))` for comparison, and `speed-steady` the fitted warping
//!   without the lean-lead correction (`--lean-lead 0`), `blend-steady`
//!   the blend without it;
//! * per method x scenario: mean over seeds and worst seed of each metric;
//!   the speed method is also scored against the road roll (`road_roll_ref`),
//!   which differs from the absolute roll by the bank.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::Serialize;
use thiserror::Error;

use leanest_core::roll::{lowpass_delay, LeanLeadMode, WarpingFunction};
use leanest_sim::config::SimConfig;
use leanest_sim::ride::{simulate, SimError, SimulatedRide};
use leanest_sim::scenario::{find, SCENARIOS};

use crate::evaluate::EvalError;
use leanest_pipeline::imu_pipeline::warping_fit::{FitOptions, WarpingFit, WarpingFitter};
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuError, ImuMethod, Pipeline};

pub use super::imu_score::Cell;
use super::imu_score::{score, summarise, Score};

/// How to bench.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOptions {
    /// Seeds `first_seed .. first_seed + seeds`.
    pub seeds: u64,
    /// First seed of the test set.
    pub first_seed: u64,
    /// Seed of the circles ride the warping is fitted on (outside the set).
    pub warping_seed: u64,
    /// Simulation output rate, Hz.
    pub rate_hz: f64,
    /// Seconds at the start not scored.
    pub warmup_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Scenario names (default: every `motorcycle-*`).
    pub scenarios: Vec<String>,
}

impl Default for BenchOptions {
    fn default() -> Self {
        BenchOptions {
            seeds: 3,
            first_seed: 1,
            warping_seed: 1001,
            rate_hz: 100.0,
            warmup_s: 10.0,
            threads: 2,
            scenarios: SCENARIOS
                .iter()
                .filter(|s| s.name.starts_with("motorcycle-"))
                .map(|s| s.name.to_string())
                .collect(),
        }
    }
}

/// Why the bench could not run.
#[derive(Debug, Error)]
pub enum BenchError {
    /// A scenario name is unknown.
    #[error("no scenario named '{name}'")]
    UnknownScenario {
        /// The name given.
        name: String,
    },
    /// The simulator failed.
    #[error("simulating {scenario} seed {seed}: {source}")]
    Sim {
        /// Scenario.
        scenario: String,
        /// Seed.
        seed: u64,
        /// Cause.
        source: SimError,
    },
    /// An estimator or the warping fit failed.
    #[error("{what}: {source}")]
    Imu {
        /// Which run.
        what: String,
        /// Cause.
        source: Box<ImuError>,
    },
    /// Scoring failed.
    #[error("scoring {what}: {source}")]
    Eval {
        /// Which run.
        what: String,
        /// Cause.
        source: EvalError,
    },
    /// `seeds` was 0 or `rate_hz` not positive.
    #[error("bench needs at least one seed and a positive rate")]
    Empty,
}

/// One method (as benched) and its options.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Label in the table.
    pub label: &'static str,
    /// Estimator options.
    pub options: EstimatorOptions,
    /// Give the estimator the simulated gyros' filter delay (their
    /// second-order Butterworth's `sqrt(2)/(2 pi B)`), as a user would read
    /// it off the IMU's datasheet.
    pub datasheet_delay: bool,
}

impl Entry {
    /// An entry run as its options say (no datasheet delay).
    fn new(label: &'static str, options: EstimatorOptions) -> Self {
        Entry {
            label,
            options,
            datasheet_delay: false,
        }
    }
}

/// The methods benched, given the fitted warping.
pub fn entries(fitted: WarpingFunction) -> Vec<Entry> {
    let with = |m: ImuMethod, w: WarpingFunction| EstimatorOptions {
        method: m,
        warping: w,
        ..EstimatorOptions::default()
    };
    let mut v = vec![
        Entry::new("speed", with(ImuMethod::Speed, fitted)),
        Entry::new(
            "speed-ideal",
            with(ImuMethod::Speed, WarpingFunction::Ideal),
        ),
        // The plain steady balance, to show what the learnt lead earns.
        Entry::new(
            "speed-steady",
            EstimatorOptions {
                lean_lead: LeanLeadMode::Fixed(0.0),
                ..with(ImuMethod::Speed, fitted)
            },
        ),
        // The blend with the plain balance, likewise.
        Entry::new(
            "blend-steady",
            EstimatorOptions {
                lean_lead: LeanLeadMode::Fixed(0.0),
                ..with(ImuMethod::Blend, fitted)
            },
        ),
        // The blend told the simulated gyros' filter delay.
        Entry {
            datasheet_delay: true,
            ..Entry::new("blend-delay", with(ImuMethod::Blend, fitted))
        },
    ];
    for m in ImuMethod::ALL
        .iter()
        .copied()
        .filter(|m| *m != ImuMethod::Speed)
    {
        v.push(Entry::new(m.name(), with(m, fitted)));
    }
    v
}

/// The whole benchmark.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    /// Seeds used.
    pub seeds: Vec<u64>,
    /// Warm-up, s.
    pub warmup_s: f64,
    /// Warping fit: coefficients, x_max (rad), RMS and max residual (deg).
    pub warping: WarpingSummary,
    /// Every cell, scenario-major in the order of the options.
    pub cells: Vec<Cell>,
}

/// The warping used by the speed method and the blend.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarpingSummary {
    /// Seed of the circles ride.
    pub seed: u64,
    /// Polynomial coefficients `c1, c3, ...`.
    pub coefficients: Vec<f64>,
    /// Fitted range of `|phi_tilde|`, rad.
    pub x_max: f64,
    /// RMS residual, deg.
    pub rms_deg: f64,
    /// Largest residual, deg.
    pub max_deg: f64,
    /// Segments fitted.
    pub segments: usize,
}

/// Fit the warping on a circles ride (every row of `ride` through a
/// [`WarpingFitter`]).
pub fn fit_on_ride(ride: &SimulatedRide, opts: FitOptions) -> Result<WarpingFit, ImuError> {
    let mut f = WarpingFitter::new(opts, &ride.names, &ride.scenario)?;
    let mut row = vec![0.0; ride.names.len()];
    for i in 0..ride.len() {
        for (c, col) in row.iter_mut().zip(&ride.columns) {
            *c = col[i];
        }
        f.push(row[0], &row);
    }
    f.finish()
}

/// Run `opts` over every row of `ride`; returns `(t, roll, saturated)`.
pub fn run_on_ride(
    ride: &SimulatedRide,
    opts: EstimatorOptions,
) -> Result<Vec<[f64; 3]>, ImuError> {
    let mut p = Pipeline::new(opts, &ride.names, &ride.scenario)?;
    let mut out = Vec::with_capacity(ride.len());
    let mut row = vec![0.0; ride.names.len()];
    let mut sink = |r: &[f64; 12]| -> Result<(), ImuError> {
        out.push([r[0], r[1], r[10]]);
        Ok(())
    };
    for i in 0..ride.len() {
        for (c, col) in row.iter_mut().zip(&ride.columns) {
            *c = col[i];
        }
        p.push(row[0], &row, &mut sink)?;
    }
    p.finish(&mut sink)?;
    Ok(out)
}

/// Run the benchmark; `progress` gets a line per finished ride.
pub fn run_bench(
    opts: &BenchOptions,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<BenchReport, BenchError> {
    if opts.seeds == 0 || opts.rate_hz.is_nan() || opts.rate_hz <= 0.0 {
        return Err(BenchError::Empty);
    }
    // The ride, and its gyros' filter delay (their second-order
    // Butterworth's) for the entries told it.
    let sim = |name: &str, seed: u64| -> Result<(SimulatedRide, f64), BenchError> {
        let sc = find(name).ok_or_else(|| BenchError::UnknownScenario {
            name: name.to_string(),
        })?;
        let cfg = SimConfig::for_scenario(sc);
        let ride = simulate(sc, &cfg, seed, opts.rate_hz, &mut |_| ()).map_err(|source| {
            BenchError::Sim {
                scenario: name.to_string(),
                seed,
                source,
            }
        })?;
        Ok((ride, lowpass_delay(cfg.sensors.gyro.bandwidth, 2)))
    };
    for s in &opts.scenarios {
        find(s).ok_or_else(|| BenchError::UnknownScenario { name: s.clone() })?;
    }
    let (circles, _) = sim("motorcycle-circles", opts.warping_seed)?;
    let fit = fit_on_ride(&circles, FitOptions::default()).map_err(|source| BenchError::Imu {
        what: format!(
            "warping fit on motorcycle-circles seed {}",
            opts.warping_seed
        ),
        source: Box::new(source),
    })?;
    drop(circles);
    progress(&format!(
        "warping fitted on motorcycle-circles seed {}: {} segments, RMS {:.2} deg",
        opts.warping_seed,
        fit.segments.len(),
        fit.rms.to_degrees()
    ));
    let list = entries(fit.warping());
    let seeds: Vec<u64> = (opts.first_seed..opts.first_seed + opts.seeds).collect();
    let jobs: Vec<(usize, u64)> = (0..opts.scenarios.len())
        .flat_map(|i| seeds.iter().map(move |&s| (i, s)))
        .collect();
    type JobOut = Vec<(String, String, Score)>;
    let results: Mutex<Vec<Option<Result<JobOut, BenchError>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    let work = || loop {
        let k = next.fetch_add(1, Ordering::SeqCst);
        let Some(&(i, seed)) = jobs.get(k) else { break };
        let name = &opts.scenarios[i];
        let r = (|| -> Result<JobOut, BenchError> {
            let (ride, delay) = sim(name, seed)?;
            let what = |l: &str| format!("{l} on {name} seed {seed}");
            let mut out = Vec::new();
            for e in &list {
                let options = EstimatorOptions {
                    gyro_delay: if e.datasheet_delay { delay } else { 0.0 },
                    ..e.options
                };
                let est = run_on_ride(&ride, options).map_err(|source| BenchError::Imu {
                    what: what(e.label),
                    source: Box::new(source),
                })?;
                let mut refs = vec!["roll_ref"];
                if e.label == "speed" && ride.column("road_roll_ref").is_some() {
                    refs.push("road_roll_ref");
                }
                for r in refs {
                    let s = score(&ride, &est, r, opts.warmup_s).map_err(|source| {
                        BenchError::Eval {
                            what: what(e.label),
                            source,
                        }
                    })?;
                    out.push((e.label.to_string(), r.to_string(), s));
                }
            }
            Ok(out)
        })();
        progress(&format!("{name} seed {seed} done"));
        if let Ok(mut g) = results.lock() {
            g[k] = Some(r);
        }
    };
    std::thread::scope(|s| {
        for _ in 1..opts.threads.max(1) {
            s.spawn(work);
        }
        work();
    });
    let results = results.into_inner().unwrap_or_default();
    let mut per: Vec<Vec<(String, String, Score)>> = Vec::new();
    for r in results.into_iter().flatten() {
        per.push(r?);
    }
    let mut cells = Vec::new();
    for (i, name) in opts.scenarios.iter().enumerate() {
        let rides: Vec<&JobOut> = jobs
            .iter()
            .zip(&per)
            .filter(|((j, _), _)| *j == i)
            .map(|(_, o)| o)
            .collect();
        let Some(first) = rides.first() else { continue };
        for (label, reference, _) in first.iter() {
            let s: Vec<Score> = rides
                .iter()
                .filter_map(|o| {
                    o.iter()
                        .find(|(l, r, _)| l == label && r == reference)
                        .map(|x| x.2)
                })
                .collect();
            cells.push(summarise(name, label, reference, &s));
        }
    }
    Ok(BenchReport {
        seeds,
        warmup_s: opts.warmup_s,
        warping: WarpingSummary {
            seed: opts.warping_seed,
            coefficients: fit
                .polynomial
                .coefficients
                .iter()
                .copied()
                .filter(|c| *c != 0.0)
                .collect(),
            x_max: fit.polynomial.x_max,
            rms_deg: fit.rms.to_degrees(),
            max_deg: fit.max_abs.to_degrees(),
            segments: fit.segments.len(),
        },
        cells,
    })
}
