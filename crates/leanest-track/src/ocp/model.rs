//! The bike-rider model over arc length (docs/methods.md section 2.3): a
//! point mass on an inverted pendulum in curvilinear coordinates about the
//! reference path, and its Jacobians.
//!
//! State `x = (n, alpha, v, phi, phi_dot, delta_n, W_n)`, control
//! `u = (u_delta, u_W)` (normalised rates, 1/s). In time:
//!
//! ```text
//! s_dot     = v cos(alpha) / (1 - n k)
//! n_dot     = v sin(alpha)
//! alpha_dot = v delta_n delta_max / L - k s_dot
//! v_dot     = (W_n P / v - m g (Crr cos(beta) + sin(beta)) - kv v^2) / m
//! phi_ddot  = (m h / Ix) (g phi - v^2 delta_n delta_max / L)
//! delta_n_dot = u_delta,   W_n_dot = u_W
//! ```
//!
//! and over arc length `dx/ds = x_dot / s_dot`. Project signs (docs/methods.md
//! section 0): `k > 0` turns right, `n > 0` is right of the path, `alpha > 0`
//! heads right of the tangent, `phi > 0` leans right; the pendulum's
//! equilibrium `phi = ay / g` with `ay = v^2 delta / L` leans into the turn.
//! `W_n P` is the drive power [`drive`]: `power_max W_n` when pedalling,
//! `brake_power_max W_n` (shifted) past the first `brake_engage` of the
//! brake range, and a C2 blend of the two slopes in between.

use nalgebra::{SMatrix, SVector};

use super::params::Params;

/// Number of states.
pub const NX: usize = 7;
/// Number of controls.
pub const NU: usize = 2;
/// State vector.
pub type State = SVector<f64, NX>;
/// Control vector.
pub type Control = SVector<f64, NU>;
/// d(dx/ds)/dx.
pub type JacX = SMatrix<f64, NX, NX>;
/// d(dx/ds)/du.
pub type JacU = SMatrix<f64, NX, NU>;

/// Index of the lateral offset n, m.
pub const N: usize = 0;
/// Index of the relative heading alpha, rad.
pub const ALPHA: usize = 1;
/// Index of the speed v, m/s.
pub const V: usize = 2;
/// Index of the roll phi, rad.
pub const PHI: usize = 3;
/// Index of the roll rate phi_dot, rad/s.
pub const PHI_DOT: usize = 4;
/// Index of the normalised steering delta_n.
pub const DELTA: usize = 5;
/// Index of the normalised power W_n.
pub const POWER: usize = 6;

/// The road under the rider at one arc length: curvature and slope (with
/// the slope's sine and cosine, which every model evaluation needs: they
/// are computed once, in [`Road::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Road {
    /// Path curvature k, 1/m (positive turning right).
    pub curvature: f64,
    /// Road slope beta, rad (positive uphill).
    pub slope: f64,
    /// `(sin beta, cos beta)`.
    slope_sc: (f64, f64),
}

impl Road {
    /// The road of curvature `curvature` (1/m) and slope `slope` (rad).
    pub fn new(curvature: f64, slope: f64) -> Road {
        Road {
            curvature,
            slope,
            slope_sc: slope.sin_cos(),
        }
    }
}

/// The drive power `D(W_n)` (the force is `D / v`), W, and `dD/dW_n`.
///
/// Pedalling (`W_n >= 0`) is `D = a W_n` with `a = power_max`; braking
/// scales by `b = brake_power_max`. A sharp switch of slope at `W_n = 0`
/// (the paper's single scale with the brakes' larger one) puts a kink in
/// the dynamics exactly where a cornering rider coasts, and a Newton-type
/// solver (IPOPT, `bench ocp`) does not converge across it. A rider does
/// not go from the pedals' force to the brakes' full gain at once either:
/// the first part of the lever's travel brings the pads on. So the slope
/// blends over the first `e = brake_engage` of the brake range,
///
/// ```text
/// D'(W) = a + (b - a) s(z),   z = clamp(-W / e, 0, 1),  s(z) = 3 z^2 - 2 z^3
/// D(W)  = a W - (b - a) e (z^3 - z^4 / 2)        for -e <= W <= 0
///       = b W + (b - a) e / 2                    for W <= -e
/// ```
///
/// (`D = integral_0^W D'`, `integral_0^z s = z^3 - z^4 / 2`). `D'` lies
/// between `a` and `b`, so the force rises with `W_n` throughout; `D''` is
/// `-(b - a) 6 z (1 - z) / e`, zero at both ends of the band, so `D` is
/// C2. Pedalling is unchanged; full braking (`W_n = -1`) gives up
/// `(b - a) e / 2` (88 W of 10 kW at the default `e = 0.02`). `e = 0` is
/// the sharp switch.
pub fn drive(w: f64, p: &Params) -> (f64, f64) {
    let (a, b, e) = (p.power_max, p.brake_power_max, p.brake_engage);
    if w >= 0.0 {
        (a * w, a)
    } else if w <= -e {
        (b * w + 0.5 * (b - a) * e, b)
    } else {
        let z = -w / e;
        let z2 = z * z;
        (
            a * w - (b - a) * e * z2 * (z - 0.5 * z2),
            a + (b - a) * z2 * (3.0 - 2.0 * z),
        )
    }
}

/// The `W_n` whose drive power is `d` ([`drive`] is increasing, so one
/// root): explicit outside the engagement band, Newton's method inside it.
/// For `b >= a`, `D` is concave (`D'` falls from `b` to `a` as `W_n`
/// rises) and `D(W) <= a W` for `W <= 0`, so from `W = d / a` the
/// iterates rise monotonically to the root.
pub fn drive_inverse(d: f64, p: &Params) -> f64 {
    let (a, b, e) = (p.power_max, p.brake_power_max, p.brake_engage);
    if d >= 0.0 {
        return d / a;
    }
    if d <= drive(-e, p).0 {
        return (d - 0.5 * (b - a) * e) / b;
    }
    let mut w = d / a;
    for _ in 0..50 {
        let (f, df) = drive(w, p);
        let step = (f - d) / df;
        w -= step;
        if step.abs() <= 1e-15 * (1.0 + w.abs()) {
            break;
        }
    }
    w
}

/// `s_dot = v cos(alpha) / (1 - n k)` and its gradient in x.
pub fn s_dot(x: &State, k: f64) -> (f64, SVector<f64, NX>) {
    s_dot_sc(x, k, x[ALPHA].sin_cos())
}

/// [`s_dot`] with `(sin alpha, cos alpha)` already known (one `sin_cos` per
/// model evaluation: it is a large share of the solver's time).
pub fn s_dot_sc(x: &State, k: f64, (sa, ca): (f64, f64)) -> (f64, SVector<f64, NX>) {
    let (n, v) = (x[N], x[V]);
    let e = 1.0 - n * k;
    let sd = v * ca / e;
    let mut g = SVector::<f64, NX>::zeros();
    g[N] = sd * k / e;
    g[ALPHA] = -v * sa / e;
    g[V] = ca / e;
    (sd, g)
}

/// Longitudinal acceleration `v_dot` (road plane), m/s^2.
pub fn acc_long(x: &State, road: &Road, p: &Params) -> f64 {
    let v = x[V];
    let m = p.mass;
    let (sb, cb) = road.slope_sc;
    (drive(x[POWER], p).0 / v - m * p.gravity * (p.rolling_resistance * cb + sb) - p.drag * v * v)
        / m
}

/// Lateral acceleration `ay = v^2 delta_n delta_max / L`, m/s^2 (positive right).
pub fn acc_lat(x: &State, p: &Params) -> f64 {
    x[V] * x[V] * x[DELTA] * p.steer_max / p.wheelbase
}

/// Time derivatives `q = x_dot` (except `alpha_dot`'s `- k s_dot`, added
/// in [`rhs`]) and their Jacobians; `sc` is `(sin alpha, cos alpha)`.
fn time_rhs(
    x: &State,
    u: &Control,
    road: &Road,
    p: &Params,
    (sa, ca): (f64, f64),
) -> (State, JacX, JacU) {
    let (v, phi, dn) = (x[V], x[PHI], x[DELTA]);
    let cd = p.steer_max / p.wheelbase;
    let cr = p.mass * p.cog_height / p.roll_inertia;
    let (dw, ddw) = drive(x[POWER], p);
    let mut q = State::zeros();
    let mut jx = JacX::zeros();
    let mut ju = JacU::zeros();
    q[N] = v * sa;
    jx[(N, ALPHA)] = v * ca;
    jx[(N, V)] = sa;
    q[ALPHA] = v * dn * cd;
    jx[(ALPHA, V)] = dn * cd;
    jx[(ALPHA, DELTA)] = v * cd;
    q[V] = acc_long(x, road, p);
    jx[(V, V)] = -dw / (p.mass * v * v) - 2.0 * p.drag * v / p.mass;
    jx[(V, POWER)] = ddw / (p.mass * v);
    q[PHI] = x[PHI_DOT];
    jx[(PHI, PHI_DOT)] = 1.0;
    q[PHI_DOT] = cr * (p.gravity * phi - v * v * dn * cd);
    jx[(PHI_DOT, PHI)] = cr * p.gravity;
    jx[(PHI_DOT, V)] = -2.0 * cr * v * dn * cd;
    jx[(PHI_DOT, DELTA)] = -cr * v * v * cd;
    q[DELTA] = u[0];
    ju[(DELTA, 0)] = 1.0;
    q[POWER] = u[1];
    ju[(POWER, 1)] = 1.0;
    (q, jx, ju)
}

/// `dx/ds = x_dot / s_dot` (with `alpha' = alpha_dot / s_dot`, whose
/// `- k s_dot` term becomes the constant `- k`). The values of
/// [`rhs_jac`] without its Jacobians, for the rollouts.
pub fn rhs(x: &State, u: &Control, road: &Road, p: &Params) -> State {
    rhs_sc(x, u, road, p, x[ALPHA].sin_cos())
}

/// [`rhs`] with `(sin alpha, cos alpha)` of `x` already known.
#[inline]
pub fn rhs_sc(x: &State, u: &Control, road: &Road, p: &Params, (sa, ca): (f64, f64)) -> State {
    let (n, v, phi, dn) = (x[N], x[V], x[PHI], x[DELTA]);
    let k = road.curvature;
    let cd = p.steer_max / p.wheelbase;
    let cr = p.mass * p.cog_height / p.roll_inertia;
    // 1 / s_dot = (1 - n k) / (v cos(alpha)).
    let inv = (1.0 - n * k) / (v * ca);
    State::from([
        v * sa * inv,
        v * dn * cd * inv - k,
        acc_long(x, road, p) * inv,
        x[PHI_DOT] * inv,
        cr * (p.gravity * phi - v * v * dn * cd) * inv,
        u[0] * inv,
        u[1] * inv,
    ])
}

/// `dx/ds` and its Jacobians: `d(q/S)/dx = (dq/dx) / S - q (dS/dx)^T / S^2`.
pub fn rhs_jac(x: &State, u: &Control, road: &Road, p: &Params) -> (State, JacX, JacU) {
    let sc = x[ALPHA].sin_cos();
    let (q, jq, juq) = time_rhs(x, u, road, p, sc);
    let (sd, gs) = s_dot_sc(x, road.curvature, sc);
    let inv = 1.0 / sd;
    let mut f = q * inv;
    let jx = jq * inv - (q * gs.transpose()) * (inv * inv);
    let ju = juq * inv;
    f[ALPHA] -= road.curvature;
    (f, jx, ju)
}

/// Sensitivity of a point on the RK4 step to the step's start and control,
/// `dz / d(x_k, u_k)` (NX x (NX + NU)).
pub type Sens = SMatrix<f64, NX, { NX + NU }>;

/// `f = dx/ds` at `z` and the chain rule `df/d(x_k, u_k) = (df/dz) dz +
/// [0 | df/du]` for the sensitivity `dz` of `z`: the same derivative as
/// [`rhs_jac`] times `dz`, but taken through the sparsity of
/// `df/dz = Jq / S - (q / S) (grad S)^T / S`, where `Jq` (the time form's
/// Jacobian) has ten nonzeros and `grad S` three (n, alpha, v): per column
/// `t` of `dz`, `(df/dz) t = (Jq t - (q / S) (grad S . t)) / S`, about 30
/// flops against the dense product's 98.
pub fn rhs_sens(z: &State, dz: &Sens, u: &Control, road: &Road, p: &Params) -> (State, Sens) {
    rhs_sens_sc(z, dz, u, road, p, z[ALPHA].sin_cos())
}

/// [`rhs_sens`] with `(sin alpha, cos alpha)` of `z` already known.
/// Always inlined: returned by value, its 7 x 9 sensitivity was copied
/// out through `memcpy` at every one of the four calls a step makes.
#[inline(always)]
pub fn rhs_sens_sc(
    z: &State,
    dz: &Sens,
    u: &Control,
    road: &Road,
    p: &Params,
    (sa, ca): (f64, f64),
) -> (State, Sens) {
    let (n, v, phi, dn) = (z[N], z[V], z[PHI], z[DELTA]);
    let k = road.curvature;
    let cd = p.steer_max / p.wheelbase;
    let cr = p.mass * p.cog_height / p.roll_inertia;
    let (dw, ddw) = drive(z[POWER], p);
    let e = 1.0 - n * k;
    let sd = v * ca / e;
    let inv = 1.0 / sd;
    // grad S at (n, alpha, v), as in s_dot_sc.
    let (gn, ga, gv) = (sd * k / e, -v * sa / e, ca / e);
    // q / S: the time derivatives over s_dot (alpha's `- k` is added last).
    let fq = State::from([
        v * sa * inv,
        v * dn * cd * inv,
        acc_long(z, road, p) * inv,
        z[PHI_DOT] * inv,
        cr * (p.gravity * phi - v * v * dn * cd) * inv,
        u[0] * inv,
        u[1] * inv,
    ]);
    // Nonzeros of Jq (time_rhs).
    let (j_na, j_nv) = (v * ca, sa);
    let (j_av, j_ad) = (dn * cd, v * cd);
    let (j_vv, j_vw) = (
        -dw / (p.mass * v * v) - 2.0 * p.drag * v / p.mass,
        ddw / (p.mass * v),
    );
    let (j_pp, j_pv, j_pd) = (cr * p.gravity, -2.0 * cr * v * dn * cd, -cr * v * v * cd);
    let mut dk = Sens::zeros();
    for c in 0..NX + NU {
        let t = dz.column(c);
        let ws = (gn * t[N] + ga * t[ALPHA] + gv * t[V]) * inv;
        let mut col = State::from([
            (j_na * t[ALPHA] + j_nv * t[V]) * inv,
            (j_av * t[V] + j_ad * t[DELTA]) * inv,
            (j_vv * t[V] + j_vw * t[POWER]) * inv,
            t[PHI_DOT] * inv,
            (j_pp * t[PHI] + j_pv * t[V] + j_pd * t[DELTA]) * inv,
            0.0,
            0.0,
        ]);
        col -= fq * ws;
        // df/du: u_delta and u_W enter delta_n' and W_n' as u / S.
        if c == NX {
            col[DELTA] += inv;
        } else if c == NX + 1 {
            col[POWER] += inv;
        }
        dk.set_column(c, &col);
    }
    let mut f = fq;
    f[ALPHA] -= k;
    (f, dk)
}

/// `(sin, cos)` of `alpha + d` from `sc = (sin alpha, cos alpha)`, for the
/// RK4 stage points, which lie a small heading step `d` from the step's
/// start: `sin(alpha + d) = sin alpha cos d + cos alpha sin d`, `cos(alpha +
/// d) = cos alpha cos d - sin alpha sin d`, with `sin d`, `cos d` by their
/// Taylor series through `d^7`, `d^8`. For `|d| <= 0.03` rad the first
/// omitted terms, `d^9 / 9!` and `d^10 / 10!`, are below 1e-19, under the
/// rounding of the result; larger steps call `sin_cos` on `alpha_d`, the
/// stage point's heading (`alpha + d` as rounded).
pub fn rotate((s, c): (f64, f64), d: f64, alpha_d: f64) -> (f64, f64) {
    if d.abs() > 0.03 {
        return alpha_d.sin_cos();
    }
    let d2 = d * d;
    let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    let cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    (s * cd + c * sd, c * cd - s * sd)
}

/// Power cap from the no-pedalling rule: 1 below `no_pedal_roll - width`,
/// 0 above `no_pedal_roll`, a C1 smooth step `1 - (3 z^2 - 2 z^3)` between.
/// Returns the cap and its derivative in phi.
pub fn power_cap(phi: f64, p: &Params) -> (f64, f64) {
    let z = (phi.abs() - (p.no_pedal_roll - p.no_pedal_width)) / p.no_pedal_width;
    if z <= 0.0 {
        (1.0, 0.0)
    } else if z >= 1.0 {
        (0.0, 0.0)
    } else {
        let dz = phi.signum() / p.no_pedal_width;
        (1.0 - z * z * (3.0 - 2.0 * z), -6.0 * z * (1.0 - z) * dz)
    }
}

/// Whether `x` is inside the model's domain (positive speed above `min_speed`,
/// forward heading, inside the path's centre of curvature).
pub fn admissible(x: &State, k: f64, p: &Params) -> bool {
    admissible_cos(x, x[ALPHA].cos(), k, p)
}

/// [`admissible`] with `cos alpha` of `x` already known.
pub fn admissible_cos(x: &State, cos_alpha: f64, k: f64, p: &Params) -> bool {
    x.iter().all(|v| v.is_finite())
        && x[V] >= p.solver.min_speed
        && cos_alpha > 0.1
        && 1.0 - x[N] * k > 0.05
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `D` and `D'` are continuous at the band's ends, `D'` is `D`'s
    /// derivative, and the slope stays between the two scales.
    #[test]
    fn drive_is_smooth_and_increasing() {
        let p = Params::default();
        let (a, b, e) = (p.power_max, p.brake_power_max, p.brake_engage);
        for w0 in [0.0, -e] {
            let (lo, hi) = (drive(w0 - 1e-12, &p), drive(w0 + 1e-12, &p));
            // Values within the slope times the 2e-12 gap.
            assert!((lo.0 - hi.0).abs() <= b * 3e-12, "D jumps at {w0}");
            // D' within D'' (below 6 (b - a) / (4 e)) times the gap.
            assert!((lo.1 - hi.1).abs() <= 1.5 * (b - a) / e * 3e-12 + 1e-9);
        }
        assert_eq!(drive(-e, &p).0, -(a + b) * e / 2.0);
        assert_eq!(drive(-1.0, &p).0, -b + (b - a) * e / 2.0);
        // Central differences: error h^2 |D'''| / 6, |D'''| <= 6 (b - a) / e^2.
        let h = 1e-6;
        let tol = h * h * (b - a) / (e * e) + 1e-6;
        let mut w = -0.05;
        while w < 0.03 {
            let (_, d1) = drive(w, &p);
            let fd = (drive(w + h, &p).0 - drive(w - h, &p).0) / (2.0 * h);
            assert!((fd - d1).abs() <= tol, "w {w}: {fd} vs {d1}");
            assert!((a..=b).contains(&d1), "w {w}: slope {d1}");
            w += 1e-3;
        }
    }

    #[test]
    fn drive_inverse_inverts_drive() {
        let p = Params::default();
        for i in 0..=400 {
            let w = -1.0 + i as f64 * 0.005 + 1e-4;
            let back = drive_inverse(drive(w, &p).0, &p);
            assert!((back - w).abs() <= 1e-12, "{w} -> {back}");
        }
        let sharp = Params {
            brake_engage: 0.0,
            ..Params::default()
        };
        assert_eq!(drive(-0.5, &sharp).0, -0.5 * sharp.brake_power_max);
        assert_eq!(drive_inverse(-5000.0, &sharp), -0.5);
    }
}
