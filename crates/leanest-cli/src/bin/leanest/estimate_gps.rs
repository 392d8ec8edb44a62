//! `leanest estimate gps`: roll and road-plane accelerations from a ride file,
//! optionally validated against the log's own IMU (`--reference imu`).

use std::path::{Path, PathBuf};

use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_eval::gps_reference::{
    validate, LatencyConfig, ReferenceOptions, RollScore, Validation,
};
use leanest_io::log::{ColumnMapping, Log, Metadata};
use leanest_io::ride::{detect_format, read_ride, Format, Ride};
use leanest_pipeline::gps::{self, Estimate, GpsMethod, GpsOptions};
use leanest_track::clothoid::{CourseFitConfig, FitMethod};
use leanest_track::handling::{corners, CornerConfig};
use leanest_track::vehicle::with_overrides;

/// Estimator choice on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MethodArg {
    /// Optimal-control tracker.
    Ocp,
    /// Steady-state balance atan(v^2 k / g).
    Steady,
}

/// What to score the GPS estimate against.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum ReferenceArg {
    /// The log's own IMU (Boniolo's blend), after correcting the GNSS latency.
    Imu,
}

/// Options of `leanest estimate gps`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Ride file (.fit, .gpx, .tcx or canonical .csv with lat/lon).
    pub ride: PathBuf,
    /// Output file: CSV, or Parquet when it ends in .parquet.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Estimator.
    #[arg(long, value_enum, default_value = "ocp")]
    pub method: MethodArg,
    /// OCP mesh spacing, m.
    #[arg(long, default_value_t = 0.5)]
    pub mesh: f64,
    /// The vehicle: a preset (road-bike, mtb, city-bike, motorcycle,
    /// motorcycle-track) or a
    /// TOML file of model parameters with an optional `base = "PRESET"`.
    /// A preset is the model's mass, CoG height, inertia, power, limits,
    /// tyre cross-section and the speed below which it is standing.
    #[arg(long, value_name = "NAME|FILE", default_value = "road-bike")]
    pub vehicle: String,
    /// Tyre cross-section radius, m (overrides the vehicle's): the reported
    /// roll is the machine's, `phi0 + asin(ct sin(phi0) / rho) - psi` of the
    /// balance lean phi0, with `rho = sqrt((h - ct)^2 + d^2)` and `psi =
    /// atan(d / (h - ct))` for the rider's `--hang-off` d (`rho = h - ct`,
    /// `psi = 0` for a rider leaning with the machine).
    #[arg(long, value_name = "M")]
    pub tyre_radius: Option<f64>,
    /// How far the rider moves the combined centre of mass inside the
    /// machine's plane in corners, m (overrides the vehicle's: 0 leaning
    /// with the machine, 0.045 for `motorcycle`, whose rider's posture is
    /// unknown, 0.09 for `motorcycle-track`'s hanging off).
    #[arg(long, value_name = "M")]
    pub hang_off: Option<f64>,
    /// Height of the centre of mass of vehicle and rider, m (overrides the
    /// vehicle's; the pendulum's length and the tyre correction's h).
    #[arg(long, value_name = "M")]
    pub cog_height: Option<f64>,
    /// OCP parameter overrides (TOML), applied over the vehicle.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Time the rider's lean leads the path, s (overrides the params
    /// file's `lean_lead`; the vehicle's by default: 0.4 s for the bicycle
    /// presets, a population-typical rider lead plus receiver delay, 0 for
    /// the motorcycles, the paper's model; on a positions-only ride whose
    /// ~1 s fixes look receiver-smoothed the bicycle presets add up to
    /// 1.2 s, `smoothed_fix_lead`, the more the heavier the smoothing
    /// reads, also on top of this flag's value): the roll is
    /// read that far ahead, and with an `[antenna]` mount in
    /// `--course-fit` the antenna's lean and swing are placed by it too.
    /// GPS alone cannot see it: `--reference imu` on a ride logged with an
    /// IMU measures it for a rider.
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub lean_lead: Option<f64>,
    /// Standard deviation of the Gaussian over which the rider's lean
    /// smooths the model's, s (overrides the params file's
    /// `lean_smoothing`; 0 by default, where the steady method takes the
    /// machine's roll pendulum instead): `--reference imu` measures it
    /// with the lead.
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub lean_smoothing: Option<f64>,
    /// Course-fit settings (TOML, any of `knot_spacing`, `lambda`,
    /// `speed_sigma`, `min_speed`, `huber_rate`, `station_sigma`, `swing`,
    /// and an `[antenna]` table with `ahead` and `height` in m, where the
    /// receiver sits from the rear contact point; with a height the fit
    /// models the antenna's swing as the rider tips in, placed by
    /// `--lean-lead`), used when the ride logs the receiver's course; unset
    /// keys keep their defaults.
    #[arg(long, value_name = "FILE")]
    pub course_fit: Option<PathBuf>,
    /// Write the corner table here.
    #[arg(long)]
    pub corners: Option<PathBuf>,
    /// Score against a reference from the same log: `imu` needs a canonical
    /// CSV with GNSS and IMU columns; adds `roll_imu`, `roll_err` (rad).
    #[arg(long, value_enum)]
    pub reference: Option<ReferenceArg>,
    /// GNSS latency to correct, s (default: estimated by cross-correlation).
    #[arg(long, value_name = "SECONDS", requires = "reference")]
    pub latency: Option<f64>,
    /// Largest GNSS latency searched (both signs), s.
    #[arg(long, value_name = "SECONDS", default_value_t = LatencyConfig::default().max_lag, requires = "reference")]
    pub max_lag: f64,
    /// Weakest correlation peak accepted by the latency search.
    #[arg(long, value_name = "R", default_value_t = LatencyConfig::default().min_corr, requires = "reference")]
    pub min_corr: f64,
    /// GNSS antenna distance ahead of the rear contact point, m: its course
    /// leads the heading by this over the speed (see the library docs).
    #[arg(long, value_name = "M", default_value_t = 0.0, requires = "reference")]
    pub antenna_ahead: f64,
    /// Print the run's account as JSON on stdout: the repairs, the segments,
    /// windows and fallbacks (`summary`), and with `--reference` the
    /// validation scores (`validation`).
    #[arg(long)]
    pub json: bool,
    /// Write every window problem the optimal control solved (mesh,
    /// curvature, speeds, parameters, warm start, solution, cost, time) as
    /// JSON here, for `tools/ocp_ipopt.py` (`leanest_track::ocp::dump`).
    #[arg(long, value_name = "FILE.json")]
    pub dump_problem: Option<PathBuf>,
}

fn write_estimate(
    path: &Path,
    est: &Estimate,
    time_origin: f64,
    roll_ref: Option<&[f64]>,
    check: Option<&Validation>,
    meta: &Metadata,
) -> Result<()> {
    let mut log = gps::to_log(est, time_origin, &path.display().to_string())?;
    if let Some(r) = roll_ref {
        log.push_column("roll_ref", r.to_vec())?;
    }
    if let Some(v) = check {
        log.push_column("roll_imu", v.roll_imu.clone())?;
        log.push_column("roll_err", v.roll_err.clone())?;
    }
    log.write_path_with(path, meta)?;
    Ok(())
}

fn say_score(say: &dyn Fn(&str), what: &str, s: Option<&RollScore>) {
    match s {
        Some(s) => say(&format!(
            "{what}: RMSE {:.2} deg, bias {:+.2} deg, max error {:.2} deg, peak {:.1} vs {:.1} deg, correlation {:.3} ({} points)",
            s.rmse_deg, s.bias_deg, s.max_abs_err_deg, s.peak_deg, s.peak_ref_deg, s.corr, s.n
        )),
        None => say(&format!("{what}: no common valid instant to score")),
    }
}

/// Run the estimate.
pub fn run(args: Args, ui: Ui) -> Result<()> {
    let mut params = gps::vehicle_params(&args.vehicle)?;
    if let Some(p) = &args.params {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
        params = with_overrides(&params, &text).with_context(|| format!("{}", p.display()))?;
    }
    // Every override first, then one check: a pair such as a fat tyre on a
    // taller CoG is valid only together. The error names what was given.
    let mut given = vec![format!("--vehicle {}", args.vehicle)];
    for (flag, value, slot) in [
        ("--tyre-radius", args.tyre_radius, &mut params.tyre_radius),
        ("--hang-off", args.hang_off, &mut params.hang_off),
        ("--cog-height", args.cog_height, &mut params.cog_height),
        ("--lean-lead", args.lean_lead, &mut params.lean_lead),
        (
            "--lean-smoothing",
            args.lean_smoothing,
            &mut params.lean_smoothing,
        ),
    ] {
        if let Some(v) = value {
            *slot = v;
            given.push(format!("{flag} {v}"));
        }
    }
    params
        .validate()
        .map_err(|e| anyhow::anyhow!("{}: {e}", given.join(" ")))?;
    let course_fit = match &args.course_fit {
        Some(p) => gps::read_course_fit(p)?,
        None => CourseFitConfig::default(),
    };
    let method = match args.method {
        MethodArg::Ocp => GpsMethod::Ocp,
        MethodArg::Steady => GpsMethod::Steady,
    };
    let bar = ui.bar("estimate");
    // The ride's own clock, so `t_log` can line the estimate up with the log
    // (and `evaluate --truth` with a simulated run).
    let time_origin = std::cell::Cell::new(0.0);
    let opts = GpsOptions {
        method,
        fit: FitMethod::default(),
        mesh: args.mesh,
        params,
        course_fit,
    };
    let run_inner = |ride: &Ride| {
        time_origin.set(ride.time_origin);
        let mut progress = |_: usize, share: f64| {
            bar.set_position((1000.0 * share).clamp(0.0, 1000.0) as u64);
        };
        gps::estimate_validated(ride, &opts, &mut progress)
    };
    let dumped = std::cell::RefCell::new(Vec::new());
    // Recording every window's problem clones it and its guess: only
    // when a dump was asked for.
    let mut run_on = |ride: &Ride| {
        if args.dump_problem.is_none() {
            return run_inner(ride);
        }
        let (r, problems) = leanest_track::ocp::dump::capture(|| run_inner(ride));
        dumped.borrow_mut().extend(problems);
        r
    };
    let mut repairs = Vec::new();
    let mut roll_ref = None;
    let (est, check) = match args.reference {
        None => {
            let ride = read_ride(&args.ride)?;
            for r in &ride.repairs {
                ui.tell(&format!("repair: {r}"), args.json);
            }
            repairs = ride.repairs.iter().map(|r| r.to_string()).collect();
            // A logger's own lean comes along as `roll_ref`, so `evaluate`
            // and `report --truth` score against it directly.
            if ride.records.iter().any(|r| r.roll_ref.is_some()) {
                roll_ref = Some(
                    ride.records
                        .iter()
                        .map(|r| r.roll_ref.unwrap_or(f64::NAN))
                        .collect::<Vec<f64>>(),
                );
            }
            (run_on(&ride)?, None)
        }
        Some(ReferenceArg::Imu) => {
            let head = std::fs::read(&args.ride)
                .with_context(|| format!("reading {}", args.ride.display()))?;
            if let Some(f @ (Format::Fit | Format::Gpx | Format::Tcx)) =
                detect_format(&args.ride, &head)
            {
                bail!(
                    "--reference imu needs a canonical CSV log with GNSS and IMU columns; {} is a {f:?} file without gyros",
                    args.ride.display()
                );
            }
            let log = Log::read_path(&args.ride, &ColumnMapping::identity())?;
            let opts = ReferenceOptions {
                fixed_latency: args.latency,
                latency: LatencyConfig {
                    max_lag: args.max_lag,
                    min_corr: args.min_corr,
                    antenna_ahead: args.antenna_ahead,
                    ..LatencyConfig::default()
                },
                ..ReferenceOptions::default()
            };
            let v = validate(&log, &opts, &mut run_on).with_context(|| {
                format!("validating against the IMU of {}", args.ride.display())
            })?;
            (v.estimate.clone(), Some(v))
        }
    };
    bar.finish_and_clear();
    if let Some(path) = &args.dump_problem {
        let set = leanest_track::ocp::dump::ProblemSet::new(dumped.take());
        std::fs::write(path, serde_json::to_string(&set)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let meta = Metadata::new()
        .source(args.ride.display().to_string())
        .method(format!("{:?}", args.method).to_lowercase())
        .param("vehicle", &args.vehicle)
        .param("mesh", args.mesh)
        .param("course_fit", format!("{course_fit:?}"))
        .params_of(&params);
    write_estimate(
        &args.output,
        &est,
        time_origin.get(),
        roll_ref.as_deref(),
        check.as_ref(),
        &meta,
    )?;
    for w in &est.warnings {
        ui.warn(w);
    }
    // With --json, stdout carries only the JSON: the words go to stderr.
    let say = |text: &str| ui.tell(text, args.json);
    if let Some(v) = &check {
        let r = &v.report;
        match &r.latency_search {
            Some(l) => say(&format!(
                "GNSS latency {:.3} s +- {:.3} s (correlation peak {:.3} over {} fix pairs); fixes shifted by it",
                l.latency, l.std_err, l.peak_corr, l.pairs
            )),
            None => say(&format!("GNSS latency {:.3} s (given)", r.latency_s)),
        }
        say(&format!(
            "IMU reference: method {}, speed from {:?}",
            r.imu_method, r.speed_source
        ));
        say_score(&say, "GPS roll vs IMU", r.gps_vs_imu.as_ref());
        say_score(&say, "steady roll vs IMU", r.steady_vs_imu.as_ref());
        match &r.lean_lead {
            Some(l) => say(&format!(
                "lean lead {:.3} s, smoothing {:.3} s{} (IMU roll against the IMU yaw rate's balance: {:.2} -> {:.2} deg RMS led, {:.2} smoothed, over {} samples): pass --lean-lead {:.3} --lean-smoothing {:.3} on GPS-only rides of this rider",
                l.lead_s, l.smoothing_s, if l.smoothing_at_limit { " (the search's limit: the rider may smooth more)" } else { "" }, l.rmse_no_lead_deg, l.rmse_led_deg, l.rmse_smoothed_deg, l.samples, l.lead_s, l.smoothing_s
            )),
            None => say(&format!(
                "lean lead: no minimum inside +-{} s (or too few samples); not measured",
                leanest_eval::gps_reference::LeanLeadConfig::default().max_lead
            )),
        }
        if r.imu_vs_truth.is_some() {
            say_score(&say, "IMU roll vs truth", r.imu_vs_truth.as_ref());
            say_score(&say, "GPS roll vs truth", r.gps_vs_truth.as_ref());
        }
    }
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
        say(&format!(
            "OCP: {} iterations, cost {:.6e}, predicted decrease {:.2e}, KKT residual {:.2e}",
            c.iterations, c.cost, c.predicted_decrease, c.kkt_residual
        ));
    }
    // The account is chatter, like the repairs: on stderr whatever the
    // output, so a redirected stdout still shows it.
    ui.tell(&est.summary.line(), true);
    if args.json {
        let out = serde_json::json!({
            "file": args.ride.display().to_string(),
            "method": format!("{:?}", args.method).to_lowercase(),
            "vehicle": args.vehicle,
            "repairs": repairs,
            "summary": est.summary,
            "warnings": est.warnings,
            "validation": check.as_ref().map(|v| &v.report),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    }
    Ok(())
}
