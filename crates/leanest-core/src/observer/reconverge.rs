//! When a sliding-mode cascade has re-converged after a wheel fault.
//!
//! **Why a fixed settle time is not enough.** Through a lock, a spin or a
//! lost signal the cascade holds its slope; the road goes on changing
//! under the car. At the first usable sample the speed state restarts at
//! the measurement but the slope state carries the held value, wrong by
//! however much the grade changed meanwhile (measured on the `car_physics`
//! fault ride, `examples/car_fault_trace.rs`: the launch at 70 s and the
//! lock after it last 5.5 s, a descent starts inside them and the held
//! slope is 2.9 deg off at recovery). The sliding term can only move the
//! slope state at its gain (`1.1 slope_rate`, 3.2 deg/s at the defaults),
//! and while `|x2 - d|` exceeds what the speed correction can absorb (`L1`
//! of the first-order observer, 0.95 deg of slope) the observer is not
//! sliding: the speed residual keeps one sign, the slope overshoots, and
//! the SMO was still 1.4 deg off (Levant 1.7) when the wheel monitor's
//! 1.5 s settle, counted from the first good sample, called it valid.
//!
//! **Test.** The residual `r = omega - x1` (measurement less the
//! observer's predicted wheel speed) is what the sign term acts on. While
//! the observer slides, `r` is noise and chattering about zero, and its
//! short mean `r_bar` (a first-order low-pass of time constant
//! [`RESIDUAL_TAU`]) stays within a few of its own normal standard
//! deviations `s`. While the slope state is off by `delta` beyond the
//! correction's reach, `r` (a wheel speed, rad/s) builds at `g delta / Re`
//! per second with one sign and `r_bar` leaves that band (0.05-0.18 rad/s
//! against a normal `s` under 0.005 rad/s on the fault ride). So after a recovery the
//! cascade stays flagged until `|r_bar| <= K s` has held for `settle`
//! seconds: the monitor's own allowance for the differentiators to
//! converge, now counted from the sliding surface, where the first-order
//! observer's slope error decays as `exp(-t / tau)` (`tau = L1/L2` = 0.3 s,
//! 1.5 s = 5 tau leaves under 1 % of the 0.95 deg it can enter with) and
//! Levant's and super-twisting's in finite time.
//!
//! `s` is learnt while the cascade is valid (an exponential mean of
//! `r_bar^2` over [`LEVEL_TIME`]), frozen through a fault, and relaxed by
//! [`LEVEL_RELAX`] per second while the cascade waits, so that a new
//! operating point's larger normal residual (a faster, rougher stretch)
//! cannot lock it out. Until `s` is known (no valid sample yet) the
//! monitor's verdict stands alone, as before.

/// Time constant of the residual's short mean `r_bar`, s. A white residual
/// of standard deviation `sigma` at sample step `dt` leaves `r_bar` with
/// `sigma sqrt(dt / (2 tau))`, while a one-signed reaching residual passes
/// whole once it has lasted longer than `tau`; 0.25 s is under the 0.5-2 s
/// such reaching lasts on the fault ride and a sixth of the settle time.
pub const RESIDUAL_TAU: f64 = 0.25;

/// Band on `|r_bar|` in units of its normal standard deviation: 4 sigma,
/// so a Gaussian residual leaves it about once in 16,000 independent
/// means, while the reaching residual on the fault ride is 10-40 sigma.
pub const BAND_SIGMAS: f64 = 4.0;

/// Memory of the normal level `s`, s: long against `r_bar`'s own 0.25 s so
/// that `s` is a level, not a copy of the last excursion.
pub const LEVEL_TIME: f64 = 10.0;

/// Smallest normal level `s`, rad/s of wheel speed: far under any chatter
/// seen (under 0.005 rad/s on the fault ride, 2e-4 in the unit tests), so
/// it only matters where `s` was learnt as 0.
pub const LEVEL_FLOOR: f64 = 1e-5;

/// Relative growth of `s` per second while the cascade waits to re-enter
/// (the rule of [`crate::observer::CarMethod::Kalman`]'s own hold-off).
pub const LEVEL_RELAX: f64 = 0.1;

/// The re-convergence test of one cascade (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reconvergence {
    settle: f64,
    mean: f64,
    level2: f64,
    waiting: bool,
    in_band: f64,
}

impl Reconvergence {
    /// A test that wants `settle` s inside the band after a recovery.
    pub fn new(settle: f64) -> Self {
        Reconvergence {
            settle,
            mean: 0.0,
            level2: f64::NAN,
            waiting: false,
            in_band: 0.0,
        }
    }

    /// The data stopped being usable: wait for the band at the next
    /// recovery (the short mean restarts there).
    pub fn fault(&mut self) {
        self.waiting = true;
        self.in_band = 0.0;
        self.mean = 0.0;
    }

    /// Feed the residual `r` of one usable sample `dt` s after the last,
    /// with the monitor's verdict `monitor_valid`; returns whether the
    /// cascade may be trusted.
    pub fn update(&mut self, r: f64, monitor_valid: bool, dt: f64) -> bool {
        if !(r.is_finite() && dt.is_finite() && dt > 0.0) {
            return monitor_valid && !self.waiting;
        }
        let h = dt.min(0.1);
        self.mean += (h / RESIDUAL_TAU).min(1.0) * (r - self.mean);
        let m2 = self.mean * self.mean;
        if !self.level2.is_finite() {
            if !monitor_valid {
                return false;
            }
            // No normal level yet: the monitor alone, and learn one.
            self.level2 = m2;
            self.waiting = false;
            return true;
        }
        if self.waiting {
            self.level2 *= (1.0 + LEVEL_RELAX * h) * (1.0 + LEVEL_RELAX * h);
            // Floored: a level learnt as exactly 0 (valid on the first
            // sample after a reset, residual 0) would otherwise lock the
            // cascade out for good, as relaxing multiplies.
            let band = BAND_SIGMAS * BAND_SIGMAS * self.level2.max(LEVEL_FLOOR * LEVEL_FLOOR);
            self.in_band = if m2 <= band { self.in_band + h } else { 0.0 };
            if monitor_valid && self.in_band >= self.settle {
                self.waiting = false;
            } else {
                return false;
            }
        }
        if monitor_valid {
            self.level2 += (h / LEVEL_TIME).min(1.0) * (m2 - self.level2);
        }
        monitor_valid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A residual of +-`amp` alternating per sample (a sliding observer's
    /// chattering) for `secs` seconds at 100 Hz, then `drift` added for
    /// `drift_secs` (a reaching observer): when is it valid again?
    fn first_valid_after_fault(amp: f64, drift: f64, drift_secs: f64) -> f64 {
        let dt = 0.01;
        let mut rc = Reconvergence::new(1.5);
        for k in 0..3000 {
            let r = if k % 2 == 0 { amp } else { -amp };
            assert!(rc.update(r, true, dt));
        }
        rc.fault();
        for k in 0..2000 {
            let t = k as f64 * dt;
            let chatter = if k % 2 == 0 { amp } else { -amp };
            let r = chatter + if t < drift_secs { drift } else { 0.0 };
            if rc.update(r, t >= 1.5, dt) {
                return t;
            }
        }
        f64::INFINITY
    }

    #[test]
    fn a_sliding_observer_is_trusted_after_the_settle_time() {
        // No drift: the monitor's 1.5 s settle decides, to a sample.
        let t = first_valid_after_fault(0.01, 0.0, 0.0);
        assert!((t - 1.5).abs() < 0.011, "{t}");
    }

    #[test]
    fn a_reaching_observer_waits_for_the_band_then_the_settle_time() {
        // A one-signed residual of 5x the chattering for 2 s: the short
        // mean is back within 4 sigma of its normal level (here the
        // alternation's residual mean, amp dt / (2 tau) at most, 2e-4 for
        // amp 0.01) once the drift's exp(-t/tau) tail is below it,
        // ln(0.05 / 8e-4) tau = 1.0 s after the drift ends, plus 1.5 s,
        // while the level relaxes by 10 %/s meanwhile: 4.0-5.0 s.
        let t = first_valid_after_fault(0.01, 0.05, 2.0);
        assert!(t > 4.0 && t < 5.0, "{t}");
    }

    #[test]
    fn bad_residuals_do_not_make_it_valid_while_waiting() {
        let mut rc = Reconvergence::new(1.5);
        for _ in 0..100 {
            rc.update(0.001, true, 0.01);
        }
        rc.fault();
        for _ in 0..1000 {
            assert!(!rc.update(f64::NAN, true, 0.01));
        }
    }
}
