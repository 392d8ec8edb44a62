//! A complementary AHRS with acceleration rejection and a rejection timeout,
//! in the style of x-io Fusion (written from its documented behaviour).
//!
//! * Feedback as Mahony's proportional term: `omega' = omega + k*e`,
//!   `e = a x v` (see [`super::mahony`]), gain `k = 0.5`.
//! * Start-up: the gain ramps linearly from 10 down to `k` over the first 3 s,
//!   so the filter levels quickly.
//! * **Rejection**: when the angle between measured and estimated gravity
//!   exceeds `rejection` (10 degrees), the accelerometer is taken to be
//!   disturbed by acceleration and ignored: gyro only.
//! * **Timeout**: a recovery counter grows by `dt` while rejecting and decays
//!   by `dt` while accepting; when it exceeds `recovery_period` (5 s) the
//!   accelerometer is used again regardless (the filter assumes its estimate
//!   has gone wrong) until the error falls back inside the threshold.
//!
//! On a motorcycle this is genuinely good on corners shorter than the
//! timeout (gyro-only through the corner) and sags towards upright in longer
//! ones, once it recovers onto the apparent vertical.

use super::quaternion::{cross, gravity_from_acc, Quaternion};
use crate::math::{acos, sqrt};
use crate::roll::{ImuSample, RollEstimate, RollEstimator};

/// Fusion-style settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusionConfig {
    /// Feedback gain `k`, rad/s per unit error.
    pub gain: f64,
    /// Acceleration rejection threshold, rad.
    pub rejection: f64,
    /// Rejection timeout, s.
    pub recovery_period: f64,
    /// Initial gain and ramp time, s.
    pub startup: (f64, f64),
}

impl Default for FusionConfig {
    fn default() -> Self {
        FusionConfig {
            gain: 0.5,
            rejection: 10f64.to_radians(),
            recovery_period: 5.0,
            startup: (10.0, 3.0),
        }
    }
}

/// The rejection-style complementary filter (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusionAhrs {
    cfg: FusionConfig,
    q: Quaternion,
    t: f64,
    trigger: f64,
    recovering: bool,
    rejected: bool,
}

impl FusionAhrs {
    /// A filter with the given settings, starting level.
    pub fn new(cfg: FusionConfig) -> Self {
        FusionAhrs {
            cfg,
            q: Quaternion::default(),
            t: 0.0,
            trigger: 0.0,
            recovering: false,
            rejected: false,
        }
    }

    /// `true` if the last accelerometer sample was rejected.
    pub fn rejected(&self) -> bool {
        self.rejected
    }
}

impl RollEstimator for FusionAhrs {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let cfg = self.cfg;
        self.t += c.dt;
        let (g0, ramp) = cfg.startup;
        let starting = ramp > 0.0 && self.t < ramp;
        let gain = if starting {
            g0 + (cfg.gain - g0) * self.t / ramp
        } else {
            cfg.gain
        };
        let mut w = [
            c.gyro_x.unwrap_or(0.0),
            c.gyro_y.unwrap_or(0.0),
            c.gyro_z.unwrap_or(0.0),
        ];
        self.rejected = false;
        if let Some(a) = c.acc.and_then(|f| gravity_from_acc(f.to_array())) {
            let v = self.q.down_in_body();
            let dot = (a[0] * v[0] + a[1] * v[1] + a[2] * v[2]).clamp(-1.0, 1.0);
            let disturbed = acos(dot) > cfg.rejection;
            if !disturbed {
                self.recovering = false;
                self.trigger = (self.trigger - c.dt).max(0.0);
            } else if !starting && !self.recovering {
                self.trigger += c.dt;
                if self.trigger > cfg.recovery_period {
                    self.recovering = true;
                    self.trigger = 0.0;
                }
            }
            self.rejected = disturbed && !starting && !self.recovering;
            if !self.rejected {
                let e = cross(a, v);
                let n = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
                // Past 90 degrees the cross product shrinks again: use the
                // unit axis so a filter upside down still rights itself.
                let scale = if dot < 0.0 && n > 1e-12 { 1.0 / n } else { 1.0 };
                for i in 0..3 {
                    w[i] += gain * e[i] * scale;
                }
            }
        }
        let qd = self.q.derivative(w);
        self.q.step(qd, c.dt);
        RollEstimate {
            roll: self.q.roll(),
            valid: true,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "fusion"
    }
}
