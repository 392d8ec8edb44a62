//! Gyro and accelerometer parameters (one struct per family, same fields)
//! and the hardware presets.

use serde::{Deserialize, Serialize};

const DEG: f64 = core::f64::consts::PI / 180.0;

/// Defines one inertial sensor family's config struct; the two families
/// need distinct types so a partial TOML table is completed from its own
/// family's defaults, not the other's.
macro_rules! inertial_config {
    ($(#[$meta:meta])* $name:ident, $unit:literal) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            /// Standard deviation of each of the two tilt angles of the
            /// sensing axis away from its nominal axis, rad.
            pub misalignment_sigma: f64,
            /// Standard deviation of the scale-factor error, fraction
            /// (0.005 = 0.5 %).
            pub scale_sigma: f64,
            #[doc = concat!("Turn-on bias drawn uniformly in `[-max, max]`, ", $unit, ".")]
            pub turn_on_bias_max: f64,
            #[doc = concat!("Turn-on bias drawn from a normal law with this sigma (added to the uniform one), ", $unit, ".")]
            pub turn_on_bias_sigma: f64,
            #[doc = concat!("Bias random walk, ", $unit, "/sqrt(s): the bias sigma grows as `bias_random_walk * sqrt(t)`.")]
            pub bias_random_walk: f64,
            #[doc = concat!("White-noise density, ", $unit, "/sqrt(Hz): an output sampled every `T` s has noise sigma `noise_density / sqrt(T)`.")]
            pub noise_density: f64,
            /// Bandwidth (-3 dB) of the second-order Butterworth low-pass,
            /// Hz; 0 disables the filter.
            pub bandwidth: f64,
            #[doc = concat!("Full-scale range: outputs saturate at `+-range`, ", $unit, ".")]
            pub range: f64,
            /// ADC resolution over `[-range, range]`, bits.
            pub bits: u32,
        }

        impl $name {
            /// Least significant bit of the ADC: `2 * range / 2^bits`.
            pub fn lsb(&self) -> f64 {
                2.0 * self.range / 2f64.powi(self.bits as i32)
            }

            /// The family-independent parameter set the signal chain runs on.
            pub fn params(&self) -> InertialParams {
                InertialParams {
                    misalignment_sigma: self.misalignment_sigma,
                    scale_sigma: self.scale_sigma,
                    turn_on_bias_max: self.turn_on_bias_max,
                    turn_on_bias_sigma: self.turn_on_bias_sigma,
                    bias_random_walk: self.bias_random_walk,
                    noise_density: self.noise_density,
                    bandwidth: self.bandwidth,
                    range: self.range,
                    bits: self.bits,
                }
            }
        }
    };
}

inertial_config!(
    /// Gyro parameters (rad/s); five gyros: x, y, z, y45, z45, each with its
    /// own realisation of the random terms.
    GyroConfig,
    "rad/s"
);
inertial_config!(
    /// Accelerometer parameters (m/s^2); three axes x, y, z, each with its
    /// own realisation of the random terms.
    AccelConfig,
    "m/s^2"
);

/// The parameters of [`GyroConfig`] / [`AccelConfig`] without the family:
/// what one inertial channel needs (same fields and units as those).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertialParams {
    /// See [`GyroConfig::misalignment_sigma`].
    pub misalignment_sigma: f64,
    /// See [`GyroConfig::scale_sigma`].
    pub scale_sigma: f64,
    /// See [`GyroConfig::turn_on_bias_max`].
    pub turn_on_bias_max: f64,
    /// See [`GyroConfig::turn_on_bias_sigma`].
    pub turn_on_bias_sigma: f64,
    /// See [`GyroConfig::bias_random_walk`].
    pub bias_random_walk: f64,
    /// See [`GyroConfig::noise_density`].
    pub noise_density: f64,
    /// See [`GyroConfig::bandwidth`].
    pub bandwidth: f64,
    /// See [`GyroConfig::range`].
    pub range: f64,
    /// See [`GyroConfig::bits`].
    pub bits: u32,
}

impl GyroConfig {
    /// An automotive-grade MEMS gyro (the motorcycle default): misalignment
    /// 0.3 deg, scale 0.5 %, turn-on bias uniform in +-1 deg/s, bias random
    /// walk 0.005 deg/s/sqrt(s), noise 0.01 deg/s/sqrt(Hz), 10 Hz bandwidth
    /// (Boniolo's test bike), +-300 deg/s, 16 bits.
    pub fn automotive_gyro() -> Self {
        Self {
            misalignment_sigma: 0.3 * DEG,
            scale_sigma: 0.005,
            turn_on_bias_max: 1.0 * DEG,
            turn_on_bias_sigma: 0.0,
            bias_random_walk: 0.005 * DEG,
            noise_density: 0.01 * DEG,
            bandwidth: 10.0,
            range: 300.0 * DEG,
            bits: 16,
        }
    }

    /// A smartphone / bike-computer gyro: larger misalignment (the holder),
    /// noise 0.007 deg/s/sqrt(Hz), turn-on bias +-0.5 deg/s, random walk
    /// 0.01 deg/s/sqrt(s), 40 Hz bandwidth, +-2000 deg/s.
    pub fn phone_gyro() -> Self {
        GyroConfig {
            misalignment_sigma: 1.0 * DEG,
            scale_sigma: 0.01,
            turn_on_bias_max: 0.5 * DEG,
            turn_on_bias_sigma: 0.0,
            bias_random_walk: 0.01 * DEG,
            noise_density: 0.007 * DEG,
            bandwidth: 40.0,
            range: 2000.0 * DEG,
            bits: 16,
        }
    }

    /// A tactical-grade MEMS gyro (of the class of the ADIS16495 datasheet:
    /// in-run bias stability 0.8 deg/h, angle random walk 0.09 deg/sqrt(h) =
    /// 0.0015 deg/s/sqrt(Hz), +-450 deg/s): misalignment 0.05 deg and scale
    /// 0.05 % after factory calibration, turn-on bias +-0.05 deg/s (assumed),
    /// bias random walk 2e-5 deg/s/sqrt(s), 50 Hz bandwidth, 20 bits.
    pub fn tactical_gyro() -> Self {
        GyroConfig {
            misalignment_sigma: 0.05 * DEG,
            scale_sigma: 0.0005,
            turn_on_bias_max: 0.05 * DEG,
            turn_on_bias_sigma: 0.0,
            bias_random_walk: 2e-5 * DEG,
            noise_density: 0.0015 * DEG,
            bandwidth: 50.0,
            range: 450.0 * DEG,
            bits: 20,
        }
    }
}

impl Default for GyroConfig {
    fn default() -> Self {
        Self::automotive_gyro()
    }
}

impl AccelConfig {
    /// An automotive-grade MEMS accelerometer: misalignment 0.2 deg, scale
    /// 0.3 %, bias sigma 0.05 m/s^2, bias random walk 1e-4 m/s^2/sqrt(s),
    /// noise 150 ug/sqrt(Hz) (1.5e-3 m/s^2/sqrt(Hz), typical of automotive
    /// inertial units), 20 Hz bandwidth, +-16 g, 16 bits.
    pub fn automotive_accel() -> Self {
        Self {
            misalignment_sigma: 0.2 * DEG,
            scale_sigma: 0.003,
            turn_on_bias_max: 0.0,
            turn_on_bias_sigma: 0.05,
            bias_random_walk: 1e-4,
            noise_density: 1.5e-3,
            bandwidth: 20.0,
            range: 16.0 * leanest_core::G,
            bits: 16,
        }
    }

    /// A smartphone accelerometer: bias sigma 0.1 m/s^2, noise
    /// 200 ug/sqrt(Hz), 40 Hz bandwidth, +-8 g.
    pub fn phone_accel() -> Self {
        Self {
            misalignment_sigma: 1.0 * DEG,
            scale_sigma: 0.01,
            turn_on_bias_max: 0.0,
            turn_on_bias_sigma: 0.1,
            bias_random_walk: 2e-4,
            noise_density: 2e-3,
            bandwidth: 40.0,
            range: 8.0 * leanest_core::G,
            bits: 16,
        }
    }

    /// A tactical-grade MEMS accelerometer (ADIS16495 class: velocity random
    /// walk 0.012 m/s/sqrt(h) = 2e-4 m/s^2/sqrt(Hz)): misalignment 0.05 deg,
    /// scale 0.05 %, bias sigma 0.005 m/s^2 (assumed after calibration),
    /// random walk 1e-5 m/s^2/sqrt(s), 50 Hz bandwidth, +-8 g, 20 bits.
    pub fn tactical_accel() -> Self {
        Self {
            misalignment_sigma: 0.05 * DEG,
            scale_sigma: 0.0005,
            turn_on_bias_max: 0.0,
            turn_on_bias_sigma: 0.005,
            bias_random_walk: 1e-5,
            noise_density: 2e-4,
            bandwidth: 50.0,
            range: 8.0 * leanest_core::G,
            bits: 20,
        }
    }
}

impl Default for AccelConfig {
    fn default() -> Self {
        Self::automotive_accel()
    }
}
