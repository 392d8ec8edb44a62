//! Baseline: slope from the longitudinal accelerometer minus the derivative
//! of the wheel speed.
//!
//! An accelerometer on the body reads `ax_s = vx' + g sin(sigma)` (body
//! pitch = road slope; suspension pitch under braking is an error this
//! baseline suffers on a real car and the simulator does not model), so
//! `sigma = asin((ax_s - vx') / g)`. `vx'` is the backward difference of
//! `vx = Re omega`; both it and `ax_s` go through the same first-order
//! low-pass (`fc`, `a = exp(-2 pi fc dt)`) so their delays match.

use crate::math::{asin, exp};

/// Accelerometer-minus-wheel-derivative slope (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelSlope {
    wc: f64,
    last_v: f64,
    acc: f64,
    dv: f64,
    slope: f64,
    started: bool,
}

impl AccelSlope {
    /// Baseline with low-pass cut-off `fc_hz`.
    pub fn new(fc_hz: f64) -> Self {
        let fc = if fc_hz.is_finite() {
            fc_hz.max(0.0)
        } else {
            0.0
        };
        AccelSlope {
            wc: 2.0 * core::f64::consts::PI * fc,
            last_v: f64::NAN,
            acc: 0.0,
            dv: 0.0,
            slope: 0.0,
            started: false,
        }
    }

    /// Restart the wheel-speed difference (after a data gap or a lock).
    pub fn restart(&mut self) {
        self.last_v = f64::NAN;
    }

    /// One step with speed `vx` (m/s) and `acc_x` (m/s^2). Returns
    /// `(slope, filtered vx')`.
    pub fn update(&mut self, vx: f64, acc_x: f64, dt: f64) -> (f64, f64) {
        if !(vx.is_finite() && acc_x.is_finite() && dt.is_finite() && dt > 0.0) {
            return (self.slope, self.dv);
        }
        if !self.last_v.is_finite() {
            self.last_v = vx;
            if !self.started {
                self.acc = acc_x;
                self.started = true;
            }
            return (self.slope, self.dv);
        }
        let raw_dv = (vx - self.last_v) / dt;
        self.last_v = vx;
        let a = exp(-self.wc * dt);
        self.acc = a * self.acc + (1.0 - a) * acc_x;
        self.dv = a * self.dv + (1.0 - a) * raw_dv;
        let s = asin(((self.acc - self.dv) / crate::G).clamp(-1.0, 1.0));
        if s.is_finite() {
            self.slope = s;
        }
        (self.slope, self.dv)
    }
}
