//! Elevation of the body x axis (the road's grade along the path plus the
//! suspension's pitch), for the pitch term of the roll kinematics.
//!
//! **Why.** In the project's order `R = Rz(psi) Rx(phi) Ry(theta)` the body
//! rates are (METHODS.md section 0)
//!
//! ```text
//! wx = cos(theta) phi_dot - sin(theta) cos(phi) psi_dot
//! wz = sin(theta) phi_dot + cos(theta) cos(phi) psi_dot
//! ```
//!
//! and `cos(theta) wx + sin(theta) wz` eliminates `psi_dot` exactly:
//!
//! ```text
//! phi_dot = cos(theta) wx + sin(theta) wz
//! ```
//!
//! A roll that integrates `wx` alone drifts by `sin(theta) wz` wherever the
//! machine turns on a grade: in a steady hairpin (`phi_dot = 0`) the roll
//! gyro reads `wx = -sin(theta) cos(phi) psi_dot`, 3.8 deg/s on a 10 %
//! grade at 0.67 rad/s of yaw (10 m/s on a 15 m radius).
//!
//! **Elevation, not pitch.** The body x axis in the world is
//! `R e_x = Rz (cos(theta), sin(phi) sin(theta), -cos(phi) sin(theta))`, so
//! its elevation `gamma` obeys `sin(gamma) = cos(phi) sin(theta)`. Without
//! side slip the x axis lies along the path, so `gamma` is the road's grade
//! along the path (plus the suspension's dive): it changes with the road,
//! slowly, while `theta = asin(sin(gamma)/cos(phi))` also changes with every
//! lean (the simulator's `sin(theta_v) = sin(sigma)/cos(phi)`). The filter
//! estimates `sin(gamma)`; [`pitch_from_elevation`] turns it into
//! `theta` at the roll of the moment.
//!
//! **Measurement.** The specific force along x is `f_x = a . x_b + g
//! cos(phi) sin(theta)`; the path's acceleration along its own tangent is
//! the wheel's `dv/dt` (the centripetal part is normal to the path), so
//!
//! ```text
//! sin(gamma) = (f_x - dv/dt)/g
//! ```
//!
//! **Filter.** The wheel speed is counted (0.19 m/s steps on a 100-tooth
//! encoder over 0.1 s), so `dv/dt` is never formed: the first-order low-pass
//! `s' = r + ((f_x - dv/dt)/g - s)/T` is run on `w = s + v/(g T)`,
//!
//! ```text
//! w' = r + (f_x/g - s)/T,     s = w - v/(g T),
//! ```
//!
//! which needs `v` and not its derivative; a speed step of `dv` moves `s` by
//! `dv/(g T)` and decays with `T`. `r` is the HF part: either 0 (a plain
//! low-pass, the road's grade changes over tens of metres) or the exact
//! elevation rate from the gyros, `d sin(gamma)/dt = -(w x u)_x` with the
//! up vector `u = (cos(phi) sin(theta), -sin(phi), -cos(phi) cos(theta))` in
//! the body frame:
//!
//! ```text
//! r = cos(phi) cos(theta) wy - sin(phi) wz
//! ```
//!
//! (0 in a steady turn on a constant grade, as it must be). An accelerometer
//! offset `b` reads as a grade `b/g`.

use super::sample::{CleanSample, INV_G};
use crate::math::{cos, sin, sqrt};

/// Largest `|sin(gamma)|` and `|sin(theta)|` kept: a 58 % grade, past any
/// road; a larger value is a transient of the accelerometer, not a slope.
pub const MAX_SIN: f64 = 0.5;

/// The elevation filter (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradeFilter {
    time: f64,
    gyro: bool,
    w: f64,
    s: f64,
    v: Option<f64>,
    started: bool,
}

/// `(sin(theta), cos(theta))` of the pitch at roll `phi` for the elevation
/// `sin(gamma) = cos(phi) sin(theta)`, bounded by [`MAX_SIN`].
pub fn pitch_from_elevation(sin_gamma: f64, phi: f64) -> (f64, f64) {
    // cos(phi) >= cos(1.4): the bound below keeps the ratio finite.
    let c = cos(phi.clamp(-1.4, 1.4));
    let s = (sin_gamma / c).clamp(-MAX_SIN, MAX_SIN);
    (s, sqrt(1.0 - s * s))
}

impl GradeFilter {
    /// A filter with low-pass time constant `time` (s; not positive and
    /// finite: off, the elevation stays 0) and, if `gyro`, the gyros'
    /// elevation rate as its HF part.
    pub fn new(time: f64, gyro: bool) -> Self {
        GradeFilter {
            time: if time.is_finite() && time > 0.0 {
                time
            } else {
                0.0
            },
            gyro,
            w: 0.0,
            s: 0.0,
            v: None,
            started: false,
        }
    }

    /// The estimate `sin(gamma)`.
    pub fn sin_elevation(&self) -> f64 {
        self.s
    }

    /// One sample: `wy`, `wz` bias-corrected body rates (if known), `phi`
    /// the roll of the moment. Returns `sin(gamma)`.
    pub fn update(&mut self, c: &CleanSample, wy: Option<f64>, wz: Option<f64>, phi: f64) -> f64 {
        if self.time == 0.0 {
            return 0.0;
        }
        let k = INV_G / self.time;
        // A speed seen for the first time enters w, so s does not jump.
        if let (Some(v), None) = (c.speed, self.v) {
            self.w += v * k;
            self.v = Some(v);
        }
        let fx = c.acc.map(|a| a.x * INV_G);
        if !self.started {
            if let Some(f) = fx {
                // Start at rest on the grade the accelerometer reads.
                self.s = f.clamp(-MAX_SIN, MAX_SIN);
                self.w = self.s + self.v.unwrap_or(0.0) * k;
                self.started = true;
            }
            return self.s;
        }
        let r = match (self.gyro, wy, wz) {
            (true, Some(wy), Some(wz)) => {
                let (_, ct) = pitch_from_elevation(self.s, phi);
                cos(phi) * ct * wy - sin(phi) * wz
            }
            _ => 0.0,
        };
        let lf = fx.map_or(0.0, |f| (f - self.s) / self.time);
        self.w += c.dt * (r + lf);
        if let Some(v) = c.speed {
            self.v = Some(v);
        }
        let s = self.w - self.v.unwrap_or(0.0) * k;
        self.s = s.clamp(-MAX_SIN, MAX_SIN);
        if self.s != s {
            self.w = self.s + self.v.unwrap_or(0.0) * k;
        }
        self.s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Body;
    use crate::G;

    #[test]
    fn pitch_is_the_elevation_over_cos_phi() {
        let (s, c) = pitch_from_elevation(0.1, 0.6);
        assert!((s - 0.1 / cos(0.6)).abs() < 1e-15);
        assert!((s * s + c * c - 1.0).abs() < 1e-15);
        assert_eq!(pitch_from_elevation(0.9, 0.0).0, MAX_SIN);
    }

    /// Accelerating up a constant grade with the speed counted in steps of
    /// `q`: the speed error `e = v_q - v` is within `q`, and `s` is off by
    /// `(e - LP(e))/(g T)`, so within `2 q/(g T)` once the start has decayed.
    #[test]
    fn a_counted_speed_leaves_the_grade_within_its_step() {
        let (grade, a, q, t_c, dt) = (0.08_f64, 0.7, 0.19, 2.0, 0.01);
        let mut f = GradeFilter::new(t_c, false);
        let mut worst: f64 = 0.0;
        for k in 0..6000 {
            let t = k as f64 * dt;
            let v = 5.0 + a * t;
            let c = CleanSample {
                dt,
                acc: Some(Body {
                    x: a + G * grade,
                    y: 0.0,
                    z: -G,
                }),
                speed: Some((v / q).floor() * q),
                ..Default::default()
            };
            let s = f.update(&c, None, None, 0.0);
            if t > 20.0 * t_c {
                worst = worst.max((s - grade).abs());
            }
        }
        let bound = 2.0 * q / (G * t_c);
        assert!(worst < bound, "{worst} vs {bound}");
        // ...and the step is visible: not a filter that ignores the speed.
        assert!(worst > 0.1 * bound, "{worst}");
    }

    #[test]
    fn off_reads_level() {
        let mut f = GradeFilter::new(0.0, false);
        let c = CleanSample {
            dt: 0.01,
            acc: Some(Body {
                x: 1.0,
                y: 0.0,
                z: -G,
            }),
            speed: Some(3.0),
            ..Default::default()
        };
        assert_eq!(f.update(&c, None, None, 0.0), 0.0);
    }
}
