//! Column-mapping presets for real-world logs (phone sensor apps, data loggers).
//!
//! A preset reads a foreign export as it is (its own column names, units,
//! per-sensor clocks and sparse rows) and returns a canonical [`Log`]:
//! `t` on the gyro time base (seconds from its first sample), gyro and
//! specific force rotated from the phone's axes into body FRD through the
//! mounting ([`Mount`], given or estimated), GNSS fixes interpolated onto the
//! same times (never extrapolated, never across a gap). Every repair and
//! every estimate is in the [`PresetReport`].
//!
//! Presets: `sensorlog` (iOS SensorLog CSV export),
//! `phyphox` (phyphox CSV export: a directory or the `Accelerometer.csv`,
//! `Gyroscope.csv`, `Location.csv` files), `racechrono` (RaceChrono CSV v3
//! export: preamble, channel names, units and sources rows), `comma2k19`
//! (a comma2k19 segment folder of `.npy` arrays: IMU, CAN, GNSS, and the
//! localizer's pose, which becomes the `slope_ref`, `bank_ref` reference).

mod assemble;
mod comma2k19;
mod describe;
mod error;
mod join;
mod mount;
pub mod npy;
mod phyphox;
pub mod pose_reference;
mod racechrono;
mod sensorlog;
mod table;
mod vec3;

pub use comma2k19::{MEAN_BANK, PITCH_GRADIENT, ROLL_GRADIENT, WHEEL_RADIUS};
pub use describe::gnss_speed_as_wheel_speed;
pub use error::PresetError;
pub use join::{interpolate, Gap};
pub use mount::{Mount, MountEstimate};

use crate::log::Log;
use std::path::PathBuf;

/// The presets [`load`] knows, by name.
pub const PRESETS: &[&str] = &["sensorlog", "phyphox", "racechrono", "comma2k19"];

/// Options for [`load`].
#[derive(Debug, Clone, Default)]
pub struct PresetOptions {
    /// Phone-to-body rotation; `None` estimates it from the data.
    pub mount: Option<Mount>,
}

/// One sensor stream as read.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SensorReport {
    /// Sensor name (`gyroscope`, `accelerometer`, `gnss`).
    pub sensor: String,
    /// Samples kept.
    pub samples: usize,
    /// `1 / median step`, Hz.
    pub rate_hz: f64,
    /// Samples dropped for a repeated or backwards timestamp.
    pub dropped: usize,
    /// Values the app marked invalid (kept as "no sample").
    pub invalid: usize,
}

/// What a preset read, estimated and repaired.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PresetReport {
    /// Preset name.
    pub preset: &'static str,
    /// Files read.
    pub sources: Vec<String>,
    /// The column whose samples became the rows (`t`).
    pub time_base: String,
    /// Time of the first row in that column's own clock, s (`t = 0` there).
    pub t0: f64,
    /// How the accelerometer was converted to specific force.
    pub accelerometer: String,
    /// Offset added to the IMU clock to get the GNSS clock, s, when the two differ.
    pub clock_offset: Option<f64>,
    /// Per-sensor counts and rates.
    pub sensors: Vec<SensorReport>,
    /// Steps longer than 5 median steps of their sensor (log seconds).
    pub gaps: Vec<Gap>,
    /// Rotation phone -> body used.
    pub mount: Mount,
    /// How the rotation was found.
    pub mount_estimate: MountEstimate,
    /// Anything else worth knowing.
    pub notes: Vec<String>,
}

impl PresetReport {
    fn new(preset: &'static str, sources: Vec<String>) -> Self {
        let identity = Mount {
            rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        };
        Self {
            preset,
            sources,
            time_base: String::new(),
            t0: 0.0,
            accelerometer: String::new(),
            clock_offset: None,
            sensors: Vec::new(),
            gaps: Vec::new(),
            mount: identity,
            mount_estimate: identity.given(),
            notes: Vec::new(),
        }
    }
}

/// Load `paths` through preset `preset` (one of [`PRESETS`]).
pub fn load(
    preset: &str,
    paths: &[PathBuf],
    opts: &PresetOptions,
) -> Result<(Log, PresetReport), PresetError> {
    match preset.trim().to_ascii_lowercase().as_str() {
        "sensorlog" => match paths {
            [one] => sensorlog::load(one, opts.mount),
            _ => Err(PresetError::Inputs {
                preset: "sensorlog",
                reason: format!("expected one CSV export, got {} paths", paths.len()),
            }),
        },
        "phyphox" => phyphox::load(paths, opts.mount),
        "racechrono" => match paths {
            [one] => racechrono::load(one, opts.mount),
            _ => Err(PresetError::Inputs {
                preset: "racechrono",
                reason: format!("expected one CSV v3 export, got {} paths", paths.len()),
            }),
        },
        "comma2k19" => match paths {
            [one] => comma2k19::load(one, opts.mount),
            _ => Err(PresetError::Inputs {
                preset: "comma2k19",
                reason: format!("expected one segment folder, got {} paths", paths.len()),
            }),
        },
        _ => Err(PresetError::UnknownPreset {
            name: preset.to_string(),
            known: PRESETS.join(", "),
        }),
    }
}
