//! Whether a receiver smoothed its own fixes, read from the fixes alone.
//!
//! A bike computer runs its positions through a tracking filter before
//! logging them (an alpha-beta tracker, alpha 0.3-0.7 at 1 Hz in the
//! simulated population); a phone logs its raw fixes. The filter delays
//! the turns: the path fitted to smoothed fixes bends late by about a
//! second, which the rider's lead prior (0.4 s on the bicycle presets)
//! does not cover (issue 20's decomposition). Reading the filter's alpha
//! from the fixes (`receiver_smoothing`) failed; telling smoothed from
//! raw does not need it.
//!
//! **The statistic.** Over runs of evenly spaced moving fixes, per axis,
//! the ratio of the mean squares of the third and second differences,
//!
//! ```text
//! q = <(Δ³x)²> / <(Δ²x)²>
//! ```
//!
//! For white position noise of variance σ², `Δ²` has variance 6σ² and
//! `Δ³` 20σ², so `q = 10/3`. For the path itself, at angular frequency ω
//! and fix interval T, `Δⁿx ≈ (ωT)ⁿ x`, so `q ≈ (ωT)²`, well below 1 for
//! the turns a bicycle rides at 1 Hz (ωT ≈ 0.1-0.6). A raw receiver's `q`
//! lies between the two, pulled up by its white noise (0.4-1 m in `Δ²`
//! terms `6σ²` ≈ 1-6 m²). An alpha-beta tracker,
//!
//! ```text
//! H(z) = (α z² + (β - α) z) / (z² + (α + β - 2) z + 1 - α),   β = α²/(2 - α)
//! ```
//!
//! passes `∫|H|² (2 sin(w/2))⁴ dw / ∫(2 sin(w/2))⁴ dw` = 0.036 / 0.12 / 0.28
//! of the white noise's power in `Δ²` at α = 0.3 / 0.5 / 0.7 (numerical
//! quadrature), so the path dominates the differences and `q` falls
//! toward `(ωT)²`. The filtered noise's own ratio stays near 3.0, so `q`
//! separates by how much noise is left, not by its shape.
//!
//! On the tune draws (`examples/gps_receiver_lag`, the 42 1 Hz bicycle
//! draws of seeds 1000-1019) the ratio over all fixes (no gates, the two
//! axes' ratios averaged, not the pooled, gated `q` shipped) reads
//! 0.29-1.03 for the 19 bike computers and 1.34-2.74 for the 23 phones;
//! [`receiver_smoothed`] sorts all 42 right.
//!
//! Standing fixes are left out (a run must cover [`MOVING_SPEED`] on
//! average): at rest only the noise is left, whose ratio is about 3 for
//! smoothed and raw receivers alike.

/// Threshold on `q` below which the fixes are taken as smoothed by the
/// receiver.
// Tuned: `cargo run --release -p leanest-eval --example gps_receiver_lag
// -- 20` (tune seeds 1000-1019, bicycle families, 1 Hz draws): bike
// computers 0.29-1.03, phones 1.34-2.74 (the ratio over all fixes, no
// gates, per-axis ratios averaged: not quite the shipped pooled `q`); 1.2
// sits between them (their geometric mean, 1.17, rounded). With the gates
// the verdict sorts all 42 draws right.
pub const SMOOTHED_RATIO: f64 = 1.2;

/// Shortest median fix interval, s, [`receiver_smoothed`] judges.
pub const MIN_INTERVAL: f64 = 0.5;

/// Longest median fix interval, s, [`receiver_smoothed`] judges.
pub const MAX_INTERVAL: f64 = 2.0;

/// Mean speed, m/s, a run of fixes must exceed to count as moving.
pub const MOVING_SPEED: f64 = 2.0;

/// Fewest difference terms (both axes) for a verdict.
const MIN_TERMS: usize = 60;

/// Largest relative departure of a fix interval from the median interval
/// for the fixes to count as evenly spaced.
const SPACING_TOLERANCE: f64 = 0.1;

/// The ratio `q` of the module docs over `points` (local plane, m) at
/// times `t` (s), or `None` with too few evenly spaced moving runs of four
/// fixes (fewer than 60 difference terms over both axes).
pub fn difference_ratio(points: &[[f64; 2]], t: &[f64]) -> Option<f64> {
    let n = points.len().min(t.len());
    if n < 4 {
        return None;
    }
    let step = median_step(&t[..n])?;
    let even = |i: usize| ((t[i + 1] - t[i]) / step - 1.0).abs() <= SPACING_TOLERANCE;
    let (mut s2, mut s3, mut terms) = (0.0, 0.0, 0usize);
    for i in 0..n - 3 {
        if !(even(i) && even(i + 1) && even(i + 2)) {
            continue;
        }
        let w = &points[i..i + 4];
        let span = (w[3][0] - w[0][0]).hypot(w[3][1] - w[0][1]);
        // NaN spans count as standing.
        if span.partial_cmp(&(MOVING_SPEED * 3.0 * step)) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        for (p0, p1, p2, p3) in (0..2).map(|ax| (w[0][ax], w[1][ax], w[2][ax], w[3][ax])) {
            let d2 = p2 - 2.0 * p1 + p0;
            let d3 = p3 - 3.0 * p2 + 3.0 * p1 - p0;
            if d2.is_finite() && d3.is_finite() {
                s2 += d2 * d2;
                s3 += d3 * d3;
                terms += 1;
            }
        }
    }
    (terms >= MIN_TERMS && s2 > 0.0).then(|| s3 / s2)
}

/// Whether the fixes look smoothed by the receiver: `q` below
/// [`SMOOTHED_RATIO`]. Too few moving fixes to tell: not smoothed.
pub fn looks_smoothed(points: &[[f64; 2]], t: &[f64]) -> bool {
    difference_ratio(points, t).is_some_and(|q| q < SMOOTHED_RATIO)
}

/// [`looks_smoothed`] for fixes whose median interval lies in
/// [`MIN_INTERVAL`, `MAX_INTERVAL`], the rates [`SMOOTHED_RATIO`] was
/// chosen at (1 Hz: the path's `(ωT)²` scales with the interval
/// squared); other rates: not smoothed.
pub fn receiver_smoothed(points: &[[f64; 2]], t: &[f64]) -> bool {
    median_step(t).is_some_and(|step| (MIN_INTERVAL..=MAX_INTERVAL).contains(&step))
        && looks_smoothed(points, t)
}

/// Below this `q` a smoothed receiver gets the whole
/// [`crate::ocp::Params::smoothed_fix_lead`] ([`lead_share`]).
pub const FULL_LEAD_RATIO: f64 = 0.5;

/// At and above this `q` a smoothed receiver gets [`MIN_LEAD_SHARE`] of
/// the lead ([`lead_share`]).
pub const LEAST_LEAD_RATIO: f64 = 0.8;

/// The share of the lead the lightest smoothing still gets.
pub const MIN_LEAD_SHARE: f64 = 0.25;

/// The share of [`crate::ocp::Params::smoothed_fix_lead`] the fixes'
/// ratio `q` calls for: 1 up to [`FULL_LEAD_RATIO`], falling linearly to
/// [`MIN_LEAD_SHARE`] at [`LEAST_LEAD_RATIO`] and held there.
///
/// Why it falls: a lighter tracker (larger alpha) leaves more of the
/// noise in the fixes, so `q` rises with alpha (module docs), and it lags
/// a turn less. Its steady error under a constant acceleration `a` is
/// `a T^2 (1 - alpha)(2 - alpha) / alpha^2`: 8.8, 3.0 and 1.1 `a T^2` at
/// alpha 0.35, 0.5 and 0.65, so the delay to undo shrinks several times
/// across the bike computers' range.
// Tuned: `ONLY_BC=1 cargo run --release -p leanest-eval --example
// gps_receiver_lag -- 20 0 0.3 0.6 0.9 1.2 1.5` (tune seeds 1000-1019,
// the 9 positions-only bike-computer draws): the best flat lead was 1.2 s
// at q 0.29-0.46 (5 draws), 0.9-1.2 s at q 0.64-0.68 (3) and 0.3 s at q
// 0.78 (1).
pub fn lead_share(q: f64) -> f64 {
    let fall = (q - FULL_LEAD_RATIO) / (LEAST_LEAD_RATIO - FULL_LEAD_RATIO);
    (1.0 - (1.0 - MIN_LEAD_SHARE) * fall).clamp(MIN_LEAD_SHARE, 1.0)
}

/// [`lead_share`] of the fixes when [`receiver_smoothed`] says they are
/// smoothed, else `None`.
pub fn smoothed_lead_share(points: &[[f64; 2]], t: &[f64]) -> Option<f64> {
    // The gates of `receiver_smoothed`, with `q` read once.
    let step = median_step(t)?;
    if !(MIN_INTERVAL..=MAX_INTERVAL).contains(&step) {
        return None;
    }
    let q = difference_ratio(points, t)?;
    (q < SMOOTHED_RATIO).then(|| lead_share(q))
}

/// The median of the positive fix intervals, s (`None`: no time advances).
fn median_step(t: &[f64]) -> Option<f64> {
    let mut scratch = vec![0.0; t.len()];
    leanest_core::series::median_positive_step(t, &mut scratch).filter(|s| s.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::StandardNormal;

    /// The share is whole up to `FULL_LEAD_RATIO`, the floor from
    /// `LEAST_LEAD_RATIO` on, linear and falling between.
    #[test]
    fn lead_share_falls_with_lighter_smoothing() {
        assert_eq!(lead_share(0.1), 1.0);
        assert_eq!(lead_share(FULL_LEAD_RATIO), 1.0);
        assert_eq!(lead_share(LEAST_LEAD_RATIO), MIN_LEAD_SHARE);
        assert_eq!(lead_share(SMOOTHED_RATIO), MIN_LEAD_SHARE);
        let mid = lead_share(0.5 * (FULL_LEAD_RATIO + LEAST_LEAD_RATIO));
        assert!((mid - 0.5 * (1.0 + MIN_LEAD_SHARE)).abs() < 1e-12);
        let qs: Vec<f64> = (0..=40).map(|k| 0.3 + 0.02 * f64::from(k)).collect();
        assert!(qs.windows(2).all(|w| lead_share(w[1]) <= lead_share(w[0])));
    }

    /// A weaving ride at 8 m/s (lateral sine, 25 m amplitude, ωT = 0.3 at
    /// 1 Hz) with white noise `sigma`, optionally through an alpha-beta
    /// tracker. At sigma 0.5 m the maths of the module docs give
    /// `q` ≈ (20 + 0.46) / (6 + 5.1) ≈ 1.9 raw (noise terms over both
    /// axes, 0.25 each, and the path's `(ωT)ⁿ` amplitude 25 m on one), and
    /// ≈ 0.7 at alpha 0.65 (the noise's power cut to 0.23 / 0.21).
    fn ride(sigma: f64, alpha: Option<f64>, seed: u64) -> (Vec<[f64; 2]>, Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut gauss = || -> f64 { rng.sample(StandardNormal) };
        let t: Vec<f64> = (0..600).map(f64::from).collect();
        let w = 0.3;
        let mut pts: Vec<[f64; 2]> = t
            .iter()
            .map(|&x| {
                [
                    8.0 * x + sigma * gauss(),
                    25.0 * (w * x).sin() + sigma * gauss(),
                ]
            })
            .collect();
        if let Some(a) = alpha {
            let b = a * a / (2.0 - a);
            let mut st = [pts[0][0], 8.0, pts[0][1], 25.0 * w];
            for p in pts.iter_mut().skip(1) {
                for ax in 0..2 {
                    let (x, u) = (st[2 * ax], st[2 * ax + 1]);
                    let r = p[ax] - (x + u);
                    st[2 * ax] = x + u + a * r;
                    st[2 * ax + 1] = u + b * r;
                    p[ax] = st[2 * ax];
                }
            }
        }
        (pts, t)
    }

    #[test]
    fn white_noise_alone_reads_ten_thirds() {
        // A straight line at 6 m/s has no second differences of its own.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let t: Vec<f64> = (0..4000).map(f64::from).collect();
        let pts: Vec<[f64; 2]> = t
            .iter()
            .map(|&x| {
                [
                    6.0 * x + rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                ]
            })
            .collect();
        let q = difference_ratio(&pts, &t).expect("enough fixes");
        // 8000 terms: the ratio's relative spread is about 2/sqrt(8000).
        assert!((q - 10.0 / 3.0).abs() < 0.15, "q {q}");
    }

    #[test]
    fn smoothed_fixes_are_told_from_raw_ones() {
        for seed in 0..5 {
            let (raw, t) = ride(0.5, None, seed);
            let q_raw = difference_ratio(&raw, &t).expect("raw");
            assert!(!looks_smoothed(&raw, &t), "raw read smoothed, q {q_raw}");
            for a in [0.35, 0.5, 0.65] {
                let (sm, t) = ride(0.5, Some(a), seed);
                let q = difference_ratio(&sm, &t).expect("smoothed");
                assert!(looks_smoothed(&sm, &t), "alpha {a} read raw, q {q}");
                assert!(q < q_raw, "alpha {a}: q {q} vs raw {q_raw}");
            }
        }
    }

    #[test]
    fn standing_fixes_and_short_rides_give_no_verdict() {
        let t: Vec<f64> = (0..300).map(f64::from).collect();
        let still: Vec<[f64; 2]> = t.iter().map(|&x| [(x * 1.7).sin(), 0.0]).collect();
        assert_eq!(difference_ratio(&still, &t), None);
        assert!(!looks_smoothed(&still, &t));
        let (pts, t) = ride(0.5, Some(0.4), 1);
        assert_eq!(difference_ratio(&pts[..20], &t[..20]), None);
    }
}
