//! `bench car --split`: every slope/bank observer and baseline on each car
//! family's draws, as `estimate car --vehicle PRESET` runs them: the model
//! is the drawn car's preset (a user knows which car it is), not its drawn
//! payload, and the observers get the default [`Tuning`]. Scored by the
//! seed bench's [`crate::bench::car::score`]: slope and bank RMSE and peak
//! against `slope_ref` and `bank_ref` after the first
//! [`crate::bench::car::SCORE_FROM`] s.

use leanest_core::observer::{CarMethod, Tuning};
use leanest_sim::car::CarParams;
use leanest_sim::population::{car_family, CarDraw, CAR_FAMILIES};

use super::{families, run_draws, summarise, DrawScore, Metric, SplitError};
use super::{SplitOptions, SplitReport};
use crate::bench::car::{score, SCORE_FROM};

/// Log rate of the simulated drives, Hz.
pub const RATE_HZ: f64 = 100.0;

/// The metrics, in table order.
pub fn metrics() -> Vec<Metric> {
    vec![
        Metric::new("slope_rmse_deg", "Slope RMSE, deg", 3),
        Metric::new("bank_rmse_deg", "Bank RMSE, deg", 3),
        Metric::new("slope_peak_deg", "Slope peak |error|, deg", 2),
        Metric::new("bank_peak_deg", "Bank peak |error|, deg", 2),
    ]
}

/// One line on what a draw is.
pub fn describe(d: &CarDraw) -> String {
    let s = &d.config.sensors;
    format!(
        "{} +{:.0} kg, {} sensors, torque offset to {:.1} N m, pace {:.2}",
        d.preset,
        d.payload,
        d.grade.name(),
        s.torque.bias_max,
        d.pace
    )
}

fn score_draw(d: &CarDraw, tuning: Tuning) -> Result<Vec<DrawScore>, SplitError> {
    let fail = |reason: String| SplitError::Draw {
        family: d.family.to_string(),
        seed: d.seed,
        reason,
    };
    let ride = d
        .simulate(RATE_HZ, &mut |_| ())
        .map_err(|e| fail(format!("simulating: {e}")))?;
    let model = CarParams::preset(d.preset)
        .ok_or_else(|| fail(format!("unknown preset {}", d.preset)))?
        .model();
    let what = describe(d);
    let mut out = Vec::new();
    for m in CarMethod::ALL {
        let s = score(&ride, model, m, tuning).map_err(|e| fail(format!("{}: {e}", m.name())))?;
        // `score` leaves NaN samples out of its RMSE: a non-finite peak
        // or RMSE is kept as NaN, so it ranks worst.
        out.push(DrawScore {
            family: d.family.to_string(),
            seed: d.seed,
            draw: what.clone(),
            method: m.name().to_string(),
            values: vec![
                ("slope_rmse_deg".into(), s.slope_rmse),
                ("bank_rmse_deg".into(), s.bank_rmse),
                ("slope_peak_deg".into(), s.slope_peak),
                ("bank_peak_deg".into(), s.bank_peak),
                ("valid_share".into(), s.valid_share),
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
    run_tuned(opts, Tuning::default(), progress)
}

/// [`run`] with the observers' `tuning` (to re-check a default on `tune`).
pub fn run_tuned(
    opts: &SplitOptions,
    tuning: Tuning,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<SplitReport, SplitError> {
    let known: Vec<&'static str> = CAR_FAMILIES.iter().map(|f| f.name).collect();
    let fams = families("car", opts, &known, &known)?;
    let seeds = opts.split.seeds(opts.draws);
    let job = |name: &'static str, seed: u64| -> Result<Vec<DrawScore>, SplitError> {
        let fam = car_family(name).ok_or_else(|| SplitError::Draw {
            family: name.into(),
            seed,
            reason: "no such family".into(),
        })?;
        score_draw(&fam.draw(seed), tuning)
    };
    let draws = run_draws(&fams, &seeds, opts.threads, &job, progress)?;
    let metrics = metrics();
    let summary = summarise(&draws, &metrics, &|d| vec![d.family.clone()]);
    Ok(SplitReport {
        system: "car".into(),
        split: opts.split.name().into(),
        seeds,
        notes: vec![format!(
            "Every observer as `estimate car --vehicle PRESET --method M` runs it (the drawn car's preset, not its drawn payload; {}tuning), against `slope_ref` and `bank_ref` after the first {SCORE_FROM} s, {RATE_HZ} Hz.",
            if tuning == Tuning::default() { "default " } else { "non-default " }
        )],
        metrics,
        summary,
        draws,
    })
}
