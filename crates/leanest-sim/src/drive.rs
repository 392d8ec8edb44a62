//! The rider's throttle and brake in time: tracking the speed plan.
//!
//! State `(s, v, a)`. The commanded acceleration is the plan's own
//! acceleration at the current position plus a speed-error feedback,
//! `a_cmd = d(v_p^2/2)/ds + k (v_p(s) - v)`, clamped to the machine's limits;
//! the actual acceleration follows it through a first-order lag (the rider's
//! and the drivetrain's response), which keeps the jerk finite so pitch and
//! accelerometers stay physical. At a stop the machine stands still for the
//! dwell time, then starts the next leg.

use crate::plan::Leg;
use crate::vehicle::{RiderConfig, VehicleConfig};

/// Longitudinal motion on the fine time grid, `t_k = k * dt`.
#[derive(Debug, Clone, Default)]
pub struct Drive {
    /// Fine time step, s.
    pub dt: f64,
    /// Distance along the road, m.
    pub s: Vec<f64>,
    /// Speed, m/s.
    pub v: Vec<f64>,
    /// Longitudinal acceleration, m/s^2.
    pub a: Vec<f64>,
}

/// Why a drive could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    /// The rider did not reach the end of the road in a reasonable time.
    #[error("the ride did not reach the end of the road within {limit_s:.0} s (stuck at s = {s:.1} m of {length:.1} m)")]
    Stuck {
        /// Position reached, m.
        s: f64,
        /// Road length, m.
        length: f64,
        /// Time allowed, s.
        limit_s: f64,
    },
}

/// Ride the legs from the start of the road to its end.
pub fn drive(
    legs: &[Leg],
    length: f64,
    vehicle: &VehicleConfig,
    rider: &RiderConfig,
    dt: f64,
) -> Result<Drive, DriveError> {
    let mut out = Drive {
        dt,
        ..Default::default()
    };
    let (mut s, mut a) = (0.0f64, 0.0f64);
    let mut v = legs.first().map_or(0.0, |l| l.at(0.0).0);
    let lag = 1.0 - (-dt / rider.accel_lag.max(dt)).exp();
    // Generous: the whole road at 1 m/s plus every dwell.
    let limit_s = length + legs.iter().map(|l| l.dwell).sum::<f64>() + 60.0;
    let mut leg = 0;
    let mut dwell_left: Option<f64> = None;
    loop {
        out.s.push(s);
        out.v.push(v);
        out.a.push(a);
        if s >= length || leg >= legs.len() {
            return Ok(out);
        }
        if out.s.len() as f64 * dt > limit_s {
            return Err(DriveError::Stuck { s, length, limit_s });
        }
        if let Some(left) = dwell_left {
            if left > 0.0 {
                dwell_left = Some(left - dt);
                continue;
            }
            dwell_left = None;
            leg += 1;
            if leg >= legs.len() {
                return Ok(out);
            }
        }
        let l = &legs[leg];
        let (vp, ap) = l.at(s.max(l.s0));
        let mut cmd = (ap + rider.speed_gain * (vp - v))
            .clamp(-1.1 * vehicle.brake_max, 1.1 * vehicle.accel_max);
        let at_stop = l.ends_in_stop && l.s1 - s < 2.0;
        if at_stop {
            // The last metres before a stop line: keep braking gently so the
            // machine comes to rest instead of creeping up to the line.
            cmd = cmd.min(-0.5);
        }
        // Acceleration linear over the step, speed and distance integrated
        // exactly for it: the second difference of `s` is then `a` itself, so
        // accelerometers and positions agree.
        let mut a_next = a + lag * (cmd - a);
        let mut v_next = v + 0.5 * dt * (a + a_next);
        if v_next < 0.0 {
            // Come to rest exactly at the end of the step.
            a_next = -2.0 * v / dt - a;
            v_next = 0.0;
        }
        s += dt * v + dt * dt * (2.0 * a + a_next) / 6.0;
        v = v_next;
        a = a_next;
        if at_stop && v < 0.02 {
            v = 0.0;
            a = 0.0;
            dwell_left = Some(l.dwell);
        }
    }
}
