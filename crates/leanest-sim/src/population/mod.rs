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
//! - tactical: [`GyroConfig::tactical_gyro`](crate::sensors::GyroConfig::tactical_gyro) (ADIS16495 class) with bias x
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
//!   sensor grade, drive-torque offset bound 2-20 N m, road and pace, roll
//!   gradient 3-7 deg/g, pitch gradient 1-3 deg/g, body damping ratios
//!   0.2-0.5, cornering coefficient 10-18 /rad peaking at 1.5-2.5 times the
//!   static load; see `population/car.rs`), the combined-slip friction
//!   ellipse, left-right wheel-speed differences in turns, and the
//!   suspension's anti-dive and anti-squat geometry;
//! - road roughness below 20 m wavelength, and the vibration it causes.
//!
//! docs/populations.md has the tables, the tests and what the kinematic
//! test found in the simulator.

mod car;
mod machines;
mod riders;
mod roads;
mod sensors;

pub use car::{
    car_family, CarDraw, CarFamily, CarGrade, CarGradeRanges, CAR_BODY_DAMPING_RATIO,
    CAR_CORNERING_COEFFICIENT, CAR_CORNERING_PEAK_RATIO, CAR_FAMILIES, CAR_PAYLOAD,
    CAR_PITCH_GRADIENT_DEG, CAR_PRESETS, CAR_ROLL_GRADIENT_DEG, CAR_SLIP_STIFFNESS,
    CAR_TORQUE_BIAS,
};
pub use machines::{Machine, MachineClass, MachineRanges};
pub use riders::{RiderRanges, RIDER};
pub use roads::{UNEVENNESS_BAND, UNEVENNESS_GD};
pub use sensors::{GnssGrade, GnssRanges, ImuGrade};

use crate::config::{Origin, SimConfig};
use crate::ride::{simulate_course, SimError, SimulatedRide};
use crate::road::Course;
use crate::scenario::{self, Scenario};
use crate::vehicle::VehicleConfig;
use machines::draw_machine;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riders::draw_rider;
use roads::{
    road_bicycle_mountain, road_circles, road_city, road_country, road_criterium, road_descent,
    road_motorcycle_mountain, road_slalom, road_track, unevenness,
};
use sensors::draw_sensors;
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
