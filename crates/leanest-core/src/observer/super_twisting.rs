//! Levant's super-twisting (second-order sliding-mode) differentiator.
//!
//! ```text
//! e    = x1 - y
//! x1'  = x2 - k1 |e|^(1/2) sign(e)
//! x2'  =    - k2 sign(e)
//! ```
//!
//! If `|y''| <= L`, the gains `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L` (Levant 1998)
//! make BOTH `e` and `x2 - y'` vanish in finite time. The discontinuity now
//! sits only in `x2'`, so `x2` is continuous (the integral of a bounded
//! switching term) and `x1` sees the continuous `|e|^(1/2)` term: with
//! sampling step `dt` the accuracies are `|e| = O(L dt^2)` and
//! `|x2 - y'| = O(L dt)`, against `O(L1 dt)` for `e` of the first-order
//! observer. With measurement noise of amplitude `eps` the rate error is
//! `O(sqrt(L eps))`: `L` trades noise against tracking.

use super::differentiator::{sign, usable, Derivative, Differentiator, MAX_STEP};
use libm::{fabs, sqrt};

/// Super-twisting differentiator (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperTwisting {
    k1: f64,
    k2: f64,
    x: Derivative,
    started: bool,
}

impl SuperTwisting {
    /// Gains `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L` for a bound `L` on `|y''|`.
    pub fn from_bound(l: f64) -> Self {
        let l = if l.is_finite() { fabs(l) } else { 0.0 };
        Self::new(1.5 * sqrt(l), 1.1 * l)
    }

    /// Explicit gains `k1` (units of `sqrt(y'')`), `k2` (units of `y''`).
    pub fn new(k1: f64, k2: f64) -> Self {
        let clean = |g: f64| if g.is_finite() { fabs(g) } else { 0.0 };
        SuperTwisting {
            k1: clean(k1),
            k2: clean(k2),
            x: Derivative::default(),
            started: false,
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
    fn update(&mut self, y: f64, dt: f64) -> Derivative {
        if !y.is_finite() {
            return self.x;
        }
        if !self.started {
            self.reset(y, 0.0);
            return self.x;
        }
        if !usable(y, dt) {
            return self.x;
        }
        let h = dt.min(MAX_STEP);
        let e = self.x.value - y;
        let s = sign(e);
        self.x.value += h * (self.x.rate - self.k1 * sqrt(fabs(e)) * s);
        self.x.rate -= h * self.k2 * s;
        self.x
    }

    fn state(&self) -> Derivative {
        self.x
    }

    fn reset(&mut self, value: f64, rate: f64) {
        if value.is_finite() && rate.is_finite() {
            self.x = Derivative { value, rate };
            self.started = true;
        }
    }
}
