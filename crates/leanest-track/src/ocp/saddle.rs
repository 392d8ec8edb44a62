//! Leaving a saddle: a step along a direction of negative curvature that
//! the exact (DDP) sweep finds when a stage's `Quu` is indefinite.
//!
//! **Why an indefinite `Quu` is no minimum.** Eliminating the states
//! through the dynamics (`x_0` fixed) leaves the cost `J(u_0, ..,
//! u_{N-1})` of the controls alone; its Hessian `H` is the reduced Hessian
//! of the NLP (the Lagrangian's Hessian on the tangent space of the
//! dynamics, with the costates as multipliers). The penalties `rho h
//! (z)+^2` are part of the cost, and the controls (rates) have no bounds,
//! so no constraint is active and the second-order conditions are on `H`
//! itself: a local minimum needs `H >= 0`, and `H > 0` with a zero
//! gradient certifies a strict one. The exact sweep ([`super::riccati`],
//! mu = 0) is the block `L D L^T` factorisation of `H` from the last stage
//! back: the pivot of stage `k` is `Quu_k`, the Schur complement of the
//! later stages' block, with `P_{k+1}` the exact Hessian of the cost-to-go
//! under the later stages' Newton feedback `du_j = K_j dx_j`. By the
//! additivity of inertia (Haynsworth), `H > 0` if and only if every
//! `Quu_k > 0`. So the first stage `k` (from the end) whose `Quu_k` has an
//! eigenvalue `lambda < 0`, eigenvector `d`, gives a direction of negative
//! curvature of `J`: `du_j = 0` before `k`, `du_k = t d`, the later stages
//! on their feedback,
//!
//! ```text
//! J(t) = J + t qu_k . d + t^2 lambda / 2 + O(t^3),
//! ```
//!
//! with the sign of `d` chosen so that `qu_k . d <= 0`. At a stationary
//! point (`qu = 0`) whose `H` is indefinite, a saddle, Newton's steps with
//! a Levenberg shift are zero-length and the solve can neither leave nor
//! certify it; this step leaves it downhill.

use super::integrate::Interval;
use super::model::{Control, State};
use super::params::Params;
use super::problem::Track;
use super::riccati::{Gain, Indefinite};

/// The trajectory after a step along `Quu_k`'s negative curvature
/// (module docs), or `None` if `Quu_k` is not indefinite or no step
/// lowers `J` by a tenth of the model's decrease. `gains` holds the
/// failed sweep's gains of the stages after `k`; it is overwritten.
#[allow(clippy::too_many_arguments)]
pub(super) fn negative_curvature_step(
    track: &Track,
    ivs: &[Interval],
    xs: &[State],
    us: &[Control],
    gains: &mut [Gain],
    at: &Indefinite,
    j: f64,
    p: &Params,
) -> Option<(Vec<State>, Vec<Control>, f64)> {
    let eig = at.quu.symmetric_eigen();
    let i = eig.eigenvalues.imin();
    let lambda = eig.eigenvalues[i];
    // Not negative (or NaN): no direction of negative curvature.
    if lambda.is_nan() || lambda >= 0.0 {
        return None;
    }
    let mut d: Control = eig.eigenvectors.column(i).into_owned();
    let slope = at.qu.dot(&d);
    if slope > 0.0 {
        d = -d;
    }
    let slope = -slope.abs();
    let k = at.stage;
    for (m, g) in gains.iter_mut().enumerate() {
        if m <= k {
            g.fb = Default::default();
        }
        g.ff = if m == k { d } else { Default::default() };
    }
    // The controls are normalised rates (1/s): a unit step is a steering
    // rate of the whole range per second, more than a corner's; the line
    // search halves it until the model's decrease is met.
    let mut t = 1.0;
    while t > 1e-6 {
        let expect = -(slope * t + 0.5 * lambda * t * t);
        let bound = j - 0.1 * expect;
        if let Some(r) = super::solver::rollout(track, ivs, xs, us, gains, t, bound, p) {
            if j - r.2 >= 0.1 * expect {
                return Some(r);
            }
        }
        t *= 0.5;
    }
    None
}
