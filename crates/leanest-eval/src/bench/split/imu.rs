//! `bench imu --split`: every roll method and baseline on each two-wheeler
//! family's draws (default: the motorcycle families), scored against the
//! machine's absolute roll `roll_ref` (what the gyros see; not the
//! combined centre of mass's `roll_cog_ref`).
//!
//! As `estimate imu` runs without options: the ideal warping, the lead
//! learnt from the ride, no gyro delay, the calibration the pipeline finds
//! (standstills, else the opening straight). Beside the defaults:
//!
//! * `speed-fitted`, `blend-fitted`: the warping polynomial fitted on the
//!   first `tune` draw of `motorcycle-circles` (one machine's steering-pad
//!   identification applied to every machine, as a population default);
//! * `speed-steady`, `blend-steady`: no lean-lead correction (`--lean-lead 0`);
//! * the baselines `gyro`, `naive`, `inclinometer`, `madgwick`, `mahony`,
//!   `fusion`.
//!
//! The first [`WARMUP_S`] s (inside every family's 12 s opening straight)
//! are not scored. `blend-delay` of the seed bench is left out: it is told
//! the simulated gyros' filter delay.

use leanest_core::roll::{LeanLeadMode, WarpingFunction};
use leanest_pipeline::imu_pipeline::warping_fit::FitOptions;
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuMethod};
use leanest_sim::population::{family, Draw, Split, FAMILIES};
use leanest_sim::ride::SimulatedRide;

use super::{families, rmse_peak, run_draws, summarise, DrawScore, Metric, SplitError};
use super::{SplitOptions, SplitReport};
use crate::bench::imu::{fit_on_ride, run_on_ride};

/// IMU rate of the simulated rides, Hz.
pub const RATE_HZ: f64 = 100.0;
/// Seconds at the start not scored (the calibration straight).
pub const WARMUP_S: f64 = 10.0;
/// The family whose first tune draw the fitted warping comes from.
pub const WARPING_FAMILY: &str = "motorcycle-circles";

/// The methods run, given the fitted warping: `(label, options)`.
pub fn entries(fitted: WarpingFunction) -> Vec<(&'static str, EstimatorOptions)> {
    let d = EstimatorOptions::default();
    entries_with(fitted, d.grade_time, d.ratio_share_std)
}

/// [`entries`] with the blend's pitch term at `grade_time` s
/// ([`EstimatorOptions::grade_time`], `estimate imu --grade-time`) and its
/// gyro-ratio shares' prior `ratio_share_std`
/// ([`EstimatorOptions::ratio_share_std`]); the other methods use neither.
pub fn entries_with(
    fitted: WarpingFunction,
    grade_time: f64,
    ratio_share_std: f64,
) -> Vec<(&'static str, EstimatorOptions)> {
    let with = |m: ImuMethod| EstimatorOptions {
        method: m,
        grade_time,
        ratio_share_std,
        ..EstimatorOptions::default()
    };
    let steady = |m: ImuMethod| EstimatorOptions {
        lean_lead: LeanLeadMode::Fixed(0.0),
        ..with(m)
    };
    let fit = |m: ImuMethod| EstimatorOptions {
        warping: fitted,
        ..with(m)
    };
    let mut v = vec![
        ("blend", with(ImuMethod::Blend)),
        ("blend-fitted", fit(ImuMethod::Blend)),
        ("blend-steady", steady(ImuMethod::Blend)),
        ("speed", with(ImuMethod::Speed)),
        ("speed-fitted", fit(ImuMethod::Speed)),
        ("speed-steady", steady(ImuMethod::Speed)),
    ];
    for m in ImuMethod::ALL {
        if !matches!(m, ImuMethod::Blend | ImuMethod::Speed) {
            v.push((m.name(), with(m)));
        }
    }
    v
}

/// The metrics, in table order.
pub fn metrics() -> Vec<Metric> {
    vec![
        Metric::new("roll_rmse_deg", "Roll RMSE, deg, vs `roll_ref`", 2),
        Metric::new("roll_peak_deg", "Roll peak |error|, deg, vs `roll_ref`", 1),
    ]
}

/// One line on what a draw is.
pub fn describe(d: &Draw) -> String {
    let r = &d.config.rider;
    format!(
        "{}, {} IMU, gyro bias to {:.1} deg/s, bandwidth {:.0} Hz, lead {:.2} s, smoothing {:.2} s, body lean {:+.1} deg",
        d.machine.class.name(),
        d.imu.name(),
        d.config.sensors.gyro.turn_on_bias_max.to_degrees(),
        d.config.sensors.gyro.bandwidth,
        r.lean_lead,
        r.lean_smoothing,
        r.body_lean_deg
    )
}

/// Score every entry on one simulated ride.
fn score_ride(
    ride: &SimulatedRide,
    list: &[(&'static str, EstimatorOptions)],
    d: &Draw,
) -> Result<Vec<DrawScore>, SplitError> {
    let fail = |reason: String| SplitError::Draw {
        family: d.family.to_string(),
        seed: d.seed,
        reason,
    };
    let t = ride.column("t").ok_or_else(|| fail("no column t".into()))?;
    let truth = ride
        .column("roll_ref")
        .ok_or_else(|| fail("no column roll_ref".into()))?;
    let t0 = t.first().copied().unwrap_or(0.0);
    let what = describe(d);
    let mut out = Vec::new();
    for (label, opts) in list {
        let est = run_on_ride(ride, *opts).map_err(|e| fail(format!("{label}: {e}")))?;
        // Estimates come at a subsequence of the ride's rows, in order.
        let (mut e, mut r) = (Vec::new(), Vec::new());
        let mut j = 0;
        for row in &est {
            while j < t.len() && t[j] < row[0] {
                j += 1;
            }
            if j < t.len() && t[j] == row[0] && row[0] >= t0 + WARMUP_S {
                e.push(row[1]);
                r.push(truth[j]);
            }
        }
        let (rmse, peak) =
            rmse_peak(&e, &r).ok_or_else(|| fail(format!("{label}: nothing scored")))?;
        out.push(DrawScore {
            family: d.family.to_string(),
            seed: d.seed,
            draw: what.clone(),
            method: label.to_string(),
            values: vec![
                ("roll_rmse_deg".into(), rmse.to_degrees()),
                ("roll_peak_deg".into(), peak.to_degrees()),
            ],
        });
    }
    Ok(out)
}

/// Run the split bench; `progress(done, total, what)` after each draw.
pub fn run(
    opts: &SplitOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<SplitReport, SplitError> {
    run_entries(opts, &entries, progress)
}

/// [`run`] with the blend's pitch term at `grade_time` s and its
/// gyro-ratio shares' prior at `ratio_share_std` ([`entries_with`]); the
/// report's notes say which, when not the defaults.
pub fn run_grade(
    opts: &SplitOptions,
    grade_time: f64,
    ratio_share_std: f64,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<SplitReport, SplitError> {
    let mut r = run_entries(
        opts,
        &|w| entries_with(w, grade_time, ratio_share_std),
        progress,
    )?;
    let d = EstimatorOptions::default();
    if grade_time != d.grade_time {
        r.notes.push(format!(
            "The blend rows with `--grade-time {grade_time}` (its pitch term; `estimate imu`'s default is {}).",
            d.grade_time
        ));
    }
    if ratio_share_std != d.ratio_share_std {
        r.notes.push(format!(
            "The blend rows with `--ratio-share-std {ratio_share_std}` (its gyro-ratio shares' prior; `estimate imu`'s default is {}).",
            d.ratio_share_std
        ));
    }
    Ok(r)
}

/// The entries made by `make` from the fitted warping, with [`run`]'s
/// protocol (to re-check a default on `tune` against alternatives).
pub fn run_entries(
    opts: &SplitOptions,
    make: &dyn Fn(WarpingFunction) -> Vec<(&'static str, EstimatorOptions)>,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<SplitReport, SplitError> {
    let known: Vec<&'static str> = FAMILIES.iter().map(|f| f.name).collect();
    let default: Vec<&'static str> = known
        .iter()
        .copied()
        .filter(|f| f.starts_with("motorcycle-"))
        .collect();
    let fams = families("imu", opts, &known, &default)?;
    // The fitted warping: always the tune half's first circles draw.
    let wseed = Split::Tune.range().start;
    let wfail = |reason: String| SplitError::Warping {
        family: WARPING_FAMILY.into(),
        seed: wseed,
        reason,
    };
    let wdraw = family(WARPING_FAMILY)
        .ok_or_else(|| wfail("no such family".into()))?
        .draw(wseed);
    let circles = wdraw
        .simulate(RATE_HZ, &mut |_| ())
        .map_err(|e| wfail(e.to_string()))?;
    let fit = fit_on_ride(&circles, FitOptions::default()).map_err(|e| wfail(e.to_string()))?;
    drop(circles);
    let list = make(fit.warping());
    let seeds = opts.split.seeds(opts.draws);
    let job = |name: &'static str, seed: u64| -> Result<Vec<DrawScore>, SplitError> {
        let fam = family(name).ok_or_else(|| SplitError::Draw {
            family: name.into(),
            seed,
            reason: "no such family".into(),
        })?;
        let d = fam.draw(seed);
        let ride = d
            .simulate(RATE_HZ, &mut |_| ())
            .map_err(|e| SplitError::Draw {
                family: name.into(),
                seed,
                reason: format!("simulating: {e}"),
            })?;
        score_ride(&ride, &list, &d)
    };
    let draws = run_draws(&fams, &seeds, opts.threads, &job, progress)?;
    let metrics = metrics();
    let summary = summarise(&draws, &metrics, &|d| vec![d.family.clone()]);
    Ok(SplitReport {
        system: "imu".into(),
        split: opts.split.name().into(),
        seeds,
        notes: vec![
            format!(
                "Roll error against the machine's absolute roll `roll_ref` (the gyros' frame; not the combined centre of mass `roll_cog_ref`), after the first {WARMUP_S} s (calibration straight), {RATE_HZ} Hz."
            ),
            "Every method as `estimate imu` runs it without options (ideal warping, lead learnt from the ride, no gyro delay, calibration on the standstills or the opening straight); nothing about the ride is told.".into(),
            format!(
                "`-fitted`: the warping fitted on {WARPING_FAMILY} seed {wseed} (tune half; {} segments, RMS residual {:.2} deg). `-steady`: no lean-lead correction.",
                fit.segments.len(),
                fit.rms.to_degrees()
            ),
        ],
        metrics,
        summary,
        draws,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_the_defaults_and_named_variants() {
        let e = entries(WarpingFunction::Ideal);
        let names: Vec<&str> = e.iter().map(|x| x.0).collect();
        assert_eq!(names[0], "blend");
        assert_eq!(e[0].1, EstimatorOptions::default());
        for n in ["speed", "gyro", "naive", "madgwick", "mahony", "fusion"] {
            assert!(names.contains(&n), "{names:?}");
        }
        // Nothing is told a per-ride truth.
        assert!(e.iter().all(|x| x.1.gyro_delay == 0.0));
        assert_eq!(names.len(), 12, "{names:?}");
    }
}
