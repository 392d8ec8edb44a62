//! `leanest bench car`: every slope/bank method on every car scenario.

use crate::bench_split::{self, SplitArgs, System};
use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_core::observer::Tuning;
use leanest_eval::bench::{car, car_sweep};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Methods: smo (first-order sliding mode, Jaballah et al.), super-twisting,\n\
accel (accelerometer minus wheel-speed derivative), kalman (Lingman & Schmidtbauer style EKF).\n\
Scores after the 10 s calibration straight; convergence from slope +5 deg, speed +2 m/s."
)]
pub struct Args {
    /// Seeds per scenario (1..=N).
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Worker threads (with --split: draws run in parallel).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Also write the markdown table to FILE.
    #[arg(long, value_name = "FILE")]
    markdown: Option<std::path::PathBuf>,
    #[command(flatten)]
    split: SplitArgs,
    /// Log rate of the simulated rides, Hz.
    #[arg(long, default_value_t = 100.0, conflicts_with = "split")]
    rate: f64,
    /// Print every score as JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Instead of the table: sweep the sliding-mode methods' slope-rate
    /// bound and compare their chattering at equal accuracy.
    #[arg(long, conflicts_with = "split")]
    sweep: bool,
    /// Slope-rate bounds for --sweep, rad/s (comma separated).
    #[arg(long, value_delimiter = ',', requires = "sweep")]
    bounds: Vec<f64>,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    if bench_split::run(
        System::Car,
        &args.split,
        args.threads,
        args.json,
        args.markdown.as_deref(),
        ui,
    )? {
        return Ok(());
    }
    if args.sweep {
        return sweep(args, ui);
    }
    let bar = ui.bar("car bench");
    let scores = car::run(
        args.seeds.max(1),
        args.rate,
        Tuning::default(),
        &mut |what, f| {
            bar.set_message(what.to_string());
            bar.set_position((f * 1000.0) as u64);
        },
    )
    .context("car bench")?;
    bar.finish_and_clear();
    let summary = car::summarise(&scores);
    if let Some(path) = &args.markdown {
        std::fs::write(path, car::markdown(&summary))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        let out = serde_json::json!({ "scores": scores, "summary": summary });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("{}", car::markdown(&summary));
    }
    Ok(())
}

fn sweep(args: Args, ui: Ui) -> Result<()> {
    let bounds = if args.bounds.is_empty() {
        car_sweep::DEFAULT_BOUNDS.to_vec()
    } else {
        args.bounds.clone()
    };
    if let Some(b) = bounds.iter().find(|b| !(b.is_finite() && **b > 0.0)) {
        anyhow::bail!("--bounds: {b} is not a positive slope rate (rad/s)");
    }
    let bar = ui.bar("car sweep");
    let sweep = car_sweep::run(
        &bounds,
        args.seeds.max(1),
        args.rate,
        Tuning::default(),
        &mut |what, f| {
            bar.set_message(what.to_string());
            bar.set_position((f * 1000.0) as u64);
        },
    )
    .context("car sweep")?;
    bar.finish_and_clear();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&sweep)?);
    } else {
        println!("{}", car_sweep::markdown(&sweep));
    }
    Ok(())
}
