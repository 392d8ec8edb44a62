//! The two complete estimators of Boniolo et al.: `phi = phi_HF + phi_LF`,
//! with the LF roll from speed ([`SpeedRoll`]) or from the 45-degree gyros
//! ([`GyroRoll`]).
//!
//! Both subtract the gyro zero rates (from the opening-straight window, then,
//! if enabled, the on-line [`BiasTracker`]) before splitting, so a bias `b`
//! that is known leaves no error and an unknown remainder `e` leaves the HF
//! bound `e/(2*pi*fc)`.
//!
//! **Balance lead.** A rider tips the machine before the path bends
//! (countersteering), so the steady-turn balance that the speed method
//! inverts describes the lean `tau` seconds ago: `m(t) = sin(phi(t - tau))`.
//! Its LF is then `LF(phi) - tau*LF(phi_dot)` to first order, an error of
//! `tau*d(phi_LF)/dt` that peaks on fast corner entries and exits (0.15 s
//! times 29 deg/s = 4.3 degrees on the country road's braking entry into a
//! 38-degree corner). [`SplitConfig::balance_lag`] adds the first-order
//! correction back: `phi_LF = W(m_LF) + tau*LF(wx - b_x)`, with the roll-rate
//! low-pass the HF integrator already keeps (`LF(wx) = LF(phi_dot)` without
//! pitch), so it costs one multiply-add.

use super::calibration::{BiasTracker, GyroZero, TrackerConfig};
use super::gyro_lf::{GyroBasedLf, GyroLfMode, DEFAULT_EPS};
use super::hf::HfRoll;
use super::sample::{ImuSample, RollEstimate, RollEstimator};
use super::speed_lf::{SpeedBasedLf, DEFAULT_MAX_SENSITIVITY};
use super::warping::WarpingFunction;
use crate::split::DEFAULT_FC_HZ;

/// Settings shared by both split estimators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitConfig {
    /// Frequency separator cut-off, Hz.
    pub fc_hz: f64,
    /// Gyro zero rates from calibration.
    pub zero: GyroZero,
    /// On-line zero tracking (`None`: calibration only).
    pub tracker: Option<TrackerConfig>,
    /// Time `tau` by which the lean leads the steady-turn balance, s (see
    /// module docs; used by [`SpeedRoll`]). It depends on rider and machine;
    /// the default 0 assumes nothing, as [`super::BlendConfig::balance_lag`]
    /// does.
    pub balance_lag: f64,
}

impl Default for SplitConfig {
    fn default() -> Self {
        SplitConfig {
            fc_hz: DEFAULT_FC_HZ,
            zero: GyroZero::default(),
            tracker: Some(TrackerConfig::default()),
            balance_lag: 0.0,
        }
    }
}

/// Zero rates, fixed or tracked.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Zero {
    fixed: GyroZero,
    tracker: Option<BiasTracker>,
}

impl Zero {
    fn new(cfg: &SplitConfig) -> Self {
        Zero {
            fixed: cfg.zero,
            tracker: cfg.tracker.map(|t| BiasTracker::new(cfg.zero, t)),
        }
    }
    fn update(&mut self, s: &super::sample::CleanSample) -> GyroZero {
        match &mut self.tracker {
            Some(t) => t.update(s),
            None => self.fixed,
        }
    }
}

fn sub(w: Option<f64>, b: f64) -> Option<f64> {
    w.map(|w| w - b)
}

/// Boniolo's main estimator: HF roll plus speed-based LF roll.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedRoll {
    zero: Zero,
    hf: HfRoll,
    lf: SpeedBasedLf,
    lag: f64,
}

impl SpeedRoll {
    /// With a warping function (ideal, fitted or tyre).
    pub fn new(cfg: SplitConfig, warping: WarpingFunction) -> Self {
        SpeedRoll {
            zero: Zero::new(&cfg),
            hf: HfRoll::new(cfg.fc_hz, 0.0),
            lf: SpeedBasedLf::new(cfg.fc_hz, warping, DEFAULT_MAX_SENSITIVITY),
            // A non-finite or negative lead is no lead.
            lag: if cfg.balance_lag.is_finite() && cfg.balance_lag > 0.0 {
                cfg.balance_lag
            } else {
                0.0
            },
        }
    }
}

impl RollEstimator for SpeedRoll {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let z = self.zero.update(&c);
        let hf = self.hf.update(sub(c.gyro_x, z.x), c.dt);
        let lf = self.lf.update(sub(c.gyro_z, z.z), c.speed, c.dt);
        // Balance lead (module docs): the HF integrator's roll-rate low-pass
        // is LF(wx - b_x).
        let roll_lf = lf.roll + self.lag * self.hf.wx_lf();
        RollEstimate {
            roll: hf + roll_lf,
            roll_hf: Some(hf),
            roll_lf: Some(roll_lf),
            roll_lf_speed: Some(roll_lf),
            bias_x: Some(z.x),
            bias_z: Some(z.z),
            valid: lf.valid,
            saturated: lf.saturated,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "speed"
    }
}

/// Boniolo's 4-gyro estimator: HF roll plus gyro-based LF roll.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroRoll {
    zero: Zero,
    hf: HfRoll,
    lf: GyroBasedLf,
}

impl GyroRoll {
    /// With the switching or least-squares formula.
    pub fn new(cfg: SplitConfig, mode: GyroLfMode) -> Self {
        GyroRoll {
            zero: Zero::new(&cfg),
            hf: HfRoll::new(cfg.fc_hz, 0.0),
            lf: GyroBasedLf::new(cfg.fc_hz, mode, DEFAULT_EPS, 0.01),
        }
    }
}

impl RollEstimator for GyroRoll {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let z = self.zero.update(&c);
        let hf = self.hf.update(sub(c.gyro_x, z.x), c.dt);
        let lf = self.lf.update(
            [
                sub(c.gyro_y, z.y),
                sub(c.gyro_z, z.z),
                sub(c.gyro_y45, z.y45),
                sub(c.gyro_z45, z.z45),
            ],
            c.dt,
        );
        RollEstimate {
            roll: hf + lf.roll,
            roll_hf: Some(hf),
            roll_lf: Some(lf.roll),
            roll_lf_gyro: Some(lf.roll),
            bias_x: Some(z.x),
            bias_z: Some(z.z),
            roll_std: lf.valid.then_some(lf.std),
            valid: lf.valid,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "gyro"
    }
}
