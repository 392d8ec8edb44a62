//! Generalised Fresnel integrals (Bertolazzi & Frego 2015, eq. 8)
//!
//! ```text
//! X_k(a, b, c) = ∫_0^1 τ^k cos(a τ²/2 + b τ + c) dτ
//! Y_k(a, b, c) = ∫_0^1 τ^k sin(a τ²/2 + b τ + c) dτ,    k = 0, 1, 2
//! ```
//!
//! A clothoid of start pose `(x0, y0, θ0)`, curvature `κ0` and curvature
//! rate `κ'` reaches, after arc length `s`,
//! `x = x0 + s X_0(κ' s², κ0 s, θ0)`, `y = y0 + s Y_0(κ' s², κ0 s, θ0)`.
//!
//! Method. The paper evaluates these through the classical Fresnel integrals
//! (completing the square, `a ≠ 0`) and a series in `a` when `|a|` is small,
//! because the closed form divides by `a`. We use a method with no branch
//! and no cancellation at all: composite Gauss–Legendre quadrature on the
//! integral itself, with panels small enough that the phase turns by at most
//! [`MAX_PHASE_PER_PANEL`] rad in each. On such a panel the integrand is an
//! entire function whose derivatives of order `2n` are bounded by
//! `(Δφ/h)^{2n}` (times 1, plus lower-order terms from `τ^k`), so the
//! `n`-point Gauss error `h^{2n+1} (n!)^4 / ((2n+1) ((2n)!)^3) · max|f^{(2n)}|`
//! is below `(Δφ)^{2n} (n!)^4 / ((2n)!)^3 ≈ 1e-22` for `n = 12`, `Δφ = 1.5`:
//! round-off (about 1e-16 times the number of panels) is the only error,
//! uniformly in `a`, `b`, `c`, including the straight-line (`a = b = 0`) and
//! circle (`a = 0`) cases where the closed forms degenerate. The price is
//! `12 (|a| + |b|) / 1.5 + 12` cosines per call, small for spline segments.

use std::sync::OnceLock;

/// Gauss–Legendre points per panel.
pub const GAUSS_POINTS: usize = 12;
/// Largest phase change on one quadrature panel, rad.
pub const MAX_PHASE_PER_PANEL: f64 = 1.5;

/// Nodes in [-1, 1] and weights of the `GAUSS_POINTS`-point Gauss–Legendre rule,
/// from Newton's method on the Legendre polynomial (three-term recurrence).
fn gauss_rule() -> &'static ([f64; GAUSS_POINTS], [f64; GAUSS_POINTS]) {
    static RULE: OnceLock<([f64; GAUSS_POINTS], [f64; GAUSS_POINTS])> = OnceLock::new();
    RULE.get_or_init(|| {
        let n = GAUSS_POINTS;
        let (mut x, mut w) = ([0.0; GAUSS_POINTS], [0.0; GAUSS_POINTS]);
        for i in 0..n {
            // Tricomi's initial guess for the i-th root.
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, z);
                for k in 2..=n {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                // P_n'(z) = n (z P_n - P_{n-1}) / (z² - 1).
                dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
                let dz = p1 / dp;
                z -= dz;
                if dz.abs() < 1e-16 {
                    break;
                }
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
        (x, w)
    })
}

/// `[X_0, X_1, X_2]` and `[Y_0, Y_1, Y_2]` at `(a, b, c)`. Non-finite
/// arguments give NaN (the callers check).
pub fn moments(a: f64, b: f64, c: f64) -> ([f64; 3], [f64; 3]) {
    if !(a.is_finite() && b.is_finite() && c.is_finite()) {
        return ([f64::NAN; 3], [f64::NAN; 3]);
    }
    let (nodes, weights) = gauss_rule();
    // |dφ/dτ| = |a τ + b| <= |a| + |b| on [0, 1].
    let panels = ((a.abs() + b.abs()) / MAX_PHASE_PER_PANEL)
        .ceil()
        .clamp(1.0, 1e7) as usize;
    let h = 1.0 / panels as f64;
    let (mut xs, mut ys) = ([0.0; 3], [0.0; 3]);
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        let (mut px, mut py) = ([0.0; 3], [0.0; 3]);
        for (&z, &w) in nodes.iter().zip(weights) {
            let t = mid + 0.5 * h * z;
            let (s, co) = (0.5 * a * t * t + b * t + c).sin_cos();
            let (wc, ws) = (w * co, w * s);
            px[0] += wc;
            py[0] += ws;
            px[1] += wc * t;
            py[1] += ws * t;
            px[2] += wc * t * t;
            py[2] += ws * t * t;
        }
        for k in 0..3 {
            xs[k] += 0.5 * h * px[k];
            ys[k] += 0.5 * h * py[k];
        }
    }
    (xs, ys)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classical_fresnel_values() {
        // X_0(π, 0, 0) = C(1), Y_0(π, 0, 0) = S(1) (Abramowitz & Stegun table 7.7).
        let (x, y) = moments(std::f64::consts::PI, 0.0, 0.0);
        assert!((x[0] - 0.779_893_400_376_822_8).abs() < 1e-15, "{}", x[0]);
        assert!((y[0] - 0.438_259_147_390_354_8).abs() < 1e-15, "{}", y[0]);
        // C(3) = 0.6057207892976856, S(3) = 0.4963129989673750: X_0(9π, 0, 0) = C(3)/3.
        let (x, y) = moments(9.0 * std::f64::consts::PI, 0.0, 0.0);
        assert!(
            (3.0 * x[0] - 0.605_720_789_297_685_6).abs() < 1e-14,
            "{}",
            3.0 * x[0]
        );
        assert!(
            (3.0 * y[0] - 0.496_312_998_967_375).abs() < 1e-14,
            "{}",
            3.0 * y[0]
        );
    }

    #[test]
    fn circle_and_line_closed_forms() {
        // a = 0: X_0 = (sin(b + c) - sin c)/b, X_1 by parts; b -> 0: X_k = cos c/(k+1).
        for &(b, c) in &[(1e-9, 0.3), (0.7, -1.2), (25.0, 2.0), (-3.0, 0.0)] {
            let (x, y) = moments(0.0, b, c);
            // The closed forms cancel for tiny b: use their Taylor series there.
            let (x0, y0, x1) = if b.abs() < 1e-6 {
                let (sc, cc) = c.sin_cos();
                (
                    cc - 0.5 * b * sc,
                    sc + 0.5 * b * cc,
                    0.5 * cc - b * sc / 3.0,
                )
            } else {
                let y0 = (c.cos() - (b + c).cos()) / b;
                (((b + c).sin() - c.sin()) / b, y0, ((b + c).sin() - y0) / b)
            };
            let tol = 1e-15 * (1.0 + b.abs());
            assert!((x[0] - x0).abs() < tol && (y[0] - y0).abs() < tol, "b={b}");
            assert!((x[1] - x1).abs() < tol.max(1e-14), "b={b}");
        }
        let (x, y) = moments(0.0, 0.0, 0.4);
        for k in 0..3 {
            assert!((x[k] - 0.4f64.cos() / (k as f64 + 1.0)).abs() < 1e-15);
            assert!((y[k] - 0.4f64.sin() / (k as f64 + 1.0)).abs() < 1e-15);
        }
    }

    #[test]
    fn integration_by_parts_identities() {
        // ∫(aτ + b) cos φ = sin φ(1) - sin c and ∫τ(aτ + b) cos φ = sin φ(1) - Y_0,
        // for any (a, b, c): checks X_1, X_2 independently of the quadrature.
        for &(a, b, c) in &[(1e-7, 0.2, 0.1), (-40.0, 3.0, 1.0), (120.0, -60.0, -2.5)] {
            let (x, y) = moments(a, b, c);
            let s1 = (0.5 * a + b + c).sin();
            let scale = 1.0 + a.abs() + b.abs();
            assert!((a * x[1] + b * x[0] - (s1 - c.sin())).abs() < 1e-14 * scale);
            assert!((a * x[2] + b * x[1] - (s1 - y[0])).abs() < 1e-14 * scale);
        }
    }
}
