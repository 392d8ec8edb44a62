//! One mesh interval of the transcription: classical Runge-Kutta (RK4) over
//! arc length with the control held over the interval (direct multiple
//! shooting on the 0.5 m mesh), and its exact Jacobian by propagating the
//! variational equation through the four stages.
//!
//! ```text
//! k1 = f(x, u, r0)          k2 = f(x + h/2 k1, u, rm)
//! k3 = f(x + h/2 k2, u, rm) k4 = f(x + h k3, u, r1)
//! x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! `r0`, `rm`, `r1` are the road at the interval's start, middle and end.

use super::model::{
    rhs_sc, rhs_sens_sc as stage, rotate, Control, JacU, JacX, Road, Sens, State, ALPHA, NX,
};
use super::params::Params;

/// The road at one interval's start, middle and end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Start of the interval.
    pub start: Road,
    /// Middle of the interval.
    pub mid: Road,
    /// End of the interval.
    pub end: Road,
    /// Length h, m.
    pub h: f64,
}

/// `x+` after one interval.
pub fn step(x: &State, u: &Control, iv: &Interval, p: &Params) -> State {
    step_sc(x, u, iv, p, x[ALPHA].sin_cos())
}

/// [`step`] with `sc = (sin, cos)` of `x`'s heading known; the stage
/// points' are rotated from it ([`rotate`]), one `sin_cos` per step instead
/// of four.
#[inline]
pub fn step_sc(x: &State, u: &Control, iv: &Interval, p: &Params, sc: (f64, f64)) -> State {
    let h = iv.h;
    let k1 = rhs_sc(x, u, &iv.start, p, sc);
    let z2 = x + k1 * (0.5 * h);
    let k2 = rhs_sc(
        &z2,
        u,
        &iv.mid,
        p,
        rotate(sc, k1[ALPHA] * (0.5 * h), z2[ALPHA]),
    );
    let z3 = x + k2 * (0.5 * h);
    let k3 = rhs_sc(
        &z3,
        u,
        &iv.mid,
        p,
        rotate(sc, k2[ALPHA] * (0.5 * h), z3[ALPHA]),
    );
    let z4 = x + k3 * h;
    let k4 = rhs_sc(&z4, u, &iv.end, p, rotate(sc, k3[ALPHA] * h, z4[ALPHA]));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// `x+` and its Jacobians `A = dx+/dx`, `B = dx+/du`.
pub fn step_jac(x: &State, u: &Control, iv: &Interval, p: &Params) -> (State, JacX, JacU) {
    step_jac_sc(x, u, iv, p, x[ALPHA].sin_cos())
}

/// [`step_jac`] with `sc = (sin, cos)` of `x`'s heading known (as in
/// [`step_sc`]).
#[inline]
pub fn step_jac_sc(
    x: &State,
    u: &Control,
    iv: &Interval,
    p: &Params,
    sc: (f64, f64),
) -> (State, JacX, JacU) {
    let h = iv.h;
    let mut d0 = Sens::zeros();
    for i in 0..NX {
        d0[(i, i)] = 1.0;
    }
    let (k1, d1) = stage(x, &d0, u, &iv.start, p, sc);
    let z2 = x + k1 * (0.5 * h);
    let sc2 = rotate(sc, k1[ALPHA] * (0.5 * h), z2[ALPHA]);
    let (k2, d2) = stage(&z2, &(d0 + d1 * (0.5 * h)), u, &iv.mid, p, sc2);
    let z3 = x + k2 * (0.5 * h);
    let sc3 = rotate(sc, k2[ALPHA] * (0.5 * h), z3[ALPHA]);
    let (k3, d3) = stage(&z3, &(d0 + d2 * (0.5 * h)), u, &iv.mid, p, sc3);
    let z4 = x + k3 * h;
    let sc4 = rotate(sc, k3[ALPHA] * h, z4[ALPHA]);
    let (k4, d4) = stage(&z4, &(d0 + d3 * h), u, &iv.end, p, sc4);
    let next = x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    let d = d0 + (d1 + d2 * 2.0 + d3 * 2.0 + d4) * (h / 6.0);
    // Copied entry by entry: `into_owned` of the column views went through
    // nalgebra's generic iterators (4 % of a solve).
    let a = JacX::from_fn(|i, j| d[(i, j)]);
    let b = JacU::from_fn(|i, j| d[(i, NX + j)]);
    (next, a, b)
}
