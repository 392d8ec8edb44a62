//! The one kinematic state every virtual sensor reads.
//!
//! The reference point is the tyre contact point on the road centre line;
//! sensors sit at a lever arm from it in the body frame. Everything a sensor
//! needs is here, so no sensor recomputes kinematics of its own.

use leanest_core::kinematics::{Attitude, AttitudeRates, Body, Ned};

/// Ground truth at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TruthSample {
    /// Time, s.
    pub t: f64,
    /// Reference-point position in the local NED frame of the ride's origin, m.
    pub pos: Ned,
    /// Reference-point velocity, NED, m/s.
    pub vel: Ned,
    /// Reference-point acceleration, NED, m/s^2 (gravity not included).
    pub acc: Ned,
    /// Body attitude.
    pub att: Attitude,
    /// Attitude-angle rates.
    pub att_rates: AttitudeRates,
    /// Body angular rate (FRD), rad/s: what a perfect gyro triad reads.
    pub omega: Body,
    /// Time derivative of the body-frame components of `omega`, rad/s^2.
    pub omega_dot: Body,
    /// Speed along the path, m/s (>= 0).
    pub speed: f64,
    /// Longitudinal acceleration `d speed / dt`, m/s^2.
    pub accel_long: f64,
    /// Distance travelled along the path, m.
    pub distance: f64,
    /// Horizontal path curvature `d heading / ds`, 1/m, positive turning right.
    pub curvature: f64,
    /// Road slope, rad, positive uphill in the direction of travel.
    pub slope: f64,
    /// Road bank, rad, positive right side low.
    pub bank: f64,
    /// Roll relative to the road surface, rad (`roll - bank`).
    pub road_roll: f64,
    /// Longitudinal tyre slip ratio (wheel surface speed / ground speed - 1):
    /// positive when driving, negative when braking.
    pub wheel_slip: f64,
}
