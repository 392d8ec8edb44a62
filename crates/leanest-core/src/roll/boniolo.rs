//! The two complete estimators of Boniolo et al.: `phi = phi_HF + phi_LF`,
//! with the LF roll from speed ([`SpeedRoll`]) or from the 45-degree gyros
//! ([`GyroRoll`]).
//!
//! Both subtract the gyro zero rates (from the opening-straight window, then,
//! if enabled, the on-line [`BiasTracker`]) before splitting, so a bias `b`
//! that is known leaves no error and an unknown remainder `e` leaves the HF
//! bound `e/(2*pi*fc)`.
//!
//! **Lean lead.** A rider tips the machine before the path bends
//! (countersteering), so the steady-turn balance that the speed method
//! inverts describes an earlier lean. [`SplitConfig::lean_lead`] corrects
//! the LF roll by `tau*H(A*LF(wx - b_x))` (`H` a slow high-pass), with `tau` fixed or learnt on-line
//! from the ride (derivation and estimator in [`super::lead`]); the
//! roll-rate low-pass is the one the HF integrator already keeps
//! (`LF(wx) = LF(phi_dot)` without pitch).

use super::calibration::{BiasTracker, GyroZero, TrackerConfig};
use super::gyro_lf::{GyroBasedLf, GyroLfMode, DEFAULT_EPS};
use super::hf::HfRoll;
use super::lead::{LeadEstimator, LeanLeadMode};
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
    /// How far the lean leads the steady-turn balance (used by
    /// [`SpeedRoll`]; see [`super::lead`]). It depends on rider and machine,
    /// so the default learns it from the ride rather than assume a value.
    pub lean_lead: LeanLeadMode,
}

impl Default for SplitConfig {
    fn default() -> Self {
        SplitConfig {
            fc_hz: DEFAULT_FC_HZ,
            zero: GyroZero::default(),
            tracker: Some(TrackerConfig::default()),
            lean_lead: LeanLeadMode::default(),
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
    lead: LeadEstimator,
}

impl SpeedRoll {
    /// With a warping function (ideal, fitted or tyre).
    pub fn new(cfg: SplitConfig, warping: WarpingFunction) -> Self {
        SpeedRoll {
            zero: Zero::new(&cfg),
            hf: HfRoll::new(cfg.fc_hz, 0.0),
            lf: SpeedBasedLf::new(cfg.fc_hz, warping, DEFAULT_MAX_SENSITIVITY),
            lead: LeadEstimator::new(cfg.lean_lead),
        }
    }

    /// The lean lead applied at the last sample, s.
    pub fn lean_lead(&self) -> f64 {
        self.lead.tau()
    }
}

impl RollEstimator for SpeedRoll {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let z = self.zero.update(&c);
        let hf = self.hf.update(sub(c.gyro_x, z.x), c.dt);
        let lf = self.lf.update(sub(c.gyro_z, z.z), c.speed, c.dt);
        // Lean lead (super::lead): the HF integrator's roll-rate
        // low-pass is LF(wx - b_x).
        let mut roll_lf = lf.roll;
        // The lead this sample's correction uses (the update learns the next).
        let lead = self.lead.tau();
        if self.lead.active() {
            let r = self.hf.wx_lf();
            let a = self
                .lf
                .warping()
                .lead_amplification(lf.sensitivity, lf.measurement);
            let basis = a * r;
            let usable = lf.valid && !lf.saturated && c.gyro_x.is_some();
            roll_lf += self.lead.update(lf.roll, basis, r, c.dt, usable);
        }
        RollEstimate {
            roll: hf + roll_lf,
            roll_hf: Some(hf),
            roll_lf: Some(roll_lf),
            roll_lf_speed: Some(roll_lf),
            bias_x: Some(z.x),
            bias_z: Some(z.z),
            valid: lf.valid,
            saturated: lf.saturated,
            lean_lead: Some(lead),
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
