//! The paper's first-order sliding-mode observer, used as a robust
//! differentiator, and the trait both differentiators share.
//!
//! For a measured position-like signal `y` (here a wheel speed or a roll
//! angle) whose rate is `y' = u + d`, with `u` a known model term (0 for a
//! plain differentiator) and `d` unknown:
//!
//! ```text
//! e        = x1 - y
//! x1'      = x2 + u - L1 sign(e)
//! x2'      =        - L2 sign(e)
//! ```
//!
//! so `x2` estimates the unknown part `d` of the rate (the whole rate when
//! `u = 0`). With `V = e^2/2`, `V' = e (x2 - d) - L1 |e| < 0` while
//! `L1 > |x2 - d|`, so `e` reaches zero in finite time
//! `t1 <= |e(0)| / (L1 - max|x2 - d|)` and stays there (sliding). On the
//! sliding surface the equivalent injection is `sign_eq(e) = (x2 - d)/L1`,
//! hence `x2' = -(L2/L1) (x2 - d)`: the estimate converges EXPONENTIALLY
//! with time constant `L1/L2`, a first-order low-pass of `d` that lags a
//! ramp `|d'| <= L` by `(L1/L2) L`. The sliding condition wants `L1` above
//! every error `x2 - d` can have, the lag wants `L1/L2` small: the
//! first-order observer can only buy accuracy with a large `L2`.
//!
//! Chattering: the top state moves by `L2 dt` on EVERY sample (the sign is
//! never 0 on noisy data), so its total variation is `L2` per second
//! whatever the signal; the same holds for `k2` of super-twisting. The
//! chattering of the estimate is set by the gain of the discontinuous
//! term, i.e. by the bound on the derivative of the unknown, which is why
//! the slope cascade puts the known vehicle dynamics into `u` and leaves
//! only the slope (whose rate is physically small) to the sliding term.
//! To go below that floor the sign term has to drive a state above the
//! estimate: [`crate::observer::levant3`].
//!
//! Discretised by explicit Euler with the sample's real `dt`: at sample rate
//! the sliding band is `|e| <= L1 dt`.

use crate::math::fabs;

/// A value and its rate, as a differentiator estimates them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derivative {
    /// Filtered value `x1`.
    pub value: f64,
    /// Estimated rate `x2` (its unknown part `d` when a model term `u` is
    /// given, see [`Differentiator::update_with`]).
    pub rate: f64,
}

/// A streaming differentiator: one `update` per sample with the real `dt`.
pub trait Differentiator {
    /// Feed the measurement `y` taken `dt` s after the previous one. A
    /// non-finite `y` or `dt <= 0` leaves the state unchanged.
    fn update(&mut self, y: f64, dt: f64) -> Derivative {
        self.update_with(y, 0.0, dt)
    }
    /// Feed `y` whose rate is `u + d` with the known model term `u`
    /// (`x1' = x2 + u - c1(e)`): `x2` then estimates `d`. A non-finite
    /// `u` is taken as 0.
    fn update_with(&mut self, y: f64, u: f64, dt: f64) -> Derivative;
    /// Current state.
    fn state(&self) -> Derivative;
    /// Overwrite the state (after a data gap or a wheel lock).
    fn reset(&mut self, value: f64, rate: f64);
}

/// Longest step integrated in one go, s: a longer gap is a data gap, and an
/// Euler step over it would throw the state far off.
pub const MAX_STEP: f64 = 0.1;

/// `sign` with `sign(0) = 0` (a sample exactly on the surface injects nothing).
pub(crate) fn sign(e: f64) -> f64 {
    if e > 0.0 {
        1.0
    } else if e < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Whether a sample can be used: finite measurement, positive finite step.
pub(crate) fn usable(y: f64, dt: f64) -> bool {
    y.is_finite() && dt.is_finite() && dt > 0.0
}

/// A gain as given, made safe: its magnitude, or 0 when not finite.
pub(crate) fn clean_gain(g: f64) -> f64 {
    if g.is_finite() {
        fabs(g)
    } else {
        0.0
    }
}

/// The state and the sample guards both sliding-mode differentiators share;
/// they differ only in their correction law.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sliding {
    pub(crate) x: Derivative,
    started: bool,
}

impl Sliding {
    /// One Euler step of `x1' = x2 + u - c1(e)`, `x2' = -c2(e)` with
    /// `(c1, c2) = law(e)`, `e = x1 - y`, over `min(dt, MAX_STEP)`. The
    /// first finite sample initialises `x1 = y`, `x2 = 0`; a non-finite `y`
    /// or `dt <= 0` leaves the state unchanged.
    pub(crate) fn step(
        &mut self,
        y: f64,
        u: f64,
        dt: f64,
        law: impl FnOnce(f64) -> (f64, f64),
    ) -> Derivative {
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
        let (c1, c2) = law(self.x.value - y);
        let u = if u.is_finite() { u } else { 0.0 };
        self.x.value += h * (self.x.rate + u - c1);
        self.x.rate -= h * c2;
        self.x
    }

    /// Overwrite the state (ignored unless both values are finite).
    pub(crate) fn reset(&mut self, value: f64, rate: f64) {
        if value.is_finite() && rate.is_finite() {
            self.x = Derivative { value, rate };
            self.started = true;
        }
    }
}

/// First-order sliding-mode observer (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderSmo {
    l1: f64,
    l2: f64,
    s: Sliding,
}

impl FirstOrderSmo {
    /// Observer with gains `l1` (units of `y'`) and `l2` (units of `y''`);
    /// non-finite or negative gains are taken as their magnitude or 0. The
    /// first sample initialises `x1 = y`, `x2 = 0`.
    pub fn new(l1: f64, l2: f64) -> Self {
        FirstOrderSmo {
            l1: clean_gain(l1),
            l2: clean_gain(l2),
            s: Sliding::default(),
        }
    }

    /// Start from a given (possibly wrong) state instead of the first sample.
    pub fn with_state(mut self, value: f64, rate: f64) -> Self {
        self.reset(value, rate);
        self
    }

    /// The gains `(L1, L2)`.
    pub fn gains(&self) -> (f64, f64) {
        (self.l1, self.l2)
    }
}

impl Differentiator for FirstOrderSmo {
    fn update_with(&mut self, y: f64, u: f64, dt: f64) -> Derivative {
        let (l1, l2) = (self.l1, self.l2);
        self.s.step(y, u, dt, |e| (l1 * sign(e), l2 * sign(e)))
    }

    fn state(&self) -> Derivative {
        self.s.x
    }

    fn reset(&mut self, value: f64, rate: f64) {
        self.s.reset(value, rate);
    }
}
