//! IMU and GNSS grades, their ranges and the sensor configuration drawn
//! for a machine (sources in the parent module's docs).

use super::machines::Machine;
use super::{Span, DEG};
use crate::scenario::Kind;
use crate::sensors::{AccelConfig, GnssConfig, GyroConfig, SensorConfig};
use rand::Rng;

/// Inertial sensor grade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ImuGrade {
    /// Smartphone on a holder.
    Phone,
    /// Automotive MEMS.
    Automotive,
    /// Tactical-grade MEMS.
    Tactical,
}

impl ImuGrade {
    /// Name as printed.
    pub fn name(self) -> &'static str {
        match self {
            ImuGrade::Phone => "phone",
            ImuGrade::Automotive => "automotive",
            ImuGrade::Tactical => "tactical",
        }
    }
}

/// GNSS receiver grade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GnssGrade {
    /// 1 Hz bike computer that smooths its own positions.
    BikeComputer1Hz,
    /// 1 Hz phone.
    Phone1Hz,
    /// 10 Hz logger.
    Logger10Hz,
    /// 25 Hz logger.
    Logger25Hz,
}

impl GnssGrade {
    /// Name as printed.
    pub fn name(self) -> &'static str {
        match self {
            GnssGrade::BikeComputer1Hz => "bike-computer-1hz",
            GnssGrade::Phone1Hz => "phone-1hz",
            GnssGrade::Logger10Hz => "logger-10hz",
            GnssGrade::Logger25Hz => "logger-25hz",
        }
    }
    /// Fix rate, Hz.
    pub fn rate(self) -> f64 {
        match self {
            GnssGrade::BikeComputer1Hz | GnssGrade::Phone1Hz => 1.0,
            GnssGrade::Logger10Hz => 10.0,
            GnssGrade::Logger25Hz => 25.0,
        }
    }
    /// Ranges of horizontal sigma (m), latency (s), velocity noise (m/s)
    /// and smoothing alpha.
    pub fn ranges(self) -> GnssRanges {
        let s = Span::new;
        match self {
            GnssGrade::BikeComputer1Hz => GnssRanges {
                horizontal_sigma: s(2.0, 3.5),
                latency: s(0.2, 1.0),
                speed_sigma: s(0.1, 0.3),
                smoothing_alpha: s(0.3, 0.7),
            },
            GnssGrade::Phone1Hz => GnssRanges {
                horizontal_sigma: s(2.0, 5.0),
                latency: s(0.1, 0.5),
                speed_sigma: s(0.2, 0.5),
                smoothing_alpha: s(1.0, 1.0),
            },
            GnssGrade::Logger10Hz => GnssRanges {
                horizontal_sigma: s(0.8, 2.0),
                latency: s(0.05, 0.15),
                speed_sigma: s(0.05, 0.15),
                smoothing_alpha: s(1.0, 1.0),
            },
            GnssGrade::Logger25Hz => GnssRanges {
                horizontal_sigma: s(0.5, 1.5),
                latency: s(0.03, 0.1),
                speed_sigma: s(0.03, 0.1),
                smoothing_alpha: s(1.0, 1.0),
            },
        }
    }
}

/// A GNSS grade's ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssRanges {
    /// Gauss-Markov horizontal sigma, m.
    pub horizontal_sigma: Span,
    /// Latency, s.
    pub latency: Span,
    /// Velocity noise, m/s.
    pub speed_sigma: Span,
    /// Receiver smoothing alpha (1 = none).
    pub smoothing_alpha: Span,
}

pub(super) fn draw_sensors(
    rng: &mut impl Rng,
    kind: Kind,
    m: &Machine,
    imu: ImuGrade,
    gnss: GnssGrade,
) -> SensorConfig {
    let mut c = match kind {
        Kind::Motorcycle => SensorConfig::motorcycle(),
        Kind::Bicycle => SensorConfig::bicycle(),
    };
    let s = Span::new;
    match imu {
        ImuGrade::Phone => {
            c.gyro = GyroConfig::phone_gyro();
            c.accel = AccelConfig::phone_accel();
            c.gyro.turn_on_bias_max = s(0.5, 3.0).draw(rng) * DEG;
            c.gyro.noise_density *= s(0.8, 1.5).draw(rng);
            let mis = s(1.0, 3.0).draw(rng) * DEG;
            c.gyro.misalignment_sigma = mis;
            c.accel.misalignment_sigma = mis;
            c.accel.turn_on_bias_sigma = s(0.05, 0.4).draw(rng);
        }
        ImuGrade::Automotive => {
            c.gyro = GyroConfig::automotive_gyro();
            c.accel = AccelConfig::automotive_accel();
            c.gyro.turn_on_bias_max = s(0.3, 1.5).draw(rng) * DEG;
            c.gyro.noise_density = s(0.005, 0.02).draw(rng) * DEG;
            c.gyro.bandwidth = s(10.0, 25.0).draw(rng);
        }
        ImuGrade::Tactical => {
            c.gyro = GyroConfig::tactical_gyro();
            c.accel = AccelConfig::tactical_accel();
            c.gyro.turn_on_bias_max *= s(0.5, 2.0).draw(rng);
        }
    }
    let g = gnss.ranges();
    c.gnss = GnssConfig {
        rate: gnss.rate(),
        latency: g.latency.draw(rng),
        horizontal_sigma: g.horizontal_sigma.draw(rng),
        horizontal_white: 0.2 * g.horizontal_sigma.draw(rng),
        vertical_sigma: 2.0 * g.horizontal_sigma.draw(rng),
        speed_sigma: g.speed_sigma.draw(rng),
        smoothing_alpha: g.smoothing_alpha.draw(rng),
        doppler: rng.random_bool(0.5),
        ..GnssConfig::default()
    };
    c.encoder.radius = m.wheel_radius;
    c.encoder.ct = m.tyre_radius;
    if m.class.is_bicycle() {
        // Phone or bike computer on the handlebar, antenna in it.
        let arm = [s(0.25, 0.4).draw(rng), 0.0, -s(0.85, 1.0).draw(rng)];
        c.mount.imu_lever_arm = arm;
        c.mount.gnss_lever_arm = arm;
    } else {
        c.mount.imu_lever_arm = [s(0.1, 0.4).draw(rng), 0.0, -s(0.5, 0.7).draw(rng)];
        c.mount.gnss_lever_arm = [-s(0.2, 0.5).draw(rng), 0.0, -s(0.9, 1.1).draw(rng)];
    }
    c
}
