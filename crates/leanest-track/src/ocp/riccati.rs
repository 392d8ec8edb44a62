//! The Gauss-Newton step of the whole ride by a backward Riccati recursion.
//!
//! Linearising the dynamics `x_{k+1} = F(x_k, u_k)` (RK4, [`super::integrate`])
//! about the current trajectory and taking each stage's Gauss-Newton model
//! gives an equality-constrained quadratic programme whose KKT matrix is
//! block tridiagonal (blocks of the 9 stage variables and the 7 costates).
//! Eliminating it from the end backwards is the discrete Riccati recursion,
//! linear in the number of nodes:
//!
//! ```text
//! P_N = H_T,  p_N = g_T
//! Qxx = Hxx + A^T P A    Quu = Huu + B^T P B + mu I    Qux = Hux + B^T P A
//! qx  = gx + A^T p       qu  = gu + B^T p
//! K = -Quu^-1 Qux        k = -Quu^-1 qu
//! P = Qxx + K^T Quu K + K^T Qux + Qux^T K     (Quu without mu)
//! p = qx + K^T Quu k + K^T qu + Qux^T k
//! ```
//!
//! (the last two equal `Qxx + Qux^T K`, `qx + Qux^T k` when mu = 0; the
//! long form stays the exact cost-to-go of the regularised gains).
//!
//! The step is then rolled out through the nonlinear dynamics with the
//! feedback `du = alpha k + K dx` (see [`super::solver`]), which keeps every
//! iterate dynamically exact and stabilises the unstable roll mode in the
//! forward pass.
//!
//! **Newton (DDP).** With [`Hessian::Exact`] each stage's `H` is the exact
//! Hessian of `l_k(z) + p_{k+1}^T F_k(z)` in `z = (x_k, u_k)`, with
//! `p_{k+1}` the gradient of the next stage's quadratic cost-to-go (the
//! recursion's own `p`): the second-order step of differential dynamic
//! programming, which converges quadratically where Gauss-Newton, which
//! drops the residuals' and the dynamics' curvature (`sum r grad^2 r`,
//! `p^T grad^2 F`), converges linearly. (The plain costate `lambda_k = gx_k
//! + A_k^T lambda_{k+1}`, the single-shooting multiplier, is no use here:
//! propagated backwards through the unstable roll mode it grows
//! exponentially, to 1e24 over the 300 m corner; `p` is the closed loop's,
//! bounded by the feedback.) `H` is the forward difference of the exact
//! gradient `G(z) = g_k(z) + [A_k B_k]^T(z) p_{k+1}` (both of which the
//! stage already computes), step `sqrt(eps_mach) (1 + |z_i|)`,
//! symmetrised: its error, of order `1e-8` relative, slows the quadratic
//! convergence only below that level. The penalties `rho h (z)+^2` are
//! only C1 at `z = 0`, and a solution holds some of them within `1e-6`
//! of it (the rider's power on the no-pedalling cap): a difference step
//! that crosses the kink mixes the two pieces' Hessians, which gave
//! negative pivots where both pieces are positive definite. So the
//! perturbed gradients keep the base point's pieces
//! ([`super::cost::stage_pieces_sc`]): `H` is the Hessian of the piece the
//! point lies in, the exact one while no `z` is exactly 0. It costs nine more Jacobian
//! evaluations a stage, so the solver takes these steps only to finish
//! ([`super::solver`]).
//!
//! Either way `qu = gu + B^T p_{k+1}` is the gradient of the model's cost
//! in `u_k` with the later stages on their feedback laws: its largest
//! entry is the reported stationarity residual (zero at a stationary
//! point, where every feed-forward step is).

use std::ops::AddAssign;

use nalgebra::{SMatrix, SVector};

use super::cost::{stage_pieces_sc, stage_sc, terminal, Quadratic, NZ};
use super::integrate::{step_jac_sc, Interval};
use super::model::{Control, JacU, JacX, State, ALPHA, NU, NX};
use super::params::Params;
use super::problem::Track;
use super::solver::speed_ref;

/// Feedback law of one stage: `du = alpha * ff + fb * dx`.
#[derive(Debug, Clone, Copy)]
pub struct Gain {
    /// Feed-forward step k.
    pub ff: SVector<f64, NU>,
    /// Feedback K.
    pub fb: SMatrix<f64, NU, NX>,
}

/// What one backward sweep found.
#[derive(Debug, Clone, Copy)]
pub struct Sweep {
    /// Linear term of the predicted change `d1 alpha + d2 alpha^2 / 2`.
    pub d1: f64,
    /// Quadratic term of the predicted change.
    pub d2: f64,
    /// Largest |dJ/du_k| over the ride.
    pub gradient: f64,
}

/// The stage Hessians a sweep uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hessian {
    /// The Gauss-Newton `2 J^T J` of the stage residuals (dynamics'
    /// curvature dropped).
    GaussNewton,
    /// The exact Hessian of `l_k + p_{k+1}^T F_k` (module docs, DDP).
    Exact,
}

/// Why a sweep failed: the stage whose `Quu` (with the damping) was not
/// positive definite, or whose cost-to-go was not finite.
#[derive(Debug, Clone, Copy)]
pub struct Indefinite {
    /// The stage k.
    pub stage: usize,
    /// Its `Quu` without the damping mu.
    pub quu: SMatrix<f64, NU, NU>,
    /// Its gradient `qu`.
    pub qu: SVector<f64, NU>,
}

/// Cholesky factor `L L^T` of a symmetric 2 x 2 matrix (the controls'
/// `Quu`), written out: nalgebra's general factorisation and triangular
/// solves cost more than the whole 2 x 2 arithmetic.
struct Chol2 {
    l11: f64,
    l21: f64,
    l22: f64,
}

// The sweep's control block is 2 x 2 (steering rate and power rate).
const _: () = assert!(NU == 2);

impl Chol2 {
    /// `None` unless the matrix is positive definite (both pivots > 0).
    fn new(m: &SMatrix<f64, NU, NU>) -> Option<Chol2> {
        let d1 = m[(0, 0)];
        // A NaN pivot fails too.
        if d1.is_nan() || d1 <= 0.0 {
            return None;
        }
        let l11 = d1.sqrt();
        let l21 = m[(1, 0)] / l11;
        let d2 = m[(1, 1)] - l21 * l21;
        if d2.is_nan() || d2 <= 0.0 {
            return None;
        }
        Some(Chol2 {
            l11,
            l21,
            l22: d2.sqrt(),
        })
    }

    /// `M^{-1} b` column by column: `L y = b`, then `L^T x = y`.
    fn solve<const C: usize>(&self, b: &SMatrix<f64, NU, C>) -> SMatrix<f64, NU, C> {
        let mut x = *b;
        for c in 0..C {
            let y1 = b[(0, c)] / self.l11;
            let y2 = (b[(1, c)] - self.l21 * y1) / self.l22;
            let x2 = y2 / self.l22;
            x[(0, c)] = (y1 - self.l21 * x2) / self.l11;
            x[(1, c)] = x2;
        }
        x
    }
}

/// `g + [A B]^T lambda`: a stage gradient `g` in `z = (x, u)` with the
/// costate term of `lambda^T F_k` added.
#[inline]
fn with_costate(
    g: &SVector<f64, NZ>,
    a: &JacX,
    b: &JacU,
    lambda: &SVector<f64, NX>,
) -> SVector<f64, NZ> {
    let mut g = *g;
    g.fixed_rows_mut::<NX>(0).add_assign(a.transpose() * lambda);
    g.fixed_rows_mut::<NU>(NX)
        .add_assign(b.transpose() * lambda);
    g
}

/// One stage's linearisation about `(x, u)`: the cost's Gauss-Newton
/// model ([`stage_sc`]) and the dynamics' Jacobians `A = dx+/dx`, `B =
/// dx+/du` ([`step_jac_sc`]).
#[inline]
fn linearise(
    x: &State,
    u: &Control,
    iv: &Interval,
    v_ref: f64,
    p: &Params,
) -> (Quadratic, JacX, JacU) {
    let sc = x[ALPHA].sin_cos();
    let (_, a, b) = step_jac_sc(x, u, iv, p, sc);
    let q = stage_sc(x, u, &iv.start, v_ref, iv.h, p, true, sc);
    (q, a, b)
}

/// The exact gradient `G(z) = g_k(z) + [A_k B_k]^T(z) lambda` of `l_k +
/// lambda^T F_k` at `z = (x, u)`, with the penalties on the pieces
/// `pieces` of the base point ([`stage_pieces_sc`]), so that a difference
/// of two gradients is the Hessian of one smooth piece.
fn lagrangian_gradient(
    x: &State,
    u: &Control,
    iv: &Interval,
    v_ref: f64,
    lambda: &SVector<f64, NX>,
    p: &Params,
    pieces: u8,
) -> SVector<f64, NZ> {
    let sc = x[ALPHA].sin_cos();
    let (_, a, b) = step_jac_sc(x, u, iv, p, sc);
    let q = stage_pieces_sc(x, u, &iv.start, v_ref, iv.h, p, sc, pieces);
    with_costate(&q.g, &a, &b, lambda)
}

/// `m + h[r0.., c0..]`, the block of `h` at `(r0, c0)` of `m`'s shape
/// added to `m` entry by entry.
#[inline(always)]
fn plus_block<const R: usize, const C: usize, const HR: usize, const HC: usize>(
    mut m: SMatrix<f64, R, C>,
    h: &SMatrix<f64, HR, HC>,
    r0: usize,
    c0: usize,
) -> SMatrix<f64, R, C> {
    for j in 0..C {
        for i in 0..R {
            m[(i, j)] += h[(r0 + i, c0 + j)];
        }
    }
    m
}

/// Backward sweep about `(xs, us)` on `track`, whose intervals are `ivs`,
/// with the stage Hessians `hessian`, writing the gains into `gains`.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    track: &Track,
    ivs: &[Interval],
    xs: &[State],
    us: &[Control],
    p: &Params,
    mu: f64,
    hessian: Hessian,
    gains: &mut [Gain],
) -> Result<Sweep, Indefinite> {
    let nk = us.len();
    let (_, gt, ht) = terminal(&xs[nk], p);
    let mut pm = ht;
    let mut pv = gt;
    let (mut d1, mut d2, mut gradient) = (0.0, 0.0, 0.0f64);
    for k in (0..nk).rev() {
        let iv = &ivs[k];
        // The reference speed of the exact cost the rollouts evaluate.
        let v_ref = speed_ref(track, k, p);
        let (mut q, a, b) = linearise(&xs[k], &us[k], iv, v_ref, p);
        if hessian == Hessian::Exact {
            // The base gradient G(z) of the difference (Gauss-Newton
            // sweeps use `q.g` alone, without the costate term).
            let g0 = with_costate(&q.g, &a, &b, &pv);
            let mut hz = SMatrix::<f64, NZ, NZ>::zeros();
            for i in 0..NZ {
                let (mut xe, mut ue) = (xs[k], us[k]);
                let zi = if i < NX { &mut xe[i] } else { &mut ue[i - NX] };
                let z0 = *zi;
                *zi += f64::EPSILON.sqrt() * (1.0 + z0.abs());
                // The step as represented, (z + e) - z.
                let de = *zi - z0;
                let ge = lagrangian_gradient(&xe, &ue, iv, v_ref, &pv, p, q.active);
                hz.set_column(i, &((ge - g0) / de));
            }
            q.h = (hz + hz.transpose()) * 0.5;
        }
        let pa = pm * a;
        let pb = pm * b;
        // Q = H-block + product, added in place: a sum of nalgebra's
        // strided views went through its generic iterators (11 % of a
        // solve), and addition is exact in either order.
        let qxx = plus_block(a.transpose() * pa, &q.h, 0, 0);
        let qux = plus_block(b.transpose() * pa, &q.h, NX, 0);
        let quu0 = plus_block(b.transpose() * pb, &q.h, NX, NX);
        let mut quu = quu0;
        for i in 0..NU {
            quu[(i, i)] += mu;
        }
        let qx = plus_block(a.transpose() * pv, &q.g, 0, 0);
        let qu = plus_block(b.transpose() * pv, &q.g, NX, 0);
        gradient = gradient.max(qu.amax());
        let chol = Chol2::new(&quu).ok_or(Indefinite {
            stage: k,
            quu: quu0,
            qu,
        })?;
        let ff = -chol.solve(&qu);
        let fb = -chol.solve(&qux);
        let quu_ff = quu0 * ff;
        d1 += ff.dot(&qu);
        d2 += ff.dot(&quu_ff);
        // Valid for any gains (also with mu > 0): P = Qxx + K^T Quu K +
        // K^T Qux + Qux^T K = Qxx + K^T (Quu K + Qux) + Qux^T K, and
        // p = qx + K^T (Quu k + qu) + Qux^T k.
        let mut pn = qxx + fb.transpose() * (quu0 * fb + qux) + qux.transpose() * fb;
        pn = (pn + pn.transpose()) * 0.5;
        pv = qx + fb.transpose() * (quu_ff + qu) + qux.transpose() * ff;
        pm = pn;
        if !pm.as_slice().iter().all(|v| v.is_finite()) {
            return Err(Indefinite {
                stage: k,
                quu: quu0,
                qu,
            });
        }
        gains[k] = Gain { ff, fb };
    }
    Ok(Sweep { d1, d2, gradient })
}
