//! `leanest evaluate`: score estimates against a reference.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_eval::evaluate::{evaluate, EvalOptions};
use leanest_io::log::{ColumnMapping, Log};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  leanest simulate motorcycle-country --seed 1 -o run.csv\n  \
leanest estimate imu run.csv -o est.csv\n  leanest evaluate est.csv --truth run.csv --warmup 10\n\n\
Metrics (Boniolo et al.): RMSE; peak = max |error|; ESR = var(error)/var(truth); mean = bias."
)]
pub struct Args {
    /// Estimates (CSV with `t` and estimated columns, e.g. `roll`).
    est: PathBuf,
    /// Reference (CSV with `t` and `*_ref` columns, e.g. a simulated ride).
    #[arg(long)]
    truth: PathBuf,
    /// Ignore the first S seconds of the reference (filter start-up).
    #[arg(long, default_value_t = 0.0, value_name = "S")]
    warmup: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let id = ColumnMapping::identity();
    let est = Log::read_path(&args.est, &id).context("reading the estimates")?;
    let truth = Log::read_path(&args.truth, &id).context("reading the truth")?;
    let eval = evaluate(
        &est,
        &truth,
        &EvalOptions {
            warmup: args.warmup,
        },
    )?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&eval)?);
    } else {
        let _ = ui;
        println!("{}", eval.to_table());
    }
    Ok(())
}
