//! Gyro zero-rate calibration: the paper's opening straight window, and an
//! on-line tracker that only learns in straight, constant-speed running.
//!
//! **Window** (Boniolo et al.: 10 s straight at constant speed at the start of
//! each test): in straight running every body rate averages to zero
//! (`wx = phi_dot`, `wy = theta_dot`, `wz = psi_dot` with the attitude
//! bounded), so the mean of each gyro over the window is its zero rate:
//! `b_i = (1/N) * sum_k w_i[k]`.
//!
//! **Tracker**: the same idea applied whenever the vehicle is detected
//! straight and steady. Detection looks at bias-corrected rates through a
//! short low-pass (time constant `1/(2*pi*fc_detect)`): `|wz| < wz_max`,
//! `|wx| < wx_max`, `|dv/dt| < accel_max`, all held for `hold` seconds. Then
//! each bias moves towards the raw rate with a slow first-order law
//! `b += (dt/tau)*(w - b)`; a residual turn rate `e` inside the detection
//! band biases the result by at most `e`, and a detection slip lasting `T`
//! moves the bias by at most `(T/tau)*e`.
//!
//! **Straight at any speed** ([`BiasTracker::straight_rates`]): the same
//! rate conditions without `|dv/dt| < accel_max`. Upright and straight,
//! `wx = phi_dot` and `wz = cos(phi) cos(theta) psi_dot + sin(theta) phi_dot`
//! (METHODS.md section 0) both average to zero whatever the speed does;
//! only the pitch gyro's `wy = theta_dot` (and the 45-degree gyros', which
//! read it) sees the squat and dive of a speed change, which is why the
//! zero-rate learning above waits for constant speed. A consumer that only
//! needs the roll and yaw rates to be zero (the blend's `b_x`, `b_z`
//! pseudo-measurements) can use every straight: on a track the straights
//! are all acceleration and braking, so `learning` never holds there.

use super::error::RollError;
use super::sample::{CleanSample, MIN_DT};
use crate::split::FrequencySplit;

/// Zero rates of every gyro, rad/s (0 for an absent channel).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroZero {
    /// Roll gyro zero rate.
    pub x: f64,
    /// Pitch gyro zero rate.
    pub y: f64,
    /// Yaw gyro zero rate.
    pub z: f64,
    /// 45-degree y gyro zero rate.
    pub y45: f64,
    /// 45-degree z gyro zero rate.
    pub z45: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Mean {
    sum: f64,
    n: u64,
}

impl Mean {
    fn push(&mut self, v: Option<f64>) {
        if let Some(v) = v {
            self.sum += v;
            self.n += 1;
        }
    }
    fn get(&self) -> Option<f64> {
        (self.n > 0).then(|| self.sum / self.n as f64)
    }
}

/// Mean of each gyro over a time window `[start, end]` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightCalibration {
    start: f64,
    end: f64,
    t: f64,
    m: [Mean; 5],
}

impl StraightCalibration {
    /// A window from `start` to `end` seconds after the first sample.
    pub fn new(start: f64, end: f64) -> Result<Self, RollError> {
        let start = super::error::check("calibration start", start, 0.0, 1e9, "t >= 0 s")?;
        let end = super::error::check("calibration end", end, start, 1e9, "end >= start")?;
        Ok(StraightCalibration {
            start,
            end,
            t: 0.0,
            m: [Mean::default(); 5],
        })
    }

    /// Feed one sample; time advances by its `dt` (the first sample is
    /// `t = 0`). Returns `true` while the window is still open or ahead.
    pub fn push(&mut self, s: &CleanSample) -> bool {
        self.t += s.dt;
        if self.t >= self.start && self.t <= self.end {
            let ch = [s.gyro_x, s.gyro_y, s.gyro_z, s.gyro_y45, s.gyro_z45];
            for (m, v) in self.m.iter_mut().zip(ch) {
                m.push(v);
            }
        }
        self.t <= self.end
    }

    /// The zero rates. The roll gyro must have samples in the window; other
    /// channels without samples get zero.
    pub fn finish(&self) -> Result<GyroZero, RollError> {
        let x = self.m[0]
            .get()
            .ok_or(RollError::EmptyWindow { channel: "gyro_x" })?;
        let g = |i: usize| self.m[i].get().unwrap_or(0.0);
        Ok(GyroZero {
            x,
            y: g(1),
            z: g(2),
            y45: g(3),
            z45: g(4),
        })
    }
}

/// Thresholds and rates of the on-line tracker (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerConfig {
    /// Largest filtered yaw rate counted as straight, rad/s.
    pub wz_max: f64,
    /// Largest filtered roll rate counted as straight, rad/s.
    pub wx_max: f64,
    /// Largest filtered `|dv/dt|` counted as constant speed, m/s^2.
    pub accel_max: f64,
    /// Smallest speed at which to learn, m/s (a stopped vehicle may be on a
    /// stand being rocked).
    pub speed_min: f64,
    /// How long the conditions must hold before learning, s.
    pub hold: f64,
    /// Learning time constant `tau`, s.
    pub tau: f64,
    /// Cut-off of the detection low-pass, Hz.
    pub fc_detect: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            wz_max: 0.03,
            wx_max: 0.03,
            accel_max: 0.3,
            speed_min: 3.0,
            hold: 2.0,
            tau: 30.0,
            fc_detect: 0.5,
        }
    }
}

/// The detector's four low-passes (`wx`, `wz`, `v`, `dv/dt`) share one
/// cut-off, so they share one cached pole (and the `1/dt` of the
/// acceleration's difference is cached with it): a lane whose input is
/// absent holds its state, exactly as a skipped [`FrequencySplit::update`]
/// would.
#[derive(Debug, Clone, Copy)]
struct Detector {
    /// The pole formula and cut-off (its own state is unused).
    proto: FrequencySplit,
    lf: [f64; 4],
    dt_bits: u64,
    a: f64,
    inv_dt: f64,
}

/// Equal detectors: same cut-off and state (the cache is not state).
impl PartialEq for Detector {
    fn eq(&self, other: &Self) -> bool {
        self.proto == other.proto && self.lf == other.lf
    }
}

const WX: usize = 0;
const WZ: usize = 1;
const V: usize = 2;
const ACC: usize = 3;

impl Detector {
    fn new(fc_hz: f64) -> Self {
        Detector {
            proto: FrequencySplit::new(fc_hz, 0.0),
            lf: [0.0; 4],
            dt_bits: 0,
            a: 1.0,
            inv_dt: 0.0,
        }
    }

    /// `(pole, 1/dt)` for this `dt` (`1/dt` is 0 for `dt <` [`MIN_DT`]).
    #[inline]
    fn step(&mut self, dt: f64) -> (f64, f64) {
        let bits = dt.to_bits();
        if bits != self.dt_bits {
            self.a = self.proto.pole(dt);
            // `1/dt` only where it cannot overflow (CleanSample's own
            // fields are public, so do not rely on `clean()` alone).
            self.inv_dt = if dt >= MIN_DT { 1.0 / dt } else { 0.0 };
            self.dt_bits = bits;
        }
        (self.a, self.inv_dt)
    }

    /// `lf = a*lf + (1 - a)*u` on the rate and speed lanes where `on` (the
    /// acceleration lane needs the speed lane's output first).
    #[inline]
    fn update(&mut self, a: f64, u: [f64; 3], on: [bool; 3]) {
        for i in 0..3 {
            let next = a * self.lf[i] + (1.0 - a) * u[i];
            self.lf[i] = if on[i] { next } else { self.lf[i] };
        }
    }
}

/// On-line zero-rate tracker (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasTracker {
    cfg: TrackerConfig,
    zero: GyroZero,
    detect: Detector,
    /// The speed low-pass's previous value, once a speed was seen.
    v_prev: Option<f64>,
    straight_for: f64,
    /// How long the rate conditions alone have held, s.
    rates_straight_for: f64,
}

impl BiasTracker {
    /// A tracker starting from the zero rates `initial`.
    pub fn new(initial: GyroZero, cfg: TrackerConfig) -> Self {
        BiasTracker {
            cfg,
            zero: initial,
            detect: Detector::new(cfg.fc_detect),
            v_prev: None,
            straight_for: 0.0,
            rates_straight_for: 0.0,
        }
    }

    /// Current zero rates.
    pub fn zero(&self) -> GyroZero {
        self.zero
    }

    /// `true` when the last sample was taken as straight, steady running.
    pub fn learning(&self) -> bool {
        self.straight_for >= self.cfg.hold
    }

    /// `true` when the last sample was taken as straight, upright running
    /// at any speed change: roll and yaw rates averaging to zero, held for
    /// `hold` seconds (module docs, "Straight at any speed").
    pub fn straight_rates(&self) -> bool {
        self.rates_straight_for >= self.cfg.hold
    }

    /// Feed one sample; returns the (possibly updated) zero rates.
    pub fn update(&mut self, s: &CleanSample) -> GyroZero {
        let dt = s.dt;
        let (a, inv_dt) = self.detect.step(dt);
        let d = &mut self.detect;
        let (wx, wz) = (s.gyro_x.unwrap_or(0.0), s.gyro_z.unwrap_or(0.0));
        let v = s.speed.unwrap_or(0.0);
        if s.speed.is_some() && self.v_prev.is_none() {
            // Start the speed low-pass at the first speed, not at zero.
            d.lf[V] = v;
        }
        d.update(
            a,
            [wx - self.zero.x, wz - self.zero.z, v],
            [s.gyro_x.is_some(), s.gyro_z.is_some(), s.speed.is_some()],
        );
        let mut accel_on = false;
        if s.speed.is_some() {
            let vf = d.lf[V];
            if let Some(p) = self.v_prev {
                if inv_dt > 0.0 {
                    accel_on = true;
                    d.lf[ACC] = a * d.lf[ACC] + (1.0 - a) * ((vf - p) * inv_dt);
                }
            }
            self.v_prev = Some(vf);
        }
        let c = &self.cfg;
        let lf = &d.lf;
        let rates = s.gyro_x.is_some()
            && s.gyro_z.is_some()
            && lf[WX].abs() < c.wx_max
            && lf[WZ].abs() < c.wz_max
            && v >= c.speed_min;
        self.rates_straight_for = if rates {
            self.rates_straight_for + dt
        } else {
            0.0
        };
        let straight = rates && accel_on && lf[ACC].abs() < c.accel_max;
        self.straight_for = if straight {
            self.straight_for + dt
        } else {
            0.0
        };
        if self.learning() && c.tau > 0.0 {
            let g = (dt / c.tau).min(1.0);
            let learn = |b: &mut f64, w: Option<f64>| {
                if let Some(w) = w {
                    *b += g * (w - *b);
                }
            };
            learn(&mut self.zero.x, s.gyro_x);
            learn(&mut self.zero.y, s.gyro_y);
            learn(&mut self.zero.z, s.gyro_z);
            learn(&mut self.zero.y45, s.gyro_y45);
            learn(&mut self.zero.z45, s.gyro_z45);
        }
        self.zero
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sin;
    use crate::roll::sample::ImuSample;

    fn straight(t: f64, b: [f64; 3], v: f64) -> CleanSample {
        // Upright straight with a small weave: rates average to zero.
        ImuSample {
            dt: 0.01,
            gyro_x: b[0] + 0.01 * sin(3.0 * t),
            gyro_y: Some(0.005 * sin(7.0 * t)),
            gyro_z: Some(b[2] + 0.005 * sin(2.0 * t)),
            speed: Some(v),
            ..Default::default()
        }
        .clean()
        .with_y(b[1])
    }

    trait WithY {
        fn with_y(self, b: f64) -> Self;
    }
    impl WithY for CleanSample {
        fn with_y(mut self, b: f64) -> Self {
            self.gyro_y = self.gyro_y.map(|w| w + b);
            self
        }
    }

    #[test]
    fn window_mean_removes_a_known_bias() {
        let b = [0.0175, -0.01, 0.02];
        let mut cal = StraightCalibration::new(0.0, 10.0).unwrap();
        let mut k = 0;
        while cal.push(&straight(k as f64 * 0.01, b, 20.0)) {
            k += 1;
        }
        let z = cal.finish().unwrap();
        // The weave terms average to at most 2*amp/(w*T) over T = 10 s.
        assert!((z.x - b[0]).abs() < 2.0 * 0.01 / (3.0 * 10.0));
        assert!((z.y - b[1]).abs() < 2.0 * 0.005 / (7.0 * 10.0));
        assert!((z.z - b[2]).abs() < 2.0 * 0.005 / (2.0 * 10.0));
        assert!(StraightCalibration::new(5.0, 1.0).is_err());
        assert!(StraightCalibration::new(0.0, 1.0)
            .unwrap()
            .finish()
            .is_err());
    }

    #[test]
    fn tracker_learns_on_straights_only() {
        let b = [0.0175, 0.0, 0.0175];
        let mut tr = BiasTracker::new(GyroZero::default(), TrackerConfig::default());
        // 60 s of a steady turn (yaw rate 0.3 rad/s): nothing learnt.
        for k in 0..6000 {
            let mut s = straight(k as f64 * 0.01, b, 20.0);
            s.gyro_z = s.gyro_z.map(|w| w + 0.3);
            tr.update(&s);
        }
        assert_eq!(tr.zero(), GyroZero::default());
        // 150 s straight: after the 2 s hold, 148 s = 4.9 tau of learning, so
        // the remaining error is e^-4.9 = 0.7 % of the bias plus the weave.
        for k in 0..15_000 {
            tr.update(&straight(k as f64 * 0.01, b, 20.0));
        }
        let z = tr.zero();
        assert!((z.x - b[0]).abs() < 0.01 * b[0] + 1e-4, "{}", z.x);
        assert!((z.z - b[2]).abs() < 0.01 * b[2] + 1e-4, "{}", z.z);
    }

    #[test]
    fn straight_rates_hold_through_speed_changes_and_not_in_turns() {
        let b = [0.0, 0.0, 0.0];
        let mut tr = BiasTracker::new(GyroZero::default(), TrackerConfig::default());
        // A straight accelerating at 3 m/s^2 (ten times accel_max) from
        // 20 m/s for 5 s: the rates are straight after the 2 s hold, the
        // zero-rate learning never starts.
        let mut seen = false;
        for k in 0..500 {
            let t = k as f64 * 0.01;
            tr.update(&straight(t, b, 20.0 + 3.0 * t));
            assert!(!tr.learning(), "{t}");
            seen |= tr.straight_rates();
            // Within the hold (less a sample's rounding) nothing is straight.
            assert!(t >= 1.99 || !tr.straight_rates(), "{t}");
        }
        assert!(seen && tr.straight_rates());
        // A turn at 0.3 rad/s (ten times wz_max) ends it within the
        // detector's low-pass (time constant 1/(2 pi 0.5 Hz) = 0.32 s: the
        // filtered rate passes 0.03 after 0.32 ln(1/0.9) = 0.03 s).
        for k in 0..50 {
            let mut s = straight(k as f64 * 0.01, b, 35.0);
            s.gyro_z = s.gyro_z.map(|w| w + 0.3);
            tr.update(&s);
        }
        assert!(!tr.straight_rates());
    }
}
