//! Wheel-speed encoder: a toothed wheel counted by the ECU over a moving
//! window.
//!
//! **Tyre.** A toroidal tyre of crown radius `R0` and cross-section radius
//! `ct` rolls, at road roll `phi` (roll relative to the road surface), on a
//! point of its cross-section off the crown, where the radius to the axle is
//!
//! ```text
//! R(phi) = R0 - ct + ct cos(phi)
//! ```
//!
//! **Wheel.** With slip ratio `s` the tyre surface moves at `v (1 + s)`, so
//! the wheel angle obeys `d theta/dt = v (1 + s) / R(phi)`, integrated on the
//! fine grid (rectangle rule on each step's end values); the count is
//! `floor(theta * N / 2 pi)` for `N` steps per revolution.
//!
//! **ECU.** It knows only the nominal `R0` and reports
//! `v_m = (c(t) - c(t - W)) * 2 pi R0 / (N W)` for a window `W`. A ride
//! starts in motion, so the window before its first step is filled as if
//! the wheel had turned at the first step's rate.
//! The count truncation makes `v_m` exact to one count per window,
//! `2 pi R0 / (N W)` (0.19 m/s for 100 steps, 0.30 m and 0.1 s), and its mean
//! is
//!
//! ```text
//! v_m = v (1 + s) R0 / R(phi)
//! (v_m - v)/v_m = (R0 - R(phi)) / R0 = ct (1 - cos phi) / R0     (s = 0)
//! ```
//!
//! so the wheel speed over-reads at lean: 3.7 % at 30 degrees and 8.5 % at
//! 45 degrees on a motorcycle (ct = 0.08 m, R0 = 0.30 m), 0.5 % at 30 degrees
//! on a road bicycle (ct = 0.0125 m, R0 = 0.335 m). This is real, and an
//! estimator must live with it (or correct it with its own roll estimate).
//! With errors on, the true `R0` also differs from the ECU's by a drawn
//! fraction (`radius_sigma`): a constant scale error of the speed.

use super::config::EncoderConfig;
use super::noise::{normal, stream};
use crate::truth::TruthSample;

const ID: u32 = 8;

/// Rolling radius of a toroidal tyre at road roll `phi`:
/// `R0 - ct + ct cos(phi)`, m.
pub fn rolling_radius(r0: f64, ct: f64, phi: f64) -> f64 {
    r0 - ct + ct * phi.cos()
}

/// The wheel encoder and the ECU's speed computation (see module docs).
#[derive(Debug, Clone)]
pub struct Encoder {
    steps: f64,
    ecu_radius: f64,
    true_radius: f64,
    ct: f64,
    dt: f64,
    angle: f64,
    /// Counts after each of the last `window + 1` steps, a ring.
    history: Vec<i64>,
    head: usize,
    len: usize,
}

impl Encoder {
    /// An encoder stepped every `fine_dt` s (config already validated).
    pub fn new(cfg: &EncoderConfig, errors: bool, seed: u64, fine_dt: f64) -> Self {
        let true_radius = if errors && cfg.radius_sigma > 0.0 {
            cfg.radius * (1.0 + cfg.radius_sigma * normal(&mut stream(seed, ID, 0)))
        } else {
            cfg.radius
        };
        let window_steps = ((cfg.window / fine_dt).round() as usize).max(1);
        Encoder {
            steps: f64::from(cfg.steps_per_rev),
            ecu_radius: cfg.radius,
            true_radius,
            ct: cfg.ct,
            dt: fine_dt,
            angle: 0.0,
            history: vec![0; window_steps + 1],
            head: 0,
            len: 0,
        }
    }

    /// Advance one fine step with the truth at its end.
    pub fn step(&mut self, truth: &TruthSample) {
        let r = rolling_radius(self.true_radius, self.ct, truth.road_roll);
        let rate = truth.speed * (1.0 + truth.wheel_slip) / r;
        let count_of = |angle: f64| (angle * self.steps / core::f64::consts::TAU).floor() as i64;
        if self.len == 0 && rate.is_finite() {
            // The ride starts in motion: the wheel has been turning at this
            // rate for a whole window already, so the first reading is a
            // full-window reading, not a start-up transient.
            let n = self.history.len();
            for j in 0..n {
                let back = (n - 1 - j) as f64 * rate * self.dt;
                self.history[(self.head + 1 + j) % n] = count_of(self.angle - back);
            }
            self.head = (self.head + n) % n;
            self.len = n - 1;
        }
        if rate.is_finite() {
            self.angle += rate * self.dt;
        }
        let count = count_of(self.angle);
        self.head = (self.head + 1) % self.history.len();
        self.history[self.head] = count;
        self.len = (self.len + 1).min(self.history.len());
    }

    /// The ECU's wheel speed over the last window, m/s.
    pub fn read(&self) -> f64 {
        if self.len < 2 {
            return 0.0;
        }
        let n = self.history.len();
        let oldest = self.history[(self.head + n + 1 - self.len) % n];
        let newest = self.history[self.head];
        let span = (self.len - 1) as f64 * self.dt;
        (newest - oldest) as f64 * core::f64::consts::TAU * self.ecu_radius / (self.steps * span)
    }

    /// Wheel angle since the start, rad.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// One count per window in speed units, `2 pi R0 / (N W)`, m/s.
    pub fn resolution(&self) -> f64 {
        core::f64::consts::TAU * self.ecu_radius
            / (self.steps * (self.history.len() - 1) as f64 * self.dt)
    }

    /// The tyre's true crown radius (differs from the ECU's with errors on), m.
    pub fn true_radius(&self) -> f64 {
        self.true_radius
    }
}
