//! Test-only synthetic rides from exact kinematics.

use super::sample::ImuSample;
use crate::kinematics::{body_rates, to_45, world_to_body, Attitude, AttitudeRates, Body, Ned};
use crate::math::{cos, sin, tan};
use crate::G;

/// Attitude, attitude rates, speed and world acceleration at time `t`.
pub type Motion = fn(f64) -> (Attitude, AttitudeRates, f64, Ned);

/// Additive gyro biases `[x, y, z, y45, z45]`.
pub type Biases = [f64; 5];

/// Sample at `t` with step `dt`.
pub fn sample(m: Motion, t: f64, dt: f64, b: Biases) -> (ImuSample, Attitude) {
    let (att, rates, v, acc) = m(t);
    let w = body_rates(att, rates);
    let (y45, z45) = to_45(w.y, w.z);
    let f = world_to_body(
        att,
        Ned {
            n: acc.n,
            e: acc.e,
            d: acc.d - G,
        },
    );
    (
        ImuSample {
            dt,
            gyro_x: w.x + b[0],
            gyro_y: Some(w.y + b[1]),
            gyro_z: Some(w.z + b[2]),
            gyro_y45: Some(y45 + b[3]),
            gyro_z45: Some(z45 + b[4]),
            acc: Some(Body {
                x: f.x,
                y: f.y,
                z: f.z,
            }),
            speed: Some(v),
        },
        att,
    )
}

/// Speed of the steady turns, m/s.
pub const V: f64 = 20.0;
/// Lean of the steady turns, rad (40 degrees).
pub const PHI: f64 = 0.698_131_700_797_731_8;

/// Steady coordinated right turn: `tan(phi) = v*Omega/g`, level road.
pub fn steady_turn(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
    let om = G * tan(PHI) / V;
    let psi = om * t;
    (
        Attitude {
            yaw: psi,
            roll: PHI,
            pitch: 0.0,
        },
        AttitudeRates {
            yaw: om,
            roll: 0.0,
            pitch: 0.0,
        },
        V,
        Ned {
            n: -sin(psi) * V * om,
            e: cos(psi) * V * om,
            d: 0.0,
        },
    )
}

/// Steady left turn, the mirror image.
pub fn steady_left_turn(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
    let (a, r, v, acc) = steady_turn(t);
    (
        Attitude {
            yaw: -a.yaw,
            roll: -a.roll,
            pitch: 0.0,
        },
        AttitudeRates {
            yaw: -r.yaw,
            roll: 0.0,
            pitch: 0.0,
        },
        v,
        Ned {
            n: acc.n,
            e: -acc.e,
            d: 0.0,
        },
    )
}

/// Level, constant-speed (`V`) running balanced at the lean `phi` (no
/// lead: `tan(phi) = V psi_dot / g`, so the yaw rate is `g tan(phi) / V`),
/// with roll rate `roll_rate`.
pub fn balanced(phi: f64, roll_rate: f64) -> (Attitude, AttitudeRates, f64, Ned) {
    let r = G * phi.tan() / V;
    (
        Attitude {
            yaw: 0.0,
            roll: phi,
            pitch: 0.0,
        },
        AttitudeRates {
            yaw: r,
            roll: roll_rate,
            pitch: 0.0,
        },
        V,
        Ned {
            n: 0.0,
            e: V * r,
            d: 0.0,
        },
    )
}

/// At time `t`: `weaves` periods of the weave `phi = amp sin(2 pi t /
/// period)`, then `straight` s upright, repeated; [`balanced`] at every
/// instant, so a speed-based lean is exact.
pub fn weave(
    t: f64,
    amp: f64,
    period: f64,
    weaves: f64,
    straight: f64,
) -> (Attitude, AttitudeRates, f64, Ned) {
    let w = 2.0 * core::f64::consts::PI / period;
    let t = t % (weaves * period + straight);
    let on = if t < weaves * period { 1.0 } else { 0.0 };
    balanced(on * amp * (w * t).sin(), on * amp * w * (w * t).cos())
}

/// Roll RMSE of `e` over the second half of `n` samples of `m` `dt` apart,
/// each sample passed through `edit` (a sensor's error) first.
pub fn rmse_second_half<E: super::RollEstimator>(
    e: &mut E,
    m: Motion,
    dt: f64,
    n: usize,
    edit: impl Fn(&mut ImuSample),
) -> f64 {
    let (mut se, mut count) = (0.0, 0);
    for k in 0..n {
        let (mut s, att) = sample(m, k as f64 * dt, dt, [0.0; 5]);
        edit(&mut s);
        let est = e.update(&s);
        if k >= n / 2 {
            se += (est.roll - att.roll).powi(2);
            count += 1;
        }
    }
    (se / count.max(1) as f64).sqrt()
}

/// Straight, upright, constant speed.
pub fn straight(_t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
    (
        Attitude::default(),
        AttitudeRates::default(),
        V,
        Ned::default(),
    )
}

/// Standing still, tilted 20 degrees right and 10 nose up (on a stand).
pub fn static_tilt(_t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
    (
        Attitude {
            yaw: 0.3,
            roll: 0.349_065_850_398_865_9,
            pitch: 0.174_532_925_199_432_95,
        },
        AttitudeRates::default(),
        0.0,
        Ned::default(),
    )
}

/// Run `n` samples of `m` through an estimator; returns the max |error|
/// after `settle` seconds, and the last estimate.
pub fn run<E: super::RollEstimator>(
    e: &mut E,
    m: Motion,
    dt: f64,
    n: usize,
    settle: f64,
    b: Biases,
) -> (f64, super::RollEstimate) {
    let mut worst: f64 = 0.0;
    let mut last = super::RollEstimate::default();
    for k in 0..n {
        let t = k as f64 * dt;
        let (s, att) = sample(m, t, dt, b);
        last = e.update(&s);
        assert!(last.roll.is_finite());
        if t >= settle {
            worst = worst.max((last.roll - att.roll).abs());
        }
    }
    (worst, last)
}
