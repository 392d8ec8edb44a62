//! The gyro ratio's cross-axis shares: the pitch gyro's share `a` of the
//! yaw rate and the yaw gyro's share `c` of the pitch rate, learnt by the
//! blend ([`super::blend`], states 6 and 7).
//!
//! **Where they come from.** Each gyro reads `g_i (u_i + d_i) . w`, its
//! nominal axis `u_i` tilted by a small `d_i` (a holder that is not square,
//! a die that is not; 1-3 degrees on a phone) and scaled by `g_i`. The
//! least-squares `(wy, wz)` the ratio is formed from (see [`super::gyro_lf`])
//! is then, to first order in the tilts,
//!
//! ```text
//! wy_m = (1 + e_y) wy + a wz + ...,   wz_m = (1 + e_z) wz + c wy + ...
//! ```
//!
//! and in a steady turn (`wy = sin(phi) r`, `wz = cos(phi) r`) the ratio's
//! roll `atan(wy_m/wz_m)` is off by
//!
//! ```text
//! dphi = a cos^2(phi) - c sin^2(phi) + (e_y - e_z) sin(phi) cos(phi).
//! ```
//!
//! A gyro calibration cannot see `a` or `c`: it measures zero rates where
//! every rate is zero. Gravity cannot either: the accelerometers' axes are
//! not the gyros'. So they are learnt from the ride. The first two terms are
//! even in the lean (the same roll offset in a left and a right turn), which
//! is what tells them from the lean gain `kappa` of the speed measurement
//! (`kappa sin(phi)`, odd) and from the lead (which follows the roll rate);
//! the third, odd in the lean like `kappa`, is not modelled.
//!
//! **Correction.** With estimates `(a_hat, c_hat)` the ratio is taken of
//!
//! ```text
//! wy' = wy_m - a_hat wz_m,   wz' = wz_m - c_hat wy_m,
//! ```
//!
//! which at the true shares is `(1 - a c) (wy, wz)`: the common factor
//! cancels in the ratio, so the correction is exact for this model, not
//! only to first order.
//!
//! **Measurement rows.** The ratio roll `z = atan(q)`, `q = k wy'/wz'`
//! (`k = cos(theta)`, the pitch term), depends on the estimates; at the true
//! shares it is the roll. Linearised about the estimates,
//! `z = phi + h_a (a - a_hat) + h_c (c - c_hat)` with
//!
//! ```text
//! h_a = -dz/da_hat =  k (wz_m/wz')       / (1 + q^2)   (~ cos^2(phi))
//! h_c = -dz/dc_hat = -k wy' wy_m / wz'^2 / (1 + q^2)   (~ -sin^2(phi))
//! ```
//!
//! so the filter's innovation `z - phi_hat` carries `h = [1, ..., h_a, h_c]`.

/// **Gate.** The rows are used only in a steady turn: roll rate below
/// [`STEADY_ROLL_RATE`] and the ratio's pitch-rate indicator (its HF part,
/// [`super::blend`]) below [`STEADY_PITCH_RATE`]. Elsewhere the ratio and
/// the balance disagree for reasons that last seconds (a braking dive's
/// `theta_dot` in `wy`, the rider's lead through a roll transient), and a
/// constant state absorbs whatever the white-noise model underrates.
/// Both bounds are assumed (a 3 deg/s roll; a 1 deg/s pitch rate), not tuned.
pub const STEADY_ROLL_RATE: f64 = 0.05;

/// Pitch-rate bound of the gate, rad/s (see [`STEADY_ROLL_RATE`]).
pub const STEADY_PITCH_RATE: f64 = 0.02;

/// The gate: whether a sample is a steady turn, its roll rate `roll_rate`
/// and the ratio's pitch-rate indicator `pitch_rate` (rad/s) both strictly
/// inside their bounds ([`STEADY_ROLL_RATE`], [`STEADY_PITCH_RATE`]). A
/// NaN rate (a missing roll gyro) is not steady.
pub fn steady_turn(roll_rate: f64, pitch_rate: f64) -> bool {
    roll_rate.abs() < STEADY_ROLL_RATE && pitch_rate.abs() < STEADY_PITCH_RATE
}

/// Bound on a learnt share `|a|`, `|c|`: 0.1 is a 5.7 degree tilt, about
/// twice the worst phone holder's, so only a runaway estimate is clipped.
pub const SHARE_MAX: f64 = 0.1;

/// The corrected rates and the rows of the two shares (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShareCorrection {
    /// `wy' = wy_m - a_hat wz_m`.
    pub wy: f64,
    /// `wz' = wz_m - c_hat wy_m`.
    pub wz: f64,
    /// `h_a`, the ratio roll's sensitivity to the share error `a - a_hat`.
    pub h_a: f64,
    /// `h_c`, its sensitivity to `c - c_hat`.
    pub h_c: f64,
}

/// The least-squares rates `(wy_m, wz_m)` corrected by the shares
/// `(a_hat, c_hat)`, and the rows for the ratio roll `atan(k wy'/wz')`
/// (module docs). Rows 0 when `wz'` is 0.
pub fn correct(wy_m: f64, wz_m: f64, a_hat: f64, c_hat: f64, k: f64) -> ShareCorrection {
    let wy = wy_m - a_hat * wz_m;
    let wz = wz_m - c_hat * wy_m;
    if wz == 0.0 {
        return ShareCorrection {
            wy,
            wz,
            h_a: 0.0,
            h_c: 0.0,
        };
    }
    let inv = 1.0 / wz;
    let q = k * wy * inv;
    let d = 1.0 / (1.0 + q * q);
    ShareCorrection {
        wy,
        wz,
        h_a: k * wz_m * inv * d,
        h_c: -k * wy * wy_m * inv * inv * d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distorted least-squares rates of a steady turn at lean `phi`.
    fn distorted(phi: f64, r: f64, a: f64, c: f64) -> (f64, f64) {
        let (wy, wz) = (phi.sin() * r, phi.cos() * r);
        (wy + a * wz, wz + c * wy)
    }

    #[test]
    fn the_true_shares_give_the_roll_exactly() {
        // (1 - ac) cancels in the ratio: exact to rounding, at any lean.
        for deg in [-50.0f64, -20.0, 0.0, 5.0, 35.0, 55.0] {
            let phi = deg.to_radians();
            let (wy, wz) = distorted(phi, 0.4, 0.07, -0.05);
            let s = correct(wy, wz, 0.07, -0.05, 1.0);
            assert!(((s.wy / s.wz).atan() - phi).abs() < 1e-14, "{deg}");
        }
    }

    #[test]
    fn uncorrected_bias_is_the_even_model() {
        // dphi = a cos^2 - c sin^2 to first order: second-order remainder
        // below (a + c)^2 = 4.9e-3 rad.
        let (a, c) = (0.04, 0.03);
        for deg in [-40.0f64, -10.0, 0.0, 25.0, 45.0] {
            let phi = deg.to_radians();
            let (wy, wz) = distorted(phi, 0.5, a, c);
            let want = a * phi.cos().powi(2) - c * phi.sin().powi(2);
            let got = (wy / wz).atan() - phi;
            assert!(
                (got - want).abs() < (a + c) * (a + c),
                "{deg}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn rows_are_the_derivatives_of_the_ratio_roll() {
        let z = |wy: f64, wz: f64, a: f64, c: f64, k: f64| {
            let s = correct(wy, wz, a, c, k);
            (k * s.wy / s.wz).atan()
        };
        let e = 1e-6;
        for (deg, k) in [(30.0f64, 1.0), (-45.0, 0.99), (10.0, 0.995)] {
            let (wy, wz) = distorted(deg.to_radians(), -0.3, 0.02, 0.01);
            let (a, c) = (0.01, -0.02);
            let s = correct(wy, wz, a, c, k);
            let da = -(z(wy, wz, a + e, c, k) - z(wy, wz, a - e, c, k)) / (2.0 * e);
            let dc = -(z(wy, wz, a, c + e, k) - z(wy, wz, a, c - e, k)) / (2.0 * e);
            // Central differences: error O(e^2) times the third derivative.
            assert!((s.h_a - da).abs() < 1e-8, "{deg}: {} vs {da}", s.h_a);
            assert!((s.h_c - dc).abs() < 1e-8, "{deg}: {} vs {dc}", s.h_c);
        }
        let zero = correct(0.0, 0.0, 0.0, 0.0, 1.0);
        assert_eq!((zero.h_a, zero.h_c), (0.0, 0.0));
    }

    use super::super::synth::{self, balanced, rmse_second_half, sample, Motion};
    use super::super::{BlendConfig, BlendedRoll, ImuSample, RollEstimator};
    use crate::kinematics::{Attitude, AttitudeRates, Ned};

    /// Lean amplitude (40 degrees) and period (60 s: a roll rate up to
    /// 0.07 rad/s, under the gate about half of each weave) of the weave below.
    const AMP: f64 = 0.698_131_700_797_731_8;
    const PERIOD: f64 = 60.0;

    /// Straight running between weaves, s.
    const STRAIGHT: f64 = 30.0;

    /// A slow weave, `phi = AMP sin(2 pi t/PERIOD)` for one period, then
    /// `STRAIGHT` s upright, repeated; balanced at every instant (`tan(phi)
    /// = v psi_dot/g`, level, no lead): the speed measurement is exact, so
    /// only the ratio is wrong. The straights pin the yaw bias, whose
    /// offset `v b_z/g` in the balance is as even in the lean as the share's.
    fn weave(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
        synth::weave(t, AMP, PERIOD, 1.0, STRAIGHT)
    }

    /// The pitch gyros reading `a` of the yaw rate (the yaw gyro square):
    /// y, y45 = (wy + wz)/sqrt 2 and z45 = (wz - wy)/sqrt 2, each with wy
    /// read as wy + a wz, so the least-squares wy has share a.
    fn pitch_reads_yaw(s: &mut ImuSample, a: f64) {
        let wz = s.gyro_z.unwrap();
        let h = core::f64::consts::FRAC_1_SQRT_2;
        s.gyro_y = s.gyro_y.map(|w| w + a * wz);
        s.gyro_y45 = s.gyro_y45.map(|w| w + h * a * wz);
        s.gyro_z45 = s.gyro_z45.map(|w| w - h * a * wz);
    }

    /// Roll RMSE over the last half and the learnt shares, with the pitch
    /// gyros reading `a` of the yaw rate ([`pitch_reads_yaw`]).
    fn ride(a: f64, std: f64) -> (f64, [f64; 2]) {
        let mut f = BlendedRoll::new(BlendConfig {
            ratio_share_std: std,
            ..BlendConfig::default()
        });
        let rmse = rmse_second_half(&mut f, weave, 0.01, 60_000, |s| pitch_reads_yaw(s, a));
        (rmse, f.ratio_shares())
    }

    /// The gate is open strictly inside both bounds, in either direction,
    /// and shut on or beyond either (and for a NaN rate).
    #[test]
    fn the_gate_is_open_inside_both_bounds_only() {
        let (r, p) = (STEADY_ROLL_RATE, STEADY_PITCH_RATE);
        for s in [1.0, -1.0] {
            assert!(steady_turn(0.0, 0.0));
            assert!(steady_turn(s * 0.999 * r, s * 0.999 * p));
            assert!(steady_turn(s * 0.999 * r, -s * 0.999 * p));
            assert!(!steady_turn(s * r, 0.0));
            assert!(!steady_turn(0.0, s * p));
            assert!(!steady_turn(s * 1.001 * r, 0.0));
            assert!(!steady_turn(0.0, s * 1.001 * p));
        }
        assert!(!steady_turn(f64::NAN, 0.0));
        assert!(!steady_turn(0.0, f64::NAN));
        assert!(!steady_turn(f64::INFINITY, 0.0));
    }

    /// Roll rate of the lean ramps below: a quarter inside and a quarter
    /// outside the gate's bound, rad/s.
    const INSIDE: f64 = 0.75 * STEADY_ROLL_RATE;
    const OUTSIDE: f64 = 1.25 * STEADY_ROLL_RATE;

    /// A balanced lean ramp `phi = w t` (level, constant speed, no lead):
    /// the roll rate is `w` throughout.
    fn ramp(t: f64, w: f64) -> (Attitude, AttitudeRates, f64, Ned) {
        balanced(w * t, w)
    }

    fn ramp_inside(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
        ramp(t, INSIDE)
    }

    fn ramp_outside(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
        ramp(t, OUTSIDE)
    }

    /// The shares learnt over a ramp from upright to 0.5 rad at roll rate
    /// `w` (motion `m`), the pitch gyros reading 0.04 of the yaw rate.
    fn shares_after_ramp(m: Motion, w: f64) -> [f64; 2] {
        let mut f = BlendedRoll::new(BlendConfig {
            ratio_share_std: 0.03,
            ..BlendConfig::default()
        });
        let dt = 0.01;
        let n = (0.5 / w / dt) as usize;
        for k in 0..n {
            let (mut s, _) = sample(m, k as f64 * dt, dt, [0.0; 5]);
            pitch_reads_yaw(&mut s, 0.04);
            f.update(&s);
        }
        f.ratio_shares()
    }

    /// Through the blend: a lean ramp's roll rate just outside the gate
    /// leaves the shares exactly at their prior 0 (their rows are 0, and
    /// nothing else couples to them: the filter's gain on them is exactly
    /// 0); just inside, with the same share in the gyros, they move toward
    /// it. Both ramps run the ratio's branch alike; only the gate differs.
    #[test]
    fn the_shares_learn_inside_the_gate_and_not_outside() {
        assert_eq!(shares_after_ramp(ramp_outside, OUTSIDE), [0.0, 0.0]);
        let [a, c] = shares_after_ramp(ramp_inside, INSIDE);
        // Toward the gyros' share (measured: a_hat 2.1e-3, c_hat -2.2e-4
        // after the 13 s ramp): the gate let rows through, not convergence.
        assert!(a > 1e-3 && c.abs() < a, "{a} {c}");
    }

    #[test]
    fn blend_learns_the_pitch_gyros_share_of_the_yaw_rate() {
        // Off, the ratio is off by a cos^2(phi) (2.3 degrees upright for
        // a = 0.04), which the filter blends into its roll (0.7 degrees
        // RMSE) and its yaw bias. On, the model is exact and noise-free,
        // but in a turn a yaw-bias error moves the balance by the same even
        // offset `v db_z/g` as the share moves the ratio, and the yaw bias
        // walks (2e-4 rad/s/sqrt(s)) while the gate holds the shares, so
        // only the straights' pseudo-measurements separate the two: after
        // 600 s the yaw bias still holds a third of the share (measured:
        // a_hat 0.025, c_hat -0.009, RMSE 0.22 vs 0.69 deg). The bounds,
        // half of a and half the error off, test that the share is learnt
        // with its sign and most of the roll error goes, not convergence.
        let a = 0.04;
        let (off, z) = ride(a, 0.0);
        assert_eq!(z, [0.0, 0.0]);
        let (on, [ah, ch]) = ride(a, 0.03);
        assert!((ah - a).abs() < 0.5 * a, "a {ah}");
        assert!(ch.abs() < 0.5 * a, "c {ch}");
        assert!(on < 0.5 * off, "rmse {on} vs {off} off");
        // A square set stays square.
        let (_, [a0, c0]) = ride(0.0, 0.03);
        assert!(a0.abs() < 1e-3 && c0.abs() < 1e-3, "{a0} {c0}");
    }
}
