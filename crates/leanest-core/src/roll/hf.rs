//! HF roll: the integral of the high-frequency part of the roll rate.
//!
//! ```text
//! wx_HF[k]  = wx[k] - LF(wx)[k]
//! phi_HF[k] = phi_HF[k-1] + dt * wx_HF[k]
//! ```
//!
//! Integrator times high-pass is a leaky integrator. With a fixed step `T` and
//! `a = exp(-2*pi*fc*T)`, the high-pass is `a*(1 - z^-1)/(1 - a*z^-1)`, so
//!
//! ```text
//! phi_HF(z) / wx(z) = T*a / (1 - a*z^-1)
//! ```
//!
//! bounded and drift-free: a constant bias `b` leaves the steady error
//! `b*T*a/(1 - a)`, which tends to `b/(2*pi*fc)` as `T -> 0` (0.019 rad, 1.1
//! degrees, for `b` = 1 deg/s at fc = 0.15 Hz). The wx low-pass starts at the
//! calibrated zero rate so that the integral starts without an offset step.

use crate::split::FrequencySplit;

/// The HF roll integrator (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfRoll {
    split: FrequencySplit,
    roll_hf: f64,
}

impl HfRoll {
    /// HF roll with cut-off `fc_hz`, the roll-rate low-pass started at the
    /// calibrated zero rate `wx_zero` (rad/s).
    pub fn new(fc_hz: f64, wx_zero: f64) -> Self {
        HfRoll {
            split: FrequencySplit::new(fc_hz, wx_zero),
            roll_hf: 0.0,
        }
    }

    /// Integrate one roll-rate sample `wx` (rad/s) held over `dt` (s); a
    /// missing rate (`None`) leaks nothing and adds nothing.
    pub fn update(&mut self, wx: Option<f64>, dt: f64) -> f64 {
        if let Some(w) = wx {
            let hf = self.split.update(w, dt).hf;
            self.roll_hf += dt * hf;
        }
        self.roll_hf
    }

    /// Current HF roll, rad.
    pub fn roll_hf(&self) -> f64 {
        self.roll_hf
    }

    /// The roll-rate low-pass: the method's running view of the roll-gyro
    /// zero rate, rad/s.
    pub fn wx_lf(&self) -> f64 {
        self.split.lf()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, exp, sin};
    use core::f64::consts::PI;

    #[test]
    fn constant_bias_error_is_the_leaky_integrator_dc_gain() {
        let (fc, dt, b) = (0.15, 0.01, 1.0f64.to_radians());
        let mut hf = HfRoll::new(fc, 0.0);
        let mut phi = 0.0;
        for _ in 0..10_000 {
            phi = hf.update(Some(b), dt);
        }
        let a = exp(-2.0 * PI * fc * dt);
        // 100 s is 94 time constants: the transient is gone to 1e-40.
        assert!((phi - b * dt * a / (1.0 - a)).abs() < 1e-12);
        // And close to the continuous bound b/(2 pi fc) to O(wc*T).
        let bound = b / (2.0 * PI * fc);
        assert!((phi - bound).abs() < bound * 2.0 * PI * fc * dt);
    }

    #[test]
    fn sinusoid_gain_and_phase_match_the_transfer_function() {
        // Roll A*sin(w t) with no yaw: wx = A*w*cos(w t). The steady output is
        // the input phasor A*w times H(e^{jwT}) = T*a / (1 - a e^{-jwT}).
        let (fc, dt, amp, f) = (0.15, 0.005, 0.5, 0.8);
        let w = 2.0 * PI * f;
        let a = exp(-2.0 * PI * fc * dt);
        let (re, im) = (1.0 - a * cos(w * dt), a * sin(w * dt));
        let den = re * re + im * im;
        let (hr, hi) = (dt * a * re / den, -dt * a * im / den);
        let mut hf = HfRoll::new(fc, 0.0);
        let mut worst: f64 = 0.0;
        for k in 0..40_000 {
            let t = k as f64 * dt;
            let phi = hf.update(Some(amp * w * cos(w * t)), dt);
            // Phasor of cos is 1: output = A*w*(hr*cos(wt) - hi*sin(wt)).
            let want = amp * w * (hr * cos(w * t) - hi * sin(w * t));
            if t > 60.0 {
                worst = worst.max((phi - want).abs());
            }
        }
        assert!(worst < 1e-9, "worst {worst}");
        // The magnitude is close to the continuous high-pass w/sqrt(w^2+wc^2).
        let wc = 2.0 * PI * fc;
        let gain = w * (hr * hr + hi * hi).sqrt();
        assert!((gain - w / (w * w + wc * wc).sqrt()).abs() < 0.01);
    }

    #[test]
    fn starting_at_the_zero_rate_avoids_the_offset() {
        let (b, dt) = (0.05, 0.01);
        let mut good = HfRoll::new(0.15, b);
        let mut bad = HfRoll::new(0.15, 0.0);
        for _ in 0..100 {
            good.update(Some(b), dt);
            bad.update(Some(b), dt);
        }
        assert!(good.roll_hf().abs() < 1e-12);
        // Started at 0, the HF sees the offset as a step decaying as
        // b*exp(-wc t): its integral over 1 s is b*(1 - exp(-wc))/wc.
        let wc = 2.0 * core::f64::consts::PI * 0.15;
        let want = b * (1.0 - crate::math::exp(-wc)) / wc;
        assert!(
            (bad.roll_hf() - want).abs() < 0.01 * want,
            "{}",
            bad.roll_hf()
        );
    }
}
