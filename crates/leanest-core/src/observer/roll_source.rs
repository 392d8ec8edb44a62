//! The absolute roll the bank estimator needs, made explicit.
//!
//! Jaballah et al. take the absolute roll `phi` (their `theta_x`) as measured
//! and never say by what. Here it comes from the two sensors an ESC cluster
//! already has, split in frequency as in Boniolo et al.:
//!
//! * **HF: the roll-rate gyro.** With `R = Rz(psi) Ry(sigma) Rx(phi)` (road
//!   tangent first, then roll about it) the body rates are
//!   `p = phi' - psi' sin(sigma)`, `r = psi' cos(sigma) cos(phi) - sigma' sin(phi)`,
//!   so `phi' ~= p + r tan(sigma)`.
//! * **LF: lateral kinematics.** The lateral specific force at the centre of
//!   gravity is `ay_s = (v beta)' + v psi' cos(sigma) cos(phi) - g cos(sigma)
//!   sin(phi)` (the lateral velocity's rate, side slip `beta`, plus the
//!   horizontal speed `v cos(sigma)` times the heading rate), and
//!   `v psi' cos(sigma) cos(phi) ~= v r` (dropping the small
//!   `sigma' sin(phi)` of `r`), so
//!   `sin(phi) = (v r + (v beta)' - ay_s) / (g cos(sigma))`. `(v beta)'`
//!   comes from the single-track model of [`crate::observer::side_slip`]
//!   (the car's rear axle and tyres; zero without them). This needs no
//!   steady state and no suspension model, only speed, yaw rate and the
//!   lateral accelerometer. Its errors: accelerometer and yaw-gyro biases
//!   (`b_a / g`, `v b_r / g`), the roll acceleration `h phi''` the CG-mounted
//!   accelerometer also feels, and what the single-track model gets wrong of
//!   the slip (the tyres' real cornering stiffness, load transfer).
//!
//! Complementary blend with cut-off `fc`, `a = exp(-2 pi fc dt)`:
//! `phi[k] = a (phi[k-1] + dt phi'_gyro) + (1 - a) phi_LF` — exactly
//! `HF(int phi'_gyro) + LF(phi_LF)` with the first-order split of
//! [`crate::split`]: a gyro bias `b` leaves `b / (2 pi fc)`.
//!
//! Zero offsets of `gyro_x`, `gyro_z`, `acc_x` and `acc_y` are taken as
//! their means over the opening straight, level, constant-speed stretch
//! every scenario starts with (`cal_time` s), as Boniolo et al. did.

use super::model::CarModel;
use super::side_slip::LateralVelocity;
use crate::math::{asin, cos, exp, tan};

/// Means of the zero-reading channels over the opening straight.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StraightZero {
    cal_time: f64,
    elapsed: f64,
    n: [u32; 4],
    sum: [f64; 4],
    zero: [f64; 4],
    done: bool,
}

impl StraightZero {
    /// Average the first `cal_time` s (0 = no calibration, zeros stay 0).
    pub fn new(cal_time: f64) -> Self {
        let cal_time = if cal_time.is_finite() {
            cal_time.max(0.0)
        } else {
            0.0
        };
        StraightZero {
            cal_time,
            done: cal_time == 0.0,
            ..Default::default()
        }
    }

    /// Feed `[gyro_x, gyro_z, acc_x, acc_y]`; returns them minus the zeros
    /// known so far (raw during calibration).
    #[allow(clippy::needless_range_loop)]
    pub fn update(&mut self, raw: [f64; 4], dt: f64) -> [f64; 4] {
        if !self.done {
            for i in 0..4 {
                if raw[i].is_finite() {
                    self.sum[i] += raw[i];
                    self.n[i] += 1;
                }
            }
            if dt.is_finite() && dt > 0.0 {
                self.elapsed += dt;
            }
            if self.elapsed >= self.cal_time {
                for i in 0..4 {
                    if self.n[i] > 0 {
                        self.zero[i] = self.sum[i] / f64::from(self.n[i]);
                    }
                }
                self.done = true;
            }
        }
        let mut out = raw;
        for (o, z) in out.iter_mut().zip(self.zero) {
            *o -= z;
        }
        out
    }

    /// Whether the calibration is complete.
    pub fn is_done(&self) -> bool {
        self.done
    }
}

/// Absolute roll from roll-rate gyro and lateral kinematics (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AbsoluteRoll {
    wc: f64,
    phi: f64,
    started: bool,
    slip: Option<LateralVelocity>,
}

impl AbsoluteRoll {
    /// Blend with cut-off `fc_hz` (non-finite or negative: 0, gyro only).
    pub fn new(fc_hz: f64) -> Self {
        let fc = if fc_hz.is_finite() {
            fc_hz.max(0.0)
        } else {
            0.0
        };
        AbsoluteRoll {
            wc: 2.0 * core::f64::consts::PI * fc,
            phi: 0.0,
            started: false,
            slip: None,
        }
    }

    /// The same blend with the side slip's `(v beta)'` of `model`'s
    /// single-track model taken out of the lateral kinematics (module docs).
    pub fn with_side_slip(mut self, model: &CarModel) -> Self {
        self.slip = Some(LateralVelocity::new(model));
        self
    }

    /// The LF roll `asin((v r - ay_s) / (g cos(sigma)))`, or NaN.
    pub fn kinematic(speed: f64, gyro_z: f64, acc_y: f64, slope: f64) -> f64 {
        let c = cos(slope);
        let s = (speed * gyro_z - acc_y) / (crate::G * c);
        if s.is_finite() {
            asin(s.clamp(-1.0, 1.0))
        } else {
            f64::NAN
        }
    }

    /// One step: roll rate `gyro_x`, yaw rate `gyro_z` (rad/s, zeroed),
    /// lateral specific force `acc_y` (m/s^2), speed (m/s), the current slope
    /// estimate (rad). Missing inputs: the missing branch holds.
    pub fn update(
        &mut self,
        gyro_x: f64,
        gyro_z: f64,
        acc_y: f64,
        speed: f64,
        slope: f64,
        dt: f64,
    ) -> f64 {
        let slope = if slope.is_finite() { slope } else { 0.0 };
        let dvy = match &mut self.slip {
            Some(s) => s.update(speed, gyro_z, dt),
            None => 0.0,
        };
        let lf = Self::kinematic(speed, gyro_z, acc_y - dvy, slope);
        if !self.started {
            if lf.is_finite() {
                self.phi = lf;
                self.started = true;
            }
            return self.phi;
        }
        if !(dt.is_finite() && dt > 0.0) {
            return self.phi;
        }
        let rate = gyro_x
            + if gyro_z.is_finite() {
                gyro_z * tan(slope)
            } else {
                0.0
            };
        let hf = if rate.is_finite() {
            self.phi + dt * rate
        } else {
            self.phi
        };
        self.phi = if lf.is_finite() {
            let a = exp(-self.wc * dt);
            a * hf + (1.0 - a) * lf
        } else {
            hf
        };
        self.phi
    }

    /// Current roll, rad.
    pub fn roll(&self) -> f64 {
        self.phi
    }
}
