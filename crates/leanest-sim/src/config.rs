//! Everything a simulation run can be told, with TOML overrides layered on a
//! scenario's defaults.
//!
//! A file only names what it changes:
//!
//! ```toml
//! [vehicle]
//! tyre_radius = 0.06
//! [rider]
//! roll_oscillation_deg = 0.0
//! [sensors.gyro]
//! turn_on_bias_max = 0.0035  # rad/s
//! ```
//!
//! Unknown keys are errors (a typo must not be silently ignored).

use crate::scenario::Scenario;
use crate::sensors::SensorConfig;
use crate::vehicle::{RiderConfig, VehicleConfig};
use serde::{Deserialize, Serialize};

/// Geodetic origin of the ride's local NED frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Ellipsoidal altitude, m.
    pub alt: f64,
}

/// The full configuration of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// The machine.
    pub vehicle: VehicleConfig,
    /// The rider.
    pub rider: RiderConfig,
    /// The sensors.
    pub sensors: SensorConfig,
    /// Where on Earth the ride starts.
    pub origin: Origin,
}

/// A configuration file that could not be applied.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// Not valid TOML, or a key or value the configuration does not know.
    #[error("simulation config: {0}")]
    Toml(#[from] toml::de::Error),
    /// The configuration could not be written as a TOML table to merge
    /// overrides into.
    #[error("simulation config: {0}")]
    TomlSer(#[from] toml::ser::Error),
}

impl SimConfig {
    /// The defaults of `scenario`.
    pub fn for_scenario(scenario: &Scenario) -> SimConfig {
        let (lat_deg, lon_deg, alt) = scenario.origin;
        SimConfig {
            vehicle: scenario.vehicle(),
            rider: scenario.rider(),
            sensors: scenario.sensors(),
            origin: Origin {
                lat_deg,
                lon_deg,
                alt,
            },
        }
    }

    /// Apply the overrides in the TOML text `text` on top of `self`.
    pub fn with_overrides(&self, text: &str) -> Result<SimConfig, ConfigError> {
        let over: toml::Table = text.parse().map_err(ConfigError::Toml)?;
        let mut base = toml::Table::try_from(self)?;
        merge(&mut base, over);
        toml::Value::Table(base)
            .try_into()
            .map_err(ConfigError::Toml)
    }

    /// The whole configuration as TOML (what `leanest simulate --print-params` shows).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }
}

/// Deep merge: tables merge key by key, anything else is replaced.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}
