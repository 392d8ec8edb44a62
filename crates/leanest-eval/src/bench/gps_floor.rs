//! What 1 Hz fixes cannot see: the part of the truth above their Nyquist
//! frequency.
//!
//! Fixes every `T` seconds sample the ride's heading (course) and position,
//! so a component of the curvature faster than the Nyquist frequency
//! `f_N = 1 / (2 T)` is aliased onto slower ones and cannot be told apart
//! from them. A reconstruction that recovers the band below `f_N` exactly
//! and nothing above it errs, at the fixes, by the truth's own out-of-band
//! part:
//!
//! ```text
//! floor = RMS_i ( x(t_i) - (H x)(t_i) ),   H: ideal low-pass at f_N
//! ```
//!
//! computed here from the simulator's densely sampled truth (an FFT, bins
//! above `f_N` set to zero, inverse FFT). It is the error of one
//! estimate, the exact in-band reconstruction, not a bound on every
//! estimate: at the fixes' instants the out-of-band part is not orthogonal
//! to the in-band one, and a prior on the road's shape (straights, arcs and
//! clothoids, which the course fit's Huber penalty leans on) could beat it.

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// `x` (sampled every `dt` s) through an ideal low-pass at `cutoff` Hz:
/// every DFT bin of frequency above `cutoff` set to zero. The DFT treats
/// `x` as periodic, so `x` should start and end alike (a ride starts and
/// ends on a straight). Empty or non-finite input gives NaNs.
pub fn band_limited(x: &[f64], dt: f64, cutoff: f64) -> Vec<f64> {
    let n = x.len();
    if n == 0 || !(dt.is_finite() && dt > 0.0) || x.iter().any(|v| !v.is_finite()) {
        return vec![f64::NAN; n];
    }
    let mut buf: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut buf);
    let df = 1.0 / (n as f64 * dt);
    for (k, c) in buf.iter_mut().enumerate() {
        // Bin k holds frequency k df, and bin n - k its negative twin.
        let f = k.min(n - k) as f64 * df;
        if f > cutoff {
            *c = Complex::new(0.0, 0.0);
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    buf.iter().map(|c| c.re / n as f64).collect()
}

/// RMS of `x - band_limited(x)` at the rows `at` (the fixes).
pub fn band_floor(x: &[f64], dt: f64, cutoff: f64, at: &[usize]) -> f64 {
    let lo = band_limited(x, dt, cutoff);
    let sq: Vec<f64> = at
        .iter()
        .filter(|&&i| i < x.len())
        .map(|&i| (x[i] - lo[i]).powi(2))
        .collect();
    if sq.is_empty() {
        return f64::NAN;
    }
    (sq.iter().sum::<f64>() / sq.len() as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Sines on exact DFT bins: the pass band comes through to rounding, the
    /// stop band goes, and the floor is the stopped sine's RMS at any rows
    /// (`a / sqrt 2` over whole periods).
    #[test]
    fn splits_sines_on_bins() {
        let (n, dt) = (1000, 0.1);
        let f_lo = 3.0 / (n as f64 * dt); // 0.03 Hz
        let f_hi = 80.0 / (n as f64 * dt); // 0.8 Hz
        let t = |i: usize| i as f64 * dt;
        let lo: Vec<f64> = (0..n).map(|i| (TAU * f_lo * t(i)).sin()).collect();
        let x: Vec<f64> = (0..n)
            .map(|i| lo[i] + 0.3 * (TAU * f_hi * t(i)).cos())
            .collect();
        let y = band_limited(&x, dt, 0.5);
        let worst = y
            .iter()
            .zip(&lo)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{worst}");
        let all: Vec<usize> = (0..n).collect();
        let floor = band_floor(&x, dt, 0.5, &all);
        assert!((floor - 0.3 / 2f64.sqrt()).abs() < 1e-12, "{floor}");
    }

    #[test]
    fn bad_input_gives_nan_not_panic() {
        assert!(band_limited(&[1.0, f64::NAN], 0.1, 0.5)
            .iter()
            .all(|v| v.is_nan()));
        assert!(band_limited(&[], 0.1, 0.5).is_empty());
        assert!(band_floor(&[1.0, 2.0], 0.1, 0.5, &[]).is_nan());
        assert!(band_limited(&[1.0], 0.0, 0.5)[0].is_nan());
    }
}
