//! Mahony's explicit complementary filter, IMU version, with the popular
//! library's defaults: `twoKp = 2*0.5` (so `Kp = 0.5` rad/s per unit error)
//! and `twoKi = 0` (no integral term), in NED / FRD.
//!
//! With `v = R(q)^T [0, 0, 1]` (estimated gravity direction in the body) and
//! `a = -f/|f|` (measured), the error is `e = a x v` (`|e| = sin` of the angle
//! between them, about the axis that turns `v` onto `a`), and
//!
//! ```text
//! i += Ki*e*dt,   omega' = omega + Kp*e + i,   q_dot = 0.5 q (x) (0, omega')
//! ```
//!
//! Starts at identity. Gravity-referenced: sags towards upright in a
//! sustained turn.

use super::quaternion::{cross, gravity_from_acc, Quaternion};
use crate::roll::{ImuSample, RollEstimate, RollEstimator};

/// Library default proportional gain `Kp` (`twoKp/2`).
// A baseline's conventional gain (Mahony's reference code), not tuned here; not re-checked on tune.
pub const DEFAULT_KP: f64 = 0.5;
/// Library default integral gain `Ki` (`twoKi/2`).
pub const DEFAULT_KI: f64 = 0.0;

/// Mahony filter (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mahony {
    kp: f64,
    ki: f64,
    integral: [f64; 3],
    q: Quaternion,
}

impl Mahony {
    /// With gains `kp`, `ki` (non-finite or negative: the defaults).
    pub fn new(kp: f64, ki: f64) -> Self {
        let ok = |g: f64, d: f64| if g.is_finite() && g >= 0.0 { g } else { d };
        Mahony {
            kp: ok(kp, DEFAULT_KP),
            ki: ok(ki, DEFAULT_KI),
            integral: [0.0; 3],
            q: Quaternion::default(),
        }
    }
}

impl RollEstimator for Mahony {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let mut w = [
            c.gyro_x.unwrap_or(0.0),
            c.gyro_y.unwrap_or(0.0),
            c.gyro_z.unwrap_or(0.0),
        ];
        if let Some(a) = c.acc.and_then(|f| gravity_from_acc(f.to_array())) {
            let e = cross(a, self.q.down_in_body());
            for i in 0..3 {
                self.integral[i] += self.ki * e[i] * c.dt;
                w[i] += self.kp * e[i] + self.integral[i];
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
        "mahony"
    }
}
