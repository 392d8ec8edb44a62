//! The driver: a speed plan on the course and the wheel torque that follows it.
//!
//! Target: the course's cruising speed, lowered ahead of every slower
//! stretch so the car arrives at it braking at `decel`:
//! `v_plan(s) = min over s' in [s, s + horizon] of sqrt(v_t(s')^2 + 2 decel (s' - s))`.
//! Demand `a_des = clamp(gain (v_plan - v), -decel, accel)`, moved towards at
//! most `jerk` m/s^3 (smooth pedals). Torque by inverse dynamics, the driver
//! "knowing" the car: `T = Re (Me a + drag + M g (sin sigma + Crr cos sigma))`,
//! `Me = M + 4 Jw / Re^2`; the speed loop closes through `v`.

use super::params::CarParams;
use crate::road::Course;
use leanest_core::G;

/// The driver's comfort limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriverLimits {
    /// Largest acceleration used, m/s^2.
    pub accel: f64,
    /// Largest planned deceleration, m/s^2.
    pub decel: f64,
    /// Pedal rate, m/s^3.
    pub jerk: f64,
    /// Speed-error gain, 1/s.
    pub gain: f64,
}

impl Default for DriverLimits {
    fn default() -> Self {
        DriverLimits {
            accel: 1.5,
            decel: 2.0,
            jerk: 1.0,
            gain: 0.4,
        }
    }
}

/// A driver following `course`.
#[derive(Debug, Clone)]
pub struct Driver {
    limits: DriverLimits,
    a_cmd: f64,
}

impl Driver {
    /// A driver with `limits`.
    pub fn new(limits: DriverLimits) -> Self {
        Driver { limits, a_cmd: 0.0 }
    }

    /// Planned speed at `s` (module docs).
    pub fn plan(&self, course: &Course, s: f64) -> f64 {
        let d = self.limits.decel;
        let vt = course.target_speed(s);
        let horizon = vt * vt / (2.0 * d) + 50.0;
        let mut best = vt;
        let mut ds = 5.0;
        while ds <= horizon {
            let v = course.target_speed(s + ds);
            best = best.min((v * v + 2.0 * d * ds).sqrt());
            ds += 5.0;
        }
        best
    }

    /// Total wheel torque for the next `dt` at distance `s`, speed `v`.
    pub fn torque(&mut self, p: &CarParams, course: &Course, s: f64, v: f64, dt: f64) -> f64 {
        let l = self.limits;
        let target = self.plan(course, s);
        let a_des = (l.gain * (target - v)).clamp(-l.decel, l.accel);
        let da = (a_des - self.a_cmd).clamp(-l.jerk * dt, l.jerk * dt);
        self.a_cmd += da;
        let sigma = course.road.slope(s);
        let re = p.wheel_radius;
        let me = p.mass + 4.0 * p.wheel_inertia / (re * re);
        let drag = 0.5 * p.air_density * p.drag_area * v * v;
        let grade = p.mass * G * (sigma.sin() + p.rolling_resistance * sigma.cos());
        re * (me * self.a_cmd + drag + grade)
    }
}
