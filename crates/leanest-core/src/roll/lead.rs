//! The lean lead: how far the lean runs ahead of the steady-turn balance
//! that the speed method inverts, set by hand or learnt from the ride.
//!
//! **What the physics says.** The speed method inverts the *steady* balance
//! `tan(phi) = v*Omega/g`. Off the steady state two things add to it:
//!
//! * the *inverted pendulum*: a point mass at CoG height `h` over the
//!   contact line obeys `h*phi'' = g*sin(phi) - a_y*cos(phi)` (`a_y = v*Omega`,
//!   the contact point's lateral acceleration), so
//!   `tan(phi) = v*Omega/g + h*phi''/(g*cos(phi))`: a roll-*acceleration*
//!   term, coefficient `h/g` (0.06 s^2 at `h` = 0.6 m), which is zero in the
//!   middle of a lean-in, where the roll rate peaks;
//! * the *rider's lead*: countersteering tips the machine before the path
//!   bends, so the path's balance describes the lean `tau` seconds ago,
//!   `phi_b(t) = phi(t - tau) ~ phi - tau*phi'`: a roll-*rate* term that is
//!   largest exactly where the roll rate is.
//!
//! The project's simulator (the referee) is kinematic: its roll is the
//! balance lean moved `tau` ahead and smoothed by a zero-phase Gaussian of
//! width `sigma`, so `phi_b = phi - tau*phi' + (tau^2 - sigma^2)/2*phi'' + ...`:
//! a rate term, and a `phi''` term of `+0.004 s^2` (0.15 s lead, 0.12 s
//! smoothing), of the *opposite* sign to the pendulum's `-h/g`. A pendulum
//! correction would therefore be wrong against the referee and does nothing
//! where the error peaks; the rate term is what both the construction and
//! the error at the country road's worst corner (it peaks with the roll
//! rate) point at. It is also what the data can identify cheaply: the
//! pendulum term is orthogonal to it over a ride (`sum(phi''*phi''') ~ 0`),
//! so learning one does not absorb the other.
//!
//! **Which error it leaves in the LF roll.** The yaw gyro sees
//! `wz = cos(phi)*Omega`, so `m = v*wz/g = cos(phi)*T(phi_b)` with
//! `T = tan(phi_0)` of the balance lean. A lead `delta = tau*phi'` moves `m`
//! by `-delta*cos(phi)*T'(phi) ~ -delta/cos(phi)` (thin disc: `T' =
//! 1/cos^2`), and the warping, of slope `S_m = dphi/dm`, turns that into
//!
//! ```text
//! phi_s = W(m) ~ phi - tau * A * phi',     A = S_m / cos(phi) ~ S_m / sqrt(1 - m^2)
//! ```
//!
//! (ideal warping: `A = 1/cos^2(phi)`, 1.6 at 38 degrees). The correction is
//! `phi_LF = W(m_LF) + tau*H(c)`, `c = A*LF(wx - b_x)`, where `H` is a slow
//! high-pass (cut-off `fc_dc`, default 0.015 Hz, a tenth of Boniolo's
//! 0.15 Hz): `phi'` has no DC over a ride, but a residual roll-gyro bias and
//! the slope term of the roll gyro (`wx = cos(theta)*phi' -
//! sin(theta)*cos(phi)*psi'`, constant in a steady turn on a climb) do, and
//! without `H` the correction would turn them into a constant roll error
//! `tau*A*b`. A lean-in (1-3 s) passes `H` almost unchanged (gain 0.995 and
//! 6 degrees of phase at 0.15 Hz).
//!
//! **Learning `tau` from the ride** (no reference needed). Differentiate:
//! `LF(phi') = LF(wx - b_x) = r`, so `phi_s' - r = -tau*c'`, and, `H` being
//! linear and time-invariant, `H(phi_s' - r) = -tau*H(c)'`. Every sample
//! gives the pair
//!
//! ```text
//! x = (H(c)[k] - H(c)[k-1])/dt,      y = H(u)[k],  u = (phi_s[k] - phi_s[k-1])/dt - r[k]
//! ```
//!
//! and `tau` is the bounded least-squares slope with exponential forgetting
//! (memory `T`) and a ridge `s0` that keeps it at 0 until the ride has
//! excited it:
//!
//! ```text
//! Sxx = l*Sxx + x^2*dt,  Sxy = l*Sxy + x*y*dt,  l = 1 - dt/T
//! tau = clamp(-Sxy/(Sxx + s0), 0, tau_max)
//! ```
//!
//! Errors that do not bias it: a constant rate offset is removed by `H`
//! (a *step* in it, such as an uncalibrated start, teaches at most
//! `(r0^2/2)/(Sxx + s0)`: 1.5e-4 s for 0.1 deg/s with no other excitation);
//! a warping or scale error `e(phi)` adds `e'(phi)*phi'` to `y`,
//! uncorrelated with `x ~ phi''` over a ride (`sum(phi'*phi'') =
//! [phi'^2]/2`); the rider's roll weave is not in `m` at all and its terms in
//! `x` and `y` are in quadrature. What it does absorb, rightly: a body pitch
//! `theta` during the roll (`wz` carries `sin(theta)*phi'`, a lead of
//! `v*sin(theta)/g`), on average.

use super::sample::MIN_DT;
use crate::split::FrequencySplit;

/// How the speed method handles the lean lead (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LeanLeadMode {
    /// A fixed lead `tau`, s (0: the plain steady balance).
    Fixed(f64),
    /// Learnt on-line from the ride.
    Online(LeadConfig),
}

impl Default for LeanLeadMode {
    fn default() -> Self {
        LeanLeadMode::Online(LeadConfig::default())
    }
}

/// Default cut-off of the slow high-pass `H`, Hz.
// Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
pub const DEFAULT_FC_DC_HZ: f64 = 0.015;

/// Bounds and memory of the on-line lead estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeadConfig {
    /// Largest lead accepted, s.
    pub max: f64,
    /// Forgetting time constant `T`, s.
    pub memory: f64,
    /// Ridge `s0` on `Sxx`, (rad/s^2)^2*s: the excitation below which the
    /// estimate stays near 0 (one 1-s corner entry at `x` = 0.1 rad/s^2).
    pub ridge: f64,
    /// Cut-off `fc_dc` of the slow high-pass `H`, Hz (0: no high-pass).
    pub dc_cutoff_hz: f64,
}

impl Default for LeadConfig {
    fn default() -> Self {
        // Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
        LeadConfig {
            max: 0.5,
            memory: 300.0,
            ridge: 0.01,
            dc_cutoff_hz: DEFAULT_FC_DC_HZ,
        }
    }
}

/// The lead in use: fixed, or the on-line estimator's state.
#[derive(Debug, Clone, Copy)]
pub struct LeadEstimator {
    cfg: Option<LeadConfig>,
    /// `1/T`, 1/s.
    inv_memory: f64,
    tau: f64,
    sxx: f64,
    sxy: f64,
    /// `H` on the correction basis and on the learning residual.
    hc: FrequencySplit,
    hu: FrequencySplit,
    /// Previous `(phi_s, H(c))`, while the chain of usable samples lasts.
    prev: Option<(f64, f64)>,
    /// `(dt bits, 1/dt, forgetting factor l)` of the last step: a logger's
    /// `dt` rarely changes, and this saves a division per sample.
    step: (u64, f64, f64),
    /// The last usable basis, held while `phi_s` is held.
    last_c: f64,
}

/// Equal estimators: same setting and state (the step cache is not state).
impl PartialEq for LeadEstimator {
    fn eq(&self, o: &Self) -> bool {
        self.cfg == o.cfg
            && self.inv_memory == o.inv_memory
            && self.tau == o.tau
            && self.sxx == o.sxx
            && self.sxy == o.sxy
            && self.hc == o.hc
            && self.hu == o.hu
            && self.prev == o.prev
            && self.last_c == o.last_c
    }
}

/// `x` if in `[0, max]`, else the nearest bound (NaN: 0, as `f64::max`
/// returns the other operand). Branch-free: the per-sample division that
/// feeds it is then off every branch.
#[inline]
fn bounded(x: f64, max: f64) -> f64 {
    x.max(0.0).min(max)
}

impl LeadEstimator {
    /// From the setting; a fixed lead that is negative or not finite is 0,
    /// and bad on-line bounds are replaced by safe ones.
    pub fn new(lag: LeanLeadMode) -> Self {
        let (cfg, tau, fc_dc) = match lag {
            LeanLeadMode::Fixed(t) => (None, bounded(t, 10.0), DEFAULT_FC_DC_HZ),
            LeanLeadMode::Online(c) => {
                let ok = |v: f64| v.is_finite() && v > 0.0;
                let c = LeadConfig {
                    max: if ok(c.max) { c.max.min(10.0) } else { 0.0 },
                    memory: if ok(c.memory) { c.memory } else { 1.0 },
                    ridge: if ok(c.ridge) { c.ridge } else { 1e-12 },
                    dc_cutoff_hz: c.dc_cutoff_hz,
                };
                (Some(c), 0.0, c.dc_cutoff_hz)
            }
        };
        LeadEstimator {
            inv_memory: cfg.map_or(0.0, |c| 1.0 / c.memory),
            cfg,
            tau,
            sxx: 0.0,
            sxy: 0.0,
            // A bad cut-off is 0 in `FrequencySplit`: no high-pass.
            hc: FrequencySplit::new(fc_dc, 0.0),
            hu: FrequencySplit::new(fc_dc, 0.0),
            prev: None,
            last_c: 0.0,
            step: (0, 0.0, 1.0),
        }
    }

    /// The lead currently applied, s.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// The bound of a lead that is learnt (`None`: a fixed lead, or an
    /// on-line one whose bound leaves nothing to learn).
    pub fn learning_bound(&self) -> Option<f64> {
        self.cfg.map(|c| c.max).filter(|&m| m > 0.0)
    }

    /// `false` for a fixed lead of 0: nothing to do per sample.
    pub fn active(&self) -> bool {
        self.cfg.is_some() || self.tau > 0.0
    }

    /// Amplification `A = S_m/sqrt(1 - m^2)` of a lead in the LF roll for a
    /// warping slope `S_m` at measurement `m` (module docs); 0 where it is
    /// undefined (saturated warping, `|m| >= 1`).
    #[inline]
    pub fn amplification(sensitivity: f64, m: f64) -> f64 {
        let c2 = 1.0 - m * m;
        if c2 > 0.0 && sensitivity.is_finite() {
            sensitivity / crate::math::sqrt(c2)
        } else {
            0.0
        }
    }

    /// One sample: the uncorrected LF roll `phi_s`, the correction basis
    /// `c = A*LF(wx - b_x)` and the roll-rate LF `r` (rad/s) over `dt`.
    /// `usable` is false where `phi_s` is held (saturated, no speed): the
    /// basis is then held too (near saturation `A` grows without bound, and
    /// a held roll must not move), the pair is skipped and the difference
    /// chain restarts. Returns the correction `tau*H(c)` to add to `phi_s`,
    /// rad, with the `tau` learnt up to the previous sample.
    #[inline]
    pub fn update(&mut self, phi_s: f64, c: f64, r: f64, dt: f64, usable: bool) -> f64 {
        let c = if usable && c.is_finite() {
            self.last_c = c;
            c
        } else {
            self.last_c
        };
        let hc = self.hc.update(c, dt).hf;
        // The lead learnt before this sample: the sample is not used to fit
        // its own correction, and the division below stays off the output's
        // critical path (tau moves over minutes, not one sample).
        let correction = self.tau * hc;
        if let Some(cfg) = self.cfg {
            if usable && dt >= MIN_DT && phi_s.is_finite() && r.is_finite() {
                if let Some((p, pc)) = self.prev {
                    if self.step.0 != dt.to_bits() {
                        let l = (1.0 - dt * self.inv_memory).max(0.0);
                        self.step = (dt.to_bits(), 1.0 / dt, l);
                    }
                    let (_, inv, l) = self.step;
                    let x = (hc - pc) * inv;
                    let y = self.hu.update((phi_s - p) * inv - r, dt).hf;
                    self.sxx = l * self.sxx + x * x * dt;
                    self.sxy = l * self.sxy + x * y * dt;
                    self.tau = bounded(-self.sxy / (self.sxx + cfg.ridge), cfg.max);
                }
                self.prev = Some((phi_s, hc));
            } else {
                // Any skipped sample breaks the chain: a difference across it
                // would divide two steps by one dt.
                self.prev = None;
            }
        }
        correction
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{asin, cos, sin, tan};

    /// A ride of lean-ins and lean-outs whose balance lags the lean by
    /// `tau`, fed as the speed method sees it with the ideal warping (no LF
    /// filter: the relation `phi_s' - r = -tau*c'` is linear in the filter).
    fn learn(tau: f64, cfg: LeadConfig, secs: f64) -> f64 {
        let mut est = LeadEstimator::new(LeanLeadMode::Online(cfg));
        let dt = 0.01;
        let phi = |t: f64| 0.5 * sin(0.4 * t) * sin(0.13 * t);
        for k in 0..(secs / dt) as usize {
            let t = k as f64 * dt;
            let rate = (phi(t + 1e-6) - phi(t - 1e-6)) / 2e-6;
            // m = cos(phi)*tan(phi(t - tau)): the yaw gyro at the current
            // lean, the path's balance at the old one.
            let m = cos(phi(t)) * tan(phi(t - tau));
            let phi_s = asin(m);
            let a = LeadEstimator::amplification(1.0 / crate::math::sqrt(1.0 - m * m), m);
            est.update(phi_s, a * rate, rate, dt, true);
        }
        est.tau()
    }

    #[test]
    fn learns_the_lead_of_a_lagging_balance() {
        // Second-order terms of the expansion bias the slope by O(tau^2 w):
        // 0.15 s at w ~ 0.5 rad/s leaves a few percent.
        for tau in [0.05, 0.15, 0.3] {
            let got = learn(tau, LeadConfig::default(), 600.0);
            assert!((got - tau).abs() < 0.1 * tau, "{tau}: {got}");
        }
        // No lead, no estimate (clamped at the lower bound).
        assert!(learn(0.0, LeadConfig::default(), 600.0) < 0.005);
        // The bound holds.
        let cfg = LeadConfig {
            max: 0.1,
            ..Default::default()
        };
        assert_eq!(learn(0.3, cfg, 600.0), 0.1);
    }

    #[test]
    fn fixed_lead_is_returned_and_bad_values_are_zero() {
        let mut e = LeadEstimator::new(LeanLeadMode::Fixed(0.12));
        // The correction is tau*H(c): after one step of c = 2 from 0,
        // H(c) = 2*a with a = exp(-2 pi fc_dc dt).
        let a = crate::math::exp(-2.0 * core::f64::consts::PI * DEFAULT_FC_DC_HZ * 0.01);
        let got = e.update(1.0, 2.0, 3.0, 0.01, true);
        assert!((got - 0.12 * 2.0 * a).abs() < 1e-15, "{got}");
        assert!(e.active() && e.tau() == 0.12);
        assert!(!LeadEstimator::new(LeanLeadMode::Fixed(0.0)).active());
        for bad in [f64::NAN, -1.0, f64::NEG_INFINITY] {
            assert_eq!(LeadEstimator::new(LeanLeadMode::Fixed(bad)).tau(), 0.0);
        }
        let mut o = LeadEstimator::new(LeanLeadMode::Online(LeadConfig {
            max: f64::NAN,
            memory: -1.0,
            ridge: f64::INFINITY,
            dc_cutoff_hz: f64::NAN,
        }));
        for k in 0..100 {
            let t = o.update(sin(k as f64), f64::MAX, f64::NAN, 0.01, k % 3 != 0);
            assert!(t.is_finite() && t == 0.0);
        }
    }

    /// Lean-ins and lean-outs (a slow weave of 0.3 rad) whose balance lags
    /// by `tau`, as the roll and yaw gyros and the wheel speed see it:
    /// `m = v*wz/g = cos(phi)*tan(phi(t - tau))` exactly. Returns the worst
    /// total roll error over the last minute of ten.
    fn lead_ride_error(tau: f64, est: &mut dyn crate::roll::RollEstimator) -> f64 {
        use crate::roll::ImuSample;
        let (v, dt, w1, w2) = (20.0, 0.01, 1.2, 0.7);
        let phi = |t: f64| 0.3 * sin(w1 * t) + 0.3 * sin(w2 * t);
        let rate = |t: f64| 0.3 * w1 * cos(w1 * t) + 0.3 * w2 * cos(w2 * t);
        let mut worst: f64 = 0.0;
        for k in 0..60_000 {
            let t = k as f64 * dt;
            let m = cos(phi(t)) * tan(phi(t - tau));
            let s = ImuSample {
                dt,
                gyro_x: rate(t),
                gyro_z: Some(m * crate::G / v),
                speed: Some(v),
                ..Default::default()
            };
            let e = est.update(&s).roll - phi(t);
            if t > 540.0 {
                worst = worst.max(e.abs());
            }
        }
        worst
    }

    /// [`lead_ride_error`] through the whole [`SpeedRoll`] with the ideal
    /// warping and no bias tracking; also returns the lead it ends with.
    fn speed_roll_error(tau: f64, lag: LeanLeadMode) -> (f64, f64) {
        use crate::roll::WarpingFunction;
        use crate::roll::{GyroZero, SpeedRoll, SplitConfig};
        let cfg = SplitConfig {
            zero: GyroZero::default(),
            tracker: None,
            lean_lead: lag,
            ..Default::default()
        };
        let mut est = SpeedRoll::new(cfg, WarpingFunction::Ideal);
        (lead_ride_error(tau, &mut est), est.lean_lead())
    }

    #[test]
    fn blend_learns_the_lead_as_a_state() {
        use crate::roll::{BlendConfig, BlendedRoll};
        let run = |tau: f64, lead: LeanLeadMode| {
            let mut est = BlendedRoll::new(BlendConfig {
                lean_lead: lead,
                ..Default::default()
            });
            (lead_ride_error(tau, &mut est), est.lean_lead())
        };
        let tau = 0.15;
        let (plain, _) = run(tau, LeanLeadMode::Fixed(0.0));
        let (fixed, _) = run(tau, LeanLeadMode::Fixed(tau));
        let (online, got) = run(tau, LeanLeadMode::default());
        // Only the speed measurement and the roll gyro here: the lead is
        // observable from the two alone. The first-order model leaves
        // (tau*w)^2/2 < 2 % of the lag's effect, plus the speed
        // measurement's noise model spread over the rest.
        assert!((got - tau).abs() < 0.1 * tau, "learnt {got}");
        assert!(fixed < 0.5 * plain, "fixed {fixed} vs plain {plain}");
        assert!(online < 0.5 * plain, "online {online} vs plain {plain}");
        // No lead in the data: next to nothing learnt, nothing lost.
        let (none0, _) = run(0.0, LeanLeadMode::Fixed(0.0));
        let (none, got0) = run(0.0, LeanLeadMode::default());
        assert!(got0 < 0.1 * tau, "{got0}");
        assert!(none < none0 + 0.1 * (plain - none0), "{none} vs {none0}");
    }

    #[test]
    fn speed_roll_learns_the_lead_and_removes_most_of_its_error() {
        let tau = 0.15;
        // The floor without any lead: W(LF(m)) is not LF(W(m)) at 34 degrees.
        let (floor, _) = speed_roll_error(0.0, LeanLeadMode::Fixed(0.0));
        let (plain, _) = speed_roll_error(tau, LeanLeadMode::Fixed(0.0));
        let (fixed, _) = speed_roll_error(tau, LeanLeadMode::Fixed(tau));
        let (online, got) = speed_roll_error(tau, LeanLeadMode::default());
        let lead_error = plain - floor;
        assert!(lead_error > 0.01, "{plain} vs {floor}");
        // The correction removes the first-order term but for what H takes
        // out, |1 - H| = fc_dc/|f| <= 0.13 at the slower component (0.11
        // Hz), plus second-order terms ((tau*w)^2/2 < 0.02).
        assert!(
            fixed - floor < 0.25 * lead_error,
            "fixed {fixed}, {plain}, {floor}"
        );
        // The slope of the residual is tau, to the same first order.
        assert!((got - tau).abs() < 0.15 * tau, "learnt {got}");
        assert!(online - floor < 0.25 * lead_error, "online {online}");
        // No lead in the data: next to nothing learnt, nothing lost.
        let (none, got0) = speed_roll_error(0.0, LeanLeadMode::default());
        assert!(got0 < 0.1 * tau, "{got0}");
        assert!(none < floor + 0.1 * lead_error, "{none} vs {floor}");
    }
}
