//! Online calibration of the drive-torque channel against the longitudinal
//! accelerometer: a torque offset and a gain (which also absorbs the
//! unknown payload), found from the data, without a level straight.
//!
//! **Why.** The torque-based slope reads every error of the longitudinal
//! force balance as slope. With the preset's mass `M` but a true mass
//! `M' = M + p` and a torque channel `T = (1 + s) T_true + b`, the slope
//! ratio of [`crate::observer::slope`] is off by
//! `(p/M - s) (sin sigma + Crr + vx'/g) - b / (Re M g)`: on a 10 % grade a
//! 150 kg payload in a 1400 kg car is 0.6 deg, a 12 N m offset 0.17 deg
//! (measured on `tune`, `examples/car_decompose.rs`: the payload is most of
//! the levant error on hills and mixed roads, the torque channel on banked
//! ones).
//!
//! **Measurement equation.** An accelerometer on the body reads the specific
//! force, i.e. every force but gravity per unit mass. Body equation
//! `M' vx' = Fx - D - M' g (sin sigma + Crr cos sigma)` and summed wheel
//! equation `Fx = (T_true - 4 Jw omega') / Re` give
//!
//! ```text
//! acc_x = vx' + g sin sigma = (T_true/Re - D(v) - k vx') / M' - g Crr cos sigma,   k = 4 Jw / Re^2
//! ```
//!
//! The slope cancels: the accelerometer and the torque agree about the
//! force balance whatever the road does. With the nominal regressor
//! `x = (T/Re - D(v) - k vx') / M` (m/s^2, the specific force the preset
//! predicts from the measured torque; `vx'` from the slope cascade) and the
//! measurement `y = acc_x + g Crr` (`cos sigma = 1` costs
//! `Crr sigma^2 / 2`, 7e-5 m/s^2 at 12 %):
//!
//! ```text
//! y = a x + c + n,      a = M / ((1 + s) M'),   c = -a b / (Re M)
//! a' = w_a,  c' = w_c                           (slow random walks)
//! ```
//!
//! (exact but for the torque scale `s` acting on `D + k vx'` too, 2 % of
//! a small term), a linear Kalman filter on `theta = [a, c]` with
//! `H = [x, 1]`, prior `a = 1`, `c = 0`.
//!
//! **Observability.** The information about `theta` over a stretch is
//! `sum H^T H / R = sum [x^2 x; x 1] / R`, singular only if `x` is
//! constant throughout: `a` and `c` separate as soon as the tractive force
//! varies (a grade change, a speed change). On a stretch of constant force
//! only `a x + c` at that `x` is observed, which is exactly what the slope
//! needs there. The accelerometer's own zero must be known: it comes from
//! [`crate::observer::roll_source::StraightZero`] as for every other method,
//! and an accelerometer bias left in it goes into `c` (`b_a / g` of slope,
//! as for the accelerometer baseline). A torque offset and an accelerometer
//! bias are indistinguishable from these two sensors (both constant).
//!
//! **Use.** The cascade is then given the torque that makes its nominal
//! model predict the calibrated specific force,
//! `T_eff = Re (M (a x + c) + D(v) + k vx')`, so its `u` carries the corrected
//! drive and its slope state only the slope. This keeps the torque's high
//! frequencies (no accelerometer noise, no suspension pitch in transients)
//! and takes the accelerometer's low frequencies.

use super::model::CarModel;

/// Noise settings of the [`TorqueCalibration`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueCalTuning {
    /// Measurement noise of `y - a x - c` per sample, m/s^2 (1 sigma):
    /// sensor noise plus the unmodelled (tyre slip, driveline) per sample.
    pub r: f64,
    /// Random walk of the gain `a`, 1/sqrt(s).
    pub q_gain: f64,
    /// Random walk of the offset `c`, m/s^2/sqrt(s).
    pub q_offset: f64,
    /// Prior 1 sigma of the gain (payload to ~25 % of the mass, 2 % scale).
    pub gain_sigma: f64,
    /// Prior 1 sigma of the offset, m/s^2 (20 N m on a 1200 kg car
    /// through 0.3 m is 0.055 m/s^2).
    pub offset_sigma: f64,
    /// Body pitch on the suspension per unit longitudinal specific force,
    /// rad per g (nose up when driving). The accelerometer sits on the
    /// sprung body, so it reads `acc_x = f + g sin(theta_b) ~ f (1 + G_p)`
    /// with `theta_b = G_p f / g`: without this the calibration would
    /// learn the squat into the gain and give `G_p f / g` of slope back
    /// (0.2 deg climbing a 10 % grade at 2 deg/g). A population-typical
    /// value, not this car's: passenger cars are 1-3 deg/g.
    pub pitch_gradient: f64,
}

impl Default for TorqueCalTuning {
    // Tuned: bench car --split tune --draws 20 (2026-12-24, on the
    // simulator before side slip and suspension; not re-checked since, `cargo run
    // --release -p leanest-eval --example car_decompose -- walk 20 levant
    // 0.1 1 10`): levant slope RMSE median hills / banked / mixed 0.103 /
    // 0.074 / 0.092 deg with both walks x0.1, 0.102 / 0.074 / 0.092 at
    // these, 0.101 / 0.075 / 0.092 x10: flat over two decades, kept. `r`
    // only scales the walks' memory with them; the priors are the drawn
    // ranges' sizes, not tuned.
    fn default() -> Self {
        TorqueCalTuning {
            r: 0.1,
            q_gain: 1e-3,
            q_offset: 5e-4,
            gain_sigma: 0.25,
            offset_sigma: 0.1,
            pitch_gradient: PITCH_GRADIENT,
        }
    }
}

/// Default [`TorqueCalTuning::pitch_gradient`]: 2 deg/g, the middle of the
/// 1-3 deg/g passenger-car range (`docs/populations.md`).
// Tuned: bench car --split tune --draws 20 (2026-12-24, simulator with
// suspension pitch): levant slope RMSE median hills / banked / mixed
// 0.208 / 0.132 / 0.179 deg at 0, 0.125 / 0.121 / 0.122 at 2 deg/g,
// 0.121 / 0.119 / 0.121 at 3 deg/g; the range's middle is kept, since 3
// gains under 0.005 deg and a real car may sit anywhere in the range.
pub const PITCH_GRADIENT: f64 = 2.0 * core::f64::consts::PI / 180.0;

/// Torque gain and offset from the accelerometer (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueCalibration {
    model: CarModel,
    tuning: TorqueCalTuning,
    theta: [f64; 2],
    p: [[f64; 2]; 2],
}

impl TorqueCalibration {
    /// Calibration for `model` (its mass is the nominal `M`) with `tuning`.
    pub fn new(model: CarModel, tuning: TorqueCalTuning) -> Self {
        let (sa, sc) = (tuning.gain_sigma, tuning.offset_sigma);
        TorqueCalibration {
            model,
            tuning,
            theta: [1.0, 0.0],
            p: [[sa * sa, 0.0], [0.0, sc * sc]],
        }
    }

    /// The gain `a` and offset `c` (m/s^2) found so far.
    pub fn params(&self) -> (f64, f64) {
        (self.theta[0], self.theta[1])
    }

    /// The covariance of `[a, c]` (units of [`TorqueCalibration::params`]).
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        self.p
    }

    /// `k = 4 Jw / Re^2`, kg.
    fn spin_mass(&self) -> f64 {
        let m = &self.model;
        4.0 * m.wheel_inertia / (m.wheel_radius * m.wheel_radius)
    }

    /// The regressor `x = (T/Re - D(v) - k vx') / M`, m/s^2.
    fn regressor(&self, torque: f64, speed: f64, accel: f64) -> f64 {
        let m = &self.model;
        (torque / m.wheel_radius - m.drag(speed) - self.spin_mass() * accel) / m.mass
    }

    /// Learn from one sample: torque `torque` (N m), calibrated `acc_x`
    /// (m/s^2), speed (m/s) and the cascade's `accel` `vx'` (m/s^2),
    /// `dt` s after the previous one. Non-finite inputs only let the random
    /// walks grow.
    pub fn learn(&mut self, torque: f64, acc_x: f64, speed: f64, accel: f64, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let t = &self.tuning;
        let h = dt.min(0.1);
        self.p[0][0] += t.q_gain * t.q_gain * h;
        self.p[1][1] += t.q_offset * t.q_offset * h;
        let x = self.regressor(torque, speed, accel);
        let y = acc_x / (1.0 + t.pitch_gradient) + self.model.rolling_resistance * crate::G;
        if !(x.is_finite() && y.is_finite()) {
            return;
        }
        let hv = [x, 1.0];
        let ph = [
            self.p[0][0] * hv[0] + self.p[0][1],
            self.p[1][0] * hv[0] + self.p[1][1],
        ];
        let s = hv[0] * ph[0] + ph[1] + t.r * t.r;
        if !(s.is_finite() && s > 0.0) {
            return;
        }
        let innov = y - (self.theta[0] * x + self.theta[1]);
        let kg = [ph[0] / s, ph[1] / s];
        let (th, p) = (self.theta, self.p);
        for (i, k) in kg.iter().enumerate() {
            self.theta[i] += k * innov;
            // P - K (H P), with H P = ph^T (P symmetric).
            for (pij, phj) in self.p[i].iter_mut().zip(ph) {
                *pij -= k * phj;
            }
        }
        let sym = 0.5 * (self.p[0][1] + self.p[1][0]);
        self.p[0][1] = sym;
        self.p[1][0] = sym;
        if !self.theta.iter().all(|v| v.is_finite()) || self.p[0][0] < 0.0 || self.p[1][1] < 0.0 {
            (self.theta, self.p) = (th, p);
        }
    }

    /// The torque that makes the nominal model predict the calibrated
    /// specific force at speed `speed` (m/s) and acceleration `accel`
    /// (m/s^2, the cascade's last), `T_eff = Re (M (a x + c) + D(v) + k
    /// vx')`, N m.
    pub fn corrected(&self, torque: f64, speed: f64, accel: f64) -> f64 {
        let m = &self.model;
        let x = self.regressor(torque, speed, accel);
        let f =
            m.mass * (self.theta[0] * x + self.theta[1]) + m.drag(speed) + self.spin_mass() * accel;
        let te = m.wheel_radius * f;
        if te.is_finite() {
            te
        } else {
            torque
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::tests::bmw;
    use crate::G;

    /// A car heavier than its model by `payload` with a torque channel
    /// `(1 + scale) T + bias`, driven with a varying force over a varying
    /// grade: exact torque readings, and an accelerometer on a body that
    /// squats by the default [`PITCH_GRADIENT`] (its steady pitch).
    fn drive(cal: &mut TorqueCalibration, payload: f64, scale: f64, bias: f64, varying: bool) {
        let m = bmw();
        let mt = CarModel {
            mass: m.mass + payload,
            ..m
        };
        let k = 4.0 * m.wheel_inertia / (m.wheel_radius * m.wheel_radius);
        let dt = 0.01;
        for i in 0..60_000 {
            let t = i as f64 * dt;
            let (v, dv) = if varying {
                (20.0 + 3.0 * (0.2 * t).sin(), 0.6 * (0.2 * t).cos())
            } else {
                (20.0, 0.0)
            };
            let sigma = 0.06 * (0.05 * t).sin();
            let grade = sigma.sin() + m.rolling_resistance * sigma.cos();
            // Me' v' = T/Re - D - M' g grade, Me' = M' + k.
            let t_true = m.wheel_radius * ((mt.mass + k) * dv + m.drag(v) + mt.mass * G * grade);
            // The body's pitch `theta_b = G_p f / g` on top of the road's
            // slope: `acc_x = f cos(theta_b) + g cos(sigma) sin(theta_b)`,
            // which is `f (1 + G_p)` to second order in the angles.
            let f = dv + G * sigma.sin();
            let theta_b = PITCH_GRADIENT * f / G;
            let acc_x = f * theta_b.cos() + G * sigma.cos() * theta_b.sin();
            cal.learn((1.0 + scale) * t_true + bias, acc_x, v, dv, dt);
        }
    }

    #[test]
    fn payload_and_torque_offset_are_found_where_the_force_varies() {
        let m = bmw();
        let mut cal = TorqueCalibration::new(m, TorqueCalTuning::default());
        let (payload, scale, bias) = (200.0, 0.02, 15.0);
        drive(&mut cal, payload, scale, bias, true);
        let (a, c) = cal.params();
        let a_true = m.mass / ((1.0 + scale) * (m.mass + payload));
        let c_true = -a_true * bias / (m.wheel_radius * m.mass);
        // Exact data, no noise: the model's one approximation is the torque
        // scale acting on `D + k vx'` as well, which lands in the offset:
        // `s D(20 m/s) / M` = 0.0026 m/s^2. The neglected cos(sigma) of the
        // rolling resistance (<= 2e-5 m/s^2) is far smaller. 0.2 % of the
        // gain and 4e-3 m/s^2 of the offset are far below the 17 % and
        // 0.04 m/s^2 the calibration removes.
        assert!((a - a_true).abs() < 2e-3, "a {a} vs {a_true}");
        assert!((c - c_true).abs() < 4e-3, "c {c} vs {c_true}");
        // The corrected torque is what the nominal model needs: at a speed
        // driven (the scale on the drag is then learnt too), T_eff / Re - D
        // - k vx' over the nominal mass is the true specific force plus
        // g Crr, to 2e-3 m/s^2 (0.01 deg of slope).
        let (v, t_true, dv) = (20.0, 600.0, 0.4);
        let k = 4.0 * m.wheel_inertia / (m.wheel_radius * m.wheel_radius);
        let te = cal.corrected((1.0 + scale) * t_true + bias, v, dv);
        let want = (t_true / m.wheel_radius - m.drag(v) - k * dv) / (m.mass + payload);
        let got = (te / m.wheel_radius - m.drag(v) - k * dv) / m.mass;
        assert!((got - want).abs() < 2e-3, "{got} vs {want}");
    }

    #[test]
    fn at_constant_speed_the_forces_driven_are_predicted() {
        let m = bmw();
        let mut cal = TorqueCalibration::new(m, TorqueCalTuning::default());
        // Constant speed on a slowly varying grade: the force does vary
        // with the grade, but little; the prediction at the forces driven
        // must be right whatever a and c split into.
        drive(&mut cal, 250.0, 0.0, 20.0, false);
        let mt_mass = m.mass + 250.0;
        for sigma in [-0.05f64, 0.0, 0.05] {
            let grade = sigma.sin() + m.rolling_resistance * sigma.cos();
            let t_true = m.wheel_radius * (m.drag(20.0) + mt_mass * G * grade);
            let te = cal.corrected(t_true + 20.0, 20.0, 0.0);
            let want = (t_true / m.wheel_radius - m.drag(20.0)) / mt_mass;
            let got = (te / m.wheel_radius - m.drag(20.0)) / m.mass;
            // 2e-3 m/s^2 is 0.01 deg of slope.
            assert!((got - want).abs() < 2e-3, "sigma {sigma}: {got} vs {want}");
        }
    }

    #[test]
    fn bad_samples_change_nothing_but_the_walks() {
        let m = bmw();
        let mut cal = TorqueCalibration::new(m, TorqueCalTuning::default());
        let before = cal.params();
        cal.learn(f64::NAN, 0.1, 20.0, 0.0, 0.01);
        cal.learn(300.0, f64::NAN, 20.0, 0.0, 0.01);
        cal.learn(300.0, 0.1, 20.0, 0.0, f64::NAN);
        assert_eq!(cal.params(), before);
        assert!(cal.corrected(f64::NAN, 20.0, 0.0).is_nan());
    }
}
