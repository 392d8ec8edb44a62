//! Baseline: an extended Kalman filter for slope and mass in the style of
//! Lingman & Schmidtbauer (2002): speed measured, driving force known from
//! the torque, slope and (inverse) mass as random-walk states.
//!
//! State `x = [v, sigma, mu]` with `mu = 1 / Me`, `Me = M + 4 Jw / Re^2` the
//! mass with the wheels' spin inertia. Summing wheel and body equations
//! (`Fx` eliminated, `M = 1/mu - 4 Jw / Re^2`):
//!
//! ```text
//! v'     = mu (Tf/Re - D(v)) - (1 - k mu) g (sin sigma + Crr cos sigma),   k = 4 Jw / Re^2
//! sigma' = w_sigma,   mu' = w_mu                       (random walks)
//! y      = v + n                                        (Re x mean wheel speed)
//! ```
//!
//! Euler prediction `x+ = x + dt f(x)`, `P+ = F P F^T + Q dt`, with the
//! Jacobian `F = I + dt A`:
//!
//! ```text
//! A[0][0] = -mu rho Cx A |v|
//! A[0][1] = -(1 - k mu) g (cos sigma - Crr sin sigma)
//! A[0][2] = Tf/Re - D(v) + k g (sin sigma + Crr cos sigma)
//! ```
//!
//! Update with `H = [1 0 0]`: `S = P00 + R`, `K = P[.][0] / S`,
//! `x += K (y - v)`, `P -= K P[0][.]`. Three states, written out by hand.

use super::model::CarModel;
use crate::math::{cos, fabs, sin};

/// Process and measurement noise of the [`KalmanSlope`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanTuning {
    /// Speed model error, (m/s^2)^2 s.
    pub q_v: f64,
    /// Slope random walk, rad^2/s.
    pub q_slope: f64,
    /// Inverse-mass random walk, (1/kg)^2/s.
    pub q_mu: f64,
    /// Speed measurement variance, (m/s)^2.
    pub r_v: f64,
    /// Initial relative mass uncertainty (1 sigma).
    pub mass_sigma: f64,
}

impl Default for KalmanTuning {
    fn default() -> Self {
        KalmanTuning {
            q_v: 0.05 * 0.05,
            q_slope: 0.01 * 0.01,
            q_mu: 1e-12,
            r_v: 0.01 * 0.01,
            mass_sigma: 0.1,
        }
    }
}

/// Slope-and-mass EKF (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanSlope {
    model: CarModel,
    tuning: KalmanTuning,
    k: f64,
    x: [f64; 3],
    p: [[f64; 3]; 3],
    started: bool,
}

impl KalmanSlope {
    /// Filter for `model` (its mass is the initial guess) with `tuning`.
    pub fn new(model: CarModel, tuning: KalmanTuning) -> Self {
        let re = model.wheel_radius;
        let k = 4.0 * model.wheel_inertia / (re * re);
        let mu = 1.0 / (model.mass + k);
        let sm = tuning.mass_sigma * mu;
        KalmanSlope {
            model,
            tuning,
            k,
            x: [0.0, 0.0, mu],
            p: [
                [1.0, 0.0, 0.0],
                [0.0, 0.05 * 0.05, 0.0],
                [0.0, 0.0, sm * sm],
            ],
            started: false,
        }
    }

    /// Start from a given (possibly wrong) slope.
    pub fn with_slope(mut self, slope: f64) -> Self {
        if slope.is_finite() {
            self.x[1] = slope;
        }
        self
    }

    /// Restart the speed state at the measurement `vx` after a stretch the
    /// filter could not trust (lock, spin, lost wheels): slope and mass
    /// carry on, the speed's variance becomes the measurement's and its
    /// correlations are dropped (the old speed says nothing now).
    pub fn resync_speed(&mut self, vx: f64) {
        if !vx.is_finite() {
            return;
        }
        self.x[0] = vx;
        for i in 0..3 {
            self.p[0][i] = 0.0;
            self.p[i][0] = 0.0;
        }
        self.p[0][0] = self.tuning.r_v;
        self.started = true;
    }

    /// Skip a sample the model cannot explain: the state is held, the
    /// random walks of slope and mass go on growing their variances
    /// (`P11 += q_slope dt`, `P22 += q_mu dt`).
    pub fn hold(&mut self, dt: f64) {
        if dt.is_finite() && dt > 0.0 {
            let h = dt.min(0.1);
            self.p[1][1] += self.tuning.q_slope * h;
            self.p[2][2] += self.tuning.q_mu * h;
        }
    }

    /// Standard deviation of the slope estimate, `sqrt(P11)`, rad.
    pub fn slope_sigma(&self) -> f64 {
        crate::math::sqrt(self.p[1][1].max(0.0))
    }

    /// Estimated slope, rad.
    pub fn slope(&self) -> f64 {
        self.x[1]
    }
    /// Estimated speed, m/s.
    pub fn speed(&self) -> f64 {
        self.x[0]
    }
    /// Estimated total mass `1/mu - 4 Jw / Re^2`, kg.
    pub fn mass(&self) -> f64 {
        1.0 / self.x[2] - self.k
    }

    /// `v'` of the model at the current state with torque `tf`.
    pub fn accel(&self, tf: f64) -> f64 {
        let m = &self.model;
        let [v, s, mu] = self.x;
        let grade = sin(s) + m.rolling_resistance * cos(s);
        mu * (tf / m.wheel_radius - m.drag(v)) - (1.0 - self.k * mu) * crate::G * grade
    }

    /// Predict over `dt` with torque `tf`, then correct with speed `vx`
    /// (NaN: predict only). A step that would produce a non-finite state is
    /// dropped (state and covariance held).
    pub fn update(&mut self, vx: f64, tf: f64, dt: f64) -> f64 {
        if !self.started {
            if vx.is_finite() {
                self.x[0] = vx;
                self.p[0][0] = self.tuning.r_v;
                self.started = true;
            }
            return self.x[1];
        }
        if !(dt.is_finite() && dt > 0.0 && tf.is_finite()) {
            return self.x[1];
        }
        let (x0, p0) = (self.x, self.p);
        self.predict(tf, dt.min(0.1));
        if vx.is_finite() {
            self.correct(vx);
        }
        let ok = self.x.iter().all(|v| v.is_finite())
            && self.p.iter().flatten().all(|v| v.is_finite())
            && self.x[2] > 0.0;
        if !ok {
            (self.x, self.p) = (x0, p0);
        }
        self.x[1]
    }

    // Index loops read like the matrix algebra they implement.
    #[allow(clippy::needless_range_loop)]
    fn predict(&mut self, tf: f64, dt: f64) {
        let m = &self.model;
        let [v, s, mu] = self.x;
        let g = crate::G;
        let crr = m.rolling_resistance;
        let grade = sin(s) + crr * cos(s);
        let a00 = -mu * m.air_density * m.drag_area * fabs(v);
        let a01 = -(1.0 - self.k * mu) * g * (cos(s) - crr * sin(s));
        let a02 = tf / m.wheel_radius - m.drag(v) + self.k * g * grade;
        self.x[0] += dt * self.accel(tf);
        // F = I + dt A, A nonzero only in row 0.
        let f0 = [1.0 + dt * a00, dt * a01, dt * a02];
        let p = self.p;
        // F P: row 0 mixes, rows 1, 2 unchanged.
        let mut fp = p;
        for (j, fpj) in fp[0].iter_mut().enumerate() {
            *fpj = f0[0] * p[0][j] + f0[1] * p[1][j] + f0[2] * p[2][j];
        }
        // (F P) F^T: column 0 mixes.
        let mut n = fp;
        for row in n.iter_mut() {
            let c0 = f0[0] * row[0] + f0[1] * row[1] + f0[2] * row[2];
            row[0] = c0;
        }
        let t = &self.tuning;
        n[0][0] += t.q_v * dt;
        n[1][1] += t.q_slope * dt;
        n[2][2] += t.q_mu * dt;
        // Keep P symmetric against round-off.
        for i in 0..3 {
            for j in 0..i {
                let a = 0.5 * (n[i][j] + n[j][i]);
                n[i][j] = a;
                n[j][i] = a;
            }
        }
        self.p = n;
    }

    #[allow(clippy::needless_range_loop)]
    fn correct(&mut self, vx: f64) {
        let s = self.p[0][0] + self.tuning.r_v;
        if s.is_nan() || s <= 0.0 {
            return;
        }
        let k = [self.p[0][0] / s, self.p[1][0] / s, self.p[2][0] / s];
        let innov = vx - self.x[0];
        let row0 = self.p[0];
        for i in 0..3 {
            self.x[i] += k[i] * innov;
            for j in 0..3 {
                self.p[i][j] -= k[i] * row0[j];
            }
        }
    }
}
