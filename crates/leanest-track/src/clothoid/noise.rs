//! The fixes' own position noise, for the smoothing fit's `sigma`.
//!
//! **Why the noise sets the smoothing.** The fit ([`super::SmoothConfig`])
//! minimises `Σ d_i² / σ² + λ ∫ κ'(s)² ds`. That is the negative log
//! posterior of a path whose curvature rate `κ'` is white with intensity
//! `q = 1/λ` (per metre) seen through fixes with independent errors of
//! standard deviation `σ` across it, so its minimiser is the posterior mean
//! (the smoothing-spline/Bayes equivalence, Wahba 1978). The best `λ` is
//! then a property of roads (how fast their curvature changes), while `σ`
//! is the receiver's: a fixed `σ` makes one `λ` too smooth for a clean
//! logger and too rough for a noisy phone. In the frequency domain, with
//! fixes `Δs` apart along the path, the lateral offset's equivalent filter
//! is `1 / (1 + λ σ² Δs ω⁶)`, a cut-off wavenumber
//! `ω_c = (λ σ² Δs)^(-1/6)`: the noise and the fix spacing both move it,
//! the road prior `λ` stays.
//!
//! **The estimate.** For fixes `a, b, c, d` equally spaced in time, let
//! `h_b` be `b`'s signed distance from the chord `a c` and `h_c` that of
//! `c` from `b d`. With independent errors `e` of standard deviation `σ`
//! across the path, `h_b = e_b - (e_a + e_c)/2`, and
//!
//! ```text
//! h_c - h_b = (e_a - 3 e_b + 3 e_c - e_d) / 2,   Var = (1 + 9 + 9 + 1) σ² / 4 = 5 σ²
//! ```
//!
//! A path of constant curvature gives equal sagittas, so `h_c - h_b` sees
//! only the change of curvature, `L³ κ'` for chords `L` (clothoid
//! transitions, a small share of a ride); the median of `|h_c - h_b|`
//! ignores them, and `σ = 1.4826 median |h_c - h_b| / sqrt 5` (the normal
//! distribution's MAD). GNSS errors are correlated over seconds (the
//! receiver's filter, the atmosphere), so fixes closer than
//! `independent_interval` are taken that far apart (a stride of
//! `round(T / dt)` fixes): the estimate is the noise of independent fixes,
//! which is what `ocp::pipeline::per_second` then shares among the fixes
//! of a second.

/// Fewest usable quadruples of fixes for an estimate: the MAD's relative
/// standard error is about `1.17 / sqrt(2 n)` for normal errors, 10 % at
/// 64.
const MIN_SAMPLES: usize = 64;

/// Shortest chord (m) whose normal is used: over a chord of length `L` a
/// fix error `e` along it tilts the normal by `e / L`, negligible beyond a
/// few times the error.
const MIN_CHORD: f64 = 8.0;

/// The standard deviation of one fix's position error across the path, m,
/// from the fixes `points` (local plane, m) at times `t` (s): see the
/// module docs. Fixes closer than `independent_interval` s are taken at
/// that stride. `None` with too few moving, evenly spaced quadruples
/// (fewer than 64).
pub fn fix_noise(points: &[[f64; 2]], t: &[f64], independent_interval: f64) -> Option<f64> {
    let n = points.len().min(t.len());
    if n < 4 {
        return None;
    }
    let dt = leanest_core::series::median_positive_step(&t[..n], &mut vec![0.0; n])?;
    let m = ((independent_interval / dt).round() as usize).max(1);
    let sag = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| -> Option<f64> {
        let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
        let len = cx.hypot(cy);
        (len >= MIN_CHORD).then(|| (cx * (b[1] - a[1]) - cy * (b[0] - a[0])) / len)
    };
    // Evenly spaced: every step of the quadruple within 10 % of the stride.
    let even = |i: usize| {
        (0..3).all(|k| {
            let step = t[i + (k + 1) * m] - t[i + k * m];
            (step - m as f64 * dt).abs() <= 0.1 * m as f64 * dt
        })
    };
    let mut d: Vec<f64> = (0..n.saturating_sub(3 * m))
        .filter(|&i| even(i))
        .filter_map(|i| {
            let [a, b, c, e] = [0, 1, 2, 3].map(|k| points[i + k * m]);
            Some((sag(b, c, e)? - sag(a, b, c)?).abs())
        })
        .collect();
    if d.len() < MIN_SAMPLES {
        return None;
    }
    let mid = d.len() / 2;
    let (_, med, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    Some(1.4826 * *med / 5f64.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic standard normals (Box-Muller on a hashed counter).
    fn normals(n: usize, seed: u64) -> Vec<f64> {
        let u = |k: u64| {
            let mut x = k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ seed;
            x ^= x >> 31;
            x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x ^= x >> 29;
            ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n as u64)
            .map(|k| (-2.0 * u(2 * k).ln()).sqrt() * (std::f64::consts::TAU * u(2 * k + 1)).cos())
            .collect()
    }

    /// On a loop of straights and arcs at 10 m/s, fixes with white error
    /// `sigma` per axis read back `sigma` within 4 of the MAD's standard
    /// errors (about `1.17 / sqrt(2 n)`, 2 % at n = 1600) plus the bias of
    /// the arcs' entries: this stadium has no clothoids, so each of its 2
    /// curvature steps a lap (36 fixes) makes about 2 quadruples of sagitta
    /// jump `L^2 / (2 R)` = 1 m, a share `e` = 0.11 of outliers, which moves
    /// the median of `|h_c - h_b|` to the `0.5 / (1 - e)` quantile: `z`
    /// 0.775 instead of 0.674, 15 % high. At 10 Hz the stride takes fixes
    /// 1 s apart, so the same white error per fix reads the same.
    #[test]
    fn white_fix_errors_are_read_back() {
        for (rate, sigma) in [(1.0, 0.5), (1.0, 3.0), (10.0, 1.0)] {
            let n = (1600.0 * rate) as usize;
            let (ex, ey) = (normals(n, 1), normals(n, 2));
            let mut t = Vec::new();
            let mut pts = Vec::new();
            for i in 0..n {
                let s = 10.0 * i as f64 / rate;
                // 200 m straight then a 50 m radius half circle, repeated
                // (a stadium of 357 m per lap).
                let lap = 200.0 + std::f64::consts::PI * 50.0;
                let u = s % lap;
                let (x, y) = if u < 200.0 {
                    (u, 0.0)
                } else {
                    let a = (u - 200.0) / 50.0;
                    (200.0 + 50.0 * a.sin(), 50.0 - 50.0 * a.cos())
                };
                t.push(i as f64 / rate);
                pts.push([x + sigma * ex[i], y + sigma * ey[i]]);
            }
            let got = fix_noise(&pts, &t, 1.0).expect("enough fixes");
            let used: f64 = 1600.0;
            let tol = 4.0 * 1.17 / (2.0 * used).sqrt() + 0.15;
            assert!(
                (got / sigma - 1.0).abs() < tol,
                "rate {rate} sigma {sigma}: read {got}"
            );
        }
    }

    /// Too few moving fixes give no estimate (the caller keeps its own).
    #[test]
    fn standing_or_short_rides_give_none() {
        let t: Vec<f64> = (0..500).map(f64::from).collect();
        let still: Vec<[f64; 2]> = t.iter().map(|_| [1.0, 2.0]).collect();
        assert_eq!(fix_noise(&still, &t, 1.0), None);
        let short: Vec<[f64; 2]> = (0..20).map(|i| [10.0 * f64::from(i), 0.0]).collect();
        assert_eq!(fix_noise(&short, &t[..20], 1.0), None);
    }
}
