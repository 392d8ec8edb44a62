//! Scores of one method on one ride, and their summary over seeds.

use serde::Serialize;

use leanest_sim::ride::SimulatedRide;

use crate::evaluate::{EvalError, Metrics};

/// Metrics summarised over seeds, in degrees (ESR as a fraction).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// Scenario.
    pub scenario: String,
    /// Method label.
    pub method: String,
    /// Reference column scored against.
    pub reference: String,
    /// Mean and worst (max over seeds) RMSE, deg.
    pub rmse: [f64; 2],
    /// Mean and worst peak error, deg.
    pub peak: [f64; 2],
    /// Mean and worst ESR.
    pub esr: [f64; 2],
    /// Mean error averaged over seeds, deg.
    pub bias: f64,
    /// Any non-finite roll output in any seed.
    pub nan: bool,
    /// Fraction of scored samples flagged saturated.
    pub saturated: f64,
}

/// Per-seed score of one (method, reference).
#[derive(Debug, Clone, Copy)]
pub(super) struct Score {
    pub(super) m: Metrics,
    pub(super) nan: bool,
    pub(super) saturated: f64,
}

/// Score the estimate `est` (`(t, roll, saturated)` rows, a subsequence
/// of the ride's) against the ride's column `reference`, after `warmup` s.
pub(super) fn score(
    ride: &SimulatedRide,
    est: &[[f64; 3]],
    reference: &str,
    warmup: f64,
) -> Result<Score, EvalError> {
    let t = ride.column("t").unwrap_or(&[]);
    let truth = ride.column(reference).ok_or(EvalError::NoSamples)?;
    let t0 = t.first().copied().unwrap_or(0.0);
    let (mut err, mut tr) = (Vec::new(), Vec::new());
    let (mut nan, mut sat) = (false, 0usize);
    // Estimates come at a subsequence of the ride's rows, in order.
    let mut j = 0;
    for e in est {
        while j < t.len() && t[j] < e[0] {
            j += 1;
        }
        if j >= t.len() || t[j] != e[0] || e[0] < t0 + warmup {
            continue;
        }
        nan |= !e[1].is_finite();
        sat += usize::from(e[2] == 1.0);
        err.push(e[1] - truth[j]);
        tr.push(truth[j]);
    }
    let m = Metrics::from_errors(&err, &tr)?.scaled(180.0 / std::f64::consts::PI);
    Ok(Score {
        m,
        nan,
        saturated: sat as f64 / err.len().max(1) as f64,
    })
}

/// Mean and worst over the seeds' scores `s`.
pub(super) fn summarise(scenario: &str, method: &str, reference: &str, s: &[Score]) -> Cell {
    let n = s.len().max(1) as f64;
    let mm = |f: &dyn Fn(&Score) -> f64| {
        [
            s.iter().map(f).sum::<f64>() / n,
            s.iter().map(f).fold(f64::NEG_INFINITY, f64::max),
        ]
    };
    Cell {
        scenario: scenario.to_string(),
        method: method.to_string(),
        reference: reference.to_string(),
        rmse: mm(&|x| x.m.rmse),
        peak: mm(&|x| x.m.peak),
        esr: mm(&|x| x.m.esr.unwrap_or(f64::NAN)),
        bias: mm(&|x| x.m.mean)[0],
        nan: s.iter().any(|x| x.nan),
        saturated: mm(&|x| x.saturated)[0],
    }
}
