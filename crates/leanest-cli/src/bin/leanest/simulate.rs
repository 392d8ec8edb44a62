//! `leanest simulate`: a named scenario into a canonical log with truth.

use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_io::log::Log;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::{simulate, SimulatedRide};
use leanest_sim::scenario::{self, Scenario, SCENARIOS};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(after_help = "Scenarios: run `leanest simulate --list`.\n\
Every scenario opens with >= 10 s of straight, level road at constant speed (gyro calibration).\n\
The CSV holds the sensors (gyro_x .. course, SI units, empty cells between GNSS fixes)\n\
and the truth they were made from (*_ref: roll_ref, bank_ref, slope_ref, gyro_x_ref, ...).")]
pub struct Args {
    /// Scenario name (see --list).
    #[arg(required_unless_present_any = ["list"])]
    scenario: Option<String>,
    /// Seed of every random draw (sensor errors, rider oscillation).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output file: CSV, or Parquet when the name ends in .parquet.
    #[arg(short, long, required_unless_present_any = ["list", "print_params"])]
    output: Option<PathBuf>,
    /// Output sample rate, Hz.
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    /// TOML file overriding any vehicle, rider, sensor or origin parameter
    /// (see --print-params for every key and its default). Not to be
    /// confused with the global --config, which names a leanest.toml.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Print the scenario's full parameter set as TOML and exit.
    #[arg(long)]
    print_params: bool,
    /// List the scenarios with a line on each.
    #[arg(long)]
    list: bool,
    /// Print the ride's summary as JSON.
    #[arg(long)]
    json: bool,
}

/// The configuration for `scenario`, with the overrides of `file` if given.
pub fn config_for(scenario: &Scenario, file: Option<&PathBuf>) -> Result<SimConfig> {
    let cfg = SimConfig::for_scenario(scenario);
    match file {
        None => Ok(cfg),
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            cfg.with_overrides(&text)
                .with_context(|| format!("in {}", path.display()))
        }
    }
}

/// `simulate` for a car scenario: same options, the car's own model.
fn run_car(car: &leanest_sim::car::CarScenario, args: &Args, ui: Ui) -> Result<()> {
    let overrides = match &args.params {
        Some(p) => {
            Some(std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?)
        }
        None => None,
    };
    if args.print_params {
        print!(
            "{}",
            leanest_sim::car::config_for(car, overrides.as_deref())?.to_toml()
        );
        return Ok(());
    }
    let Some(out) = &args.output else {
        bail!("say where to write the ride: -o FILE.csv")
    };
    let bar = ui.bar(car.name);
    let ride = leanest_sim::car::simulate_named(
        car.name,
        overrides.as_deref(),
        args.seed,
        args.rate,
        &mut |f| bar.set_position((f * 1000.0) as u64),
    )
    .with_context(|| format!("simulating {}", car.name))?;
    bar.finish_and_clear();
    ride_log(&ride, &out.display().to_string())?
        .write_path(out)
        .with_context(|| format!("writing {}", out.display()))?;
    if args.json {
        println!(
            "{}",
            serde_json::json!({"scenario": car.name, "seed": args.seed, "rows": ride.len(), "columns": ride.names})
        );
    } else {
        ui.say(&format!(
            "wrote {} ({} rows, {} columns)",
            out.display(),
            ride.len(),
            ride.names.len()
        ));
    }
    Ok(())
}

/// Find a scenario or say which exist.
pub fn scenario_named(name: &str) -> Result<&'static Scenario> {
    scenario::find(name).with_context(|| {
        let names: Vec<&str> = SCENARIOS
            .iter()
            .map(|s| s.name)
            .chain(leanest_sim::car::CAR_SCENARIOS.iter().map(|s| s.name))
            .collect();
        format!(
            "no scenario named '{name}'; choose one of: {}",
            names.join(", ")
        )
    })
}

/// Simulate with a progress bar.
pub fn simulate_with_bar(
    ui: Ui,
    scenario: &Scenario,
    cfg: &SimConfig,
    seed: u64,
    rate: f64,
) -> Result<SimulatedRide> {
    let bar = ui.bar(scenario.name);
    let ride = simulate(scenario, cfg, seed, rate, &mut |f| {
        bar.set_position((f * 1000.0) as u64)
    })
    .with_context(|| format!("simulating {}", scenario.name))?;
    bar.finish_and_clear();
    Ok(ride)
}

/// The ride as a canonical log.
pub fn ride_log(ride: &SimulatedRide, source: &str) -> Result<Log> {
    Ok(Log::from_columns(
        source,
        ride.names.clone(),
        ride.columns.clone(),
    )?)
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    if args.list {
        let names = SCENARIOS.iter().map(|s| (s.name, s.description));
        let cars = leanest_sim::car::CAR_SCENARIOS
            .iter()
            .map(|s| (s.name, s.description));
        let all: Vec<(&str, &str)> = names.chain(cars).collect();
        let width = all.iter().map(|s| s.0.len()).max().unwrap_or(0);
        for (name, description) in all {
            println!("{name:width$}  {description}");
        }
        return Ok(());
    }
    let Some(name) = args.scenario.as_deref() else {
        bail!("name a scenario (see --list)")
    };
    if let Some(car) = leanest_sim::car::find(name) {
        return run_car(car, &args, ui);
    }
    let scenario = scenario_named(name)?;
    let cfg = config_for(scenario, args.params.as_ref())?;
    if args.print_params {
        print!("{}", cfg.to_toml());
        return Ok(());
    }
    let Some(out) = args.output else {
        bail!("say where to write the ride: -o FILE.csv")
    };
    let ride = simulate_with_bar(ui, scenario, &cfg, args.seed, args.rate)?;
    let log = ride_log(&ride, &out.display().to_string())?;
    log.write_path(&out)
        .with_context(|| format!("writing {}", out.display()))?;
    let summary = leanest_eval::demo::RideSummary::of(&ride);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        ui.say(&format!(
            "wrote {} ({} rows, {} columns)",
            out.display(),
            ride.len(),
            ride.names.len()
        ));
        ui.say(&summary.to_text());
    }
    Ok(())
}
