//! `leanest estimate car`: road slope and bank of a car over a log.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest::bench::car::{estimate, TRACE_COLUMNS};
use leanest::log::{ColumnMapping, Log, Metadata};
use leanest_core::observer::{Method, Tuning};
use leanest_sim::car::{vehicle_from, CarParams};
use std::path::PathBuf;

/// Command-line names of the methods.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MethodArg {
    /// First-order sliding-mode observers (Jaballah et al.).
    Smo,
    /// Super-twisting (second-order sliding-mode) observers.
    SuperTwisting,
    /// Levant's second-order differentiator for slope (its sign term drives
    /// the slope rate, not the slope), super-twisting for bank.
    Levant,
    /// Accelerometer minus wheel-speed derivative (baseline).
    Accel,
    /// Kalman filter for slope and mass (baseline).
    Kalman,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Smo => Method::Smo,
            MethodArg::SuperTwisting => Method::SuperTwisting,
            MethodArg::Levant => Method::Levant,
            MethodArg::Accel => Method::Accel,
            MethodArg::Kalman => Method::Kalman,
        }
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Input columns: t, wheel_speed_fl/fr/rl/rr (rad/s), drive_torque (N m), acc_x, acc_y (m/s^2),\n\
gyro_x, gyro_z (rad/s); the log must open with >= 10 s straight, level, constant speed (zero offsets).\n\
Output: t, slope, bank, roll (rad), speed (m/s), accel (m/s^2), fx (N), valid (1/0: 0 = held, wheel lock/spin/dropout/standstill).\n\
Vehicles: bmw-320i (default), ford-escort, vw-vanagon, or a TOML file of [vehicle] keys.\n\
Example:\n  leanest simulate car-hills -o hills.csv\n  leanest estimate car hills.csv -o est.csv --method super-twisting\n  \
leanest evaluate est.csv --truth hills.csv --warmup 10"
)]
pub struct Args {
    /// Canonical car log (CSV).
    log: PathBuf,
    /// Output estimates: CSV, or Parquet when the name ends in .parquet.
    #[arg(short, long)]
    output: PathBuf,
    /// Estimator.
    #[arg(long, value_enum, default_value = "levant")]
    method: MethodArg,
    /// Vehicle preset name or TOML file.
    #[arg(long, default_value = "bmw-320i", value_name = "PRESET|FILE")]
    vehicle: String,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let vehicle: CarParams = if CarParams::preset(&args.vehicle).is_some() {
        vehicle_from(&args.vehicle, None).map_err(anyhow::Error::msg)?
    } else {
        let text = std::fs::read_to_string(&args.vehicle).with_context(|| {
            format!(
                "--vehicle '{}' is neither a preset ({}) nor a readable TOML file",
                args.vehicle,
                CarParams::PRESETS.join(", ")
            )
        })?;
        vehicle_from(&args.vehicle, Some(&text))
            .map_err(anyhow::Error::msg)
            .with_context(|| format!("in {}", args.vehicle))?
    };
    let log = Log::read_path(&args.log, &ColumnMapping::identity())
        .with_context(|| format!("reading {}", args.log.display()))?;
    let get = |n: &str| log.column(n);
    let trace = estimate(
        &get,
        vehicle.model(),
        args.method.into(),
        Tuning::default(),
        false,
    )
    .with_context(|| format!("estimating from {}", args.log.display()))?;
    let out = Log::from_columns(
        &args.output.display().to_string(),
        TRACE_COLUMNS.iter().map(|s| s.to_string()).collect(),
        trace.columns(),
    )?;
    let meta = Metadata::new()
        .source(args.log.display().to_string())
        .method(Method::from(args.method).name())
        .params_of(&vehicle);
    out.write_path_with(&args.output, &meta)
        .with_context(|| format!("writing {}", args.output.display()))?;
    let held = trace.valid.iter().filter(|v| **v == 0.0).count();
    ui.say(&format!(
        "wrote {} ({} rows; {} held or flagged invalid) with {} on {}",
        args.output.display(),
        trace.t.len(),
        held,
        Method::from(args.method).name(),
        vehicle.name
    ));
    Ok(())
}
