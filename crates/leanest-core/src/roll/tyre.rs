//! Toroidal-tyre correction and the fat-tyre loss of sensitivity.
//!
//! A tyre of cross-section radius `ct` touches the road at the side of its
//! crown, not in the symmetry plane. In a steady turn the road force passes
//! through the centre of gravity G, so the line from the contact point P to G
//! leans by the thin-disc angle `phi0` from gravity's vertical, with
//! `tan(phi0) = v*Omega/g` (horizontal specific force over vertical). The
//! crown centre C is `ct` from P along the road normal (tilted by the road
//! bank `chi`), G is `h - ct` from C along the symmetry plane (`h` = CoG
//! height along the symmetry plane). The sine rule in triangle P-C-G gives
//!
//! ```text
//! sin(phi - phi0) / ct = sin(phi0 - chi) / (h - ct)
//! phi = phi0 + asin(k*sin(phi0 - chi)),      k = ct / (h - ct)
//! ```
//!
//! The yaw gyro reads `wz = cos(phi)*Omega` (steady, pitch small), so the
//! speed-based method sees
//!
//! ```text
//! m = v*wz/g = cos(phi)*tan(phi0) = cos(phi0 + asin(k*sin phi0)) * tan(phi0)
//! ```
//!
//! For `k = 0` this is `sin(phi0)`, monotonic up to 90 degrees. For `k > 0`
//! the extra lean makes `cos(phi)` fall faster than `tan(phi0)` grows:
//! `dm/dphi0 = cos(phi)/cos^2(phi0) - sin(phi)*tan(phi0)*(1 + A')`, with
//! `A' = k*cos(phi0)/sqrt(1 - k^2 sin^2 phi0)`, vanishes at a peak lean
//! (61 degrees of true lean for `ct = 0.09 m, h = 0.6 m`). Beyond the peak the
//! measurement decreases with lean: `m` does not determine the lean there,
//! and near the peak `dphi/dm` blows up. [`TyreGeometry::invert`] reports
//! that as saturation and clamps at the peak lean instead of guessing.
//!
//! Road bank enters only through `asin(k*sin(phi0 - chi))`: the balance is
//! about gravity, not the road. [`TyreGeometry::invert`] assumes `chi = 0`
//! (the bank is unknown on board); its bias on a banked road is
//! `phi_est - phi ~ (1 + A')*dphi0 + A'*chi` to first order in `chi`, where
//! `dphi0 = chi*sin(phi)*tan(phi0)*A' / (dm/dphi0)` is the thin-disc lean the
//! inversion mistakes the bank for.

use super::error::{check, RollError};
use crate::math::{asin, cos, sin, sqrt, tan};

/// Tyre cross-section and CoG height (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreGeometry {
    ct: f64,
    h: f64,
    k: f64,
    phi0_peak: f64,
    m_peak: f64,
}

/// Result of inverting the steady-turn relation for the lean.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreLean {
    /// True (absolute) lean `phi`, rad.
    pub roll: f64,
    /// Thin-disc lean `phi0`, rad.
    pub roll_thin_disc: f64,
    /// Sensitivity `|dphi/dm|` at this point, rad per unit of `v*wz/g`.
    pub sensitivity: f64,
    /// `|m|` reached the peak: lean clamped at the peak lean.
    pub saturated: bool,
}

impl TyreGeometry {
    /// Geometry from the tyre cross-section radius `ct` (m) and the CoG height
    /// along the symmetry plane `h` (m). Requires `0 <= ct < h/2`, i.e.
    /// `k < 1` (a tyre fatter than that would not stand up).
    pub fn new(ct: f64, h: f64) -> Result<Self, RollError> {
        let h = check("cog_height", h, 1e-3, 10.0, "a height in (0, 10] m")?;
        let ct = check("tyre_radius", ct, 0.0, 0.4999 * h, "0 <= ct < cog_height/2")?;
        let k = ct / (h - ct);
        let mut g = TyreGeometry {
            ct,
            h,
            k,
            phi0_peak: 0.0,
            m_peak: 0.0,
        };
        // Golden-section search for the maximum of the unimodal m(phi0) on
        // (0, pi/2): once, at construction.
        let (mut lo, mut hi) = (0.0, core::f64::consts::FRAC_PI_2 - 1e-9);
        let r = 0.5 * (sqrt(5.0) - 1.0);
        for _ in 0..90 {
            let a = hi - r * (hi - lo);
            let b = lo + r * (hi - lo);
            if g.measured(a, 0.0) < g.measured(b, 0.0) {
                lo = a;
            } else {
                hi = b;
            }
        }
        g.phi0_peak = 0.5 * (lo + hi);
        g.m_peak = g.measured(g.phi0_peak, 0.0);
        Ok(g)
    }

    /// Tyre cross-section radius `ct`, m.
    pub fn tyre_radius(&self) -> f64 {
        self.ct
    }

    /// CoG height along the symmetry plane `h`, m.
    pub fn cog_height(&self) -> f64 {
        self.h
    }

    /// True lean from the thin-disc lean on a road of bank `chi` (rad):
    /// `phi = phi0 + asin(k*sin(phi0 - chi))`.
    pub fn lean(&self, phi0: f64, chi: f64) -> f64 {
        phi0 + asin(self.k * sin(phi0 - chi))
    }

    /// What the speed-based method measures in a steady turn of thin-disc lean
    /// `phi0` on a road of bank `chi`: `m = cos(phi)*tan(phi0)`.
    pub fn measured(&self, phi0: f64, chi: f64) -> f64 {
        cos(self.lean(phi0, chi)) * tan(phi0)
    }

    /// `dm/dphi0` at `chi = 0` (see module docs).
    fn dm(&self, phi0: f64) -> (f64, f64) {
        let s0 = sin(phi0);
        let ap = self.k * cos(phi0) / sqrt(1.0 - self.k * self.k * s0 * s0);
        let phi = self.lean(phi0, 0.0);
        let c0 = cos(phi0);
        (cos(phi) / (c0 * c0) - sin(phi) * tan(phi0) * (1.0 + ap), ap)
    }

    /// Largest `|v*wz/g|` a steady turn can produce with this tyre.
    pub fn peak_measurement(&self) -> f64 {
        self.m_peak
    }

    /// True lean at which the measurement peaks, rad.
    pub fn peak_lean(&self) -> f64 {
        self.lean(self.phi0_peak, 0.0)
    }

    /// Invert `m = v*wz/g` for the lean on a flat (unbanked) road. Newton's
    /// method on `m(phi0)`, safeguarded to `[0, phi0_peak]`, started from
    /// `guess` (the previous thin-disc lean, which makes one or two steps
    /// enough when streaming). Odd in `m`. A non-finite `m` gives upright.
    pub fn invert(&self, m: f64, guess: f64) -> TyreLean {
        if !m.is_finite() {
            return TyreLean::default();
        }
        let (sign, target) = if m < 0.0 { (-1.0, -m) } else { (1.0, m) };
        let peak = |s: &Self| {
            let phi = s.lean(s.phi0_peak, 0.0);
            TyreLean {
                roll: sign * phi,
                roll_thin_disc: sign * s.phi0_peak,
                sensitivity: f64::INFINITY,
                saturated: true,
            }
        };
        if target >= self.m_peak {
            return peak(self);
        }
        let g = if guess.is_finite() { guess.abs() } else { 0.0 };
        let mut x = if g > 0.0 && g < self.phi0_peak {
            g
        } else {
            asin(target) * 0.5
        };
        let mut slope = 1.0;
        for _ in 0..12 {
            let (d, _) = self.dm(x);
            slope = d;
            if d <= 0.0 {
                // Past the peak numerically: bisect back towards zero.
                x *= 0.5;
                continue;
            }
            let step = (self.measured(x, 0.0) - target) / d;
            let next = (x - step).clamp(0.0, self.phi0_peak);
            let done = (next - x).abs() < 1e-14;
            x = next;
            if done {
                break;
            }
        }
        let (d, ap) = self.dm(x);
        if d <= 0.0 || slope <= 0.0 {
            return peak(self);
        }
        TyreLean {
            roll: sign * self.lean(x, 0.0),
            roll_thin_disc: sign * x,
            sensitivity: (1.0 + ap) / d,
            saturated: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moto() -> TyreGeometry {
        TyreGeometry::new(0.09, 0.6).unwrap()
    }

    #[test]
    fn thin_tyre_is_the_ideal_relation() {
        let t = TyreGeometry::new(0.0, 0.6).unwrap();
        for &phi in &[0.1, 0.5, 1.0, 1.3] {
            let l = t.invert(sin(phi), 0.0);
            assert!((l.roll - phi).abs() < 1e-12, "{phi} {}", l.roll);
            // dphi/dm of asin is 1/cos.
            assert!((l.sensitivity - 1.0 / cos(phi)).abs() < 1e-6 / cos(phi));
        }
    }

    #[test]
    fn inversion_round_trips_below_the_peak() {
        let t = moto();
        for &phi0 in &[-0.9, -0.3, 0.0, 0.05, 0.4, 0.8, 0.93] {
            // m and the inverse are odd in the lean.
            let l = t.invert(t.measured(phi0, 0.0), 0.0);
            assert!((l.roll_thin_disc - phi0).abs() < 1e-10, "{phi0}");
            assert!((l.roll - t.lean(phi0, 0.0)).abs() < 1e-10);
            assert!(!l.saturated);
        }
    }

    #[test]
    fn fat_tyre_peaks_near_sixty_degrees_and_saturates() {
        let t = moto();
        let peak = t.peak_lean().to_degrees();
        assert!(peak > 55.0 && peak < 66.0, "peak at {peak} deg");
        // Past the peak the measurement falls: non-monotonic.
        let beyond = t.measured(t.phi0_peak + 0.1, 0.0);
        assert!(beyond < t.peak_measurement());
        let l = t.invert(t.peak_measurement() * 1.01, 0.3);
        assert!(l.saturated && (l.roll - t.peak_lean()).abs() < 1e-12);
        // Near the peak the sensitivity is large, far below it is small.
        let near = t.invert(t.peak_measurement() * 0.999, 0.0);
        assert!(near.sensitivity > 5.0 && near.roll.is_finite());
        assert!(t.invert(0.2, 0.0).sensitivity < 1.5);
        assert!(!t.invert(f64::NAN, 0.0).roll.is_nan());
    }

    #[test]
    fn correction_size_matches_the_formula() {
        // dphi = asin(ct sin phi0/(h - ct)): ~ 2 degrees at 40 degrees lean.
        let t = moto();
        let phi0 = 40f64.to_radians();
        let d = (t.lean(phi0, 0.0) - phi0).to_degrees();
        let want = asin(0.09 * sin(phi0) / 0.51).to_degrees();
        assert!((d - want).abs() < 1e-12 && d > 5.0 && d < 7.0, "{d}");
    }

    #[test]
    fn bank_bias_matches_the_first_order_derivation() {
        let t = moto();
        let (phi0, chi) = (0.6, 0.02);
        let phi = t.lean(phi0, chi);
        let est = t.invert(t.measured(phi0, chi), 0.0).roll;
        let (d, ap) = t.dm(phi0);
        let dphi0 = chi * sin(phi) * tan(phi0) * ap / d;
        let want = (1.0 + ap) * dphi0 + ap * chi;
        // Second-order remainder ~ chi^2.
        assert!(
            ((est - phi) - want).abs() < 4.0 * chi * chi,
            "{} {want}",
            est - phi
        );
    }

    #[test]
    fn rejects_impossible_geometry() {
        assert!(TyreGeometry::new(0.4, 0.6).is_err());
        assert!(TyreGeometry::new(f64::NAN, 0.6).is_err());
        assert!(TyreGeometry::new(0.05, -1.0).is_err());
    }
}
