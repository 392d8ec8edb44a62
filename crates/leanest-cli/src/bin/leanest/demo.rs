//! `leanest demo`: the README's main command, a tour on built-in defaults.

use crate::progress::Ui;
use crate::simulate::{config_for, ride_log, scenario_named, simulate_with_bar};
use anyhow::{Context, Result};
use leanest_eval::demo::{self, country_blend, gps, gps_table, headline, RideSummary};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Folder for the demo's files.
    #[arg(long, default_value = "leanest-demo")]
    out_dir: PathBuf,
    /// Seed of the simulated rides.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    /// Skip the optimal-control GPS estimate of the bicycle ride (about
    /// 2 s per km); the steady baseline still runs.
    #[arg(long)]
    no_ocp: bool,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    use leanest_eval::bench;
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("creating {}", args.out_dir.display()))?;
    let mut summaries = Vec::new();
    let mut rides = Vec::new();
    for name in ["motorcycle-country", "bicycle-criterium"] {
        let scenario = scenario_named(name)?;
        let cfg = config_for(scenario, None)?;
        let ride = simulate_with_bar(ui, scenario, &cfg, args.seed, 100.0)?;
        let path = args.out_dir.join(format!("{name}.csv"));
        ride_log(&ride, &path.display().to_string())?
            .write_path(&path)
            .with_context(|| format!("writing {}", path.display()))?;
        let summary = RideSummary::of(&ride);
        if !args.json {
            ui.say(&format!("{}\n  -> {}", summary.to_text(), path.display()));
        }
        summaries.push(summary);
        rides.push(ride);
    }

    // Roll: every method and baseline on every motorcycle scenario, this seed.
    let bar = ui.bar("bench imu");
    let imu_opts = bench::imu::BenchOptions {
        seeds: 1,
        first_seed: args.seed,
        ..Default::default()
    };
    let imu = bench::imu::run_bench(&imu_opts, &|_| bar.inc(150))?;
    bar.finish_and_clear();
    let imu_md = imu.to_markdown();

    // Car slope and bank: every observer on every car scenario.
    let bar = ui.bar("bench car");
    let car = bench::car::run(1, 100.0, Default::default(), &mut |_, f| {
        bar.set_position((f * 1000.0) as u64)
    })?;
    bar.finish_and_clear();
    let car_md = bench::car::markdown(&bench::car::summarise(&car));

    // The blend on the country ride, scored and reported against its truth.
    let est_path = args.out_dir.join("motorcycle-country-blend.csv");
    let demo::CountryBlend {
        est,
        truth,
        eval,
        opts,
    } = country_blend(
        &rides[0],
        &imu_opts,
        &est_path.display().to_string(),
        "motorcycle-country.csv",
    )?;
    est.write_path(&est_path)
        .with_context(|| format!("writing {}", est_path.display()))?;

    // The bicycle: roll and accelerations from its GNSS fixes alone.
    let bicycle = &rides[1];
    let bike_cfg = config_for(scenario_named(&bicycle.scenario)?, None)?;
    let bike_truth = ride_log(bicycle, &format!("{}.csv", bicycle.scenario))?;
    let methods: &[leanest_track::ocp::pipeline::GpsMethod] = if args.no_ocp {
        &[leanest_track::ocp::pipeline::GpsMethod::Steady]
    } else {
        &[
            leanest_track::ocp::pipeline::GpsMethod::Steady,
            leanest_track::ocp::pipeline::GpsMethod::Ocp,
        ]
    };
    let bar = ui.bar("estimate gps");
    let gps_runs = gps::run(bicycle, &bike_cfg, &bike_truth, methods, 0.0, &mut |f| {
        bar.set_position((f * 1000.0) as u64)
    })?;
    bar.finish_and_clear();
    for r in &gps_runs {
        for w in &r.warnings {
            ui.warn(&format!("{} ({}): {w}", bicycle.scenario, r.method));
        }
        let path = args
            .out_dir
            .join(format!("{}-gps-{}.csv", bicycle.scenario, r.method));
        r.est
            .write_path(&path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let gps_md = gps_table(&bicycle.scenario, &gps_runs);
    // The report shows the paper's method when it ran, the baseline else.
    let shown = gps_runs
        .iter()
        .find(|r| r.method == "ocp")
        .or_else(|| gps_runs.first())
        .context("no GPS estimate")?;

    let report = args.out_dir.join("report.html");
    let bench_md = format!("{}\n\n{}", headline(&imu_md), car_md);
    let motorcycle = leanest_eval::report::ReportInput {
        title: "Motorcycle: roll on motorcycle-country (blend, IMU and wheel speed)".to_string(),
        est: Some(&est),
        truth: Some(&truth),
        method: Some(
            "blend (Kalman filter over Boniolo's speed- and gyro-based LF roll)".to_string(),
        ),
        params: vec![
            ("seed".to_string(), args.seed.to_string()),
            ("fc".to_string(), format!("{} Hz", opts.fc_hz)),
            (
                "warping".to_string(),
                format!(
                    "fitted on motorcycle-circles seed {}",
                    imu_opts.warping_seed
                ),
            ),
        ],
        bench_markdown: Some(bench_md),
        mu: (1.0, 1.0),
        warmup: imu_opts.warmup_s,
        start_line: None,
        provenance: Vec::new(),
        ..Default::default()
    };
    let bike = leanest_eval::report::ReportInput {
        title: format!(
            "Bicycle: roll on {} from GPS alone ({})",
            bicycle.scenario, shown.method
        ),
        est: Some(&shown.est),
        truth: Some(&bike_truth),
        method: Some(match shown.method {
            "ocp" => "ocp (Zignoli: optimal-control tracker of the GNSS track)".to_string(),
            _ => "steady (balance in a steady turn, atan(v^2 k / g))".to_string(),
        }),
        params: vec![
            ("seed".to_string(), args.seed.to_string()),
            ("mesh".to_string(), "0.5 m".to_string()),
            (
                "time base".to_string(),
                format!(
                    "each fix placed at the instant it describes ({} s GNSS latency)",
                    bike_cfg.sensors.gnss.latency
                ),
            ),
        ],
        bench_markdown: Some(gps_md.clone()),
        mu: (0.8, 0.8),
        warmup: 0.0,
        start_line: None,
        provenance: Vec::new(),
        ..Default::default()
    };
    let html = leanest_eval::report::render_all("leanest demo", &[motorcycle, bike]);
    std::fs::write(&report, html).with_context(|| format!("writing {}", report.display()))?;
    if args.json {
        let gps_json: Vec<_> = gps_runs
            .iter()
            .map(|r| {
                serde_json::json!({
                    "method": r.method,
                    "seconds": r.seconds,
                    "iterations": r.solver.map(|s| s.0),
                    "converged": r.solver.is_none_or(|s| s.1),
                    "eval": r.eval,
                })
            })
            .collect();
        let out = serde_json::json!({ "rides": summaries, "imu": imu, "car": bench::car::summarise(&car), "country_blend": eval, "bicycle_gps": gps_json });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "\nRoll error in degrees, RMSE / peak, seed {} (10 s calibration not scored):\n\n{}",
            args.seed,
            headline(&imu_md)
        );
        println!("\nCar slope and bank, seed 1:\n\n{car_md}");
        println!("blend on motorcycle-country:\n{}", eval.to_table());
        println!(
            "GPS only on {} (1 Hz fixes, scored at the instant each fix describes), seed {}:\n\n{gps_md}",
            bicycle.scenario, args.seed
        );
        println!("report: {}", report.display());
    }
    Ok(())
}
