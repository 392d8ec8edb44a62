//! The G1 Hermite problem (Bertolazzi & Frego 2015, section 3): the clothoid
//! from `(x0, y0, θ0)` to `(x1, y1, θ1)`.
//!
//! With `Δ = (x1 - x0, y1 - y0)`, `r = |Δ|`, `φ = atan2(Δy, Δx)`,
//! `φ0 = θ0 - φ`, `φ1 = θ1 - φ` (both wrapped to (-π, π]) and `δ = φ1 - φ0`,
//! the curve scaled to unit length and rotated by `-φ` has heading
//! `φ0 + (δ - A) τ + A τ²`, and it must end on the chord:
//!
//! ```text
//! g(A) = Y_0(2A, δ - A, φ0) = 0,       g'(A) = X_2 - X_1  (same arguments)
//! L = r / X_0(2A, δ - A, φ0),   κ0 = (δ - A)/L,   κ' = 2A/L²
//! ```
//!
//! Newton from the paper's guess `A = 3 (φ0 + φ1)` (exact for the straight
//! line and the circle, `φ1 = -φ0`, where `g(0) = 0` by symmetry, so these
//! degenerate cases converge in zero steps with no special code).

use super::curve::Clothoid;
use super::fresnel::moments;
use super::ClothoidError;
use leanest_core::kinematics::wrap_pi;

/// Newton iterations before giving up (the paper reports at most ~5 from its guess).
const MAX_NEWTON: usize = 50;

/// The clothoid joining two poses with the given headings (rad from north towards east).
pub fn g1_hermite(
    x0: f64,
    y0: f64,
    theta0: f64,
    x1: f64,
    y1: f64,
    theta1: f64,
) -> Result<Clothoid, ClothoidError> {
    let all = [x0, y0, theta0, x1, y1, theta1];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(ClothoidError::NonFinite);
    }
    let (dx, dy) = (x1 - x0, y1 - y0);
    let r = dx.hypot(dy);
    if r <= 1e-12 * (1.0 + x0.abs().max(y0.abs())) {
        return Err(ClothoidError::CoincidentPoints);
    }
    let phi = dy.atan2(dx);
    let phi0 = wrap_pi(theta0 - phi);
    let phi1 = wrap_pi(theta1 - phi);
    let delta = phi1 - phi0;
    let mut a = 3.0 * (phi0 + phi1);
    let mut converged = false;
    for _ in 0..MAX_NEWTON {
        let (x, y) = moments(2.0 * a, delta - a, phi0);
        let g = y[0];
        if g.abs() < 1e-15 {
            converged = true;
            break;
        }
        let dg = x[2] - x[1];
        let step = g / dg;
        if !step.is_finite() {
            break;
        }
        a -= step;
        if step.abs() < 1e-15 * (1.0 + a.abs()) {
            converged = true;
            break;
        }
    }
    let (x, _) = moments(2.0 * a, delta - a, phi0);
    if !converged || x[0].is_nan() || x[0] <= 0.0 {
        return Err(ClothoidError::NoConvergence { phi0, phi1 });
    }
    let length = r / x[0];
    Ok(Clothoid {
        x0,
        y0,
        theta0,
        kappa0: (delta - a) / length,
        dkappa: 2.0 * a / (length * length),
        length,
    })
}
