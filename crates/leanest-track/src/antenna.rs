//! The receiver's antenna on a leaning bike: from the course and speed it
//! measures to the course and speed of the path.
//!
//! A GNSS receiver on the handlebar or the rider sits `ahead` m forward of
//! the path's reference point and `height` m up the bike's symmetry plane.
//! On a level road with heading `theta`, curvature `k`, speed `v`, lean
//! `phi` (positive right) and lean rate `phi'`, its horizontal offset is
//! `ahead t + height sin(phi) n` (`t` the path's tangent, `n` its right
//! normal, `t' = theta' n`, `n' = -theta' t`, `theta' = v k`), so it moves at
//!
//! ```text
//! u = v (1 - height k sin(phi))                 along t
//! w = v ahead k + height cos(phi) phi'          along n
//! course = theta + atan2(w, u),   speed = sqrt(u^2 + w^2)
//! ```
//!
//! In a corner the antenna runs on the inside (speed low by
//! `height k sin(phi)`, 3-4 % at 38 deg on a 15 m radius with the antenna
//! 0.9 m up), and while the rider tips into a corner at `phi'` the antenna
//! swings inwards: at 1 rad/s and 12 m/s its course turns 4 deg before the
//! road does. [`path_velocity`] inverts the relation for `v` and `theta`
//! given `k`, `phi` and `phi'`. With the true `k`, `phi` and `phi'` the
//! relation explains the simulated course error down to the receiver's own
//! velocity noise, `sigma_v / v` rad. The pipeline corrects
//! the offset terms with `phi' = 0` and leaves the swing to the course
//! fit, which models it ([`crate::clothoid::CourseCurvature`]): subtracting
//! a lean rate taken from a curvature fitted to 1 Hz fixes diverges.

use crate::error::{check, Allowed, ParamError};

/// Where the antenna sits on the bike, m.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AntennaMount {
    /// Forward of the path's reference point (the rear contact point).
    pub ahead: f64,
    /// Above the ground, along the bike's symmetry plane.
    pub height: f64,
}

impl AntennaMount {
    /// Whether the antenna sits on the reference point (nothing to correct).
    pub fn is_zero(&self) -> bool {
        self.ahead == 0.0 && self.height == 0.0
    }

    /// Check the mount is a plausible place on a bike.
    pub fn validate(&self) -> Result<(), ParamError> {
        check(
            "antenna ahead",
            self.ahead,
            Allowed::Between {
                min: -3.0,
                max: 3.0,
                unit: "m (from the rear contact point)",
            },
        )?;
        check(
            "antenna height",
            self.height,
            Allowed::Between {
                min: 0.0,
                max: 3.0,
                unit: "m",
            },
        )?;
        Ok(())
    }
}

/// The path's course (rad) and speed (m/s) from the antenna's `course` and
/// `speed` at a fix where the path's curvature is `kappa` (1/m), the lean
/// `roll` (rad) and the lean rate `roll_rate` (rad/s): the module's
/// relation solved for `v` (the positive root of
/// `(c1^2 + c2^2) v^2 + 2 c2 c3 v + c3^2 - speed^2 = 0`, with
/// `c1 = 1 - height k sin(phi)`, `c2 = ahead k`, `c3 = height cos(phi) phi'`)
/// and then `theta = course - atan2(c2 v + c3, c1 v)`. Inputs it cannot
/// invert (non-finite, a speed below the antenna's own swing, or the
/// antenna beyond the centre of the turn) come back unchanged.
pub fn path_velocity(
    course: f64,
    speed: f64,
    kappa: f64,
    roll: f64,
    roll_rate: f64,
    mount: &AntennaMount,
) -> (f64, f64) {
    let c1 = 1.0 - mount.height * kappa * roll.sin();
    let c2 = mount.ahead * kappa;
    let c3 = mount.height * roll.cos() * roll_rate;
    let a = c1 * c1 + c2 * c2;
    let disc = (c2 * c3).powi(2) - a * (c3 * c3 - speed * speed);
    let usable = [course, speed, kappa, roll, roll_rate]
        .iter()
        .all(|x| x.is_finite())
        && c1 > 0.5
        && disc >= 0.0;
    if !usable {
        return (course, speed);
    }
    let v = (-c2 * c3 + disc.sqrt()) / a;
    if v <= 0.0 {
        return (course, speed);
    }
    (course - (c2 * v + c3).atan2(c1 * v), v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forward(theta: f64, v: f64, k: f64, phi: f64, dphi: f64, m: &AntennaMount) -> (f64, f64) {
        let u = v * (1.0 - m.height * k * phi.sin());
        let w = v * m.ahead * k + m.height * phi.cos() * dphi;
        (theta + w.atan2(u), (u * u + w * w).sqrt())
    }

    /// The inverse undoes the forward relation to rounding, over corners of
    /// either hand, tipping in and out.
    #[test]
    fn inverts_the_antenna_motion() {
        let m = AntennaMount {
            ahead: 0.3,
            height: 0.9,
        };
        for &(v, k, phi, dphi) in &[
            (12.0, 0.067, 0.66, 0.0),
            (12.0, 0.067, 0.4, 1.2),
            (10.0, -0.05, -0.5, -0.8),
            (5.0, 0.0, 0.0, 1.5),
            (15.0, 0.01, 0.1, -0.3),
        ] {
            let (c, s) = forward(0.7, v, k, phi, dphi, &m);
            let (theta, speed) = path_velocity(c, s, k, phi, dphi, &m);
            assert!((theta - 0.7).abs() < 1e-12, "{theta}");
            assert!((speed - v).abs() < 1e-12, "{speed}");
        }
    }

    /// A zero mount changes nothing; so does input it cannot invert.
    #[test]
    fn leaves_what_it_cannot_correct() {
        let zero = AntennaMount::default();
        assert!(zero.is_zero());
        assert_eq!(path_velocity(0.3, 8.0, 0.05, 0.4, 1.0, &zero), (0.3, 8.0));
        let m = AntennaMount {
            ahead: 0.3,
            height: 0.9,
        };
        assert_eq!(path_velocity(0.3, f64::NAN, 0.05, 0.4, 1.0, &m).0, 0.3);
        // The antenna swings faster than it moves: no real root.
        assert_eq!(path_velocity(0.3, 0.1, 0.0, 0.0, 2.0, &m), (0.3, 0.1));
        // Beyond the centre of the turn.
        assert_eq!(path_velocity(0.3, 8.0, 2.0, 1.0, 0.0, &m), (0.3, 8.0));
        assert!(m.validate().is_ok());
        assert!(AntennaMount { height: -1.0, ..m }.validate().is_err());
        assert!(AntennaMount {
            ahead: f64::NAN,
            ..m
        }
        .validate()
        .is_err());
    }
}
