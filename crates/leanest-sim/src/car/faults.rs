//! Scheduled faults for robustness tests: wheel-speed dropouts (a channel
//! reading 0, as an ABS input does when it loses the signal, or NaN, as a
//! logger writes a missing sample), and torque events that override the
//! driver (a hard brake that locks the wheels, a hard launch that spins the
//! driven ones). The physics does the rest: a brake torque above what the
//! tyres transmit (`mu Fz Re` per wheel) drives the wheel to 0, where it
//! stays locked; a drive torque above it spins the wheel up along the
//! falling side of the magic formula.
//!
//! In TOML (`[faults]`, all optional):
//!
//! ```toml
//! [[faults.torque]]
//! start = 30.0      # s
//! duration = 1.5    # s
//! torque = -9000.0  # total wheel torque, N m (brake negative)
//!
//! [[faults.dropouts]]
//! wheel = 0         # 0 FL, 1 FR, 2 RL, 3 RR
//! start = 20.0
//! duration = 2.0
//! nan = true        # NaN instead of 0
//! ```

use super::error::CarConfigError;
use serde::{Deserialize, Serialize};

/// The driver's torque replaced by `torque` over `[start, start + duration)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueEvent {
    /// Start time, s.
    pub start: f64,
    /// Length, s.
    pub duration: f64,
    /// Total wheel torque, N m (drive positive, brake negative).
    pub torque: f64,
}

/// One wheel-speed channel lost over `[start, start + duration)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelDropout {
    /// Wheel index: 0 FL, 1 FR, 2 RL, 3 RR.
    pub wheel: usize,
    /// Start time, s.
    pub start: f64,
    /// Length, s.
    pub duration: f64,
    /// Read NaN (a missing sample) instead of 0 (a lost signal).
    #[serde(default)]
    pub nan: bool,
}

/// Every scheduled fault of a ride (none by default).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarFaults {
    /// Torque overrides.
    #[serde(default)]
    pub torque: Vec<TorqueEvent>,
    /// Wheel-speed dropouts.
    #[serde(default)]
    pub dropouts: Vec<WheelDropout>,
}

fn active(t: f64, start: f64, duration: f64) -> bool {
    t >= start && t < start + duration
}

impl CarFaults {
    /// The torque override active at `t`, if any (the first listed wins).
    pub fn torque_at(&self, t: f64) -> Option<f64> {
        self.torque
            .iter()
            .find(|e| active(t, e.start, e.duration))
            .map(|e| e.torque)
    }

    /// Apply the dropouts active at `t` to wheel readings FL..RR.
    pub fn apply_dropouts(&self, t: f64, wheels: &mut [f64]) {
        for d in &self.dropouts {
            if active(t, d.start, d.duration) {
                if let Some(w) = wheels.get_mut(d.wheel) {
                    *w = if d.nan { f64::NAN } else { 0.0 };
                }
            }
        }
    }

    /// Check every value.
    pub fn check(&self) -> Result<(), CarConfigError> {
        let fine = |start: f64, duration: f64| {
            start.is_finite() && duration.is_finite() && duration >= 0.0
        };
        for (index, e) in self.torque.iter().enumerate() {
            if !(fine(e.start, e.duration) && e.torque.is_finite()) {
                return Err(CarConfigError::TorqueFault { index });
            }
        }
        for (index, d) in self.dropouts.iter().enumerate() {
            if !fine(d.start, d.duration) {
                return Err(CarConfigError::DropoutFault { index });
            }
            if d.wheel > 3 {
                return Err(CarConfigError::NoSuchWheel {
                    index,
                    wheel: d.wheel,
                });
            }
        }
        Ok(())
    }
}
