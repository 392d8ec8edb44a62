//! An edge-preserving curvature-rate penalty: Huber's loss on each
//! segment's curvature step, by iteratively reweighted least squares, so
//! the fit can end a hairpin where its fixes do instead of spreading the
//! curvature over the straight after it.
//!
//! Why: the quadratic penalty `λ c_j (κ_{j+1} - κ_j)² / h ≈ λ ∫ c κ'² ds`
//! of [`super::smooth`] is the negative log of a Gaussian prior on the
//! curvature rate `κ'` (the fit's cost is `-2 log` of the posterior, its
//! fixes' term `d² / σ²`), with the rate's scale `1 / sqrt(λ c_j)`. So
//! `u_j = sqrt(c_j) Δκ_j / h` is each segment's rate in that prior's
//! units (up to the common `sqrt(λ)`). A road of arcs and straights has
//! no such prior: most rates are small but an arc's end takes the whole
//! curvature away over a few metres, and a Gaussian prior charges that
//! quadratically, so the fit trades it for a ramp that reaches past the
//! corner's end (at 1 Hz, a fix or more of lean after the rider is
//! upright). Huber's loss keeps the quadratic inside `|u| <= δ s` and is
//! linear beyond,
//!
//! ```text
//! ρ(u) = u²             |u| <= δ s
//!      = 2 δ s |u| - (δ s)²  beyond,
//! ```
//!
//! a prior with exponential tails. The rates' own scale `s` is read from
//! the fit, `s = 1.4826 median |u_j|` (the median absolute rate, which is
//! the standard deviation for Gaussian rates and is not moved by the few
//! corners' ends), so `δ` is in standard deviations and the threshold does
//! not depend on `λ`, on the knot spacing (the rate, not the step per
//! segment) or on the ride. Huber's minimum solves `Σ ψ(u_j) ∂u_j = ...`
//! with `ψ = ρ'`, which is the weighted least-squares condition `Σ 2 w_j
//! u_j ∂u_j` at `w_j = ψ(u_j) / (2 u_j) = min(1, δ s / |u_j|)`: each round
//! refits with the penalty scales `c_j w_j` of the last fit's rates
//! ([`reweight`]), a fixed point of which is Huber's minimum (Huber-IRLS
//! lowers `ρ`'s cost at every round for a fixed data term); [`ROUNDS`]
//! bounds them, and `s` is read once, from the quadratic fit.

use super::problem::{gauss_newton, Problem, WARM_DAMPING};
use super::ClothoidError;

/// Rounds of reweighting after the quadratic fit. Not tuned: a few
/// rounds, each warm-started from the last (the fit's cost grows with
/// them).
const ROUNDS: usize = 3;
// `huber_rounds` reports the last round's convergence: there is one.
const _: () = assert!(ROUNDS > 0);

/// The Huber rounds (module docs) after `prob`'s quadratic fit at `v`
/// (fixes at stations `s` on a curve `total` m long): the rates' scale
/// ([`rate_scale`]) read once from that fit, then [`ROUNDS`] refits, each
/// warm-started from the last with the penalty scales [`reweight`] gives
/// its curvature steps (`v` and `s` updated in place). Returns the rounds' Levenberg–Marquardt
/// iterations and whether the last round's stopping test passed;
/// `prob.pen_scale` is left at the last round's scales.
pub(super) fn huber_rounds(
    prob: &mut Problem<'_>,
    v: &mut Vec<f64>,
    s: &mut [f64],
    total: f64,
) -> Result<(usize, bool), ClothoidError> {
    let (h, delta) = (prob.h, prob.cfg.edge_threshold);
    let base = prob.pen_scale.clone();
    let scale = rate_scale(&prob.curvature_steps(v), &base, h).unwrap_or(0.0);
    let (mut iterations, mut converged) = (0, false);
    for _ in 0..ROUNDS {
        prob.pen_scale = reweight(&prob.curvature_steps(v), &base, h, scale, delta);
        let (it, conv) = gauss_newton(prob, v, s, total, WARM_DAMPING)?;
        iterations += it;
        converged = conv;
    }
    Ok((iterations, converged))
}

/// The rates' scale `s = 1.4826 median |u_j|` of the steps `dk` with the
/// penalty scales `base` over knots `h` apart (module docs); `None` when
/// no rate is finite and non-zero.
pub(super) fn rate_scale(dk: &[f64], base: &[f64], h: f64) -> Option<f64> {
    let mut u: Vec<f64> = dk
        .iter()
        .zip(base)
        .map(|(&d, &c)| c.sqrt() * d.abs() / h)
        .filter(|x| x.is_finite())
        .collect();
    if u.is_empty() || h <= 0.0 {
        return None;
    }
    u.sort_by(f64::total_cmp);
    let m = 1.4826 * u[u.len() / 2];
    (m > 0.0).then_some(m)
}

/// The penalty scales for the next round: each segment's `base` scale
/// `c_j` times Huber's weight `min(1, δ s / |u_j|)` of its current rate
/// `u_j = sqrt(c_j) Δκ_j / h` (module docs), `dk` the segments' curvature
/// steps `Δκ_j` and `scale` the rates' `s` ([`rate_scale`]). `delta` <= 0
/// leaves `base` as it is.
pub(super) fn reweight(dk: &[f64], base: &[f64], h: f64, scale: f64, delta: f64) -> Vec<f64> {
    if delta <= 0.0 || scale <= 0.0 || h <= 0.0 {
        return base.to_vec();
    }
    dk.iter()
        .zip(base)
        .map(|(&d, &c)| {
            let u = c.sqrt() * d.abs() / h;
            if u > delta * scale {
                c * delta * scale / u
            } else {
                c
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clothoid::{ClothoidSpline, FitMethod, SmoothConfig};

    #[test]
    fn weights_are_hubers() {
        // h = 10: u = sqrt(c) |dk| / 10.
        let base = [1.0, 1.0, 0.25, 1.0];
        let dk = [0.001, 0.02, 0.04, -0.05];
        let w = reweight(&dk, &base, 10.0, 0.001, 1.5);
        // u = 1e-4 (inside 1.5e-3), 2e-3 (weight 0.75), 0.5 * 4e-3 = 2e-3
        // (0.25 * 0.75), 5e-3 (0.3).
        assert_eq!(w[0], 1.0);
        assert!((w[1] - 0.75).abs() < 1e-12, "{}", w[1]);
        assert!((w[2] - 0.25 * 0.75).abs() < 1e-12, "{}", w[2]);
        assert!((w[3] - 0.3).abs() < 1e-12, "{}", w[3]);
        // The weighted rate is Huber's slope: sqrt(w) u = sqrt(delta s u).
        let u = 5e-3;
        assert!(((w[3] / base[3]).sqrt() * u - (1.5e-3 * u).sqrt()).abs() < 1e-15);
        assert_eq!(reweight(&dk, &base, 10.0, 0.001, 0.0), base.to_vec());
        // The scale: 1.4826 times the median |u| (here the third of
        // 1e-4, 2e-3, 2e-3, 5e-3).
        let s = rate_scale(&dk, &base, 10.0).unwrap();
        assert!((s - 1.4826 * 2e-3).abs() < 1e-15, "{s}");
        assert_eq!(rate_scale(&[0.0, 0.0], &[1.0, 1.0], 10.0), None);
    }

    /// Points every `ds` m along an arc of radius `r` turning `turn` rad,
    /// then a straight of `straight` m on its tangent.
    fn arc_then_line(r: f64, turn: f64, straight: f64, ds: f64) -> (Vec<[f64; 2]>, f64) {
        let arc = r * turn;
        let n = ((arc + straight) / ds).round() as usize;
        let pts = (0..=n)
            .map(|i| {
                let s = i as f64 * ds;
                if s <= arc {
                    let a = s / r;
                    [r * a.sin(), r * (1.0 - a.cos())]
                } else {
                    let (sn, cs) = turn.sin_cos();
                    let e = [r * sn, r * (1.0 - cs)];
                    [e[0] + (s - arc) * cs, e[1] + (s - arc) * sn]
                }
            })
            .collect();
        (pts, arc)
    }

    #[test]
    fn the_corner_ends_where_the_fixes_do() {
        // A 15 m hairpin (curvature 0.067 1/m) turning 120 deg, then a
        // straight; a fix every 3 m with a 0.3 m zig-zag across the path,
        // 3 m knots. The arc's end is a rate far beyond the ride's median
        // rate, so Huber's loss charges it linearly and the curvature
        // falls within about a knot (the thresholds below).
        let (mut pts, arc) = arc_then_line(15.0, 120f64.to_radians(), 90.0, 3.0);
        for (i, p) in pts.iter_mut().enumerate() {
            let e = if i % 2 == 0 { 0.3 } else { -0.3 };
            p[1] += e;
        }
        let cfg = |delta: f64| SmoothConfig {
            knot_spacing: 3.0,
            sigma: 0.3,
            sigma_from_fixes: false,
            lambda: 3.2e4,
            speed_exponent: 0.0,
            edge_threshold: delta,
            ..SmoothConfig::default()
        };
        let fit = |delta| ClothoidSpline::fit(&pts, FitMethod::Smooth(cfg(delta))).unwrap();
        let (plain, edge) = (fit(0.0), fit(1.345));
        let k0 = 1.0 / 15.0;
        // Curvature sign follows the fit's convention: compare magnitudes.
        let at = |f: &ClothoidSpline, s: f64| f.curvature(s).abs() / k0;
        // Past the end: the quadratic fit keeps about 0.3 of the
        // curvature 3 m on (its cut-off (lambda sigma^2 ds)^(-1/6) = 0.22
        // rad/m spreads a step over about 1/0.22 = 4.5 m each side), the
        // edge fit a knot's worth at most.
        let (p3, e3) = (at(&plain, arc + 3.0), at(&edge, arc + 3.0));
        assert!(p3 > 0.25, "quadratic fit 3 m past the end {p3}");
        assert!(e3 < 0.5 * p3, "edge fit 3 m past the end {e3} vs {p3}");
        let e6 = at(&edge, arc + 6.0);
        assert!(e6 < 0.05, "edge fit 6 m past the end {e6}");
        // Before the end the edge fit keeps the arc's curvature where the
        // quadratic one has already started down; well inside both do.
        let (p6, e6) = (at(&plain, arc - 6.0), at(&edge, arc - 6.0));
        assert!((e6 - 1.0).abs() < 0.05, "edge fit 6 m before the end {e6}");
        assert!(p6 < 0.95, "quadratic fit 6 m before the end {p6}");
        let (p12, e12) = (at(&plain, arc - 12.0), at(&edge, arc - 12.0));
        assert!(
            (e12 - 1.0).abs() < 0.1 && (p12 - 1.0).abs() < 0.1,
            "{e12} {p12}"
        );
    }
}
