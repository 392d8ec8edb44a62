//! Car road slope and bank by sliding-mode observers (Jaballah et al.
//! 2009): one entry point, [`estimate`], over a canonical car log.
//!
//! A log without `drive_torque` gets the accelerometer stand-in of
//! [`crate::virtual_torque`] ([`CarEstimate::torque_substituted`] says
//! so): the slope methods then become accelerometer-minus-wheel-speed
//! inclinometers with sliding-mode differentiators, never the circular
//! `M v'` torque.

use leanest_core::observer::{roll_gradient, CarColumns, CarModel, CarObserver, Tuning};
use leanest_io::log::{Log, LogError};
use leanest_sim::car::{vehicle_from, CarConfigError, CarParams};
use thiserror::Error;

pub use leanest_core::observer::CarMethod;

/// The vehicle [`CarOptions::default`] models.
pub const DEFAULT_VEHICLE: &str = "bmw-320i";

/// Everything that decides a car estimate besides the log itself.
#[derive(Debug, Clone, PartialEq)]
pub struct CarOptions {
    /// Which observer (Levant's differentiator for slope by default).
    pub method: CarMethod,
    /// The vehicle's parameters.
    pub vehicle: CarParams,
    /// Observer gains and the opening zero-offset calibration time.
    pub tuning: Tuning,
    /// The rear axle's cornering stiffness per unit load `kr` (1/rad) the
    /// roll source's side-slip term assumes; 0 turns the term off. The
    /// default is the population-typical
    /// [`leanest_core::observer::side_slip::TYPICAL_REAR_CORNERING`], not
    /// the vehicle file's tyre (which the bench's drawn cars carry and the
    /// observers must not be told); give a measured value here.
    pub rear_cornering: f64,
    /// The body's steady roll gradient, deg/g, for the bank estimator:
    /// `None` takes the tuning's prior (the population-typical
    /// [`leanest_core::observer::roll_gradient::TYPICAL_GRADIENT_DEG`] by
    /// default, not the vehicle's springs), learnt further from the drive
    /// only where `Tuning::roll_gradient_noise` > 0 (off by default);
    /// `Some(G)` fixes it at `G` (the vehicle's own springs:
    /// [`CarParams::roll_gradient_deg`]), within
    /// [`leanest_core::observer::roll_gradient::GRADIENT_RANGE_DEG`].
    pub roll_gradient: Option<f64>,
}

impl Default for CarOptions {
    /// Levant's differentiator on a BMW 320i, default tuning.
    fn default() -> Self {
        CarOptions {
            method: CarMethod::Levant,
            vehicle: CarParams::bmw_320i(),
            tuning: Tuning::default(),
            rear_cornering: leanest_core::observer::side_slip::TYPICAL_REAR_CORNERING,
            roll_gradient: None,
        }
    }
}

impl CarOptions {
    /// The observers' vehicle model: the vehicle's, with
    /// [`Self::rear_cornering`].
    pub fn model(&self) -> CarModel {
        CarModel {
            rear_cornering: self.rear_cornering,
            ..self.vehicle.model()
        }
    }

    /// The observers' tuning: [`Self::tuning`] with a fixed
    /// [`Self::roll_gradient`] applied.
    pub fn observer_tuning(&self) -> Tuning {
        match self.roll_gradient {
            Some(g) => Tuning {
                roll_gradient_prior: g,
                roll_gradient_noise: 0.0,
                ..self.tuning
            },
            None => self.tuning,
        }
    }

    /// The settings a caller can change and that are not the vehicle's
    /// parameters, as `(name, value)` pairs for an output's metadata (the
    /// CLI's and the Python binding's alike), with the roll gradient the
    /// run used (`trace.roll_gradient`).
    pub fn settings(&self, trace: &CarTrace) -> Vec<(&'static str, String)> {
        vec![
            ("torque_cal", self.tuning.torque_cal.is_some().to_string()),
            ("slip_stiffness", self.tuning.slip_stiffness.to_string()),
            ("rear_cornering", self.rear_cornering.to_string()),
            (
                "roll_gradient_fit",
                (self.tuning.roll_gradient_noise > 0.0).to_string(),
            ),
            ("roll_gradient_deg_per_g", trace.roll_gradient.to_string()),
            ("cal_time", self.tuning.cal_time.to_string()),
        ]
    }

    /// Check the vehicle model (masses, radii and stiffnesses positive).
    pub fn validate(&self) -> Result<(), CarError> {
        if let Some(g) = self.roll_gradient {
            // The estimator clamps its gradient to this range; a value
            // outside it would silently run at the bound.
            let (lo, hi) = roll_gradient::GRADIENT_RANGE_DEG;
            if !(g.is_finite() && (lo..=hi).contains(&g)) {
                return Err(CarError::RollGradient(g));
            }
        }
        if self.model().is_valid() {
            Ok(())
        } else {
            Err(CarError::Model)
        }
    }
}

/// Why a car estimate failed.
#[derive(Debug, Error)]
pub enum CarError {
    /// A column the estimator needs is missing.
    #[error("the log has no column '{0}' (a car log needs t, wheel_speed_fl/fr/rl/rr, drive_torque, acc_x, acc_y, gyro_x, gyro_z)")]
    Missing(&'static str),
    /// The vehicle parameters are unusable.
    #[error("vehicle parameters are not usable (a mass, radius or stiffness is not positive)")]
    Model,
    /// A fixed roll gradient outside the estimator's physical range
    /// ([`roll_gradient::GRADIENT_RANGE_DEG`]).
    #[error("roll gradient {0} deg/g is outside {lo}-{hi} deg/g (cars' body roll per g of lateral acceleration)", lo = roll_gradient::GRADIENT_RANGE_DEG.0, hi = roll_gradient::GRADIENT_RANGE_DEG.1)]
    RollGradient(f64),
    /// `vehicle` as the roll gradient, but the vehicle's springs give one
    /// outside [`roll_gradient::GRADIENT_RANGE_DEG`].
    #[error("roll gradient 'vehicle': {vehicle}'s springs give {gradient:.2} deg/g, outside the estimator's {lo}-{hi} deg/g", lo = roll_gradient::GRADIENT_RANGE_DEG.0, hi = roll_gradient::GRADIENT_RANGE_DEG.1)]
    VehicleRollGradient {
        /// The vehicle's name.
        vehicle: String,
        /// Its springs' roll gradient, deg/g.
        gradient: f64,
    },
    /// A roll gradient that is neither a number nor `vehicle`.
    #[error("roll gradient '{0}' is neither a number of deg/g in {lo}-{hi} nor 'vehicle'", lo = roll_gradient::GRADIENT_RANGE_DEG.0, hi = roll_gradient::GRADIENT_RANGE_DEG.1)]
    RollGradientSpec(String),
    /// A vehicle preset or file that does not give parameters.
    #[error(transparent)]
    Vehicle(#[from] CarConfigError),
    /// Adding the substituted torque to the log failed.
    #[error(transparent)]
    Log(#[from] LogError),
}

/// An estimate over a whole log.
#[derive(Debug, Clone, Default)]
pub struct CarTrace {
    /// Time, s.
    pub t: Vec<f64>,
    /// Slope, rad.
    pub slope: Vec<f64>,
    /// Bank, rad.
    pub bank: Vec<f64>,
    /// Absolute roll (project convention), rad.
    pub roll: Vec<f64>,
    /// Speed, m/s.
    pub speed: Vec<f64>,
    /// Acceleration, m/s^2.
    pub accel: Vec<f64>,
    /// Tyre force, N (NaN for methods without it).
    pub fx: Vec<f64>,
    /// 1 valid, 0 held or flagged.
    pub valid: Vec<f64>,
    /// The body's steady roll gradient the bank estimator used at the
    /// end, deg/g: the fixed or prior value (the population-typical one by
    /// default), or where the fit is on, the one learnt from the drive
    /// ([`leanest_core::observer::roll_gradient`]).
    pub roll_gradient: f64,
}

/// Names of the columns of a [`CarTrace`], `t` first.
pub const TRACE_COLUMNS: [&str; 8] = [
    "t", "slope", "bank", "roll", "speed", "accel", "fx", "valid",
];

impl CarTrace {
    /// The trace as columns in [`TRACE_COLUMNS`] order.
    pub fn columns(&self) -> Vec<Vec<f64>> {
        vec![
            self.t.clone(),
            self.slope.clone(),
            self.bank.clone(),
            self.roll.clone(),
            self.speed.clone(),
            self.accel.clone(),
            self.fx.clone(),
            self.valid.clone(),
        ]
    }
}

/// What [`estimate`] made.
#[derive(Debug, Clone)]
pub struct CarEstimate {
    /// The estimate.
    pub trace: CarTrace,
    /// The log had no `drive_torque`: it was substituted from `acc_x`.
    pub torque_substituted: bool,
}

/// A vehicle preset's name, or the text of a TOML file of `[vehicle]`
/// keys (`file_text`, read by the caller) named `spec` in errors.
pub fn vehicle(spec: &str, file_text: Option<&str>) -> Result<CarParams, CarError> {
    vehicle_from(spec, file_text).map_err(CarError::Vehicle)
}

/// The fixed roll gradient, deg/g, that `spec` names (`--roll-gradient`,
/// Python's `roll_gradient=`): a number, or `vehicle` for `vehicle`'s own
/// springs ([`CarParams::roll_gradient_deg`]); either within
/// [`roll_gradient::GRADIENT_RANGE_DEG`]. `label` names the vehicle in
/// errors as the caller gave it (a preset or a file: a file's
/// [`CarParams::name`] may be the preset it starts from).
pub fn roll_gradient_of(spec: &str, vehicle: &CarParams, label: &str) -> Result<f64, CarError> {
    let (lo, hi) = roll_gradient::GRADIENT_RANGE_DEG;
    if spec == "vehicle" {
        let g = vehicle.roll_gradient_deg();
        return if (lo..=hi).contains(&g) {
            Ok(g)
        } else {
            Err(CarError::VehicleRollGradient {
                vehicle: label.to_string(),
                gradient: g,
            })
        };
    }
    match spec.trim().parse::<f64>() {
        Ok(g) if (lo..=hi).contains(&g) => Ok(g),
        Ok(g) if g.is_finite() => Err(CarError::RollGradient(g)),
        _ => Err(CarError::RollGradientSpec(spec.to_string())),
    }
}

/// Slope and bank over `log` with `opts`.
pub fn estimate(log: &Log, opts: &CarOptions) -> Result<CarEstimate, CarError> {
    opts.validate()?;
    let model = opts.model();
    let with_torque;
    let mut log = log;
    let mut torque_substituted = false;
    if !log.has("drive_torque") {
        if let Some(tq) = substituted_torque(log, &model) {
            let mut l = log.clone();
            l.push_column("drive_torque", tq)?;
            with_torque = l;
            log = &with_torque;
            torque_substituted = true;
        }
    }
    let get = |n: &str| log.column(n);
    let trace = run_observer(&get, model, opts.method, opts.observer_tuning(), false)?;
    Ok(CarEstimate {
        trace,
        torque_substituted,
    })
}

/// The drive torque from `acc_x` ([`crate::virtual_torque`]), with the
/// log's `speed`, else the mean wheel speed; `None` without `acc_x`.
fn substituted_torque(log: &Log, model: &CarModel) -> Option<Vec<f64>> {
    let speed = match log.column("speed") {
        Some(v) => v.to_vec(),
        None => {
            let w: Vec<&[f64]> = CarColumns::WHEEL_SPEED_NAMES
                .iter()
                .filter_map(|n| log.column(n))
                .collect();
            (0..log.len())
                .map(|k| {
                    w.iter().map(|c| c[k]).sum::<f64>() / w.len().max(1) as f64 * model.wheel_radius
                })
                .collect()
        }
    };
    let ax = log.column("acc_x")?;
    Some(crate::virtual_torque::from_accelerometer(
        log.t(),
        &speed,
        ax,
        model,
    ))
}

/// Run `method` over columns fetched by `get` (a log or a simulated
/// ride); `wrong_start` starts the observer 5 deg and 2 m/s off (the
/// benchmark's convergence test).
pub fn run_observer<'a>(
    get: &dyn Fn(&str) -> Option<&'a [f64]>,
    model: CarModel,
    method: CarMethod,
    tuning: Tuning,
    wrong_start: bool,
) -> Result<CarTrace, CarError> {
    if !model.is_valid() {
        return Err(CarError::Model);
    }
    let t = get("t").ok_or(CarError::Missing("t"))?;
    let cols = CarColumns::from_fn(get).map_err(CarError::Missing)?;
    let w = cols.wheel_speed;
    let mut obs = CarObserver::new(model, method, tuning);
    if wrong_start {
        let v0 = w
            .iter()
            .map(|c| c.first().copied().unwrap_or(0.0))
            .sum::<f64>()
            / 4.0
            * model.wheel_radius;
        obs = obs.with_wrong_start(5f64.to_radians(), v0 + 2.0);
    }
    let mut out = CarTrace::default();
    let mut prev = f64::NAN;
    for (k, &tk) in t.iter().enumerate() {
        let dt = if prev.is_finite() { tk - prev } else { 0.0 };
        prev = tk;
        let s = cols.sample(k);
        let e = obs.update(&s, dt);
        out.t.push(tk);
        out.slope.push(e.slope);
        out.bank.push(e.bank);
        out.roll.push((e.slope.cos() * e.roll.sin()).asin());
        out.speed.push(e.speed);
        out.accel.push(e.accel);
        out.fx.push(e.fx);
        out.valid.push(if e.valid { 1.0 } else { 0.0 });
    }
    out.roll_gradient = obs.roll_gradient().gradient_deg();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roll_gradient_of_reads_a_number_or_the_vehicles_springs() {
        let bmw = CarParams::bmw_320i();
        assert_eq!(roll_gradient_of("7", &bmw, "bmw-320i").unwrap(), 7.0);
        assert_eq!(
            roll_gradient_of("vehicle", &bmw, "bmw-320i").unwrap(),
            bmw.roll_gradient_deg()
        );
        assert!(matches!(
            roll_gradient_of("1.5", &bmw, "bmw-320i"),
            Err(CarError::RollGradient(g)) if g == 1.5
        ));
        assert!(matches!(
            roll_gradient_of("stiff", &bmw, "bmw-320i"),
            Err(CarError::RollGradientSpec(_))
        ));
        assert!(matches!(
            roll_gradient_of("inf", &bmw, "bmw-320i"),
            Err(CarError::RollGradientSpec(_))
        ));
        // A car stiff enough to leave the range names itself.
        let mut stiff = bmw.clone();
        stiff.set_roll_gradient(1.0, 0.5);
        let e = roll_gradient_of("vehicle", &stiff, "stiff.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("stiff.toml") && e.contains("1.00 deg/g"), "{e}");
    }
}
