//! Scoring: every estimate column `X` of an estimate log against the
//! reference `X_ref` of a truth log, with the papers' metrics (see
//! [`Metrics`]).
//!
//! The reference is interpolated at the estimate's sample times (see
//! [`align`]) inside the truth's time span, after a warm-up measured from
//! the truth's first time. Angles are reported in degrees, everything else
//! in SI; headings have their errors wrapped to (-pi, pi].
//!
//! Times are each log's [`Log::time_axis`]: an estimate that carries the
//! input log's clock as `t_log` (`estimate gps`, whose `t` starts at the
//! first fix) is lined up by it, so a GPS estimate of a simulated ride meets
//! its truth without a manual shift. What is left is the receiver's
//! latency (a fix describes the antenna some time before its stamp).

mod align;
mod metrics;
mod report;

use leanest_core::columns::{quantity_of, Quantity, REF_SUFFIX, T, T_LOG};
use serde::Serialize;
use thiserror::Error;

use leanest_io::log::Log;

pub use align::{align, Aligned};
pub use metrics::Metrics;

/// How to score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalOptions {
    /// Seconds after the truth's first time during which errors are not
    /// counted (filters settling, gyro calibration).
    pub warmup: f64,
}

impl Default for EvalOptions {
    fn default() -> Self {
        Self { warmup: 0.0 }
    }
}

/// Why a log pair could not be scored.
#[derive(Debug, Error)]
pub enum EvalError {
    /// Warm-up negative or not finite.
    #[error("warm-up {warmup} s is not allowed; give a finite number of seconds >= 0")]
    BadWarmup {
        /// The value given.
        warmup: f64,
    },

    /// The estimate's times do not meet the truth's (after warm-up).
    #[error("{estimate} spans t = {} .. {} s but {truth} spans t = {} .. {} s (scored from {} s after a {warmup} s warm-up): no time in common; check that both come from the same run and the same time origin", est_span[0], est_span[1], truth_span[0], truth_span[1], truth_span[0] + warmup)]
    NoOverlap {
        /// Estimate log name.
        estimate: String,
        /// Truth log name.
        truth: String,
        /// First and last estimate time.
        est_span: [f64; 2],
        /// First and last truth time.
        truth_span: [f64; 2],
        /// Warm-up, seconds.
        warmup: f64,
    },

    /// No estimate column has an `_ref` partner in the truth.
    #[error("nothing to score: no column X of {estimate} has a reference X_ref in {truth}; {estimate} has {}; {truth} has {}", est_columns.join(", "), truth_columns.join(", "))]
    NoPairs {
        /// Estimate log name.
        estimate: String,
        /// Truth log name.
        truth: String,
        /// Estimate columns.
        est_columns: Vec<String>,
        /// Truth columns.
        truth_columns: Vec<String>,
    },

    /// Pairs exist but none has a sample where both sides have one.
    #[error("{estimate} vs {truth}: the columns {} pair up but no estimate sample meets a reference sample on either side (all empty after alignment); check the sample times and the warm-up", columns.join(", "))]
    AllNan {
        /// Estimate log name.
        estimate: String,
        /// Truth log name.
        truth: String,
        /// The paired columns.
        columns: Vec<String>,
    },

    /// [`Metrics::from_errors`] was given no usable pair.
    #[error("no samples to compute metrics from (every pair had a NaN or the series were empty)")]
    NoSamples,

    /// [`Metrics::from_errors`] was given slices of different lengths.
    #[error("{errors} errors but {truth} truth values; the two series must pair up one to one")]
    LengthMismatch {
        /// Number of errors.
        errors: usize,
        /// Number of truth values.
        truth: usize,
    },
}

/// Score of one estimate column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairScore {
    /// Estimate column (`roll`).
    pub column: String,
    /// Reference column (`roll_ref`).
    pub reference: String,
    /// Unit of `rmse`, `peak` and `mean` (`deg` for angles, else SI).
    pub unit: String,
    /// Metrics in `unit`; `None` when no sample could be aligned.
    pub metrics: Option<Metrics>,
    /// Time of the peak error, seconds.
    pub peak_t: Option<f64>,
}

/// The score of an estimate log against a truth log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// Estimate log name.
    pub estimate: String,
    /// Truth log name.
    pub truth: String,
    /// Warm-up, seconds.
    pub warmup: f64,
    /// Scored time window, seconds: truth's first time + warm-up .. truth's
    /// last time.
    pub window: [f64; 2],
    /// One score per estimate column with a reference, in estimate order.
    pub pairs: Vec<PairScore>,
    /// Estimate columns without a reference in the truth (not scored).
    pub unpaired: Vec<String>,
}

impl Evaluation {
    /// Score of `column`, if it was paired.
    pub fn get(&self, column: &str) -> Option<&PairScore> {
        self.pairs.iter().find(|p| p.column == column)
    }
}

/// Score every column `X` of `est` that has a reference `X_ref` in `truth`.
pub fn evaluate(est: &Log, truth: &Log, opts: &EvalOptions) -> Result<Evaluation, EvalError> {
    if !(opts.warmup.is_finite() && opts.warmup >= 0.0) {
        return Err(EvalError::BadWarmup {
            warmup: opts.warmup,
        });
    }
    let span = |log: &Log| {
        let t = log.time_axis();
        [
            t.first().copied().unwrap_or(f64::NAN),
            t.last().copied().unwrap_or(f64::NAN),
        ]
    };
    let (est_span, truth_span) = (span(est), span(truth));
    let window = [truth_span[0] + opts.warmup, truth_span[1]];
    // Written as negations so empty logs (NaN spans) count as no overlap.
    let overlap = window[0] <= window[1] && est_span[0] <= window[1] && est_span[1] >= window[0];
    if !overlap {
        return Err(EvalError::NoOverlap {
            estimate: est.source().to_string(),
            truth: truth.source().to_string(),
            est_span,
            truth_span,
            warmup: opts.warmup,
        });
    }
    let mut pairs = Vec::new();
    let mut unpaired = Vec::new();
    for (name, values) in est.names().iter().zip(est.columns()).skip(1) {
        if name == T_LOG {
            continue;
        }
        let reference = format!("{name}{REF_SUFFIX}");
        let Some(truth_values) = truth.column(&reference) else {
            unpaired.push(name.clone());
            continue;
        };
        let quantity = quantity_of(name);
        let heading = quantity == Quantity::Heading;
        let aligned = align(
            est.time_axis(),
            values,
            truth.time_axis(),
            truth_values,
            window[0],
            window[1],
            heading,
        );
        let (unit, k) = match quantity {
            Quantity::Angle | Quantity::Heading => {
                ("deg".to_string(), 180.0 / core::f64::consts::PI)
            }
            q => (q.unit().to_string(), 1.0),
        };
        let metrics = Metrics::from_errors(&aligned.err, &aligned.truth)
            .ok()
            .map(|m| m.scaled(k));
        pairs.push(PairScore {
            column: name.clone(),
            reference,
            unit,
            peak_t: metrics.map(|m| aligned.t[m.peak_index]),
            metrics,
        });
    }
    if pairs.is_empty() {
        return Err(EvalError::NoPairs {
            estimate: est.source().to_string(),
            truth: truth.source().to_string(),
            est_columns: est
                .names()
                .iter()
                .filter(|n| *n != T && *n != T_LOG)
                .cloned()
                .collect(),
            truth_columns: truth.names().iter().filter(|n| *n != T).cloned().collect(),
        });
    }
    if pairs.iter().all(|p| p.metrics.is_none()) {
        return Err(EvalError::AllNan {
            estimate: est.source().to_string(),
            truth: truth.source().to_string(),
            columns: pairs.iter().map(|p| p.column.clone()).collect(),
        });
    }
    Ok(Evaluation {
        estimate: est.source().to_string(),
        truth: truth.source().to_string(),
        warmup: opts.warmup,
        window,
        pairs,
        unpaired,
    })
}
