//! The three accelerometers and the specific force they sense.
//!
//! An accelerometer at `r` (body FRD, from the reference point) measures the
//! specific force, its acceleration minus gravity, in body axes. With the
//! reference point's acceleration `a` (NED), `R` body to world, the body rate
//! `omega` and its derivative `omega_dot`, the point `p + R r` accelerates at
//! `a + R (omega_dot x r + omega x (omega x r))` (a rigid body: `r` is fixed
//! in the body, and the body-frame derivative of `omega` equals the inertial
//! one because `omega x omega = 0`). Gravity is `g = (0, 0, G)` in NED, so
//!
//! ```text
//! f_b = R^T (a - g) + omega_dot x r + omega x (omega x r)
//! ```
//!
//! At rest and level this is `(0, 0, -G)`; spinning at yaw rate `w` about the
//! reference point it adds the centripetal `-w^2 (r_x, r_y, 0)`.

use super::channel::InertialChannel;
use super::config::AccelConfig;
use crate::truth::TruthSample;
use leanest_core::kinematics::{world_to_body, Body, Ned};
use leanest_core::G;

/// Random-stream ids of the accelerometers (5..8).
const FIRST_ID: u32 = 5;

fn cross(a: Body, b: Body) -> Body {
    Body {
        x: a.y * b.z - a.z * b.y,
        y: a.z * b.x - a.x * b.z,
        z: a.x * b.y - a.y * b.x,
    }
}

/// Exact specific force at lever arm `r` (body FRD, m), m/s^2 (module docs).
pub fn specific_force(truth: &TruthSample, r: [f64; 3]) -> Body {
    let r = Body::from_array(r);
    let w = truth.omega;
    let lin = world_to_body(
        truth.att,
        Ned {
            n: truth.acc.n,
            e: truth.acc.e,
            d: truth.acc.d - G,
        },
    );
    let tang = cross(truth.omega_dot, r);
    let cent = cross(w, cross(w, r));
    Body {
        x: lin.x + tang.x + cent.x,
        y: lin.y + tang.y + cent.y,
        z: lin.z + tang.z + cent.z,
    }
}

/// Accelerometers x, y, z (see module docs and [`InertialChannel`]).
#[derive(Debug, Clone)]
pub struct AccelSet {
    channels: [InertialChannel; 3],
}

impl AccelSet {
    /// Three accelerometers with independent error realisations from `seed`.
    pub fn new(cfg: &AccelConfig, errors: bool, seed: u64, fine_dt: f64) -> Self {
        let p = cfg.params();
        let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let make = |i: usize| {
            InertialChannel::new(&p, axes[i], errors, seed, FIRST_ID + i as u32, fine_dt)
        };
        AccelSet {
            channels: [make(0), make(1), make(2)],
        }
    }

    /// Advance one fine step with the true specific force at its end.
    pub fn step(&mut self, f: Body) {
        for c in &mut self.channels {
            c.step(f);
        }
    }

    /// Readings `[x, y, z]`, m/s^2.
    pub fn read(&mut self, f: Body) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (o, c) in out.iter_mut().zip(&mut self.channels) {
            *o = c.read(f);
        }
        out
    }

    /// Current total biases `[x, y, z]`, m/s^2.
    pub fn bias(&self) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (o, c) in out.iter_mut().zip(&self.channels) {
            *o = c.bias();
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use leanest_core::kinematics::{body_to_world, Attitude};

    #[test]
    fn gravity_seen_by_a_tilted_sensor() {
        // f = R^T (0, 0, -G) = -G * (third row of R)
        //   = (G cos(phi) sin(theta), -G sin(phi), -G cos(phi) cos(theta)):
        // leaning right, the reaction to gravity points to the body's left.
        let att = Attitude {
            roll: 0.5,
            pitch: 0.2,
            yaw: 1.0,
        };
        let t = TruthSample {
            att,
            ..Default::default()
        };
        let f = specific_force(&t, [0.0; 3]);
        let (sr, cr, st, ct) = (0.5f64.sin(), 0.5f64.cos(), 0.2f64.sin(), 0.2f64.cos());
        assert!((f.x - G * cr * st).abs() < 1e-12);
        assert!((f.y + G * sr).abs() < 1e-12);
        assert!((f.z + G * cr * ct).abs() < 1e-12);
        let back = body_to_world(att, f);
        assert!(back.n.abs() < 1e-12 && back.e.abs() < 1e-12 && (back.d + G).abs() < 1e-12);
    }

    #[test]
    fn tangential_term_from_angular_acceleration() {
        // Yaw acceleration wdot about z at a point r_x ahead: +wdot r_x along y.
        let t = TruthSample {
            omega_dot: Body {
                x: 0.0,
                y: 0.0,
                z: 2.0,
            },
            ..Default::default()
        };
        let f = specific_force(&t, [0.5, 0.0, 0.0]);
        assert!((f.y - 1.0).abs() < 1e-12 && f.x.abs() < 1e-12);
    }
}
