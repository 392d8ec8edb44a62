//! Unit quaternions for the baseline AHRS filters, by hand.
//!
//! `q = [w, x, y, z]` rotates body (FRD) vectors to world (NED). Kinematics:
//! `q_dot = 0.5 * q (x) (0, omega)` with `omega` the body rate. The rotation
//! matrix's third row is `R^T * [0, 0, 1]`, gravity's direction in the body:
//! `[2(xz - wy), 2(yz + wx), w^2 - x^2 - y^2 + z^2]`. In this project's order
//! `R = Rz(psi)*Rx(phi)*Ry(theta)` that row is
//! `[-cos(phi) sin(theta), sin(phi), cos(phi) cos(theta)]`, so the roll is
//! `phi = asin(R_21) = asin(2(yz + wx))`.

use crate::math::{asin, sqrt};

/// A quaternion `[w, x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quaternion(pub [f64; 4]);

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion([1.0, 0.0, 0.0, 0.0])
    }
}

impl Quaternion {
    /// `0.5 * q (x) (0, w)`, the attitude derivative for body rate `w`.
    pub fn derivative(&self, w: [f64; 3]) -> [f64; 4] {
        let [a, b, c, d] = self.0;
        [
            0.5 * (-b * w[0] - c * w[1] - d * w[2]),
            0.5 * (a * w[0] + c * w[2] - d * w[1]),
            0.5 * (a * w[1] - b * w[2] + d * w[0]),
            0.5 * (a * w[2] + b * w[1] - c * w[0]),
        ]
    }

    /// `q + dt*qdot`, renormalised; a degenerate result resets to identity.
    pub fn step(&mut self, qdot: [f64; 4], dt: f64) {
        let mut q = self.0;
        for i in 0..4 {
            q[i] += dt * qdot[i];
        }
        let n = sqrt(q.iter().map(|v| v * v).sum::<f64>());
        *self = if n.is_finite() && n > 1e-12 {
            Quaternion([q[0] / n, q[1] / n, q[2] / n, q[3] / n])
        } else {
            Quaternion::default()
        };
    }

    /// Gravity's (downward) direction in the body, `R^T [0, 0, 1]`.
    pub fn down_in_body(&self) -> [f64; 3] {
        let [w, x, y, z] = self.0;
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            w * w - x * x - y * y + z * z,
        ]
    }

    /// Roll in the project's convention, `asin(2(yz + wx))`.
    pub fn roll(&self) -> f64 {
        asin(self.down_in_body()[1].clamp(-1.0, 1.0))
    }
}

/// Gravity's direction in the body from the specific force `f`:
/// `-f/|f|` (an accelerometer at rest reads the reaction, pointing up). `None`
/// for a zero or non-finite reading.
pub fn gravity_from_acc(f: [f64; 3]) -> Option<[f64; 3]> {
    let n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    (n.is_finite() && n > 1e-6).then(|| [-f[0] / n, -f[1] / n, -f[2] / n])
}

/// Cross product `a x b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{rotation, Attitude};

    #[test]
    fn integrating_a_pure_roll_rate_gives_the_roll() {
        let mut q = Quaternion::default();
        for _ in 0..1000 {
            let d = q.derivative([0.5, 0.0, 0.0]);
            q.step(d, 0.001);
        }
        assert!((q.roll() - 0.5).abs() < 1e-6);
    }

    #[test]
    fn down_in_body_is_the_rotation_third_row() {
        // Quaternion of Rz*Rx*Ry: product of the elementary half-angle ones.
        let att = Attitude {
            yaw: 1.1,
            roll: 0.7,
            pitch: -0.3,
        };
        let h = |a: f64| (crate::math::cos(a / 2.0), crate::math::sin(a / 2.0));
        let mul = |p: [f64; 4], q: [f64; 4]| {
            [
                p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
                p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
                p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
                p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0],
            ]
        };
        let (cz, sz) = h(att.yaw);
        let (cx, sx) = h(att.roll);
        let (cy, sy) = h(att.pitch);
        let q = Quaternion(mul(
            mul([cz, 0.0, 0.0, sz], [cx, sx, 0.0, 0.0]),
            [cy, 0.0, sy, 0.0],
        ));
        let r = rotation(att);
        let d = q.down_in_body();
        for j in 0..3 {
            assert!((d[j] - r[2][j]).abs() < 1e-14);
        }
        assert!((q.roll() - 0.7).abs() < 1e-14);
    }
}
