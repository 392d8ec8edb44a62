//! One simulated ride: the scenario's course, ridden, measured, tabulated in
//! the canonical log's columns plus the truth (`*_ref`).

use crate::config::SimConfig;
use crate::drive::{drive, DriveError};
use crate::motion::Motion;
use crate::plan::plan;
use crate::road::Course;
use crate::scenario::Scenario;
use crate::sensors::{SensorError, Sensors};
use leanest_core::geodesy::Geodetic;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Lowest internal (fine) simulation rate, Hz: well above the 10 Hz gyro
/// bandwidth so the virtual sensors' filters see a smooth signal.
pub const MIN_FINE_RATE: f64 = 500.0;

/// A simulated ride as named columns on a uniform time grid. `NaN` marks "no
/// sample at this row" (GNSS between fixes).
#[derive(Debug, Clone)]
pub struct SimulatedRide {
    /// Scenario name.
    pub scenario: String,
    /// Seed of every random draw.
    pub seed: u64,
    /// Output rate, Hz.
    pub rate: f64,
    /// Column names, `t` first.
    pub names: Vec<String>,
    /// Column values, one vector per name.
    pub columns: Vec<Vec<f64>>,
}

impl SimulatedRide {
    /// Values of the column `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Why a ride could not be simulated.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The rate is not a positive finite number.
    #[error("output rate must be a positive number of Hz, got {0}")]
    Rate(f64),
    /// The rider could not finish the course.
    #[error(transparent)]
    Drive(#[from] DriveError),
    /// The sensor configuration is unusable.
    #[error(transparent)]
    Sensors(#[from] SensorError),
}

/// Measurement columns, in canonical order.
const MEASURED: [&str; 15] = [
    "t",
    "gyro_x",
    "gyro_y",
    "gyro_z",
    "gyro_y45",
    "gyro_z45",
    "acc_x",
    "acc_y",
    "acc_z",
    "speed",
    "lat",
    "lon",
    "alt",
    "gnss_speed",
    "course",
];
/// Truth columns.
const TRUTH: [&str; 30] = [
    "roll_ref",
    "pitch_ref",
    "yaw_ref",
    "road_roll_ref",
    "bank_ref",
    "slope_ref",
    "speed_ref",
    "acc_long_ref",
    "acc_lat_ref",
    "curvature_ref",
    "distance_ref",
    "pos_n_ref",
    "pos_e_ref",
    "pos_d_ref",
    "gyro_x_ref",
    "gyro_y_ref",
    "gyro_z_ref",
    "gyro_y45_ref",
    "gyro_z45_ref",
    "acc_x_ref",
    "acc_y_ref",
    "acc_z_ref",
    "gyro_x_bias_ref",
    "gyro_y_bias_ref",
    "gyro_z_bias_ref",
    "gyro_y45_bias_ref",
    "gyro_z45_bias_ref",
    "lat_ref",
    "lon_ref",
    "roll_cog_ref",
];

/// Simulate `scenario` with `cfg` at `rate` Hz. `progress` is called with the
/// fraction done, now and then.
pub fn simulate(
    scenario: &Scenario,
    cfg: &SimConfig,
    seed: u64,
    rate: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<SimulatedRide, SimError> {
    simulate_course(scenario.name, &scenario.course(), cfg, seed, rate, progress)
}

/// Simulate any `course` (a population draw's, or a test's own) with `cfg`
/// at `rate` Hz; `name` goes into [`SimulatedRide::scenario`]. [`simulate`] is this
/// with the scenario's fixed course.
pub fn simulate_course(
    name: &str,
    course: &Course,
    cfg: &SimConfig,
    seed: u64,
    rate: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<SimulatedRide, SimError> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(SimError::Rate(rate));
    }
    let sub = (MIN_FINE_RATE / rate).ceil().max(1.0) as usize;
    let fine_dt = 1.0 / (rate * sub as f64);
    let road = &course.road;
    let legs = plan(course, &cfg.vehicle);
    let longitudinal = drive(&legs, road.length(), &cfg.vehicle, &cfg.rider, fine_dt)?;
    // Independent streams: the rider's draws never shift the sensors' ones.
    let mut rider_rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5249_4445_5221);
    let motion = Motion::new(
        road,
        &longitudinal,
        &cfg.vehicle,
        &cfg.rider,
        &mut rider_rng,
    );
    progress(0.3);
    let origin = Geodetic {
        lat_deg: cfg.origin.lat_deg,
        lon_deg: cfg.origin.lon_deg,
        alt: cfg.origin.alt,
    };
    let ned = leanest_core::geodesy::LocalNed::new(origin);
    let mut sensors = Sensors::new(&cfg.sensors, seed, fine_dt, origin)?;
    let rows = (motion.len() - 1) / sub + 1;
    let mut cols: Vec<Vec<f64>> = (0..MEASURED.len() + TRUTH.len())
        .map(|_| Vec::with_capacity(rows))
        .collect();
    for k in 0..motion.len() {
        let truth = motion.sample(road, k);
        sensors.step(&truth);
        if k % sub != 0 {
            continue;
        }
        let m = sensors.read(&truth);
        let fix = m.gnss;
        let nan = f64::NAN;
        let (lat, lon, alt, gs, course) = fix.map_or((nan, nan, nan, nan, nan), |f| {
            (f.lat, f.lon, f.alt, f.gnss_speed, f.course)
        });
        let (heading, acc) = (road.heading(truth.distance), truth.acc);
        let acc_lat = -heading.sin() * acc.n + heading.cos() * acc.e;
        let geo = ned.to_geodetic(truth.pos);
        let i = &m.ideal;
        let row: [f64; MEASURED.len() + TRUTH.len()] = [
            truth.t,
            m.gyro_x,
            m.gyro_y,
            m.gyro_z,
            m.gyro_y45,
            m.gyro_z45,
            m.acc_x,
            m.acc_y,
            m.acc_z,
            m.speed,
            lat,
            lon,
            alt,
            gs,
            course,
            truth.att.roll,
            truth.att.pitch,
            truth.att.yaw,
            truth.road_roll,
            truth.bank,
            truth.slope,
            truth.speed,
            truth.accel_long,
            acc_lat,
            truth.curvature,
            truth.distance,
            truth.pos.n,
            truth.pos.e,
            truth.pos.d,
            i.gyro_x,
            i.gyro_y,
            i.gyro_z,
            i.gyro_y45,
            i.gyro_z45,
            i.acc_x,
            i.acc_y,
            i.acc_z,
            m.bias[0],
            m.bias[1],
            m.bias[2],
            m.bias[3],
            m.bias[4],
            geo.lat_deg,
            geo.lon_deg,
            motion.roll_cog(k),
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
        if k % (sub * 2000) == 0 {
            progress(0.3 + 0.7 * k as f64 / motion.len() as f64);
        }
    }
    progress(1.0);
    Ok(SimulatedRide {
        scenario: name.to_string(),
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
