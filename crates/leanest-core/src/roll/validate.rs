//! Range checks of the split and blend configurations:
//! [`BlendConfig::validated`] and [`SplitConfig::validated`].
//!
//! The estimators themselves never fail on a configuration (a streaming
//! filter on a microcontroller has nobody to tell), so a value outside its
//! physical range is silently sanitised there or, worse, turns the filter's
//! output into NaN. These checks are for whoever builds a configuration
//! from user input: they say which field is wrong and what it must be.
//!
//! The bounds, and why:
//!
//! | field | accepted | why |
//! |---|---|---|
//! | `fc_hz` (split) | finite, > 0 | a cut-off frequency; 0 leaves no LF/HF split |
//! | `zero.*` | finite | a gyro zero rate, rad/s |
//! | `warping` | polynomial: finite coefficients, `x_max` finite and >= 0 | the tyre and ideal warpings are checked where they are built |
//! | `tracker.wz_max`, `wx_max`, `accel_max` | finite, > 0 | thresholds on a filtered magnitude: 0 never detects a straight |
//! | `tracker.speed_min`, `hold` | finite, >= 0 | a speed and a duration |
//! | `tracker.tau`, `fc_detect` | finite, > 0 | a time constant and a cut-off |
//! | `roll_rate_noise`, `speed_noise`, `gyro_noise`, `straight_noise` | finite, > 0 | noise densities: 0 makes a covariance singular (a measurement trusted absolutely, or a roll that never moves) |
//! | `bias_walk`, `speed_relative`, `pitch_weight`, `lean_lead_std`, `lean_lead_walk`, `lean_gain_std`, `lean_gain_walk` | finite, >= 0 | 0 is meaningful (a constant bias, no relative error, no pitch indicator, a lead or lean gain held at its prior) |
//! | `max_sensitivity`, `eps` | finite, > 0 | a bound on `|dphi/dm|`, and a regularising yaw rate that divides |
//! | `initial_std` | finite, >= 0 | prior sigmas of roll and bias |
//! | `gate` | > 0 (infinite: no gate) | an innovation gate in sigmas |
//! | `pitch_std` | finite, in [0, pi/2) | a body pitch, rad |
//! | `gyro_delay` | finite, in [0, 0.5] s | a datasheet group delay; 0.5 s would be a 0.45 Hz low-pass, no IMU's |
//! | `grade_time` | finite, >= 0 | the elevation low-pass's time constant, s (0: no pitch term) |
//! | `grade_offset_std`, `grade_offset_walk` | finite, >= 0 | a prior sigma and a walk density (0: the elevation offset is not learnt) |
//! | `ratio_share_std` | finite, >= 0 | a prior sigma (0: the gyro ratio's cross-axis shares are not learnt) |
//! | `roll_share_std` | finite, >= 0 | a prior sigma (0: the roll gyro's share of the pitch rate is not learnt) |
//! | `grade_offset` | finite, within +-0.5 | the accelerometer's x offset over g from a level window |
//! | `grade_tilt_share` | 0 to 1 | a share of the level offset (0: all bias, 1: all tilt) |
//! | `lean_lead` fixed | finite, in [0, 10] s | a lean that leads the balance; the estimator clamps to this range |
//! | `lean_lead` learnt: `max` | finite, in (0, 10] s | its bound |
//! | `lean_lead` learnt: `memory` | finite, > 0 | a forgetting time, s |
//! | `lean_lead` learnt: `ridge` | finite, > 0 | divides the slope: 0 divides by zero before the ride excites it |
//! | `lean_lead` learnt: `dc_cutoff_hz` | finite, >= 0 | a cut-off (0: no high-pass) |

use core::fmt;

use super::blend::BlendConfig;
use super::boniolo::SplitConfig;
use super::calibration::{GyroZero, TrackerConfig};
use super::lead::{LeadConfig, LeanLeadMode};
use super::warping::WarpingFunction;

/// Largest fixed lean lead accepted, s (the estimator's own clamp).
pub const MAX_FIXED_LEAN_LEAD: f64 = 10.0;

/// Largest gyro filter delay accepted, s.
pub const MAX_GYRO_DELAY: f64 = 0.5;

/// A configuration field outside its physical range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollConfigError {
    /// The configuration, `BlendConfig` or `SplitConfig`.
    pub config: &'static str,
    /// The field, dotted for a nested one (`tracker.tau`).
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

impl fmt::Display for RollConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}.{} = {}: must be {}",
            self.config, self.field, self.value, self.expected
        )
    }
}

#[cfg(feature = "std")]
impl std::error::Error for RollConfigError {}

/// The checks of one configuration, named for its errors.
struct Check(&'static str);

impl Check {
    fn rule(
        &self,
        field: &'static str,
        value: f64,
        ok: bool,
        expected: &'static str,
    ) -> Result<(), RollConfigError> {
        if ok {
            Ok(())
        } else {
            Err(RollConfigError {
                config: self.0,
                field,
                value,
                expected,
            })
        }
    }
    fn positive(&self, field: &'static str, v: f64) -> Result<(), RollConfigError> {
        self.rule(field, v, v.is_finite() && v > 0.0, "finite and > 0")
    }
    fn non_negative(&self, field: &'static str, v: f64) -> Result<(), RollConfigError> {
        self.rule(field, v, v.is_finite() && v >= 0.0, "finite and >= 0")
    }
    fn finite(&self, field: &'static str, v: f64) -> Result<(), RollConfigError> {
        self.rule(field, v, v.is_finite(), "finite")
    }

    fn zero(&self, z: &GyroZero) -> Result<(), RollConfigError> {
        self.finite("zero.x", z.x)?;
        self.finite("zero.y", z.y)?;
        self.finite("zero.z", z.z)?;
        self.finite("zero.y45", z.y45)?;
        self.finite("zero.z45", z.z45)
    }

    fn tracker(&self, t: &TrackerConfig) -> Result<(), RollConfigError> {
        self.positive("tracker.wz_max", t.wz_max)?;
        self.positive("tracker.wx_max", t.wx_max)?;
        self.positive("tracker.accel_max", t.accel_max)?;
        self.non_negative("tracker.speed_min", t.speed_min)?;
        self.non_negative("tracker.hold", t.hold)?;
        self.positive("tracker.tau", t.tau)?;
        self.positive("tracker.fc_detect", t.fc_detect)
    }

    fn warping(&self, w: &WarpingFunction) -> Result<(), RollConfigError> {
        if let WarpingFunction::Polynomial(p) = w {
            for &c in &p.coefficients {
                self.finite("warping.coefficients", c)?;
            }
            self.non_negative("warping.x_max", p.x_max)?;
        }
        Ok(())
    }

    fn lean_lead(&self, l: &LeanLeadMode) -> Result<(), RollConfigError> {
        match *l {
            LeanLeadMode::Fixed(t) => self.rule(
                "lean_lead",
                t,
                t.is_finite() && (0.0..=MAX_FIXED_LEAN_LEAD).contains(&t),
                "a lead in seconds between 0 and 10",
            ),
            LeanLeadMode::Online(LeadConfig {
                max,
                memory,
                ridge,
                dc_cutoff_hz,
            }) => {
                self.rule(
                    "lean_lead.max",
                    max,
                    max.is_finite() && max > 0.0 && max <= MAX_FIXED_LEAN_LEAD,
                    "a bound in seconds above 0, at most 10",
                )?;
                self.positive("lean_lead.memory", memory)?;
                self.positive("lean_lead.ridge", ridge)?;
                self.non_negative("lean_lead.dc_cutoff_hz", dc_cutoff_hz)
            }
        }
    }
}

impl BlendConfig {
    /// The configuration if every field is inside its physical range (the
    /// [module table](super::validate) gives each bound and why), else the
    /// first field that is not.
    pub fn validated(self) -> Result<Self, RollConfigError> {
        let c = Check("BlendConfig");
        c.zero(&self.zero)?;
        c.warping(&self.warping)?;
        c.tracker(&self.tracker)?;
        c.positive("roll_rate_noise", self.roll_rate_noise)?;
        c.non_negative("bias_walk", self.bias_walk)?;
        c.positive("speed_noise", self.speed_noise)?;
        c.non_negative("speed_relative", self.speed_relative)?;
        c.positive("max_sensitivity", self.max_sensitivity)?;
        c.positive("gyro_noise", self.gyro_noise)?;
        c.positive("eps", self.eps)?;
        c.non_negative("pitch_weight", self.pitch_weight)?;
        c.positive("straight_noise", self.straight_noise)?;
        c.non_negative("initial_std[0]", self.initial_std[0])?;
        c.non_negative("initial_std[1]", self.initial_std[1])?;
        c.rule(
            "gate",
            self.gate,
            self.gate > 0.0,
            "> 0 sigmas (infinite: no gate)",
        )?;
        c.lean_lead(&self.lean_lead)?;
        c.non_negative("lean_lead_std", self.lean_lead_std)?;
        c.non_negative("lean_lead_walk", self.lean_lead_walk)?;
        c.non_negative("lean_gain_std", self.lean_gain_std)?;
        c.non_negative("lean_gain_walk", self.lean_gain_walk)?;
        c.rule(
            "pitch_std",
            self.pitch_std,
            self.pitch_std.is_finite()
                && (0.0..core::f64::consts::FRAC_PI_2).contains(&self.pitch_std),
            "a pitch in rad, at least 0 and below pi/2",
        )?;
        c.rule(
            "gyro_delay",
            self.gyro_delay,
            self.gyro_delay.is_finite() && (0.0..=MAX_GYRO_DELAY).contains(&self.gyro_delay),
            "a delay in seconds between 0 and 0.5",
        )?;
        c.non_negative("grade_time", self.grade_time)?;
        c.non_negative("grade_offset_std", self.grade_offset_std)?;
        c.non_negative("ratio_share_std", self.ratio_share_std)?;
        c.non_negative("roll_share_std", self.roll_share_std)?;
        c.non_negative("grade_offset_walk", self.grade_offset_walk)?;
        c.rule(
            "grade_offset",
            self.grade_offset,
            self.grade_offset.is_finite() && self.grade_offset.abs() <= super::grade::MAX_SIN,
            "an elevation offset (accelerometer x offset over g) within +-0.5",
        )?;
        c.rule(
            "grade_tilt_share",
            self.grade_tilt_share,
            (0.0..=1.0).contains(&self.grade_tilt_share),
            "a share from 0 (all bias) to 1 (all tilt)",
        )?;
        Ok(self)
    }
}

impl SplitConfig {
    /// The configuration if every field is inside its physical range (the
    /// [module table](super::validate) gives each bound and why), else the
    /// first field that is not.
    pub fn validated(self) -> Result<Self, RollConfigError> {
        let c = Check("SplitConfig");
        c.positive("fc_hz", self.fc_hz)?;
        c.zero(&self.zero)?;
        if let Some(t) = &self.tracker {
            c.tracker(t)?;
        }
        c.lean_lead(&self.lean_lead)?;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_pass() {
        assert!(BlendConfig::default().validated().is_ok());
        assert!(SplitConfig::default().validated().is_ok());
        let fixed = BlendConfig {
            lean_lead: LeanLeadMode::Fixed(0.0),
            gate: f64::INFINITY,
            ..BlendConfig::default()
        };
        assert!(fixed.validated().is_ok());
    }

    #[test]
    fn each_bad_blend_field_is_named() {
        let d = BlendConfig::default();
        let cases: [(BlendConfig, &str); 12] = [
            (
                BlendConfig {
                    roll_rate_noise: 0.0,
                    ..d
                },
                "roll_rate_noise",
            ),
            (
                BlendConfig {
                    bias_walk: -1e-4,
                    ..d
                },
                "bias_walk",
            ),
            (
                BlendConfig {
                    speed_noise: f64::NAN,
                    ..d
                },
                "speed_noise",
            ),
            (BlendConfig { eps: 0.0, ..d }, "eps"),
            (BlendConfig { gate: 0.0, ..d }, "gate"),
            (
                BlendConfig {
                    gate: f64::NAN,
                    ..d
                },
                "gate",
            ),
            (
                BlendConfig {
                    initial_std: [0.3, -1.0],
                    ..d
                },
                "initial_std[1]",
            ),
            (
                BlendConfig {
                    pitch_std: 2.0,
                    ..d
                },
                "pitch_std",
            ),
            (
                BlendConfig {
                    gyro_delay: 0.6,
                    ..d
                },
                "gyro_delay",
            ),
            (
                BlendConfig {
                    lean_lead: LeanLeadMode::Fixed(-0.1),
                    ..d
                },
                "lean_lead",
            ),
            (
                BlendConfig {
                    lean_lead: LeanLeadMode::Online(LeadConfig {
                        ridge: 0.0,
                        ..LeadConfig::default()
                    }),
                    ..d
                },
                "lean_lead.ridge",
            ),
            (
                BlendConfig {
                    tracker: TrackerConfig {
                        tau: f64::INFINITY,
                        ..TrackerConfig::default()
                    },
                    ..d
                },
                "tracker.tau",
            ),
        ];
        for (cfg, field) in cases {
            let e = cfg.validated().expect_err(field);
            assert_eq!(e.config, "BlendConfig");
            assert_eq!(e.field, field);
        }
    }

    #[test]
    fn each_bad_split_field_is_named_and_shown() {
        let d = SplitConfig::default();
        let e = SplitConfig { fc_hz: 0.0, ..d }.validated().unwrap_err();
        assert_eq!(e.field, "fc_hz");
        let zero = GyroZero {
            z: f64::NAN,
            ..GyroZero::default()
        };
        assert_eq!(
            SplitConfig { zero, ..d }.validated().unwrap_err().field,
            "zero.z"
        );
        let lead = LeanLeadMode::Fixed(11.0);
        let e = SplitConfig {
            lean_lead: lead,
            ..d
        }
        .validated()
        .unwrap_err();
        assert_eq!(e.field, "lean_lead");
        #[cfg(feature = "std")]
        assert_eq!(
            std::string::ToString::to_string(&e),
            "SplitConfig.lean_lead = 11: must be a lead in seconds between 0 and 10"
        );
        // No tracker: nothing to check there.
        assert!(SplitConfig { tracker: None, ..d }.validated().is_ok());
    }
}
