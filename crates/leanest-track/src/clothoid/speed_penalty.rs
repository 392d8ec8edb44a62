//! The smoothing fit's curvature-rate penalty per segment, scaled with
//! the riding speed so that the fit smooths over the same time at every
//! speed.
//!
//! Why: the fit ([`super::smooth`]) weighs fixes `Δs` apart (arc length
//! per fix) with error `σ` against `λ ∫ κ'² ds`. For a small offset `y(s)`
//! across a straight, `κ ≈ y''`, so per metre it minimises
//! `(y - z)² / (σ² Δs) + λ y'''²`, whose transfer function at wavenumber
//! `ω` (rad/m) is
//!
//! ```text
//! H(ω) = 1 / (1 + λ σ² Δs ω⁶),   half amplitude at ω_c = (λ σ² Δs)^(-1/6).
//! ```
//!
//! A fix every `T` s at speed `v` has `Δs = v T`, and the cut-off in time is
//! `f_c = v ω_c / 2π ∝ v^(5/6)` at a fixed `λ`: a 5 m/s hairpin is smoothed
//! over 1.8 times the time of a 10 m/s bend. The lean reads the lateral
//! acceleration `v² κ`, and both its signal (the rider's lean, a process
//! in time) and the fixes' noise carried into it (`σ` twice
//! differentiated in time, `σ (2π f)²`, whatever the speed) live in time:
//! the same trade-off at every speed wants one `f_c`. That holds when
//! `λ σ² Δs ∝ v⁶`, i.e. `λ ∝ Δs⁵` at a fixed `T`. Segment `j` therefore
//! gets `λ (Δs_j / Δs_med)^p`: `p` = 5 for one cut-off in time (0: one
//! `λ`), `Δs_j` the fixes' mean spacing within [`WINDOW_KNOTS`] knots of
//! the segment's middle, `Δs_med` the median over the segments, so the
//! ride's typical speed keeps the configured `λ`. The scale is bounded
//! to [[`MIN_SCALE`], [`MAX_SCALE`]]: standing fixes have no spacing.
//! Only spacings along the fit's own stations are used, so the fixes'
//! times are not needed and every fix rate is treated alike, as long as
//! the rate is constant within a ride: the rule reads `ds = v T` at a
//! fixed `T`. Where the interval changes (a receiver's smart recording, a
//! dropout of up to 5 intervals kept inside a segment) the spacing grows
//! with `T` too, and one cut-off in time would want `λ ∝ v⁵ / T` instead
//! of `(v T)⁵`; there the penalty is heavier than the rule intends (up to
//! [`MAX_SCALE`]), i.e. the fit smooths harder across the sparse stretch.
//! Reading the fixes' times into the fit would remove that; not done.

/// Half-width of the window the local fix spacing is read over, in
/// knots: wide enough for two 1 s intervals at 20 m/s with 10 m knots.
/// Not tuned (set from that geometry).
const WINDOW_KNOTS: f64 = 2.0;

/// Bounds of a segment's penalty scale (speed ratios about 0.4 to 2.5
/// at `p` = 5). Not tuned: they keep standing and near-duplicate fixes
/// (spacing near 0) and gaps from taking the penalty to 0 or infinity; a
/// 5 m/s hairpin on a 15 m/s ride, `(1/3)^5` = 0.004, is held at 0.01.
pub(super) const MIN_SCALE: f64 = 1e-2;
/// See [`MIN_SCALE`].
pub(super) const MAX_SCALE: f64 = 1e2;

/// Each of the `k` segments' (length `h`) multiplier of `λ` for fixes at
/// the non-decreasing stations `s` and exponent `p` (module docs); all 1
/// at `p` = 0 or when the spacing cannot be read.
pub(super) fn segment_scales(s: &[f64], h: f64, k: usize, p: f64) -> Vec<f64> {
    let ones = vec![1.0; k];
    if p <= 0.0 || s.len() < 3 || h <= 0.0 {
        return ones;
    }
    let w = WINDOW_KNOTS * h;
    let spacing: Vec<f64> = (0..k)
        .map(|j| {
            let c = (j as f64 + 0.5) * h;
            let a = s.partition_point(|&x| x < c - w);
            let b = s.partition_point(|&x| x <= c + w);
            // At least one interval, and one that spans the middle
            // (s[mid - 1] < c <= s[mid]).
            let mid = s.partition_point(|&x| x < c);
            let a = a.min(mid.saturating_sub(1));
            let b = b.max((mid + 1).min(s.len())).min(s.len());
            if b >= a + 2 {
                (s[b - 1] - s[a]) / (b - 1 - a) as f64
            } else {
                f64::NAN
            }
        })
        .collect();
    let mut sorted: Vec<f64> = spacing
        .iter()
        .copied()
        .filter(|x| x.is_finite() && *x > 0.0)
        .collect();
    if sorted.is_empty() {
        return ones;
    }
    sorted.sort_by(f64::total_cmp);
    let med = sorted[sorted.len() / 2];
    spacing
        .iter()
        .map(|&d| {
            if d.is_finite() {
                (d / med).powf(p).clamp(MIN_SCALE, MAX_SCALE)
            } else {
                1.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_follow_the_spacing_to_the_power() {
        // 40 fixes 10 m apart then 80 fixes 5 m apart: 400 m of each, so
        // the median segment is at one of the two spacings. With 10 m
        // knots away from the change the window holds one spacing only.
        let mut s: Vec<f64> = (0..40).map(|i| 10.0 * f64::from(i)).collect();
        s.extend((0..80).map(|i| 400.0 + 5.0 * f64::from(i)));
        let k = 79;
        let sc = segment_scales(&s, 10.0, k, 2.0);
        let (fast, slow) = (sc[10], sc[60]);
        // Ratio (5/10)^2 whichever the median is.
        assert!((slow / fast - 0.25).abs() < 1e-12, "{slow} {fast}");
        assert!(sc.iter().all(|&x| (MIN_SCALE..=MAX_SCALE).contains(&x)));
        assert!(segment_scales(&s, 10.0, k, 0.0).iter().all(|&x| x == 1.0));
        // Bounded: the median spacing lies between the two (about 7 m,
        // a segment straddling the change), so at p = 20 each side is
        // (10/7)^20 ~ 1e3 or (5/7)^20 ~ 1e-3 of it, beyond the bounds, and
        // sits exactly at one; at p = 5 both are inside and keep (1/2)^5.
        let sc = segment_scales(&s, 10.0, k, 20.0);
        assert!(sc.iter().all(|&x| (MIN_SCALE..=MAX_SCALE).contains(&x)));
        assert_eq!((sc[10], sc[60]), (MAX_SCALE, MIN_SCALE));
        let sc = segment_scales(&s, 10.0, k, 5.0);
        assert!((sc[60] / sc[10] - 1.0 / 32.0).abs() < 1e-12);
    }

    /// Noise-free fixes 1 s apart: a 600 m straight at 12 m/s, then a
    /// slow bend at 4 m/s whose curvature is `A sin(2π s / L)`, `L` 30 m.
    fn two_speed_ride() -> (Vec<[f64; 2]>, Vec<(f64, f64)>) {
        let (a, l) = (0.05, 30.0);
        let kappa = |s: f64| {
            if s < 600.0 {
                0.0
            } else {
                a * (2.0 * std::f64::consts::PI * (s - 600.0) / l).sin()
            }
        };
        let (mut p, mut th, mut s) = ([0.0f64, 0.0], 0.0f64, 0.0);
        let ds = 0.01;
        let mut fixes = vec![p];
        let mut truth = Vec::new();
        let mut next = 12.0;
        while s < 900.0 {
            th += kappa(s + 0.5 * ds) * ds;
            p[0] += th.cos() * ds;
            p[1] += th.sin() * ds;
            s += ds;
            if s >= next {
                fixes.push(p);
                truth.push((s, kappa(s)));
                next += if s < 600.0 { 12.0 } else { 4.0 };
            }
        }
        (fixes, truth)
    }

    /// The slow bend's curvature amplitude the fit keeps, against the
    /// transfer function of the module docs. With `σ` 0.5 m, `λ` 3.2e4
    /// m³ and `Δs` 4 m at `ω` = 2π/30 rad/m, `λ σ² Δs ω⁶` = 2.7: one
    /// `λ` keeps `H` = 0.27 of the bend. Scaled by `(4/12)^5`, bounded
    /// at [`MIN_SCALE`], the term is 0.027 and `H` = 0.97. Bounds are
    /// loose for the knots' piecewise-linear curvature (3 m) and the
    /// straight's pull at the bend's start.
    #[test]
    fn a_slow_bend_keeps_its_curvature_with_the_speed_scaled_penalty() {
        use crate::clothoid::{ClothoidSpline, FitMethod, SmoothConfig};
        let (fixes, truth) = two_speed_ride();
        let amplitude = |p: f64| {
            let cfg = SmoothConfig {
                knot_spacing: 3.0,
                sigma: 0.5,
                sigma_from_fixes: false,
                lambda: 3.2e4,
                speed_exponent: p,
                ..SmoothConfig::default()
            };
            let fit = ClothoidSpline::fit(&fixes, FitMethod::Smooth(cfg)).expect("fit");
            // Least-squares gain of the fitted curvature on the truth's
            // over the bend (the fit's stations, past its first 60 m).
            let (mut xy, mut yy) = (0.0, 0.0);
            for (i, &(s, k)) in truth.iter().enumerate() {
                if s > 660.0 && s < 880.0 {
                    let x = fit.curvature(fit.fix_s()[i + 1]);
                    xy += x * k;
                    yy += k * k;
                }
            }
            xy / yy
        };
        let (fixed, scaled) = (amplitude(0.0), amplitude(5.0));
        assert!(fixed < 0.5, "one lambda: gain {fixed}");
        assert!(scaled > 0.85 && scaled < 1.1, "speed-scaled: gain {scaled}");
    }
}
