//! Madgwick's gradient-descent AHRS, IMU version (gyro + accelerometer), with
//! the gain the popular library ships (`beta = 0.1`), in NED / FRD.
//!
//! With `d = [0, 0, 1]` (down) and `a` = gravity's measured direction in the
//! body (`-f/|f|`), the objective is `F(q) = R(q)^T d - a`:
//!
//! ```text
//! F = [2(xz - wy) - ax, 2(wx + yz) - ay, 2(1/2 - x^2 - y^2) - az]
//! J = [[-2y, 2z, -2w, 2x], [2x, 2w, 2z, 2y], [0, -4x, -4y, 0]]
//! q_dot = 0.5 q (x) (0, omega) - beta * (J^T F)/|J^T F|
//! ```
//!
//! integrated with the sample's `dt` and renormalised. Starts at identity
//! (level, heading north), as the library does. Being gravity-referenced, in
//! a sustained coordinated turn it is pulled towards the apparent vertical,
//! i.e. towards upright.

use super::quaternion::{gravity_from_acc, Quaternion};
use crate::math::sqrt;
use crate::roll::{ImuSample, RollEstimate, RollEstimator};

/// The library's default gain.
// A baseline's conventional gain (Madgwick's), not tuned here; not re-checked on tune.
pub const DEFAULT_BETA: f64 = 0.1;

/// Madgwick IMU filter (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Madgwick {
    beta: f64,
    q: Quaternion,
}

impl Madgwick {
    /// With gain `beta` (rad/s); a non-finite or negative gain gives the default.
    pub fn new(beta: f64) -> Self {
        Madgwick {
            beta: if beta.is_finite() && beta >= 0.0 {
                beta
            } else {
                DEFAULT_BETA
            },
            q: Quaternion::default(),
        }
    }

    /// Current attitude quaternion.
    pub fn quaternion(&self) -> Quaternion {
        self.q
    }
}

impl RollEstimator for Madgwick {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let w = [
            c.gyro_x.unwrap_or(0.0),
            c.gyro_y.unwrap_or(0.0),
            c.gyro_z.unwrap_or(0.0),
        ];
        let mut qd = self.q.derivative(w);
        if let Some(a) = c.acc.and_then(|f| gravity_from_acc(f.to_array())) {
            let [q0, q1, q2, q3] = self.q.0;
            let f = [
                2.0 * (q1 * q3 - q0 * q2) - a[0],
                2.0 * (q0 * q1 + q2 * q3) - a[1],
                2.0 * (0.5 - q1 * q1 - q2 * q2) - a[2],
            ];
            let g = [
                -2.0 * q2 * f[0] + 2.0 * q1 * f[1],
                2.0 * q3 * f[0] + 2.0 * q0 * f[1] - 4.0 * q1 * f[2],
                -2.0 * q0 * f[0] + 2.0 * q3 * f[1] - 4.0 * q2 * f[2],
                2.0 * q1 * f[0] + 2.0 * q2 * f[1],
            ];
            let n = sqrt(g.iter().map(|v| v * v).sum::<f64>());
            if n > 1e-12 {
                for i in 0..4 {
                    qd[i] -= self.beta * g[i] / n;
                }
            }
        }
        self.q.step(qd, c.dt);
        RollEstimate {
            roll: self.q.roll(),
            valid: true,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "madgwick"
    }
}
