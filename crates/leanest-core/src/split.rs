//! The frequency separator of Boniolo et al.: a first-order low-pass with unit
//! DC gain and its complement.
//!
//! Continuous prototype `LF(s) = wc / (s + wc)`, `wc = 2*pi*fc`, discretised
//! exactly for a piecewise-constant input over the sample's real step `dt`
//! (zero-order hold):
//!
//! ```text
//! a      = exp(-2*pi*fc*dt)
//! lf[k]  = a*lf[k-1] + (1 - a)*u[k]
//! hf[k]  = u[k] - lf[k]
//! ```
//!
//! `LF + HF = u` holds exactly at every sample, whatever `dt` was, so nothing
//! is lost by splitting. The state starts at a caller-given value (a gyro's
//! calibrated zero rate, the first speed): starting at zero would feed a step
//! of the whole offset into the HF branch and from there into the HF roll.
//!
//! **Cost.** `exp` is most of a filter step's cost, yet a logger's `dt` is
//! almost always the same from one sample to the next. The pole is therefore
//! cached, keyed on the exact bit pattern of the last `dt`: the result is
//! bit-identical to recomputing it, and `exp` runs only when `dt` changes.

use crate::math::exp;

/// Default cut-off of Boniolo et al. (RMSE-optimal on their tests), Hz.
// Tuned: bench imu --split tune --draws 10 (2026-12-24; `cargo run --release
// -p leanest-eval --example tune_check -- imu 10`): the speed method's roll
// RMSE median, deg, track / country / circles / slalom / city / mountain, at
// fc 0.1: 2.85 / 0.85 / 1.60 / 0.74 / 1.18 / 2.21; 0.15: 3.20 / 0.86 / 1.39
// / 1.00 / 1.07 / 2.18; 0.25: 3.67 / 0.87 / 1.43 / 1.29 / 0.97 / 2.34. No
// value wins everywhere (0.1 on track and slalom, 0.15 on circles, 0.25 on
// city): the paper's 0.15 is kept. The blend does not use it (identical
// figures at all three).
pub const DEFAULT_FC_HZ: f64 = 0.15;

/// A first-order low/high frequency split (see module docs).
#[derive(Debug, Clone, Copy)]
pub struct FrequencySplit {
    /// `2*pi*fc`, rad/s.
    wc: f64,
    lf: f64,
    /// Bit pattern of the `dt` the cached pole `a` belongs to.
    dt_bits: u64,
    /// Cached `pole(dt)` for `dt_bits`.
    a: f64,
}

/// Equal filters: same cut-off and state (the pole cache is not state).
impl PartialEq for FrequencySplit {
    fn eq(&self, other: &Self) -> bool {
        self.wc == other.wc && self.lf == other.lf
    }
}

/// The two parts of a split sample: `lf + hf = u`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Split {
    /// Low-frequency part `lf[k]`.
    pub lf: f64,
    /// High-frequency part `hf[k] = u[k] - lf[k]`.
    pub hf: f64,
}

impl FrequencySplit {
    /// A split with cut-off `fc_hz`, low-pass state initialised at `initial`.
    /// A non-finite or negative `fc_hz` is taken as 0 (the low-pass then holds
    /// `initial` for ever); a non-finite `initial` as 0.
    pub fn new(fc_hz: f64, initial: f64) -> Self {
        let fc = if fc_hz.is_finite() && fc_hz > 0.0 {
            fc_hz
        } else {
            0.0
        };
        FrequencySplit {
            wc: 2.0 * core::f64::consts::PI * fc,
            lf: if initial.is_finite() { initial } else { 0.0 },
            // dt = 0 has pole 1 (the state holds): a correct starting entry.
            dt_bits: 0,
            a: 1.0,
        }
    }

    /// The pole `a = exp(-2*pi*fc*dt)` for a step `dt` (s); `dt <= 0` or
    /// non-finite gives `a = 1` (no time passed, the state holds).
    pub fn pole(&self, dt: f64) -> f64 {
        if dt.is_finite() && dt > 0.0 {
            exp(-self.wc * dt)
        } else {
            1.0
        }
    }

    /// [`Self::pole`] through the one-entry cache (see module docs).
    #[inline]
    fn cached_pole(&mut self, dt: f64) -> f64 {
        let bits = dt.to_bits();
        if bits != self.dt_bits {
            self.a = self.pole(dt);
            self.dt_bits = bits;
        }
        self.a
    }

    /// Feed one sample `u` held over `dt` seconds. A non-finite `u` leaves the
    /// state untouched and returns `hf = 0` (the sample carries nothing).
    pub fn update(&mut self, u: f64, dt: f64) -> Split {
        if !u.is_finite() {
            return Split {
                lf: self.lf,
                hf: 0.0,
            };
        }
        let a = self.cached_pole(dt);
        self.lf = a * self.lf + (1.0 - a) * u;
        Split {
            lf: self.lf,
            hf: u - self.lf,
        }
    }

    /// Current low-pass state.
    pub fn lf(&self) -> f64 {
        self.lf
    }

    /// Overwrite the low-pass state (e.g. when a calibration finishes).
    pub fn reset(&mut self, value: f64) {
        if value.is_finite() {
            self.lf = value;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_sum_to_input_and_dc_gain_is_one() {
        let mut s = FrequencySplit::new(0.15, 0.0);
        let mut out = Split::default();
        for k in 0..20_000 {
            let dt = if k % 3 == 0 { 0.004 } else { 0.011 };
            out = s.update(2.5, dt);
            assert!((out.lf + out.hf - 2.5).abs() < 1e-15);
        }
        // After 20000 samples (~175 s, 165 time constants) the LF is the input.
        assert!((out.lf - 2.5).abs() < 1e-12);
    }

    #[test]
    fn step_response_is_exact_for_any_dt() {
        // Exact ZOH discretisation: after time T the LF of a unit step from 0
        // is 1 - exp(-wc*T) regardless of how T was cut into steps.
        let fc = 0.4;
        let mut s = FrequencySplit::new(fc, 0.0);
        let steps = [0.001, 0.05, 0.013, 0.2, 0.007, 0.3];
        let mut t = 0.0;
        for &dt in steps.iter().cycle().take(60) {
            s.update(1.0, dt);
            t += dt;
        }
        let want = 1.0 - exp(-2.0 * core::f64::consts::PI * fc * t);
        assert!((s.lf() - want).abs() < 1e-12);
    }

    #[test]
    fn cached_pole_is_bit_identical_to_recomputing() {
        // Alternate steps so the cache both hits and misses; every output
        // must equal the uncached recursion exactly.
        let mut s = FrequencySplit::new(0.15, 0.3);
        let mut lf = 0.3;
        for k in 0..1000 {
            let dt = [0.01, 0.01, 0.01, 0.004, 0.0, -1.0, 0.01][k % 7];
            let u = crate::math::sin(k as f64 * 0.01);
            let a = s.pole(dt);
            lf = a * lf + (1.0 - a) * u;
            assert_eq!(s.update(u, dt).lf.to_bits(), lf.to_bits(), "k={k}");
        }
    }

    #[test]
    fn bad_input_holds_state() {
        let mut s = FrequencySplit::new(0.15, 1.0);
        assert_eq!(s.update(f64::NAN, 0.01).hf, 0.0);
        assert_eq!(s.update(5.0, 0.0).lf, 1.0);
        assert_eq!(s.update(5.0, f64::INFINITY).lf, 1.0);
        assert_eq!(s.lf(), 1.0);
    }
}
