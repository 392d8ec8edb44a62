//! `leanest bench gps`: optimal control and steady baseline on the simulated
//! bicycle scenarios over several seeds.

use crate::bench_split::{self, SplitArgs, System};
use crate::progress::Ui;
use anyhow::{Context, Result};
use leanest_eval::bench::gps::{floor_table, run_scenarios, scaling, scaling_table, table};
use leanest_track::clothoid::CourseFitConfig;
use leanest_track::ocp::Params;

/// Options of `leanest bench gps`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print JSON instead of a markdown table.
    #[arg(long)]
    pub json: bool,
    /// Seeds to run (each scenario once per seed).
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    pub seeds: Vec<u64>,
    /// Worker threads (with --split: draws run in parallel).
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Also write the markdown tables to FILE.
    #[arg(long, value_name = "FILE")]
    pub markdown: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub split: SplitArgs,
    /// OCP parameter overrides (TOML).
    #[arg(long, conflicts_with = "split")]
    pub params: Option<std::path::PathBuf>,
    /// Course-fit settings (TOML, the keys of `estimate gps --course-fit`;
    /// `speed_sigma` and `[antenna]` are always the simulated receiver's).
    #[arg(long, value_name = "FILE", conflicts_with = "split")]
    pub course_fit: Option<std::path::PathBuf>,
    /// Write per-fix truth and estimates and the OCP mesh solution as CSV
    /// files into this directory (for diagnosis).
    #[arg(long, conflicts_with = "split")]
    pub dump: Option<std::path::PathBuf>,
    /// Instead of the scenarios, time the optimal control on synthetic
    /// roads of these lengths (km, 0.5 m mesh) to check it is linear.
    #[arg(long, value_delimiter = ',', num_args = 0.., default_missing_value = "1,3,10,30,100", conflicts_with = "split")]
    pub scaling: Option<Vec<f64>>,
}

/// Run the benchmark.
pub fn run(args: Args, ui: Ui) -> Result<()> {
    if bench_split::run(
        System::Gps,
        &args.split,
        args.threads,
        args.json,
        args.markdown.as_deref(),
        ui,
    )? {
        return Ok(());
    }
    let params = match &args.params {
        Some(p) => Params::from_toml(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )?,
        None => Params::default(),
    };
    let fit = match &args.course_fit {
        Some(p) => leanest_pipeline::gps::read_course_fit(p)?,
        None => CourseFitConfig::default(),
    };
    if let Some(kms) = &args.scaling {
        let rows = scaling(kms, &params)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&rows)?);
        } else {
            print!("{}", scaling_table(&rows));
        }
        return Ok(());
    }
    let bar = ui.bar("bench gps");
    let scores = run_scenarios(
        &args.seeds,
        &params,
        &fit,
        args.dump.as_deref(),
        &mut |line| bar.suspend(|| ui.tell(line, args.json)),
        &mut |share| bar.set_position((1000.0 * share) as u64),
    )?;
    bar.finish_and_clear();
    if let Some(path) = &args.markdown {
        std::fs::write(path, table(&scores))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&scores)?);
    } else {
        print!("{}", table(&scores));
        println!(
            "\nWhat the fixes cannot see: the truth's part above their Nyquist frequency, at the fixes (an estimate exact below it and blind above it errs by this):\n"
        );
        print!("{}", floor_table(&scores));
    }
    Ok(())
}
