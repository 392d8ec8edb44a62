//! Levant's second-order robust differentiator (three states, 3-sliding
//! mode): the slope state is NOT the one the sign term drives.
//!
//! For `y' = u + d` with a known model term `u` and `|d''| <= L`, the
//! non-recursive form (Levant 2003) is
//!
//! ```text
//! e    = z0 - y
//! z0'  = z1 + u - a0 L^(1/3) |e|^(2/3) sign(e)
//! z1'  = z2     - a1 L^(2/3) |e|^(1/3) sign(e)
//! z2'  =        - a2 L             sign(e)
//! ```
//!
//! so `z1` estimates `d` and `z2` estimates `d'`. The gains come from the
//! recursive form's `(lambda2, lambda1, lambda0) = (2, 1.5, 1.1)`: there
//! `z1' = z2 - lambda1 L^(1/2) |z1 - v0|^(1/2) sign(..)` with
//! `z1 - v0 = lambda2 L^(1/3) |e|^(2/3) sign(e)`, hence
//! `a0 = lambda2 = 2`, `a1 = lambda1 lambda2^(1/2) = 1.5 sqrt(2)`,
//! `a2 = lambda0 = 1.1`. All three errors vanish in finite time; with
//! sampling step `dt` and noise of amplitude `eps` on `y`, the accuracies
//! are `|z_i - y^(i)| = O(L^(i/3) eps^((3-i)/3))` (`O(L dt^(3-i))` without
//! noise).
//!
//! Why it chatters less than super-twisting at the same accuracy. In the
//! two-state observers the estimate of `d` is the state the discontinuous
//! term drives: it moves by `k2 dt` on every noisy sample, so its total
//! variation is exactly `k2 = 1.1 L'` per second (`L'` bounding `|d'|`),
//! whatever the accuracy. Here the sign term drives `z2`; `z1` integrates
//! `z2` and a CONTINUOUS injection whose size falls with the error, so its
//! total variation per second is at most
//!
//! ```text
//! TV(z1) / T <= mean |z2| + a1 L^(2/3) mean |e|^(1/3)
//! ```
//!
//! i.e. the mean slope rate (the truth's own variation) plus a noise term
//! `a1 L^(2/3) eps^(1/3)` that vanishes with the noise instead of staying
//! at the gain.
//!
//! Discretised by explicit Euler with the sample's real `dt` (at most
//! [`MAX_STEP`]), plus the Taylor term `dt^2/2 z2` in `z0` (Livne & Levant
//! 2014): plain Euler would leave `z0` short of `y`'s curvature by
//! `dt^2 y''/2` per step, which the loop can only make up by holding `z1`
//! at `y'(t - dt/2)`, an O(dt) error in place of O(dt^2). Same sample guards
//! as the two-state observers.

use super::differentiator::{clean_gain, sign, usable, Derivative, Differentiator, MAX_STEP};
use crate::math::{cbrt, fabs};

/// Gain of the `|e|^(2/3)` term (module docs).
pub const A0: f64 = 2.0;
/// Gain of the `|e|^(1/3)` term, `1.5 sqrt(2)` (module docs).
pub const A1: f64 = 1.5 * core::f64::consts::SQRT_2;
/// Gain of the sign term (module docs).
pub const A2: f64 = 1.1;

/// Levant's second-order differentiator (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levant3 {
    k: [f64; 3],
    z: [f64; 3],
    started: bool,
}

impl Levant3 {
    /// Gains `a0 L^(1/3)`, `a1 L^(2/3)`, `a2 L` for a bound `L` on `|d''|`
    /// (units of `y'''`); a non-finite or negative bound is taken as its
    /// magnitude or 0.
    pub fn from_bound(l: f64) -> Self {
        let l = clean_gain(l);
        let c = cbrt(l);
        Levant3 {
            k: [A0 * c, A1 * c * c, A2 * l],
            z: [0.0; 3],
            started: false,
        }
    }

    /// Start from a given (possibly wrong) state instead of the first sample.
    pub fn with_state(mut self, value: f64, rate: f64, rate2: f64) -> Self {
        self.reset(value, rate);
        if rate2.is_finite() && self.started {
            self.z[2] = rate2;
        }
        self
    }

    /// The gains `(a0 L^(1/3), a1 L^(2/3), a2 L)`.
    pub fn gains(&self) -> [f64; 3] {
        self.k
    }

    /// The estimate `z2` of `d'` (of `y''` when `u = 0`).
    pub fn rate2(&self) -> f64 {
        self.z[2]
    }
}

impl Differentiator for Levant3 {
    fn update_with(&mut self, y: f64, u: f64, dt: f64) -> Derivative {
        if !y.is_finite() {
            return self.state();
        }
        if !self.started {
            self.reset(y, 0.0);
            return self.state();
        }
        if !usable(y, dt) {
            return self.state();
        }
        let h = dt.min(MAX_STEP);
        let e = self.z[0] - y;
        let c = cbrt(fabs(e));
        let s = sign(e);
        let u = if u.is_finite() { u } else { 0.0 };
        let [z0, z1, z2] = self.z;
        self.z = [
            z0 + h * (z1 + u - self.k[0] * c * c * s) + 0.5 * h * h * z2,
            z1 + h * (z2 - self.k[1] * c * s),
            z2 - h * self.k[2] * s,
        ];
        self.state()
    }

    fn state(&self) -> Derivative {
        Derivative {
            value: self.z[0],
            rate: self.z[1],
        }
    }

    /// Overwrite value and rate; the rate's own rate restarts at 0 (ignored
    /// unless both values are finite).
    fn reset(&mut self, value: f64, rate: f64) {
        if value.is_finite() && rate.is_finite() {
            self.z = [value, rate, 0.0];
            self.started = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::super_twisting::SuperTwisting;
    use super::*;

    #[test]
    fn differentiates_twice_exactly_from_a_wrong_start() {
        // y = sin t: |y'''| <= 1 = L. From z = (0, 2, -3) (errors 0, 1, 3)
        // the errors vanish in finite time down to the sampling floor
        // O(L dt^(3-i)): with dt = 1e-3 that is ~1e-6 for z1 and ~1e-3 for
        // z2 (margins of 100 and 10 on the unknown constants). The state
        // after an update is the prediction for the next sample, `t + dt`.
        let dt = 1e-3;
        let mut d = Levant3::from_bound(1.0).with_state(0.0, 2.0, -3.0);
        let (mut worst1, mut worst2) = (0.0f64, 0.0f64);
        for k in 1..=20_000 {
            let t = k as f64 * dt;
            let z = d.update(crate::math::sin(t), dt);
            if t > 10.0 {
                worst1 = worst1.max(fabs(z.rate - crate::math::cos(t + dt)));
                worst2 = worst2.max(fabs(d.rate2() + crate::math::sin(t + dt)));
            }
        }
        assert!(worst1 < 100.0 * dt * dt, "z1 error {worst1}");
        assert!(worst2 < 10.0 * dt, "z2 error {worst2}");
    }

    /// Total variation per second of the rate estimate on a constant plus
    /// uniform noise of amplitude `eps`, after a settling second.
    fn tv_on_noise(d: &mut impl Differentiator, eps: f64) -> f64 {
        let dt = 0.01;
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let (mut tv, mut prev, mut steps) = (0.0, f64::NAN, 0usize);
        let n = 60_000;
        for k in 0..n {
            // xorshift64: deterministic uniform noise in [-eps, eps].
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let w = (x >> 11) as f64 / (1u64 << 53) as f64;
            let r = d.update(3.0 + eps * (2.0 * w - 1.0), dt).rate;
            if k > 100 {
                tv += fabs(r - prev);
                steps += 1;
            }
            prev = r;
        }
        tv / (steps as f64 * dt)
    }

    #[test]
    fn rate_chattering_falls_with_the_noise_unlike_super_twisting() {
        // Homogeneity: every error of Levant3 scales as eps^(1/3), so an
        // 8 times smaller noise halves the TV of z1. Super-twisting's x2
        // moves by k2 dt on every sample whatever the noise: TV = k2 exactly.
        let (big, small) = (0.016, 0.002);
        let l3 = |eps| tv_on_noise(&mut Levant3::from_bound(1.0), eps);
        let ratio = l3(big) / l3(small);
        assert!((1.6..2.5).contains(&ratio), "Levant3 TV ratio {ratio}");
        let st = |eps| tv_on_noise(&mut SuperTwisting::from_bound(1.0), eps);
        assert!(fabs(st(big) - 1.1) < 1e-9 && fabs(st(small) - 1.1) < 1e-9);
    }
}
