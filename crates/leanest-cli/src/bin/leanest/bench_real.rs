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
use leanest_eval::bench::real::{files, markdown, measure_gps, measure_log, rel, Run};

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
    measure_gps(&mut run, &est, file, method == "ocp")?;
    Ok(run)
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
    measure_log(&mut run, est, col)?;
    Ok(run)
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
