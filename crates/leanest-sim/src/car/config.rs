//! A car simulation's whole configuration, and TOML overrides of any part.

use super::error::CarConfigError;
use super::faults::CarFaults;
use super::params::CarParams;
use super::sensors::CarSensorConfig;
use serde::{Deserialize, Serialize};

/// Vehicle and sensors of a car simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarConfig {
    /// The car.
    pub vehicle: CarParams,
    /// Its sensors.
    pub sensors: CarSensorConfig,
    /// Scheduled faults (none by default).
    #[serde(default)]
    pub faults: CarFaults,
}

impl CarConfig {
    /// Preset `vehicle` with default sensors.
    pub fn new(vehicle: CarParams) -> Self {
        CarConfig {
            vehicle,
            sensors: CarSensorConfig::default(),
            faults: CarFaults::default(),
        }
    }

    /// Apply the TOML overrides in `text` (any subset of keys, e.g.
    /// `[vehicle] mass = 1400.0`) on top of `self`.
    pub fn with_overrides(&self, text: &str) -> Result<CarConfig, CarConfigError> {
        let over: toml::Table = text.parse()?;
        let mut base = toml::Table::try_from(self)?;
        merge(&mut base, over);
        Ok(toml::Value::Table(base).try_into()?)
    }

    /// The whole configuration as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }
}

/// A vehicle from a preset name, or from a TOML file's text (`[vehicle]`
/// table over the `bmw-320i` preset, or a bare table of vehicle keys).
pub fn vehicle_from(spec: &str, file_text: Option<&str>) -> Result<CarParams, CarConfigError> {
    if let Some(p) = CarParams::preset(spec) {
        return Ok(p);
    }
    let Some(text) = file_text else {
        return Err(CarConfigError::UnknownPreset {
            name: spec.to_string(),
            presets: &CarParams::PRESETS,
        });
    };
    let table: toml::Table = text.parse()?;
    let wrapped = if table.contains_key("vehicle") {
        text.to_string()
    } else {
        format!("[vehicle]\n{text}")
    };
    let base = match table
        .get("vehicle")
        .and_then(|v| v.get("name"))
        .or_else(|| table.get("name"))
        .and_then(|v| v.as_str())
        .and_then(CarParams::preset)
    {
        Some(p) => p,
        None => CarParams::bmw_320i(),
    };
    let cfg = CarConfig::new(base).with_overrides(&wrapped)?;
    cfg.vehicle.check()?;
    Ok(cfg.vehicle)
}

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
