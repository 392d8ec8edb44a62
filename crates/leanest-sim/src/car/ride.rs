//! A car ride: the scenario's course driven, measured, tabulated in the
//! canonical log's columns plus the truth (`*_ref`).
//!
//! Each fine sample `k` is emitted once step `k + 1` is known, so that the
//! body's angular acceleration (for the IMU's lever arm) is the central
//! difference `(w[k+1/2] - w[k-1/2]) / dt` of the body rates of the
//! semi-implicit steps out of and into `k`, and the angle rates and speed
//! are the means of the semi-implicit steps into and out of `k` (the
//! central differences of the sampled angles and distance): the gyros are
//! then the derivative of the sampled attitude and the accelerometers the
//! second difference of the sampled position, to `O(dt^2)`.
//!
//! Truth angles: `slope_ref` and `bank_ref` are the road's (what the
//! observers estimate); `body_roll_ref`, `body_pitch_ref` and
//! `sideslip_ref` are the sprung body's roll, pitch and yaw relative to the
//! road (`rho`, `theta`, `beta` of [`super::body`]); `roll_ref`,
//! `pitch_ref`, `yaw_ref` are the body's attitude in the project's
//! `Rz Rx Ry` convention, and `road_roll_ref = roll_ref - bank_ref`.

use super::body::{euler_zxy, imu_specific_force, kinematics};
use super::config::CarConfig;
use super::driver::{Driver, DriverLimits};
use super::dynamics::{distribute, step, CarState};
use super::error::CarConfigError;
use super::scenario::{self, CarScenario, CAR_SCENARIOS};
use super::sensors::{truth_signals, CarSensors};
use crate::ride::SimulatedRide;
use crate::road::Course;
use leanest_core::observer::CarColumns;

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

/// Measured columns, canonical names: `t`, the observers' inputs
/// ([`CarColumns::NAMES`], one list for the simulator, the observers and
/// the bindings) and `speed`.
pub const MEASURED: [&str; 11] = {
    let mut out = [""; 11];
    out[0] = "t";
    let mut i = 0;
    while i < CarColumns::NAMES.len() {
        out[i + 1] = CarColumns::NAMES[i];
        i += 1;
    }
    out[10] = "speed";
    out
};
/// Truth columns.
pub const TRUTH: [&str; 23] = [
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
    "body_roll_ref",
    "body_pitch_ref",
    "sideslip_ref",
    "steer_ref",
    "gyro_x_ref",
    "gyro_y_ref",
    "gyro_z_ref",
    "acc_x_ref",
    "acc_z_ref",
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
    // The state k+1 and the body rates of the steps into k-1 and k (module docs).
    let rate_of = |x: &CarState| kinematics(p, road, x.s, x.v, x.accel, &x.relative()).rate;
    let mut next = x;
    let mut rates = [rate_of(&x), rate_of(&x)];
    let mut k = 0usize;
    while x.s < length {
        if x.t > t_max || (x.t > 20.0 && x.v < 0.05) {
            return Err(CarSimError::Stalled(x.s, length));
        }
        let demand = driver.torque(p, course, x.s, x.v, dt);
        let total = cfg.faults.torque_at(x.t).unwrap_or(demand);
        step(p, road, &mut x, distribute(p, total), dt);
        let w_next = rate_of(&x);
        let alpha: [f64; 3] = [0, 1, 2].map(|i| (w_next[i] - rates[0][i]) / (2.0 * dt));
        let cur = std::mem::replace(&mut next, x);
        rates = [rates[1], w_next];
        if k == 0 {
            // the initial state has no step into it
            k += 1;
            continue;
        }
        let mut rel = cur.relative();
        rel.beta_rate = 0.5 * (cur.slip.rate + x.slip.rate);
        rel.theta_rate = 0.5 * (cur.theta_rate + x.theta_rate);
        rel.rho_rate = 0.5 * (cur.rho_rate + x.rho_rate);
        let kin = kinematics(p, road, cur.s, 0.5 * (cur.v + x.v), x.accel, &rel);
        let f = imu_specific_force(&kin, alpha, h);
        let w = kin.rate;
        sensors.step(&truth_signals(&cur, f[0], f[1], w[0], w[2]));
        k += 1;
        if !(k - 1).is_multiple_of(sub) {
            continue;
        }
        let t = cur.t;
        let mut m = sensors.read(t);
        cfg.faults.apply_dropouts(t, &mut m[..4]);
        let (sigma, chi, kappa) = (road.slope(cur.s), road.bank(cur.s), road.curvature(cur.s));
        let (roll, pitch, yaw) = euler_zxy(&kin.attitude);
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
            t,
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
            cur.v,
            cur.accel,
            cur.v * cur.v * kappa * sigma.cos(),
            kappa,
            cur.s,
            cur.fx,
            cur.torque.iter().sum(),
            f[1],
            cur.rho,
            cur.theta,
            cur.slip.beta,
            cur.slip.steer,
            w[0],
            w[1],
            w[2],
            f[0],
            f[2],
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
        if (k - 1).is_multiple_of(sub * 1000) {
            progress((cur.s / length).min(1.0));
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
