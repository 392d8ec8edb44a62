//! `leanest estimate car`: road slope and bank of a car over a log, or a
//! foreign log through `--preset` (comma2k19). A log without
//! `drive_torque` gets the accelerometer stand-in of
//! [`leanest_pipeline::virtual_torque`] (said on stderr): the slope methods then
//! become accelerometer-minus-wheel-speed inclinometers with sliding-mode
//! differentiators, never the circular `M v'` torque.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_core::observer::{roll_gradient, CarMethod, Tuning};
use leanest_io::log::{ColumnMapping, Log, Metadata};
use leanest_io::preset::{self, Mount, PresetOptions};
use leanest_pipeline::car::{self, CarEstimate, CarOptions, TRACE_COLUMNS};
use leanest_sim::car::CarParams;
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

impl From<MethodArg> for CarMethod {
    fn from(m: MethodArg) -> CarMethod {
        match m {
            MethodArg::Smo => CarMethod::Smo,
            MethodArg::SuperTwisting => CarMethod::SuperTwisting,
            MethodArg::Levant => CarMethod::Levant,
            MethodArg::Accel => CarMethod::Accel,
            MethodArg::Kalman => CarMethod::Kalman,
        }
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Input columns: t, wheel_speed_fl/fr/rl/rr (rad/s), drive_torque (N m), acc_x, acc_y (m/s^2),\n\
gyro_x, gyro_z (rad/s); the log must open with >= 10 s straight, level, constant speed (zero offsets).\n\
Output: t, slope, bank, roll (rad), speed (m/s), accel (m/s^2), fx (N), valid (1/0: 0 = held, wheel lock/spin/dropout/standstill).\n\
Without drive_torque the torque is substituted from acc_x (a note says so).\n\
Defaults of the sliding-mode methods (smo, super-twisting, levant): torque calibration on (--no-torque-cal), slip term on (--slip-stiffness 0 = off).\n\
Vehicles: bmw-320i (default; ford-escort with --preset comma2k19), ford-escort, vw-vanagon, or a TOML file of [vehicle] keys.\n\
Example:\n  leanest simulate car-hills -o hills.csv\n  leanest estimate car hills.csv -o est.csv --method super-twisting\n  \
leanest evaluate est.csv --truth hills.csv --warmup 10\n  \
leanest estimate car SEGMENT/ --preset comma2k19 -o est.csv   (SEGMENT: a comma2k19 segment folder)"
)]
pub struct Args {
    /// Canonical car log (CSV), or with --preset a foreign log (comma2k19: the segment folder).
    log: PathBuf,
    /// Output estimates: CSV, or Parquet when the name ends in .parquet.
    #[arg(short, long)]
    output: PathBuf,
    /// Estimator.
    #[arg(long, value_enum, default_value = "levant")]
    method: MethodArg,
    /// Vehicle preset name or TOML file [default: bmw-320i; ford-escort with --preset comma2k19].
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: Option<String>,
    /// Read a foreign log through a preset (comma2k19) instead of a canonical log.
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
    /// With --preset: device axes for body x (forward), y (right), z (down),
    /// e.g. x,y,z; default: estimate the mounting from the data.
    #[arg(
        long,
        value_name = "AXES",
        requires = "preset",
        allow_hyphen_values = true
    )]
    mount: Option<String>,
    /// Turn off the online torque calibration (gain and offset learnt
    /// against acc_x, with its suspension-squat term): the sliding-mode
    /// methods then take drive_torque as given, as the paper does.
    #[arg(long)]
    no_torque_cal: bool,
    /// Tyres' longitudinal slip stiffness per unit load Kx (dFx/dk / Fz)
    /// for the sliding-mode methods' slip correction
    /// v = Re omega / (1 + Fx / (Kx M g)); 0 turns it off.
    #[arg(long, value_name = "KX", value_parser = non_negative,
          default_value_t = Tuning::default().slip_stiffness)]
    slip_stiffness: f64,
    /// Rear axle's cornering stiffness per unit load kr (1/rad) for the
    /// roll source's side-slip term v beta = r (lr - v^2 / (kr g)); 0 turns
    /// it off. The default is a population-typical value, not the vehicle
    /// file's tyre.
    #[arg(long, value_name = "KR", value_parser = non_negative,
          default_value_t = leanest_core::observer::side_slip::TYPICAL_REAR_CORNERING)]
    rear_cornering: f64,
    // The two helps (`roll_gradient_help`, `fit_roll_gradient_help`) take
    // the typical gradient and the range from their constants.
    #[arg(
        long,
        value_name = "G|vehicle",
        conflicts_with = "fit_roll_gradient",
        help = roll_gradient_help()
    )]
    roll_gradient: Option<String>,
    #[arg(long, help = fit_roll_gradient_help())]
    fit_roll_gradient: bool,
}

/// `--roll-gradient`'s help.
fn roll_gradient_help() -> String {
    let (lo, hi) = roll_gradient::GRADIENT_RANGE_DEG;
    format!(
        "Fix the body's steady roll gradient the bank estimator takes the suspension's roll out \
         with, deg/g, or `vehicle` for the vehicle's own springs ({lo}-{hi} deg/g). By default a \
         population-typical {} deg/g, not the vehicle's springs",
        roll_gradient::TYPICAL_GRADIENT_DEG
    )
}

/// `--fit-roll-gradient`'s help.
fn fit_roll_gradient_help() -> String {
    format!(
        "Learn the roll gradient from speed changes inside constant-radius curves, from the \
         typical {} deg/g (experimental: worse on the tune half's banked roads)",
        roll_gradient::TYPICAL_GRADIENT_DEG
    )
}

/// A finite number >= 0.
fn non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!("'{s}' is not a finite number >= 0")),
    }
}

/// The vehicle closest to a preset's car: comma2k19 was recorded mostly in
/// Toyota RAV4s, Priuses and Honda Civics, none of which has a published
/// multi-body parameter set; the CommonRoad Ford Escort (front-wheel-drive
/// compact, 1226 kg, CommonRoad vehicle 1) is the nearest of the three
/// presets to a Civic or Prius (1300-1400 kg). With the accelerometer
/// torque stand-in the mass cancels from the slope, so only the roll model
/// (bank) and the drag-to-mass ratio depend on this choice.
fn default_vehicle(preset: Option<&str>) -> &'static str {
    match preset {
        Some(p) if p.eq_ignore_ascii_case("comma2k19") => "ford-escort",
        _ => "bmw-320i",
    }
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let vehicle_name = args
        .vehicle
        .clone()
        .unwrap_or_else(|| default_vehicle(args.preset.as_deref()).to_string());
    let vehicle: CarParams = if CarParams::preset(&vehicle_name).is_some() {
        car::vehicle(&vehicle_name, None)?
    } else {
        let text = std::fs::read_to_string(&vehicle_name).with_context(|| {
            format!(
                "--vehicle '{}' is neither a preset ({}) nor a readable TOML file",
                vehicle_name,
                CarParams::PRESETS.join(", ")
            )
        })?;
        car::vehicle(&vehicle_name, Some(&text)).with_context(|| format!("in {}", vehicle_name))?
    };
    let mut tuning = Tuning::default();
    if args.no_torque_cal {
        tuning.torque_cal = None;
    }
    tuning.slip_stiffness = args.slip_stiffness;
    if args.fit_roll_gradient {
        tuning.roll_gradient_noise = roll_gradient::FIT_NOISE;
    }
    let roll_gradient = args
        .roll_gradient
        .as_deref()
        .map(|g| car::roll_gradient_of(g, &vehicle, &vehicle_name))
        .transpose()
        .context("--roll-gradient")?;
    let log = match &args.preset {
        Some(name) => {
            let mount = args.mount.as_deref().map(Mount::from_axes).transpose()?;
            let (log, report) = preset::load(
                name,
                std::slice::from_ref(&args.log),
                &PresetOptions { mount },
            )
            .with_context(|| format!("reading {} through preset {name}", args.log.display()))?;
            if !ui.quiet {
                eprint!("{report}");
            }
            // A real drive does not open on a level straight at constant
            // speed; the preset's mounting already levels the IMU, so the
            // opening zero-offset calibration would only subtract the
            // first seconds' slope and turn rate.
            tuning.cal_time = 0.0;
            note(
                ui,
                "  note: no opening zero-offset calibration (the preset's mounting levels the IMU)",
            );
            log
        }
        None => Log::read_path(&args.log, &ColumnMapping::identity())
            .with_context(|| format!("reading {}", args.log.display()))?,
    };
    let method = CarMethod::from(args.method);
    let opts = CarOptions {
        method,
        vehicle,
        tuning,
        rear_cornering: args.rear_cornering,
        roll_gradient,
    };
    // Said before the run, as the library substitutes it (a log without
    // drive_torque but with acc_x).
    if !log.has("drive_torque") && log.has("acc_x") {
        note(ui, "  note: no drive_torque: substituted from acc_x (Tf = Re (M ax + drag + Crr M g) + wheel spin-up), so the slope observers measure acc_x minus the wheel speed's derivative, like the accel baseline");
    }
    let CarEstimate { trace, .. } = car::estimate(&log, &opts)
        .with_context(|| format!("estimating from {}", args.log.display()))?;
    let out = Log::from_columns(
        &args.output.display().to_string(),
        TRACE_COLUMNS.iter().map(|s| s.to_string()).collect(),
        trace.columns(),
    )?;
    // The settings a flag can change go with the output, so a file says how
    // it was made (the vehicle's own parameters follow as `param.*`).
    let meta = opts
        .settings(&trace)
        .into_iter()
        .fold(
            Metadata::new()
                .source(args.log.display().to_string())
                .method(method.name()),
            |m, (k, v)| m.param(k, v),
        )
        .params_of(&opts.vehicle);
    out.write_path_with(&args.output, &meta)
        .with_context(|| format!("writing {}", args.output.display()))?;
    let held = trace.valid.iter().filter(|v| **v == 0.0).count();
    ui.say(&format!(
        "wrote {} ({} rows; {} held or flagged invalid) with {} on {}",
        args.output.display(),
        trace.t.len(),
        held,
        method.name(),
        opts.vehicle.name
    ));
    Ok(())
}

/// A note on stderr (stdout holds results), unless quiet.
fn note(ui: Ui, text: &str) {
    if !ui.quiet {
        eprintln!("{text}");
    }
}
