//! Every sensor parameter, with units, defaults and the vehicle presets.
//!
//! All structs deserialize from TOML with `#[serde(default)]`, so a file can
//! override any subset; unknown keys are rejected so a typo is an error, not
//! a silently ignored setting. All values are SI (rad, rad/s, m, m/s, m/s^2,
//! s, Hz); noise densities are per `sqrt(Hz)`, random walks per `sqrt(s)`.

use serde::{Deserialize, Serialize};

pub use super::inertial_config::{AccelConfig, GyroConfig, InertialParams};
pub use super::validate::SensorError;

/// Wheel-speed encoder parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EncoderConfig {
    /// Encoder steps (teeth) per wheel revolution.
    pub steps_per_rev: u32,
    /// Nominal rolling radius `R0` the ECU assumes, m.
    pub radius: f64,
    /// Tyre cross-section radius `ct` (toroidal tyre), m.
    pub ct: f64,
    /// Moving window over which the ECU counts steps, s.
    pub window: f64,
    /// Standard deviation of the true radius' deviation from `radius`
    /// (pressure, wear, load), fraction.
    pub radius_sigma: f64,
}

impl Default for EncoderConfig {
    /// A motorcycle rear wheel: 100 steps (Boniolo's bike), R0 = 0.30 m,
    /// ct = 0.08 m, 0.1 s window, 0.3 % radius uncertainty.
    fn default() -> Self {
        EncoderConfig {
            steps_per_rev: 100,
            radius: 0.30,
            ct: 0.08,
            window: 0.1,
            radius_sigma: 0.003,
        }
    }
}

/// GNSS receiver parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GnssConfig {
    /// Fix rate, Hz; fixes fall on multiples of `1/rate` from t = 0.
    pub rate: f64,
    /// Age of the reported state: the fix at `t` describes `t - latency`, s.
    pub latency: f64,
    /// Stationary sigma of the first-order Gauss-Markov horizontal error,
    /// per axis (north, east), m.
    pub horizontal_sigma: f64,
    /// Correlation time of the horizontal error, s.
    pub horizontal_tau: f64,
    /// White horizontal error per axis, added on top, m.
    pub horizontal_white: f64,
    /// Stationary sigma of the Gauss-Markov vertical error, m.
    pub vertical_sigma: f64,
    /// Correlation time of the vertical error, s.
    pub vertical_tau: f64,
    /// White velocity error per horizontal axis, m/s.
    pub speed_sigma: f64,
    /// Below this ground speed the course is frozen at its last value, m/s.
    pub min_course_speed: f64,
    /// Gain `alpha` in (0, 1] of the receiver's own position smoothing, an
    /// alpha-beta (constant-velocity) tracker on the noisy horizontal
    /// positions with `beta = alpha^2 / (2 - alpha)` (Benedict-Bordner), as a
    /// bike computer filters its fixes. 1 (the default) reports the raw fixes.
    pub smoothing_alpha: f64,
    /// Whether the receiver reports Doppler speed and course. `false` leaves
    /// `gnss_speed` and `course` empty (NaN), as in a GPX file that only
    /// keeps positions.
    pub doppler: bool,
}

impl Default for GnssConfig {
    /// A motorcycle receiver: 10 Hz, 0.1 s latency, 1.5 m (60 s) + 0.3 m
    /// horizontal, 3 m vertical, 0.1 m/s velocity noise.
    fn default() -> Self {
        GnssConfig {
            rate: 10.0,
            latency: 0.1,
            horizontal_sigma: 1.5,
            horizontal_tau: 60.0,
            horizontal_white: 0.3,
            vertical_sigma: 3.0,
            vertical_tau: 60.0,
            speed_sigma: 0.1,
            min_course_speed: 0.5,
            smoothing_alpha: 1.0,
            doppler: true,
        }
    }
}

/// Where the sensors sit on the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MountConfig {
    /// Accelerometer position from the reference point (contact point), body
    /// FRD, m. The gyros share the unit; on a rigid body they read the same
    /// rate anywhere.
    pub imu_lever_arm: [f64; 3],
    /// GNSS antenna position from the reference point, body FRD, m.
    pub gnss_lever_arm: [f64; 3],
}

impl Default for MountConfig {
    /// Motorcycle: IMU under the seat 0.6 m above the contact point, antenna
    /// on the tail 1.0 m up.
    fn default() -> Self {
        MountConfig {
            imu_lever_arm: [0.2, 0.0, -0.6],
            gnss_lever_arm: [-0.3, 0.0, -1.0],
        }
    }
}

/// The whole sensor suite's configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorConfig {
    /// Master switch of the random errors. `false` turns off misalignment,
    /// scale factor, biases, noise, the tyre-radius deviation and every GNSS
    /// error; the deterministic hardware characteristics stay (bandwidth
    /// filters, saturation, quantisation, encoder resolution and window, the
    /// tyre's true rolling radius at lean, GNSS rate and latency).
    pub errors: bool,
    /// The five gyros.
    pub gyro: GyroConfig,
    /// The three accelerometers.
    pub accel: AccelConfig,
    /// The wheel encoder.
    pub encoder: EncoderConfig,
    /// The GNSS receiver.
    pub gnss: GnssConfig,
    /// Mounting positions.
    pub mount: MountConfig,
}

impl Default for SensorConfig {
    fn default() -> Self {
        Self::motorcycle()
    }
}

impl SensorConfig {
    /// Sport motorcycle with an automotive IMU, a 100-step rear-wheel encoder
    /// and a 10 Hz GNSS receiver.
    pub fn motorcycle() -> Self {
        SensorConfig {
            errors: true,
            gyro: GyroConfig::automotive_gyro(),
            accel: AccelConfig::automotive_accel(),
            encoder: EncoderConfig::default(),
            gnss: GnssConfig::default(),
            mount: MountConfig::default(),
        }
    }

    /// Road bicycle with a phone or bike computer on the handlebar: phone
    /// IMU, 1 Hz GNSS (2.5 m, 0.2 s latency; Zignoli realigned a ~0.9 s
    /// offset, which includes logging delays: set `gnss.latency` for that),
    /// 700x25C wheel (R0 = 0.335 m, ct = 0.0125 m).
    pub fn bicycle() -> Self {
        SensorConfig {
            errors: true,
            gyro: GyroConfig::phone_gyro(),
            accel: AccelConfig::phone_accel(),
            encoder: EncoderConfig {
                radius: 0.335,
                ct: 0.0125,
                radius_sigma: 0.005,
                ..EncoderConfig::default()
            },
            gnss: GnssConfig {
                rate: 1.0,
                latency: 0.2,
                horizontal_sigma: 2.5,
                speed_sigma: 0.2,
                ..GnssConfig::default()
            },
            mount: MountConfig {
                imu_lever_arm: [0.3, 0.0, -0.9],
                gnss_lever_arm: [0.3, 0.0, -0.9],
            },
        }
    }

    /// The motorcycle suite with every random error off and zero GNSS
    /// latency: each output equals the ideal value up to the bandwidth
    /// filter, saturation and quantisation (inertial), the count resolution
    /// and window (encoder), and nothing at all (GNSS).
    pub fn ideal() -> Self {
        let mut c = Self::motorcycle();
        c.errors = false;
        c.gnss.latency = 0.0;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_overrides_a_subset() {
        let c: SensorConfig =
            toml::from_str("errors = false\n[gyro]\nbandwidth = 25.0\n[gnss]\nrate = 1.0\n")
                .map_err(|e| e.to_string())
                .unwrap_or_else(|e| panic!("{e}"));
        assert!(!c.errors);
        assert_eq!(c.gyro.bandwidth, 25.0);
        assert_eq!(c.gyro.range, SensorConfig::motorcycle().gyro.range);
        assert_eq!(c.gnss.rate, 1.0);
        assert_eq!(c.gnss.latency, 0.1);
    }

    #[test]
    fn a_partial_accel_table_keeps_accelerometer_defaults() {
        let c: SensorConfig = toml::from_str("[accel]\nbandwidth = 30.0\n")
            .map_err(|e| e.to_string())
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.accel.bandwidth, 30.0);
        assert_eq!(c.accel.range, AccelConfig::automotive_accel().range);
        assert_eq!(c.gyro, GyroConfig::automotive_gyro());
    }

    #[test]
    fn presets_survive_a_toml_round_trip() {
        for c in [SensorConfig::motorcycle(), SensorConfig::bicycle()] {
            let text = toml::to_string(&c).unwrap_or_else(|e| panic!("{e}"));
            let back: SensorConfig = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(back, c);
        }
    }

    #[test]
    fn unknown_keys_are_rejected() {
        assert!(toml::from_str::<SensorConfig>("[gyro]\nbandwith = 25.0\n").is_err());
    }

    #[test]
    fn presets_validate_and_absurd_values_do_not() {
        for c in [
            SensorConfig::motorcycle(),
            SensorConfig::bicycle(),
            SensorConfig::ideal(),
        ] {
            assert_eq!(c.validate(1e-3), Ok(()));
        }
        let c = SensorConfig::motorcycle();
        assert_eq!(c.validate(0.0), Err(SensorError::TimeStep(0.0)));
        let mut bad_bw = c;
        bad_bw.gyro.bandwidth = 600.0;
        assert!(matches!(
            bad_bw.validate(1e-3),
            Err(SensorError::Parameter {
                name: "gyro.bandwidth",
                ..
            })
        ));
        let mut bad_ct = c;
        bad_ct.encoder.ct = 0.4;
        assert!(bad_ct.validate(1e-3).is_err());
        let mut bad_noise = c;
        bad_noise.accel.noise_density = f64::NAN;
        assert!(bad_noise.validate(1e-3).is_err());
    }

    #[test]
    fn lsb_of_sixteen_bits() {
        let g = GyroConfig::automotive_gyro();
        assert!((g.lsb() * 65536.0 - 2.0 * g.range).abs() < 1e-15);
    }
}
