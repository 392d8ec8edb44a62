//! The three-step slope cascade of Jaballah et al.
//!
//! 1. A sliding-mode observer (the paper's first-order one, the
//!    super-twisting one or Levant's second-order one) on the mean wheel
//!    speed gives `omega` and `omega'`. The known vehicle dynamics go in as the model term the paper
//!    allows (its rate equation read with a known model term, docs/methods.md
//!    section 3.4): wheel and
//!    body equations summed (`Fx` eliminated),
//!    `omega' = u + d`, `u = (Tf/Re - D(Re omega)) / (Me Re)`,
//!    `d = -M g (sin sigma + Crr cos sigma) / (Me Re)`, `Me = M + 4 Jw/Re^2`
//!    ([`CarModel::wheel_drive`]). The sliding term then only has to track
//!    `d`, whose rate is bounded by the road's slope rate
//!    (`|d'| <= M g |sigma'| / (Me Re)`, ~1.5 rad/s^3 at 0.05 rad/s) instead
//!    of the whole wheel jerk (driver, drag, slope: ~9 rad/s^3 at
//!    3 m/s^3): its gains, and hence its chattering, drop by that ratio.
//!    `vx = Re omega`, `vx' = Re omega'` with `omega' = u + x2`.
//! 2. Wheel equation summed over the four wheels, `4 Jw omega' = Tf - Re Fx`:
//!    `Fx = (Tf - 4 Jw omega') / Re`.
//! 3. Body equation: `s = (Fx - 0.5 rho Cx A vx^2 - M vx') / (M g)
//!    = sin(sigma) + Crr cos(sigma)`, solved for `sigma`
//!    ([`CarModel::slope_from_ratio`]; the paper has `Crr = 0`, where this
//!    is its `asin(s)`). Steps 2 and 3 together give exactly
//!    `s = -Me Re x2 / (M g)`: the slope is the observer's `x2` rescaled.
//!
//! While the [`WheelMonitor`] says the wheels cannot be trusted (lock, spin,
//! standstill, no data) or the torque is missing, the estimate holds its last
//! value and is flagged invalid; it never becomes NaN. At the first usable
//! sample after that, the speed state restarts at the measurement and the
//! slope state carries on from the held value, and the estimate stays
//! flagged until the observer is sliding again
//! ([`crate::observer::reconverge`]).

use super::differentiator::Differentiator;
use super::model::CarModel;
use super::reconverge::Reconvergence;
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
    /// The differentiator has a state (first sample seen or state given).
    started: bool,
    /// Restart the speed state at the next usable sample.
    resync: bool,
    /// Whether the observer slides again after a fault.
    reconverge: Reconvergence,
}

impl<D: Differentiator> SlopeCascade<D> {
    /// A cascade for `model` using the differentiator `diff` (rad/s units).
    pub fn new(model: CarModel, diff: D) -> Self {
        let limits = WheelLimits::new(model.wheel_radius);
        SlopeCascade {
            model,
            monitor: WheelMonitor::new(limits),
            diff,
            out: SlopeEstimate {
                slope: 0.0,
                speed: 0.0,
                accel: 0.0,
                fx: 0.0,
                valid: false,
                status: WheelStatus::NoData,
            },
            started: false,
            resync: false,
            reconverge: Reconvergence::new(limits.settle),
        }
    }

    /// Start with a given slope (the value held until the first valid sample).
    pub fn with_slope(mut self, slope: f64) -> Self {
        if slope.is_finite() {
            self.out.slope = slope;
        }
        self
    }

    /// Start from a given (possibly wrong) state: slope `slope` (rad) and
    /// speed `speed` (m/s), for convergence tests.
    pub fn with_state(mut self, slope: f64, speed: f64) -> Self {
        if slope.is_finite() && speed.is_finite() {
            let m = self.model;
            self.out.slope = slope;
            self.diff
                .reset(speed / m.wheel_radius, m.wheel_grade(slope));
            self.started = true;
        }
        self
    }

    /// The differentiator's state (`value` wheel speed rad/s, `rate` the
    /// slope's share `d` of the wheel acceleration, rad/s^2).
    pub fn state(&self) -> super::differentiator::Derivative {
        self.diff.state()
    }

    /// Feed wheel speeds FL, FR, RL, RR (rad/s) and the total wheel torque
    /// (N m) sampled `dt` s after the previous sample.
    pub fn update(&mut self, wheels: [f64; 4], torque: f64, dt: f64) -> SlopeEstimate {
        self.update_corrected(wheels, torque, torque, dt)
    }

    /// [`SlopeCascade::update`] with the model fed `torque` (N m, e.g. the
    /// [`crate::observer::TorqueCalibration`]'s) while the wheel monitor
    /// judges lock and spin by the sign of the measured `raw` torque.
    pub fn update_corrected(
        &mut self,
        wheels: [f64; 4],
        raw: f64,
        torque: f64,
        dt: f64,
    ) -> SlopeEstimate {
        let check = self.monitor.update(wheels, raw, dt);
        self.out.status = check.status;
        let usable = matches!(check.status, WheelStatus::Ok | WheelStatus::Dropout);
        if !usable || !torque.is_finite() {
            self.out.valid = false;
            self.resync |= self.started;
            self.reconverge.fault();
            return self.out;
        }
        let m = self.model;
        if !self.started {
            // Level road until told otherwise (the held initial slope).
            self.diff.reset(check.omega, m.wheel_grade(self.out.slope));
            self.started = true;
        } else if check.recovered || self.resync {
            let d = self.diff.state().rate;
            self.diff.reset(check.omega, d);
        }
        self.resync = false;
        let residual = check.omega - self.diff.state().value;
        let u = m.wheel_drive(self.diff.state().value, torque);
        let d = self.diff.update_with(check.omega, u, dt);
        let re = m.wheel_radius;
        let omega_dot = u + d.rate;
        let (vx, ax) = (re * d.value, re * omega_dot);
        self.out.speed = vx;
        self.out.accel = ax;
        let fx = (torque - 4.0 * m.wheel_inertia * omega_dot) / re;
        let s = (fx - m.drag(vx) - m.mass * ax) / (m.mass * crate::G);
        self.out.fx = fx;
        let slope = m.slope_from_ratio(s);
        if slope.is_finite() {
            self.out.slope = slope;
        }
        let sliding = self.reconverge.update(residual, check.valid, dt);
        self.out.valid = sliding && slope.is_finite();
        self.out
    }

    /// The last output.
    pub fn estimate(&self) -> SlopeEstimate {
        self.out
    }
}
