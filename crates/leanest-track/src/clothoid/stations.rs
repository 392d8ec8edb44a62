//! Arc length of each fix from the position fit and the receiver's speed
//! together.
//!
//! The position fit places a fix on the fitted path with a local error of
//! about a metre (the fix's own scatter, and the smoothing's), but that error
//! does not grow along the ride. The receiver's Doppler speed knows the
//! distance between two fixes to about `σ_v Δt` (the antenna's sway
//! included), but its sum wanders. Near a corner a metre matters: its entry clothoid is a few
//! metres long, so a station off by 0.7 m moves the curvature at the
//! neighbouring fixes by a tenth of the corner's. The least-squares blend
//!
//! ```text
//! minimise  Σ_i ((s_i - ŝ_i) / σ_p)²
//!         + Σ_i ((s_{i+1} - s_i - (v_i + v_{i+1}) Δt_i / 2) / σ_i)²,
//!           σ_i = max(σ_v Δt_i / √2, 0.02 m)
//! ```
//!
//! takes the increments from the speed and the level from the position fit
//! (`ŝ_i`). Its normal equations are tridiagonal: one banded Cholesky solve,
//! linear in the ride's length. A link is left out where either speed is
//! missing or the fixes are more than [`MAX_LINK_GAP`] apart (a dropout:
//! the trapezoid would guess the speed in between), so each side keeps its
//! own level.

use super::banded::Banded;

/// Longest gap between fixes whose speeds still tie their stations, s.
pub const MAX_LINK_GAP: f64 = 5.0;

/// Stations `s` (m, from the position fit, non-decreasing) refined with the
/// speeds `v` (m/s, NaN where missing) at times `t` (s). `sigma_v` is the
/// speed error (m/s), `sigma_p` the position fit's station error (m).
/// Returns `s` unchanged when nothing links, or the settings or the inputs
/// are unusable (lengths differ, a sigma not positive); the result is
/// non-decreasing.
pub fn refine_stations(s: &[f64], t: &[f64], v: &[f64], sigma_v: f64, sigma_p: f64) -> Vec<f64> {
    let n = s.len();
    let ok = |x: f64| x.is_finite() && x > 0.0;
    if n < 2
        || t.len() != n
        || v.len() != n
        || !ok(sigma_v)
        || !ok(sigma_p)
        || s.iter().any(|x| !x.is_finite())
    {
        return s.to_vec();
    }
    let wp = 1.0 / (sigma_p * sigma_p);
    let mut nm = Banded::zeros(n, 1);
    let mut rhs = vec![0.0; n];
    for i in 0..n {
        nm.add(i, i, wp);
        rhs[i] += wp * s[i];
    }
    let mut links = 0;
    for i in 0..n - 1 {
        let dt = t[i + 1] - t[i];
        let (a, b) = (v[i], v[i + 1]);
        if !(dt > 0.0
            && dt <= MAX_LINK_GAP
            && a.is_finite()
            && b.is_finite()
            && a >= 0.0
            && b >= 0.0)
        {
            continue;
        }
        let d = 0.5 * (a + b) * dt;
        let sig = (sigma_v * dt / core::f64::consts::SQRT_2).max(0.02);
        let w = 1.0 / (sig * sig);
        // Residual s_{i+1} - s_i - d: N += w [1 -1; -1 1], b += w d [-1; 1].
        nm.add(i, i, w);
        nm.add(i + 1, i + 1, w);
        nm.add(i + 1, i, -w);
        rhs[i] -= w * d;
        rhs[i + 1] += w * d;
        links += 1;
    }
    if links == 0 {
        return s.to_vec();
    }
    let Some(mut out) = nm.solve(&rhs) else {
        return s.to_vec();
    };
    if out.iter().any(|x| !x.is_finite()) {
        return s.to_vec();
    }
    for i in 1..n {
        out[i] = out[i].max(out[i - 1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stations scattered by +-0.8 m about the truth at 12.5 m/s with exact
    /// speeds: the refined ones keep the level and lose most of the scatter
    /// (with n fixes tied by exact increments, the scatter averages down to
    /// about σ_p/√n plus the increments' floor).
    #[test]
    fn speed_increments_remove_the_station_scatter() {
        let n = 200;
        let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let truth: Vec<f64> = t.iter().map(|&x| 5.0 + 12.5 * x).collect();
        let scatter = |i: usize| 0.8 * if i.is_multiple_of(3) { 1.0 } else { -0.5 };
        let s: Vec<f64> = (0..n).map(|i| truth[i] + scatter(i)).collect();
        let v = vec![12.5; n];
        let r = refine_stations(&s, &t, &v, 0.2, 0.7);
        let rms = |a: &[f64]| {
            (a.iter()
                .zip(&truth)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                / n as f64)
                .sqrt()
        };
        assert!(rms(&r) < 0.2 * rms(&s), "{} vs {}", rms(&r), rms(&s));
        assert!(r.windows(2).all(|w| w[1] >= w[0]));
        // Speeds with 0.2 m/s of error and a 1 % scale error (the weights
        // the call states): the increments carry 0.14 m each, the scale
        // 0.125 m per fix of drift that the level holds; most of the
        // scatter still goes.
        let noisy: Vec<f64> = (0..n)
            .map(|i| 1.01 * 12.5 + 0.2 * if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let r = refine_stations(&s, &t, &noisy, 0.2, 0.7);
        assert!(rms(&r) < 0.5 * rms(&s), "{} vs {}", rms(&r), rms(&s));
    }

    #[test]
    fn gaps_and_missing_speeds_keep_each_side_on_its_own_level() {
        // A 30 s dropout: the speeds would say 375 m, the fixes say 100 m
        // (the rider stopped). The link is dropped, nothing is pulled.
        let t = [0.0, 1.0, 2.0, 32.0, 33.0, 34.0];
        let s = [0.0, 12.5, 25.0, 125.0, 137.5, 150.0];
        let v = [12.5; 6];
        let r = refine_stations(&s, &t, &v, 0.2, 0.7);
        for (a, b) in r.iter().zip(&s) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        // No speeds at all: unchanged.
        let none = [f64::NAN; 6];
        assert_eq!(refine_stations(&s, &t, &none, 0.2, 0.7), s.to_vec());
        // Bad settings or lengths: unchanged, no panic.
        assert_eq!(refine_stations(&s, &t, &v, 0.0, 0.7), s.to_vec());
        assert_eq!(refine_stations(&s, &t[..3], &v, 0.2, 0.7), s.to_vec());
        assert_eq!(refine_stations(&[], &[], &[], 0.2, 0.7), Vec::<f64>::new());
    }
}
