//! The papers' accuracy metrics over a series of errors (Boniolo et al.):
//! RMSE, peak error, error-to-signal ratio, and the mean error (bias).

use serde::Serialize;

use super::EvalError;

/// Accuracy of one estimate against its reference.
///
/// With errors `e_i = estimate_i - truth_i` over the `n` usable samples:
///
/// ```text
/// rmse = sqrt( sum(e_i^2) / n )
/// peak = max |e_i|
/// mean = sum(e_i) / n                        (bias)
/// esr  = var(e) / var(truth)                 (population variances)
/// ```
///
/// `esr` is `None` when the truth does not vary (`var(truth) == 0`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// Samples used.
    pub n: usize,
    /// Root mean square error.
    pub rmse: f64,
    /// Largest absolute error.
    pub peak: f64,
    /// Index (into the slices given to [`Metrics::from_errors`]) of the peak.
    #[serde(skip)]
    pub peak_index: usize,
    /// Error-to-signal ratio `var(e) / var(truth)`, `None` for constant truth.
    pub esr: Option<f64>,
    /// Mean error (bias).
    pub mean: f64,
}

impl Metrics {
    /// Metrics of errors `err` against the true signal `truth` (same length,
    /// paired by index). Pairs where either value is NaN are left out.
    pub fn from_errors(err: &[f64], truth: &[f64]) -> Result<Self, EvalError> {
        if err.len() != truth.len() {
            return Err(EvalError::LengthMismatch {
                errors: err.len(),
                truth: truth.len(),
            });
        }
        let usable = || {
            err.iter()
                .zip(truth)
                .enumerate()
                .filter(|(_, (e, r))| !e.is_nan() && !r.is_nan())
                .map(|(i, (&e, &r))| (i, e, r))
        };
        let mut n = 0usize;
        let (mut sum_e, mut sum_r, mut sum_e2) = (0.0, 0.0, 0.0);
        let (mut peak, mut peak_index) = (-1.0, 0);
        for (i, e, r) in usable() {
            n += 1;
            sum_e += e;
            sum_r += r;
            sum_e2 += e * e;
            if e.abs() > peak {
                peak = e.abs();
                peak_index = i;
            }
        }
        if n == 0 {
            return Err(EvalError::NoSamples);
        }
        let nf = n as f64;
        let (mean_e, mean_r) = (sum_e / nf, sum_r / nf);
        // Second pass about the means: no cancellation for signals with a
        // large offset (a heading near 300 degrees).
        let (mut var_e, mut var_r) = (0.0, 0.0);
        for (_, e, r) in usable() {
            var_e += (e - mean_e) * (e - mean_e);
            var_r += (r - mean_r) * (r - mean_r);
        }
        var_e /= nf;
        var_r /= nf;
        Ok(Self {
            n,
            rmse: (sum_e2 / nf).sqrt(),
            peak,
            peak_index,
            esr: (var_r > 0.0).then(|| var_e / var_r),
            mean: mean_e,
        })
    }

    /// The same metrics in another unit, `k` units per SI unit (e.g. 180/pi
    /// for degrees). ESR is a ratio and does not change.
    pub fn scaled(&self, k: f64) -> Self {
        Self {
            rmse: self.rmse * k.abs(),
            peak: self.peak * k.abs(),
            mean: self.mean * k,
            ..*self
        }
    }
}
