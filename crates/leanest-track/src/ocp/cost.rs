//! The cost as a sum of squared residuals, for Gauss-Newton.
//!
//! Running cost (docs/methods.md section 2.4), integrated over time,
//! `dt = h / s_dot` per mesh interval (rectangle rule at the interval's start):
//!
//! ```text
//! J = sum_k dt_k [ ((v - v_gps)/dw_v)^2 + (n/dw_n)^2
//!                + (u_delta/(dw_delta delta_dot_max/delta_max))^2
//!                + (u_W/(dw_W W_dot_max/W_max))^2 + w_time ]
//!   + rho h sum_k [ (|delta_n| - 1)+^2 + (|W_n| - 1)+^2 + (W_n - cap(phi))+^2
//!                 + (|ay|/ay_max - 1)+^2 + (|ax|/ax_max - 1)+^2 ]
//!   + w_T (phi_N^2 + phi_dot_N^2)
//! ```
//!
//! The control rates are normalised (1/s), so their scales are the
//! paper's dimensional maxima divided by the ranges (`delta_dot_max /
//! delta_max`, `W_dot_max / W_max`), which keeps each term dimensionless.
//! The bounds and the no-pedalling rule are exterior quadratic penalties
//! (`(z)+ = max(z, 0)`) with weight rho: a violation of `e` costs `rho h e^2`,
//! so at the optimum violations are of order `gradient / rho`, negligible at
//! the default `rho = 1e3`. `cap(phi)` is [`super::model::power_cap`].

use nalgebra::{SMatrix, SVector};

use super::model::{
    acc_lat, acc_long, drive, power_cap, s_dot_sc, Control, Road, State, ALPHA, DELTA, N, NU, NX,
    PHI, PHI_DOT, POWER, V,
};
use super::params::Params;

/// Size of a stage's variable `(x, u)`.
pub const NZ: usize = NX + NU;

/// Gauss-Newton model of one stage: `cost = sum r^2`, gradient `g = 2 J^T r`,
/// Hessian `H = 2 J^T J` in the stage's `(x, u)`.
#[derive(Debug, Clone, Copy)]
pub struct Quadratic {
    /// Sum of squared residuals.
    pub cost: f64,
    /// Gradient.
    pub g: SVector<f64, NZ>,
    /// Gauss-Newton Hessian.
    pub h: SMatrix<f64, NZ, NZ>,
    /// Which penalties are on (bit i for the i-th of the five, in the
    /// order of the module docs' formula).
    pub active: u8,
}

impl Quadratic {
    fn new() -> Self {
        Quadratic {
            cost: 0.0,
            g: SVector::zeros(),
            h: SMatrix::zeros(),
            active: 0,
        }
    }
    /// Add the residual `r` with gradient `j`, whose nonzeros are among
    /// the distinct indices `idx`: the outer product `j j^T` is taken over
    /// those only (a residual here depends on at most four of the nine
    /// stage variables, so this is 16 of 81 products; the rest are zeros).
    #[inline(always)]
    fn add(&mut self, r: f64, j: &SVector<f64, NZ>, idx: &[usize], with_model: bool) {
        self.cost += r * r;
        if with_model {
            for &a in idx {
                self.g[a] += 2.0 * r * j[a];
                let ja = 2.0 * j[a];
                for &b in idx {
                    self.h[(a, b)] += ja * j[b];
                }
            }
        }
    }
}

/// Stage cost at node k (and its Gauss-Newton model when `with_model`).
pub fn stage(
    x: &State,
    u: &Control,
    road: &Road,
    v_ref: f64,
    h: f64,
    p: &Params,
    with_model: bool,
) -> Quadratic {
    stage_sc(x, u, road, v_ref, h, p, with_model, x[ALPHA].sin_cos())
}

/// The stage cost alone (the rollouts' value), [`stage_sc`]'s `cost`
/// without its model: inlined with `with_model = false`, the gradient and
/// Hessian are never built.
#[allow(clippy::too_many_arguments)]
pub fn stage_cost_sc(
    x: &State,
    u: &Control,
    road: &Road,
    v_ref: f64,
    h: f64,
    p: &Params,
    sc: (f64, f64),
) -> f64 {
    stage_sc(x, u, road, v_ref, h, p, false, sc).cost
}

/// [`stage_sc`] with each penalty's piece given: bit i of `pieces` on
/// means the i-th penalty is the quadratic `rho h z^2` whatever the sign
/// of z, off means zero ([`Quadratic::active`] of a base point). `(z)+^2`
/// is only C1 at `z = 0`, and a finite difference of its gradient that
/// crosses the kink mixes the two pieces' Hessians; with the pieces of the
/// base point held, it is the Hessian of the piece the base point lies
/// in (which, for `z != 0`, is the exact Hessian there).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn stage_pieces_sc(
    x: &State,
    u: &Control,
    road: &Road,
    v_ref: f64,
    h: f64,
    p: &Params,
    sc: (f64, f64),
    pieces: u8,
) -> Quadratic {
    stage_impl(x, u, road, v_ref, h, p, true, sc, Some(pieces))
}

/// [`stage`] with `sc = (sin, cos)` of `x`'s heading known. Always inlined,
/// so each caller's constant `with_model` prunes the model it does not use.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn stage_sc(
    x: &State,
    u: &Control,
    road: &Road,
    v_ref: f64,
    h: f64,
    p: &Params,
    with_model: bool,
    sc: (f64, f64),
) -> Quadratic {
    stage_impl(x, u, road, v_ref, h, p, with_model, sc, None)
}

/// [`stage_sc`], with the penalties' pieces held when `pieces` is given
/// ([`stage_pieces_sc`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn stage_impl(
    x: &State,
    u: &Control,
    road: &Road,
    v_ref: f64,
    h: f64,
    p: &Params,
    with_model: bool,
    sc: (f64, f64),
    pieces: Option<u8>,
) -> Quadratic {
    let w = &p.weights;
    let mut q = Quadratic::new();
    let (sd, gs) = s_dot_sc(x, road.curvature, sc);
    // sqrt(dt) and its gradient: d sqrt(h/S) = -sqrt(h/S) dS / (2 S).
    let sq = (h / sd).sqrt();
    let mut dsq = SVector::<f64, NZ>::zeros();
    for i in [N, ALPHA, V] {
        dsq[i] = -sq * gs[i] / (2.0 * sd);
    }
    let steer_scale = w.steer_rate * p.steer_rate_max / p.steer_max;
    let power_scale = w.power_rate * p.power_rate_max / p.power_max;
    // (error, d error / dz index, d error / d that variable)
    let terms = [
        ((x[V] - v_ref) / w.speed, V, 1.0 / w.speed),
        (x[N] / w.lateral, N, 1.0 / w.lateral),
        (u[0] / steer_scale, NX, 1.0 / steer_scale),
        (u[1] / power_scale, NX + 1, 1.0 / power_scale),
    ];
    // dsq is nonzero at n, alpha and v only.
    const SQ: [usize; 3] = [N, ALPHA, V];
    for (e, i, de) in terms {
        let mut j = dsq * e;
        j[i] += sq * de;
        if SQ.contains(&i) {
            q.add(sq * e, &j, &SQ, with_model);
        } else {
            q.add(sq * e, &j, &[N, ALPHA, V, i], with_model);
        }
    }
    if w.time > 0.0 {
        let c = w.time.sqrt();
        q.add(sq * c, &(dsq * c), &SQ, with_model);
    }
    let pen = (w.penalty * h).sqrt();
    // `(z)+` of the `bit`-th penalty, or its held piece.
    let mut active = 0u8;
    let mut piece = |bit: u8, z: f64| {
        let on = match pieces {
            Some(m) => m & (1 << bit) != 0,
            None => z > 0.0,
        };
        if on {
            active |= 1 << bit;
            (z, 1.0)
        } else {
            (0.0, 0.0)
        }
    };
    // Bounds |delta_n| <= 1 and |W_n| <= 1.
    for (bit, i) in [(0, DELTA), (1, POWER)] {
        let (z, on) = piece(bit, x[i].abs() - 1.0);
        if on == 0.0 {
            continue;
        }
        let mut j = SVector::<f64, NZ>::zeros();
        j[i] = pen * on * x[i].signum();
        q.add(pen * z, &j, &[i], with_model);
    }
    // No pedalling above the roll limit: W_n <= cap(phi).
    let (cap, dcap) = power_cap(x[PHI], p);
    let (z, on) = piece(2, x[POWER] - cap);
    if on > 0.0 {
        let mut j = SVector::<f64, NZ>::zeros();
        j[POWER] = pen * on;
        j[PHI] = -pen * on * dcap;
        q.add(pen * z, &j, &[POWER, PHI], with_model);
    }
    // |ay| <= ay_max, ay = v^2 delta_n delta_max / L.
    let ay = acc_lat(x, p);
    let (z, on) = piece(3, ay.abs() / p.acc_lat_max - 1.0);
    if on > 0.0 {
        let mut j = SVector::<f64, NZ>::zeros();
        let c = pen * on * ay.signum() / p.acc_lat_max;
        j[V] = c * 2.0 * ay / x[V];
        j[DELTA] = c * x[V] * x[V] * p.steer_max / p.wheelbase;
        q.add(pen * z, &j, &[V, DELTA], with_model);
    }
    // |ax| <= ax_max.
    let ax = acc_long(x, road, p);
    let (z, on) = piece(4, ax.abs() / p.acc_long_max - 1.0);
    if on > 0.0 {
        let mut j = SVector::<f64, NZ>::zeros();
        let c = pen * on * ax.signum() / p.acc_long_max;
        let (dw, ddw) = drive(x[POWER], p);
        j[V] = c * (-dw / (p.mass * x[V] * x[V]) - 2.0 * p.drag * x[V] / p.mass);
        j[POWER] = c * ddw / (p.mass * x[V]);
        q.add(pen * z, &j, &[V, POWER], with_model);
    }
    q.active = active;
    q
}

/// Terminal cost `w_T (phi_N^2 + phi_dot_N^2)`: cost, gradient, Hessian in x.
pub fn terminal(x: &State, p: &Params) -> (f64, SVector<f64, NX>, SMatrix<f64, NX, NX>) {
    let wt = p.weights.terminal_roll;
    let mut g = SVector::<f64, NX>::zeros();
    let mut h = SMatrix::<f64, NX, NX>::zeros();
    let mut cost = 0.0;
    for i in [PHI, PHI_DOT] {
        cost += wt * x[i] * x[i];
        g[i] = 2.0 * wt * x[i];
        h[(i, i)] = 2.0 * wt;
    }
    (cost, g, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The forward difference of the stage gradient in `W_n`, with the
    /// penalties' pieces held at the base point's or not.
    fn fd_ww(w: f64, held: bool) -> (f64, f64) {
        let p = Params::default();
        let road = Road::new(0.0, 0.0);
        let mut x = State::zeros();
        x[V] = 10.0;
        x[POWER] = w;
        let u = Control::zeros();
        let sc = (0.0, 1.0);
        let base = stage_sc(&x, &u, &road, 10.0, 0.5, &p, true, sc);
        let mut xe = x;
        xe[POWER] += f64::EPSILON.sqrt() * (1.0 + w.abs());
        let de = xe[POWER] - w;
        let ge = if held {
            stage_pieces_sc(&xe, &u, &road, 10.0, 0.5, &p, sc, base.active)
        } else {
            stage_sc(&xe, &u, &road, 10.0, 0.5, &p, true, sc)
        };
        ((ge.g[POWER] - base.g[POWER]) / de, base.h[(POWER, POWER)])
    }

    /// At `W_n = 1 -+ 1e-10` the bound `W_n <= 1` and the cap (upright:
    /// `W_n <= 1`) are `1e-10` from their kink, and `W_n` enters the stage
    /// cost through them only (`|ax|` is 1.4 m/s^2, under its bound). Both
    /// penalties are linear in `W_n`, so each piece's exact Hessian is its
    /// Gauss-Newton one: `2 rho h` per penalty on, 0 off. The difference
    /// that holds the pieces is that (to rounding); the one that does not
    /// crosses the kink from the off side and picks up nearly `4 rho h`.
    #[test]
    fn held_pieces_give_one_pieces_hessian() {
        let rho_h = Params::default().weights.penalty * 0.5;
        let (off_held, off_gn) = fd_ww(1.0 - 1e-10, true);
        assert_eq!(off_gn, 0.0);
        assert!(off_held.abs() < 1e-6 * rho_h, "{off_held}");
        let (off_free, _) = fd_ww(1.0 - 1e-10, false);
        assert!(off_free > 3.9 * rho_h, "{off_free}");
        let (on_held, on_gn) = fd_ww(1.0 + 1e-10, true);
        assert!((on_gn - 4.0 * rho_h).abs() < 1e-9 * rho_h, "{on_gn}");
        assert!((on_held - on_gn).abs() < 1e-6 * rho_h, "{on_held} {on_gn}");
    }

    /// A held-on piece continues the quadratic past its kink, a held-off
    /// one is zero past it; without holding, the pieces follow the sign.
    #[test]
    fn held_pieces_continue_past_the_kink() {
        let p = Params::default();
        let road = Road::new(0.0, 0.0);
        let mut x = State::zeros();
        // Slow enough for |ay| = v^2 delta_n delta_max / L under its bound.
        x[V] = 3.0;
        x[DELTA] = 0.999;
        let u = Control::zeros();
        let sc = (0.0, 1.0);
        let free = stage_sc(&x, &u, &road, 3.0, 0.5, &p, true, sc);
        assert_eq!(free.active, 0);
        let on = stage_pieces_sc(&x, &u, &road, 3.0, 0.5, &p, sc, 1);
        let rho_h = p.weights.penalty * 0.5;
        assert!((on.cost - free.cost - rho_h * 1e-6).abs() < 1e-12 * rho_h);
        x[DELTA] = 1.001;
        let past = stage_sc(&x, &u, &road, 3.0, 0.5, &p, true, sc);
        assert_eq!(past.active & 1, 1);
        let off = stage_pieces_sc(&x, &u, &road, 3.0, 0.5, &p, sc, 0);
        assert!((past.cost - off.cost - rho_h * 1e-6).abs() < 1e-12 * rho_h);
    }
}
