//! Levant's super-twisting (second-order sliding-mode) differentiator.
//!
//! ```text
//! e    = x1 - y
//! x1'  = x2 + u - k1 |e|^(1/2) sign(e)
//! x2'  =        - k2 sign(e)
//! ```
//!
//! with `y' = u + d`, `u` a known model term (0 for a plain differentiator),
//! so that `x2` estimates `d`. If `|d'| <= L`, the gains `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L` (Levant 1998)
//! make BOTH `e` and `x2 - d` vanish in finite time. The discontinuity now
//! sits only in `x2'`, so `x2` is continuous (the integral of a bounded
//! switching term) and `x1` sees the continuous `|e|^(1/2)` term: with
//! sampling step `dt` the accuracies are `|e| = O(L dt^2)` and
//! `|x2 - y'| = O(L dt)`, against `O(L1 dt)` for `e` of the first-order
//! observer. With measurement noise of amplitude `eps` the rate error is
//! `O(sqrt(L eps))`: `L` trades noise against tracking.

use super::differentiator::{clean_gain, sign, Derivative, Differentiator, Sliding};
use crate::math::{fabs, sqrt};

/// Super-twisting differentiator (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperTwisting {
    k1: f64,
    k2: f64,
    s: Sliding,
}

impl SuperTwisting {
    /// Gains `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L` for a bound `L` on `|y''|`.
    pub fn from_bound(l: f64) -> Self {
        let l = if l.is_finite() { fabs(l) } else { 0.0 };
        Self::new(1.5 * sqrt(l), 1.1 * l)
    }

    /// Explicit gains `k1` (units of `sqrt(y'')`), `k2` (units of `y''`).
    pub fn new(k1: f64, k2: f64) -> Self {
        SuperTwisting {
            k1: clean_gain(k1),
            k2: clean_gain(k2),
            s: Sliding::default(),
        }
    }

    /// Start from a given (possibly wrong) state instead of the first sample.
    pub fn with_state(mut self, value: f64, rate: f64) -> Self {
        self.reset(value, rate);
        self
    }

    /// The gains `(k1, k2)`.
    pub fn gains(&self) -> (f64, f64) {
        (self.k1, self.k2)
    }
}

impl Differentiator for SuperTwisting {
    fn update_with(&mut self, y: f64, u: f64, dt: f64) -> Derivative {
        let (k1, k2) = (self.k1, self.k2);
        self.s
            .step(y, u, dt, |e| (k1 * sqrt(fabs(e)) * sign(e), k2 * sign(e)))
    }

    fn state(&self) -> Derivative {
        self.s.x
    }

    fn reset(&mut self, value: f64, rate: f64) {
        self.s.reset(value, rate);
    }
}
