//! The five rate gyros: body x, y, z and Boniolo's two 45-degree gyros.
//!
//! The 45-degree gyros sense along body y and z turned +45 degrees about x,
//! `y45 = (0, 1, 1)/sqrt(2)` and `z45 = (0, -1, 1)/sqrt(2)`, so that their
//! ideal readings are [`to_45`]`(wy, wz)`. A gyro reads the body angular rate
//! `omega` (the same anywhere on a rigid body, so no lever arm) through the
//! chain of [`InertialChannel`].

use super::channel::InertialChannel;
use super::config::GyroConfig;
use leanest_core::kinematics::{to_45, Body};

const H: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// Nominal sensing axes of gyros x, y, z, y45, z45 (body FRD).
pub const GYRO_AXES: [[f64; 3]; 5] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, H, H],
    [0.0, -H, H],
];

/// Random-stream ids of the gyros (0..5).
const FIRST_ID: u32 = 0;

/// The ideal readings `[wx, wy, wz, w_y45, w_z45]` of a perfect gyro set.
pub fn ideal_rates(omega: Body) -> [f64; 5] {
    let (y45, z45) = to_45(omega.y, omega.z);
    [omega.x, omega.y, omega.z, y45, z45]
}

/// Gyros x, y, z, y45, z45 (see module docs).
#[derive(Debug, Clone)]
pub struct GyroSet {
    channels: [InertialChannel; 5],
}

impl GyroSet {
    /// Five gyros with independent error realisations drawn from `seed`.
    pub fn new(cfg: &GyroConfig, errors: bool, seed: u64, fine_dt: f64) -> Self {
        let p = cfg.params();
        let make = |i: usize| {
            InertialChannel::new(&p, GYRO_AXES[i], errors, seed, FIRST_ID + i as u32, fine_dt)
        };
        GyroSet {
            channels: [make(0), make(1), make(2), make(3), make(4)],
        }
    }

    /// Advance one fine step with the true body rate at its end.
    pub fn step(&mut self, omega: Body) {
        for c in &mut self.channels {
            c.step(omega);
        }
    }

    /// Readings `[x, y, z, y45, z45]`, rad/s.
    pub fn read(&mut self, omega: Body) -> [f64; 5] {
        let mut out = [0.0; 5];
        for (o, c) in out.iter_mut().zip(&mut self.channels) {
            *o = c.read(omega);
        }
        out
    }

    /// Current total biases `[x, y, z, y45, z45]`, rad/s.
    pub fn bias(&self) -> [f64; 5] {
        let mut out = [0.0; 5];
        for (o, c) in out.iter_mut().zip(&self.channels) {
            *o = c.bias();
        }
        out
    }

    /// The individual channels (actual axes and gains, for tests and truth).
    pub fn channels(&self) -> &[InertialChannel; 5] {
        &self.channels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_45_axes_reproduce_to_45() {
        let w = Body {
            x: 0.1,
            y: -0.4,
            z: 0.7,
        };
        let ideal = ideal_rates(w);
        for (i, a) in GYRO_AXES.iter().enumerate() {
            let d = a[0] * w.x + a[1] * w.y + a[2] * w.z;
            assert!((d - ideal[i]).abs() < 1e-15, "axis {i}");
        }
    }
}
