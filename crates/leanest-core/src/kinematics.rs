//! Attitude kinematics in the project's one convention.
//!
//! The attitude is `R = Rz(psi) * Rx(phi) * Ry(theta)`, mapping body (FRD)
//! vectors to world (NED) vectors. Differentiating `R^T * dR/dt` gives the
//! body angular rate (what a gyro triad strapped to the body reads):
//!
//! ```text
//! wx = cos(theta)*phi_dot - sin(theta)*cos(phi)*psi_dot
//! wy = theta_dot + sin(phi)*psi_dot
//! wz = sin(theta)*phi_dot + cos(theta)*cos(phi)*psi_dot
//! ```
//!
//! and its inverse, singular only at `|phi| = 90 degrees`:
//!
//! ```text
//! phi_dot   = cos(theta)*wx + sin(theta)*wz
//! psi_dot   = (cos(theta)*wz - sin(theta)*wx) / cos(phi)
//! theta_dot = wy - sin(phi)*psi_dot
//! ```
//!
//! The 45-degree gyros of Boniolo et al. sense along body y and z turned by
//! +45 degrees about x: `w_y45 = (wy + wz)/sqrt(2)`, `w_z45 = (wz - wy)/sqrt(2)`.

use crate::math::{cos, sin};

/// Attitude angles in radians, `R = Rz(yaw) * Rx(roll) * Ry(pitch)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Attitude {
    /// Heading `psi`, clockwise from north seen from above.
    pub yaw: f64,
    /// Roll `phi`, positive leaning right.
    pub roll: f64,
    /// Pitch `theta`, positive nose up.
    pub pitch: f64,
}

/// Time derivatives of the attitude angles, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AttitudeRates {
    /// `psi_dot`.
    pub yaw: f64,
    /// `phi_dot`.
    pub roll: f64,
    /// `theta_dot`.
    pub pitch: f64,
}

/// A vector with components in the body frame (FRD), e.g. angular rates or
/// specific force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Body {
    /// Forward component.
    pub x: f64,
    /// Right component.
    pub y: f64,
    /// Down component.
    pub z: f64,
}

/// A vector with components in the local world frame (NED).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ned {
    /// North component.
    pub n: f64,
    /// East component.
    pub e: f64,
    /// Down component.
    pub d: f64,
}

impl Body {
    /// Build from an array `[x, y, z]`.
    pub const fn from_array(a: [f64; 3]) -> Self {
        Body {
            x: a[0],
            y: a[1],
            z: a[2],
        }
    }
    /// Components as `[x, y, z]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

impl Ned {
    /// Build from an array `[n, e, d]`.
    pub const fn from_array(a: [f64; 3]) -> Self {
        Ned {
            n: a[0],
            e: a[1],
            d: a[2],
        }
    }
    /// Components as `[n, e, d]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.n, self.e, self.d]
    }
}

/// Body-to-world rotation matrix `Rz(yaw) * Rx(roll) * Ry(pitch)`, row-major.
pub fn rotation(att: Attitude) -> [[f64; 3]; 3] {
    let (sp, cp) = (sin(att.yaw), cos(att.yaw));
    let (sr, cr) = (sin(att.roll), cos(att.roll));
    let (st, ct) = (sin(att.pitch), cos(att.pitch));
    // Rz*Rx*Ry multiplied out.
    [
        [cp * ct - sp * sr * st, -sp * cr, cp * st + sp * sr * ct],
        [sp * ct + cp * sr * st, cp * cr, sp * st - cp * sr * ct],
        [-cr * st, sr, cr * ct],
    ]
}

/// Express a body-frame vector in the world frame: `R * v`.
pub fn body_to_world(att: Attitude, v: Body) -> Ned {
    let r = rotation(att);
    let a = v.to_array();
    let row = |i: usize| r[i][0] * a[0] + r[i][1] * a[1] + r[i][2] * a[2];
    Ned {
        n: row(0),
        e: row(1),
        d: row(2),
    }
}

/// Express a world-frame vector in the body frame: `R^T * v`.
pub fn world_to_body(att: Attitude, v: Ned) -> Body {
    let r = rotation(att);
    let a = v.to_array();
    let col = |j: usize| r[0][j] * a[0] + r[1][j] * a[1] + r[2][j] * a[2];
    Body {
        x: col(0),
        y: col(1),
        z: col(2),
    }
}

/// Body angular rate from attitude and attitude rates (exact, see module docs).
pub fn body_rates(att: Attitude, rates: AttitudeRates) -> Body {
    let (sr, cr) = (sin(att.roll), cos(att.roll));
    let (st, ct) = (sin(att.pitch), cos(att.pitch));
    Body {
        x: ct * rates.roll - st * cr * rates.yaw,
        y: rates.pitch + sr * rates.yaw,
        z: st * rates.roll + ct * cr * rates.yaw,
    }
}

/// Attitude rates from body angular rate: the inverse of [`body_rates`],
/// singular at `|roll| = 90 degrees` (a two-wheeler lying on the ground).
pub fn attitude_rates(att: Attitude, w: Body) -> AttitudeRates {
    let (sr, cr) = (sin(att.roll), cos(att.roll));
    let (st, ct) = (sin(att.pitch), cos(att.pitch));
    let yaw = (ct * w.z - st * w.x) / cr;
    AttitudeRates {
        roll: ct * w.x + st * w.z,
        yaw,
        pitch: w.y - sr * yaw,
    }
}

const FRAC_1_SQRT_2: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// Rates sensed by gyros on body y and z turned +45 degrees about body x:
/// returns `(w_y45, w_z45) = ((wy + wz)/sqrt(2), (wz - wy)/sqrt(2))`.
pub fn to_45(wy: f64, wz: f64) -> (f64, f64) {
    ((wy + wz) * FRAC_1_SQRT_2, (wz - wy) * FRAC_1_SQRT_2)
}

/// Body `(wy, wz)` rebuilt from the two 45-degree gyros: the inverse of [`to_45`].
pub fn from_45(w_y45: f64, w_z45: f64) -> (f64, f64) {
    (
        (w_y45 - w_z45) * FRAC_1_SQRT_2,
        (w_y45 + w_z45) * FRAC_1_SQRT_2,
    )
}

/// Wrap an angle to `(-pi, pi]`.
pub fn wrap_pi(a: f64) -> f64 {
    use core::f64::consts::PI;
    let w = crate::math::remainder(a, 2.0 * PI);
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matmul(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    }

    fn rx(a: f64) -> [[f64; 3]; 3] {
        [
            [1.0, 0.0, 0.0],
            [0.0, cos(a), -sin(a)],
            [0.0, sin(a), cos(a)],
        ]
    }
    fn ry(a: f64) -> [[f64; 3]; 3] {
        [
            [cos(a), 0.0, sin(a)],
            [0.0, 1.0, 0.0],
            [-sin(a), 0.0, cos(a)],
        ]
    }
    fn rz(a: f64) -> [[f64; 3]; 3] {
        [
            [cos(a), -sin(a), 0.0],
            [sin(a), cos(a), 0.0],
            [0.0, 0.0, 1.0],
        ]
    }

    const ATT: Attitude = Attitude {
        yaw: 2.3,
        roll: 0.9,
        pitch: -0.2,
    };

    #[test]
    fn rotation_is_the_product_of_elementary_rotations() {
        let want = matmul(rz(ATT.yaw), matmul(rx(ATT.roll), ry(ATT.pitch)));
        let got = rotation(ATT);
        for i in 0..3 {
            for j in 0..3 {
                assert!((want[i][j] - got[i][j]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn signs_follow_the_convention() {
        // Leaning right puts body y below the horizon (positive down).
        let y = body_to_world(
            Attitude {
                roll: 0.3,
                ..Default::default()
            },
            Body {
                x: 0.0,
                y: 1.0,
                z: 0.0,
            },
        );
        assert!(y.d > 0.0);
        // Nose up puts body x above the horizon (negative down).
        let x = body_to_world(
            Attitude {
                pitch: 0.3,
                ..Default::default()
            },
            Body {
                x: 1.0,
                y: 0.0,
                z: 0.0,
            },
        );
        assert!(x.d < 0.0);
        // Yaw 90 degrees points the nose east.
        let x = body_to_world(
            Attitude {
                yaw: core::f64::consts::FRAC_PI_2,
                ..Default::default()
            },
            Body {
                x: 1.0,
                y: 0.0,
                z: 0.0,
            },
        );
        assert!((x.e - 1.0).abs() < 1e-15);
    }

    #[test]
    fn body_rates_match_a_numerical_derivative_of_the_rotation() {
        // w_hat = R^T dR/dt, by central differences of R along a linear path.
        let rates = AttitudeRates {
            yaw: 0.4,
            roll: -0.7,
            pitch: 0.25,
        };
        let h = 1e-6;
        let at = |s: f64| Attitude {
            yaw: ATT.yaw + s * rates.yaw,
            roll: ATT.roll + s * rates.roll,
            pitch: ATT.pitch + s * rates.pitch,
        };
        let (rp, rm, r0) = (rotation(at(h)), rotation(at(-h)), rotation(at(0.0)));
        let mut rdot = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                rdot[i][j] = (rp[i][j] - rm[i][j]) / (2.0 * h);
            }
        }
        let mut rt = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                rt[i][j] = r0[j][i];
            }
        }
        let w = matmul(rt, rdot);
        let got = body_rates(ATT, rates);
        assert!((w[2][1] - got.x).abs() < 1e-8);
        assert!((w[0][2] - got.y).abs() < 1e-8);
        assert!((w[1][0] - got.z).abs() < 1e-8);
    }

    #[test]
    fn attitude_rates_invert_body_rates() {
        let rates = AttitudeRates {
            yaw: 0.4,
            roll: -0.7,
            pitch: 0.25,
        };
        let back = attitude_rates(ATT, body_rates(ATT, rates));
        assert!((back.yaw - rates.yaw).abs() < 1e-14);
        assert!((back.roll - rates.roll).abs() < 1e-14);
        assert!((back.pitch - rates.pitch).abs() < 1e-14);
    }

    #[test]
    fn world_and_body_are_inverse() {
        let v = Ned {
            n: 1.0,
            e: -2.0,
            d: 0.5,
        };
        let b = body_to_world(ATT, world_to_body(ATT, v));
        assert!(
            (b.n - v.n).abs() < 1e-14 && (b.e - v.e).abs() < 1e-14 && (b.d - v.d).abs() < 1e-14
        );
    }

    #[test]
    fn gyro_45_round_trip() {
        let (a, b) = to_45(0.3, -1.1);
        let (wy, wz) = from_45(a, b);
        assert!((wy - 0.3).abs() < 1e-15 && (wz + 1.1).abs() < 1e-15);
    }

    #[test]
    fn wrap_pi_range() {
        use core::f64::consts::PI;
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(0.5 - 4.0 * PI) - 0.5).abs() < 1e-12);
    }
}
