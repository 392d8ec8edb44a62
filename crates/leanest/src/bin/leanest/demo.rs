//! `leanest demo`: the README's main command, a tour on built-in defaults.

use crate::progress::Ui;
use crate::simulate::{config_for, ride_log, scenario_named, simulate_with_bar};
use anyhow::{Context, Result};
use leanest_sim::ride::Ride;
use serde::Serialize;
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
}

/// What a ride was like, from its truth columns.
#[derive(Debug, Clone, Serialize)]
pub struct RideSummary {
    /// Scenario.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Rows.
    pub rows: usize,
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Mean speed, m/s.
    pub mean_speed: f64,
    /// Top speed, m/s.
    pub max_speed: f64,
    /// Largest lean either way, degrees.
    pub max_lean_deg: f64,
    /// Largest roll rate, degrees/s.
    pub max_roll_rate_deg_s: f64,
    /// Largest lateral acceleration, g.
    pub max_lateral_g: f64,
    /// Hardest braking, g.
    pub max_braking_g: f64,
    /// Steepest slope either way, %.
    pub max_slope_pct: f64,
    /// Largest bank either way, degrees.
    pub max_bank_deg: f64,
    /// GNSS fixes in the log.
    pub gnss_fixes: usize,
}

fn max_abs(x: Option<&[f64]>) -> f64 {
    x.unwrap_or(&[])
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

impl RideSummary {
    /// Summarise `ride`.
    pub fn of(ride: &Ride) -> RideSummary {
        let g = leanest_core::G;
        let t = ride.column("t").unwrap_or(&[]);
        let duration_s = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
        let distance_m = ride
            .column("distance_ref")
            .and_then(|d| d.last().copied())
            .unwrap_or(0.0);
        let braking = ride
            .column("acc_long_ref")
            .unwrap_or(&[])
            .iter()
            .fold(0.0f64, |m, a| m.max(-a));
        RideSummary {
            scenario: ride.scenario.clone(),
            seed: ride.seed,
            rows: ride.len(),
            duration_s,
            distance_m,
            mean_speed: if duration_s > 0.0 {
                distance_m / duration_s
            } else {
                0.0
            },
            max_speed: max_abs(ride.column("speed_ref")),
            max_lean_deg: max_abs(ride.column("roll_ref")).to_degrees(),
            max_roll_rate_deg_s: max_abs(ride.column("gyro_x_ref")).to_degrees(),
            max_lateral_g: max_abs(ride.column("acc_lat_ref")) / g,
            max_braking_g: braking / g,
            max_slope_pct: max_abs(ride.column("slope_ref")).tan() * 100.0,
            max_bank_deg: max_abs(ride.column("bank_ref")).to_degrees(),
            gnss_fixes: ride
                .column("lat")
                .unwrap_or(&[])
                .iter()
                .filter(|v| v.is_finite())
                .count(),
        }
    }

    /// A few human lines.
    pub fn to_text(&self) -> String {
        format!(
            "{} (seed {}): {:.0} s, {:.2} km, speed {:.1} m/s mean / {:.1} max, lean up to {:.1} deg \
             (roll rate {:.0} deg/s), lateral {:.2} g, braking {:.2} g, slope up to {:.1} %, bank up to {:.1} deg, \
             {} GNSS fixes",
            self.scenario,
            self.seed,
            self.duration_s,
            self.distance_m / 1000.0,
            self.mean_speed,
            self.max_speed,
            self.max_lean_deg,
            self.max_roll_rate_deg_s,
            self.max_lateral_g,
            self.max_braking_g,
            self.max_slope_pct,
            self.max_bank_deg,
            self.gnss_fixes
        )
    }
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("creating {}", args.out_dir.display()))?;
    let mut summaries = Vec::new();
    let mut logs = Vec::new();
    for name in ["motorcycle-country", "bicycle-criterium"] {
        let scenario = scenario_named(name)?;
        let cfg = config_for(scenario, None)?;
        let ride = simulate_with_bar(ui, scenario, &cfg, args.seed, 100.0)?;
        let path = args.out_dir.join(format!("{name}.csv"));
        let log = ride_log(&ride, &path.display().to_string())?;
        log.write_path(&path)
            .with_context(|| format!("writing {}", path.display()))?;
        logs.push(log);
        let summary = RideSummary::of(&ride);
        if !args.json {
            ui.say(&format!("{}\n  -> {}", summary.to_text(), path.display()));
        }
        summaries.push(summary);
    }
    let report = args.out_dir.join("report.html");
    let html = leanest::report::render(&leanest::report::ReportInput {
        title: "leanest demo: motorcycle-country".to_string(),
        est: logs.first(),
        truth: None,
        method: Some("simulated ride (truth and sensors)".to_string()),
        params: vec![("seed".to_string(), args.seed.to_string())],
        bench_markdown: None,
        mu: (1.0, 1.0),
        warmup: 0.0,
    });
    std::fs::write(&report, html).with_context(|| format!("writing {}", report.display()))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summaries)?);
    } else {
        ui.say(&format!("report: {}", report.display()));
    }
    Ok(())
}
