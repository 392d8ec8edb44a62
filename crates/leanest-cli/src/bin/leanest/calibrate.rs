//! `leanest calibrate warping`: fit the speed method's warping from circles.

use crate::estimate_imu::{mapping_from, parse_window};
use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_io::log::{LogReader, Row};
use leanest_pipeline::imu_pipeline::warping_fit::{FitOptions, WarpingFitter};
use leanest_pipeline::imu_pipeline::CalibrationWindow;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Finds steady-state segments (constant speed and yaw rate for >= --min-segment s), \
computes phi_tilde = atan(v*wz/g) there and fits roll_ref = W(phi_tilde), an odd polynomial, by least \
squares. Example:\n  leanest simulate motorcycle-circles --seed 1001 -o circles.csv\n  \
leanest calibrate warping circles.csv -o warping.toml\n  leanest estimate imu run.csv -o est.csv --method speed --warping warping.toml"
)]
pub struct Args {
    /// Log of steady circles with a reference roll.
    log: PathBuf,
    /// Output warping file (TOML).
    #[arg(short, long)]
    output: PathBuf,
    /// Reference roll column.
    #[arg(long, default_value = "roll_ref", value_name = "COL")]
    reference: String,
    /// Odd polynomial terms (x, x^3, ...), 1 to 5.
    #[arg(long, default_value_t = 3)]
    terms: usize,
    /// Shortest steady segment, s (after trimming 2 s at each end).
    #[arg(long, default_value_t = 4.0, value_name = "S")]
    min_segment: f64,
    /// Gyro calibration window START:END, s (default: detected opening straight).
    #[arg(long, value_name = "START:END")]
    calibration: Option<String>,
    /// Map a column: COL=SRC:UNIT (repeatable).
    #[arg(long = "map", value_name = "COL=SRC:UNIT")]
    map: Vec<String>,
    /// Column mapping file (TOML).
    #[arg(long, value_name = "FILE.toml")]
    mapping: Option<PathBuf>,
    /// Print the fit as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    if !(1..=5).contains(&args.terms) {
        bail!("--terms {}: give 1 to 5 odd terms", args.terms);
    }
    let opts = FitOptions {
        reference: args.reference.clone(),
        terms: args.terms,
        min_segment_s: args.min_segment,
        calibration: match &args.calibration {
            Some(w) => parse_window(w)?,
            None => CalibrationWindow::default(),
        },
        ..FitOptions::default()
    };
    let mapping = mapping_from(args.mapping.as_ref(), &args.map)?;
    let mut reader = LogReader::open(&args.log, &mapping)?;
    let mut fitter = WarpingFitter::new(opts, reader.names(), reader.file())?;
    let mut row = Row::new();
    while reader.next_row(&mut row)? {
        fitter.push(row.t(), &row.values);
    }
    let fit = fitter
        .finish()
        .with_context(|| format!("fitting the warping on {}", args.log.display()))?;
    std::fs::write(&args.output, fit.to_toml(args.terms))
        .with_context(|| format!("writing {}", args.output.display()))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&fit.segments)?);
        return Ok(());
    }
    let d = f64::to_degrees;
    ui.say(&format!(
        "{} steady segments; residual RMS {:.3} deg, max {:.3} deg; yaw zero {:+.3} deg/s",
        fit.segments.len(),
        d(fit.rms),
        d(fit.max_abs),
        d(fit.yaw_zero)
    ));
    ui.say("|   t from |     t to | speed m/s | yaw deg/s | phi_tilde deg | roll_ref deg | W deg | residual deg |");
    ui.say("|---|---|---|---|---|---|---|---|");
    for s in &fit.segments {
        ui.say(&format!(
            "| {:8.1} | {:8.1} | {:9.2} | {:9.2} | {:13.2} | {:12.2} | {:5.2} | {:12.3} |",
            s.span[0],
            s.span[1],
            s.speed,
            d(s.yaw_rate),
            d(s.phi_tilde),
            d(s.roll_ref),
            d(s.roll_ref + s.residual),
            d(s.residual)
        ));
    }
    let c: Vec<String> = fit.polynomial.coefficients[..args.terms]
        .iter()
        .map(|c| format!("{c:.6}"))
        .collect();
    ui.say(&format!(
        "W(x) coefficients (x, x^3, ...): [{}], valid for |x| <= {:.2} deg; wrote {}",
        c.join(", "),
        d(fit.polynomial.x_max),
        args.output.display()
    ));
    Ok(())
}
