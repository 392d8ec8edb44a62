//! Why a car configuration is unusable: the key, the value and the rule,
//! so a caller can match on what went wrong.

/// A car configuration (vehicle, sensors, faults or its TOML) that cannot
/// be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CarConfigError {
    /// A value the simulation divides by is not a positive number.
    #[error("{name} must be a positive number, got {value}")]
    NotPositive {
        /// The key (dotted, as in the TOML: `vehicle.mass`).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A value is negative or not a number.
    #[error("{name} must be >= 0, got {value}")]
    Negative {
        /// The key (dotted, as in the TOML).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The sprung mass is more than the whole car's.
    #[error("vehicle.sprung_mass ({sprung_mass}) exceeds vehicle.mass ({mass})")]
    SprungMass {
        /// `vehicle.sprung_mass`, kg.
        sprung_mass: f64,
        /// `vehicle.mass`, kg.
        mass: f64,
    },
    /// The front brake share is outside `[0, 1]`.
    #[error("vehicle.brake_front_share must be in [0, 1], got {value}")]
    BrakeShare {
        /// The value given.
        value: f64,
    },
    /// A sensor channel's noise, bias, scale, range or bandwidth is
    /// negative or not a number.
    #[error("sensors.{channel}: every value must be a number >= 0")]
    SensorValue {
        /// The channel (`wheel`, `torque`, `accel`, `gyro`).
        channel: &'static str,
    },
    /// An ADC resolution outside 2..=32 bits.
    #[error("sensors.{channel}.bits must be 0 (no ADC) or 2..=32, got {bits}")]
    SensorBits {
        /// The channel.
        channel: &'static str,
        /// The bits given.
        bits: u32,
    },
    /// An ADC with no range.
    #[error("sensors.{channel}.range must be > 0 with an ADC")]
    SensorRange {
        /// The channel.
        channel: &'static str,
    },
    /// A bandwidth at or above the fine step's Nyquist frequency.
    #[error("sensors.{channel}.bandwidth must be below {limit} Hz, got {bandwidth}")]
    SensorBandwidth {
        /// The channel.
        channel: &'static str,
        /// The bandwidth given, Hz.
        bandwidth: f64,
        /// The Nyquist frequency of the fine step, Hz.
        limit: f64,
    },
    /// A torque fault's start, duration or torque is unusable.
    #[error("faults.torque[{index}]: start, duration (>= 0) and torque must be numbers")]
    TorqueFault {
        /// Its index in `faults.torque`.
        index: usize,
    },
    /// A wheel-speed dropout's start or duration is unusable.
    #[error("faults.dropouts[{index}]: start and duration (>= 0) must be numbers")]
    DropoutFault {
        /// Its index in `faults.dropouts`.
        index: usize,
    },
    /// A dropout names a wheel the car does not have.
    #[error("faults.dropouts[{index}]: wheel {wheel} does not exist (0 FL, 1 FR, 2 RL, 3 RR)")]
    NoSuchWheel {
        /// Its index in `faults.dropouts`.
        index: usize,
        /// The wheel given.
        wheel: usize,
    },
    /// No vehicle preset of that name, and no file to read instead.
    #[error("no vehicle preset '{name}'; choose one of {} or give a TOML file", presets.join(", "))]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The presets there are.
        presets: &'static [&'static str],
    },
    /// Not valid TOML, or a key or value the configuration does not know.
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    /// The configuration could not be written as a TOML table to merge
    /// overrides into.
    #[error(transparent)]
    TomlSer(#[from] toml::ser::Error),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::car::{vehicle_from, CarConfig, CarParams, CarSimError};

    #[test]
    fn a_bad_key_names_itself() {
        let mut p = CarParams::bmw_320i();
        p.mass = -5.0;
        assert_eq!(
            p.check(),
            Err(CarConfigError::NotPositive {
                name: "vehicle.mass",
                value: -5.0
            })
        );
        let e = vehicle_from("tractor", None).unwrap_err();
        assert!(matches!(e, CarConfigError::UnknownPreset { ref name, .. } if name == "tractor"));
        assert!(e.to_string().contains("bmw-320i"), "{e}");
        let cfg = CarConfig::new(CarParams::bmw_320i());
        assert!(matches!(
            cfg.with_overrides("[vehicle]\nmas = 1.0\n"),
            Err(CarConfigError::Toml(_))
        ));
        let e = crate::car::simulate_named("nowhere", None, 1, 100.0, &mut |_| {}).unwrap_err();
        assert!(matches!(e, CarSimError::Unknown { ref name, .. } if name == "nowhere"));
    }
}
