//! A car ride: the scenario's course driven, measured, tabulated in the
//! canonical log's columns plus the truth (`*_ref`).

use super::config::CarConfig;
use super::driver::{Driver, DriverLimits};
use super::dynamics::{distribute, lateral_specific_force, road_at, step, CarState};
use super::error::CarConfigError;
use super::scenario::{self, CarScenario, CAR_SCENARIOS};
use super::sensors::{truth_signals, CarSensors};
use crate::ride::SimulatedRide;
use crate::road::Course;
use leanest_core::G;

/// Internal simulation rate, Hz.
pub const FINE_RATE: f64 = 1000.0;

/// Why a car ride could not be simulated.
#[derive(Debug, thiserror::Error)]
pub enum CarSimError {
    /// The rate is not a positive finite number up to the fine rate.
    #[error("output rate must be a number of Hz in (0, {FINE_RATE}], got {0}")]
    Rate(f64),
    /// No car scenario of that name.
    #[error("no car scenario named '{name}'; choose one of: {}", choices.join(", "))]
    Unknown {
        /// The name given.
        name: String,
        /// The scenarios there are.
        choices: Vec<&'static str>,
    },
    /// A bad configuration value.
    #[error("car configuration: {0}")]
    Config(#[from] CarConfigError),
    /// The car stopped before the end of the road.
    #[error("the car stalled at {0:.0} m of {1:.0} m")]
    Stalled(f64, f64),
}

/// Measured columns, canonical names.
pub const MEASURED: [&str; 11] = [
    "t",
    "wheel_speed_fl",
    "wheel_speed_fr",
    "wheel_speed_rl",
    "wheel_speed_rr",
    "drive_torque",
    "acc_x",
    "acc_y",
    "gyro_x",
    "gyro_z",
    "speed",
];
/// Truth columns.
pub const TRUTH: [&str; 14] = [
    "slope_ref",
    "bank_ref",
    "roll_ref",
    "road_roll_ref",
    "pitch_ref",
    "yaw_ref",
    "speed_ref",
    "acc_long_ref",
    "acc_lat_ref",
    "curvature_ref",
    "distance_ref",
    "fx_ref",
    "drive_torque_ref",
    "acc_y_ref",
];

/// Simulate the named car scenario (`car-hills`, ...) with optional TOML
/// overrides (`[vehicle]`, `[sensors]` keys; see [`CarConfig`]).
pub fn simulate_named(
    name: &str,
    overrides: Option<&str>,
    seed: u64,
    rate: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<SimulatedRide, CarSimError> {
    let sc = scenario::find(name).ok_or_else(|| CarSimError::Unknown {
        name: name.to_string(),
        choices: CAR_SCENARIOS.iter().map(|s| s.name).collect(),
    })?;
    let cfg = config_for(sc, overrides)?;
    simulate(sc, &cfg, seed, rate, progress)
}

/// The default configuration of `sc`, with `overrides` applied.
pub fn config_for(sc: &CarScenario, overrides: Option<&str>) -> Result<CarConfig, CarSimError> {
    let base = super::params::CarParams::preset(sc.preset).ok_or_else(|| {
        CarConfigError::UnknownPreset {
            name: sc.preset.to_string(),
            presets: &super::params::CarParams::PRESETS,
        }
    })?;
    let cfg = CarConfig::new(base);
    match overrides {
        None => Ok(cfg),
        Some(text) => Ok(cfg.with_overrides(text)?),
    }
}

/// Simulate scenario `sc` with `cfg`.
pub fn simulate(
    sc: &CarScenario,
    cfg: &CarConfig,
    seed: u64,
    rate: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<SimulatedRide, CarSimError> {
    let course = sc.course();
    let mut ride = simulate_course(&course, cfg, seed, rate, progress)?;
    ride.scenario = sc.name.to_string();
    Ok(ride)
}

/// Simulate any course with `cfg` (tests build their own courses).
pub fn simulate_course(
    course: &Course,
    cfg: &CarConfig,
    seed: u64,
    rate: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<SimulatedRide, CarSimError> {
    if !(rate.is_finite() && rate > 0.0 && rate <= FINE_RATE) {
        return Err(CarSimError::Rate(rate));
    }
    let p = &cfg.vehicle;
    p.check()?;
    let sub = (FINE_RATE / rate).round().max(1.0) as usize;
    let dt = 1.0 / (rate * sub as f64);
    cfg.sensors.check(dt)?;
    cfg.faults.check()?;
    let road = &course.road;
    let length = road.length();
    let v0 = course.target_speed(0.0);
    let mut x = CarState::rolling(p, v0);
    let mut driver = Driver::new(DriverLimits::default());
    let mut sensors = CarSensors::new(&cfg.sensors, seed, dt, 1.0 / rate);
    let t_max = length / 2.0 + 120.0;
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); MEASURED.len() + TRUTH.len()];
    let h = p.sprung_cg_height;
    let mut k = 0usize;
    while x.s < length {
        if x.t > t_max || (x.t > 20.0 && x.v < 0.05) {
            return Err(CarSimError::Stalled(x.s, length));
        }
        let demand = driver.torque(p, course, x.s, x.v, dt);
        let total = cfg.faults.torque_at(x.t).unwrap_or(demand);
        step(p, road, &mut x, distribute(p, total), dt);
        let (sigma, sigma_s, chi, chi_s, kappa) = road_at(road, x.s);
        let phi = chi + x.rho;
        let fy = lateral_specific_force(x.v, kappa, sigma, sigma_s, phi);
        let acc_y = fy + h * x.rho_accel;
        let acc_x = x.accel + G * sigma.sin();
        let yaw_rate = x.v * kappa;
        let phi_rate = x.v * chi_s + x.rho_rate;
        let gp = phi_rate - yaw_rate * sigma.sin();
        let gr = yaw_rate * sigma.cos() * phi.cos() - x.v * sigma_s * phi.sin();
        sensors.step(&truth_signals(&x, acc_x, acc_y, gp, gr));
        k += 1;
        if !k.is_multiple_of(sub) {
            continue;
        }
        let mut m = sensors.read(x.t);
        cfg.faults.apply_dropouts(x.t, &mut m[..4]);
        // Project attitude R = Rz Rx Ry from the car's Rz Ry Rx.
        let roll = (sigma.cos() * phi.sin()).asin();
        let pitch = (sigma.sin() / roll.cos()).clamp(-1.0, 1.0).asin();
        let yaw = leanest_core::kinematics::wrap_pi(
            road.heading(x.s) - (roll.sin() * pitch.sin()).atan2(pitch.cos()),
        );
        // A channel lost as NaN leaves the speed column to the others; one
        // that reads 0 is indistinguishable from a stopped wheel here and
        // still enters the mean, as it would in a real car's ECU.
        let (sum, n) = m[..4]
            .iter()
            .filter(|w| w.is_finite())
            .fold((0.0, 0.0), |(s, n), w| (s + w, n + 1.0));
        let speed = if n > 0.0 {
            p.wheel_radius * sum / n
        } else {
            f64::NAN
        };
        let row: [f64; MEASURED.len() + TRUTH.len()] = [
            x.t,
            m[0],
            m[1],
            m[2],
            m[3],
            m[4],
            m[5],
            m[6],
            m[7],
            m[8],
            speed,
            sigma,
            chi,
            roll,
            roll - chi,
            pitch,
            yaw,
            x.v,
            x.accel,
            x.v * x.v * kappa * sigma.cos(),
            kappa,
            x.s,
            x.fx,
            x.torque.iter().sum(),
            acc_y,
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
        if k.is_multiple_of(sub * 1000) {
            progress((x.s / length).min(1.0));
        }
    }
    progress(1.0);
    Ok(SimulatedRide {
        scenario: "car-course".to_string(),
        seed,
        rate,
        names: MEASURED
            .iter()
            .chain(TRUTH.iter())
            .map(|s| s.to_string())
            .collect(),
        columns: cols,
    })
}
