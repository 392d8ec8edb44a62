//! `leanest report`: one self-contained HTML file of an estimate.

use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_eval::report::{render, ReportInput};
use leanest_io::log::{ColumnMapping, Log};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "The file opens offline (no scripts, no fonts, no network): roll against time with\n\
the reference and the error, the track coloured by lean, the g-g diagram with the\n\
friction ellipse, a lean histogram, the corners, and a benchmark table if given.\n\n\
Example:\n  leanest simulate motorcycle-country -o run.csv\n  leanest report run.csv -o report.html"
)]
pub struct Args {
    /// Estimate (or any canonical log: a simulated ride reports its own truth).
    est: PathBuf,
    /// Reference log with `*_ref` columns.
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Output HTML file.
    #[arg(short, long, default_value = "report.html")]
    output: PathBuf,
    /// A Markdown benchmark table to include (e.g. from `leanest bench imu --markdown`).
    #[arg(long, value_name = "FILE.md")]
    bench: Option<PathBuf>,
    /// Longitudinal friction coefficient of the ellipse on the g-g diagram.
    #[arg(long, default_value_t = 1.0)]
    mu_x: f64,
    /// Lateral friction coefficient of the ellipse.
    #[arg(long, default_value_t = 1.0)]
    mu_y: f64,
    /// Seconds at the start excluded from the scores.
    #[arg(long, default_value_t = 0.0)]
    warmup: f64,
    /// Title (default: the file name).
    #[arg(long)]
    title: Option<String>,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let id = ColumnMapping::identity();
    let est = Log::read_path(&args.est, &id).context("reading the estimate")?;
    let truth = args
        .truth
        .as_ref()
        .map(|p| Log::read_path(p, &id))
        .transpose()
        .context("reading the truth")?;
    let bench = args
        .bench
        .as_ref()
        .map(|p| std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display())))
        .transpose()?;
    let html = render(&ReportInput {
        title: args
            .title
            .unwrap_or_else(|| format!("leanest report: {}", args.est.display())),
        est: Some(&est),
        truth: truth.as_ref(),
        method: None,
        params: Vec::new(),
        bench_markdown: bench,
        mu: (args.mu_x, args.mu_y),
        warmup: args.warmup,
    });
    std::fs::write(&args.output, html)
        .with_context(|| format!("writing {}", args.output.display()))?;
    ui.say(&format!("wrote {}", args.output.display()));
    Ok(())
}
