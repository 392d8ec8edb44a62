//! Gyro-based LF roll (Boniolo et al. section 4).
//!
//! From the body rates `wy = theta_dot + sin(phi)*psi_dot`,
//! `wz = sin(theta)*phi_dot + cos(theta)*cos(phi)*psi_dot`: with no pitch
//! motion (`theta = theta_dot = 0`), `wy/wz = tan(phi)` **at every instant**,
//! and in a steady turn on a slope `wy/wz = tan(phi)/cos(theta)`. It needs no
//! speed, no tyre model and no balance, so road bank and tyre geometry do not
//! enter; pitch does, through `cos(theta)` (a 1 degree error at 45 degrees of
//! lean with 14 degrees of body pitch) and through `theta_dot` in `wy`
//! (braking dive: `dphi = cos^2(phi)*theta_dot/wz`, unbounded as `wz -> 0`).
//!
//! **Formulas.** The paper's switching form rebuilds `wy` from one 45-degree
//! gyro and `wz` (kinematics: `w_y45 = (wy+wz)/sqrt 2`, `w_z45 = (wz-wy)/sqrt 2`):
//!
//! ```text
//! tan(phi) = 1 - sqrt(2)*w_z45/wz     wz >= 0 (right turns)
//! tan(phi) = sqrt(2)*w_y45/wz - 1     wz <  0 (left turns)
//! ```
//!
//! each using the 45-degree gyro that reads near zero around |phi| = 45
//! degrees, so its scale error matters least. The least-squares form uses
//! every gyro present: each reads a projection `u_i . (wy, wz)` with
//! `u = (1,0), (0,1), (1,1)/sqrt 2, (-1,1)/sqrt 2`; `(wy, wz) = A^-1 b` with
//! `A = sum u_i u_i^T`, `b = sum u_i w_i` (2x2, closed form).
//!
//! **Ratio, not atan2.** `Omega` changes sign with the turn direction, so the
//! roll is `atan(wy/wz)`, computed as `atan2(s*wy, |wz|)`, `s = sign(wz)`,
//! always in `(-pi/2, pi/2)`. As `wz -> 0` it is ill-conditioned: the one-
//! sigma error for rate errors `sigma` is `sigma*cos(phi)/|wz|`. The output is
//! faded to upright with the weight `w = smoothstep((|wz_LF| - eps)/eps)`
//! (0 below `eps`, 1 above `2 eps`, C1 in between): exact in a turn, never a
//! NaN or a jump in straight running, where the speed-based method is the one
//! to trust.

use crate::math::{atan, atan2, cos, fabs, sqrt};
use crate::split::FrequencySplit;

const SQRT_2: f64 = core::f64::consts::SQRT_2;
const C45: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// Which gyro-based formula to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyroLfMode {
    /// The paper's switching formula (needs `gyro_z` and the 45-degree gyros).
    Switching,
    /// Least squares over every gyro present.
    LeastSquares,
}

/// Default fade-out yaw rate `eps`, rad/s (2.3 degrees of lean at 20 m/s).
// Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
pub const DEFAULT_EPS: f64 = 0.02;

/// Roll from `(wy, wz)` as a ratio: `atan2(s*wy, |wz|)`, `s = sign(wz)`
/// (`s = 1` at `wz = 0`). In `[-pi/2, pi/2]`.
///
/// For `wz != 0` that is `atan(wy/wz)` in both signs, which costs about half
/// of the platform's `atan2`; `wz = ±0` (or a quotient that is not finite)
/// keeps `atan2`'s limits, `±pi/2` or 0 (a negative zero `wz` counts as
/// positive, so the result stays in range).
#[inline]
pub fn ratio_roll(wy: f64, wz: f64) -> f64 {
    let q = wy / wz;
    if q.is_finite() {
        atan(q)
    } else if wz < 0.0 {
        atan2(-wy, -wz)
    } else {
        atan2(wy, fabs(wz))
    }
}

/// The paper's switching formula as a rebuilt `wy`: `wz - sqrt2*w_z45` for
/// `wz >= 0`, `sqrt2*w_y45 - wz` otherwise, falling back to the other 45-degree
/// gyro when the preferred one is absent. `roll = ratio_roll(wy, wz)`.
pub fn switching_wy(wz: f64, w_y45: Option<f64>, w_z45: Option<f64>) -> Option<f64> {
    let from_z45 = w_z45.map(|w| wz - SQRT_2 * w);
    let from_y45 = w_y45.map(|w| SQRT_2 * w - wz);
    if wz >= 0.0 {
        from_z45.or(from_y45)
    } else {
        from_y45.or(from_z45)
    }
}

/// Least-squares `(wy, wz)` from whichever of `gyro_y, gyro_z, gyro_y45,
/// gyro_z45` are present (see module docs); `None` if they do not determine
/// both components.
pub fn least_squares_rates(
    wy: Option<f64>,
    wz: Option<f64>,
    w_y45: Option<f64>,
    w_z45: Option<f64>,
) -> Option<(f64, f64)> {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    if let Some(w) = wy {
        a11 += 1.0;
        b1 += w;
    }
    if let Some(w) = wz {
        a22 += 1.0;
        b2 += w;
    }
    if let Some(w) = w_y45 {
        a11 += 0.5;
        a12 += 0.5;
        a22 += 0.5;
        b1 += C45 * w;
        b2 += C45 * w;
    }
    if let Some(w) = w_z45 {
        a11 += 0.5;
        a12 -= 0.5;
        a22 += 0.5;
        b1 -= C45 * w;
        b2 += C45 * w;
    }
    let det = a11 * a22 - a12 * a12;
    if det < 0.25 {
        // Smallest non-singular determinant with these weights is 0.5.
        return None;
    }
    Some(((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det))
}

/// `smoothstep` fade weight for `|wz|` against `eps` (see module docs).
pub fn fade_weight(wz: f64, eps: f64) -> f64 {
    if eps.is_nan() || eps <= 0.0 {
        return 1.0;
    }
    let t = ((wz.abs() - eps) / eps).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// One gyro-based LF output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroLf {
    /// Faded LF roll `w * atan(wy_LF/wz_LF)`, rad.
    pub roll: f64,
    /// Unfaded ratio roll, rad.
    pub roll_ratio: f64,
    /// Fade weight in `[0, 1]` (0: straight, the ratio is not used).
    pub weight: f64,
    /// One-sigma roll error for a rate error `sigma_rate`:
    /// `sigma_rate*cos(phi)/sqrt(wz^2 + eps^2)`, rad.
    pub std: f64,
    /// The gyros present determine `(wy, wz)`.
    pub valid: bool,
}

/// Gyro-based LF roll with its four channel splits (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroBasedLf {
    mode: GyroLfMode,
    eps: f64,
    sigma_rate: f64,
    ch: [FrequencySplit; 4],
    seen: [bool; 4],
}

impl GyroBasedLf {
    /// With cut-off `fc_hz`, a mode, the fade rate `eps` (rad/s, see
    /// [`DEFAULT_EPS`]) and the rate error `sigma_rate` (rad/s) used for
    /// [`GyroLf::std`].
    pub fn new(fc_hz: f64, mode: GyroLfMode, eps: f64, sigma_rate: f64) -> Self {
        GyroBasedLf {
            mode,
            eps: if eps > 0.0 { eps } else { DEFAULT_EPS },
            sigma_rate: sigma_rate.abs(),
            ch: [FrequencySplit::new(fc_hz, 0.0); 4],
            seen: [false; 4],
        }
    }

    /// Feed bias-corrected `[gyro_y, gyro_z, gyro_y45, gyro_z45]` (rad/s, any
    /// missing) over `dt`. A channel missing in this sample holds its LF.
    pub fn update(&mut self, rates: [Option<f64>; 4], dt: f64) -> GyroLf {
        for ((ch, seen), r) in self.ch.iter_mut().zip(self.seen.iter_mut()).zip(rates) {
            if let Some(w) = r {
                ch.update(w, dt);
                *seen = true;
            }
        }
        let lf = |i: usize| self.seen[i].then(|| self.ch[i].lf());
        let rates = match self.mode {
            GyroLfMode::LeastSquares => least_squares_rates(lf(0), lf(1), lf(2), lf(3)),
            GyroLfMode::Switching => {
                // wz from the z gyro, or rebuilt from both 45-degree gyros.
                let wz = lf(1).or_else(|| Some((lf(2)? + lf(3)?) * C45));
                wz.and_then(|wz| Some((switching_wy(wz, lf(2), lf(3))?, wz)))
            }
        };
        let Some((wy, wz)) = rates else {
            return GyroLf::default();
        };
        let roll_ratio = ratio_roll(wy, wz);
        let weight = fade_weight(wz, self.eps);
        GyroLf {
            roll: weight * roll_ratio,
            roll_ratio,
            weight,
            std: self.sigma_rate * cos(roll_ratio) / sqrt(wz * wz + self.eps * self.eps),
            valid: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{body_rates, to_45, Attitude, AttitudeRates};

    fn turn(phi: f64, omega: f64) -> [Option<f64>; 4] {
        let w = body_rates(
            Attitude {
                yaw: 0.0,
                roll: phi,
                pitch: 0.0,
            },
            AttitudeRates {
                yaw: omega,
                roll: 0.0,
                pitch: 0.0,
            },
        );
        let (a, b) = to_45(w.y, w.z);
        [Some(w.y), Some(w.z), Some(a), Some(b)]
    }

    #[test]
    fn steady_turn_is_exact_both_ways_and_both_formulas() {
        for &(phi, om) in &[
            (0.8, 0.5),
            (-0.8, -0.5),
            (0.2, 0.1),
            (-1.1, -0.9),
            (0.785, 0.4),
        ] {
            for mode in [GyroLfMode::Switching, GyroLfMode::LeastSquares] {
                let mut g = GyroBasedLf::new(0.15, mode, DEFAULT_EPS, 0.01);
                let mut out = GyroLf::default();
                for _ in 0..20_000 {
                    out = g.update(turn(phi, om), 0.01);
                }
                // All channel low-passes converge alike, so the ratio is exact
                // to the rounding of the converged states.
                assert!(
                    (out.roll - phi).abs() < 1e-9,
                    "{mode:?} {phi}: {}",
                    out.roll
                );
            }
        }
    }

    #[test]
    fn switching_needs_only_z_and_one_45() {
        let [_, wz, a, b] = turn(0.6, 0.4);
        let wy = switching_wy(wz.unwrap(), None, b).unwrap();
        assert!((ratio_roll(wy, wz.unwrap()) - 0.6).abs() < 1e-12);
        let wy = switching_wy(wz.unwrap(), a, None).unwrap();
        assert!((ratio_roll(wy, wz.unwrap()) - 0.6).abs() < 1e-12);
        assert!(least_squares_rates(None, Some(0.1), None, None).is_none());
    }

    #[test]
    fn through_zero_yaw_rate_never_nan_never_jumps() {
        // A pitch rate (braking dive) with the yaw rate sweeping through 0.
        let mut g = GyroBasedLf::new(5.0, GyroLfMode::LeastSquares, DEFAULT_EPS, 0.01);
        let mut prev: Option<f64> = None;
        // Settle the 5 Hz low-passes on the first input (1 s = 31 time
        // constants) before judging continuity.
        let (a, b) = to_45(0.3, -0.1);
        for _ in 0..1000 {
            g.update([Some(0.3), Some(-0.1), Some(a), Some(b)], 0.001);
        }
        for k in 0..20_001 {
            let wz = -0.1 + 0.2 * k as f64 / 20_000.0;
            let wy = 0.3; // pure pitch rate, no roll at all
            let (a, b) = to_45(wy, wz);
            let out = g.update([Some(wy), Some(wz), Some(a), Some(b)], 0.001);
            assert!(out.roll.is_finite() && out.roll.abs() < core::f64::consts::FRAC_PI_2);
            if let Some(p) = prev {
                // Continuous: per step the inputs move by 1e-5 rad/s; the
                // steepest slope of w*atan(wy/wz) here is below 1e3 per rad/s.
                assert!((out.roll - p).abs() < 0.02, "jump at k={k}");
            }
            prev = Some(out.roll);
            if out.weight == 0.0 {
                assert_eq!(out.roll, 0.0);
            }
        }
    }
}
