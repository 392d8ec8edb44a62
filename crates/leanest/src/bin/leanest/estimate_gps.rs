//! `leanest estimate gps`: roll and road-plane accelerations from a ride file.

use std::path::PathBuf;

use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_track::clothoid::FitMethod;
use leanest_track::handling::{corners, CornerConfig};
use leanest_track::ocp::pipeline::{estimate, Method};
use leanest_track::ocp::Params;
use leanest_track::ride::read_ride;

/// Estimator choice on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MethodArg {
    /// Optimal-control tracker.
    Ocp,
    /// Steady-state balance atan(v^2 k / g).
    Steady,
}

/// Options of `leanest estimate gps`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Ride file (.fit, .gpx, .tcx or canonical .csv with lat/lon).
    pub ride: PathBuf,
    /// Output CSV.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Estimator.
    #[arg(long, value_enum, default_value = "ocp")]
    pub method: MethodArg,
    /// OCP mesh spacing, m.
    #[arg(long, default_value_t = 0.5)]
    pub mesh: f64,
    /// OCP parameter overrides (TOML).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Write the corner table here.
    #[arg(long)]
    pub corners: Option<PathBuf>,
}

/// Run the estimate.
pub fn run(args: Args, ui: Ui) -> Result<()> {
    let params = match &args.params {
        Some(p) => Params::from_toml(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )?,
        None => Params::default(),
    };
    let ride = read_ride(&args.ride)?;
    for r in &ride.repairs {
        ui.say(&format!("repair: {r}"));
    }
    let method = match args.method {
        MethodArg::Ocp => Method::Ocp,
        MethodArg::Steady => Method::Steady,
    };
    let bar = ui.bar("estimate");
    let max_it = params.solver.max_iterations.max(1) as u64;
    let est = estimate(
        &ride,
        method,
        FitMethod::default(),
        args.mesh,
        &params,
        &mut |it, _| {
            bar.set_position((1000 * it as u64 / max_it).min(999));
        },
    )?;
    bar.finish_and_clear();
    let mut w = csv::Writer::from_path(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    w.write_record([
        "t",
        "lat",
        "lon",
        "s",
        "speed",
        "curvature",
        "roll",
        "roll_steady",
        "acc_long",
        "acc_lat",
        "slope",
    ])?;
    for i in 0..est.t.len() {
        let row = [
            est.t[i],
            est.lat[i],
            est.lon[i],
            est.s[i],
            est.speed[i],
            est.curvature[i],
            est.roll[i],
            est.roll_steady[i],
            est.acc_long[i],
            est.acc_lat[i],
            est.slope[i],
        ];
        w.write_record(row.iter().map(|v| format!("{v:.9}")))?;
    }
    w.flush()?;
    if let Some(path) = &args.corners {
        let list = corners(
            &est.s,
            &est.curvature,
            &est.speed,
            Some(&est.roll),
            &CornerConfig::default(),
        )?;
        let mut w =
            csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
        for c in list {
            w.serialize(c)?;
        }
        w.flush()?;
    }
    if let Some(c) = est.convergence {
        ui.say(&format!(
            "OCP: {} iterations, cost {:.6e}, predicted decrease {:.2e}, KKT residual {:.2e}",
            c.iterations, c.cost, c.predicted_decrease, c.kkt_residual
        ));
        if !c.converged {
            bail!(
                "OCP did not converge in {} iterations; {} was written but is NOT a converged estimate",
                c.iterations,
                args.output.display()
            );
        }
    }
    Ok(())
}
