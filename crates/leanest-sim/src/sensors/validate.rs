//! Checking a sensor configuration before a run: every parameter in its
//! meaningful range, and the bandwidths below the fine grid's Nyquist rate.

use super::config::SensorConfig;
use super::inertial_config::InertialParams;
use thiserror::Error;

/// A configuration the sensors cannot run with.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensorError {
    /// The fine simulation step is not a positive finite number.
    #[error("fine time step must be positive and finite, got {0} s")]
    TimeStep(f64),
    /// One parameter is outside its meaningful range.
    #[error("sensor parameter `{name}` = {value} is invalid: {reason}")]
    Parameter {
        /// Dotted path of the parameter, e.g. `gyro.bandwidth`.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
}

impl SensorConfig {
    /// Check every parameter against `fine_dt`, the fine simulation step, s.
    pub fn validate(&self, fine_dt: f64) -> Result<(), SensorError> {
        if !(fine_dt.is_finite() && fine_dt > 0.0) {
            return Err(SensorError::TimeStep(fine_dt));
        }
        self.gyro.params().validate(
            fine_dt,
            [
                "gyro.misalignment_sigma",
                "gyro.scale_sigma",
                "gyro.turn_on_bias_max",
                "gyro.turn_on_bias_sigma",
                "gyro.bias_random_walk",
                "gyro.noise_density",
                "gyro.bandwidth",
                "gyro.range",
            ],
        )?;
        self.accel.params().validate(
            fine_dt,
            [
                "accel.misalignment_sigma",
                "accel.scale_sigma",
                "accel.turn_on_bias_max",
                "accel.turn_on_bias_sigma",
                "accel.bias_random_walk",
                "accel.noise_density",
                "accel.bandwidth",
                "accel.range",
            ],
        )?;
        bits("gyro.bits", self.gyro.bits)?;
        bits("accel.bits", self.accel.bits)?;
        let e = &self.encoder;
        if e.steps_per_rev == 0 {
            return Err(bad("encoder.steps_per_rev", 0.0, "must be at least 1"));
        }
        positive("encoder.radius", e.radius)?;
        nonneg("encoder.ct", e.ct)?;
        if e.ct >= e.radius {
            return Err(bad(
                "encoder.ct",
                e.ct,
                "must be smaller than encoder.radius",
            ));
        }
        if !(e.window.is_finite() && e.window >= fine_dt) {
            return Err(bad(
                "encoder.window",
                e.window,
                "must be at least one fine step",
            ));
        }
        nonneg("encoder.radius_sigma", e.radius_sigma)?;
        let g = &self.gnss;
        positive("gnss.rate", g.rate)?;
        nonneg("gnss.latency", g.latency)?;
        nonneg("gnss.horizontal_sigma", g.horizontal_sigma)?;
        positive("gnss.horizontal_tau", g.horizontal_tau)?;
        nonneg("gnss.horizontal_white", g.horizontal_white)?;
        nonneg("gnss.vertical_sigma", g.vertical_sigma)?;
        positive("gnss.vertical_tau", g.vertical_tau)?;
        nonneg("gnss.speed_sigma", g.speed_sigma)?;
        nonneg("gnss.min_course_speed", g.min_course_speed)?;
        if !(g.smoothing_alpha > 0.0 && g.smoothing_alpha <= 1.0) {
            return Err(bad(
                "gnss.smoothing_alpha",
                g.smoothing_alpha,
                "must lie in (0, 1]",
            ));
        }
        for v in self.mount.imu_lever_arm {
            finite("mount.imu_lever_arm", v)?;
        }
        for v in self.mount.gnss_lever_arm {
            finite("mount.gnss_lever_arm", v)?;
        }
        Ok(())
    }
}

impl InertialParams {
    fn validate(&self, fine_dt: f64, names: [&'static str; 8]) -> Result<(), SensorError> {
        nonneg(names[0], self.misalignment_sigma)?;
        nonneg(names[1], self.scale_sigma)?;
        nonneg(names[2], self.turn_on_bias_max)?;
        nonneg(names[3], self.turn_on_bias_sigma)?;
        nonneg(names[4], self.bias_random_walk)?;
        nonneg(names[5], self.noise_density)?;
        bandwidth(names[6], self.bandwidth, fine_dt)?;
        positive(names[7], self.range)?;
        Ok(())
    }
}

pub(crate) fn bad(name: &'static str, value: f64, reason: &'static str) -> SensorError {
    SensorError::Parameter {
        name,
        value,
        reason,
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), SensorError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(bad(name, v, "must be finite"))
    }
}

fn nonneg(name: &'static str, v: f64) -> Result<(), SensorError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(name, v, "must be finite and >= 0"))
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), SensorError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(name, v, "must be finite and > 0"))
    }
}

fn bits(name: &'static str, b: u32) -> Result<(), SensorError> {
    if (2..=32).contains(&b) {
        Ok(())
    } else {
        Err(bad(name, f64::from(b), "must be between 2 and 32"))
    }
}

fn bandwidth(name: &'static str, f: f64, fine_dt: f64) -> Result<(), SensorError> {
    nonneg(name, f)?;
    // The bilinear map needs the cut-off below the fine grid's Nyquist rate.
    if f * fine_dt >= 0.5 {
        return Err(bad(
            name,
            f,
            "must be below the fine-step Nyquist frequency 0.5/fine_dt",
        ));
    }
    Ok(())
}
