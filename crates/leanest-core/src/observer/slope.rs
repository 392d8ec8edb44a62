//! The three-step slope cascade of Jaballah et al.
//!
//! 1. A differentiator (the paper's first-order sliding-mode observer, or the
//!    super-twisting one) on the mean wheel speed gives `omega` and
//!    `omega'`. With four wheels rolling without slip `vx = Re omega`, so the
//!    paper's second step-1 observer (on `vx`) would see the same signal
//!    scaled by `Re`: one differentiator gives `vx = Re omega`,
//!    `vx' = Re omega'`.
//! 2. Wheel equation summed over the four wheels, `4 Jw omega' = Tf - Re Fx`:
//!    `Fx = (Tf - 4 Jw omega') / Re`.
//! 3. Body equation: `s = (Fx - 0.5 rho Cx A vx^2 - M vx') / (M g)
//!    = sin(sigma) + Crr cos(sigma)`, solved for `sigma`
//!    ([`CarModel::slope_from_ratio`]; the paper has `Crr = 0`, where this
//!    is its `asin(s)`).
//!
//! While the [`WheelMonitor`] says the wheels cannot be trusted (lock, spin,
//! standstill, no data) or the torque is missing, the estimate holds its last
//! value and is flagged invalid; it never becomes NaN.

use super::differentiator::Differentiator;
use super::model::CarModel;
use super::wheels::{WheelLimits, WheelMonitor, WheelStatus};

/// One output of the slope cascade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeEstimate {
    /// Road slope, rad, positive uphill (held while invalid).
    pub slope: f64,
    /// Vehicle speed `vx = Re omega`, m/s.
    pub speed: f64,
    /// Vehicle acceleration `vx'`, m/s^2.
    pub accel: f64,
    /// Estimated total tyre force `Fx`, N.
    pub fx: f64,
    /// Whether `slope` is a fresh, trustworthy estimate.
    pub valid: bool,
    /// What the wheel monitor found.
    pub status: WheelStatus,
}

/// The slope cascade over a differentiator `D` (see module docs).
#[derive(Debug, Clone)]
pub struct SlopeCascade<D: Differentiator> {
    model: CarModel,
    monitor: WheelMonitor,
    diff: D,
    out: SlopeEstimate,
}

impl<D: Differentiator> SlopeCascade<D> {
    /// A cascade for `model` using the differentiator `diff` (rad/s units).
    pub fn new(model: CarModel, diff: D) -> Self {
        SlopeCascade {
            model,
            monitor: WheelMonitor::new(WheelLimits::new(model.wheel_radius)),
            diff,
            out: SlopeEstimate {
                slope: 0.0,
                speed: 0.0,
                accel: 0.0,
                fx: 0.0,
                valid: false,
                status: WheelStatus::NoData,
            },
        }
    }

    /// Start with a given slope (the value held until the first valid sample).
    pub fn with_slope(mut self, slope: f64) -> Self {
        if slope.is_finite() {
            self.out.slope = slope;
        }
        self
    }

    /// The differentiator, e.g. to set a wrong initial state in a test.
    pub fn differentiator_mut(&mut self) -> &mut D {
        &mut self.diff
    }

    /// Feed wheel speeds FL, FR, RL, RR (rad/s) and the total wheel torque
    /// (N m) sampled `dt` s after the previous sample.
    pub fn update(&mut self, wheels: [f64; 4], torque: f64, dt: f64) -> SlopeEstimate {
        let check = self.monitor.update(wheels, torque, dt);
        self.out.status = check.status;
        let usable = matches!(check.status, WheelStatus::Ok | WheelStatus::Dropout);
        if !usable {
            self.out.valid = false;
            return self.out;
        }
        if check.recovered {
            self.diff.reset(check.omega, 0.0);
        }
        let d = self.diff.update(check.omega, dt);
        let m = &self.model;
        let re = m.wheel_radius;
        let (vx, ax) = (re * d.value, re * d.rate);
        self.out.speed = vx;
        self.out.accel = ax;
        if !torque.is_finite() {
            self.out.valid = false;
            return self.out;
        }
        let fx = (torque - 4.0 * m.wheel_inertia * d.rate) / re;
        let s = (fx - m.drag(vx) - m.mass * ax) / (m.mass * crate::G);
        self.out.fx = fx;
        let slope = m.slope_from_ratio(s);
        if slope.is_finite() {
            self.out.slope = slope;
        }
        self.out.valid = check.valid && slope.is_finite();
        self.out
    }

    /// The last output.
    pub fn estimate(&self) -> SlopeEstimate {
        self.out
    }
}
