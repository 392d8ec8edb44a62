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

use super::model::{rhs, rhs_sens as stage, Control, JacU, JacX, Road, Sens, State, NU, NX};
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
    let h = iv.h;
    let k1 = rhs(x, u, &iv.start, p);
    let k2 = rhs(&(x + k1 * (0.5 * h)), u, &iv.mid, p);
    let k3 = rhs(&(x + k2 * (0.5 * h)), u, &iv.mid, p);
    let k4 = rhs(&(x + k3 * h), u, &iv.end, p);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// `x+` and its Jacobians `A = dx+/dx`, `B = dx+/du`.
pub fn step_jac(x: &State, u: &Control, iv: &Interval, p: &Params) -> (State, JacX, JacU) {
    let h = iv.h;
    let mut d0 = Sens::zeros();
    for i in 0..NX {
        d0[(i, i)] = 1.0;
    }
    let (k1, d1) = stage(x, &d0, u, &iv.start, p);
    let (k2, d2) = stage(&(x + k1 * (0.5 * h)), &(d0 + d1 * (0.5 * h)), u, &iv.mid, p);
    let (k3, d3) = stage(&(x + k2 * (0.5 * h)), &(d0 + d2 * (0.5 * h)), u, &iv.mid, p);
    let (k4, d4) = stage(&(x + k3 * h), &(d0 + d3 * h), u, &iv.end, p);
    let next = x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    let d = d0 + (d1 + d2 * 2.0 + d3 * 2.0 + d4) * (h / 6.0);
    let a: JacX = d.fixed_columns::<NX>(0).into_owned();
    let b: JacU = d.fixed_columns::<NU>(NX).into_owned();
    (next, a, b)
}
