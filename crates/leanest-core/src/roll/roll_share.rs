//! The roll gyro's share `s_x` of the pitch rate, learnt by the blend
//! ([`super::blend`], state 8).
//!
//! **Where it comes from.** The roll gyro reads `(e_x + d) . w`, its axis
//! tilted by a small `d = (0, s_x, m_x)` (a phone holder that is not
//! square: 1-3 degrees), so to first order
//!
//! ```text
//! wx_m = wx + s_x wy + m_x wz.
//! ```
//!
//! In a balanced turn on the level (`R = Rz Rx Ry`, `theta = 0`) the body
//! rates are `wy = sin(phi) psi_dot`, `wz = cos(phi) psi_dot` with
//! `tan(phi) = v psi_dot/g`, so
//!
//! ```text
//! wy = g sin(phi) tan(phi)/v >= 0,
//! ```
//!
//! the same sign in a left and a right turn: the roll gyro reads `s_x wy`
//! of extra roll rate through every turn, and its integral (the roll) drifts
//! by `s_x g sin(phi) tan(phi) T/v` over a turn of `T` seconds (1.35 degrees
//! for `s_x` = 0.03 over 2 s at 35 degrees and 10 m/s), always to the same
//! side. The roll-gyro bias `b_x` cannot hold it: the straights' zero-rate
//! pseudo-measurements pin `b_x` where `wy = 0`. The lead's error follows
//! the roll rate and the lean gain's is odd in the lean; this one is even
//! and grows with the time spent leant, which is what makes it observable
//! against the speed and ratio measurements. Measured on tune (issue 20,
//! `blend_swap --families motorcycle-slalom`, variant `x-wy`: the roll gyro
//! less its true share of the pitch rate): slalom phones 1002 0.95 -> 0.52,
//! 1011 2.87 -> 1.57, 1016 0.56 -> 0.41 deg RMSE.
//!
//! **The yaw share `m_x` is not learnt.** Its rate alternates with the turn
//! direction, and in a slalom (`phi = A sin(w t)`, `wz ~ (g/v) phi`) its
//! integral `m_x (g/v) int(phi) = -m_x (g/v) phi_dot/w^2` has the shape of
//! the lead's error `-tau A phi_dot` in the speed measurement: the two are
//! the same state there. (Learning the elevation offset, whose rate term is
//! such a share, costs the slalom on tune: leanest-pipeline
//! `EstimatorOptions::grade_offset_std`.) A gyro filter delay `d` reads
//! as `m_x = d w^2 v/g` in a slalom's regression, but puts no disagreement
//! between the measurements at all (every gyro is late alike), so no state
//! can learn it.
//!
//! **Model.** `phi_dot = cos(theta) (wx_m - b_x - s_x wy_m) + sin(theta)
//! (wz - b_z)`, with `wy_m` the pitch gyro less its zero (its own tilt's
//! term `s_x m_y wx` is second order), so the process row has `k_8 =
//! cos(theta) wy_m`; every use of the roll rate (the speed measurement's
//! lead term, the ratio's gate, the straights' `wx = b_x + s_x wy` and the
//! output's delay advance) takes the share off. `s_x` is a mount's: a
//! constant, no walk.

/// Bound on a learnt share `|s_x|`: 0.1 is a 5.7 degree tilt, about twice
/// the worst phone holder's, so only a runaway estimate is clipped (the
/// same bound as [`super::ratio_share::SHARE_MAX`]).
pub const ROLL_SHARE_MAX: f64 = 0.1;

/// Whether the roll gyro's share of the pitch rate is learnt (a positive,
/// finite prior); else it is inert, exactly 0.
pub(super) fn learns_roll_share(c: &super::BlendConfig) -> bool {
    c.roll_share_std.is_finite() && c.roll_share_std > 0.0
}

/// The pitch rate `wy_m` the share multiplies (the pitch gyro less its
/// zero), or exactly 0 when the share is not learnt, so that every
/// `s_x wy_m` term vanishes and the filter runs as the eight-state one.
pub(super) fn share_pitch_rate(c: &super::BlendConfig, gyro_y: Option<f64>, zero_y: f64) -> f64 {
    if learns_roll_share(c) {
        gyro_y.map_or(0.0, |w| w - zero_y)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::super::synth::{self, rmse_second_half};
    use super::super::{BlendConfig, BlendedRoll};
    use crate::kinematics::{Attitude, AttitudeRates, Ned};

    /// Lean amplitude (40 degrees) and period (8 s) of the weave, and the
    /// straight (upright) running between weaves, s.
    const AMP: f64 = 0.698_131_700_797_731_8;
    const PERIOD: f64 = 8.0;
    const STRAIGHT: f64 = 10.0;
    /// Weave periods per run.
    const WEAVES: f64 = 3.0;

    /// A weave of `WEAVES` periods, `phi = AMP sin(2 pi t/PERIOD)`, then
    /// `STRAIGHT` s upright, repeated; balanced at every instant (`tan(phi)
    /// = v psi_dot/g`, level, constant speed, no lead), so the speed
    /// measurement is exact and only the roll gyro is wrong.
    fn weave(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
        synth::weave(t, AMP, PERIOD, WEAVES, STRAIGHT)
    }

    /// Roll RMSE over the last half and the learnt share, the roll gyro
    /// reading `s` of the pitch rate.
    fn ride(s: f64, std: f64) -> (f64, f64) {
        let mut f = BlendedRoll::new(BlendConfig {
            roll_share_std: std,
            ..BlendConfig::default()
        });
        let rmse = rmse_second_half(&mut f, weave, 0.01, 60_000, |smp| {
            let wy = smp.gyro_y.unwrap();
            smp.gyro_x += s * wy;
        });
        (rmse, f.roll_share())
    }

    /// Off, the share's drift `s wy` (`wy = g sin(phi) tan(phi)/v`: mean
    /// 0.129 rad/s of pitch rate over the weave at 40 degrees and 20 m/s,
    /// 0.091 with the straights; 0.0045 rad/s of roll rate for s = 0.05)
    /// is left to the filter's roll and its bias; on, the model is
    /// exact and noise-free, so the share is learnt and the error goes.
    /// (Measured: RMSE 0.30 deg off, 0.11 on, s_x 0.041.)
    /// The bounds (a third of s, half the RMSE) test that it is learnt with
    /// its sign and most of the error goes, not the speed of convergence.
    #[test]
    fn blend_learns_the_roll_gyros_share_of_the_pitch_rate() {
        let s = 0.05;
        let (off, z) = ride(s, 0.0);
        assert_eq!(z, 0.0);
        let (on, sh) = ride(s, 0.03);
        assert!((sh - s).abs() < s / 3.0, "s_x {sh}");
        assert!(on < 0.5 * off, "rmse {on} vs {off} off");
        // A square gyro stays near square: the blend's own model errors
        // here (the learnt lead's transient, the ratio's pitch indicator
        // through the weave) move it by a tenth of the share at most
        // (measured -2.2e-3).
        let (_, s0) = ride(0.0, 0.03);
        assert!(s0.abs() < s / 10.0, "{s0}");
    }

    // Not learnt, the filter is the eight-state one (the share's terms are
    // products with exact zeros): `blend_states`'
    // `eight_states_are_the_nine_with_the_share_off` runs both side by side.
}
