//! `--split tune|test [--draws N] [--families A,B]` of `bench imu|gps|car`:
//! the population bench ([`leanest_eval::bench::split`]) instead of the
//! fixed scenarios' seeds.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_eval::bench::split::{self, Split, SplitOptions, SplitReport, DEFAULT_DRAWS};
use std::path::Path;

/// A half of the population seeds.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplitArg {
    /// Seeds 1000-1999: choose defaults and tuned constants here.
    Tune,
    /// Seeds 2000-2999: what the README reports.
    Test,
}

impl From<SplitArg> for Split {
    fn from(s: SplitArg) -> Split {
        match s {
            SplitArg::Tune => Split::Tune,
            SplitArg::Test => Split::Test,
        }
    }
}

/// The population options shared by the three benches.
#[derive(clap::Args, Debug, Clone, PartialEq)]
pub struct SplitArgs {
    /// Score populations of rides instead of the scenarios' seeds: every
    /// family's first `--draws` seeds of this half, median / p95 / worst per
    /// family and method.
    #[arg(long, value_enum, conflicts_with = "seeds")]
    pub split: Option<SplitArg>,
    /// Draws per family with --split [default: 20].
    #[arg(long, value_name = "N", requires = "split")]
    pub draws: Option<usize>,
    /// Only these families with --split (comma separated; default: the
    /// bench's own list).
    #[arg(long, value_delimiter = ',', value_name = "A,B", requires = "split")]
    pub families: Vec<String>,
}

/// Which system.
#[derive(Debug, Clone, Copy)]
pub enum System {
    /// `bench imu`, with the blend's pitch term's time constant and its
    /// gyro-ratio shares' prior (`None`: `estimate imu`'s defaults).
    Imu(Option<f64>, Option<f64>),
    /// `bench gps`.
    Gps,
    /// `bench car`.
    Car,
}

/// Run the split bench of `system` when `--split` was given; `Ok(false)`
/// when it was not (the caller runs its seed bench).
pub fn run(
    system: System,
    args: &SplitArgs,
    threads: usize,
    json: bool,
    markdown: Option<&Path>,
    ui: Ui,
) -> Result<bool> {
    let Some(half) = args.split else {
        return Ok(false);
    };
    let opts = SplitOptions {
        split: half.into(),
        draws: args.draws.unwrap_or(DEFAULT_DRAWS),
        families: args.families.clone(),
        threads: threads.max(1),
    };
    let name = match system {
        System::Imu(..) => "imu",
        System::Gps => "gps",
        System::Car => "car",
    };
    let bar = ui.bar(&format!("bench {name}"));
    let progress = |done: usize, total: usize, what: &str| {
        bar.set_message(what.to_string());
        bar.set_position((1000 * done / total.max(1)) as u64);
    };
    let start = std::time::Instant::now();
    let report: SplitReport = match system {
        System::Imu(None, None) => split::imu::run(&opts, &progress),
        System::Imu(t, s) => {
            let d = leanest_pipeline::imu::ImuOptions::default();
            split::imu::run_grade(
                &opts,
                t.unwrap_or(d.grade_time),
                s.unwrap_or(d.ratio_share_std),
                &progress,
            )
        }
        System::Gps => split::gps::run(&opts, &progress),
        System::Car => split::car::run(&opts, &progress),
    }
    .with_context(|| format!("bench {name} --split {}", opts.split.name()))?;
    bar.finish_and_clear();
    let md = report.to_markdown();
    if let Some(path) = markdown {
        std::fs::write(path, &md).with_context(|| format!("writing {}", path.display()))?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{md}");
    }
    if !ui.quiet {
        eprintln!(
            "bench {name} --split {} --draws {}: {:.0} s on {} threads",
            opts.split.name(),
            opts.draws,
            start.elapsed().as_secs_f64(),
            opts.threads
        );
    }
    Ok(true)
}
