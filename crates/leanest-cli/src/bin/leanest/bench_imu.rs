//! `leanest bench imu`: every roll method on every motorcycle scenario.

use crate::bench_split::{self, SplitArgs, System};
use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_eval::bench::imu::{run_bench, BenchOptions};
use leanest_pipeline::imu_pipeline::MAX_RATIO_SHARE_STD;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Each scenario x seed is simulated once (default sensor errors: gyro turn-on \
biases uniform +-1 deg/s, ...), every method runs on the same ride with the calibration `estimate imu` \
finds (standstills at the city's lights, the opening straight elsewhere), the first 10 s are not scored. The speed method and the blend use a warping fitted on \
motorcycle-circles with a seed outside the test set; the speed method and the blend learn the rider's \
lean lead from each ride (speed-steady, blend-steady: the same without that correction).\n\n\
--split tune|test runs the populations instead (every motorcycle family's first --draws seeds of that half, \
each draw its own machine, rider, road and sensors; every method with the defaults of `estimate imu`, \
nothing about the ride told) and prints median / p95 / worst per family and method."
)]
pub struct Args {
    /// Number of seeds (1..=N) of the fixed scenarios.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Only these scenarios (repeatable; default every motorcycle-*).
    #[arg(long = "scenario", value_name = "NAME", conflicts_with = "split")]
    scenarios: Vec<String>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Also write the markdown tables to FILE.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// With --split: the blend's pitch term at this time constant, s, as
    /// `estimate imu --grade-time` (0: off) [default: estimate imu's].
    #[arg(long, value_name = "SECONDS", requires = "split")]
    grade_time: Option<f64>,
    /// With --split: the prior sigma of the blend's gyro-ratio cross-axis
    /// shares, as `estimate imu --ratio-share-std` (0: not learnt)
    /// [default: estimate imu's, 0].
    #[arg(long, value_name = "SIGMA", requires = "split")]
    ratio_share_std: Option<f64>,
    #[command(flatten)]
    split: SplitArgs,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    if let Some(t) = args.grade_time {
        if !(t.is_finite() && (0.0..=600.0).contains(&t)) {
            anyhow::bail!(
                "--grade-time {t}: give the elevation filter's time constant in seconds, 0 (off) to 600"
            );
        }
    }
    if let Some(s) = args.ratio_share_std {
        if !(s.is_finite() && (0.0..=MAX_RATIO_SHARE_STD).contains(&s)) {
            anyhow::bail!(
                "--ratio-share-std {s}: give the shares' prior sigma, 0 (not learnt) to {MAX_RATIO_SHARE_STD}"
            );
        }
    }
    if bench_split::run(
        System::Imu(args.grade_time, args.ratio_share_std),
        &args.split,
        args.threads,
        args.json,
        args.markdown.as_deref(),
        ui,
    )? {
        return Ok(());
    }
    let mut opts = BenchOptions {
        seeds: args.seeds,
        threads: args.threads,
        ..BenchOptions::default()
    };
    if !args.scenarios.is_empty() {
        opts.scenarios = args.scenarios;
    }
    let start = std::time::Instant::now();
    let quiet = ui.quiet;
    let report = run_bench(&opts, &|line: &str| {
        if !quiet {
            eprintln!("  {line}");
        }
    })?;
    let md = report.to_markdown();
    if let Some(path) = &args.markdown {
        std::fs::write(path, &md).with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{md}");
        ui.say(&format!(
            "bench took {:.0} s",
            start.elapsed().as_secs_f64()
        ));
    }
    Ok(())
}
