//! Populations: every two-wheeler scenario as a FAMILY of rides drawn from a
//! seed, and the tune/test split of the seeds (issue 20).
//!
//! A [`Family`] keeps its scenario's character (a track, a mountain pass, a
//! criterium) and draws everything else: the road (layout, grades, bank,
//! unevenness, target speeds), the machine, the rider and the sensors.
//! [`Family::draw`] returns a [`Draw`]: the concrete [`Course`] and
//! [`SimConfig`] that [`crate::ride::simulate_course`] rides, so a bench runs
//! `family.draw(seed).simulate(rate, ..)` instead of one fixed ride. A draw
//! is a pure function of `(family, seed)`; the seed also seeds the ride's own
//! random streams (rider oscillation, sensor errors). The scenario's fixed
//! default ride ([`crate::scenario::SCENARIOS`]) is untouched.
//!
//! The car scenarios get the same treatment in [`CAR_FAMILIES`] /
//! [`CarFamily::draw`] / [`CarDraw::simulate`].
//!
//! Seeds come in two disjoint halves, [`Split::Tune`] (`1000..2000`) and
//! [`Split::Test`] (`2000..3000`): choose defaults on `tune`, report `test`.
//!
//! # Ranges and where they come from
//!
//! Uniform draws in `[lo, hi]` unless said otherwise; "assumed" marks a
//! judgement, not a source. docs/populations.md has the same table.
//!
//! **Riders** ([`RIDER`]):
//! - lean lead 0-0.3 s and Gaussian smoothing 0.02-0.2 s (issue 20 asks for
//!   0-0.2 s; the old single rider had 0.15 s and 0.12 s). The floor is
//!   physical: the lean follows the balance lean, whose rate steps at every
//!   clothoid joint (`dphi/dt ~ v^3 dkappa/ds / g`, ~1.6 rad/s entering a
//!   50 m corner at 25 m/s over 20 m); unsmoothed that is an impulse of roll
//!   acceleration, and at 0.02 s already ~30 rad/s^2;
//! - body lean relative to the machine, `beta = body_lean tanh(phi_c / 20 deg)`
//!   (lean-in / hang-off positive; 90 % of it at 30 deg of combined lean): sport 0-15 deg (issue 20; track riders'
//!   hang-off), tourer 0-8 deg, scooter -5 to 5 deg (lean-out possible),
//!   bicycles -3 to 3 deg (all three assumed). The machine leans
//!   `share * beta` less than the combined centre of mass, with
//!   `share = m_r h_r / (m h)` from the drawn masses and heights;
//! - motorcycle rider roll oscillation 0-0.6 deg at 0.6-2 Hz (assumed,
//!   around the old default 0.4 deg); bicycle pedalling sway at the cadence
//!   70-100 rpm (1.17-1.67 Hz; typical road cadences), 0.3-1.5 deg (assumed);
//! - braking: the rider uses 0.7-1.0 of `min(machine, scenario)` braking and
//!   0.8-1.0 of `min(machine clearance, scenario)` lean (assumed); trail
//!   braking 0-1 ([`VehicleConfig::trail_braking`]: 1 brakes along the whole
//!   friction ellipse deep into the clothoid entry, 0 on the friction
//!   diamond, mostly upright before the turn-in; assumed uniform);
//! - pace: every target speed times 0.85-1.1 (assumed), speed-tracking gain
//!   1.5-3 1/s and throttle lag 0.15-0.3 s (assumed, around 2 and 0.2).
//!
//! **Machines** ([`MachineClass::ranges`]): masses, centre-of-gravity
//! heights and roll radii of gyration of the magnitudes Cossalter,
//! *Motorcycle Dynamics* (2nd ed., 2006, ch. 1 and the example vehicles'
//! data) gives for sport motorcycles, tourers and scooters, and of the
//! benchmark bicycle (Meijaard et al. 2007, rear frame with rider 85 kg,
//! `I_xx` 9.2 kg m^2, i.e. `k ~ 0.33 m`) for bicycles; widths of the ranges
//! assumed. Tyre cross-section (crown) radius from tyre catalogues' section
//! widths (half the width): 25-32 mm road tyres 12.5-16 mm, 2.1-2.5" MTB
//! tyres 27-32 mm, 110/70-130/70 scooter tyres 55-65 mm, 180/55-190/55
//! sport rear 70-95 mm (Boniolo's 0.07 m for a 180/55 at the low end, half
//! of 190 mm at the high end). Riders 55-100 kg (assumed, adult range).
//!
//! **Roads**: each family's generator (see [`Family`]) draws the layout; on
//! top, long-wavelength vertical unevenness of ISO 8608 displacement PSD
//! `Gd(n) = Gd(n0) (n / n0)^-2`, `n0 = 0.1` cycle/m, `Gd(n0)` log-uniform in
//! 4e-6 to 256e-6 m^3 (class A to the middle of class C), over wavelengths
//! 20-100 m (the band a body follows quasi-statically; shorter wavelengths
//! are the suspension's business and not modelled), as a slope perturbation
//! after the opening straight.
//!
//! **Sensors** ([`ImuGrade`], [`GnssGrade`]):
//! - phone IMU: gyro zero-rate offset up to 0.5-3 deg/s (Bosch BMI160
//!   datasheet: +-3 deg/s), noise 0.007 deg/s/sqrt(Hz) x 0.8-1.5 (BMI160),
//!   axis misalignment 1-3 deg sigma (a handlebar holder, assumed);
//!   accelerometer offset sigma 0.05-0.4 m/s^2 (BMI160: +-40 mg);
//! - automotive MEMS: turn-on bias 0.3-1.5 deg/s, noise 0.005-0.02
//!   deg/s/sqrt(Hz), bandwidth 10-25 Hz (around the existing preset, itself
//!   Boniolo's test bike; widths assumed);
//! - tactical: [`GyroConfig::tactical_gyro`] (ADIS16495 class) with bias x
//!   0.5-2 (assumed);
//! - GNSS: 1 Hz bike computer (2-3.5 m, 0.2-1.0 s latency incl. logging, own
//!   alpha-beta smoothing with alpha 0.3-0.7; Zignoli realigned ~0.9 s), 1 Hz
//!   phone (2-5 m, 0.1-0.5 s; assumed), 10 Hz logger (0.8-2 m, 0.05-0.15 m/s,
//!   of the order of u-blox M8-class datasheet figures; widths assumed), 25 Hz
//!   logger (0.5-1.5 m, 0.03-0.1 m/s; u-blox M10 / F9-class receivers reach
//!   25 Hz; accuracies assumed); each with Doppler speed and course with
//!   probability 1/2.
//!
//! # Not modelled (yet)
//! - a mount that is not quite rigid (only a fixed, per-axis misalignment);
//! - the lean as a dynamic pendulum: the lean is the balance of the path's
//!   specific force, led and smoothed, so it never over- or undershoots;
//! - in the car families ([`CAR_FAMILIES`]: preset, payload 0-300 kg,
//!   sensor grade, drive-torque offset bound 2-20 N m, road and pace drawn),
//!   side slip, suspension pitch from longitudinal load transfer and tyre
//!   load sensitivity: the car simulator has none of them yet (it has roll
//!   on the suspension from the lateral specific force);
//! - road roughness below 20 m wavelength, and the vibration it causes.
//!
//! docs/populations.md has the tables, the tests and what the kinematic
//! test found in the simulator.

use crate::config::{Origin, SimConfig};
use crate::ride::{simulate_course, SimError, SimulatedRide};
use crate::road::{Course, RoadBuilder, Unevenness};
use crate::scenario::{self, Kind, Scenario};
use crate::sensors::{AccelConfig, GnssConfig, GyroConfig, SensorConfig};
use crate::vehicle::{RiderConfig, VehicleConfig};
use leanest_core::G;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::ops::Range;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Seeds of the tuning half.
pub const TUNE_SEEDS: Range<u64> = 1_000..2_000;
/// Seeds of the reporting half.
pub const TEST_SEEDS: Range<u64> = 2_000..3_000;

/// One half of the seeds: tune defaults on one, report the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Split {
    /// Seeds every default and tuned constant is chosen on.
    Tune,
    /// Seeds the README reports.
    Test,
}

impl Split {
    /// Both halves.
    pub const ALL: [Split; 2] = [Split::Tune, Split::Test];

    /// The half's seed range.
    pub fn range(self) -> Range<u64> {
        match self {
            Split::Tune => TUNE_SEEDS,
            Split::Test => TEST_SEEDS,
        }
    }

    /// The first `n` seeds of the half (all of them if `n` is larger).
    pub fn seeds(self, n: usize) -> Vec<u64> {
        self.range().take(n).collect()
    }

    /// The half `seed` belongs to, if any.
    pub fn of(seed: u64) -> Option<Split> {
        Split::ALL.into_iter().find(|s| s.range().contains(&seed))
    }

    /// `tune` or `test`.
    pub fn name(self) -> &'static str {
        match self {
            Split::Tune => "tune",
            Split::Test => "test",
        }
    }

    /// Parse `tune` or `test`.
    pub fn from_name(name: &str) -> Option<Split> {
        Split::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// A closed range `[lo, hi]` a quantity is drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Lowest value.
    pub lo: f64,
    /// Highest value.
    pub hi: f64,
}

impl Span {
    const fn new(lo: f64, hi: f64) -> Span {
        Span { lo, hi }
    }
    /// Whether `x` lies in the range.
    pub fn contains(&self, x: f64) -> bool {
        x >= self.lo && x <= self.hi
    }
    fn draw(&self, rng: &mut impl Rng) -> f64 {
        if self.hi > self.lo {
            rng.random_range(self.lo..=self.hi)
        } else {
            self.lo
        }
    }
}

/// The rider's ranges (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiderRanges {
    /// Lean lead, s.
    pub lean_lead: Span,
    /// Lean smoothing (Gaussian sigma), s.
    pub lean_smoothing: Span,
    /// Rider mass, kg.
    pub mass: Span,
    /// Motorcycle rider roll oscillation, degrees.
    pub roll_oscillation_deg: Span,
    /// Bicycle pedalling sway, degrees.
    pub pedalling_sway_deg: Span,
    /// Cadence, revolutions per minute.
    pub cadence_rpm: Span,
    /// Fraction of the available braking the rider uses.
    pub brake_use: Span,
    /// Fraction of the available lean the rider uses.
    pub lean_use: Span,
    /// Trail braking (see [`VehicleConfig::trail_braking`]).
    pub trail_braking: Span,
    /// Target-speed factor.
    pub pace: Span,
    /// Speed-tracking gain, 1/s.
    pub speed_gain: Span,
    /// Throttle lag, s.
    pub accel_lag: Span,
}

/// The rider's ranges.
pub const RIDER: RiderRanges = RiderRanges {
    lean_lead: Span::new(0.0, 0.3),
    lean_smoothing: Span::new(0.02, 0.2),
    mass: Span::new(55.0, 100.0),
    roll_oscillation_deg: Span::new(0.0, 0.6),
    pedalling_sway_deg: Span::new(0.3, 1.5),
    cadence_rpm: Span::new(70.0, 100.0),
    brake_use: Span::new(0.7, 1.0),
    lean_use: Span::new(0.8, 1.0),
    trail_braking: Span::new(0.0, 1.0),
    pace: Span::new(0.85, 1.1),
    speed_gain: Span::new(1.5, 3.0),
    accel_lag: Span::new(0.15, 0.3),
};

/// A class of machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MachineClass {
    /// Road bicycle.
    RoadBike,
    /// Mountain bike.
    Mtb,
    /// Sport motorcycle.
    SportMotorcycle,
    /// Touring motorcycle.
    Tourer,
    /// Scooter.
    Scooter,
}

/// A machine class's ranges (see module docs for the sources).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MachineRanges {
    /// Machine mass without rider, kg.
    pub mass: Span,
    /// Machine's own CoG height, m.
    pub cog_height: Span,
    /// Rider's CoG height on this machine, m.
    pub rider_cog_height: Span,
    /// Roll radius of gyration of machine and rider about their CoG, m.
    pub roll_gyration: Span,
    /// Pitch radius of gyration, m.
    pub pitch_gyration: Span,
    /// Tyre cross-section (crown) radius, m.
    pub tyre_radius: Span,
    /// Wheel rolling radius, m.
    pub wheel_radius: Span,
    /// Largest lean the machine's clearance allows, degrees.
    pub lean_clearance_deg: Span,
    /// Largest acceleration, m/s^2.
    pub accel_max: Span,
    /// Largest braking, m/s^2.
    pub brake_max: Span,
    /// Suspension pitch per g, degrees.
    pub pitch_per_g_deg: Span,
    /// Pitch mode frequency, Hz.
    pub pitch_freq_hz: Span,
    /// Body lean relative to the machine, degrees (lean-in positive).
    pub body_lean_deg: Span,
}

impl MachineClass {
    /// Name as printed.
    pub fn name(self) -> &'static str {
        match self {
            MachineClass::RoadBike => "road-bike",
            MachineClass::Mtb => "mtb",
            MachineClass::SportMotorcycle => "sport",
            MachineClass::Tourer => "tourer",
            MachineClass::Scooter => "scooter",
        }
    }

    /// The class's ranges.
    pub fn ranges(self) -> MachineRanges {
        let s = Span::new;
        match self {
            MachineClass::RoadBike => MachineRanges {
                mass: s(7.0, 10.0),
                cog_height: s(0.5, 0.6),
                rider_cog_height: s(1.0, 1.2),
                roll_gyration: s(0.3, 0.38),
                pitch_gyration: s(0.45, 0.6),
                tyre_radius: s(0.0125, 0.016),
                wheel_radius: s(0.33, 0.345),
                lean_clearance_deg: s(42.0, 45.0),
                accel_max: s(1.0, 2.0),
                brake_max: s(3.5, 5.0),
                pitch_per_g_deg: s(0.5, 1.0),
                pitch_freq_hz: s(2.0, 3.0),
                body_lean_deg: s(-3.0, 3.0),
            },
            MachineClass::Mtb => MachineRanges {
                mass: s(12.0, 15.0),
                cog_height: s(0.5, 0.6),
                rider_cog_height: s(0.95, 1.15),
                roll_gyration: s(0.3, 0.38),
                pitch_gyration: s(0.45, 0.6),
                tyre_radius: s(0.027, 0.032),
                wheel_radius: s(0.35, 0.37),
                lean_clearance_deg: s(42.0, 45.0),
                accel_max: s(1.0, 2.5),
                brake_max: s(3.5, 5.0),
                pitch_per_g_deg: s(1.0, 2.0),
                pitch_freq_hz: s(1.5, 2.5),
                body_lean_deg: s(-3.0, 3.0),
            },
            MachineClass::SportMotorcycle => MachineRanges {
                mass: s(180.0, 215.0),
                cog_height: s(0.5, 0.58),
                rider_cog_height: s(0.8, 0.95),
                roll_gyration: s(0.3, 0.4),
                pitch_gyration: s(0.5, 0.65),
                tyre_radius: s(0.07, 0.095),
                wheel_radius: s(0.3, 0.32),
                lean_clearance_deg: s(55.0, 58.0),
                accel_max: s(5.0, 8.0),
                brake_max: s(8.5, 10.0),
                pitch_per_g_deg: s(2.5, 4.5),
                pitch_freq_hz: s(1.3, 2.0),
                body_lean_deg: s(0.0, 15.0),
            },
            MachineClass::Tourer => MachineRanges {
                mass: s(280.0, 380.0),
                cog_height: s(0.55, 0.65),
                rider_cog_height: s(0.85, 1.0),
                roll_gyration: s(0.32, 0.42),
                pitch_gyration: s(0.55, 0.7),
                tyre_radius: s(0.07, 0.09),
                wheel_radius: s(0.31, 0.33),
                lean_clearance_deg: s(40.0, 45.0),
                accel_max: s(3.5, 5.5),
                brake_max: s(7.0, 9.0),
                pitch_per_g_deg: s(2.5, 4.0),
                pitch_freq_hz: s(1.2, 1.8),
                body_lean_deg: s(0.0, 8.0),
            },
            MachineClass::Scooter => MachineRanges {
                mass: s(110.0, 180.0),
                cog_height: s(0.4, 0.5),
                rider_cog_height: s(0.85, 1.0),
                roll_gyration: s(0.28, 0.36),
                pitch_gyration: s(0.45, 0.6),
                tyre_radius: s(0.055, 0.065),
                wheel_radius: s(0.24, 0.29),
                lean_clearance_deg: s(38.0, 42.0),
                accel_max: s(2.0, 3.5),
                brake_max: s(5.0, 7.5),
                pitch_per_g_deg: s(3.0, 5.0),
                pitch_freq_hz: s(1.3, 2.0),
                body_lean_deg: s(-5.0, 5.0),
            },
        }
    }

    fn is_bicycle(self) -> bool {
        matches!(self, MachineClass::RoadBike | MachineClass::Mtb)
    }
}

/// One drawn machine with its rider.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Machine {
    /// The class it was drawn from.
    pub class: MachineClass,
    /// Machine mass, kg.
    pub mass: f64,
    /// Rider mass, kg.
    pub rider_mass: f64,
    /// Machine's own CoG height, m.
    pub machine_cog_height: f64,
    /// Rider's CoG height, m.
    pub rider_cog_height: f64,
    /// CoG height of machine and rider together, m (what the motion uses).
    pub cog_height: f64,
    /// Roll inertia of machine and rider about their CoG, kg m^2.
    pub roll_inertia: f64,
    /// Pitch inertia about their CoG, kg m^2.
    pub pitch_inertia: f64,
    /// Tyre cross-section radius, m.
    pub tyre_radius: f64,
    /// Wheel rolling radius, m.
    pub wheel_radius: f64,
    /// Lean clearance, degrees.
    pub lean_clearance_deg: f64,
    /// The body-lean share `m_r h_r / (m h)` (see [`RiderConfig::body_lean_share`]).
    pub body_lean_share: f64,
}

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

/// Range of the ISO 8608 unevenness coefficient `Gd(n0)`, m^3 (log-uniform).
pub const UNEVENNESS_GD: Span = Span::new(4e-6, 256e-6);
/// Spatial-frequency band of the unevenness, cycles/m (wavelengths 20-100 m).
pub const UNEVENNESS_BAND: Span = Span::new(0.01, 0.05);

/// A family: a scenario's character with everything else drawn.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// Name (the scenario's).
    pub name: &'static str,
    /// One line on what varies.
    pub description: &'static str,
    /// Machine classes drawn from (uniformly).
    pub machines: &'static [MachineClass],
    /// IMU grades drawn from.
    pub imus: &'static [ImuGrade],
    /// GNSS grades drawn from.
    pub gnss: &'static [GnssGrade],
    road: fn(&mut ChaCha8Rng, f64) -> Course,
}

const MOTO_IMU: &[ImuGrade] = &[ImuGrade::Automotive, ImuGrade::Tactical, ImuGrade::Phone];
const MOTO_GNSS: &[GnssGrade] = &[
    GnssGrade::Logger10Hz,
    GnssGrade::Logger25Hz,
    GnssGrade::Phone1Hz,
];
const BIKE_IMU: &[ImuGrade] = &[ImuGrade::Phone, ImuGrade::Automotive];
const BIKE_GNSS: &[GnssGrade] = &[
    GnssGrade::BikeComputer1Hz,
    GnssGrade::Phone1Hz,
    GnssGrade::Logger10Hz,
];
const SPORT: &[MachineClass] = &[MachineClass::SportMotorcycle];
const ROAD_MOTO: &[MachineClass] = &[MachineClass::SportMotorcycle, MachineClass::Tourer];
const ALL_MOTO: &[MachineClass] = &[
    MachineClass::SportMotorcycle,
    MachineClass::Tourer,
    MachineClass::Scooter,
];
const ROAD_BIKE: &[MachineClass] = &[MachineClass::RoadBike];
const ANY_BIKE: &[MachineClass] = &[MachineClass::RoadBike, MachineClass::Mtb];

/// Every family, one per two-wheeler scenario, in the scenarios' order.
pub const FAMILIES: &[Family] = &[
    Family {
        name: "motorcycle-track",
        description: "circuits: 60-75 m/s straights, hairpins, chicanes and one long fast sweeper (200-400 m)",
        machines: SPORT,
        imus: MOTO_IMU,
        gnss: MOTO_GNSS,
        road: road_track,
    },
    Family {
        name: "motorcycle-country",
        description: "country roads: 50-250 m corners, grades to 8 %, bank to 8 deg",
        machines: ROAD_MOTO,
        imus: MOTO_IMU,
        gnss: MOTO_GNSS,
        road: road_country,
    },
    Family {
        name: "motorcycle-circles",
        description: "steering pad: 30-60 m circles at 10-50 deg lean both ways",
        machines: SPORT,
        imus: MOTO_IMU,
        gnss: MOTO_GNSS,
        road: road_circles,
    },
    Family {
        name: "motorcycle-slalom",
        description: "slalom: 8-12 reversals at 14-22 m/s on 25-50 m radii",
        machines: ROAD_MOTO,
        imus: MOTO_IMU,
        gnss: MOTO_GNSS,
        road: road_slalom,
    },
    Family {
        name: "motorcycle-city",
        description: "urban stop-and-go: 10-20 m junctions, standstills of 2-30 s, 8-14 m/s",
        machines: ALL_MOTO,
        imus: MOTO_IMU,
        gnss: MOTO_GNSS,
        road: road_city,
    },
    Family {
        name: "bicycle-descent",
        description: "descents at -4 to -8 %: long straights and 8-15 m hairpins",
        machines: ANY_BIKE,
        imus: BIKE_IMU,
        gnss: BIKE_GNSS,
        road: road_descent,
    },
    Family {
        name: "bicycle-criterium",
        description: "criteriums: 2-4 laps of 12-25 m corners at 11-14 m/s",
        machines: ROAD_BIKE,
        imus: BIKE_IMU,
        gnss: BIKE_GNSS,
        road: road_criterium,
    },
    Family {
        name: "motorcycle-mountain",
        description: "mountain passes: 12-40 m hairpins, grades to 10 %, bank to 8 deg, crests and dips in corners",
        machines: ALL_MOTO,
        imus: MOTO_IMU,
        gnss: MOTO_GNSS,
        road: road_motorcycle_mountain,
    },
    Family {
        name: "bicycle-mountain",
        description: "mountain descents at -5 to -10 %: 9-30 m banked hairpins, crests and dips in corners",
        machines: ANY_BIKE,
        imus: BIKE_IMU,
        gnss: BIKE_GNSS,
        road: road_bicycle_mountain,
    },
];

/// Look a family up by name.
pub fn family(name: &str) -> Option<&'static Family> {
    FAMILIES.iter().find(|f| f.name == name)
}

/// One member of a family: everything [`simulate_course`] needs.
#[derive(Debug, Clone)]
pub struct Draw {
    /// Family name.
    pub family: &'static str,
    /// The seed it was drawn from (also the ride's seed).
    pub seed: u64,
    /// The scenario the family comes from.
    pub scenario: &'static Scenario,
    /// The drawn machine and rider masses.
    pub machine: Machine,
    /// IMU grade.
    pub imu: ImuGrade,
    /// GNSS grade.
    pub gnss: GnssGrade,
    /// Target-speed factor.
    pub pace: f64,
    /// ISO 8608 `Gd(n0)` of the road's unevenness, m^3.
    pub unevenness_gd: f64,
    /// The course.
    pub course: Course,
    /// The configuration.
    pub config: SimConfig,
}

impl Draw {
    /// Ride it at `rate` Hz.
    pub fn simulate(
        &self,
        rate: f64,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimulatedRide, SimError> {
        simulate_course(
            self.family,
            &self.course,
            &self.config,
            self.seed,
            rate,
            progress,
        )
    }

    /// The half of the seeds this draw belongs to.
    pub fn split(&self) -> Option<Split> {
        Split::of(self.seed)
    }
}

/// A 64-bit FNV-1a of the family name, so two families' draws of one seed
/// are independent.
fn salt(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn pick<T: Copy>(rng: &mut impl Rng, xs: &[T]) -> T {
    xs[rng.random_range(0..xs.len())]
}

impl Family {
    /// The scenario this family comes from.
    pub fn scenario(&self) -> &'static Scenario {
        scenario::find(self.name).expect("every family names a scenario")
    }

    /// The member of seed `seed` (deterministic).
    pub fn draw(&self, seed: u64) -> Draw {
        let sc = self.scenario();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ salt(self.name));
        // Independent streams per aspect: a change to one leaves the others.
        let mut sub = |k: u64| ChaCha8Rng::seed_from_u64(rng.random::<u64>() ^ k);
        let (mut r_machine, mut r_rider, mut r_road, mut r_sens) = (sub(1), sub(2), sub(3), sub(4));
        let class = pick(&mut r_machine, self.machines);
        let machine = draw_machine(&mut r_machine, class);
        let pace = RIDER.pace.draw(&mut r_rider);
        let mr = machine.class.ranges();
        let mut vehicle = if machine.class.is_bicycle() {
            VehicleConfig::bicycle()
        } else {
            VehicleConfig::motorcycle()
        };
        vehicle.cog_height = machine.cog_height;
        vehicle.tyre_radius = machine.tyre_radius;
        vehicle.lean_max_deg =
            sc.lean_max_deg.min(machine.lean_clearance_deg) * RIDER.lean_use.draw(&mut r_rider);
        vehicle.accel_max = mr.accel_max.draw(&mut r_machine);
        vehicle.brake_max = mr.brake_max.draw(&mut r_machine).min(sc.brake_max)
            * RIDER.brake_use.draw(&mut r_rider);
        vehicle.pitch_per_g_deg = mr.pitch_per_g_deg.draw(&mut r_machine);
        vehicle.pitch_freq_hz = mr.pitch_freq_hz.draw(&mut r_machine);
        vehicle.trail_braking = RIDER.trail_braking.draw(&mut r_rider);
        let rider = draw_rider(&mut r_rider, &machine);
        let imu = pick(&mut r_sens, self.imus);
        let gnss = pick(&mut r_sens, self.gnss);
        let sensors = draw_sensors(&mut r_sens, sc.kind, &machine, imu, gnss);
        let mut course = (self.road)(&mut r_road, pace);
        let unevenness_gd = draw_log(&mut r_road, UNEVENNESS_GD);
        course.road =
            course
                .road
                .clone()
                .with_unevenness(unevenness(&mut r_road, &course, unevenness_gd));
        let (lat_deg, lon_deg, alt) = sc.origin;
        Draw {
            family: self.name,
            seed,
            scenario: sc,
            machine,
            imu,
            gnss,
            pace,
            unevenness_gd,
            course,
            config: SimConfig {
                vehicle,
                rider,
                sensors,
                origin: Origin {
                    lat_deg,
                    lon_deg,
                    alt,
                },
            },
        }
    }
}

fn draw_log(rng: &mut impl Rng, span: Span) -> f64 {
    (span.lo.ln() + rng.random_range(0.0..=1.0) * (span.hi.ln() - span.lo.ln())).exp()
}

fn draw_machine(rng: &mut impl Rng, class: MachineClass) -> Machine {
    let r = class.ranges();
    let mass = r.mass.draw(rng);
    let rider_mass = RIDER.mass.draw(rng);
    let (hm, hr) = (r.cog_height.draw(rng), r.rider_cog_height.draw(rng));
    let total = mass + rider_mass;
    let h = (mass * hm + rider_mass * hr) / total;
    let (kx, ky) = (r.roll_gyration.draw(rng), r.pitch_gyration.draw(rng));
    Machine {
        class,
        mass,
        rider_mass,
        machine_cog_height: hm,
        rider_cog_height: hr,
        cog_height: h,
        roll_inertia: total * kx * kx,
        pitch_inertia: total * ky * ky,
        tyre_radius: r.tyre_radius.draw(rng),
        wheel_radius: r.wheel_radius.draw(rng),
        lean_clearance_deg: r.lean_clearance_deg.draw(rng),
        body_lean_share: rider_mass * hr / (total * h),
    }
}

fn draw_rider(rng: &mut impl Rng, m: &Machine) -> RiderConfig {
    let mut r = RiderConfig {
        lean_lead: RIDER.lean_lead.draw(rng),
        lean_smoothing: RIDER.lean_smoothing.draw(rng),
        speed_gain: RIDER.speed_gain.draw(rng),
        accel_lag: RIDER.accel_lag.draw(rng),
        body_lean_deg: m.class.ranges().body_lean_deg.draw(rng),
        body_lean_share: m.body_lean_share,
        ..RiderConfig::default()
    };
    if m.class.is_bicycle() {
        // Pedalling: the bicycle sways once per crank revolution.
        let f = RIDER.cadence_rpm.draw(rng) / 60.0;
        r.roll_oscillation_deg = RIDER.pedalling_sway_deg.draw(rng);
        r.roll_oscillation_fmin = f;
        r.roll_oscillation_fmax = f;
    } else {
        r.roll_oscillation_deg = RIDER.roll_oscillation_deg.draw(rng);
    }
    r
}

fn draw_sensors(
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

/// The ISO 8608 unevenness as a slope perturbation after the opening (see
/// module docs): the slope PSD of `Gd(n) = Gd(n0) (n/n0)^-2` is flat,
/// `(2 pi n0)^2 Gd(n0)`, so 16 cosines, one at a random frequency in each of
/// 16 equal sub-bands of width `dn`, carry amplitude `sqrt(2 G_slope dn)`
/// each. Faded in over 50 m after the opening.
fn unevenness(rng: &mut impl Rng, course: &Course, gd: f64) -> Unevenness {
    const N: usize = 16;
    let g_slope = (std::f64::consts::TAU * 0.1).powi(2) * gd;
    let dn = (UNEVENNESS_BAND.hi - UNEVENNESS_BAND.lo) / N as f64;
    let amp = (2.0 * g_slope * dn).sqrt();
    Unevenness {
        start: opening_length(course),
        fade: 50.0,
        waves: (0..N)
            .map(|i| {
                let n = UNEVENNESS_BAND.lo + (i as f64 + rng.random_range(0.0..1.0)) * dn;
                (n, amp, rng.random_range(0.0..std::f64::consts::TAU))
            })
            .collect(),
    }
}

/// Length of the opening straight every generator starts with: 12 s at the
/// first target speed.
fn opening_length(course: &Course) -> f64 {
    (OPENING_S * course.speed_targets[0].1).min(course.road.length())
}

/// Opening calibration straight, s.
const OPENING_S: f64 = 12.0;

/// Opening straight at `v`, then enough straight at `v` for any machine to
/// brake to the first corner's speed without braking inside the opening.
fn opening(rng: &mut impl Rng, v: f64) -> RoadBuilder {
    RoadBuilder::new(rng.random_range(0.0..360.0), v)
        .straight(OPENING_S * v)
        .straight(v * v / (2.0 * 2.0) + 20.0)
}

fn sign(rng: &mut impl Rng) -> f64 {
    if rng.random_bool(0.5) {
        1.0
    } else {
        -1.0
    }
}

fn u(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo..=hi)
}

fn road_track(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 30.0 * pace).speed(u(rng, 60.0, 75.0) * pace);
    let sweeper_at = rng.random_range(0..6);
    for i in 0..6 {
        b = b.straight(u(rng, 200.0, 700.0));
        b = match rng.random_range(0..3) {
            0 => b.turn(u(rng, 30.0, 45.0), sign(rng) * u(rng, 120.0, 170.0), 25.0),
            1 => {
                let (r, a, d) = (u(rng, 50.0, 70.0), u(rng, 60.0, 90.0), sign(rng));
                b.turn(r, d * a, 25.0).turn(r, -d * a, 25.0)
            }
            _ => b.turn_banked(
                u(rng, 80.0, 150.0),
                sign(rng) * u(rng, 40.0, 110.0),
                35.0,
                u(rng, 0.0, 3.0),
            ),
        };
        if i == sweeper_at {
            // The long fast sweeper.
            b = b.straight(u(rng, 200.0, 400.0)).turn(
                u(rng, 200.0, 400.0),
                sign(rng) * u(rng, 90.0, 150.0),
                60.0,
            );
        }
    }
    b.straight(400.0).build()
}

fn road_country(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 22.0 * pace).speed(u(rng, 22.0, 27.0) * pace);
    for _ in 0..12 {
        if rng.random_bool(0.5) {
            b = b.grade(u(rng, -8.0, 8.0), u(rng, 60.0, 150.0));
        }
        b = b.straight(u(rng, 100.0, 500.0));
        let (r, a) = (u(rng, 50.0, 250.0), sign(rng) * u(rng, 30.0, 120.0));
        let t = (0.4 * r).min(60.0);
        b = if rng.random_bool(0.4) {
            b.turn_banked(r, a, t, u(rng, 2.0, 8.0))
        } else {
            b.turn(r, a, t)
        };
    }
    b.grade(0.0, 100.0).straight(300.0).build()
}

fn road_circles(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let radius = u(rng, 30.0, 60.0);
    let mut b = opening(rng, 10.0 * pace);
    let offset = u(rng, -3.0, 3.0);
    for lean in [10.0f64, 20.0, 30.0, 40.0, 50.0] {
        let v = (G * radius * (lean + offset).to_radians().tan()).sqrt();
        for dir in [1.0, -1.0] {
            b = b.speed(v).straight(150.0).turn(radius, dir * 720.0, 25.0);
        }
    }
    b.speed(10.0 * pace).straight(150.0).build()
}

fn road_slalom(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 16.0 * pace);
    for _ in 0..2 {
        let (v, radius) = (u(rng, 14.0, 22.0) * pace, u(rng, 25.0, 50.0));
        let half = u(rng, 12.0, 18.0);
        let n = rng.random_range(8..=12);
        b = b.speed(v).straight(150.0).turn(radius, half, 10.0);
        for i in 0..n {
            b = b.turn(radius, if i % 2 == 0 { -2.0 } else { 2.0 } * half, 10.0);
        }
        b = b.turn(radius, if n % 2 == 0 { -half } else { half }, 10.0);
    }
    b.straight(200.0).build()
}

fn road_city(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 12.0 * pace);
    for _ in 0..10 {
        b = b
            .speed(u(rng, 8.0, 14.0) * pace)
            .straight(u(rng, 60.0, 250.0));
        if rng.random_bool(0.2) {
            b = b.grade(u(rng, -4.0, 4.0), 40.0);
        }
        if rng.random_bool(0.5) {
            // standstill at a light or a junction
            b = b.stop(u(rng, 2.0, 30.0));
        }
        let r = u(rng, 10.0, 20.0);
        b = b.turn(r, sign(rng) * u(rng, 60.0, 100.0), 0.5 * r);
    }
    b.grade(0.0, 40.0)
        .straight(100.0)
        .stop(u(rng, 2.0, 10.0))
        .straight(40.0)
        .build()
}

fn road_descent(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 10.0 * pace)
        .grade(u(rng, -8.0, -4.0), 60.0)
        .speed(u(rng, 14.0, 18.0) * pace);
    for i in 0..8 {
        let dir = if i % 2 == 0 { 1.0 } else { -1.0 };
        b = b
            .straight(u(rng, 200.0, 450.0))
            .turn(u(rng, 40.0, 80.0), -dir * u(rng, 15.0, 35.0), 20.0)
            .straight(80.0)
            .turn(u(rng, 8.0, 15.0), dir * u(rng, 160.0, 180.0), 8.0);
        if rng.random_bool(0.3) {
            b = b.grade(u(rng, -8.0, -4.0), 80.0);
        }
    }
    b.straight(300.0).grade(0.0, 80.0).straight(150.0).build()
}

fn road_criterium(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let v = u(rng, 11.0, 14.0) * pace;
    let mut b = opening(rng, v);
    // one lap layout, ridden 2-4 times: four to six corners that close the lap
    let corners = rng.random_range(4..=6);
    let lap: Vec<(f64, f64, f64)> = (0..corners)
        .map(|_| (u(rng, 100.0, 300.0), u(rng, 12.0, 25.0), u(rng, 0.8, 1.0)))
        .collect();
    let total: f64 = lap.iter().map(|c| c.2).sum();
    for _ in 0..rng.random_range(2..=4) {
        for &(straight, r, w) in &lap {
            b = b.straight(straight).turn(r, 360.0 * w / total, 0.4 * r);
        }
    }
    b.straight(100.0).build()
}

fn road_motorcycle_mountain(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 15.0 * pace).speed(u(rng, 18.0, 25.0) * pace);
    let climb = sign(rng);
    for i in 0..10 {
        let dir = if i % 2 == 0 { 1.0 } else { -1.0 };
        b = b
            .straight(u(rng, 60.0, 250.0))
            .turn(u(rng, 40.0, 120.0), -dir * u(rng, 20.0, 60.0), 20.0)
            .straight(u(rng, 40.0, 150.0));
        if rng.random_bool(0.6) {
            // a crest or a dip that falls inside the hairpin
            b = b.grade(climb * u(rng, -4.0, 10.0), u(rng, 30.0, 70.0));
        }
        b = b.turn_banked(
            u(rng, 12.0, 40.0),
            dir * u(rng, 150.0, 180.0),
            10.0,
            u(rng, 0.0, 8.0),
        );
    }
    b.straight(200.0).grade(0.0, 80.0).straight(150.0).build()
}

fn road_bicycle_mountain(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = opening(rng, 10.0 * pace)
        .grade(u(rng, -8.0, -5.0), 60.0)
        .speed(u(rng, 13.0, 17.0) * pace);
    for i in 0..7 {
        let dir = if i % 2 == 0 { 1.0 } else { -1.0 };
        b = b
            .straight(u(rng, 150.0, 400.0))
            .turn(u(rng, 40.0, 100.0), -dir * u(rng, 15.0, 40.0), 20.0)
            .straight(u(rng, 40.0, 100.0));
        if rng.random_bool(0.6) {
            b = b.grade(u(rng, -10.0, -3.0), u(rng, 30.0, 60.0));
        }
        b = b.turn_banked(
            u(rng, 9.0, 30.0),
            dir * u(rng, 150.0, 180.0),
            8.0,
            u(rng, 0.0, 6.0),
        );
    }
    b.straight(300.0).grade(0.0, 80.0).straight(150.0).build()
}

// ------------------------------------------------------------------ cars

/// Car sensor grades drawn for the car families (ranges in [`CarGrade::ranges`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CarGrade {
    /// A phone on the dashboard: accelerometer bias to 0.4 m/s^2, gyro bias
    /// to 3 deg/s (BMI160 class, as the two-wheelers' phone).
    Phone,
    /// The car's own ESC sensor cluster (the existing default channels).
    Automotive,
    /// A tactical-grade unit.
    Tactical,
}

/// A car grade's ranges: `(noise, bias_max)` of the accelerometer (m/s^2)
/// and the gyro (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarGradeRanges {
    /// Accelerometer white noise per sample, m/s^2.
    pub accel_noise: Span,
    /// Accelerometer bias bound, m/s^2.
    pub accel_bias: Span,
    /// Gyro white noise per sample, rad/s.
    pub gyro_noise: Span,
    /// Gyro bias bound, rad/s.
    pub gyro_bias: Span,
}

impl CarGrade {
    /// Name as printed.
    pub fn name(self) -> &'static str {
        match self {
            CarGrade::Phone => "phone",
            CarGrade::Automotive => "automotive",
            CarGrade::Tactical => "tactical",
        }
    }
    /// The grade's ranges (phone and tactical as for the two-wheelers;
    /// automotive around the existing default, widths assumed).
    pub fn ranges(self) -> CarGradeRanges {
        let s = Span::new;
        match self {
            CarGrade::Phone => CarGradeRanges {
                accel_noise: s(0.01, 0.03),
                accel_bias: s(0.05, 0.4),
                gyro_noise: s(0.001, 0.003),
                gyro_bias: s(0.5 * DEG, 3.0 * DEG),
            },
            CarGrade::Automotive => CarGradeRanges {
                accel_noise: s(0.005, 0.02),
                accel_bias: s(0.02, 0.1),
                gyro_noise: s(0.001, 0.004),
                gyro_bias: s(0.3 * DEG, 1.5 * DEG),
            },
            CarGrade::Tactical => CarGradeRanges {
                accel_noise: s(0.001, 0.003),
                accel_bias: s(0.002, 0.01),
                gyro_noise: s(0.0002, 0.0005),
                gyro_bias: s(0.02 * DEG, 0.1 * DEG),
            },
        }
    }
}

/// Drive-torque offset bound the car draws use, N m (issue 20 traces a
/// 0.19 deg slope bias to a ~12 N m offset; range assumed).
pub const CAR_TORQUE_BIAS: Span = Span::new(2.0, 20.0);
/// Payload added to the preset's mass (and sprung mass), kg (assumed: driver
/// alone to four occupants and luggage; inertias are kept).
pub const CAR_PAYLOAD: Span = Span::new(0.0, 300.0);

/// A car family: a car scenario's character with the car, its load, its
/// sensors and the road drawn.
#[derive(Debug, Clone, Copy)]
pub struct CarFamily {
    /// Name (the car scenario's).
    pub name: &'static str,
    /// One line on what varies.
    pub description: &'static str,
    road: fn(&mut ChaCha8Rng, f64) -> Course,
}

/// Every car family, in `CAR_SCENARIOS`' order. The car simulator itself is
/// unchanged: no side slip, no suspension pitch, no tyre load sensitivity.
pub const CAR_FAMILIES: &[CarFamily] = &[
    CarFamily {
        name: "car-hills",
        description: "6-9 grade changes within +-12 % at 15-25 m/s",
        road: road_car_hills,
    },
    CarFamily {
        name: "car-banked",
        description: "5-8 curves of 100-250 m banked 0-8 deg, both directions, 18-24 m/s",
        road: road_car_banked,
    },
    CarFamily {
        name: "car-mixed",
        description: "grades to +-10 %, banked curves and speed changes together",
        road: road_car_mixed,
    },
];

/// Look a car family up by name.
pub fn car_family(name: &str) -> Option<&'static CarFamily> {
    CAR_FAMILIES.iter().find(|f| f.name == name)
}

/// One member of a car family.
#[derive(Debug, Clone)]
pub struct CarDraw {
    /// Family name.
    pub family: &'static str,
    /// The seed (also the ride's).
    pub seed: u64,
    /// Vehicle preset drawn.
    pub preset: &'static str,
    /// Payload added, kg.
    pub payload: f64,
    /// Sensor grade.
    pub grade: CarGrade,
    /// Target-speed factor.
    pub pace: f64,
    /// ISO 8608 `Gd(n0)`, m^3.
    pub unevenness_gd: f64,
    /// The course.
    pub course: Course,
    /// The configuration.
    pub config: crate::car::CarConfig,
}

impl CarDraw {
    /// Drive it at `rate` Hz.
    pub fn simulate(
        &self,
        rate: f64,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimulatedRide, crate::car::CarSimError> {
        let mut ride =
            crate::car::simulate_course(&self.course, &self.config, self.seed, rate, progress)?;
        ride.scenario = self.family.to_string();
        Ok(ride)
    }
}

/// The car presets drawn from.
pub const CAR_PRESETS: &[&str] = &["bmw-320i", "ford-escort", "vw-vanagon"];

impl CarFamily {
    /// The member of seed `seed` (deterministic).
    pub fn draw(&self, seed: u64) -> CarDraw {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ salt(self.name));
        let mut sub = |k: u64| ChaCha8Rng::seed_from_u64(rng.random::<u64>() ^ k);
        let (mut r_car, mut r_road, mut r_sens) = (sub(1), sub(3), sub(4));
        let preset = pick(&mut r_car, CAR_PRESETS);
        let mut vehicle = crate::car::CarParams::preset(preset).expect("known preset");
        let payload = CAR_PAYLOAD.draw(&mut r_car);
        vehicle.mass += payload;
        vehicle.sprung_mass += payload;
        let pace = RIDER.pace.draw(&mut r_car);
        let grade = pick(
            &mut r_sens,
            &[CarGrade::Phone, CarGrade::Automotive, CarGrade::Tactical],
        );
        let g = grade.ranges();
        let mut sensors = crate::car::CarSensorConfig::default();
        sensors.accel.noise = g.accel_noise.draw(&mut r_sens);
        sensors.accel.bias_max = g.accel_bias.draw(&mut r_sens);
        sensors.gyro.noise = g.gyro_noise.draw(&mut r_sens);
        sensors.gyro.bias_max = g.gyro_bias.draw(&mut r_sens);
        sensors.torque.bias_max = CAR_TORQUE_BIAS.draw(&mut r_sens);
        let mut course = (self.road)(&mut r_road, pace);
        let unevenness_gd = draw_log(&mut r_road, UNEVENNESS_GD);
        course.road =
            course
                .road
                .clone()
                .with_unevenness(unevenness(&mut r_road, &course, unevenness_gd));
        CarDraw {
            family: self.name,
            seed,
            preset,
            payload,
            grade,
            pace,
            unevenness_gd,
            course,
            config: crate::car::CarConfig {
                vehicle,
                sensors,
                faults: Default::default(),
            },
        }
    }
}

/// Opening for cars: 12 s level at `v` heading north (as the car
/// scenarios), then room to brake.
fn car_opening(v: f64) -> RoadBuilder {
    RoadBuilder::new(0.0, v)
        .straight(OPENING_S * v)
        .straight(v * v / (2.0 * 2.0) + 20.0)
}

fn road_car_hills(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = car_opening(20.0 * pace);
    for _ in 0..rng.random_range(6..=9) {
        b = b
            .grade(u(rng, -12.0, 12.0), u(rng, 60.0, 100.0))
            .speed(u(rng, 15.0, 25.0) * pace)
            .straight(u(rng, 250.0, 400.0));
    }
    b.grade(0.0, 80.0).straight(300.0).build()
}

fn road_car_banked(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = car_opening(22.0 * pace);
    for _ in 0..rng.random_range(5..=8) {
        b = b
            .speed(u(rng, 18.0, 24.0) * pace)
            .straight(u(rng, 100.0, 250.0))
            .turn_banked(
                u(rng, 100.0, 250.0),
                sign(rng) * u(rng, 60.0, 180.0),
                u(rng, 30.0, 50.0),
                u(rng, 0.0, 8.0),
            );
    }
    b.straight(200.0).build()
}

fn road_car_mixed(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = car_opening(18.0 * pace);
    for _ in 0..6 {
        b = b
            .grade(u(rng, -10.0, 10.0), u(rng, 60.0, 80.0))
            .speed(u(rng, 12.0, 25.0) * pace)
            .straight(u(rng, 150.0, 300.0));
        b = if rng.random_bool(0.6) {
            b.turn_banked(
                u(rng, 90.0, 200.0),
                sign(rng) * u(rng, 60.0, 120.0),
                u(rng, 30.0, 40.0),
                u(rng, 0.0, 8.0),
            )
        } else {
            b.turn(u(rng, 90.0, 200.0), sign(rng) * u(rng, 40.0, 90.0), 30.0)
        };
    }
    b.grade(0.0, 60.0).straight(250.0).build()
}
