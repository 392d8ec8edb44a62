//! [`BlendedRoll`]: the blend's filter sized to the states in use. With
//! the roll gyro's share off (`BlendConfig::roll_share_std` 0, the
//! default) its state `s_x` is inert (exactly 0, uncorrelated, every term
//! it enters a product with 0), so the filter carries the first eight
//! states only (`Kalman<8>`: 64 covariance entries per update, not 81);
//! learnt, all nine.
//!
//! The eight-state filter is the nine-state one with share 0 exactly (the
//! test below compares with `==`, which does not tell -0 from +0):
//! each sum the ninth state enters gains a term `0*p` or `p*0` (`p` finite),
//! and `x + 0 = x` exactly in IEEE arithmetic (test below).

use super::{share_state, Blend, BlendConfig};
use crate::roll::kalman::VAR_FLOOR;
use crate::roll::roll_share::learns_roll_share;
use crate::roll::sample::{ImuSample, RollEstimate, RollEstimator};

/// The blended Kalman estimator (module docs of [`super`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendedRoll(States);

/// The filter with eight states (the share off) or nine.
#[derive(Debug, Clone, Copy, PartialEq)]
enum States {
    Eight(Blend<8>),
    Nine(Blend<9>),
}

/// `$e` with `$b` the filter, whichever its size.
macro_rules! each {
    ($s:expr, $b:ident => $e:expr) => {
        match &$s.0 {
            States::Eight($b) => $e,
            States::Nine($b) => $e,
        }
    };
}

/// `p` as the nine-state covariance (module docs; [`BlendedRoll::covariance`]).
fn padded<const N: usize>(p: &[[f64; N]; N]) -> [[f64; 9]; 9] {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| match (p.get(i), i == j) {
            (Some(row), _) if j < N => row[j],
            (_, true) => VAR_FLOOR,
            _ => 0.0,
        })
    })
}

impl BlendedRoll {
    /// A filter with the given tuning, roll 0 and biases 0 to start: eight
    /// states unless the roll gyro's share is learnt.
    pub fn new(cfg: BlendConfig) -> Self {
        if learns_roll_share(&cfg) {
            BlendedRoll(States::Nine(Blend::new(cfg)))
        } else {
            BlendedRoll(States::Eight(Blend::new(cfg)))
        }
    }

    /// The nine-state filter whatever the share (for the test that the
    /// eight-state one is it with the share off).
    #[cfg(test)]
    fn nine_states(cfg: BlendConfig) -> Self {
        BlendedRoll(States::Nine(Blend::new(cfg)))
    }

    /// States carried (8 or 9).
    #[cfg(test)]
    fn states(&self) -> usize {
        each!(self, b => b.kf.x.len())
    }

    /// Largest lean at which the speed method is used: past it (a fat tyre
    /// past the peak of `v*wz/g`) the measurement is on the wrong branch,
    /// which `m` alone cannot tell, so the filter's own roll decides.
    pub fn speed_lean_limit(&self) -> f64 {
        each!(self, b => b.lean_limit)
    }

    /// State `[phi, b_x, b_z, tau, kappa, b_e, a, c, s_x]` (biases relative to
    /// the calibrated zero).
    pub fn state(&self) -> [f64; 9] {
        each!(self, b => core::array::from_fn(|i| b.kf.x.get(i).copied().unwrap_or(0.0)))
    }

    /// Covariance of the state. A state not carried (the share, off)
    /// reads as the nine-state filter's inert one: variance at the floor
    /// 1e-12 (`kalman::VAR_FLOOR`, where the nine-state filter sits from
    /// its first applied correction on; before one, 0 there), uncorrelated.
    pub fn covariance(&self) -> [[f64; 9]; 9] {
        each!(self, b => padded(&b.kf.p))
    }

    /// The roll gyro's share `s_x` of the pitch rate in use
    /// ([`crate::roll::roll_share`]; 0 when not learnt).
    pub fn roll_share(&self) -> f64 {
        each!(self, b => share_state(&b.kf.x))
    }

    /// The gyro ratio's cross-axis shares `[a, c]` in use
    /// ([`super::ratio_share`]; 0 when not learnt).
    pub fn ratio_shares(&self) -> [f64; 2] {
        each!(self, b => [b.kf.x[6], b.kf.x[7]])
    }

    /// The lean gain `kappa` in use (module docs; 0 when not learnt).
    pub fn lean_gain(&self) -> f64 {
        each!(self, b => b.kf.x[4])
    }

    /// The elevation filter's `sin(gamma)` (0 with the pitch term off).
    pub fn grade_sin(&self) -> f64 {
        each!(self, b => b.grade.sin_elevation())
    }

    /// The lean lead in use, s (learnt or fixed).
    pub fn lean_lead(&self) -> f64 {
        each!(self, b => b.kf.x[3])
    }
}

impl RollEstimator for BlendedRoll {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        match &mut self.0 {
            States::Eight(b) => b.update(s),
            States::Nine(b) => b.update(s),
        }
    }
    fn name(&self) -> &'static str {
        "blend"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{Attitude, AttitudeRates, Ned};
    use crate::roll::synth::{sample, V};
    use crate::G;

    /// A weave (`phi = 0.6 sin(0.5 t)` for 40 s, balanced, pitching by
    /// `0.04 sin(0.3 t)`) then 20 s upright, repeated: speed and ratio
    /// measurements, roll transients and straights.
    fn weave(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
        let t = t % 60.0;
        let on = if t < 40.0 { 1.0 } else { 0.0 };
        let (phi, rate) = (on * 0.6 * (0.5 * t).sin(), on * 0.3 * (0.5 * t).cos());
        let r = G * phi.tan() / V;
        (
            Attitude {
                yaw: 0.0,
                roll: phi,
                pitch: 0.04 * (0.3 * t).sin(),
            },
            AttitudeRates {
                yaw: r,
                roll: rate,
                pitch: 0.012 * (0.3 * t).cos(),
            },
            V,
            Ned {
                n: 0.0,
                e: V * r,
                d: 0.0,
            },
        )
    }

    /// With the share off, the eight-state filter and the nine-state one
    /// give the same outputs, state and covariance at every sample, to
    /// tolerance 0: the nine-state sums differ only by exact zeros (module
    /// docs), and the order of the other terms is the same. Checked with
    /// the default tuning and with every optional state but the share on
    /// (pitch term, elevation offset, ratio shares), on a noisy ride with
    /// gyro biases.
    #[test]
    fn eight_states_are_the_nine_with_the_share_off() {
        let all_on = BlendConfig {
            grade_time: 2.0,
            grade_offset_std: 0.01,
            ratio_share_std: crate::roll::blend::RATIO_SHARE_STD,
            ..BlendConfig::default()
        };
        for cfg in [BlendConfig::default(), all_on] {
            let (mut a, mut b) = (BlendedRoll::new(cfg), BlendedRoll::nine_states(cfg));
            assert_eq!((a.states(), b.states()), (8, 9));
            let mut noise = 0x2545_f491_4f6c_dd1du64;
            let (mut speed, mut gyro) = (0, 0);
            for k in 0..12_000 {
                let (mut s, _) = sample(
                    weave,
                    k as f64 * 0.01,
                    0.01,
                    [0.01, -0.005, 0.008, 0.003, -0.004],
                );
                noise ^= noise << 13;
                noise ^= noise >> 7;
                noise ^= noise << 17;
                let n = (noise as f64 / u64::MAX as f64 - 0.5) * 0.02;
                s.gyro_x += n;
                s.gyro_z = s.gyro_z.map(|w| w - 0.7 * n);
                s.gyro_y = s.gyro_y.map(|w| w + 0.4 * n);
                s.speed = s.speed.map(|v| v + 5.0 * n);
                let (ea, eb) = (a.update(&s), b.update(&s));
                assert_eq!(ea, eb, "sample {k}");
                assert_eq!(a.state(), b.state(), "sample {k}");
                assert_eq!(a.covariance(), b.covariance(), "sample {k}");
                assert_eq!(
                    (
                        a.lean_lead(),
                        a.lean_gain(),
                        a.ratio_shares(),
                        a.grade_sin()
                    ),
                    (
                        b.lean_lead(),
                        b.lean_gain(),
                        b.ratio_shares(),
                        b.grade_sin()
                    )
                );
                speed += usize::from(ea.roll_lf_speed.is_some());
                gyro += usize::from(ea.roll_lf_gyro.is_some());
            }
            // Not a vacuous ride: both measurements were used on most samples.
            assert!(speed > 6000 && gyro > 3000, "{speed} {gyro}");
            assert_eq!(a.roll_share(), 0.0);
        }
    }

    /// Learnt, the share makes it nine states.
    #[test]
    fn the_learnt_share_carries_nine_states() {
        let cfg = BlendConfig {
            roll_share_std: 0.03,
            ..BlendConfig::default()
        };
        assert_eq!(BlendedRoll::new(cfg).states(), 9);
        assert_eq!(BlendedRoll::new(BlendConfig::default()).states(), 8);
    }
}
