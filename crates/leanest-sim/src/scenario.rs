//! Named scenarios: a course, a machine, a rider and a sensor suite.
//!
//! Every scenario opens with at least 10 s of straight, level road at
//! constant speed: the calibration phase of Boniolo et al., where the gyro
//! offsets are the mean of each gyro.

use crate::road::{Course, RoadBuilder};
use crate::sensors::SensorConfig;
use crate::vehicle::{RiderConfig, VehicleConfig};
use leanest_core::G;

/// What kind of machine a scenario rides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A motorcycle.
    Motorcycle,
    /// A road bicycle.
    Bicycle,
}

/// A named scenario.
#[derive(Debug, Clone, Copy)]
pub struct Scenario {
    /// Name used on the command line.
    pub name: &'static str,
    /// One line on what it exercises.
    pub description: &'static str,
    /// Machine kind (selects the default vehicle and sensors).
    pub kind: Kind,
    /// Geodetic origin: latitude, longitude (degrees), altitude (m).
    pub origin: (f64, f64, f64),
    /// Largest lean the rider uses here, degrees.
    pub lean_max_deg: f64,
    /// Hardest braking the rider uses here, m/s^2 (at most the machine's).
    pub brake_max: f64,
    course: fn() -> Course,
}

impl Scenario {
    /// The course (road, target speeds, stops).
    pub fn course(&self) -> Course {
        (self.course)()
    }
    /// Default vehicle for this scenario.
    pub fn vehicle(&self) -> VehicleConfig {
        let base = match self.kind {
            Kind::Motorcycle => VehicleConfig::motorcycle(),
            Kind::Bicycle => VehicleConfig::bicycle(),
        };
        VehicleConfig {
            lean_max_deg: self.lean_max_deg,
            ..base
        }
    }
    /// Default rider.
    pub fn rider(&self) -> RiderConfig {
        RiderConfig::default()
    }
    /// Default sensors.
    pub fn sensors(&self) -> SensorConfig {
        match self.kind {
            Kind::Motorcycle => SensorConfig::motorcycle(),
            Kind::Bicycle => SensorConfig::bicycle(),
        }
    }
}

/// Every scenario, in the order `leanest simulate --list` shows them.
pub const SCENARIOS: &[Scenario] = &[
    Scenario {
        name: "motorcycle-track",
        description: "race circuit: 70 m/s straights, hard braking, hairpins and sweepers, lean to ~55 deg",
        kind: Kind::Motorcycle,
        origin: (44.3439, 11.7167, 40.0),
        lean_max_deg: 55.0,
        brake_max: 9.5,
        course: track,
    },
    Scenario {
        name: "motorcycle-country",
        description: "country road: mixed corners at up to 40 deg, slopes up to 8 %, banked corners",
        kind: Kind::Motorcycle,
        origin: (45.8, 9.3, 400.0),
        lean_max_deg: 40.0,
        brake_max: 6.0,
        course: country,
    },
    Scenario {
        name: "motorcycle-circles",
        description: "steering pad: steady 40 m circles at 10-50 deg lean both ways, for warping calibration",
        kind: Kind::Motorcycle,
        origin: (45.6, 9.2, 150.0),
        lean_max_deg: 58.0,
        brake_max: 4.0,
        course: circles,
    },
    Scenario {
        name: "motorcycle-slalom",
        description: "slalom: fast roll reversals (~45 deg each way, up to ~110 deg/s) at 16 and 20 m/s",
        kind: Kind::Motorcycle,
        origin: (45.6, 9.2, 150.0),
        lean_max_deg: 50.0,
        brake_max: 4.0,
        course: slalom,
    },
    Scenario {
        name: "motorcycle-city",
        description: "city: 8-14 m/s, tight 90-degree junctions, stops at lights",
        kind: Kind::Motorcycle,
        origin: (45.4642, 9.19, 120.0),
        lean_max_deg: 30.0,
        brake_max: 4.5,
        course: city,
    },
    Scenario {
        name: "bicycle-descent",
        description: "mountain descent at -7 %: long straights at 16 m/s and 180-degree hairpins, 1 Hz GNSS",
        kind: Kind::Bicycle,
        origin: (46.5286, 10.4531, 2757.0),
        lean_max_deg: 40.0,
        brake_max: 4.0,
        course: descent,
    },
    Scenario {
        name: "bicycle-criterium",
        description: "flat criterium: three laps of 90-degree corners and a roundabout at 12.5 m/s, 1 Hz GNSS",
        kind: Kind::Bicycle,
        origin: (45.07, 7.68, 240.0),
        lean_max_deg: 40.0,
        brake_max: 3.5,
        course: criterium,
    },
    Scenario {
        name: "motorcycle-mountain",
        description: "mountain pass: 12-40 m hairpins, grades to 10 %, bank to 8 deg, crests and dips inside corners",
        kind: Kind::Motorcycle,
        origin: (46.53, 10.45, 1800.0),
        lean_max_deg: 45.0,
        brake_max: 7.0,
        course: motorcycle_mountain,
    },
    Scenario {
        name: "bicycle-mountain",
        description: "mountain descent at -5 to -10 %: 9-30 m hairpins, banked, crests and dips inside corners, 1 Hz GNSS",
        kind: Kind::Bicycle,
        origin: (45.93, 6.87, 2100.0),
        lean_max_deg: 40.0,
        brake_max: 4.0,
        course: bicycle_mountain,
    },
];

/// Look a scenario up by name.
pub fn find(name: &str) -> Option<&'static Scenario> {
    SCENARIOS.iter().find(|s| s.name == name)
}

/// Opening calibration straight: 12 s at `v` on level road.
fn opening(heading_deg: f64, v: f64) -> RoadBuilder {
    RoadBuilder::new(heading_deg, v).straight(12.0 * v)
}

fn track() -> Course {
    opening(0.0, 30.0)
        .speed(70.0)
        .straight(900.0)
        .turn(40.0, 100.0, 25.0)
        .straight(300.0)
        .turn(200.0, 60.0, 60.0)
        .straight(200.0)
        .turn(60.0, -90.0, 30.0)
        .turn(60.0, 90.0, 30.0)
        .straight(500.0)
        .turn(35.0, 150.0, 25.0)
        .straight(600.0)
        .turn(120.0, -70.0, 40.0)
        .straight(400.0)
        .turn_banked(80.0, 120.0, 40.0, 3.0)
        .straight(400.0)
        .build()
}

fn country() -> Course {
    opening(45.0, 22.0)
        .speed(25.0)
        .grade(5.0, 100.0)
        .straight(300.0)
        .turn(150.0, 40.0, 50.0)
        .straight(200.0)
        .turn_banked(80.0, -75.0, 40.0, 6.0)
        .straight(150.0)
        .grade(8.0, 80.0)
        .turn(120.0, 60.0, 50.0)
        .straight(400.0)
        .grade(-8.0, 150.0)
        .turn(60.0, -100.0, 35.0)
        .straight(250.0)
        .turn_banked(100.0, 90.0, 45.0, 8.0)
        .grade(0.0, 100.0)
        .straight(300.0)
        .turn(250.0, -30.0, 80.0)
        .straight(500.0)
        .grade(-6.0, 100.0)
        .turn(70.0, 80.0, 40.0)
        .straight(200.0)
        .turn(90.0, -85.0, 40.0)
        .grade(3.0, 100.0)
        .straight(400.0)
        .turn_banked(60.0, 120.0, 35.0, 5.0)
        .straight(300.0)
        .grade(0.0, 100.0)
        .straight(200.0)
        .build()
}

/// Steering-pad radius of `motorcycle-circles`, m.
pub const CIRCLE_RADIUS: f64 = 40.0;

fn circles() -> Course {
    let mut b = opening(0.0, 10.0);
    for lean in [10.0f64, 20.0, 30.0, 40.0, 50.0] {
        // Thin-disc speed for this lean; the tyre adds a little lean on top.
        let v = (G * CIRCLE_RADIUS * lean.to_radians().tan()).sqrt();
        for dir in [1.0, -1.0] {
            b = b
                .speed(v)
                .straight(150.0)
                .turn(CIRCLE_RADIUS, dir * 720.0, 25.0);
        }
    }
    b.speed(10.0).straight(150.0).build()
}

fn slalom() -> Course {
    let mut b = opening(0.0, 16.0);
    for (v, radius) in [(16.0, 30.0), (20.0, 45.0)] {
        b = b.speed(v).straight(150.0).turn(radius, 15.0, 10.0);
        for i in 0..10 {
            b = b.turn(radius, if i % 2 == 0 { -30.0 } else { 30.0 }, 10.0);
        }
        b = b.turn(radius, 15.0, 10.0);
    }
    b.straight(200.0).build()
}

fn city() -> Course {
    opening(90.0, 12.0)
        .straight(150.0)
        .stop(6.0)
        .turn(15.0, 90.0, 8.0)
        .straight(200.0)
        .turn(18.0, -90.0, 8.0)
        .straight(120.0)
        .stop(4.0)
        .straight(80.0)
        .turn(20.0, 90.0, 10.0)
        .speed(14.0)
        .straight(300.0)
        .turn(15.0, -90.0, 8.0)
        .speed(10.0)
        .straight(100.0)
        .stop(8.0)
        .turn(12.0, -90.0, 6.0)
        .straight(150.0)
        .turn(40.0, 45.0, 15.0)
        .straight(150.0)
        .stop(5.0)
        .straight(60.0)
        .build()
}

fn descent() -> Course {
    let mut b = opening(180.0, 10.0).grade(-7.0, 60.0).speed(16.0);
    let straights = [420.0, 300.0, 380.0, 260.0, 450.0, 330.0, 280.0, 400.0];
    for (i, len) in straights.iter().enumerate() {
        let dir = if i % 2 == 0 { 1.0 } else { -1.0 };
        b = b
            .straight(*len)
            .turn(60.0, -dir * 25.0, 20.0)
            .straight(80.0)
            .turn(10.0, dir * 180.0, 8.0);
        if i == 4 {
            b = b.grade(-4.0, 80.0);
        }
        if i == 5 {
            b = b.grade(-8.0, 80.0);
        }
    }
    b.straight(300.0).grade(0.0, 80.0).straight(150.0).build()
}

fn criterium() -> Course {
    let mut b = opening(0.0, 12.5);
    for _ in 0..3 {
        b = b
            .straight(300.0)
            .turn(14.0, 90.0, 6.0)
            .straight(200.0)
            .turn(14.0, 90.0, 6.0)
            .straight(150.0)
            // roundabout, driving on the right: in to the right, round to the left, out to the right
            .turn(15.0, 45.0, 5.0)
            .turn(20.0, -180.0, 6.0)
            .turn(15.0, 45.0, 5.0)
            .straight(150.0)
            .turn(14.0, -90.0, 6.0)
            .straight(250.0)
            .turn(14.0, 90.0, 6.0)
            .straight(200.0)
            .turn(14.0, 90.0, 6.0);
    }
    b.straight(100.0).build()
}

/// Mountain pass, climbing then descending: hairpins of 12 to 40 m, grades
/// to 10 %, banked hairpins (to 8 degrees) and grade changes that fall inside
/// the corners (a crest or a dip while leaned).
fn motorcycle_mountain() -> Course {
    opening(30.0, 15.0)
        .straight(150.0)
        .speed(22.0)
        .grade(6.0, 80.0)
        .straight(250.0)
        .turn_banked(40.0, 70.0, 20.0, 4.0)
        .straight(120.0)
        .grade(10.0, 60.0)
        .turn_banked(15.0, -170.0, 12.0, 8.0)
        .straight(160.0)
        .turn(60.0, 40.0, 20.0)
        .straight(100.0)
        .turn_banked(12.0, 175.0, 10.0, 8.0)
        .straight(200.0)
        // crest inside a left-hander: +10 % to -6 % while leaned
        .grade(-6.0, 70.0)
        .turn(35.0, -120.0, 15.0)
        .straight(150.0)
        .turn_banked(25.0, 160.0, 12.0, 6.0)
        .grade(-10.0, 60.0)
        .straight(220.0)
        .turn_banked(14.0, -175.0, 10.0, 8.0)
        .straight(180.0)
        // dip inside a right-hander: -10 % to +4 %
        .grade(4.0, 60.0)
        .turn(30.0, 110.0, 15.0)
        .straight(160.0)
        .grade(-8.0, 80.0)
        .turn(80.0, -50.0, 25.0)
        .straight(200.0)
        .turn_banked(20.0, 165.0, 12.0, 5.0)
        .straight(250.0)
        .grade(0.0, 80.0)
        .straight(200.0)
        .build()
}

/// Mountain descent on a bicycle: steeper and more varied than
/// `bicycle-descent`, banked hairpins of 9 to 30 m, and grade changes inside
/// corners.
fn bicycle_mountain() -> Course {
    let mut b = opening(200.0, 10.0)
        .straight(60.0)
        .grade(-6.0, 60.0)
        .speed(15.0);
    let hairpins: [(f64, f64, f64, f64); 6] = [
        (12.0, 175.0, 4.0, -9.0),
        (25.0, -150.0, 2.0, -5.0),
        (9.0, 180.0, 6.0, -10.0),
        (18.0, -165.0, 3.0, -7.0),
        (30.0, 120.0, 0.0, -4.0),
        (10.0, -180.0, 5.0, -9.0),
    ];
    for (i, &(radius, angle, bank, grade)) in hairpins.iter().enumerate() {
        b = b
            .straight(250.0 + 40.0 * i as f64)
            .turn(80.0, -angle.signum() * 20.0, 20.0)
            .straight(60.0)
            // the grade change ramps in while the rider is in the hairpin
            .grade(grade, 50.0)
            .turn_banked(radius, angle, 8.0, bank);
    }
    b.straight(300.0).grade(0.0, 80.0).straight(150.0).build()
}
