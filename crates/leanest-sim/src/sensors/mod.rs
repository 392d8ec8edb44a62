//! Virtual sensors: five gyros, three accelerometers, a wheel encoder and a
//! GNSS receiver, all reading the one [`TruthSample`] with the errors of real
//! hardware, deterministic from a seed.
//!
//! The simulator drives the suite on its fine grid and samples it at the
//! output instants:
//!
//! ```text
//! let mut sensors = Sensors::new(&cfg, seed, fine_dt, origin)?;
//! for each fine step:      sensors.step(&truth);   // filters, bias walks, counts
//! at each output instant:  let row = sensors.read(&truth);
//! ```
//!
//! Each sensor and each error term has its own random stream derived from the
//! seed ([`noise::stream`]), so adding a sensor or a term leaves every other
//! sensor's numbers unchanged. The signal chains are documented in
//! [`channel`] (gyros and accelerometers), [`accel`] (specific force at the
//! lever arm), [`encoder`] (wheel speed, and its bias at lean) and [`gnss`].

pub mod accel;
pub mod adc;
pub mod channel;
pub mod config;
pub mod encoder;
pub mod gnss;
pub mod gyro;
pub mod inertial_config;
pub mod lowpass;
pub mod noise;
pub mod validate;

pub use config::{
    AccelConfig, EncoderConfig, GnssConfig, GyroConfig, MountConfig, SensorConfig, SensorError,
};
pub use gnss::GnssFix;
pub use leanest_core::geodesy::Geodetic;

use crate::truth::TruthSample;
use accel::{specific_force, AccelSet};
use encoder::Encoder;
use gnss::Gnss;
use gyro::{ideal_rates, GyroSet};

/// Error-free readings at the same instant: the truth columns the scorer
/// compares against (exact body rates and exact specific force at the
/// accelerometer, no filter, no quantisation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IdealRow {
    /// Body roll rate, rad/s.
    pub gyro_x: f64,
    /// Body pitch rate, rad/s.
    pub gyro_y: f64,
    /// Body yaw rate, rad/s.
    pub gyro_z: f64,
    /// Rate about body y turned +45 degrees about x, rad/s.
    pub gyro_y45: f64,
    /// Rate about body z turned +45 degrees about x, rad/s.
    pub gyro_z45: f64,
    /// Specific force along body x at the lever arm, m/s^2.
    pub acc_x: f64,
    /// Specific force along body y, m/s^2.
    pub acc_y: f64,
    /// Specific force along body z, m/s^2.
    pub acc_z: f64,
}

/// What the sensors output at one instant (canonical column names).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorRow {
    /// Roll-rate gyro, rad/s.
    pub gyro_x: f64,
    /// Pitch-rate gyro, rad/s.
    pub gyro_y: f64,
    /// Yaw-rate gyro, rad/s.
    pub gyro_z: f64,
    /// 45-degree gyro on body y turned about x, rad/s.
    pub gyro_y45: f64,
    /// 45-degree gyro on body z turned about x, rad/s.
    pub gyro_z45: f64,
    /// Accelerometer x, m/s^2.
    pub acc_x: f64,
    /// Accelerometer y, m/s^2.
    pub acc_y: f64,
    /// Accelerometer z, m/s^2 (-G at rest, level).
    pub acc_z: f64,
    /// Wheel speed as the ECU computes it, m/s.
    pub speed: f64,
    /// GNSS fix, only at GNSS instants.
    pub gnss: Option<GnssFix>,
    /// Error-free values for the truth columns.
    pub ideal: IdealRow,
    /// Current total bias of gyros `[x, y, z, y45, z45]`, rad/s (truth for
    /// bias trackers).
    pub bias: [f64; 5],
}

/// The sensor suite (see module docs).
#[derive(Debug, Clone)]
pub struct Sensors {
    imu_lever_arm: [f64; 3],
    gyros: GyroSet,
    accels: AccelSet,
    encoder: Encoder,
    gnss: Gnss,
}

impl Sensors {
    /// Build the suite for a fine step of `fine_dt` s, its random errors
    /// drawn from `seed`, GNSS fixes expressed around `origin` (the NED
    /// origin of the truth). Fails on a configuration that cannot run.
    pub fn new(
        cfg: &SensorConfig,
        seed: u64,
        fine_dt: f64,
        origin: Geodetic,
    ) -> Result<Self, SensorError> {
        cfg.validate(fine_dt)?;
        Ok(Sensors {
            imu_lever_arm: cfg.mount.imu_lever_arm,
            gyros: GyroSet::new(&cfg.gyro, cfg.errors, seed, fine_dt),
            accels: AccelSet::new(&cfg.accel, cfg.errors, seed, fine_dt),
            encoder: Encoder::new(&cfg.encoder, cfg.errors, seed, fine_dt),
            gnss: Gnss::new(&cfg.gnss, &cfg.mount, cfg.errors, seed, fine_dt, origin),
        })
    }

    /// Advance every sensor over one fine step ending at `truth.t`.
    pub fn step(&mut self, truth: &TruthSample) {
        self.gyros.step(truth.omega);
        self.accels.step(specific_force(truth, self.imu_lever_arm));
        self.encoder.step(truth);
        self.gnss.step(truth);
    }

    /// Sample every output now (call after the step ending at `truth.t`).
    pub fn read(&mut self, truth: &TruthSample) -> SensorRow {
        let f = specific_force(truth, self.imu_lever_arm);
        let g = self.gyros.read(truth.omega);
        let a = self.accels.read(f);
        let w = ideal_rates(truth.omega);
        SensorRow {
            gyro_x: g[0],
            gyro_y: g[1],
            gyro_z: g[2],
            gyro_y45: g[3],
            gyro_z45: g[4],
            acc_x: a[0],
            acc_y: a[1],
            acc_z: a[2],
            speed: self.encoder.read(),
            gnss: self.gnss.read(truth),
            ideal: IdealRow {
                gyro_x: w[0],
                gyro_y: w[1],
                gyro_z: w[2],
                gyro_y45: w[3],
                gyro_z45: w[4],
                acc_x: f.x,
                acc_y: f.y,
                acc_z: f.z,
            },
            bias: self.gyros.bias(),
        }
    }

    /// The gyros (actual axes, gains, biases).
    pub fn gyros(&self) -> &GyroSet {
        &self.gyros
    }

    /// The accelerometers.
    pub fn accels(&self) -> &AccelSet {
        &self.accels
    }

    /// The wheel encoder.
    pub fn encoder(&self) -> &Encoder {
        &self.encoder
    }

    /// The GNSS receiver.
    pub fn gnss(&self) -> &Gnss {
        &self.gnss
    }
}
