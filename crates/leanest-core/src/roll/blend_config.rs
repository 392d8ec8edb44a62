//! Tuning of the blended estimator ([`super::blend`]): the configuration
//! and its defaults, with the bench runs that chose them.

use super::calibration::{GyroZero, TrackerConfig};
pub use super::gyro_delay::lowpass_delay;
use super::gyro_lf::DEFAULT_EPS;
use super::lead::LeanLeadMode;
use super::speed_lf::DEFAULT_MAX_SENSITIVITY;
use super::warping::WarpingFunction;

/// Bound on the lean gain `|kappa|`: twice the largest tyre term
/// `ct/(h - ct)` of a sport rear (0.095 m crown on a 0.5 m CoG), so only a
/// runaway estimate is ever clipped.
pub const LEAN_GAIN_MAX: f64 = 0.5;

/// Tuning of [`BlendedRoll`](super::BlendedRoll) (densities per square-root second).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendConfig {
    /// Calibrated zero rates.
    pub zero: GyroZero,
    /// Speed-method warping.
    pub warping: WarpingFunction,
    /// Straight-running detector and zero tracker for the other gyros.
    pub tracker: TrackerConfig,
    /// Roll-rate noise density `sqrt(q_r)`, rad/s/sqrt(Hz).
    pub roll_rate_noise: f64,
    /// Bias random-walk density `sqrt(q_b)`, rad/s/sqrt(s).
    pub bias_walk: f64,
    /// Speed measurement density `sigma_m` (unit of `v*wz/g` times sqrt(s)).
    pub speed_noise: f64,
    /// Relative model error of the speed method `rel` (times sqrt(s)).
    pub speed_relative: f64,
    /// Largest usable `|dphi/dm|`.
    pub max_sensitivity: f64,
    /// Gyro-ratio rate-error density `sigma_g`, rad/s*sqrt(s).
    pub gyro_noise: f64,
    /// Regularising yaw rate `eps`, rad/s.
    pub eps: f64,
    /// Weight `tau_p` of the pitch-rate indicator, s.
    pub pitch_weight: f64,
    /// Straight-running pseudo-measurement density, rad/s*sqrt(s).
    pub straight_noise: f64,
    /// Initial roll sigma, rad, and bias sigma, rad/s.
    pub initial_std: [f64; 2],
    /// Innovation gate of the gyro-ratio measurement, sigmas.
    pub gate: f64,
    /// Time by which the lean leads the steady-turn balance, s. Riders do
    /// lead (countersteering tips the machine before the path bends), but by
    /// an amount that depends on rider and machine, so the default learns it
    /// (prior 0 +- `lean_lead_std`, bounded by [`super::LeadConfig::max`]; the
    /// config's other fields belong to the speed method's estimator).
    /// `Fixed(t)` holds it at `t`.
    pub lean_lead: LeanLeadMode,
    /// Prior sigma of a learnt lead, s.
    pub lean_lead_std: f64,
    /// Random-walk density `sqrt(q_tau)` of a learnt lead, s/sqrt(s).
    pub lean_lead_walk: f64,
    /// Typical body pitch (braking dive, slope), rad.
    pub pitch_std: f64,
    /// Prior sigma of the lean gain `kappa` (machine lean over the balance,
    /// `phi = phi_s + kappa*sin(phi_s)`; module docs). 0: not learnt, the
    /// warping is taken as the machine's.
    pub lean_gain_std: f64,
    /// Random-walk density `sqrt(q_kappa)` of the lean gain, 1/sqrt(s).
    pub lean_gain_walk: f64,
    /// Group delay `d` of the gyros' own low-pass (the IMU's digital filter,
    /// from its datasheet; see [`lowpass_delay`]), s. Every gyro is late by
    /// it, so the filter runs in the gyros' time frame (its roll is the
    /// roll `d` ago, the learnt lead stays the rider's) and the output is
    /// advanced by `max(d - dt/2, 0)*(wx - b_x - s_x wy)`, the first-order
    /// Taylor step less the half sample the newest-sample integration
    /// already leads by (`dt` the running step, `<dt^2>/<dt>`; a delay
    /// under half a sample does nothing; [`super::gyro_delay`], which
    /// derives it and why the ride does not tell `d`). 0: no compensation.
    pub gyro_delay: f64,
    /// Time constant `T` of the elevation filter's accelerometer low-pass
    /// ([`super::grade`]), s; 0: the pitch term `sin(theta) wz` of the roll
    /// kinematics is left out (the filter before issue 20's mountain fix).
    pub grade_time: f64,
    /// Whether the elevation filter takes its HF part from the gyros
    /// (`cos(phi) cos(theta) wy - sin(phi) wz`) or is a plain low-pass.
    pub grade_gyro: bool,
    /// Prior sigma of the elevation offset `b_e` (sixth state): the
    /// accelerometer's x offset over g plus its misalignment in pitch
    /// against the gyros. 0: not learnt.
    pub grade_offset_std: f64,
    /// Random-walk density of `b_e`, 1/sqrt(s).
    pub grade_offset_walk: f64,
    /// The accelerometer's x offset as an elevation, where `b_e` starts
    /// (and stays, with `grade_offset_std` 0). On a level window the
    /// specific force along x is `f_x = dv/dt + b`, so `b/g = (mean f_x -
    /// dv/dt)/g` there; `leanest-pipeline` measures it on the opening
    /// straight or the standstills ([`super::grade`], "Offset"). Used only
    /// with `grade_time > 0`; 0: the accelerometer is taken as exact.
    pub grade_offset: f64,
    /// The share `w` of the level window's offset taken as the
    /// accelerometer's tilt towards z rather than its bias, 0 to 1
    /// ([`super::grade`], "The tilt share"): the offset is then
    /// `grade_offset (1 - w (1 + f_z/g))`, larger in a turn by `w (1/cos(phi) - 1)`.
    /// 0: a constant offset.
    pub grade_tilt_share: f64,
    /// Roll rate `w_0` (rad/s) at which the elevation filter's gyro HF is
    /// halved ([`super::grade`], "The gate"): the gyros' misalignment reads
    /// the roll rate as a pitch rate. 0: no gate.
    pub grade_rate_scale: f64,
    /// Prior sigma of the gyro ratio's cross-axis shares `a`, `c` (states
    /// 6 and 7, [`super::ratio_share`]), around 0 and bounded by
    /// [`super::ratio_share::SHARE_MAX`]. 0: not learnt, the gyros are
    /// taken as square.
    pub ratio_share_std: f64,
    /// Prior sigma of the roll gyro's share `s_x` of the pitch rate (state
    /// 8, [`super::roll_share`]), around 0 and bounded by
    /// [`super::roll_share::ROLL_SHARE_MAX`]. 0: not learnt, the roll gyro
    /// is taken as square to the pitch axis.
    pub roll_share_std: f64,
}

/// Prior sigma of the gyro ratio's cross-axis shares when they are learnt
/// ([`BlendConfig::ratio_share_std`]; assumed from the sensor population,
/// not tuned). The least-squares pair `(wy, wz)`
/// averages four gyros, so its share has about 0.7 of one axis's tilt
/// sigma: 0.03 is a 2.5 degree tilt, the middle of the phone holders'
/// 1-3 degrees (sim population) and ten times an automotive unit's.
pub const RATIO_SHARE_STD: f64 = 0.03;

impl Default for BlendConfig {
    fn default() -> Self {
        BlendConfig {
            zero: GyroZero::default(),
            warping: WarpingFunction::Ideal,
            tracker: TrackerConfig::default(),
            // The noise densities and gates below (to `pitch_std`) were
            // chosen on the home scenarios before the tune/test split; not
            // yet re-checked on tune (`bench imu --split tune`).
            roll_rate_noise: 0.02,
            bias_walk: 2e-4,
            speed_noise: 0.02,
            speed_relative: 0.03,
            max_sensitivity: DEFAULT_MAX_SENSITIVITY,
            gyro_noise: 0.02,
            eps: DEFAULT_EPS,
            pitch_weight: 1.0,
            straight_noise: 0.02,
            initial_std: [0.3, 0.03],
            gate: 5.0,
            lean_lead: LeanLeadMode::default(),
            lean_lead_std: 0.1,
            // 0.05 s of drift over the speed method's 300 s memory.
            lean_lead_walk: 0.003,
            pitch_std: 0.06,
            // The spread of ct/(h - ct) over machines, 0.02 (road bicycle)
            // to 0.25 (sport rear), less a hang-off: assumed, not tuned.
            lean_gain_std: 0.15,
            // A tyre does not change during a ride and a rider's style
            // slowly: 0.009 of drift over 300 s (assumed).
            // Tuned: cargo run --release -p leanest-eval --example
            // blend_population -- --seeds 12 (2026-12-24): 0.002 and 0.0005
            // give the same tune-half medians and worsts to 0.02 deg
            // (track 0.43 / 1.21-1.23, country 0.55 / 1.43 deg RMSE).
            lean_gain_walk: 0.0005,
            // Tuned: no population-typical delay wins (cargo run --release
            // -p leanest-eval --example blend_population -- --seeds 20
            // --blend-only --gyro-delay D, 2026-12-25, tune seeds
            // 1000-1019, every motorcycle family, with the plain advance
            // `d*y`): targets met at D = 0 / 5 / 10 / 15 ms: 10 / 10 / 9 / 8
            // of 12 (slalom p95 RMSE 0.95 / 1.00 / 1.08 / 1.19: its p95 is
            // a phone's, whose 5.6 ms the integration's half sample
            // cancels; track 1.16 / 1.16 / 1.18 / 1.21 and circles 1.12
            // miss at every D). With the half sample now off, a setting D
            // here is the sweep's D - dt/2 (D - 5 ms at its 100 Hz), so 0
            // stays: the datasheet value is the user's.
            gyro_delay: 0.0,
            // Off in the core's default, which has no measured offset
            // (`grade_offset` 0 takes the accelerometer as exact, which the
            // first run below shows is wrong on a phone); `estimate imu`
            // turns it on at 10 s with the offset from the level window
            // (leanest-pipeline `DEFAULT_GRADE_TIME`, chosen there on tune).
            // History: measured on tune (issue 20, `cargo run
            // --release -p leanest-eval --example blend_population --
            // --seeds 20 --per-draw`, 2026-12-24), the pitch term takes the
            // mountain family's p95 RMSE / peak from 1.63 / 6.4 to
            // 0.96 / 3.7 deg (grade_time 10, gyro HF), but the phone
            // accelerometers' x offset (up to 1.15 m/s^2 seen, bias plus
            // misalignment) reads as a grade and costs the flat families
            // more (country p95 1.00 -> 1.76 deg, circles 1.43 -> 1.66, city
            // 0.41 -> 0.52); learning the offset (grade_offset_std 0.05)
            // fixes country (0.89) but in a slalom the offset's roll error
            // (integral of wz) looks like the lean lead's, and slalom goes
            // from 0.88 to 2.22 deg. docs/methods.md section 1.11.
            // With the offset measured on the level opening straight
            // (`grade_offset`, leanest-pipeline; `cargo run --release -p
            // leanest-eval --example blend_population -- --seeds 10
            // --grade-time 10 --blend-speed-only`, 2026-12-24, tune seeds
            // 1000-1009) p95 RMSE / peak, default -> pitch term: track
            // 1.23 / 4.4 -> 1.11 / 3.7, country 0.71 / 3.4 -> 0.64 / 2.5,
            // circles 1.32 / 3.4 -> 1.12 / 3.7, slalom 0.88 / 3.2 ->
            // 1.13 / 3.3, city 0.41 / 2.6 -> 0.48 / 3.3, mountain
            // 1.10 / 6.6 -> 0.92 / 3.4; the slalom's phone draws get worse
            // (0.45 -> 0.87 on 1003: the holder tilt's share of the offset
            // changes with lean, and the gyro HF integrates the gyros'
            // misalignment over T), so it stays off.
            // Measured since (grade docs, "The roll rate in the pitch
            // gyro"): the slalom's loss is the phone holder's tilt of the
            // pitch and yaw gyros towards x, which reads the roll rate as a
            // pitch rate (seed 1003: -0.041 and 0.12 of wx); the gate
            // `grade_rate_scale` 0.8 takes slalom back to 0.93 / 3.3 and
            // keeps mountain at 0.86 / 3.5, but city's p95 peak goes
            // 2.6 -> 3.2 and slalom's RMSE 0.88 -> 0.93, and track (1.22)
            // misses 1.0 either way; on the rule "the default meets more of
            // issue 20's targets on tune" the gated term wins (pipeline).
            grade_time: 0.0,
            // Tuned: the same runs, grade_time 1 / 2 / 5 low-pass only and
            // 2 / 5 / 10 / 20 / 40 with the gyro HF on mountain; 10 with the
            // gyro has the best median (0.45 deg) and p95 (0.96 / 3.7).
            grade_gyro: true,
            grade_offset_std: 0.0,
            // 0 and 1e-4 gave the same tune figures to 0.01 deg (assumed).
            grade_offset_walk: 1e-4,
            grade_offset: 0.0,
            // Tuned: cargo run --release -p leanest-eval --example
            // blend_population -- --seeds 10 --grade-time 10
            // --blend-speed-only --tilt-share 1 (2026-12-24, tune seeds
            // 1000-1009; 0.5 on track, country, circles, slalom), against
            // share 0 above: every family's p95 within 0.02 deg / 0.1 deg
            // (slalom 1.14 / 3.3 with share 1, 1.13 / 3.3 with 0; mountain
            // 0.91 / 3.4, 0.92 / 3.4), so the tilt is not what the slalom
            // loses, and the simpler constant offset stays.
            grade_tilt_share: 0.0,
            // Tuned: cargo run --release -p leanest-eval --example
            // blend_population -- --seeds 10 --grade-time 10
            // --blend-speed-only --rate-scale W (2026-12-24, tune seeds
            // 1000-1009, machine loaded), p95 RMSE / peak, deg, for W = 0
            // (no gate) / 0.2 / 0.5 / 0.8: slalom 1.13 / 0.87 / 0.89 / 0.93
            // (peaks 3.3), mountain 0.92 / 0.81 / 0.84 / 0.86 (3.4-3.5),
            // track 1.11 / 1.52 / 1.33 / 1.22 (peaks 3.7 / 5.2 / 4.6 / 4.2;
            // a track's quick dive under braking comes with lean, so the
            // gate costs it the HF it needs). 0.8: track no worse than the
            // term off (1.23 / 4.4), slalom and mountain fixed. At 0.8,
            // country 0.64 / 2.6, circles 1.12 / 3.4, city 0.44 / 3.2.
            // Inert while grade_time is 0 (on in `estimate imu`).
            grade_rate_scale: 0.8,
            // Off in the core's default: in a turn the shares are as even in
            // the lean as a yaw-bias error's offset in the balance, and only
            // straights tell them apart (ratio_share tests), which a stream
            // of steady turns need not have. `estimate imu` decides
            // (leanest-pipeline `EstimatorOptions::ratio_share_std`).
            ratio_share_std: 0.0,
            // Off in the core's default, as the ratio's shares: `estimate
            // imu` decides (leanest-pipeline `EstimatorOptions::roll_share_std`).
            roll_share_std: 0.0,
        }
    }
}
