//! `bench real`: every real recording of a data folder through every
//! estimator. The command line runs its own binary per file (so a crash
//! or a hang of one run is a failed row, not the end of the bench) and
//! hands what each run wrote to this module: [`measure_gps`] and
//! [`measure_log`] measure the outputs, [`markdown`] prints the table.

use std::path::{Path, PathBuf};

use leanest_io::log::{ColumnMapping, Log, LogError};
use leanest_io::ride::{read_ride, RideError};
use leanest_track::baseline::spline_lean;
use leanest_track::plane::local_track;
use serde::Serialize;

/// Why a run's output could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum RealBenchError {
    /// The output lacks a column the measure needs.
    #[error("{}: no {what} column", file.display())]
    Column {
        /// The output file.
        file: PathBuf,
        /// Which column(s).
        what: String,
    },
    /// The output could not be read.
    #[error(transparent)]
    Log(#[from] LogError),
    /// The ride could not be read back for the baseline.
    #[error(transparent)]
    Ride(#[from] RideError),
}

/// A file's own lean against a run's and the baseline's, degrees.
#[derive(Debug, Clone, Serialize)]
pub struct Score {
    /// Fixes scored (moving, with a reference).
    pub n: usize,
    /// RMSE of the run's roll.
    pub rmse: f64,
    /// 95th percentile of the run's |error|.
    pub p95: f64,
    /// RMSE of the plain spline baseline.
    pub baseline_rmse: f64,
    /// Its 95th percentile |error|.
    pub baseline_p95: f64,
    /// The baseline's cut-off, Hz (its best).
    pub baseline_cutoff_hz: f64,
}

/// One run of one estimator on one file.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// The file (relative to the data folder).
    pub file: String,
    /// `gps`, `imu` or `car`.
    pub kind: &'static str,
    /// The options given.
    pub options: String,
    /// The process's exit code.
    pub exit: i32,
    /// Wall time, s.
    pub wall_s: f64,
    /// Wall time per 10 km of moving distance (gps) or per minute of log
    /// (imu, car), s.
    pub cost: f64,
    /// The unit of `cost`.
    pub cost_unit: &'static str,
    /// Moving distance, km (gps).
    pub km: Option<f64>,
    /// Share of the moving distance the OCP covered (gps, ocp).
    pub ocp_coverage: Option<f64>,
    /// Share of the fixes at 2 m/s or more whose roll the OCP gave.
    pub ocp_fix_coverage: Option<f64>,
    /// Stretches that fell back to the steady estimate (gps, ocp).
    pub fallbacks: Option<usize>,
    /// 95th percentile of |roll| (|slope| for car), deg.
    pub p95_abs: f64,
    /// Largest |roll| (|slope| for car), deg.
    pub max_abs: f64,
    /// Non-finite values in the main output column.
    pub nan: usize,
    /// Against the file's own reference, where it has one.
    pub score: Option<Score>,
    /// Slope and bank RMSE against the pose reference, deg (car).
    pub car_rmse: Option<[f64; 2]>,
    /// The last stderr line of a failed run.
    pub error: Option<String>,
}

impl Run {
    /// A run as the process ended, before its output is measured: every
    /// figure not yet known (NaN, `None`).
    pub fn started(
        file: String,
        kind: &'static str,
        options: String,
        exit: i32,
        wall_s: f64,
        cost_unit: &'static str,
        error: Option<String>,
    ) -> Run {
        Run {
            file,
            kind,
            options,
            exit,
            wall_s,
            cost: f64::NAN,
            cost_unit,
            km: None,
            ocp_coverage: None,
            ocp_fix_coverage: None,
            fallbacks: None,
            p95_abs: f64::NAN,
            max_abs: f64::NAN,
            nan: 0,
            score: None,
            car_rmse: None,
            error,
        }
    }

    /// A run whose output could not be read or scored.
    pub fn failed(file: String, error: String) -> Run {
        Run::started(file, "-", String::new(), -1, f64::NAN, "-", Some(error))
    }

    /// Its roll (or slope) column's NaN count, p95 and largest magnitude.
    pub fn measure(&mut self, v: &[f64]) {
        self.nan = v.iter().filter(|r| !r.is_finite()).count();
        let abs: Vec<f64> = v.iter().map(|r| r.abs().to_degrees()).collect();
        self.p95_abs = percentile(abs.clone(), 0.95);
        self.max_abs = abs.iter().copied().fold(0.0, f64::max);
    }
}

/// The `q` quantile (0 to 1) of the finite values of `v` (nearest rank);
/// NaN when none is finite.
pub fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

/// Root mean square of `v` (0 for none).
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Files under `dir` whose extension is one of `exts`, sorted.
pub fn files(dir: &Path, exts: &[&str]) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.is_file()
                && p.extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| exts.contains(&e.to_ascii_lowercase().as_str()))
        })
        .collect();
    out.sort();
    out
}

/// `file` relative to the data folder `data` (as given when outside it).
pub fn rel(data: &Path, file: &Path) -> String {
    file.strip_prefix(data)
        .unwrap_or(file)
        .display()
        .to_string()
}

/// Measure a GPS run's output `est` (`estimate gps` of `file`): the roll's
/// NaN count, p95 and largest magnitude; with `ocp`, the share of the
/// fixes at 2 m/s or more whose roll the OCP gave; and where the file
/// logs its own lean (`roll_ref`), the RMSE and p95 against it beside the
/// best of the plain spline baselines.
pub fn measure_gps(
    run: &mut Run,
    est: &Path,
    file: &Path,
    ocp: bool,
) -> Result<(), RealBenchError> {
    let log = Log::read_path(est, &ColumnMapping::identity())?;
    let (Some(roll), Some(speed), Some(source)) = (
        log.column("roll"),
        log.column("speed"),
        log.column("source"),
    ) else {
        return Err(RealBenchError::Column {
            file: est.to_path_buf(),
            what: "roll, speed or source".into(),
        });
    };
    run.measure(roll);
    if ocp {
        let moving: Vec<usize> = (0..speed.len()).filter(|&i| speed[i] >= 2.0).collect();
        let ocp = moving.iter().filter(|&&i| source[i] == 2.0).count();
        run.ocp_fix_coverage = Some(ocp as f64 / moving.len().max(1) as f64);
    }
    if let Some(reference) = log.column("roll_ref") {
        let ride = read_ride(file)?;
        let local = local_track(&ride);
        let t: Vec<f64> = ride.records.iter().map(|r| r.t).collect();
        let idx: Vec<usize> = (0..roll.len().min(t.len()))
            .filter(|&i| source[i] > 0.0 && reference[i].is_finite())
            .collect();
        let err = |x: &[f64]| -> Vec<f64> {
            idx.iter()
                .map(|&i| (x[i] - reference[i]).to_degrees())
                .collect()
        };
        let ours = err(roll);
        let mut best: Option<(f64, f64, f64)> = None;
        for cutoff in [0.2, 0.35, 0.5] {
            let base = err(&spline_lean(&t, &local.points, cutoff));
            let r = rms(&base);
            if best.is_none_or(|b| r < b.0) {
                let p = percentile(base.iter().map(|x| x.abs()).collect(), 0.95);
                best = Some((r, p, cutoff));
            }
        }
        if let (Some((br, bp, bc)), false) = (best, idx.is_empty()) {
            run.score = Some(Score {
                n: idx.len(),
                rmse: rms(&ours),
                p95: percentile(ours.iter().map(|x| x.abs()).collect(), 0.95),
                baseline_rmse: br,
                baseline_p95: bp,
                baseline_cutoff_hz: bc,
            });
        }
    }
    Ok(())
}

/// Measure an IMU or car run's output `est`: its cost per minute of log
/// from the run's wall time, and column `col`'s NaN count, p95 and
/// largest magnitude.
pub fn measure_log(run: &mut Run, est: &Path, col: &str) -> Result<(), RealBenchError> {
    let log = Log::read_path(est, &ColumnMapping::identity())?;
    let t = log.t();
    let minutes = (t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0)) / 60.0;
    run.cost = run.wall_s / minutes.max(1e-9);
    let Some(v) = log.column(col) else {
        return Err(RealBenchError::Column {
            file: est.to_path_buf(),
            what: col.to_string(),
        });
    };
    run.measure(v);
    Ok(())
}

fn fmt(x: Option<f64>, scale: f64, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{:.*}", digits, v * scale),
        _ => "-".into(),
    }
}

/// The runs as a markdown table.
pub fn markdown(runs: &[Run]) -> String {
    let mut s = String::from(
        "| file | run | exit | cost | OCP coverage (distance / fixes) | fallbacks | p95 / max abs, deg | NaN | RMSE / p95 vs own lean, deg | baseline RMSE / p95 |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in runs {
        let cov = match (r.ocp_coverage, r.ocp_fix_coverage) {
            (Some(a), Some(b)) => format!("{:.1} / {:.1} %", 100.0 * a, 100.0 * b),
            _ => "-".into(),
        };
        let (score, base) = match &r.score {
            Some(s) => (
                format!("{:.2} / {:.2}", s.rmse, s.p95),
                format!(
                    "{:.2} / {:.2} ({} Hz)",
                    s.baseline_rmse, s.baseline_p95, s.baseline_cutoff_hz
                ),
            ),
            None => match r.car_rmse {
                Some([a, b]) => (format!("slope {a:.2}, bank {b:.2}"), "-".into()),
                None => ("-".into(), "-".into()),
            },
        };
        s.push_str(&format!(
            "| {} | {} {} | {} | {} {} | {} | {} | {} / {} | {} | {} | {} |\n",
            r.file,
            r.kind,
            r.options,
            r.exit,
            fmt(Some(r.cost), 1.0, 2),
            r.cost_unit,
            cov,
            r.fallbacks.map_or("-".into(), |f| f.to_string()),
            fmt(Some(r.p95_abs), 1.0, 1),
            fmt(Some(r.max_abs), 1.0, 1),
            r.nan,
            score,
            base,
        ));
    }
    s
}
