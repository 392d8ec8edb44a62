//! Every slope and bank method behind one streaming interface.
//!
//! | [`CarMethod`] | slope | bank |
//! |---|---|---|
//! | `Smo` | cascade over [`FirstOrderSmo`] | two-step estimator over [`FirstOrderSmo`] |
//! | `SuperTwisting` | cascade over [`SuperTwisting`] | two-step over [`SuperTwisting`] |
//! | `Levant` | cascade over [`Levant3`] | two-step over [`SuperTwisting`] |
//! | `Accel` | [`AccelSlope`] | [`static_bank`] |
//! | `Kalman` | [`KalmanSlope`] | [`static_bank`] |
//!
//! All share the zero-offset calibration on the opening straight and the
//! absolute-roll source of [`crate::observer::roll_source`]. The gains are
//! set from physical bounds in [`Tuning`]. The three sliding-mode cascades
//! get their drive torque through the online [`TorqueCalibration`] against
//! the accelerometer (unknown payload and torque offset, found from the
//! data) unless [`Tuning::torque_cal`] is `None`.

use super::accel::AccelSlope;
use super::bank::{static_bank, BankEstimator};
use super::differentiator::FirstOrderSmo;
use super::kalman::{KalmanSlope, KalmanTuning};
use super::levant3::Levant3;
use super::model::{CarModel, CarSample};
use super::roll_gradient::RollGradient;
use super::roll_source::{AbsoluteRoll, StraightZero};
use super::slope::{SlopeCascade, SlopeEstimate};
use super::super_twisting::SuperTwisting;
use super::torque_cal::{TorqueCalTuning, TorqueCalibration};
use super::wheels::{WheelLimits, WheelMonitor, WheelStatus};

/// Which estimator to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarMethod {
    /// The paper's first-order sliding-mode observers.
    Smo,
    /// Super-twisting (second-order sliding-mode) observers.
    SuperTwisting,
    /// Levant's second-order differentiator (3-sliding) in the slope
    /// cascade, whose slope state is not the one its sign term drives;
    /// super-twisting bank.
    Levant,
    /// Accelerometer minus wheel-speed derivative (baseline).
    Accel,
    /// Lingman & Schmidtbauer style Kalman filter (baseline).
    Kalman,
}

impl CarMethod {
    /// Every method, in table order.
    pub const ALL: [CarMethod; 5] = [
        CarMethod::Smo,
        CarMethod::SuperTwisting,
        CarMethod::Levant,
        CarMethod::Accel,
        CarMethod::Kalman,
    ];
    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            CarMethod::Smo => "smo",
            CarMethod::SuperTwisting => "super-twisting",
            CarMethod::Levant => "levant",
            CarMethod::Accel => "accel",
            CarMethod::Kalman => "kalman",
        }
    }
    /// Parse a command-line name.
    pub fn from_name(name: &str) -> Option<CarMethod> {
        CarMethod::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The sliding-mode cascades' default [`Tuning::slip_stiffness`].
pub const DEFAULT_SLIP_STIFFNESS: f64 = 22.3;

/// Gains and cut-offs, from the bounds of the signals they differentiate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Bound on the road's slope rate `|sigma'|`, rad/s (speed times the
    /// steepest change of grade per metre). It bounds the derivative of the
    /// only unknown the slope observers track,
    /// `|d'| <= M g |sigma'| / (Me Re)` ([`CarModel::wheel_grade_rate`]).
    pub slope_rate: f64,
    /// Bound on the road's slope acceleration `|sigma''|`, rad/s^2, for
    /// [`CarMethod::Levant`], whose sign term needs a bound on `|d''|`:
    /// `d'' = -M g ((cos sigma - Crr sin sigma) sigma''
    /// - (sin sigma + Crr cos sigma) sigma'^2) / (Me Re)`, so
    /// `|d''| <= M g sqrt(1 + Crr^2) (|sigma''| + sigma'^2) / (Me Re)`.
    /// The cubic grade transitions of the car scenarios peak at
    /// `6 (delta sigma) / T^2`, up to 0.047 rad/s^2 (-8 % in 80 m at 25 m/s).
    pub slope_accel: f64,
    /// First-order SMO: time constant `L1/L2` of its rate estimate, s.
    pub smo_tau: f64,
    /// Bound on `|phi''|`, rad/s^3 (for the `phi` differentiator).
    pub roll_accel: f64,
    /// Bound on `|phi'''|`, rad/s^4 (for the `phi'` differentiator).
    pub roll_jerk: f64,
    /// Cut-off of the absolute-roll blend, Hz.
    pub roll_fc: f64,
    /// Cut-off of the accelerometer baseline's filters, Hz.
    pub accel_fc: f64,
    /// Calibration window at the start, s.
    pub cal_time: f64,
    /// Kalman noise settings.
    pub kalman: KalmanTuning,
    /// Online torque gain and offset against the accelerometer for the
    /// sliding-mode cascades (`None`: the raw torque, as the paper).
    pub torque_cal: Option<TorqueCalTuning>,
    /// Longitudinal slip stiffness of the tyres per unit load, `Kx =
    /// dFx/dk / Fz`, for the sliding-mode cascades' slip correction (0:
    /// none). A driving or braking wheel turns faster or slower than the
    /// car, `omega Re = v (1 + k)`, and `k` follows the force: the slope
    /// read from the wheel speed's derivative is off by `v k' / g` while
    /// the force changes (measured on `tune` with ideal sensors and the
    /// true mass, `car-hills` seed 1000: 0.21 deg RMSE from wheel speeds,
    /// 0.12 from the true speed). With load shares equal to the force
    /// shares every wheel has `k = Fx / (Kx M g)`; with the drive on one
    /// axle carrying a share `f` of the load the mean over the four wheels
    /// is `Fx / (2 f Kx M g)`, the same at `f = 1/2`. So
    /// `v = Re omega / (1 + Fx / (Kx M g))` with `Fx = T_eff / Re`.
    pub slip_stiffness: f64,
    /// Density `q` of the roll rate the roll-gradient line does not
    /// explain, (rad/s)^2 s: how far the body's roll gradient learnt from
    /// the drive ([`crate::observer::roll_gradient`]) may move from the
    /// prior below. 0: the prior, fixed.
    pub roll_gradient_noise: f64,
    /// The bank estimator's prior roll gradient, deg/g, where the fit
    /// starts (clamped to
    /// [`GRADIENT_RANGE_DEG`](crate::observer::roll_gradient::GRADIENT_RANGE_DEG));
    /// not finite: the model's own `Ms h / Kr`.
    pub roll_gradient_prior: f64,
}

impl Default for Tuning {
    fn default() -> Self {
        Tuning {
            // Tuned: bench car --split tune --draws 20 (2026-12-24; `cargo run
            // --release -p leanest-eval --example tune_check -- car`): slope RMSE
            // median, deg, hills / banked / mixed. levant: 0.607 / 0.247 /
            // 0.488 at these defaults; slope_rate x0.5 0.608 / 0.246 / 0.490,
            // x2 0.588 / 0.247 / 0.482; slope_accel x0.5 0.662 / 0.247 /
            // 0.586, x2 0.578 / 0.246 / 0.471. smo: slope_rate x0.5 1.913 /
            // 0.199 / 1.253 (much worse), x2 0.585 / 0.206 / 0.521 against
            // 0.633 / 0.199 / 0.596. Doubling either bound gains at most
            // 0.03 deg of median RMSE and raises the chattering (TV grows
            // with the gain, README "Car slope and bank"), not measured on
            // tune yet: kept. Re-checked with the torque calibration and the
            // slip term, on the simulator before side slip and suspension,
            // not yet on the one with them (`car_decompose -- sweep 20 levant 1 2 4`, levant
            // median hills / banked / mixed): slope_accel x1 0.103 / 0.075 /
            // 0.093, x2 0.097 / 0.081 / 0.091, x4 0.109 / 0.102 / 0.103: x2
            // is a tie on the sum and chatters more, kept. The other fields
            // are not yet re-checked on tune.
            slope_rate: 0.05,
            slope_accel: 0.05,
            smo_tau: 0.3,
            roll_accel: 0.3,
            roll_jerk: 1.0,
            // Tuned: bench car --split tune --draws 20 (2026-12-24, `cargo
            // run --release -p leanest-eval --example car_bank_decompose --
            // fc 20 levant 0.25 0.35 0.5 0.7 1`, with the side-slip model):
            // levant bank RMSE median hills / banked / mixed 0.034 / 0.221 /
            // 0.203 deg at x0.25, 0.029 / 0.191 / 0.201 at x0.5 (this),
            // 0.027 / 0.189 / 0.209 at x0.7, 0.027 / 0.210 / 0.224 at the
            // old 0.3 Hz. Lower lets less of the lateral kinematics' slip
            // error through, higher less of the gyro's drift (hills p95
            // 0.118 / 0.053 / 0.046 / 0.045).
            roll_fc: 0.15,
            accel_fc: 0.5,
            cal_time: 9.0,
            kalman: KalmanTuning::default(),
            // On by default. It had been off because Smo and Levant came
            // back from a hard launch's wheel spin flagged valid but up to
            // 2.5 deg off (`leanest-sim` test `every_observer_holds_or_
            // flags_through_dropouts_lock_and_spin_and_recovers`). That was
            // not the calibration: the slope held through the 5.5 s fault
            // was 2.9 deg stale and the cascade was still reaching when the
            // monitor's fixed settle ended. Without the two terms that
            // overshoot passed only because the clean ride's worst error,
            // the test's yardstick, was larger (smo 1.23, levant 1.01 deg
            // against 0.83 / 0.52 with them). The cascades now wait until
            // they slide again (`observer::reconverge`).
            torque_cal: Some(TorqueCalTuning::default()),
            // Tuned: bench car --split tune --draws 20 (2026-12-24, `cargo
            // run --release -p leanest-eval --example car_decompose -- kx 20
            // levant 15 18 22.3 26 30`, every car with its own drawn
            // slip stiffness, 15-30, `leanest_sim::population`): levant
            // slope RMSE median / p95, hills / banked / mixed, deg: 15:
            // 0.164 / 0.237, 0.127 / 0.202, 0.128 / 0.195; 18: 0.136 /
            // 0.224, 0.123 / 0.190, 0.123 / 0.170; 22.3 (this): 0.128 /
            // 0.216, 0.124 / 0.187, 0.125 / 0.162; 26: 0.134 / 0.215,
            // 0.125 / 0.188, 0.125 / 0.168; 30: 0.141 / 0.215, 0.126 /
            // 0.190, 0.128 / 0.172. The best sum of medians; a typical
            // passenger-car tyre (CommonRoad's `p_kx1` 22.3), not the
            // drawn car's.
            slip_stiffness: DEFAULT_SLIP_STIFFNESS,
            // Off by default. Tuned: bench car --split tune --draws 20
            // (2026-12-25): with the fit on at q = 1e-6 (ten times the
            // phone gyro's white-noise density, 9e-8 (rad/s)^2 s) levant's
            // bank RMSE median went from 0.133 (fixed at the prior) to
            // 0.257 on car-banked (kalman 0.378), while super-twisting,
            // whose chattering slope keeps the slope-rate gate shut, kept
            // 0.133: the gate lets through stretches whose roll the line
            // does not explain. Not diagnosed; the sim test
            // `car_roll_gradient` shows the fit itself on a curve with speed
            // changes.
            roll_gradient_noise: 0.0,
            roll_gradient_prior: crate::observer::roll_gradient::TYPICAL_GRADIENT_DEG,
        }
    }
}

impl Tuning {
    /// First-order SMO for a bound `L` on the derivative of the unknown:
    /// `L2 = 1.1 L` (the margin of Levant's `k2 = 1.1 L`, so that both
    /// observers move their top state by the same `1.1 L dt` per sample),
    /// `L1 = tau L2`.
    pub fn smo(&self, bound: f64) -> FirstOrderSmo {
        let l2 = 1.1 * bound;
        FirstOrderSmo::new(self.smo_tau * l2, l2)
    }

    /// Levant's second-order differentiator for the slope cascade of
    /// `model`: `L = M g sqrt(1 + Crr^2) (slope_accel + slope_rate^2) /
    /// (Me Re)` bounds `|d''|` (see [`Tuning::slope_accel`]).
    pub fn levant(&self, model: &CarModel) -> Levant3 {
        let r = self.slope_rate;
        Levant3::from_bound(model.wheel_grade_rate(crate::math::fabs(self.slope_accel) + r * r))
    }
}

/// One output of the [`CarObserver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarEstimate {
    /// Road slope, rad (held while invalid).
    pub slope: f64,
    /// Road bank, rad.
    pub bank: f64,
    /// Absolute roll used by the bank estimator, rad.
    pub roll: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Acceleration `vx'`, m/s^2.
    pub accel: f64,
    /// Estimated tyre force `Fx`, N (NaN for methods without it).
    pub fx: f64,
    /// Whether `slope` is trustworthy now.
    pub valid: bool,
    /// Wheel monitor status.
    pub status: WheelStatus,
}

#[derive(Debug, Clone)]
enum Inner {
    Smo(SlopeCascade<FirstOrderSmo>, BankEstimator<FirstOrderSmo>),
    St(SlopeCascade<SuperTwisting>, BankEstimator<SuperTwisting>),
    L3(SlopeCascade<Levant3>, BankEstimator<SuperTwisting>),
    Accel(AccelSlope, WheelMonitor),
    Kalman(KalmanSlope, WheelMonitor, f64),
}

/// Slope and bank of a car, by one [`CarMethod`].
#[derive(Debug, Clone)]
pub struct CarObserver {
    model: CarModel,
    zero: StraightZero,
    roll: AbsoluteRoll,
    inner: Inner,
    cal: Option<TorqueCalibration>,
    slope: f64,
    speed: f64,
    accel: f64,
    slip_stiffness: f64,
    gradient: RollGradient,
}

impl CarObserver {
    /// Observer for `model` by `method` with `tuning`.
    pub fn new(model: CarModel, method: CarMethod, tuning: Tuning) -> Self {
        let re = model.wheel_radius;
        let wj = model.wheel_grade_rate(tuning.slope_rate);
        let inner = match method {
            CarMethod::Smo => Inner::Smo(
                SlopeCascade::new(model, tuning.smo(wj)),
                BankEstimator::new(
                    model,
                    tuning.smo(tuning.roll_accel),
                    tuning.smo(tuning.roll_jerk),
                ),
            ),
            CarMethod::SuperTwisting => Inner::St(
                SlopeCascade::new(model, SuperTwisting::from_bound(wj)),
                BankEstimator::new(
                    model,
                    SuperTwisting::from_bound(tuning.roll_accel),
                    SuperTwisting::from_bound(tuning.roll_jerk),
                ),
            ),
            CarMethod::Levant => Inner::L3(
                SlopeCascade::new(model, tuning.levant(&model)),
                BankEstimator::new(
                    model,
                    SuperTwisting::from_bound(tuning.roll_accel),
                    SuperTwisting::from_bound(tuning.roll_jerk),
                ),
            ),
            CarMethod::Accel => Inner::Accel(
                AccelSlope::new(tuning.accel_fc),
                WheelMonitor::new(WheelLimits::new(re)),
            ),
            CarMethod::Kalman => Inner::Kalman(
                KalmanSlope::new(model, tuning.kalman),
                WheelMonitor::new(WheelLimits::new(re)),
                f64::INFINITY,
            ),
        };
        let sliding = matches!(
            method,
            CarMethod::Smo | CarMethod::SuperTwisting | CarMethod::Levant
        );
        let cal = tuning
            .torque_cal
            .filter(|_| sliding)
            .map(|t| TorqueCalibration::new(model, t));
        CarObserver {
            model,
            zero: StraightZero::new(tuning.cal_time),
            roll: AbsoluteRoll::new(tuning.roll_fc).with_side_slip(&model),
            inner,
            cal,
            slope: 0.0,
            speed: f64::NAN,
            accel: 0.0,
            gradient: RollGradient::with_prior(
                &model,
                tuning.roll_gradient_prior,
                tuning.roll_gradient_noise,
            ),
            slip_stiffness: if sliding && tuning.slip_stiffness.is_finite() {
                tuning.slip_stiffness.max(0.0)
            } else {
                0.0
            },
        }
    }

    /// Start every slope state at `slope` (rad) and, for the sliding-mode
    /// methods, the speed state at `speed` (m/s): for convergence tests
    /// from a wrong initial state.
    pub fn with_wrong_start(mut self, slope: f64, speed: f64) -> Self {
        match &mut self.inner {
            Inner::Smo(c, _) => *c = c.clone().with_state(slope, speed),
            Inner::St(c, _) => *c = c.clone().with_state(slope, speed),
            Inner::L3(c, _) => *c = c.clone().with_state(slope, speed),
            Inner::Kalman(k, ..) => *k = k.with_slope(slope),
            Inner::Accel(..) => {}
        }
        self.slope = slope;
        self
    }

    /// The roll-gradient fit (fixed at its prior where
    /// [`Tuning::roll_gradient_noise`] is 0).
    pub fn roll_gradient(&self) -> &RollGradient {
        &self.gradient
    }

    /// The online torque calibration, if this method runs one.
    pub fn torque_calibration(&self) -> Option<&TorqueCalibration> {
        self.cal.as_ref()
    }

    /// Wheel speeds with the tyres' slip taken out, `omega / (1 + k)`,
    /// `k = (T / Re) / (Kx M g)` clamped to +-5 % (the linear tyre; a
    /// larger slip is the wheel monitor's lock or spin). See
    /// [`Tuning::slip_stiffness`].
    fn slip_corrected(&self, w: [f64; 4], torque: f64) -> [f64; 4] {
        let m = &self.model;
        let k = torque / (m.wheel_radius * self.slip_stiffness * m.mass * crate::G);
        if self.slip_stiffness > 0.0 && k.is_finite() {
            let f = 1.0 / (1.0 + k.clamp(-0.05, 0.05));
            w.map(|x| x * f)
        } else {
            w
        }
    }

    /// One sample `s`, taken `dt` s after the previous one.
    pub fn update(&mut self, s: &CarSample, dt: f64) -> CarEstimate {
        let [gx, gz, ax, ay] = self.zero.update([s.gyro_x, s.gyro_z, s.acc_x, s.acc_y], dt);
        let re = self.model.wheel_radius;
        let tq = match &self.cal {
            Some(c) if self.speed.is_finite() => {
                c.corrected(s.drive_torque, self.speed, self.accel)
            }
            _ => s.drive_torque,
        };
        let w = self.slip_corrected(s.wheel_speed, tq);
        let sliding = |e: SlopeEstimate| (e.slope, e.speed, e.accel, e.fx, e.valid, e.status);
        let (slope, speed, accel, fx, valid, status) = match &mut self.inner {
            Inner::Smo(c, _) => sliding(c.update_corrected(w, s.drive_torque, tq, dt)),
            Inner::St(c, _) => sliding(c.update_corrected(w, s.drive_torque, tq, dt)),
            Inner::L3(c, _) => sliding(c.update_corrected(w, s.drive_torque, tq, dt)),
            Inner::Accel(a, mon) => {
                let chk = mon.update(s.wheel_speed, s.drive_torque, dt);
                let usable = matches!(chk.status, WheelStatus::Ok | WheelStatus::Dropout);
                if chk.recovered {
                    a.restart();
                }
                let v = re * chk.omega;
                let (sl, dv) = if usable {
                    a.update(v, ax, dt)
                } else {
                    (self.slope, 0.0)
                };
                (sl, v, dv, f64::NAN, chk.valid, chk.status)
            }
            Inner::Kalman(k, mon, level) => {
                let chk = mon.update(s.wheel_speed, s.drive_torque, dt);
                let usable = matches!(chk.status, WheelStatus::Ok | WheelStatus::Dropout);
                // Outside its model (lock, spin, lost wheels) the filter
                // is frozen, not run on the torque alone: a locked car's
                // brake torque says nothing about its deceleration.
                let v = re * chk.omega;
                if chk.recovered {
                    k.resync_speed(v);
                }
                let sl = if usable {
                    k.update(v, s.drive_torque, dt)
                } else {
                    k.hold(dt);
                    k.slope()
                };
                // Trusted again once its own slope uncertainty is back
                // within 20 % of where it was before the fault (`level`
                // follows it while settled, freezes through a fault and
                // is forgotten at 10 %/s after it, in case the new
                // operating point's steady uncertainty is larger).
                let sig = k.slope_sigma();
                let settled = usable && chk.valid && sig <= 1.2 * *level;
                if settled || !level.is_finite() {
                    *level = sig;
                } else if usable && dt.is_finite() && dt > 0.0 {
                    *level *= 1.0 + 0.1 * dt.min(0.1);
                }
                let acc = k.accel(s.drive_torque);
                (sl, k.speed(), acc, f64::NAN, settled, chk.status)
            }
        };
        self.slope = slope;
        self.speed = speed;
        self.accel = if accel.is_finite() { accel } else { 0.0 };
        if let Some(c) = &mut self.cal {
            // Only where the force balance holds (wheels rolling, not
            // locked or spinning) and the accelerometer's zero is known.
            if self.zero.is_done() && valid && status == WheelStatus::Ok {
                c.learn(s.drive_torque, ax, speed, accel, dt);
            }
        }
        let phi = self.roll.update(gx, gz, ay, speed, slope, dt);
        if self.zero.is_done() {
            let sl = if slope.is_finite() { slope } else { 0.0 };
            let rate = gx + gz * crate::math::tan(sl);
            self.gradient.update(rate, gz, speed, sl, dt);
        }
        let bank_model = CarModel {
            roll_stiffness: self.model.sprung_mass * self.model.roll_arm
                / self.gradient.compliance(),
            ..self.model
        };
        let kr = bank_model.roll_stiffness;
        let bank = match &mut self.inner {
            Inner::Smo(_, b) => {
                b.set_roll_stiffness(kr);
                b.update(phi, ay, dt).bank
            }
            Inner::St(_, b) | Inner::L3(_, b) => {
                b.set_roll_stiffness(kr);
                b.update(phi, ay, dt).bank
            }
            Inner::Accel(..) | Inner::Kalman(..) => {
                let b = static_bank(&bank_model, phi, ay);
                if b.is_finite() {
                    b
                } else {
                    phi
                }
            }
        };
        CarEstimate {
            slope,
            bank,
            roll: phi,
            speed,
            accel,
            fx,
            valid,
            status,
        }
    }
}
