//! The car's lateral velocity `v beta` from a single-track model, for the
//! roll source's lateral kinematics.
//!
//! **Why.** The lateral specific force at the centre of gravity, in body
//! axes, is the rate of the lateral velocity plus the centripetal term:
//! `ay_s = (v beta)' + v r - g cos(sigma) sin(phi)` (side slip `beta > 0`
//! with the velocity to the right of the nose; `(v beta)' = v beta' + v' beta`).
//! Dropping `(v beta)'` reads it as roll: `(v beta)' / g` rad while the
//! slip builds at a curve's entry and decays at its exit (measured on
//! `tune`, `car_bank_decompose`: giving the roll source the true
//! `(v beta)'` took the levant bank RMSE median from 0.356 to 0.188 deg on
//! `car-banked` and from 0.335 to 0.214 on `car-mixed`).
//!
//! **Model.** Linear single-track (bicycle) car, rear axle `lr` behind the
//! centre of gravity, rear cornering stiffness `Cr = kr Fzr` with `Fzr =
//! M g lf / L` the rear axle's static load and `kr` its cornering
//! coefficient (1/rad). In steady cornering at curvature `kappa` the rear
//! axle carries `M v^2 kappa lf / L` with slip angle `lr kappa - beta`, so
//!
//! ```text
//! beta = kappa (lr - M lf v^2 / (L Cr)) = kappa (lr - v^2 / (kr g))
//! ```
//!
//! (the mass and `lf` cancel for a linear tyre; with the load-sensitive
//! tyre `kr` falls with the axle load, so the payload enters through it;
//! a car's tyres are not known, so [`TYPICAL_REAR_CORNERING`] is used). With
//! `kappa = r / v` (yaw rate `r`), `v beta = r (lr - v^2 / (kr g))`.
//! The slip's own dynamics are a damped oscillator at `sqrt(Cr L / Iz)` ~ 10
//! rad/s (`leanest_sim::car::lateral`): the quasi-steady `v beta` is passed
//! through a first-order lag at [`SLIP_BANDWIDTH`] before it is
//! differentiated, which both follows that response and keeps the yaw
//! gyro's white noise out of the derivative. Load transfer, which lowers
//! `Cr` in a hard corner, and the tyres' nonlinearity are not modelled.

use super::model::CarModel;
use crate::math::exp;

/// Bandwidth of the lag on the quasi-steady lateral velocity, rad/s: the
/// natural frequency `sqrt(Cr L / Iz)` of the side slip's oscillator for a
/// passenger car (about 10 rad/s; assumed, not tuned).
pub const SLIP_BANDWIDTH: f64 = 10.0;

/// Rear cornering coefficient `kr` a car's model gets when its tyres' is
/// not known, 1/rad: population-typical, not any one car's (passenger-car
/// radials have 11-17 /rad, Gillespie, *Fundamentals of Vehicle
/// Dynamics*, 1992, ch. 6).
// Tuned: bench car --split tune --draws 20 (2026-12-24, `cargo run
// --release -p leanest-eval --example car_bank_decompose -- kr 20 levant
// 10 12 14 16 18`, every car with its own drawn tyre): levant bank RMSE
// median / p95, hills / banked / mixed, deg: 10: 0.030 / 0.054, 0.193 /
// 0.626, 0.215 / 0.387; 12 (this): 0.029 / 0.054, 0.184 / 0.630, 0.200 /
// 0.373; 14: 0.029 / 0.054, 0.185 / 0.643, 0.200 / 0.376; 16: 0.029 /
// 0.053, 0.196 / 0.659, 0.206 / 0.383; 18: 0.029 / 0.054, 0.221 / 0.674,
// 0.215 / 0.395. 12 and 14 are a tie on the medians; 12 has the lower p95.
pub const TYPICAL_REAR_CORNERING: f64 = 12.0;

/// Rate of the lateral velocity `(v beta)'` from the steady-state
/// single-track model (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralVelocity {
    rear_arm: f64,
    rear_cornering: f64,
    vy: f64,
    rate: f64,
    started: bool,
}

impl LateralVelocity {
    /// For `model`'s `cg_to_rear` and `rear_cornering` (a zero or invalid
    /// cornering coefficient: no side slip, the rate stays 0).
    pub fn new(model: &CarModel) -> Self {
        LateralVelocity {
            rear_arm: model.cg_to_rear,
            rear_cornering: model.rear_cornering,
            vy: 0.0,
            rate: 0.0,
            started: false,
        }
    }

    /// The steady-state `v beta = r (lr - v^2 / (kr g))`, m/s, or NaN
    /// without a model or with a missing input.
    pub fn steady(&self, speed: f64, yaw_rate: f64) -> f64 {
        let kr = self.rear_cornering;
        if !(kr.is_finite() && kr > 0.0 && self.rear_arm.is_finite()) {
            return f64::NAN;
        }
        yaw_rate * (self.rear_arm - speed * speed / (kr * crate::G))
    }

    /// One step; returns `(v beta)'`, m/s^2 (0 without a model or while
    /// an input is missing).
    pub fn update(&mut self, speed: f64, yaw_rate: f64, dt: f64) -> f64 {
        let target = self.steady(speed, yaw_rate);
        if !target.is_finite() {
            // Not held: a held rate would keep tilting the roll source for
            // as long as the yaw rate or the speed is missing. Restarted
            // at the first good sample: the lag's jump to a target that
            // moved meanwhile is no rate the accelerometer saw.
            self.rate = 0.0;
            self.started = false;
            return 0.0;
        }
        if !self.started {
            self.vy = target;
            self.started = true;
            return self.rate;
        }
        if !(dt.is_finite() && dt > 0.0) {
            return self.rate;
        }
        let a = exp(-SLIP_BANDWIDTH * dt);
        let vy = a * self.vy + (1.0 - a) * target;
        self.rate = (vy - self.vy) / dt;
        self.vy = vy;
        self.rate
    }

    /// The lagged lateral velocity `v beta`, m/s.
    pub fn lateral_velocity(&self) -> f64 {
        self.vy
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::tests::bmw;

    /// Steady state: the sign change at `v^2 = lr kr g`, and the rate of a
    /// yaw-rate ramp after the lag has settled.
    #[test]
    fn steady_slip_and_its_rate_follow_the_single_track_model() {
        let m = bmw();
        let lv = LateralVelocity::new(&m);
        let v0 = (m.cg_to_rear * m.rear_cornering * crate::G).sqrt();
        assert!(lv.steady(v0, 0.2).abs() < 1e-12);
        assert!(lv.steady(0.5 * v0, 0.2) > 0.0);
        assert!(lv.steady(2.0 * v0, 0.2) < 0.0);
        // r = c t at constant v: (v beta)' = c (lr - v^2 / (kr g)) once
        // the lag's transient (time constant 0.1 s) has gone.
        let (v, c, dt) = (20.0, 0.05, 0.01);
        let mut lv = LateralVelocity::new(&m);
        let mut rate = 0.0;
        for k in 0..300 {
            rate = lv.update(v, c * k as f64 * dt, dt);
        }
        let want = c * (m.cg_to_rear - v * v / (m.rear_cornering * crate::G));
        assert!((rate - want).abs() < 1e-3 * want.abs(), "{rate} vs {want}");
    }

    /// A curve entry on a level road with a rigid body (`phi = 0`): the
    /// yaw rate ramps up over 2 s at 25 m/s and the lateral velocity follows
    /// the single-track steady state through the 10 rad/s lag, so the
    /// accelerometer reads `ay = (v beta)' + v r`. With the side slip the
    /// roll source stays level to rounding; without it, it reads about
    /// `(v beta)' / g` = 1.2 deg (`r' = 0.0625`, `lr - v^2/(kr g) = -3.39 m`)
    /// through its 0.3 Hz low-pass.
    #[test]
    fn roll_source_with_side_slip_stays_level_through_a_curve_entry() {
        use crate::observer::roll_source::AbsoluteRoll;
        let m = bmw();
        let (v, dt) = (25.0, 0.01);
        let mut truth = LateralVelocity::new(&m);
        let mut with = AbsoluteRoll::new(0.3).with_side_slip(&m);
        let mut without = AbsoluteRoll::new(0.3);
        let (mut worst_with, mut worst_without) = (0.0f64, 0.0f64);
        for k in 0..600 {
            let t = k as f64 * dt;
            let r = 0.125 * (t / 2.0).min(1.0);
            let ay = truth.update(v, r, dt) + v * r;
            worst_with = worst_with.max(with.update(0.0, r, ay, v, 0.0, dt).abs());
            worst_without = worst_without.max(without.update(0.0, r, ay, v, 0.0, dt).abs());
        }
        assert!(worst_with < 1e-9, "{worst_with}");
        let w = worst_without.to_degrees();
        assert!((1.0..1.3).contains(&w), "{w}");
    }

    #[test]
    fn no_cornering_coefficient_means_no_slip() {
        let m = CarModel {
            rear_cornering: 0.0,
            ..bmw()
        };
        let mut lv = LateralVelocity::new(&m);
        for k in 0..10 {
            assert_eq!(lv.update(20.0, 0.01 * k as f64, 0.01), 0.0);
        }
    }
}
