//! The body's roll gradient, learnt from the drive itself.
//!
//! **Why.** The bank estimator ([`crate::observer::bank`]) takes the
//! suspension's roll out of the body's absolute roll with the roll model
//! `Kr rho = -Ms h ay_s` (steady part), so `chi = phi + k ay_s` with the
//! roll compliance `k = Ms h / Kr` (rad per m/s^2). `k` is the car's steady
//! roll gradient: with `G` the body roll per g of lateral acceleration `a_lat` (rad/g,
//! `Kr = Ms g h (1 + 1/G)`), `k = G / (g (1 + G))`. A model's `k` that is
//! off by `dk` reads `dk ay_s` of suspension roll as bank, 0.5 deg at 0.3 g
//! for 2 deg/g. The payload and the springs fitted move `G` by that much
//! (`docs/populations.md`: 3-7 deg/g unladen, up to about 9.6 with 300 kg).
//!
//! **What separates them.** Body roll `phi = chi_c + rho`: the road's bank
//! under the car plus the suspension's roll. The suspension rolls under the
//! specific force at the roll axis, `rho = -k ay_s` with `ay_s = a_lat -
//! g sin(phi)`, and the lateral acceleration `a_lat = v r + (v beta)'` is
//! kinematic (yaw gyro and speed, with the single-track side slip of
//! [`crate::observer::side_slip`]). Solving for `rho` (small angles),
//! `rho = -G (a_lat - g chi_c) / g`, so
//!
//! ```text
//! phi  = (1 + G) chi_c - G a_lat / g
//! phi' = (1 + G) chi_c' - G a_lat' / g          (quasi-static)
//! ```
//!
//! (the body's roll mode at 10-16 rad/s is far above the second-scale
//! changes used here). The regressor must be `a_lat`, not the accelerometer:
//! `ay_s` also carries `-g` times every roll of the body, the road's own
//! unevenness included, and a regression of `phi'` on `ay_s'` finds that
//! `1/g` instead of `k`.
//!
//! The bank is a property of the road: it changes with distance, where the
//! road's curvature changes (superelevation runs out on the curve's
//! transitions), and not with speed. The suspension's roll follows
//! `a_lat`, which also changes with speed at constant curvature (`a_lat =
//! v^2 kappa`: braking or accelerating through a curve). **Assumption:**
//! where the curvature `kappa = r / v` is constant, so is the bank,
//! `chi_c' = 0` (the road's unevenness is left as noise, uncorrelated with
//! `a_lat'`), and there `phi' = b + G x` with `x = -a_lat' / g`, a line
//! with one unknown slope `G` (and `b`, a residual roll-gyro offset left
//! after the opening straight's zero). So `[G, b]` is a linear
//! least-squares fit of `y = phi'` on `x` over the samples where
//! `|dkappa/ds|` has stayed below [`CURVATURE_RATE_GATE`] for
//! [`GATE_HOLD`] s, recursive in information form with a Gaussian prior
//! (the model's own `G0`, sigma [`PRIOR_SIGMA_DEG`] deg/g; `b0 = 0`, sigma
//! [`PRIOR_BIAS_SIGMA`]):
//!
//! ```text
//! I = diag(1/s_G^2, 1/s_b^2) + sum [x^2, x; x, 1] dt / q
//! I [G, b]^T = [G0 / s_G^2, 0]^T + sum [x y, y] dt / q
//! ```
//!
//! with `q` the density of what the line does not explain, (rad/s)^2 s
//! ([`Tuning::roll_gradient_noise`](crate::observer::Tuning)). The result
//! is clamped to [`GRADIENT_RANGE_DEG`], and the bank estimator takes `k =
//! G / (g (1 + G))`. Both `x` and `y` pass through the same first-order
//! low-pass at [`FILTER_HZ`] (the derivative of the filtered `a_lat` is the
//! filtered derivative, so the line is unchanged); the gate's hold is
//! three of its time constants, so a transition's `chi_c'` has decayed to
//! `exp(-3)` of itself before a sample counts.
//!
//! **When it learns nothing.** At constant speed the curvature and the
//! speed-scaled lateral force change together, so `ay_s'` is nonzero only
//! where `kappa` changes, and the gate shuts there: `x = 0` in every gated
//! sample and `k` stays at the prior. A ramp of the bank that coincides
//! with the curvature's ramp cannot be told from the suspension's roll
//! (one equation per curve for two unknowns); only a speed change inside a
//! curve can.

use super::model::CarModel;
use super::side_slip::LateralVelocity;
use crate::math::{exp, fabs};

/// Bounds on the steady roll gradient the estimate may take, deg/g: the
/// populations' 3-7 deg/g unladen (Gillespie, *Fundamentals of Vehicle
/// Dynamics*, 1992, ch. 8), up to about 9.6 with their 300 kg payload on
/// the lightest sprung mass, with a margin each side.
pub const GRADIENT_RANGE_DEG: (f64, f64) = (2.0, 12.0);

/// The prior gradient the observers start from when a car's own is not
/// known, deg/g: the populations' laden middle (3-7 deg/g unladen plus
/// the payload's 0-2.6).
// Tuned: bench car --split tune --draws 20 (2026-12-25, `cargo run
// --release -p leanest-eval --example car_bank_decompose -- grad 20
// levant 4.5 5 5.5 6 6.5`, the model's gradient set to each, no fit):
// levant bank RMSE median / p95, hills / banked / mixed, deg: 4.5: 0.027
// / 0.052, 0.174 / 0.364, 0.153 / 0.369; 5: 0.027 / 0.052, 0.151 /
// 0.325, 0.141 / 0.326; 5.5 (this): 0.028 / 0.052, 0.133 / 0.369, 0.146
// / 0.359; 6: 0.028 / 0.053, 0.155 / 0.442, 0.139 / 0.318; 6.5: 0.029 /
// 0.053, 0.167 / 0.514, 0.146 / 0.377; each preset's own (5.0 or 7.3):
// 0.029 / 0.054, 0.184 / 0.630, 0.200 / 0.373. 5.5 has the lowest sum
// of medians.
pub const TYPICAL_GRADIENT_DEG: f64 = 5.5;

/// Prior sigma of the gradient around the model's value, deg/g: the
/// spread of the laden population (3 to 9.6 deg/g, uniform-like: about
/// 1.9 deg/g).
pub const PRIOR_SIGMA_DEG: f64 = 2.0;

/// Prior sigma of the roll gyro's residual offset, rad/s (0.1 deg/s: what
/// is left of a constant bias after the opening straight's mean, and a
/// margin for its drift).
pub const PRIOR_BIAS_SIGMA: f64 = 0.1 * core::f64::consts::PI / 180.0;

/// The fit's residual density `q` the sim test and `estimate car
/// --fit-roll-gradient` use, (rad/s)^2 s: ten times the phone gyro's
/// white noise (0.003 rad/s per sample at 100 Hz), for the road's roll
/// unevenness.
pub const FIT_NOISE: f64 = 1e-6;

/// Low-pass on both sides of the line, Hz.
pub const FILTER_HZ: f64 = 0.5;

/// Low-pass on the curvature and the slope estimate the gate
/// differentiates, Hz: slower than [`FILTER_HZ`], as their derivatives'
/// noise grows as `fc^1.5` (at 0.5 Hz the default sensors' yaw gyro gave
/// `dkappa/ds` noise of 1-4e-5 /m^2 at 12-22 m/s, the levant slope 1-4e-3
/// rad/s).
pub const GATE_HZ: f64 = 0.2;

/// Curvature rate below which the road's bank is taken as constant,
/// 1/m^2: under half the mildest transition the car roads have (1/250 m
/// over 50 m, 8e-5), some three times the yaw gyro's noise through
/// [`GATE_HZ`] (about 1e-5 at 12 m/s, falling as `1/v^2`).
pub const CURVATURE_RATE_GATE: f64 = 3e-5;

/// How long the gate must have been open before a sample counts, s:
/// three time constants of [`GATE_HZ`] (so also of [`FILTER_HZ`]).
pub const GATE_HOLD: f64 = 3.0 / (2.0 * core::f64::consts::PI * GATE_HZ);

/// Slope rate above which the gate shuts, rad/s. On a crest or in a dip
/// the yaw gyro on a rolled body reads `r = psi' cos(sigma) cos(phi) -
/// sigma' sin(phi)`, so the road's roll unevenness `phi` enters `x` as
/// `v sigma' phi' / g`, a line of slope `g / (v sigma')` through the same
/// `phi'` (12 rad/g for a 12 % crest over 60 m at 20 m/s). Below 0.003
/// rad/s that slope is at least 160 rad/g at 20 m/s, so its share of the
/// fit is under a thousandth of the suspension's 0.1 rad/g. The levant
/// slope's chatter through [`GATE_HZ`] is about 1e-3 rad/s.
pub const SLOPE_RATE_GATE: f64 = 0.003;

/// Below this speed the curvature `r / v` is not used, m/s.
const MIN_SPEED: f64 = 5.0;

/// Roll compliance `k = Ms h / Kr = G / (g (1 + G))` of a gradient `G` in
/// deg/g. (Steady roll `phi = Ms h (a_lat + g phi) / Kr`, so `phi / (a_lat
/// / g) = G = g k / (1 - g k)`, of which this is the inverse.)
pub fn compliance_from_gradient(deg_per_g: f64) -> f64 {
    compliance_of(deg_per_g.to_radians())
}

/// [`compliance_from_gradient`] of a gradient `g` in rad/g.
fn compliance_of(g: f64) -> f64 {
    g / (crate::G * (1.0 + g))
}

/// Steady roll gradient, deg/g, of a compliance `k` (inverse of
/// [`compliance_from_gradient`]).
pub fn gradient_from_compliance(k: f64) -> f64 {
    let gk = k * crate::G;
    (gk / (1.0 - gk)).to_degrees()
}

/// Online fit of the body's roll gradient (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollGradient {
    prior: f64,
    q: f64,
    /// Information matrix `[[igg, igb], [igb, ibb]]` and vector `[vg, vb]`.
    igg: f64,
    igb: f64,
    ibb: f64,
    vg: f64,
    vb: f64,
    lo: f64,
    hi: f64,
    slip: LateralVelocity,
    lat: f64,
    rate: f64,
    kappa: f64,
    slope: f64,
    open_for: f64,
    started: bool,
    g: f64,
}

impl RollGradient {
    /// Start at `model`'s own gradient (from its `Ms h / Kr`; its side-slip
    /// model for `a_lat`) with residual density `q` ((rad/s)^2 s; 0 or not
    /// finite: never learn, the gradient stays the model's, clamped).
    pub fn new(model: &CarModel, q: f64) -> Self {
        Self::with_prior(model, f64::NAN, q)
    }

    /// As [`Self::new`], starting at `prior_deg` deg/g (not finite: the
    /// model's own).
    pub fn with_prior(model: &CarModel, prior_deg: f64, q: f64) -> Self {
        let rad = |d: f64| d.to_radians();
        let (lo, hi) = (rad(GRADIENT_RANGE_DEG.0), rad(GRADIENT_RANGE_DEG.1));
        let k0 = model.roll_compliance();
        let g0 = if prior_deg.is_finite() {
            rad(prior_deg)
        } else {
            rad(gradient_from_compliance(k0))
        };
        let prior = if g0.is_finite() { g0.clamp(lo, hi) } else { lo };
        let sg = rad(PRIOR_SIGMA_DEG);
        let sb = PRIOR_BIAS_SIGMA;
        RollGradient {
            prior,
            q: if q.is_finite() && q > 0.0 { q } else { 0.0 },
            igg: 1.0 / (sg * sg),
            igb: 0.0,
            ibb: 1.0 / (sb * sb),
            vg: prior / (sg * sg),
            vb: 0.0,
            lo,
            hi,
            slip: LateralVelocity::new(model),
            lat: 0.0,
            rate: 0.0,
            kappa: 0.0,
            slope: 0.0,
            open_for: 0.0,
            started: false,
            g: prior,
        }
    }

    /// One step: body roll rate `phi'` (rad/s, zeroed), yaw rate (rad/s,
    /// zeroed), speed (m/s), the road slope estimate (rad). Returns the
    /// compliance `k` for the bank estimator; a missing input closes the
    /// gate.
    pub fn update(
        &mut self,
        roll_rate: f64,
        yaw_rate: f64,
        speed: f64,
        slope: f64,
        dt: f64,
    ) -> f64 {
        let ok = roll_rate.is_finite()
            && slope.is_finite()
            && yaw_rate.is_finite()
            && speed.is_finite()
            && speed > MIN_SPEED
            && dt.is_finite()
            && dt > 0.0;
        if !ok {
            self.open_for = 0.0;
            self.started = false;
            return self.compliance();
        }
        let lat = speed * yaw_rate + self.slip.update(speed, yaw_rate, dt);
        let kappa = yaw_rate / speed;
        // Finite but absurd inputs (a 1e300 gyro) overflow here; one such
        // sample must not poison the filters or the sums for the drive.
        if !(lat.is_finite() && kappa.is_finite()) {
            self.open_for = 0.0;
            self.started = false;
            return self.compliance();
        }
        if !self.started {
            self.lat = lat;
            self.rate = roll_rate;
            self.kappa = kappa;
            self.slope = slope;
            self.started = true;
            return self.compliance();
        }
        let a = exp(-2.0 * core::f64::consts::PI * FILTER_HZ * dt);
        let lf = a * self.lat + (1.0 - a) * lat;
        let ag = exp(-2.0 * core::f64::consts::PI * GATE_HZ * dt);
        let kf = ag * self.kappa + (1.0 - ag) * kappa;
        let sf = ag * self.slope + (1.0 - ag) * slope;
        let dsdt = (sf - self.slope) / dt;
        self.slope = sf;
        self.rate = a * self.rate + (1.0 - a) * roll_rate;
        let x = -(lf - self.lat) / (dt * crate::G);
        let dkds = (kf - self.kappa) / (dt * speed);
        self.lat = lf;
        self.kappa = kf;
        if fabs(dkds) < CURVATURE_RATE_GATE && fabs(dsdt) < SLOPE_RATE_GATE {
            self.open_for += dt;
        } else {
            self.open_for = 0.0;
        }
        if !(x.is_finite() && dkds.is_finite() && self.rate.is_finite()) {
            self.open_for = 0.0;
            self.started = false;
            return self.compliance();
        }
        if self.open_for >= GATE_HOLD && self.q > 0.0 {
            let w = dt / self.q;
            let y = self.rate;
            self.igg += w * x * x;
            self.igb += w * x;
            self.ibb += w;
            self.vg += w * x * y;
            self.vb += w * y;
            let det = self.igg * self.ibb - self.igb * self.igb;
            let g = (self.ibb * self.vg - self.igb * self.vb) / det;
            if g.is_finite() {
                self.g = g.clamp(self.lo, self.hi);
            }
        }
        self.compliance()
    }

    /// The compliance `k = Ms h / Kr = G / (g (1 + G))`, rad per m/s^2.
    pub fn compliance(&self) -> f64 {
        compliance_of(self.g)
    }

    /// The steady roll gradient, deg/g.
    pub fn gradient_deg(&self) -> f64 {
        self.g.to_degrees()
    }

    /// The prior gradient it started from, deg/g.
    pub fn prior_deg(&self) -> f64 {
        self.prior.to_degrees()
    }

    /// Posterior sigma of the gradient (from the information matrix), deg/g.
    pub fn sigma_deg(&self) -> f64 {
        let det = self.igg * self.ibb - self.igb * self.igb;
        crate::math::sqrt(self.ibb / det).to_degrees()
    }
}
