//! Warping functions: from the balance angle `phi_tilde = atan(v*wz/g)` to
//! the LF roll.
//!
//! * **Ideal**: `wz = cos(phi)*Omega` and `tan(phi) = v*Omega/g` give
//!   `sin(phi) = v*wz/g = tan(phi_tilde)`, so `W(x) = asin(tan(x))`, with
//!   `|tan x|` clamped at 1 (flagged as saturated).
//! * **Polynomial**: an odd polynomial `W(x) = c1*x + c3*x^3 + ... + c9*x^9`
//!   fitted by least squares to steady-state runs with a reference roll (as
//!   the paper does): it also absorbs sensor misalignment and tyre effects.
//!   Outside the fitted range of `|x|` it is not trusted: the value at the
//!   range edge is held and flagged.
//! * **Tyre**: the exact inverse of the toroidal-tyre relation
//!   ([`TyreGeometry`]).
//!
//! Every variant also returns the sensitivity `|dphi/dm|` with
//! `m = v*wz/g = tan(x)`, which the blended estimator uses as the speed
//! method's noise gain: `dphi/dm = W'(x) * cos^2(x)`.
//!
//! The estimators hold `m`, not `x`, so [`WarpingFunction::apply_measurement`]
//! takes `m` and skips the transcendental chains with algebraic identities:
//! ideal `asin(tan(atan(m))) = asin(m)` with `dphi/dm = 1/sqrt(1 - m^2)`;
//! polynomial `cos^2(atan(m)) = 1/(1 + m^2)` (only `atan` remains); tyre
//! inverts `m` itself.

use super::error::RollError;
use super::tyre::TyreGeometry;
use crate::math::{asin, atan, cos, sqrt, tan};

/// Most odd terms a polynomial warping may have (`x, x^3, ..., x^9`).
pub const MAX_TERMS: usize = 5;

/// An odd polynomial `sum_i c[i] * x^(2i+1)`, valid for `|x| <= x_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OddPolynomial {
    /// Coefficients of `x, x^3, x^5, ...`; unused trailing terms are zero.
    pub coefficients: [f64; MAX_TERMS],
    /// Largest `|x|` seen in the fit, rad: the range where `W` is trusted.
    pub x_max: f64,
}

impl OddPolynomial {
    /// `(W(x), W'(x))` by Horner's rule in `x^2`.
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let x2 = x * x;
        let (mut p, mut dp) = (0.0, 0.0);
        for i in (0..MAX_TERMS).rev() {
            p = p * x2 + self.coefficients[i];
            dp = dp * x2 + (2 * i + 1) as f64 * self.coefficients[i];
        }
        (p * x, dp)
    }
}

/// Map from `phi_tilde` to LF roll (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WarpingFunction {
    /// `asin(tan(x))`.
    Ideal,
    /// A fitted odd polynomial.
    Polynomial(OddPolynomial),
    /// The toroidal-tyre inverse on a flat road.
    Tyre(TyreGeometry),
}

/// One evaluation of a warping function.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Warped {
    /// LF roll, rad.
    pub roll: f64,
    /// `|dphi/dm|`, rad per unit of `v*wz/g`; infinite when saturated.
    pub sensitivity: f64,
    /// The input was outside what the function can represent: `roll` is the
    /// clamped edge value.
    pub saturated: bool,
}

impl WarpingFunction {
    /// Evaluate at `x = phi_tilde` (rad). `guess` is the previous roll (only
    /// the tyre inverse uses it, to warm-start Newton).
    pub fn apply(&self, x: f64, guess: f64) -> Warped {
        if !x.is_finite() {
            return Warped::default();
        }
        match self {
            WarpingFunction::Polynomial(p) => {
                let clamped = x.clamp(-p.x_max, p.x_max);
                let (w, dw) = p.eval(clamped);
                let c = cos(clamped);
                let outside = x.abs() > p.x_max;
                Warped {
                    roll: w,
                    sensitivity: if dw > 0.0 && !outside {
                        dw * c * c
                    } else {
                        f64::INFINITY
                    },
                    saturated: outside || dw <= 0.0,
                }
            }
            // The ideal and tyre warpings are functions of `m = tan(x)`: one
            // implementation, in `apply_measurement`.
            WarpingFunction::Ideal | WarpingFunction::Tyre(_) => {
                self.apply_measurement(tan(x), guess)
            }
        }
    }
}

impl WarpingFunction {
    /// The amplification `A = S_m/sqrt(1 - m^2)` of a lean lead in this
    /// warping's LF roll, for its sensitivity `S_m` at the measurement `m`
    /// (derivation in [`super::lead`]); 0 where it is undefined (saturated,
    /// `|m| >= 1`). For the ideal warping `S_m = 1/sqrt(1 - m^2)` already,
    /// so `A = S_m^2` without a second square root and division.
    #[inline]
    pub fn lead_amplification(&self, sensitivity: f64, m: f64) -> f64 {
        match self {
            WarpingFunction::Ideal if sensitivity.is_finite() => sensitivity * sensitivity,
            WarpingFunction::Ideal => 0.0,
            _ => super::lead::LeadEstimator::amplification(sensitivity, m),
        }
    }
}

impl WarpingFunction {
    /// Evaluate at the measurement `m = v*wz/g = tan(phi_tilde)` (see module
    /// docs); equal to `apply(atan(m), guess)` up to rounding.
    pub fn apply_measurement(&self, m: f64, guess: f64) -> Warped {
        if !m.is_finite() {
            return Warped::default();
        }
        match self {
            WarpingFunction::Ideal => {
                if m.abs() >= 1.0 {
                    return Warped {
                        roll: core::f64::consts::FRAC_PI_2.copysign(m),
                        sensitivity: f64::INFINITY,
                        saturated: true,
                    };
                }
                Warped {
                    roll: asin(m),
                    sensitivity: 1.0 / sqrt(1.0 - m * m),
                    saturated: false,
                }
            }
            WarpingFunction::Polynomial(p) => {
                let x = atan(m);
                let outside = x.abs() > p.x_max;
                let (w, dw) = p.eval(x.clamp(-p.x_max, p.x_max));
                Warped {
                    roll: w,
                    // cos^2 at the clamped point only matters when inside,
                    // where clamped = x: cos^2(atan m) = 1/(1 + m^2).
                    sensitivity: if dw > 0.0 && !outside {
                        dw / (1.0 + m * m)
                    } else {
                        f64::INFINITY
                    },
                    saturated: outside || dw <= 0.0,
                }
            }
            WarpingFunction::Tyre(t) => {
                let l = t.invert(m, guess);
                Warped {
                    roll: l.roll,
                    sensitivity: l.sensitivity,
                    saturated: l.saturated,
                }
            }
        }
    }
}

/// A least-squares odd-polynomial fit and its residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolynomialFit {
    /// The fitted warping.
    pub polynomial: OddPolynomial,
    /// Root-mean-square residual `sqrt(mean((W(x_i) - y_i)^2))`, rad.
    pub rms: f64,
    /// Largest absolute residual, rad.
    pub max_abs: f64,
    /// Points used (non-finite pairs are skipped).
    pub points: usize,
}

/// Fit `W(x) = sum_{i<n} c_i x^(2i+1)` to pairs `(x_j, y_j)` (`x` = balance
/// angle `atan(v*wz/g)`, `y` = reference roll) by least squares.
///
/// Normal equations `A c = b`, `A_il = sum_j u_j^(2i+1) u_j^(2l+1)`,
/// `b_i = sum_j u_j^(2i+1) y_j`, in the scaled variable `u = x/x_max` (keeps
/// `A` well conditioned up to `x^9`), solved by Gaussian elimination with
/// partial pivoting on the `n x n` system; then `c_i = d_i / x_max^(2i+1)`.
pub fn fit_odd_polynomial(x: &[f64], y: &[f64], n: usize) -> Result<PolynomialFit, RollError> {
    if x.len() != y.len() {
        return Err(RollError::LengthMismatch {
            x: x.len(),
            y: y.len(),
        });
    }
    if n == 0 || n > MAX_TERMS {
        return Err(RollError::BadParameter {
            name: "terms",
            value: n as f64,
            expected: "1 to 5 odd terms",
        });
    }
    let ok = |j: usize| x[j].is_finite() && y[j].is_finite();
    let points = (0..x.len()).filter(|&j| ok(j)).count();
    if points < n {
        return Err(RollError::TooFewPoints {
            got: points,
            need: n,
        });
    }
    let x_max = (0..x.len())
        .filter(|&j| ok(j))
        .fold(0.0f64, |m, j| m.max(x[j].abs()));
    if x_max <= 0.0 {
        return Err(RollError::Singular);
    }
    let mut a = [[0.0f64; MAX_TERMS + 1]; MAX_TERMS];
    for j in (0..x.len()).filter(|&j| ok(j)) {
        let u = x[j] / x_max;
        let mut pw = [0.0; MAX_TERMS];
        let mut p = u;
        for v in pw.iter_mut().take(n) {
            *v = p;
            p *= u * u;
        }
        for i in 0..n {
            for l in 0..n {
                a[i][l] += pw[i] * pw[l];
            }
            a[i][n] += pw[i] * y[j];
        }
    }
    let d = solve(&mut a, n)?;
    let mut coefficients = [0.0; MAX_TERMS];
    let mut scale = x_max;
    for i in 0..n {
        coefficients[i] = d[i] / scale;
        scale *= x_max * x_max;
    }
    let polynomial = OddPolynomial {
        coefficients,
        x_max,
    };
    let (mut ss, mut max_abs) = (0.0, 0.0f64);
    for j in (0..x.len()).filter(|&j| ok(j)) {
        let r = polynomial.eval(x[j]).0 - y[j];
        ss += r * r;
        max_abs = max_abs.max(r.abs());
    }
    Ok(PolynomialFit {
        polynomial,
        rms: sqrt(ss / points as f64),
        max_abs,
        points,
    })
}

// Index loops mirror the elimination's equations.
#[allow(clippy::needless_range_loop)]
/// Gaussian elimination with partial pivoting on the augmented `n x (n+1)`
/// matrix. A pivot below `1e-12` of the largest diagonal means singular.
fn solve(
    a: &mut [[f64; MAX_TERMS + 1]; MAX_TERMS],
    n: usize,
) -> Result<[f64; MAX_TERMS], RollError> {
    let scale = (0..n).fold(0.0f64, |m, i| m.max(a[i][i].abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(RollError::Singular);
    }
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, piv);
        if a[col][col].abs() < 1e-12 * scale {
            return Err(RollError::Singular);
        }
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            for c in col..=n {
                a[r][c] -= f * a[col][c];
            }
        }
    }
    let mut out = [0.0; MAX_TERMS];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|c| a[r][c] * out[c]).sum();
        out[r] = (a[r][n] - s) / a[r][r];
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sin;

    #[test]
    fn measurement_form_matches_the_angle_form() {
        let t = TyreGeometry::new(0.09, 0.6).unwrap();
        let xs: [f64; 11] = core::array::from_fn(|j| -0.62 + 0.12 * j as f64);
        let ys: [f64; 11] = core::array::from_fn(|j| asin(tan(xs[j])));
        let p = fit_odd_polynomial(&xs, &ys, 4).unwrap().polynomial;
        let ws = [
            WarpingFunction::Ideal,
            WarpingFunction::Polynomial(p),
            WarpingFunction::Tyre(t),
        ];
        for w in ws {
            for k in 0..=200 {
                let m = -1.1 + 0.011 * k as f64;
                let (a, b) = (w.apply(atan(m), 0.3), w.apply_measurement(m, 0.3));
                assert_eq!(a.saturated, b.saturated, "{w:?} m={m}");
                // tan(atan(m)) = m to 1 ulp; asin' = 1/cos is at most 1e8
                // ulp-amplification only within 1e-8 of |m| = 1.
                assert!((a.roll - b.roll).abs() < 1e-12, "{w:?} m={m}");
                if a.sensitivity.is_finite() {
                    let rel = (a.sensitivity - b.sensitivity).abs() / a.sensitivity;
                    assert!(rel < 1e-12, "{w:?} m={m}");
                } else {
                    assert!(b.sensitivity.is_infinite());
                }
            }
        }
        assert_eq!(
            WarpingFunction::Ideal.apply_measurement(f64::NAN, 0.0),
            Warped::default()
        );
    }

    #[test]
    fn ideal_is_exact_on_the_balance() {
        for &phi in &[-1.2, -0.4, 0.0, 0.3, 1.0] {
            let w = WarpingFunction::Ideal.apply(atan(sin(phi)), 0.0);
            assert!((w.roll - phi).abs() < 1e-14 && !w.saturated);
        }
        let w = WarpingFunction::Ideal.apply(0.9, 0.0);
        assert!(w.saturated && w.roll == core::f64::consts::FRAC_PI_2);
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn fit_recovers_an_exact_odd_polynomial() {
        let c = [1.1, -0.2, 0.05];
        let xs: [f64; 12] = core::array::from_fn(|j| -0.8 + 0.15 * j as f64);
        let ys: [f64; 12] = core::array::from_fn(|j| {
            let x = xs[j];
            c[0] * x + c[1] * x * x * x + c[2] * x.powi(5)
        });
        let f = fit_odd_polynomial(&xs, &ys, 3).unwrap();
        for i in 0..3 {
            assert!((f.polynomial.coefficients[i] - c[i]).abs() < 1e-9);
        }
        assert!(f.rms < 1e-12 && f.points == 12);
    }

    #[test]
    fn five_term_fit_approximates_the_ideal_warping() {
        // asin(tan x) on |x| <= 0.6 (leans to ~43 degrees); a degree-9 odd
        // fit: residual well under 0.1 degree.
        let xs: [f64; 41] = core::array::from_fn(|j| -0.6 + 0.03 * j as f64);
        let ys: [f64; 41] = core::array::from_fn(|j| asin(tan(xs[j])));
        let f = fit_odd_polynomial(&xs, &ys, 5).unwrap();
        assert!(f.rms < 1e-3, "rms {}", f.rms);
        let w = WarpingFunction::Polynomial(f.polynomial);
        let inside = w.apply(0.5, 0.0);
        assert!((inside.roll - asin(tan(0.5))).abs() < 2e-3 && !inside.saturated);
        let outside = w.apply(0.7, 0.0);
        assert!(outside.saturated && (outside.roll - f.polynomial.eval(0.6).0).abs() < 1e-15);
    }

    #[test]
    fn fit_errors_are_typed() {
        assert!(matches!(
            fit_odd_polynomial(&[0.1], &[0.1, 0.2], 1),
            Err(RollError::LengthMismatch { .. })
        ));
        assert!(matches!(
            fit_odd_polynomial(&[0.0, 0.0], &[0.0, 0.0], 1),
            Err(RollError::Singular)
        ));
        assert!(matches!(
            fit_odd_polynomial(&[0.1, f64::NAN], &[0.1, 0.2], 2),
            Err(RollError::TooFewPoints { got: 1, need: 2 })
        ));
        // Two distinct |x| cannot fix three coefficients.
        assert!(fit_odd_polynomial(&[0.1, -0.1, 0.2], &[0.1, -0.1, 0.2], 3).is_err());
    }

    #[test]
    fn ideal_lead_amplification_is_the_general_formula() {
        // S_m^2 against S_m/sqrt(1 - m^2): equal up to a few ulps.
        for m in [0.0, 0.1, -0.4, 0.8, 0.99] {
            let w = WarpingFunction::Ideal.apply_measurement(m, 0.0);
            let got = WarpingFunction::Ideal.lead_amplification(w.sensitivity, m);
            let want = crate::roll::LeadEstimator::amplification(w.sensitivity, m);
            assert!((got - want).abs() <= 8.0 * f64::EPSILON * want, "{m}");
        }
        let sat = WarpingFunction::Ideal.apply_measurement(1.5, 0.0);
        assert_eq!(
            WarpingFunction::Ideal.lead_amplification(sat.sensitivity, 1.5),
            0.0
        );
    }
}
