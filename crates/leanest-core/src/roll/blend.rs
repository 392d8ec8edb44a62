//! Blended estimator: a nine-state Kalman filter that fuses the roll-rate
//! gyro with both LF methods (the paper's open problem), run with eight
//! when the ninth (`s_x`) is not learnt (`blend_states.rs`).
//!
//! **State** `x = [phi, b_x, b_z, tau, kappa, b_e, a, c, s_x]`: roll, the residual
//! roll- and yaw-gyro biases left after calibration (rad, rad/s, rad/s), the
//! rider's lean lead (s), the machine's lean gain over the balance (see the
//! speed measurement), the accelerometer's elevation offset (below) and the
//! gyro ratio's cross-axis shares (the gyro measurement; constants, learnt
//! when [`BlendConfig::ratio_share_std`] > 0, else inert and 0) and the roll
//! gyro's share `s_x` of the pitch rate ([`super::roll_share`]: the roll
//! rate is `wx - b_x - s_x wy`; learnt when [`BlendConfig::roll_share_std`]
//! > 0, else inert and 0).
//!
//! **Process.** Exact kinematics (METHODS.md section 0, `R = Rz Rx Ry`:
//! `cos(theta) wx + sin(theta) wz` eliminates `psi_dot` from the body rates)
//!
//! ```text
//! phi_dot = cos(theta)*wx + sin(theta)*wz
//! ```
//!
//! By default ([`BlendConfig::grade_time`] 0) the pitch is taken as 0,
//! `phi_dot = wx - b_x`, and the neglected `sin(theta)*wz +
//! (cos(theta) - 1)*wx` (3.8 deg/s in a 0.67 rad/s hairpin on a 10 % grade)
//! is covered by the roll-rate noise density `q_r`. With `grade_time > 0`
//! the elevation of the body x axis `s = sin(gamma) = cos(phi)*sin(theta)`
//! comes from [`super::grade`] (accelerometer less wheel speed, HF from the
//! gyros), less a sixth state `b_e` (the accelerometer's offset as an
//! elevation, learnt when [`BlendConfig::grade_offset_std`] > 0):
//!
//! ```text
//! phi[k] = phi[k-1] + dt*(cos(theta)*(wx - b_x) + sin(theta)*(wz - b_z)),
//! sin(theta) = (s - b_e)/cos(phi),
//! b_x, b_z random walks (density q_b),
//! tau a random walk (density q_tau: a rider's lead changes over minutes),
//! kappa a random walk (density q_kappa: a machine's tyre and its rider's
//! body lean change over minutes, if at all), b_e a random walk (q_e)
//! F = I - dt e_0 k^T,  k = (0, cos(theta), sin(theta), 0, 0, (wz - b_z)/cos(phi))
//! Q = diag(q_r, q_b, q_b, q_tau, q_kappa, q_e)*dt
//! ```
//!
//! With the pitch off `k = e_1` and `b_e` is inert: the filter is the
//! five-state one to the bit. Why it is off: docs/methods.md section 1.11
//! (an accelerometer's x offset reads as a grade).
//!
//! **Measurements**, each a scalar update (written out for the structure of
//! `F` and `h` in `super::kalman`), with `R = R_c/dt` from a continuous noise density `R_c` so the filter does
//! not change with the sample rate. Its bandwidth against a measurement is
//! `sqrt(q_r/R_c)`: the defaults put it at 1 rad/s, Boniolo's 0.15 Hz.
//!
//! * Speed: `phi_s = W(atan(v*(wz - b_z)/g))`. With `m = v*wz/g` and the
//!   warping slope `S_m = |dphi/dm|`, a yaw-bias error `db_z` moves it by
//!   `S_m*(v/g)*db_z`, so `h = [1, 0, S_m*v/g, 0, 0]` (states `phi, b_x, b_z, tau, kappa`) and
//!   `R_c = (S_m*sigma_m)^2 + (rel*phi_s)^2`: the first term grows with lean
//!   through `S_m` (`1/cos(phi)` ideal, unbounded at the fat-tyre peak), the
//!   second covers warping, tyre and bank model error (proportional to lean).
//!   Skipped when saturated (`S_m > max_sensitivity`).
//!   Two physical corrections, each for a term the steady balance leaves
//!   out (docs/methods.md section 1.11):
//!   - *unknown pitch*: `wz = sin(theta)*phi_dot + cos(theta)*cos(phi)*psi_dot`,
//!     so a body pitch `theta` (braking dive, slope) during a fast roll makes
//!     `m` wrong by `v*sin(theta)*phi_dot/g` (6 degrees of lean at 50 m/s,
//!     70 deg/s, 3.5 degrees of dive: the corner entries of a track). With
//!     `theta ~ N(0, sigma_theta^2)` this adds `(S_m*v*sigma_theta*phi_dot/g)^2`
//!     to `R_c`: the filter coasts on the roll gyro through roll transients.
//!   - *lean lead*: the rider leans before the path bends (countersteer),
//!     so the path's balance describes the lean `tau` earlier while the yaw
//!     gyro reads the present one: `m = cos(phi)*tan(phi(t - tau))`, and to
//!     first order in `tau` (derivation in [`super::lead`])
//!     `phi_s ~ phi - tau*A*(wx - b_x)`, `A = S_m/sqrt(1 - m^2)`
//!     (`1/cos^2(phi)` for the ideal warping). The predicted measurement is
//!     that, and `h = [1, tau*A, S_m*v/g, -A*(wx - b_x), 0]` before the lean
//!     gain below: `tau` is a state,
//!     observable because the roll gyro knows `phi'` while the speed
//!     measurement sees `phi` late by `tau*A*phi'`. It is learnt
//!     ([`BlendConfig::lean_lead`] `Online`, the default; bounded to
//!     `[0, max]`) or held fixed (`Fixed`, 0: the plain balance). What it
//!     earns: the `blend-steady` rows of `leanest bench imu`.
//!   - *lean gain*: the balance gives the lean of the combined centre of
//!     mass over a thin disc; the machine leans further on a toroidal tyre
//!     (section 1.6, `dphi = asin(ct*sin(phi_b)/(h - ct)) ~ (ct/(h - ct))*sin(phi_b)`)
//!     and less when the rider hangs off (section 1.7). Both depend on the
//!     machine, its tyre and its rider, which neither the ideal warping nor
//!     a warping fitted on another machine knows, so the machine's lean is
//!     modelled as `phi = F(phi_s) = phi_s + kappa*sin(phi_s)` with one
//!     gain `kappa` per ride (`ct/(h - ct)` is 0.02 for a road bicycle,
//!     0.1-0.25 for a sport rear; hang-off makes it smaller). The corrected
//!     measurement `z = F(phi_s)` is linear in `kappa`, so its row is
//!     exact there: `h_kappa = -sin(phi_s)` with `nu = z - pred`, and the
//!     other entries (and the noise) scale by `F' = 1 + kappa*cos(phi_s)`.
//!     `kappa` is observable because the roll gyro integrates the lean from
//!     upright (where `F` is the identity) into every corner, and the gyro
//!     ratio reads the machine's lean directly; prior
//!     0 +- [`BlendConfig::lean_gain_std`], bounded to `+-LEAN_GAIN_MAX`.
//! * Gyro: `phi_g = atan(cos(theta)*wy/wz)` from the least-squares `(wy, wz)`
//!   (the steady state on a grade, `wy/wz = tan(phi)/cos(theta)`; `theta` 0
//!   with the pitch off),
//!   `h = [1, 0, dphi/dgyro_z, 0, 0]` with `d(wy, wz)/d(gyro_z) = A^-1 e_z` and
//!   `dphi/d(wy, wz) = (wz, -wy)/(wy^2 + wz^2)`. That Jacobian grows as
//!   `1/|w|` exactly where the linearisation fails (straight running):
//!   used there, it corrupted the yaw bias by 0.3 deg/s on every straight of
//!   the track. So the ratio is used only for `|wz| >= 2*eps`, and gated at
//!   `gate` sigmas of its innovation (a pitch transient the indicator below
//!   missed).
//!   `R_c = cos^2(phi)*(sigma_g^2 + tau_p*p^2)/(wz^2 + eps^2)`: the ratio's
//!   conditioning (unbounded as `wz -> 0`), inflated by the HF part `p` of
//!   the pitch-rate indicator `wy - tan(phi)*wz` (`= theta_dot` when
//!   `theta = 0`), so a braking dive switches the gyro method off for its
//!   duration while a slowly wrong roll (which the same indicator would also
//!   see, as a constant) does not.
//!   The ratio is formed of `(wy - a wz, wz - c wy)`: a tilted gyro reads a
//!   share `a` of the yaw rate as pitch rate (and `c` of the pitch rate as
//!   yaw rate), which biases the ratio roll by `a cos^2(phi) - c sin^2(phi)`
//!   in a steady turn, the same in both turn directions. The row gains
//!   `h_a ~ cos^2(phi)`, `h_c ~ -sin^2(phi)` (derived in
//!   [`super::ratio_share`]); the roll gyro's integral and the speed
//!   measurement (through which neither share enters) pin the roll.
//! * Straight running (the [`BiasTracker`]'s rate conditions, at any speed
//!   change: [`BiasTracker::straight_rates`]): pseudo-measurements
//!   `wx = b_x`, `wz = b_z` (every rate averages to zero on a straight), with
//!   density `sigma_straight^2`. This is what makes `b_z` observable at small
//!   lean, where `v*b_z/g` is indistinguishable from a gentle curve.
//!
//! Both measurements use every gyro through `b_z`; the remaining channels
//! (`gyro_y`, 45-degree gyros) take their zero rates from the tracker.

pub use super::blend_config::{lowpass_delay, BlendConfig, LEAN_GAIN_MAX, RATIO_SHARE_STD};
use super::calibration::{BiasTracker, GyroZero};
use super::grade::{pitch_from_elevation, GradeFilter, MAX_SIN};
use super::gyro_delay;
use super::gyro_lf::ratio_roll;
use super::kalman::{Kalman, Sparse, VAR_FLOOR};
use super::lead::LeadEstimator;
use super::ratio_share::{self, SHARE_MAX};
use super::roll_share::{learns_roll_share, share_pitch_rate, ROLL_SHARE_MAX};
use super::sample::{ImuSample, RollEstimate, RollEstimator};
use super::warping::WarpingFunction;
use crate::math::{cos, sqrt, tan};
use crate::split::{FrequencySplit, DEFAULT_FC_HZ};

// The speed measurement, one concept of its own.
#[path = "blend_speed.rs"]
mod speed;
// The public filter, sized to the states in use.
#[path = "blend_states.rs"]
mod states;
pub use states::BlendedRoll;

const C45: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// The blended Kalman estimator (see module docs) with its first `N`
/// states (8: the roll gyro's share off; 9: learnt), behind [`BlendedRoll`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Blend<const N: usize> {
    cfg: BlendConfig,
    tracker: BiasTracker,
    kf: Kalman<N>,
    /// Bound on a learnt lead, s (`None`: the lead is fixed).
    lead_max: Option<f64>,
    pitch: FrequencySplit,
    grade: GradeFilter,
    seen: bool,
    lean_limit: f64,
    /// Running means of `dt` and `dt^2` over the samples that integrated
    /// a roll rate, s and s^2 (0 before the first). The newest-sample sum
    /// `sum dt_j y_j` runs ahead of the integral by `sum (dt_j^2/2) y'_j`,
    /// a lead of `<dt^2>/(2 <dt>)` (`roll::gyro_delay`; `dt/2` for a steady
    /// clock), so a repeated stamp (`dt` 0) or a jittery clock moves no
    /// output.
    steps: [f64; 2],
}

/// Weight of the newest step in [`Blend::steps`]' running means: about
/// ten samples, a span short against any roll motion, long against a
/// clock's jitter.
const STEP_WEIGHT: f64 = 0.1;

/// The step whose half the newest-sample sum leads by, s:
/// `<dt^2>/<dt>` from [`Blend::steps`] (0 before any).
fn lead_step([dt, dt2]: [f64; 2]) -> f64 {
    if dt > 0.0 {
        dt2 / dt
    } else {
        0.0
    }
}

/// Outcome of one measurement, for the estimate's internals.
#[derive(Debug, Clone, Copy, Default)]
struct Meas {
    speed: Option<f64>,
    gyro: Option<f64>,
    saturated: bool,
}

/// The first `N` of the nine states' entries (a row, noise densities or
/// priors), the rest being those of inert states.
fn sized<const N: usize>(v: [f64; 9]) -> [f64; N] {
    const { assert!(N <= 9) };
    core::array::from_fn(|i| v[i])
}

/// The roll gyro's share `s_x` (state 8) in `x`, exactly 0 without it.
fn share_state<const N: usize>(x: &[f64; N]) -> f64 {
    x.get(8).copied().unwrap_or(0.0)
}

impl<const N: usize> Blend<N> {
    /// A filter with the given tuning, roll 0 and biases 0 to start.
    fn new(cfg: BlendConfig) -> Self {
        let [sr, sb] = cfg.initial_std;
        // The speed method's sanitising of the setting: a fixed lead's
        // value, a learnt one's bound (none: nothing to learn).
        let lead = LeadEstimator::new(cfg.lean_lead);
        let lead_max = lead.learning_bound();
        let st = match lead_max {
            Some(_) if cfg.lean_lead_std.is_finite() => cfg.lean_lead_std.abs(),
            _ => 0.0,
        };
        // The same rule as the walk and the row: a gain is learnt only
        // with a positive prior (an unvalidated negative one holds it at 0).
        let sk = if cfg.lean_gain_std.is_finite() && cfg.lean_gain_std > 0.0 {
            cfg.lean_gain_std
        } else {
            0.0
        };
        let se = if cfg.grade_offset_std.is_finite() && cfg.grade_offset_std > 0.0 {
            cfg.grade_offset_std
        } else {
            0.0
        };
        let sa = if cfg.ratio_share_std.is_finite() && cfg.ratio_share_std > 0.0 {
            cfg.ratio_share_std
        } else {
            0.0
        };
        let sx = if learns_roll_share(&cfg) {
            cfg.roll_share_std
        } else {
            0.0
        };
        let mut kf = Kalman::new(sized([sr, sb, sb, st, sk, se, sa, sa, sx]));
        kf.x[3] = lead.tau();
        // The calibrated accelerometer offset (config docs); inert without
        // the pitch term, so the filter stays the five-state one there.
        if cfg.grade_time > 0.0 && cfg.grade_offset.is_finite() {
            kf.x[5] = cfg.grade_offset.clamp(-MAX_SIN, MAX_SIN);
        }
        Blend {
            cfg,
            tracker: BiasTracker::new(cfg.zero, cfg.tracker),
            kf,
            lead_max,
            pitch: FrequencySplit::new(DEFAULT_FC_HZ, 0.0),
            // The tilt's estimate from the level offset (grade docs):
            // alpha_hat = -w c/g.
            grade: GradeFilter::new(cfg.grade_time, cfg.grade_gyro)
                .with_tilt(-cfg.grade_tilt_share * cfg.grade_offset)
                .with_rate_scale(cfg.grade_rate_scale),
            seen: false,
            lean_limit: lean_limit(&cfg.warping, cfg.max_sensitivity),
            steps: [0.0; 2],
        }
    }

    /// `wx`, `wz` less their calibrated zeros (not the states' biases);
    /// `(st, ct)` the pitch's sine and cosine.
    /// `wy` the pitch gyro less its zero, for the roll gyro's share of it.
    fn predict(
        &mut self,
        wx: Option<f64>,
        wy: Option<f64>,
        wz: Option<f64>,
        sg: f64,
        dt: f64,
    ) -> (f64, f64) {
        let c = &self.cfg;
        // Without a roll rate the roll is a pure random walk of the rate's size.
        let qr = if wx.is_some() {
            c.roll_rate_noise * c.roll_rate_noise
        } else {
            0.25
        };
        let qb = c.bias_walk * c.bias_walk;
        let qt = match self.lead_max {
            Some(_) if c.lean_lead_walk.is_finite() => c.lean_lead_walk * c.lean_lead_walk,
            _ => 0.0,
        };
        let qk = if c.lean_gain_std > 0.0 && c.lean_gain_walk.is_finite() {
            c.lean_gain_walk * c.lean_gain_walk
        } else {
            0.0
        };
        // phi_dot = cos(theta)*(wx - b_x) + sin(theta)*(wz - b_z): the
        // gradient in (b_x, b_z) is -(ct, st); without a yaw gyro only the
        // roll gyro's share.
        let qe = if c.grade_offset_std > 0.0 && c.grade_offset_walk.is_finite() {
            c.grade_offset_walk * c.grade_offset_walk
        } else {
            0.0
        };
        let x = self.kf.x;
        let sx = share_state(&x);
        // The elevation less its offset state: sin(theta) = (s - b_e)/cos(phi).
        // Exactly 0 with the pitch term off, where every roll gives (0, 1)
        // (the ratio 0/cos(phi), sqrt(1)): its cosine and root skipped.
        let e = sg - x[5];
        let (st, ct) = if e == 0.0 {
            (e, 1.0)
        } else {
            pitch_from_elevation(e, x[0])
        };
        // d(phi_dot)/d(b_e) = -(wz - b_z)/cos(phi); 0 when b_e is not learnt,
        // so the filter without it is the five-state one exactly.
        let ke = if qe > 0.0 || self.kf.p[5][5] > VAR_FLOOR {
            1.0 / cos(x[0].clamp(-1.4, 1.4))
        } else {
            0.0
        };
        // The roll gyro's share of the pitch rate (roll_share): the rate is
        // wx - b_x - s_x wy, gradient -wy in s_x; inert (0) when not learnt.
        let wy = if learns_roll_share(c) {
            wy.unwrap_or(0.0)
        } else {
            0.0
        };
        let (rate, k) = match (wx, wz) {
            (Some(wx), Some(wz)) => (
                Some(ct * (wx - x[1] - sx * wy) + st * (wz - x[2])),
                [0.0, ct, st, 0.0, 0.0, ke * (wz - x[2]), 0.0, 0.0, ct * wy],
            ),
            (Some(wx), None) => (
                Some(ct * (wx - x[1] - sx * wy)),
                [0.0, ct, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ct * wy],
            ),
            _ => (None, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        };
        // The shares are a mount's: constant (no walk).
        let q = [qr, qb, qb, qt, qk, qe, 0.0, 0.0, 0.0];
        self.kf
            .predict_rate(rate, Sparse::pick([1, 2, 5, 8], k), dt, sized(q));
        // An offset outside the bound is no accelerometer's.
        self.kf.x[5] = self.kf.x[5].clamp(-MAX_SIN, MAX_SIN);
        // A share outside the bound is no mount's.
        if let Some(s) = self.kf.x.get_mut(8) {
            *s = s.clamp(-ROLL_SHARE_MAX, ROLL_SHARE_MAX);
        }
        (st, ct)
    }

    fn measure(
        &mut self,
        c: &super::sample::CleanSample,
        z: GyroZero,
        (st, ct): (f64, f64),
    ) -> Meas {
        let dt = c.dt;
        // R = R_c/dt for every measurement of this sample: one division.
        let inv_dt = 1.0 / dt;
        let mut out = Meas::default();
        let wz = c.gyro_z.map(|w| w - self.cfg.zero.z - self.kf.x[2]);
        // The pitch rate the roll gyro's share reads (0 when not learnt,
        // so the filter without it is the eight-state one exactly).
        let wy_s = share_pitch_rate(&self.cfg, c.gyro_y, z.y);
        let share = share_state(&self.kf.x) * wy_s;
        if let (Some(wz), Some(v)) = (wz, c.speed) {
            (out.speed, out.saturated) =
                self.speed_measurement(c, (wz, v), (share, wy_s), (st, ct), inv_dt);
        }
        // Borrow, do not copy, the configuration: it is most of the struct.
        let cfg = &self.cfg;
        let kf = &mut self.kf;
        // Least squares with the inverse's z column, written out (see gyro_lf).
        let ch = [
            c.gyro_y.map(|w| w - z.y),
            wz,
            c.gyro_y45.map(|w| w - z.y45),
            c.gyro_z45.map(|w| w - z.z45),
        ];
        let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let dirs = [(1.0, 0.0), (0.0, 1.0), (C45, C45), (-C45, C45)];
        for (m, (uy, uz)) in ch.iter().zip(dirs) {
            if let Some(m) = m {
                a11 += uy * uy;
                a12 += uy * uz;
                a22 += uz * uz;
                b1 += uy * m;
                b2 += uz * m;
            }
        }
        let det = a11 * a22 - a12 * a12;
        if det > 0.25 && wz.is_some_and(|w| w.abs() >= 2.0 * cfg.eps) {
            // One division for the whole 2x2 inverse.
            let inv_det = 1.0 / det;
            let (wy, wzl) = (
                (a22 * b1 - a12 * b2) * inv_det,
                (a11 * b2 - a12 * b1) * inv_det,
            );
            // The cross-axis shares removed (ratio_share): exact at the
            // true shares, and the rows of the two share states.
            let learn = cfg.ratio_share_std > 0.0;
            let sh = if learn {
                ratio_share::correct(wy, wzl, kf.x[6], kf.x[7], ct)
            } else {
                ratio_share::ShareCorrection {
                    wy,
                    wz: wzl,
                    h_a: 0.0,
                    h_c: 0.0,
                }
            };
            let wzl = sh.wz;
            // Steady state on a grade: wy/wz = tan(phi)/cos(theta).
            let wy = ct * sh.wy;
            let phi = ratio_roll(wy, wzl);
            out.gyro = Some(phi);
            let tphi = tan(kf.x[0].clamp(-1.4, 1.4));
            let pr = self.pitch.update(wy - tphi * wzl, dt).hf;
            // Conditioning at the filter's roll: the measured ratio itself is
            // meaningless exactly when it is ill-conditioned.
            // cos^2(phi) = 1/(1 + tan^2(phi)): no second transcendental,
            // and one division for both denominators.
            let rc = (cfg.gyro_noise * cfg.gyro_noise + cfg.pitch_weight * pr * pr)
                / ((1.0 + tphi * tphi) * (wzl * wzl + cfg.eps * cfg.eps));
            // The ratio's Jacobian in the yaw bias grows as 1/|w| where the
            // linearisation is worst; the gate keeps the ratio out of b_z and
            // out of the roll when it disagrees by > gate sigma. Column z of
            // A^-1 is (-a12, a11)/det; dphi/d(wy, wz) is (wz, -wy)/|w|^2,
            // bounded here since |wz| >= 2 eps.
            let om2 = wy * wy + wzl * wzl;
            // The column through the shares' correction
            // `(wy - a wz, wz - c wy)` when they are learnt.
            let (cy, cz) = (-a12 * inv_det, a11 * inv_det);
            let (cy, cz) = if learn {
                (cy - kf.x[6] * cz, cz - kf.x[7] * cy)
            } else {
                (cy, cz)
            };
            let dphi = (wzl * cy * ct - wy * cz) / om2;
            // The shares learn in steady turns only (ratio_share, "Gate"):
            // elsewhere the ratio's errors (dive, roll transients, the
            // lead) are correlated over seconds, which a constant absorbs.
            let roll_rate = c
                .gyro_x
                .map_or(f64::INFINITY, |w| w - cfg.zero.x - kf.x[1] - share);
            let (ha, hc) = if ratio_share::steady_turn(roll_rate, pr) {
                (sh.h_a, sh.h_c)
            } else {
                (0.0, 0.0)
            };
            kf.correct_gated(
                Sparse::pick([0, 2, 6, 7], [1.0, 0.0, dphi, 0.0, 0.0, 0.0, ha, hc, 0.0]),
                phi - kf.x[0],
                rc * inv_dt,
                cfg.gate,
            );
            if learn {
                // A plain projection, as the lean gain's.
                kf.x[6] = kf.x[6].clamp(-SHARE_MAX, SHARE_MAX);
                kf.x[7] = kf.x[7].clamp(-SHARE_MAX, SHARE_MAX);
            }
        }
        // Upright straights at any speed change (calibration, "Straight at
        // any speed"): a track's straights are all acceleration and braking.
        // Tuned: chosen over the constant-speed `learning()` on `leanest bench
        // imu --split tune --draws 20` (track p95 RMSE/peak 1.22/4.23 ->
        // 1.15/3.88, no family's p95 past a target).
        if self.tracker.straight_rates() {
            let r = cfg.straight_noise * cfg.straight_noise * inv_dt;
            if let Some(wx) = c.gyro_x {
                // wx = b_x + s_x wy (a braking dive pitches on a straight).
                let nu = wx - cfg.zero.x - kf.x[1] - share_state(&kf.x) * wy_s;
                if wy_s == 0.0 {
                    kf.correct_axis(1, nu, r);
                } else {
                    let mut h = [0.0; 9];
                    h[1] = 1.0;
                    h[8] = wy_s;
                    kf.correct(Sparse::pick([1, 8], h), nu, r);
                }
            }
            if let Some(gz) = c.gyro_z {
                let nu = gz - cfg.zero.z - kf.x[2];
                kf.correct_axis(2, nu, r);
            }
        }
        out
    }
}

/// Scan `phi_tilde` upwards until the warping saturates or its sensitivity
/// exceeds `max_sens`; the last good lean (512 steps, once at construction).
fn lean_limit(w: &WarpingFunction, max_sens: f64) -> f64 {
    let mut good = 0.0;
    for i in 1..512 {
        let x = core::f64::consts::FRAC_PI_4 * i as f64 / 512.0;
        let o = w.apply(x, good);
        if o.saturated || o.sensitivity.is_nan() || o.sensitivity > max_sens {
            break;
        }
        good = o.roll;
    }
    good
}

impl<const N: usize> RollEstimator for Blend<N> {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let c = s.clean();
        let z = self.tracker.update(&c);
        let wx = c.gyro_x.map(|w| w - self.cfg.zero.x);
        // The lead this sample's speed measurement is predicted with.
        let lead = self.kf.x[3];
        let mut m = Meas::default();
        if c.dt > 0.0 {
            let wz = c.gyro_z.map(|w| w - self.cfg.zero.z);
            let phi = self.kf.x[0];
            let wy = c.gyro_y.map(|w| w - z.y);
            // The gate sees the roll rate with the share off, like every
            // other use of it.
            let share = share_state(&self.kf.x) * share_pitch_rate(&self.cfg, c.gyro_y, z.y);
            let sg = self.grade.update_gated(
                &c,
                wx.map(|w| w - self.kf.x[1] - share),
                wy,
                wz.map(|w| w - self.kf.x[2]),
                phi,
            );
            let pitch = self.predict(wx, wy, wz, sg, c.dt);
            if wx.is_some() {
                let now = [c.dt, c.dt * c.dt];
                for (m, x) in self.steps.iter_mut().zip(now) {
                    *m = if *m > 0.0 {
                        *m + STEP_WEIGHT * (x - *m)
                    } else {
                        x
                    };
                }
            }
            m = self.measure(&c, z, pitch);
        }
        self.seen |= m.speed.is_some() || m.gyro.is_some();
        if !self.kf.x.iter().all(|v| v.is_finite()) {
            // Unreachable by construction; a last line against a silent NaN.
            *self = Blend::new(self.cfg);
        }
        // The roll now, from the state's roll `gyro_delay` ago.
        let d = self.cfg.gyro_delay;
        let share = share_state(&self.kf.x) * share_pitch_rate(&self.cfg, c.gyro_y, z.y);
        let rate = wx.map(|w| w - self.kf.x[1] - share);
        RollEstimate {
            roll: gyro_delay::advance(self.kf.x[0], rate, d, lead_step(self.steps)),
            roll_lf_speed: m.speed,
            roll_lf_gyro: m.gyro,
            bias_x: Some(self.cfg.zero.x + self.kf.x[1]),
            bias_z: Some(self.cfg.zero.z + self.kf.x[2]),
            roll_std: Some(sqrt(self.kf.p[0][0])),
            valid: self.seen,
            saturated: m.saturated,
            lean_lead: Some(lead),
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        "blend"
    }
}
