//! `leanest estimate imu`: roll from gyros and wheel speed over a log.

use crate::progress::Ui;
use anyhow::{anyhow, bail, Context, Result};
use leanest_core::roll::{LeadConfig, LeanLeadMode, TyreGeometry, WarpingFunction};
use leanest_core::split::DEFAULT_FC_HZ;
use leanest_io::log::{ColumnMapping, LogReader, LogWriter, Metadata};
use leanest_io::preset::{self, Mount, PresetOptions};
use leanest_pipeline::imu::{
    run_stream, CalibrationSource, CalibrationWindow, ImuMethod, ImuOptions, ImuOptionsError,
    OUTPUT_COLUMNS,
};
use leanest_pipeline::imu_pipeline::warping_fit::load_warping;
use leanest_pipeline::imu_pipeline::{
    DEFAULT_GRADE_TIME, DEFAULT_RATIO_SHARE_STD, DEFAULT_ROLL_SHARE_STD, MAX_RATIO_SHARE_STD,
    MAX_ROLL_SHARE_STD,
};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Methods: speed (gyro_x, gyro_z, speed), gyro (gyro_x + two of gyro_y/z/y45/z45), \
blend (default: Kalman fusion of both), and the baselines naive, inclinometer, madgwick, mahony, fusion.\n\
Output: t, roll (rad), roll_hf, roll_lf, roll_lf_speed, roll_lf_gyro, gyro_x_bias, gyro_z_bias (rad/s), \
roll_std, valid, saturated, lean_lead (s: the rider's lean lead in use, speed and blend).\n\
Example:\n  leanest simulate motorcycle-country -o run.csv\n  leanest estimate imu run.csv -o est.csv\n  \
leanest evaluate est.csv --truth run.csv --warmup 10"
)]
pub struct Args {
    /// Canonical log (CSV) with the gyros and wheel speed, or with --preset the
    /// foreign export (a file, or a phyphox directory).
    log: PathBuf,
    /// Output estimates: CSV, or Parquet when the name ends in .parquet.
    #[arg(short, long)]
    output: PathBuf,
    /// Estimator.
    #[arg(long, default_value = "blend")]
    method: ImuMethod,
    /// Frequency-separator cut-off, Hz.
    #[arg(long, default_value_t = DEFAULT_FC_HZ, value_name = "HZ")]
    fc: f64,
    /// Warping polynomial from `leanest calibrate warping`.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["tyre_radius", "cog_height"])]
    warping: Option<PathBuf>,
    /// Tyre cross-section radius for the toroidal-tyre warping, m.
    #[arg(long, value_name = "M", requires = "cog_height")]
    tyre_radius: Option<f64>,
    /// CoG height along the symmetry plane for the tyre warping, m.
    #[arg(long, value_name = "M", requires = "tyre_radius")]
    cog_height: Option<f64>,
    /// Gyro calibration window in log seconds; `none` for no calibration.
    /// Default: every standstill in the first 600 s (speed about 0, gyros
    /// quiet), else the opening straight, else learn the zero rates while
    /// riding (roll_std is larger until they settle); stderr says which.
    #[arg(long, value_name = "START:END")]
    calibration: Option<String>,
    /// Lean lead of the speed and blend methods: `auto` (learn it from the
    /// ride), or a fixed lead in seconds (0: the plain steady-turn balance).
    /// The same quantity as `estimate gps --lean-lead`; `--balance-lag`, its
    /// old name, is still accepted.
    #[arg(
        long,
        value_name = "auto|SECONDS",
        default_value = "auto",
        value_parser = parse_lean_lead,
        alias = "balance-lag"
    )]
    lean_lead: LeanLeadMode,
    /// Group delay of the gyros' own low-pass, s, from the IMU's datasheet
    /// (a second-order Butterworth of bandwidth B delays sqrt(2)/(2 pi B),
    /// 22.5 ms at 10 Hz); the blend advances its roll by it less half a
    /// sample, its own integration's lead (0: none).
    #[arg(long, value_name = "SECONDS", default_value_t = 0.0)]
    gyro_delay: f64,
    // The help (`grade_time_help`) takes its default from the constant;
    // an `Option`, so that only a value given warns with another method.
    #[arg(long, value_name = "SECONDS", help = grade_time_help())]
    grade_time: Option<f64>,
    // The help (`ratio_share_help`) takes its default from the constant.
    #[arg(long, value_name = "SIGMA", help = ratio_share_help())]
    ratio_share_std: Option<f64>,
    // The help (`roll_share_help`) takes its default from the constant.
    #[arg(long, value_name = "SIGMA", help = roll_share_help())]
    roll_share_std: Option<f64>,
    /// Map a column: COL=SRC:UNIT (repeatable), e.g. gyro_x=gx:deg/s.
    #[arg(long = "map", value_name = "COL=SRC:UNIT")]
    map: Vec<String>,
    /// Column mapping file (TOML); --map entries override it.
    #[arg(long, value_name = "FILE.toml")]
    mapping: Option<PathBuf>,
    /// Read a foreign export through a preset (sensorlog, phyphox, racechrono) instead
    /// of a canonical log; GNSS speed stands in for a missing wheel speed.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["map", "mapping"])]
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
}

/// `START:END` seconds, or `none`.
pub fn parse_window(text: &str) -> Result<CalibrationWindow> {
    if text.trim() == "none" {
        return Ok(CalibrationWindow::None);
    }
    let Some((a, b)) = text.split_once(':') else {
        bail!("--calibration '{text}': expected START:END in seconds, e.g. 0:10, or none")
    };
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .with_context(|| format!("--calibration '{text}': '{s}' is not a number of seconds"))
    };
    Ok(CalibrationWindow::Fixed {
        start: num(a)?,
        end: num(b)?,
    })
}

/// `auto` or a lead in seconds in `[0, 10]`.
pub fn parse_lean_lead(text: &str) -> Result<LeanLeadMode, String> {
    let t = text.trim();
    if t == "auto" {
        return Ok(LeanLeadMode::Online(LeadConfig::default()));
    }
    match t.parse::<f64>() {
        Ok(v) if (0.0..=10.0).contains(&v) => Ok(LeanLeadMode::Fixed(v)),
        _ => Err(format!(
            "'{text}': expected auto or a lead in seconds between 0 and 10, e.g. 0.1"
        )),
    }
}

/// The mapping from `--mapping` and `--map`.
pub fn mapping_from(file: Option<&PathBuf>, flags: &[String]) -> Result<ColumnMapping> {
    let base = match file {
        Some(p) => ColumnMapping::from_toml_path(p)
            .with_context(|| format!("reading mapping {}", p.display()))?,
        None => ColumnMapping::identity(),
    };
    Ok(base.with_flags(flags)?)
}

/// `--grade-time`'s help, with the default from its constant.
fn ratio_share_help() -> String {
    format!(
        "Prior sigma of the blend's gyro-ratio cross-axis shares (the pitch gyros' share of the \
         yaw rate and the yaw gyro's of the pitch rate, from gyros tilted in their holder), learnt \
         from the ride in steady turns; 0: not learnt, up to {MAX_RATIO_SHARE_STD} [default: \
         {DEFAULT_RATIO_SHARE_STD}, the tune half's choice; the blend only]"
    )
}

/// `--roll-share-std`'s help, with the default from its constant.
fn roll_share_help() -> String {
    format!(
        "Prior sigma of the blend's roll-gyro share of the pitch rate (a roll gyro tilted in its \
         holder reads it through every turn), learnt from the ride; 0: not learnt, up to \
         {MAX_ROLL_SHARE_STD} [default: {DEFAULT_ROLL_SHARE_STD}; the blend only]"
    )
}

fn grade_time_help() -> String {
    format!(
        "Time constant of the blend's elevation filter, s: turns on the pitch term of the roll \
         kinematics (`phi_dot = cos(theta) wx + sin(theta) wz`, for turns on a grade), with the \
         accelerometer's x offset taken from the level opening straight or the standstills (none \
         found: no pitch term). 0: off [default: {DEFAULT_GRADE_TIME}, the tune half's choice; the \
         blend only]"
    )
}

fn count_rows(path: &Path) -> u64 {
    std::fs::File::open(path)
        .map(|f| BufReader::new(f).lines().count().saturating_sub(1) as u64)
        .unwrap_or(0)
}

/// The foreign export through its preset, as canonical CSV bytes (so the
/// streaming runner reads it like a file) and its row count.
fn load_preset(name: &str, args: &Args, ui: Ui) -> Result<(Vec<u8>, u64)> {
    let mount = args.mount.as_deref().map(Mount::from_axes).transpose()?;
    let opts = PresetOptions { mount };
    let (mut log, report) = preset::load(name, std::slice::from_ref(&args.log), &opts)
        .with_context(|| format!("reading {} through preset {name}", args.log.display()))?;
    if !ui.quiet {
        eprint!("{report}");
    }
    if preset::gnss_speed_as_wheel_speed(&mut log)? && !ui.quiet {
        eprintln!(
            "  note: no wheel speed: GNSS ground speed stands in for it (speed = gnss_speed)"
        );
    }
    let mut bytes = Vec::new();
    log.write_to(&mut bytes)?;
    Ok((bytes, (log.len() as u64).max(1)))
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let warping = match (&args.warping, args.tyre_radius, args.cog_height) {
        (Some(p), _, _) => load_warping(p)?,
        (None, Some(ct), Some(h)) => {
            WarpingFunction::Tyre(TyreGeometry::new(ct, h).context("--tyre-radius / --cog-height")?)
        }
        _ => WarpingFunction::Ideal,
    };
    let mut opts = ImuOptions {
        method: args.method,
        fc_hz: args.fc,
        warping,
        calibration: CalibrationWindow::default(),
        lean_lead: args.lean_lead,
        gyro_delay: args.gyro_delay,
        grade_time: args.grade_time.unwrap_or(DEFAULT_GRADE_TIME),
        ratio_share_std: args
            .ratio_share_std
            .unwrap_or(ImuOptions::default().ratio_share_std),
        roll_share_std: args
            .roll_share_std
            .unwrap_or(ImuOptions::default().roll_share_std),
        ..ImuOptions::default()
    };
    if !(opts.roll_share_std.is_finite()
        && (0.0..=MAX_ROLL_SHARE_STD).contains(&opts.roll_share_std))
    {
        return Err(anyhow!(
            "--roll-share-std {}: give the share's prior sigma, 0 (not learnt) to {MAX_ROLL_SHARE_STD}",
            opts.roll_share_std
        ));
    }
    if !(opts.ratio_share_std.is_finite()
        && (0.0..=MAX_RATIO_SHARE_STD).contains(&opts.ratio_share_std))
    {
        return Err(anyhow!(
            "--ratio-share-std {}: give the shares' prior sigma, 0 (not learnt) to {MAX_RATIO_SHARE_STD}",
            opts.ratio_share_std
        ));
    }
    opts.validate().map_err(|e| match e {
        ImuOptionsError::Cutoff(fc) => anyhow!(
            "--fc {fc}: give a cut-off in Hz > 0 (Boniolo: 0.1-0.4, default 0.15)"
        ),
        ImuOptionsError::GyroDelay(d) => anyhow!(
            "--gyro-delay {d}: give the gyros' filter delay in seconds, 0 to 0.5 (a 10 Hz second-order filter: 0.0225)"
        ),
        ImuOptionsError::GradeTime(t) => anyhow!(
            "--grade-time {t}: give the elevation filter's time constant in seconds, 0 (off) to 600 ({DEFAULT_GRADE_TIME}: the tune half's choice)"
        ),
        ImuOptionsError::Config(c) if c.field.starts_with("warping") => {
            anyhow!("--warping: {c}")
        }
        ImuOptionsError::Config(c) => anyhow!("{c}"),
    })?;
    if let Some(w) = &args.calibration {
        opts.calibration = parse_window(w)?;
    }
    // Only when given: the default is on, and the other methods ignore it.
    if args.grade_time.is_some_and(|t| t > 0.0) && !matches!(args.method, ImuMethod::Blend) {
        ui.warn(&format!(
            "--grade-time is used by the blend only; {} ignores it",
            args.method.name()
        ));
    }
    if args.ratio_share_std.is_some_and(|s| s > 0.0) && !matches!(args.method, ImuMethod::Blend) {
        ui.warn(&format!(
            "--ratio-share-std is used by the blend only; {} ignores it",
            args.method.name()
        ));
    }
    if args.roll_share_std.is_some_and(|s| s > 0.0) && !matches!(args.method, ImuMethod::Blend) {
        ui.warn(&format!(
            "--roll-share-std is used by the blend only; {} ignores it",
            args.method.name()
        ));
    }
    if args.gyro_delay > 0.0 && !matches!(args.method, ImuMethod::Blend) {
        ui.warn(&format!(
            "--gyro-delay is used by the blend only; {} ignores it",
            args.method.name()
        ));
    }
    let mut writer = LogWriter::create(&args.output, &OUTPUT_COLUMNS)?;
    // What made these numbers travels with them (Parquet footer, or the CSV's sidecar).
    let mut meta = Metadata::new()
        .source(args.log.display().to_string())
        .method(args.method.name())
        .param("fc_hz", args.fc)
        .param("warping", format!("{:?}", opts.warping))
        .param("calibration", format!("{:?}", opts.calibration))
        .param("lean_lead", format!("{:?}", opts.lean_lead))
        .param("gyro_delay", opts.gyro_delay);
    // The blend's only (a speed run's metadata stays what it was).
    if matches!(args.method, ImuMethod::Blend) {
        meta = meta
            .param("grade_time", opts.grade_time)
            .param("ratio_share_std", opts.ratio_share_std)
            .param("roll_share_std", opts.roll_share_std);
    }
    writer.add_metadata(&meta);
    let bar = ui.bar(args.method.name());
    let summary = if let Some(name) = &args.preset {
        let (log, total) = load_preset(name, &args, ui)?;
        let mut reader = LogReader::new(
            log.as_slice(),
            &args.log.display().to_string(),
            &ColumnMapping::identity(),
        )?;
        run_stream(&mut reader, &mut writer, opts, &mut |rows| {
            bar.set_position(rows * 1000 / total)
        })
    } else {
        let mapping = mapping_from(args.mapping.as_ref(), &args.map)?;
        let mut reader = LogReader::open(&args.log, &mapping)?;
        let total = count_rows(&args.log).max(1);
        run_stream(&mut reader, &mut writer, opts, &mut |rows| {
            bar.set_position(rows * 1000 / total)
        })
    }
    .with_context(|| format!("estimating roll over {}", args.log.display()))?;
    bar.finish_and_clear();
    if let Some(w) = &summary.window {
        // Found, not given: the user did not choose it, so say what it was.
        if w.source == CalibrationSource::Online {
            ui.warn(&format!("calibration: {w}"));
        } else if !ui.quiet {
            eprintln!("calibration: {w}");
        }
    }
    // The pitch term measures its accelerometer offset on a level window;
    // where the zero rates were learnt on-line there was none and it did
    // not run, whatever the metadata's grade_time says.
    let level = summary
        .window
        .as_ref()
        .is_some_and(|w| w.source != CalibrationSource::Online);
    if matches!(args.method, ImuMethod::Blend) && opts.grade_time > 0.0 && !level && !ui.quiet {
        eprintln!("  note: no level window to measure the accelerometer's offset on: the blend ran without its pitch term");
    }
    ui.say(&format!(
        "wrote {} ({} rows of {} read, method {}; {} rows saturated, {} rows without information yet)",
        args.output.display(),
        summary.rows_out,
        summary.rows_in,
        args.method,
        summary.saturated,
        summary.invalid
    ));
    Ok(())
}
