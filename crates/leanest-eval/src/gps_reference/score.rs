//! How well one roll series matches a reference at the same instants.

use super::series::pearson;

/// Agreement of an estimate `x` with a reference `y` over the `n` instants
/// where both are finite; every angle in degrees.
///
/// ```text
/// e_k = x_k - y_k,  bias = mean(e),  rmse = sqrt(mean(e^2)),
/// max_abs_err = max |e|,  peak = max |x|,  peak_ref = max |y|,
/// corr = Pearson(x, y)
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RollScore {
    /// Instants scored.
    pub n: usize,
    /// Root-mean-square error, deg.
    pub rmse_deg: f64,
    /// Mean error (estimate minus reference), deg.
    pub bias_deg: f64,
    /// Largest absolute error, deg.
    pub max_abs_err_deg: f64,
    /// Largest absolute estimate, deg.
    pub peak_deg: f64,
    /// Largest absolute reference, deg.
    pub peak_ref_deg: f64,
    /// Pearson correlation (NaN if either series is constant).
    pub corr: f64,
}

impl RollScore {
    /// Score `x` (rad) against `y` (rad); `None` with no common finite instant.
    pub fn of(x: &[f64], y: &[f64]) -> Option<RollScore> {
        let (a, b): (Vec<f64>, Vec<f64>) = x
            .iter()
            .zip(y)
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|(a, b)| (a.to_degrees(), b.to_degrees()))
            .unzip();
        if a.is_empty() {
            return None;
        }
        let n = a.len() as f64;
        let e: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a - b).collect();
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        Some(RollScore {
            n: a.len(),
            rmse_deg: (e.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            bias_deg: e.iter().sum::<f64>() / n,
            max_abs_err_deg: amax(&e),
            peak_deg: amax(&a),
            peak_ref_deg: amax(&b),
            corr: pearson(&a, &b).unwrap_or(f64::NAN),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_offset_is_all_bias() {
        let y: Vec<f64> = (0..50).map(|i| (0.1 * i as f64).sin() * 0.5).collect();
        let off = 2f64.to_radians();
        let x: Vec<f64> = y.iter().map(|v| v + off).collect();
        let s = RollScore::of(&x, &y).unwrap_or_else(|| panic!("no score"));
        assert_eq!(s.n, 50);
        assert!((s.bias_deg - 2.0).abs() < 1e-9);
        assert!((s.rmse_deg - 2.0).abs() < 1e-9);
        assert!((s.corr - 1.0).abs() < 1e-12);
        assert!(RollScore::of(&[f64::NAN], &[0.0]).is_none());
    }
}
