//! `leanest inspect`: what a file holds and what each estimator could do with it.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_core::observer::CarColumns;
use leanest_io::log::{ColumnMapping, Log};
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Canonical CSV logs: every column with its unit, samples, rate and range, and the\n\
gaps in time. Ride files (.fit, .gpx, .tcx): the fixes, the fields present and every repair.\n\
Both: which estimators can run on the file, and what is missing for the others."
)]
pub struct Args {
    /// A canonical CSV log, a ride file (.fit, .gpx, .tcx), or with --preset
    /// a foreign export (phyphox: a directory or its CSV files).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Read a foreign export through a preset: sensorlog, phyphox, racechrono, comma2k19.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["mapping", "maps"])]
    preset: Option<String>,
    /// With --preset: phone axes for body x (forward), y (right), z (down),
    /// e.g. -y,-x,-z; default: estimate the mounting from the data.
    #[arg(
        long,
        value_name = "AXES",
        requires = "preset",
        allow_hyphen_values = true
    )]
    mount: Option<String>,
    /// Column mapping for a foreign CSV (TOML, see the README).
    #[arg(long, value_name = "FILE.toml")]
    mapping: Option<PathBuf>,
    /// Column mapping flags `TARGET=SOURCE[:UNIT]`, repeatable.
    #[arg(long = "map", value_name = "TARGET=SOURCE:UNIT")]
    maps: Vec<String>,
    /// A gap is a time step longer than this many median steps.
    #[arg(long, default_value_t = 5.0)]
    gap_factor: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// With --preset: also write the canonical log it made (CSV or
    /// .parquet), e.g. as the --truth of `evaluate` when it has `_ref` columns.
    #[arg(long, value_name = "FILE", requires = "preset")]
    write_log: Option<PathBuf>,
}

/// Whether an estimator can run, and why not.
#[derive(Debug, Serialize)]
struct Capability {
    estimator: &'static str,
    ready: bool,
    missing: Vec<&'static str>,
}

/// The car observer's wheel-speed columns (one list, the core's).
const WHEELS: [&str; 4] = CarColumns::WHEEL_SPEED_NAMES;

/// What the estimators need: `(name, alternatives of required column sets)`.
const NEEDS: &[(&str, &[&[&str]])] = &[
    (
        "estimate imu --method speed",
        &[&["gyro_x", "gyro_z", "speed"]],
    ),
    (
        "estimate imu --method gyro",
        &[
            &["gyro_x", "gyro_y45", "gyro_z45"],
            &["gyro_x", "gyro_y", "gyro_z"],
        ],
    ),
    (
        "estimate imu --method blend",
        &[&["gyro_x", "gyro_z", "speed"]],
    ),
    (
        "estimate imu --method madgwick|mahony|fusion",
        &[&["gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z"]],
    ),
    (
        "estimate car",
        &[
            &[
                WHEELS[0],
                WHEELS[1],
                WHEELS[2],
                WHEELS[3],
                "drive_torque",
                "acc_y",
            ],
            // Without the torque, estimate car substitutes it from acc_x.
            &[WHEELS[0], WHEELS[1], WHEELS[2], WHEELS[3], "acc_x", "acc_y"],
        ],
    ),
    ("estimate gps", &[&["lat", "lon"]]),
];

fn capabilities(has: &dyn Fn(&str) -> bool) -> Vec<Capability> {
    NEEDS
        .iter()
        .map(|(name, alternatives)| {
            let missing = alternatives
                .iter()
                .map(|cols| cols.iter().copied().filter(|c| !has(c)).collect::<Vec<_>>())
                .min_by_key(Vec::len)
                .unwrap_or_default();
            Capability {
                estimator: name,
                ready: missing.is_empty(),
                missing,
            }
        })
        .collect()
}

#[derive(Debug, Serialize)]
struct Gap {
    after_t: f64,
    seconds: f64,
}

#[derive(Debug, Serialize)]
struct CsvReport {
    summary: leanest_io::log::LogSummary,
    median_step: f64,
    gaps: Vec<Gap>,
    estimators: Vec<Capability>,
}

fn gaps(t: &[f64], factor: f64) -> (f64, Vec<Gap>) {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return (0.0, Vec::new());
    }
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    let gaps = t
        .windows(2)
        .filter(|w| w[1] - w[0] > factor * median)
        .map(|w| Gap {
            after_t: w[0],
            seconds: w[1] - w[0],
        })
        .collect();
    (median, gaps)
}

fn is_ride_file(path: &Path) -> bool {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("fit" | "gpx" | "tcx" | "sa" | "vbo") => true,
        Some("csv") => is_fit_record_dump(path),
        // A motorsport trace under another name is still found by content.
        _ => std::fs::read(path).is_ok_and(|b| {
            matches!(
                leanest_io::ride::detect_format(path, &b),
                Some(
                    leanest_io::ride::Format::Sa
                        | leanest_io::ride::Format::Vbo
                        | leanest_io::ride::Format::Fit
                        | leanest_io::ride::Format::Gpx
                        | leanest_io::ride::Format::Tcx
                )
            )
        }),
    }
}

/// A CSV of FIT record messages (`timestamp`, `position_lat`,
/// `position_long`), which the ride reader takes, rather than a canonical
/// log. Only the header line is read; an unreadable file is left for the
/// log reader to report.
fn is_fit_record_dump(path: &Path) -> bool {
    use std::io::BufRead;
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut line = String::new();
    if std::io::BufReader::new(f).read_line(&mut line).is_err() {
        return false;
    }
    let names: Vec<&str> = line.trim().split(',').map(str::trim).collect();
    ["timestamp", "position_lat", "position_long"]
        .iter()
        .all(|n| names.contains(n))
}

#[derive(Debug, Serialize)]
struct RideReport {
    source: String,
    fixes: usize,
    duration: f64,
    fields: Vec<(&'static str, usize)>,
    repairs: Vec<String>,
    estimators: Vec<Capability>,
}

fn inspect_ride(path: &Path) -> Result<RideReport> {
    let ride = leanest_io::ride::read_ride(path)?;
    let r = &ride.records;
    let count =
        |f: &dyn Fn(&leanest_io::ride::RideRecord) -> bool| r.iter().filter(|x| f(x)).count();
    let fields = vec![
        ("lat/lon", r.len()),
        ("alt", count(&|x| x.alt.is_some())),
        ("speed", count(&|x| x.speed.is_some())),
        ("distance", count(&|x| x.distance.is_some())),
        ("power", count(&|x| x.power.is_some())),
        ("cadence", count(&|x| x.cadence.is_some())),
        ("heart_rate", count(&|x| x.heart_rate.is_some())),
        ("course", count(&|x| x.course.is_some())),
        ("roll_ref", count(&|x| x.roll_ref.is_some())),
    ];
    Ok(RideReport {
        source: ride.source.clone(),
        fixes: r.len(),
        duration: r.last().map_or(0.0, |x| x.t),
        fields,
        repairs: ride.repairs.iter().map(ToString::to_string).collect(),
        estimators: capabilities(&|c| matches!(c, "lat" | "lon")),
    })
}

fn print_capabilities(caps: &[Capability]) {
    println!("estimators:");
    for c in caps {
        if c.ready {
            println!("  yes  {}", c.estimator);
        } else {
            println!("  no   {} (missing {})", c.estimator, c.missing.join(", "));
        }
    }
}

#[derive(Debug, Serialize)]
struct PresetInspect {
    preset: leanest_io::preset::PresetReport,
    log: CsvReport,
    speed_from_gnss: bool,
}

fn inspect_preset(name: &str, args: &Args) -> Result<()> {
    let mount = args
        .mount
        .as_deref()
        .map(leanest_io::preset::Mount::from_axes)
        .transpose()?;
    let opts = leanest_io::preset::PresetOptions { mount };
    let (log, report) = leanest_io::preset::load(name, &args.files, &opts)
        .with_context(|| format!("inspecting through preset {name}"))?;
    if let Some(path) = &args.write_log {
        log.write_path(path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let (median_step, gaps) = gaps(log.t(), args.gap_factor);
    // `estimate imu --preset` lets GNSS speed stand in for wheel speed.
    let speed_from_gnss = !log.has("speed") && log.has("gnss_speed");
    let estimators = capabilities(&|c| log.has(c) || (c == "speed" && speed_from_gnss));
    let out = PresetInspect {
        preset: report,
        log: CsvReport {
            summary: log.summary(),
            median_step,
            gaps,
            estimators,
        },
        speed_from_gnss,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    print!("{}", out.preset);
    println!("{}", out.log.summary);
    if speed_from_gnss {
        println!("speed: no wheel speed; estimate imu --preset uses gnss_speed in its place");
    }
    print_capabilities(&out.log.estimators);
    Ok(())
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let _ = ui;
    if let Some(name) = &args.preset {
        return inspect_preset(name, &args);
    }
    let [file] = args.files.as_slice() else {
        anyhow::bail!(
            "{} files given: inspect takes one file (several only with --preset phyphox)",
            args.files.len()
        )
    };
    let file = file.clone();
    if is_ride_file(&file) {
        let report = inspect_ride(&file)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&report)?);
            return Ok(());
        }
        println!(
            "{}: ride file, {} fixes over {:.0} s",
            report.source, report.fixes, report.duration
        );
        for (name, n) in &report.fields {
            println!("  {name:<10} {n:>7} records");
        }
        println!(
            "repairs: {}",
            if report.repairs.is_empty() {
                "none".to_string()
            } else {
                String::new()
            }
        );
        for r in &report.repairs {
            println!("  {r}");
        }
        print_capabilities(&report.estimators);
        return Ok(());
    }
    let mut mapping = match &args.mapping {
        Some(p) => ColumnMapping::from_toml_path(p)?,
        None => ColumnMapping::identity(),
    };
    mapping = mapping.with_flags(&args.maps)?;
    let log = Log::read_path(&file, &mapping)
        .with_context(|| format!("inspecting {}", file.display()))?;
    let (median_step, gaps) = gaps(log.t(), args.gap_factor);
    let estimators = capabilities(&|c| log.has(c));
    let report = CsvReport {
        summary: log.summary(),
        median_step,
        gaps,
        estimators,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!("{}", report.summary);
    println!(
        "median time step {:.4} s ({:.1} Hz)",
        median_step,
        if median_step > 0.0 {
            1.0 / median_step
        } else {
            0.0
        }
    );
    if report.gaps.is_empty() {
        println!("gaps: none longer than {} median steps", args.gap_factor);
    } else {
        println!("gaps: {}", report.gaps.len());
        for g in report.gaps.iter().take(20) {
            println!("  {:.3} s after t = {:.3} s", g.seconds, g.after_t);
        }
    }
    print_capabilities(&report.estimators);
    Ok(())
}
