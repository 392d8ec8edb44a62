//! Speed-based LF roll (Boniolo et al. section 3).
//!
//! ```text
//! phi_tilde = atan(v_LF * wz_LF / g),     phi_LF = W(phi_tilde)
//! ```
//!
//! with `wz_LF` the LF part of the bias-corrected yaw rate, `v_LF` that of the
//! wheel speed and `W` a [`WarpingFunction`].
//!
//! **Which roll it returns.** In a steady turn the specific force lies in the
//! vehicle's symmetry plane (no lateral tyre force in a thin-disc model), and
//! body y makes the angle `phi` with the horizontal in this project's order
//! `Rz*Rx*Ry` whatever the pitch. Balancing along body y: `v*Omega*cos(phi)*
//! cos(theta) = g*sin(phi)`, with `Omega` the yaw rate about the vertical and
//! `v` the speed along the path; the yaw gyro reads
//! `wz = cos(theta)*cos(phi)*Omega`. Hence `v*wz/g = sin(phi)` **exactly, on
//! any slope**: the speed-based LF is the absolute roll (from gravity's
//! vertical), unaffected by slope and by bank for a thin tyre. Bank enters only
//! through the tyre term (see [`super::tyre`]); transients (the lean leads the
//! yaw rate on corner entry), wheel slip and a yaw-gyro bias (`v*b_z/g`, 3
//! degrees for 1 deg/s at 30 m/s) are its real errors.
//!
//! **Loss of sensitivity.** Where `|dphi/dm|` exceeds `max_sensitivity`, or
//! the warping saturates, the output is flagged `saturated` and the last good
//! LF roll is held rather than following an ill-posed inverse.

use super::sample::INV_G;
use super::warping::{Warped, WarpingFunction};
use crate::math::atan;
use crate::split::FrequencySplit;

/// Default sensitivity limit `|dphi/dm|`: beyond it an error of 0.01 in
/// `v*wz/g` moves the lean by more than 2.3 degrees (ideal warping: 75 degrees
/// of lean).
// Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
pub const DEFAULT_MAX_SENSITIVITY: f64 = 4.0;

/// Speed-based LF roll (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedBasedLf {
    warping: WarpingFunction,
    max_sensitivity: f64,
    wz: FrequencySplit,
    v: FrequencySplit,
    v_seen: bool,
    wz_seen: bool,
    last: f64,
}

/// One speed-based LF output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpeedLf {
    /// LF roll, rad (held while saturated or invalid).
    pub roll: f64,
    /// Measurement `m = v_LF*wz_LF/g` (the balance angle is `atan(m)`,
    /// see [`SpeedLf::phi_tilde`]).
    pub measurement: f64,
    /// `|dphi/dm|` at this point.
    pub sensitivity: f64,
    /// Sensitivity lost: `roll` is the last good value.
    pub saturated: bool,
    /// Speed and yaw rate have both been seen.
    pub valid: bool,
}

impl SpeedLf {
    /// Balance angle `phi_tilde = atan(v_LF*wz_LF/g)`, rad (computed on
    /// demand: the warping works on `m` directly).
    pub fn phi_tilde(&self) -> f64 {
        atan(self.measurement)
    }
}

impl SpeedBasedLf {
    /// With cut-off `fc_hz`, a warping and a sensitivity limit (use
    /// [`DEFAULT_MAX_SENSITIVITY`]).
    pub fn new(fc_hz: f64, warping: WarpingFunction, max_sensitivity: f64) -> Self {
        SpeedBasedLf {
            warping,
            max_sensitivity: if max_sensitivity > 0.0 {
                max_sensitivity
            } else {
                DEFAULT_MAX_SENSITIVITY
            },
            wz: FrequencySplit::new(fc_hz, 0.0),
            v: FrequencySplit::new(fc_hz, 0.0),
            v_seen: false,
            wz_seen: false,
            last: 0.0,
        }
    }

    /// The warping in use.
    pub fn warping(&self) -> &WarpingFunction {
        &self.warping
    }

    /// Feed a bias-corrected yaw rate (rad/s) and a wheel speed (m/s), either
    /// possibly missing, over `dt`.
    pub fn update(&mut self, wz: Option<f64>, v: Option<f64>, dt: f64) -> SpeedLf {
        if let Some(v) = v {
            if !self.v_seen {
                // Start the speed low-pass at the first speed, not at zero.
                self.v.reset(v);
                self.v_seen = true;
            }
            self.v.update(v, dt);
        }
        if let Some(w) = wz {
            self.wz.update(w, dt);
            self.wz_seen = true;
        }
        let valid = self.v_seen && self.wz_seen;
        let measurement = self.v.lf() * self.wz.lf() * INV_G;
        let w: Warped = self.warping.apply_measurement(measurement, self.last);
        let saturated =
            w.saturated || w.sensitivity.is_nan() || w.sensitivity > self.max_sensitivity;
        if valid && !saturated {
            self.last = w.roll;
        }
        SpeedLf {
            roll: self.last,
            measurement,
            sensitivity: w.sensitivity,
            saturated: valid && saturated,
            valid,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, tan};
    use crate::roll::tyre::TyreGeometry;
    use crate::G;

    #[test]
    fn steady_turn_is_exact_with_the_ideal_warping() {
        // v = 25 m/s, lean 40 degrees: Omega = g tan(phi)/v, wz = cos(phi)*Omega.
        for &phi in &[0.7f64, -0.7, 0.05] {
            let v = 25.0;
            let wz = cos(phi) * G * tan(phi) / v;
            let mut s = SpeedBasedLf::new(0.15, WarpingFunction::Ideal, DEFAULT_MAX_SENSITIVITY);
            let mut out = SpeedLf::default();
            for _ in 0..100 {
                out = s.update(Some(wz), Some(v), 0.01);
            }
            // The speed low-pass starts at v; the yaw low-pass from 0 has
            // reached wz to 1 - e^(-0.94) = 61 %: run until converged.
            for _ in 0..20_000 {
                out = s.update(Some(wz), Some(v), 0.01);
            }
            assert!((out.roll - phi).abs() < 1e-9, "{phi}: {}", out.roll);
            assert!(out.valid && !out.saturated);
        }
    }

    #[test]
    fn fat_tyre_saturation_holds_the_last_good_value() {
        let t = TyreGeometry::new(0.09, 0.6).unwrap();
        let mut s = SpeedBasedLf::new(1.0, WarpingFunction::Tyre(t), DEFAULT_MAX_SENSITIVITY);
        let v = 20.0;
        // Ramp m = v*wz/g slowly through and past the peak.
        let mut last_good = 0.0;
        let mut flagged = false;
        for k in 0..40_000 {
            let m = t.peak_measurement() * 1.2 * k as f64 / 40_000.0;
            let out = s.update(Some(m * G / v), Some(v), 0.01);
            assert!(out.roll.is_finite() && out.roll.abs() <= t.peak_lean() + 1e-9);
            if out.saturated {
                flagged = true;
                assert_eq!(out.roll, last_good);
            } else {
                last_good = out.roll;
            }
        }
        assert!(flagged);
        // Held below the peak lean, in the steep part of the curve.
        assert!(last_good > 0.8 && last_good < t.peak_lean());
    }

    #[test]
    fn no_speed_means_invalid() {
        let mut s = SpeedBasedLf::new(0.15, WarpingFunction::Ideal, 0.0);
        let out = s.update(Some(0.3), None, 0.01);
        assert!(!out.valid && out.roll == 0.0);
    }
}
