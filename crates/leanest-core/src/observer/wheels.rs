//! Four wheel speeds to one trustworthy wheel speed, or a flag saying there
//! is none.
//!
//! The slope cascade needs `omega` for the wheel equation and `vx = Re omega`
//! for the body equation; both hold only while the tyres roll with small
//! slip. The monitor checks, per sample:
//!
//! * **dropout**: a wheel reads NaN, or zero without braking, while the
//!   others turn: its axle partner stands in (the car is still observable, status [`WheelStatus::Dropout`]);
//!   all four gone: [`WheelStatus::NoData`];
//! * **lock / spin**: the axle means disagree by more than
//!   `slip_tol * omega + slip_abs` (a braked axle locking, a driven axle
//!   spinning), or the mean wheel acceleration exceeds what the tyres can
//!   transmit, `|omega'| Re > a_max`, or a wheel reads (near) zero while the
//!   brakes act and others turn: lock when the torque brakes, spin when it
//!   drives;
//! * **standstill**: `omega Re < v_min` (a stopped car's wheel torque says
//!   nothing about the slope: the brakes hold it).
//!
//! After any invalid sample the output stays invalid for `settle` seconds of
//! good samples, so the differentiators (reset at the first good sample, see
//! [`WheelCheck::recovered`]) can converge again before anyone trusts them.

/// What the monitor found in one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelStatus {
    /// All four wheels consistent.
    Ok,
    /// One or more wheels missing, replaced by their axle partner.
    Dropout,
    /// A wheel (axle) locked or sliding under braking.
    Lock,
    /// A wheel (axle) spinning under drive.
    Spin,
    /// Too slow to observe anything.
    Standstill,
    /// No wheel speed at all.
    NoData,
}

/// The monitor's verdict on one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelCheck {
    /// Mean of the four wheel speeds (missing ones replaced), rad/s.
    pub omega: f64,
    /// Status of this sample.
    pub status: WheelStatus,
    /// Whether estimates built on this sample may be trusted.
    pub valid: bool,
    /// True on the first usable sample after an invalid stretch: reset the
    /// differentiators to the measurement here.
    pub recovered: bool,
}

/// Thresholds of the [`WheelMonitor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelLimits {
    /// Effective rolling radius, m.
    pub wheel_radius: f64,
    /// Relative axle-speed mismatch that counts as slip.
    pub slip_tol: f64,
    /// Absolute axle-speed mismatch that counts as slip, rad/s.
    pub slip_abs: f64,
    /// Largest longitudinal acceleration the tyres can transmit, m/s^2.
    pub a_max: f64,
    /// Slowest observable speed, m/s.
    pub v_min: f64,
    /// Good samples needed after an invalid stretch, s.
    pub settle: f64,
}

impl WheelLimits {
    /// Defaults for a car with wheel radius `re`: 4 % + 0.5 rad/s axle
    /// mismatch (well above tyre slip in normal driving, ~1 %), 1.3 g,
    /// 2 m/s, 1.5 s.
    pub fn new(re: f64) -> Self {
        WheelLimits {
            wheel_radius: re,
            slip_tol: 0.04,
            slip_abs: 0.5,
            a_max: 1.3 * crate::G,
            v_min: 2.0,
            settle: 1.5,
        }
    }
}

/// Streaming wheel-speed monitor (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelMonitor {
    limits: WheelLimits,
    last_omega: f64,
    bad_until: f64,
    clock: f64,
    was_invalid: bool,
}

impl WheelMonitor {
    /// A monitor with `limits`.
    pub fn new(limits: WheelLimits) -> Self {
        WheelMonitor {
            limits,
            last_omega: f64::NAN,
            bad_until: 0.0,
            clock: 0.0,
            // The differentiators initialise themselves on their first
            // sample (or keep a state given on purpose): no reset at start.
            was_invalid: false,
        }
    }

    /// Check one sample of wheel speeds FL, FR, RL, RR (rad/s), with the
    /// total wheel torque `torque` (N m, sign only) and step `dt`.
    pub fn update(&mut self, w: [f64; 4], torque: f64, dt: f64) -> WheelCheck {
        if dt.is_finite() && dt > 0.0 {
            self.clock += dt;
        }
        let lim = self.limits;
        let w_min = lim.v_min / lim.wheel_radius;
        let ok = |x: f64| x.is_finite() && x > 0.0;
        let any_turning = w.iter().any(|&x| ok(x) && x > w_min);
        let mut dropout = false;
        let mut axle = [f64::NAN; 2];
        for (a, pair) in [[w[0], w[1]], [w[2], w[3]]].iter().enumerate() {
            let good: [bool; 2] = [ok(pair[0]) || !any_turning, ok(pair[1]) || !any_turning];
            let val = |x: f64| if x.is_finite() { x.max(0.0) } else { 0.0 };
            axle[a] = match good {
                [true, true] => 0.5 * (val(pair[0]) + val(pair[1])),
                [true, false] => {
                    dropout = true;
                    val(pair[0])
                }
                [false, true] => {
                    dropout = true;
                    val(pair[1])
                }
                [false, false] => {
                    dropout = true;
                    f64::NAN
                }
            };
        }
        let all_nan = w.iter().all(|x| !x.is_finite());
        // A wheel reading zero while others turn and the brakes act is a
        // locked wheel, not a lost signal.
        let zero_braking =
            torque < 0.0 && any_turning && w.iter().any(|&x| x.is_finite() && x <= w_min);
        let omega = match (axle[0].is_finite(), axle[1].is_finite()) {
            (true, true) => 0.5 * (axle[0] + axle[1]),
            (true, false) => axle[0],
            (false, true) => axle[1],
            (false, false) => f64::NAN,
        };
        let status = if all_nan || !omega.is_finite() {
            WheelStatus::NoData
        } else if omega < w_min {
            WheelStatus::Standstill
        } else {
            let mismatch = axle[0].is_finite()
                && axle[1].is_finite()
                && crate::math::fabs(axle[0] - axle[1])
                    > lim.slip_tol * axle[0].max(axle[1]) + lim.slip_abs;
            let rate = if self.last_omega.is_finite() && dt.is_finite() && dt > 0.0 {
                crate::math::fabs(omega - self.last_omega) / dt
            } else {
                0.0
            };
            let too_fast = rate * lim.wheel_radius > lim.a_max;
            if mismatch || too_fast || zero_braking {
                if torque < 0.0 {
                    WheelStatus::Lock
                } else {
                    WheelStatus::Spin
                }
            } else if dropout {
                WheelStatus::Dropout
            } else {
                WheelStatus::Ok
            }
        };
        if omega.is_finite() {
            self.last_omega = omega;
        }
        let usable = matches!(status, WheelStatus::Ok | WheelStatus::Dropout);
        if !usable {
            self.bad_until = self.clock + lim.settle;
        }
        let recovered = usable && self.was_invalid;
        self.was_invalid = !usable;
        WheelCheck {
            omega,
            status,
            valid: usable && self.clock >= self.bad_until,
            recovered,
        }
    }
}
