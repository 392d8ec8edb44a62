//! The two-step bank estimator of Jaballah et al.
//!
//! Roll model (see [`crate::observer::model`]), in project signs: with the
//! roll axis on the road, the sprung mass at height `h`, `rho = phi - chi`
//! the suspension roll and the accelerometer at the centre of gravity,
//!
//! ```text
//! Jxx rho'' + Cr rho' + Kr rho = -Ms h ay_s
//! ```
//!
//! (the torque of gravity and of the inertial force about the roll axis is
//! `Ms h (g sin(phi) - a_lat cos(phi))`, and `ay_s = a_lat cos(phi) - g sin(phi)
//! + h rho''`; the `Ms h^2 rho''` of the parallel-axis theorem cancels
//! against the accelerometer's `h rho''`). This is the paper's equation with
//! its `theta = -rho`, `theta_x = chi - theta = phi`. With `chi' = 0`:
//!
//! 1. a differentiator on `phi` gives `phi` and `phi'`, a second one on
//!    `phi'` gives `phi''`;
//! 2. `chi = phi + (Jxx phi'' + Cr phi' + Ms h ay_s) / Kr`.
//!
//! `StaticBank` drops the derivative terms (the steady-state roll model):
//! the baseline that shows what step 1 is worth.

use super::differentiator::Differentiator;
use super::model::CarModel;

/// One output of the bank estimator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BankEstimate {
    /// Road bank, rad, positive right side low.
    pub bank: f64,
    /// Absolute roll used, rad.
    pub roll: f64,
    /// Roll rate, rad/s.
    pub roll_rate: f64,
    /// Roll acceleration, rad/s^2.
    pub roll_accel: f64,
}

/// Bank from absolute roll and lateral specific force (see module docs).
#[derive(Debug, Clone)]
pub struct BankEstimator<D: Differentiator> {
    model: CarModel,
    d1: D,
    d2: D,
    out: BankEstimate,
}

impl<D: Differentiator> BankEstimator<D> {
    /// Estimator for `model` with differentiators `d1` (on `phi`) and `d2`
    /// (on `phi'`).
    pub fn new(model: CarModel, d1: D, d2: D) -> Self {
        BankEstimator {
            model,
            d1,
            d2,
            out: BankEstimate::default(),
        }
    }

    /// Replace the model's roll stiffness `Kr`, N m/rad (a learnt one: see
    /// [`crate::observer::roll_gradient`]); not finite or not positive:
    /// kept.
    pub fn set_roll_stiffness(&mut self, kr: f64) {
        if kr.is_finite() && kr > 0.0 {
            self.model.roll_stiffness = kr;
        }
    }

    /// One step with absolute roll `roll` (rad) and lateral specific force
    /// `acc_y` (m/s^2). Non-finite inputs hold the last estimate.
    pub fn update(&mut self, roll: f64, acc_y: f64, dt: f64) -> BankEstimate {
        if !(roll.is_finite() && acc_y.is_finite()) {
            return self.out;
        }
        let a = self.d1.update(roll, dt);
        let b = self.d2.update(a.rate, dt);
        let m = &self.model;
        let bank = a.value
            + (m.roll_inertia * b.rate
                + m.roll_damping * a.rate
                + m.sprung_mass * m.roll_arm * acc_y)
                / m.roll_stiffness;
        if bank.is_finite() {
            self.out = BankEstimate {
                bank,
                roll: a.value,
                roll_rate: a.rate,
                roll_accel: b.rate,
            };
        }
        self.out
    }
}

/// Steady-state bank `chi = phi + Ms h ay_s / Kr` (baseline).
pub fn static_bank(model: &CarModel, roll: f64, acc_y: f64) -> f64 {
    roll + model.sprung_mass * model.roll_arm * acc_y / model.roll_stiffness
}
