//! Benchmark: roll and road-plane accelerations from GPS only (Zignoli 2025)
//! on the simulated bicycle scenarios, optimal control against the steady
//! baseline, scored at every 1 Hz fix against the simulator's truth.
//!
//! The `-lead` rows read both methods' roll a lean lead ahead along the
//! path ([`Params::lean_lead`]) and smooth the steady one as the rider does
//! ([`Params::lean_smoothing`]; the OCP's pendulum smooths its own), both
//! measured with the IMU of a separate calibration ride
//! ([`super::gps_lead`]).
//!
//! Both use the receiver's Doppler course for the curvature
//! ([`estimate_with_courses`]). A fix describes the antenna `latency` s
//! before its time stamp (0.2 s for the simulated bicycle receiver, as
//! Zignoli realigned ~0.9 s against the phone's IMU): the estimate at a fix
//! is scored against the truth at the instant the fix describes.

use std::time::Instant;

use super::gps_floor::band_floor;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use leanest_track::antenna::AntennaMount;
use leanest_track::clothoid::CourseFitConfig;
use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
use leanest_track::ocp::{solve, OcpError, Params, Track};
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
    /// Lean lead of this row's roll, s (0 but for the `-lead` rows).
    pub lean_lead_s: f64,
    /// Lean smoothing given to this row, s (0 but for the `-lead` rows;
    /// it smooths the steady roll, and for both methods the lean that
    /// places the antenna).
    pub lean_smoothing_s: f64,
    /// The acc_lat truth's own part above the fixes' Nyquist frequency, at
    /// the fixes, g ([`super::gps_floor`]): what a reconstruction exact
    /// below it and blind above it misses.
    pub acc_lat_floor_g: f64,
    /// The same for acc_long, g.
    pub acc_long_floor_g: f64,
    /// The same for roll, deg.
    pub roll_floor_deg: f64,
    /// Wall time of the estimate per km of ride, s/km.
    pub seconds_per_km: f64,
    /// CPU time of the estimate per km of ride, s/km (the machine is shared).
    pub cpu_seconds_per_km: f64,
    /// Solver iterations (0 for steady).
    pub iterations: usize,
    /// Whether the solver converged (true for steady).
    pub converged: bool,
}

/// Why a benchmark run failed.
#[derive(Debug, thiserror::Error)]
pub enum GpsBenchError {
    /// Unknown scenario name.
    #[error("unknown scenario {name}")]
    Scenario {
        /// The name given.
        name: String,
    },
    /// The simulator failed.
    #[error("simulation: {0}")]
    Sim(#[from] leanest_sim::ride::SimError),
    /// The simulated columns do not form a log.
    #[error("simulation: {0}")]
    Log(#[from] leanest_io::log::LogError),
    /// The simulated ride lacks a column.
    #[error("simulation: no column {0}")]
    Column(&'static str),
    /// The simulated ride has no GNSS fix.
    #[error("simulation: no GNSS fix")]
    NoFix,
    /// The ride could not be built from the fixes.
    #[error("ride: {0}")]
    Ride(#[from] leanest_track::ride::RideError),
    /// The ride cleaner dropped simulated fixes (their repairs).
    #[error("ride: the cleaner changed the fixes: {0:?}")]
    Cleaner(Vec<leanest_track::ride::Repair>),
    /// The estimate's fixes are not the simulated rows.
    #[error("ride: cleaned fixes do not match the simulated rows")]
    Unmatched,
    /// The estimate failed.
    #[error("estimate: {0}")]
    Estimate(#[from] leanest_track::ocp::pipeline::PipelineError),
    /// A scaling road could not be built or solved.
    #[error("estimate: {km} km: {source}")]
    Scaling {
        /// The road's length, km.
        km: f64,
        /// What the tracker said.
        source: OcpError,
    },
    /// The lean-lead calibration ride's validation failed.
    #[error("estimate: lean-lead calibration ride: {0}")]
    Calibration(#[source] crate::gps_reference::ReferenceError),
    /// The lean-lead calibration found no minimum inside its search.
    #[error(
        "estimate: lean-lead calibration ride {scenario} seed {seed}: no minimum inside the search"
    )]
    NoLeadMinimum {
        /// The scenario.
        scenario: String,
        /// The seed.
        seed: u64,
    },
    /// A dump file could not be written.
    #[error("writing {}: {source}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// One scenario or seed of [`run_scenarios`] failed.
    #[error("{what}")]
    In {
        /// Which (`SCENARIO seed N`, or `SCENARIO: measuring the lean lead`).
        what: String,
        /// What failed.
        source: Box<GpsBenchError>,
    },
}

/// The scenarios `bench gps` scores.
pub const SCENARIOS: [&str; 2] = ["bicycle-descent", "bicycle-criterium"];

/// Seed of the ride the `-lead` rows' lean lead is measured on, once per
/// scenario, with its IMU (outside the seeds a user would score).
pub const CALIBRATION_SEED: u64 = 1000;

/// Every scenario of [`SCENARIOS`] with every seed of `seeds`
/// ([`run_one_dump`]), after measuring each scenario's lean lead on
/// [`CALIBRATION_SEED`]: `tell` gets a line on each lead measured,
/// `progress` the share done (0 to 1) after each ride.
pub fn run_scenarios(
    seeds: &[u64],
    params: &Params,
    fit: &CourseFitConfig,
    dump: Option<&std::path::Path>,
    tell: &mut dyn FnMut(&str),
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<GpsScore>, GpsBenchError> {
    let within = |what: String| {
        move |e: GpsBenchError| GpsBenchError::In {
            what,
            source: Box::new(e),
        }
    };
    let total = (SCENARIOS.len() * seeds.len()).max(1);
    let mut scores = Vec::new();
    for (i, sc) in SCENARIOS.iter().enumerate() {
        let lead = super::gps_lead::calibrate_lean_lead(sc, CALIBRATION_SEED, fit)
            .map_err(within(format!("{sc}: measuring the lean lead")))?;
        tell(&format!(
            "{sc}: lean lead {:.3} s and smoothing {:.3} s, measured with the IMU of seed {CALIBRATION_SEED} (IMU roll against its yaw rate's balance {:.2} -> {:.2} deg RMS led, {:.2} smoothed, over {} samples)",
            lead.lead_s, lead.smoothing_s, lead.rmse_no_lead_deg, lead.rmse_led_deg, lead.rmse_smoothed_deg, lead.samples
        ));
        for (j, &seed) in seeds.iter().enumerate() {
            scores.extend(
                run_one_dump(sc, seed, params, fit, lead.lead_s, lead.smoothing_s, dump)
                    .map_err(within(format!("{sc} seed {seed}")))?,
            );
            progress((i * seeds.len() + j + 1) as f64 / total as f64);
        }
    }
    Ok(scores)
}

/// The simulated receiver's mount as the course fit takes it: its lever
/// arm (body FRD from the rear contact point) `[x, y, z]` is `x` ahead and
/// `-z` up.
pub fn simulated_antenna(cfg: &SimConfig) -> AntennaMount {
    let arm = cfg.sensors.mount.gnss_lever_arm;
    AntennaMount {
        ahead: arm[0],
        height: -arm[2],
    }
}

/// `fit` with the simulated receiver's `speed_sigma` and antenna mount.
pub fn simulated_course_fit(cfg: &SimConfig, fit: &CourseFitConfig) -> CourseFitConfig {
    CourseFitConfig {
        speed_sigma: cfg.sensors.gnss.speed_sigma,
        antenna: simulated_antenna(cfg),
        ..*fit
    }
}

fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64).sqrt()
}

/// Simulate `scenario` with `seed` at 10 Hz and score both methods.
pub fn run_one(scenario: &str, seed: u64, params: &Params) -> Result<Vec<GpsScore>, GpsBenchError> {
    run_one_dump(
        scenario,
        seed,
        params,
        &CourseFitConfig::default(),
        0.0,
        0.0,
        None,
    )
}

/// [`run_one`] with the course-fit settings `fit` (its `speed_sigma` and
/// `antenna` are replaced by the simulated receiver's) and the rider's
/// `lean_lead` and `lean_smoothing` s for the `-lead` rows (measured by
/// [`super::gps_lead::calibrate_lean_lead`]; `run_one` gives 0), also
/// writing per-fix truth and estimates (`DIR/SCENARIO-SEED-fix.csv`) and the OCP's mesh solution
/// (`DIR/SCENARIO-SEED-mesh.csv`) when `dump` names a directory.
pub fn run_one_dump(
    scenario: &str,
    seed: u64,
    params: &Params,
    fit: &CourseFitConfig,
    lean_lead: f64,
    lean_smoothing: f64,
    dump: Option<&std::path::Path>,
) -> Result<Vec<GpsScore>, GpsBenchError> {
    let sc = find(scenario).ok_or_else(|| GpsBenchError::Scenario {
        name: scenario.into(),
    })?;
    let cfg = SimConfig::for_scenario(sc);
    let rate = 10.0;
    let lag = (cfg.sensors.gnss.latency * rate).round() as usize;
    let sim = simulate(sc, &cfg, seed, rate, &mut |_| {})?;
    let col = |n: &'static str| sim.column(n).ok_or(GpsBenchError::Column(n));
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
        return Err(GpsBenchError::NoFix);
    }
    let raw: Vec<RideRecord> = rows
        .iter()
        .map(|&i| RideRecord {
            alt: alt[i].is_finite().then_some(alt[i]),
            speed: gs[i].is_finite().then_some(gs[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    let ride = Ride::from_records(scenario, raw, vec![])?;
    let course_fix: Vec<f64> = rows.iter().map(|&i| course[i]).collect();
    if ride.records.len() != rows.len() {
        return Err(GpsBenchError::Cleaner(ride.repairs));
    }
    let km = dist.last().copied().unwrap_or(0.0) / 1000.0;
    let mut out = Vec::new();
    let mut cols: Vec<(String, Vec<f64>)> = Vec::new();
    let mut floors: Option<(f64, f64, f64)> = None;
    // The `-lead` rows are given the lead measured with an IMU on another
    // ride, as a user would pass it after `--reference imu`.
    let told = Params {
        lean_lead,
        lean_smoothing,
        ..*params
    };
    for (method, name, params) in [
        (GpsMethod::Ocp, "ocp", params),
        (GpsMethod::Steady, "steady", params),
        (GpsMethod::Ocp, "ocp-lead", &told),
        (GpsMethod::Steady, "steady-lead", &told),
    ] {
        let (t0, c0) = (Instant::now(), cpu_time());
        let courses = Courses {
            course: &course_fix,
            config: simulated_course_fit(&cfg, fit),
        };
        let est = estimate_with_courses(
            &ride,
            courses,
            method,
            FitMethod::default(),
            0.5,
            params,
            &mut |_, _| {},
        )?;
        let secs = t0.elapsed().as_secs_f64();
        let cpu = cpu_time() - c0;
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
            return Err(GpsBenchError::Unmatched);
        }
        // Truth at the instant each fix describes.
        let pick = |c: &[f64]| idx.iter().map(|&i| c[i - lag]).collect::<Vec<f64>>();
        let g = leanest_core::G;
        // The floors depend on the fixes only: computed at the first method.
        let (acc_lat_floor_g, acc_long_floor_g, roll_floor_deg) =
            *floors.get_or_insert_with(|| {
                let described: Vec<usize> = idx.iter().map(|&i| i - lag).collect();
                let nyquist = cfg.sensors.gnss.rate / 2.0;
                let floor = |c: &[f64]| band_floor(c, 1.0 / rate, nyquist, &described);
                (
                    floor(ay_ref) / g,
                    floor(ax_ref) / g,
                    floor(roll_ref).to_degrees(),
                )
            });
        if dump.is_some() {
            if cols.is_empty() {
                cols.push(("t".into(), est.t.clone()));
                cols.push(("s".into(), est.s.clone()));
                cols.push(("curvature".into(), est.curvature.clone()));
                for c in [
                    "roll_ref",
                    "acc_long_ref",
                    "acc_lat_ref",
                    "speed_ref",
                    "curvature_ref",
                    "distance_ref",
                ] {
                    cols.push((c.into(), pick(col(c)?)));
                }
            }
            cols.push((format!("roll_{name}"), est.roll.clone()));
            cols.push((format!("acc_long_{name}"), est.acc_long.clone()));
            cols.push((format!("acc_lat_{name}"), est.acc_lat.clone()));
            cols.push((format!("speed_{name}"), est.speed.clone()));
            if let (Some(dir), Some(sol)) = (dump, &est.solution) {
                let mesh = [
                    ("s", &sol.s),
                    ("t", &sol.t),
                    ("n", &sol.n),
                    ("alpha", &sol.alpha),
                    ("speed", &sol.speed),
                    ("roll", &sol.roll),
                    ("steer", &sol.steer),
                    ("power", &sol.power),
                    ("acc_long", &sol.acc_long),
                    ("acc_lat", &sol.acc_lat),
                ];
                let named: Vec<(String, Vec<f64>)> = mesh
                    .iter()
                    .map(|(n, c)| (n.to_string(), c.to_vec()))
                    .collect();
                write_csv(&dir.join(format!("{scenario}-{seed}-mesh.csv")), &named)?;
            }
        }
        out.push(GpsScore {
            scenario: scenario.into(),
            seed,
            method: name.into(),
            roll_rmse_deg: rmse(&est.roll, &pick(roll_ref)).to_degrees(),
            acc_long_rmse_g: rmse(&est.acc_long, &pick(ax_ref)) / g,
            acc_lat_rmse_g: rmse(&est.acc_lat, &pick(ay_ref)) / g,
            lean_lead_s: params.lean_lead,
            lean_smoothing_s: params.lean_smoothing,
            acc_lat_floor_g,
            acc_long_floor_g,
            roll_floor_deg,
            seconds_per_km: secs / km.max(1e-9),
            cpu_seconds_per_km: cpu / km.max(1e-9),
            iterations: est.convergence.map_or(0, |c| c.iterations),
            converged: est.convergence.is_none_or(|c| c.converged),
        });
    }
    if let Some(dir) = dump {
        write_csv(&dir.join(format!("{scenario}-{seed}-fix.csv")), &cols)?;
    }
    Ok(out)
}

/// Write named equal-length columns as CSV.
fn write_csv(path: &std::path::Path, cols: &[(String, Vec<f64>)]) -> Result<(), GpsBenchError> {
    use std::fmt::Write as _;
    let rows = cols.iter().map(|c| c.1.len()).min().unwrap_or(0);
    let mut text = cols
        .iter()
        .map(|c| c.0.as_str())
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for r in 0..rows {
        let line: Vec<String> = cols.iter().map(|c| format!("{:.6e}", c.1[r])).collect();
        let _ = writeln!(text, "{}", line.join(","));
    }
    std::fs::write(path, text).map_err(|source| GpsBenchError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Markdown table of `scores`.
pub fn table(scores: &[GpsScore]) -> String {
    let mut s = String::from(
        "| scenario | seed | method | roll RMSE deg | acc_long RMSE g | acc_lat RMSE g | s/km | CPU s/km | iterations |\n|---|---:|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in scores {
        s.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {}{} |\n",
            r.scenario,
            r.seed,
            r.method,
            r.roll_rmse_deg,
            r.acc_long_rmse_g,
            r.acc_lat_rmse_g,
            r.seconds_per_km,
            r.cpu_seconds_per_km,
            r.iterations,
            if r.converged { "" } else { " (not converged)" }
        ));
    }
    s
}

/// Markdown table of each ride's band-limit floor ([`super::gps_floor`]),
/// one row per scenario and seed.
pub fn floor_table(scores: &[GpsScore]) -> String {
    let mut s = String::from(
        "| scenario | seed | roll floor deg | acc_long floor g | acc_lat floor g |\n|---|---:|---:|---:|---:|\n",
    );
    let mut seen: Vec<(&str, u64)> = Vec::new();
    for r in scores {
        if seen.contains(&(r.scenario.as_str(), r.seed)) {
            continue;
        }
        seen.push((r.scenario.as_str(), r.seed));
        s.push_str(&format!(
            "| {} | {} | {:.2} | {:.3} | {:.3} |\n",
            r.scenario, r.seed, r.roll_floor_deg, r.acc_long_floor_g, r.acc_lat_floor_g
        ));
    }
    s
}

/// One length of the solve-time curve ([`scaling`]).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScalingRow {
    /// Ride length, km.
    pub km: f64,
    /// Mesh nodes (0.5 m mesh).
    pub nodes: usize,
    /// Solver iterations.
    pub iterations: usize,
    /// Wall time of the solve, s.
    pub seconds: f64,
    /// CPU time of this process during the solve, s (the machine is
    /// shared: wall time includes other jobs' share of the cores).
    pub cpu_seconds: f64,
    /// CPU seconds per km.
    pub cpu_seconds_per_km: f64,
    /// Whether the solve converged.
    pub converged: bool,
}

/// CPU time used by this process so far, s (Linux `/proc/self/stat`
/// utime + stime; NaN elsewhere).
fn cpu_time() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // Fields after the parenthesised command name; utime and stime are
    // fields 14 and 15 of the whole line, in clock ticks (100 per second).
    let Some(rest) = stat.rsplit(')').next() else {
        return f64::NAN;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok());
    match (tick(11), tick(12)) {
        (Some(u), Some(s)) => (u + s) / 100.0,
        _ => f64::NAN,
    }
}

/// Solve the tracker on [`Track::synthetic`] roads of `kms` km at the
/// 0.5 m mesh and time each solve (one thread).
pub fn scaling(kms: &[f64], params: &Params) -> Result<Vec<ScalingRow>, GpsBenchError> {
    let mut rows = Vec::new();
    for &km in kms {
        let track = Track::synthetic(km * 1000.0, 0.5)
            .map_err(|source| GpsBenchError::Scaling { km, source })?;
        let (t0, c0) = (Instant::now(), cpu_time());
        let conv = match solve(&track, params, &mut |_, _| {}) {
            Ok(sol) => sol.convergence,
            Err(OcpError::NotConverged(sol)) => sol.convergence,
            Err(source) => return Err(GpsBenchError::Scaling { km, source }),
        };
        let cpu = cpu_time() - c0;
        rows.push(ScalingRow {
            km,
            nodes: track.curvature.len(),
            iterations: conv.iterations,
            seconds: t0.elapsed().as_secs_f64(),
            cpu_seconds: cpu,
            cpu_seconds_per_km: cpu / km,
            converged: conv.converged,
        });
    }
    Ok(rows)
}

/// Markdown table of `rows`.
pub fn scaling_table(rows: &[ScalingRow]) -> String {
    let mut s = String::from(
        "| km | nodes | iterations | wall s | CPU s | CPU s/km | CPU ms per window iteration |\n|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {}{} | {:.2} | {:.2} | {:.3} | {:.2} |\n",
            r.km,
            r.nodes,
            r.iterations,
            if r.converged { "" } else { " (not converged)" },
            r.seconds,
            r.cpu_seconds,
            r.cpu_seconds_per_km,
            // Iterations add up over the windows, each about 1 km long.
            1e3 * r.cpu_seconds / r.iterations.max(1) as f64
        ));
    }
    s
}
