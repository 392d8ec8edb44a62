//! Two-wheeler and rider parameters: what the motion model needs to know.

use serde::{Deserialize, Serialize};

/// The machine: geometry and limits. Units SI unless the name says `_deg`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    /// Height of the centre of mass above the road along the symmetry plane, m.
    pub cog_height: f64,
    /// Tyre cross-section (crown) radius of the toroidal tyre, m.
    pub tyre_radius: f64,
    /// Largest lean the rider will use (the real, tyre-corrected lean), degrees.
    pub lean_max_deg: f64,
    /// Largest longitudinal acceleration upright, m/s^2.
    pub accel_max: f64,
    /// Largest braking deceleration upright, m/s^2 (positive number).
    pub brake_max: f64,
    /// Suspension pitch per g of longitudinal acceleration, degrees (nose
    /// down under braking).
    pub pitch_per_g_deg: f64,
    /// Natural frequency of the suspension pitch mode, Hz.
    pub pitch_freq_hz: f64,
    /// Damping ratio of the suspension pitch mode.
    pub pitch_damping: f64,
    /// Longitudinal tyre slip ratio per g of longitudinal acceleration.
    pub slip_per_g: f64,
    /// How much the rider brakes while leaned (trail braking), 0 to 1: the
    /// braking available at lateral grip use `x` is
    /// `b_max ((1 - t) (1 - x) + t sqrt(1 - x^2))`. 1 (the default) uses the
    /// whole friction ellipse, braking deep into the corner; 0 brakes on a
    /// friction diamond, done mostly upright before the turn-in.
    pub trail_braking: f64,
}

impl VehicleConfig {
    /// A sport motorcycle (cf. Boniolo's Aprilia RSV1000): CoG 0.6 m, a
    /// 180/55 rear tyre of 0.07 m crown radius (about 6 degrees of extra lean
    /// at 50 degrees, and the speed-based lean loses sensitivity near 63
    /// degrees), ~1 g braking.
    pub fn motorcycle() -> Self {
        VehicleConfig {
            cog_height: 0.6,
            tyre_radius: 0.07,
            lean_max_deg: 55.0,
            accel_max: 6.0,
            brake_max: 9.5,
            pitch_per_g_deg: 3.5,
            pitch_freq_hz: 1.6,
            pitch_damping: 0.5,
            slip_per_g: 0.08,
            trail_braking: 1.0,
        }
    }

    /// A road bicycle with rider (Zignoli: h = 1 m), 25 mm tyres.
    pub fn bicycle() -> Self {
        VehicleConfig {
            cog_height: 1.0,
            tyre_radius: 0.0125,
            lean_max_deg: 40.0,
            accel_max: 1.5,
            brake_max: 4.0,
            pitch_per_g_deg: 0.8,
            pitch_freq_hz: 2.5,
            pitch_damping: 0.6,
            slip_per_g: 0.05,
            trail_braking: 1.0,
        }
    }
}

impl Default for VehicleConfig {
    fn default() -> Self {
        Self::motorcycle()
    }
}

/// How the rider rides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RiderConfig {
    /// How far ahead of the path's curvature the lean runs, s (the rider
    /// leans the machine before the path bends: countersteering).
    pub lean_lead: f64,
    /// Standard deviation of the Gaussian that smooths the lean, s.
    pub lean_smoothing: f64,
    /// Amplitude of the rider-induced roll oscillation, degrees (0 = none).
    pub roll_oscillation_deg: f64,
    /// Lowest frequency of the roll oscillation's components, Hz.
    pub roll_oscillation_fmin: f64,
    /// Highest frequency of the roll oscillation's components, Hz.
    pub roll_oscillation_fmax: f64,
    /// Speed-tracking gain of the rider's throttle and brake, 1/s.
    pub speed_gain: f64,
    /// Time constant of the rider's acceleration command, s (limits jerk).
    pub accel_lag: f64,
    /// The rider's upper-body lean relative to the machine, towards the
    /// inside of the turn, degrees: `beta = body_lean * tanh(phi_c / 20 deg)`
    /// with `phi_c` the combined lean (76 % of it at 20 degrees, 90 % at 30):
    /// positive leans in or hangs off, 0 leans with the machine, negative
    /// leans out (scooters, supermoto). 0 by default.
    pub body_lean_deg: f64,
    /// How much of the body lean the combined centre of mass sees:
    /// `phi_c = phi_machine + share * beta` (small-angle moment balance about
    /// the contact line, `share = m_r h_r / (m h)`, rider's mass and
    /// CoG height over the whole's). The machine leans `share * beta` less
    /// than the balance lean when the rider leans in.
    pub body_lean_share: f64,
}

impl Default for RiderConfig {
    fn default() -> Self {
        RiderConfig {
            lean_lead: 0.15,
            lean_smoothing: 0.12,
            roll_oscillation_deg: 0.4,
            roll_oscillation_fmin: 0.6,
            roll_oscillation_fmax: 2.0,
            speed_gain: 2.0,
            accel_lag: 0.2,
            body_lean_deg: 0.0,
            body_lean_share: 0.0,
        }
    }
}
