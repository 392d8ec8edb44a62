//! Plain data in and out of every roll estimator, and the one streaming trait
//! they all implement.

use crate::kinematics::Body;

/// `1/g`, so that the per-sample `v*wz/g` is a multiplication (a division
/// costs several multiplications; the results differ by one rounding).
pub(crate) const INV_G: f64 = 1.0 / crate::G;

/// Largest rate accepted as a real gyro reading, rad/s (automotive MEMS
/// gyros saturate near 35 rad/s); larger values are treated as missing.
pub const MAX_RATE: f64 = 100.0;
/// Largest speed accepted as a real wheel speed, m/s.
pub const MAX_SPEED: f64 = 150.0;
/// Largest specific force accepted, m/s^2 (about 30 g).
pub const MAX_ACC: f64 = 300.0;
/// Longest step integrated in one go, s. A longer gap (a logger drop-out) is
/// integrated as this long: the rate over a gap is unknown, and integrating
/// a stale rate over seconds would be worse than losing the gap.
pub const MAX_DT: f64 = 0.1;
/// Shortest step taken as time passing, s: a shorter positive `dt` (a
/// sub-normal from a corrupt time stamp) counts as 0, since `1/dt` would
/// overflow in the filters that difference their input.
pub const MIN_DT: f64 = 1e-9;

/// One IMU / wheel-speed sample, SI units, body frame FRD.
///
/// Any channel but `gyro_x` may be absent (`None`): a vehicle without that
/// sensor, or no sample in this row of a multi-rate log.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuSample {
    /// Time since the previous sample, s (the real step, not a nominal one).
    pub dt: f64,
    /// Roll rate `wx`, rad/s.
    pub gyro_x: f64,
    /// Pitch rate `wy`, rad/s.
    pub gyro_y: Option<f64>,
    /// Yaw rate `wz`, rad/s.
    pub gyro_z: Option<f64>,
    /// Rate about body y turned +45 degrees about x: `(wy + wz)/sqrt(2)`.
    pub gyro_y45: Option<f64>,
    /// Rate about body z turned +45 degrees about x: `(wz - wy)/sqrt(2)`.
    pub gyro_z45: Option<f64>,
    /// Specific force, m/s^2 (at rest, level: `z = -g`).
    pub acc: Option<Body>,
    /// Wheel speed, m/s.
    pub speed: Option<f64>,
}

/// A sample with every implausible value removed: non-finite or out-of-range
/// readings become `None`, and `dt` is clamped to `[0, MAX_DT]` (below [`MIN_DT`] it is 0; a non-finite
/// or negative step counts as no time passing).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CleanSample {
    /// Step to integrate over, s, in `[0, MAX_DT]`.
    pub dt: f64,
    /// Roll rate, if plausible.
    pub gyro_x: Option<f64>,
    /// Pitch rate, if plausible.
    pub gyro_y: Option<f64>,
    /// Yaw rate, if plausible.
    pub gyro_z: Option<f64>,
    /// 45-degree y gyro, if plausible.
    pub gyro_y45: Option<f64>,
    /// 45-degree z gyro, if plausible.
    pub gyro_z45: Option<f64>,
    /// Specific force, if every component is plausible.
    pub acc: Option<Body>,
    /// Wheel speed, if plausible (`0 <= v <= MAX_SPEED`; a reversing wheel
    /// encoder reads the magnitude, so a small negative value is not kept).
    pub speed: Option<f64>,
}

/// `Some(x)` when `|x| <= max`. NaN and the infinities fail that one
/// comparison, so no separate finiteness test (and no branch for it).
#[inline(always)]
fn within(x: f64, max: f64) -> Option<f64> {
    (x.abs() <= max).then_some(x)
}

/// `within` for an optional channel.
#[inline(always)]
fn within_opt(x: Option<f64>, max: f64) -> Option<f64> {
    match x {
        Some(v) => within(v, max),
        None => None,
    }
}

impl ImuSample {
    /// The sanitised view of this sample (see [`CleanSample`]).
    #[inline]
    pub fn clean(&self) -> CleanSample {
        // `MIN_DT <= dt <= f64::MAX` rejects NaN, negatives, +inf and
        // sub-normals at once.
        let dt = if self.dt >= MIN_DT && self.dt <= f64::MAX {
            self.dt.min(MAX_DT)
        } else {
            0.0
        };
        let acc = match self.acc {
            // One combined test: `&` of the three, no early exits.
            Some(a) if (a.x.abs() <= MAX_ACC) & (a.y.abs() <= MAX_ACC) & (a.z.abs() <= MAX_ACC) => {
                Some(a)
            }
            _ => None,
        };
        CleanSample {
            dt,
            gyro_x: within(self.gyro_x, MAX_RATE),
            gyro_y: within_opt(self.gyro_y, MAX_RATE),
            gyro_z: within_opt(self.gyro_z, MAX_RATE),
            gyro_y45: within_opt(self.gyro_y45, MAX_RATE),
            gyro_z45: within_opt(self.gyro_z45, MAX_RATE),
            acc,
            // A reversing encoder reads the magnitude: keep 0 <= v <= max
            // (NaN fails both).
            speed: match self.speed {
                Some(v) if (0.0..=MAX_SPEED).contains(&v) => Some(v),
                _ => None,
            },
        }
    }
}

/// What every roll estimator returns for one sample. Angles in rad, rates in
/// rad/s. Internals a method does not have are `None`; `roll` is always
/// finite.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RollEstimate {
    /// Absolute roll from gravity's vertical, positive leaning right.
    pub roll: f64,
    /// HF roll `phi_HF` (Boniolo methods).
    pub roll_hf: Option<f64>,
    /// LF roll `phi_LF` actually used (`roll = roll_hf + roll_lf` for the
    /// split methods).
    pub roll_lf: Option<f64>,
    /// Speed-based LF roll `W(atan(v_LF*wz_LF/g))`.
    pub roll_lf_speed: Option<f64>,
    /// Gyro-based LF roll `atan(wy_LF/wz_LF)`.
    pub roll_lf_gyro: Option<f64>,
    /// Current estimate of the roll-gyro bias, rad/s.
    pub bias_x: Option<f64>,
    /// Current estimate of the yaw-gyro bias, rad/s.
    pub bias_z: Option<f64>,
    /// One-sigma uncertainty of `roll` where the method models it, rad.
    pub roll_std: Option<f64>,
    /// `false` while the method has no usable information (no speed yet, no
    /// yaw rate, before calibration...): `roll` is then a held value.
    pub valid: bool,
    /// The speed-based relation has lost its sensitivity (fat-tyre peak of
    /// `v*wz/g`, or beyond the warping's fitted range): its LF is held.
    pub saturated: bool,
    /// The lean lead in use, s (speed and blend methods; see
    /// [`super::lead`]).
    pub lean_lead: Option<f64>,
}

/// A streaming roll estimator: one call per sample, with the sample's real
/// `dt`. Implementations never panic and never return a non-finite `roll`,
/// whatever the input.
pub trait RollEstimator {
    /// Consume one sample, return the estimate at its time.
    fn update(&mut self, s: &ImuSample) -> RollEstimate;
    /// Short method name as used on the command line (`speed`, `gyro`, ...).
    fn name(&self) -> &'static str;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clean_removes_implausible_values() {
        let s = ImuSample {
            dt: f64::NAN,
            gyro_x: 1e300,
            gyro_y: Some(f64::INFINITY),
            gyro_z: Some(0.2),
            speed: Some(-3.0),
            acc: Some(Body {
                x: 0.0,
                y: f64::NAN,
                z: -9.8,
            }),
            ..Default::default()
        };
        let c = s.clean();
        assert_eq!(c.dt, 0.0);
        assert_eq!(c.gyro_x, None);
        assert_eq!(c.gyro_y, None);
        assert_eq!(c.gyro_z, Some(0.2));
        assert_eq!(c.speed, None);
        assert_eq!(c.acc, None);
        let gap = ImuSample {
            dt: 5.0,
            ..Default::default()
        }
        .clean();
        assert_eq!(gap.dt, MAX_DT);
        // A sub-normal step is no time at all (1/dt would be infinite).
        for tiny in [1e-310, 5e-324, 0.5 * MIN_DT] {
            let c = ImuSample {
                dt: tiny,
                ..Default::default()
            }
            .clean();
            assert_eq!(c.dt, 0.0, "{tiny}");
        }
    }
}
