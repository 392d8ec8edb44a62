//! The two simplest baselines: naive roll-rate integration and the
//! accelerometer inclinometer.

use crate::kinematics::wrap_pi;
use crate::math::{atan2, sqrt};
use crate::roll::{ImuSample, RollEstimate, RollEstimator};

/// `phi[k] = phi[k-1] + dt*(wx - b)`: what a user gets by integrating the
/// roll gyro. Ignores the `sin(theta)*wz` term and drifts by `b*t` for any
/// uncorrected bias; wrapped to `(-pi, pi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NaiveIntegration {
    zero: f64,
    roll: f64,
}

impl NaiveIntegration {
    /// Integrate `wx - zero` from roll 0.
    pub fn new(zero: f64) -> Self {
        NaiveIntegration {
            zero: if zero.is_finite() { zero } else { 0.0 },
            roll: 0.0,
        }
    }
}

impl RollEstimator for NaiveIntegration {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        if let Some(w) = c.gyro_x {
            self.roll = wrap_pi(self.roll + c.dt * (w - self.zero));
        }
        RollEstimate {
            roll: self.roll,
            bias_x: Some(self.zero),
            valid: true,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "naive"
    }
}

/// Accelerometer inclinometer. At rest the specific force is
/// `f = R^T [0, 0, -g] = -g [-cos(phi) sin(theta), sin(phi), cos(phi) cos(theta)]`,
/// so `phi = atan2(-f_y, sqrt(f_x^2 + f_z^2))`, exact for any pitch. In a
/// coordinated turn the lateral specific force is ~0 (that is what balance
/// means), so it reads ~0 lean whatever the lean: the point of the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inclinometer {
    roll: f64,
    seen: bool,
}

impl Inclinometer {
    /// A fresh inclinometer (holds 0 until the first accelerometer sample).
    pub fn new() -> Self {
        Self::default()
    }
}

impl RollEstimator for Inclinometer {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        if let Some(f) = s.clean().acc {
            let r = atan2(-f.y, sqrt(f.x * f.x + f.z * f.z));
            if r.is_finite() {
                self.roll = r;
                self.seen = true;
            }
        }
        RollEstimate {
            roll: self.roll,
            valid: self.seen,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "inclinometer"
    }
}
