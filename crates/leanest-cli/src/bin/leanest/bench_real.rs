//! `leanest bench real`: every real recording under a data folder through
//! every estimator it can feed, run as a user runs them (this binary, its
//! defaults, one process per run), with exit status, cost, coverage and,
//! where the file carries its own lean, the error beside the plain
//! baseline's.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_io::log::{ColumnMapping, Log};
use leanest_io::ride::read_ride;
use leanest_track::baseline::spline_lean;
use leanest_track::plane::local_track;
use serde::Serialize;

/// Options of `leanest bench real`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Runs, per file: rides/* through `estimate gps` (ocp and steady, the \
default road bike), moto/* through `estimate gps --vehicle motorcycle` and `motorcycle-track` \
(ocp and steady), phone/*.csv through `estimate imu --preset sensorlog`, car/comma2k19-segment \
through `estimate car --preset comma2k19` (scored against the pose reference). Where a file \
carries a lean (`roll_ref`), the roll is scored over the moving fixes beside the plain baseline: \
the positions smoothed against time by a quintic smoothing spline and atan(a_lat / g), at the \
best of the cut-offs 0.2, 0.35 and 0.5 Hz (the baseline is given its best in hindsight). \
Exits 1 if any run failed or gave a NaN roll."
)]
pub struct Args {
    /// The folder of real recordings (rides/, moto/, phone/, car/).
    #[arg(long, value_name = "DIR", default_value = "../shared/data")]
    pub data: PathBuf,
    /// Where the estimates are written (a temporary folder by default).
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Print the runs as JSON on stdout.
    #[arg(long)]
    pub json: bool,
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
    fn started(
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
    fn failed(file: String, error: String) -> Run {
        Run::started(file, "-", String::new(), -1, f64::NAN, "-", Some(error))
    }

    /// Its roll (or slope) column's NaN count, p95 and largest magnitude.
    fn measure(&mut self, v: &[f64]) {
        self.nan = v.iter().filter(|r| !r.is_finite()).count();
        let abs: Vec<f64> = v.iter().map(|r| r.abs().to_degrees()).collect();
        self.p95_abs = percentile(abs.clone(), 0.95);
        self.max_abs = abs.iter().copied().fold(0.0, f64::max);
    }
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Run this binary with `args`; exit code, wall time, stdout, stderr.
fn run_self(args: &[String]) -> Result<(i32, f64, String, String)> {
    let exe = std::env::current_exe().context("finding the leanest binary")?;
    let start = Instant::now();
    let out = Command::new(exe)
        .args(args)
        .output()
        .context("running leanest")?;
    let wall = start.elapsed().as_secs_f64();
    Ok((
        out.status.code().unwrap_or(-1),
        wall,
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    ))
}

fn last_error(stderr: &str) -> Option<String> {
    stderr
        .lines()
        .rev()
        .find(|l| l.starts_with("error"))
        .map(str::to_string)
}

/// Files under `dir` whose extension is one of `exts`, sorted.
fn files(dir: &Path, exts: &[&str]) -> Vec<PathBuf> {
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

/// The GPS runs of `file` with the vehicle and method given.
fn gps_run(
    data: &Path,
    file: &Path,
    out: &Path,
    vehicle: &str,
    method: &str,
    n: usize,
) -> Result<Run> {
    let est = out.join(format!("gps-{n}.csv"));
    let options = format!("--vehicle {vehicle} --method {method}");
    let args: Vec<String> = [
        "estimate",
        "gps",
        &file.display().to_string(),
        "-o",
        &est.display().to_string(),
        "--vehicle",
        vehicle,
        "--method",
        method,
        "--json",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (exit, wall, stdout, stderr) = run_self(&args)?;
    let mut run = Run::started(
        rel(data, file),
        "gps",
        options,
        exit,
        wall,
        "s/10 km",
        last_error(&stderr),
    );
    if exit != 0 {
        return Ok(run);
    }
    let json: serde_json::Value = serde_json::from_str(&stdout).context("estimate gps --json")?;
    let summary = &json["summary"];
    let km = summary["moving_distance"].as_f64().unwrap_or(0.0) / 1000.0;
    run.km = Some(km);
    // A ride of a few metres has no cost per distance to speak of.
    run.cost = if km >= 0.1 {
        wall / (km / 10.0)
    } else {
        f64::NAN
    };
    if method == "ocp" {
        run.ocp_coverage = summary["ocp_coverage"].as_f64();
        run.fallbacks = summary["fallbacks"].as_u64().map(|x| x as usize);
    }
    let log = Log::read_path(&est, &ColumnMapping::identity())?;
    let (Some(roll), Some(speed), Some(source)) = (
        log.column("roll"),
        log.column("speed"),
        log.column("source"),
    ) else {
        bail!("{}: no roll, speed or source column", est.display());
    };
    run.measure(roll);
    if method == "ocp" {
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
    Ok(run)
}

fn rel(data: &Path, file: &Path) -> String {
    file.strip_prefix(data)
        .unwrap_or(file)
        .display()
        .to_string()
}

/// An IMU or car run of `file`: `args` after the file, the output column
/// to measure.
fn log_run(
    data: &Path,
    file: &Path,
    kind: &'static str,
    args: &[&str],
    est: &Path,
    col: &str,
) -> Result<Run> {
    let mut all: Vec<String> = vec![
        "estimate".into(),
        kind.into(),
        file.display().to_string(),
        "-o".into(),
        est.display().to_string(),
    ];
    all.extend(args.iter().map(|s| s.to_string()));
    let (exit, wall, _, stderr) = run_self(&all)?;
    let mut run = Run::started(
        rel(data, file),
        kind,
        args.join(" "),
        exit,
        wall,
        "s/min",
        last_error(&stderr),
    );
    if exit != 0 {
        return Ok(run);
    }
    let log = Log::read_path(est, &ColumnMapping::identity())?;
    let t = log.t();
    let minutes = (t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0)) / 60.0;
    run.cost = wall / minutes.max(1e-9);
    let Some(v) = log.column(col) else {
        bail!("{}: no {col} column", est.display());
    };
    run.measure(v);
    Ok(run)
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

/// Run the bench.
pub fn run(args: Args, ui: Ui) -> Result<()> {
    let data = &args.data;
    if !data.is_dir() {
        bail!(
            "{}: no such folder of real recordings (give it with --data DIR)",
            data.display()
        );
    }
    let tmp;
    let out = match &args.out_dir {
        Some(d) => {
            std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
            d.clone()
        }
        None => {
            tmp = std::env::temp_dir().join(format!("leanest-bench-real-{}", std::process::id()));
            std::fs::create_dir_all(&tmp)?;
            tmp.clone()
        }
    };
    let mut jobs: Vec<Box<dyn Fn(usize) -> Result<Run> + '_>> = Vec::new();
    for f in files(&data.join("rides"), &["fit", "gpx", "tcx", "csv"]) {
        for m in ["ocp", "steady"] {
            let (f, out) = (f.clone(), out.clone());
            jobs.push(Box::new(move |n| {
                gps_run(data, &f, &out, "road-bike", m, n)
            }));
        }
    }
    for f in files(&data.join("moto"), &["sa", "vbo"]) {
        for v in ["motorcycle", "motorcycle-track"] {
            for m in ["ocp", "steady"] {
                let (f, out) = (f.clone(), out.clone());
                jobs.push(Box::new(move |n| gps_run(data, &f, &out, v, m, n)));
            }
        }
    }
    for f in files(&data.join("phone"), &["csv"]) {
        let out = out.clone();
        jobs.push(Box::new(move |n| {
            log_run(
                data,
                &f,
                "imu",
                &["--preset", "sensorlog"],
                &out.join(format!("imu-{n}.csv")),
                "roll",
            )
        }));
    }
    let car = data.join("car").join("comma2k19-segment");
    if car.is_dir() {
        let out = out.clone();
        let car = car.clone();
        jobs.push(Box::new(move |n| {
            let est = out.join(format!("car-{n}.csv"));
            let mut run = log_run(data, &car, "car", &["--preset", "comma2k19"], &est, "slope")?;
            if run.exit == 0 {
                let truth = out.join(format!("car-{n}-log.csv"));
                let (code, _, _, _) = run_self(&[
                    "--quiet".into(),
                    "inspect".into(),
                    car.display().to_string(),
                    "--preset".into(),
                    "comma2k19".into(),
                    "--write-log".into(),
                    truth.display().to_string(),
                ])?;
                if code == 0 {
                    let (code, _, stdout, _) = run_self(&[
                        "evaluate".into(),
                        est.display().to_string(),
                        "--truth".into(),
                        truth.display().to_string(),
                        "--json".into(),
                    ])?;
                    if code == 0 {
                        let v: serde_json::Value = serde_json::from_str(&stdout)?;
                        let get = |name: &str| {
                            v["pairs"].as_array().and_then(|a| {
                                a.iter()
                                    .find(|p| p["column"] == name)
                                    .and_then(|p| p["metrics"]["rmse"].as_f64())
                            })
                        };
                        if let (Some(a), Some(b)) = (get("slope"), get("bank")) {
                            run.car_rmse = Some([a, b]);
                        }
                    }
                }
            }
            Ok(run)
        }));
    }
    let bar = ui.bar("bench real");
    let total = jobs.len().max(1);
    let mut runs = Vec::with_capacity(jobs.len());
    for (n, job) in jobs.iter().enumerate() {
        // A run the bench could not read back is a failed run in the
        // table, not the end of the bench.
        runs.push(job(n).unwrap_or_else(|e| Run::failed(format!("job {n}"), format!("{e:#}"))));
        bar.set_position((1000 * (n + 1) / total) as u64);
    }
    bar.finish_and_clear();
    if args.out_dir.is_none() {
        let _ = std::fs::remove_dir_all(&out);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&runs)?);
    } else {
        ui.say(&markdown(&runs));
    }
    let failed: Vec<&Run> = runs.iter().filter(|r| r.exit != 0 || r.nan > 0).collect();
    if !failed.is_empty() {
        for r in &failed {
            eprintln!(
                "failed: {} {} {}: exit {}, {} NaN{}",
                r.file,
                r.kind,
                r.options,
                r.exit,
                r.nan,
                r.error
                    .as_deref()
                    .map(|e| format!(" ({e})"))
                    .unwrap_or_default()
            );
        }
        bail!("{} of {} runs failed", failed.len(), runs.len());
    }
    Ok(())
}
