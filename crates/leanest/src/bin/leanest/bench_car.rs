//! `leanest bench car`: every slope/bank method on every car scenario.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest::bench::car;
use leanest_core::observer::Tuning;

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
    /// Log rate of the simulated rides, Hz.
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    /// Print every score as JSON instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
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
    if args.json {
        let out = serde_json::json!({ "scores": scores, "summary": summary });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("{}", car::markdown(&summary));
    }
    Ok(())
}
