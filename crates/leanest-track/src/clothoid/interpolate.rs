//! Bertolazzi & Frego's clothoid spline interpolation: headings at the points
//! from three-point circles, then one G1 clothoid per pair of points.
//!
//! Heading at an interior point `P_i`: the circle through `P_{i-1}, P_i,
//! P_{i+1}` has curvature `κ = 2 sin(β - α) / |P_{i+1} - P_{i-1}|` (α, β
//! the chord directions in and out), and a chord of length `d` turns the
//! circle's tangent by `2 asin(κ d / 2)`, half on each side of the chord
//! direction, so `θ_i = α + asin(κ d_in / 2)`. At the ends the same circle
//! gives `θ_0 = α_1 - asin(κ_1 d_in / 2)` and `θ_n = β_{n-1} + asin(κ_{n-1} d_out / 2)`.

use super::g1::g1_hermite;
use super::spline::ClothoidSpline;
use super::ClothoidError;

fn dir(a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    (dy.atan2(dx), dx.hypot(dy))
}

/// `(κ, half-turn over the incoming chord, half-turn over the outgoing chord)` of the
/// circle through three points.
fn three_point(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> (f64, f64, f64) {
    let (al, din) = dir(a, b);
    let (be, dout) = dir(b, c);
    let (_, span) = dir(a, c);
    let turn = leanest_core::kinematics::wrap_pi(be - al);
    let k = 2.0 * turn.sin() / span;
    let half = |d: f64| (0.5 * k * d).clamp(-1.0, 1.0).asin();
    (k, half(din), half(dout))
}

/// The interpolating spline through `points`, merging points closer than `min_spacing`.
pub(super) fn interpolate(
    points: &[[f64; 2]],
    min_spacing: f64,
) -> Result<ClothoidSpline, ClothoidError> {
    crate::error::check(
        "min_spacing",
        min_spacing,
        crate::error::Allowed::NonNegative,
    )?;
    // Kept points and, per input point, the kept point it merges into.
    let mut kept: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    let mut owner = Vec::with_capacity(points.len());
    for &p in points {
        let far = kept
            .last()
            .is_none_or(|q: &[f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) > min_spacing.max(1e-9));
        if far {
            kept.push(p);
        }
        owner.push(kept.len() - 1);
    }
    let n = kept.len();
    if n < 2 {
        return Err(ClothoidError::TooFewPoints { needed: 2, got: n });
    }
    let mut theta = vec![0.0; n];
    if n == 2 {
        theta = vec![dir(kept[0], kept[1]).0; 2];
    } else {
        for i in 1..n - 1 {
            let (_, hin, _) = three_point(kept[i - 1], kept[i], kept[i + 1]);
            theta[i] = dir(kept[i - 1], kept[i]).0 + hin;
        }
        let (_, h0, _) = three_point(kept[0], kept[1], kept[2]);
        theta[0] = dir(kept[0], kept[1]).0 - h0;
        let (_, _, h1) = three_point(kept[n - 3], kept[n - 2], kept[n - 1]);
        theta[n - 1] = dir(kept[n - 2], kept[n - 1]).0 + h1;
    }
    let mut segments = Vec::with_capacity(n - 1);
    let mut prev_end = theta[0];
    for i in 0..n - 1 {
        let (a, b) = (kept[i], kept[i + 1]);
        let mut c = g1_hermite(a[0], a[1], theta[i], b[0], b[1], theta[i + 1])?;
        // Keep the heading continuous (unwrapped) along the spline.
        c.theta0 = prev_end + leanest_core::kinematics::wrap_pi(c.theta0 - prev_end);
        prev_end = c.heading(c.length);
        segments.push(c);
    }
    let mut knot_s = Vec::with_capacity(n);
    let mut s = 0.0;
    knot_s.push(0.0);
    for c in &segments {
        s += c.length;
        knot_s.push(s);
    }
    let mut fix_s = Vec::with_capacity(points.len());
    let mut offsets = Vec::with_capacity(points.len());
    for (p, &o) in points.iter().zip(&owner) {
        fix_s.push(knot_s[o]);
        let q = kept[o];
        offsets.push(if p == &q {
            0.0
        } else {
            let (sn, cs) = theta[o].sin_cos();
            -(p[0] - q[0]) * sn + (p[1] - q[1]) * cs
        });
    }
    Ok(ClothoidSpline::from_parts(segments, fix_s, offsets, 0.0, 0))
}
