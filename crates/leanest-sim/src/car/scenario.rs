//! Named car scenarios. Each opens with >= 10 s of straight, level road at
//! constant speed (zero-offset calibration), and carries its truth
//! `slope_ref` and `bank_ref` from the road.

use crate::road::{Course, RoadBuilder};

/// A named car scenario.
#[derive(Debug, Clone, Copy)]
pub struct CarScenario {
    /// Name used on the command line.
    pub name: &'static str,
    /// One line on what it exercises.
    pub description: &'static str,
    /// Default vehicle preset.
    pub preset: &'static str,
    course: fn() -> Course,
}

impl CarScenario {
    /// The course.
    pub fn course(&self) -> Course {
        (self.course)()
    }
}

/// Every car scenario.
pub const CAR_SCENARIOS: &[CarScenario] = &[
    CarScenario {
        name: "car-hills",
        description: "BMW 320i over grades of +6, +12, -8 and -12 % at 15-25 m/s",
        preset: "bmw-320i",
        course: hills,
    },
    CarScenario {
        name: "car-banked",
        description: "BMW 320i through curves banked 5-8 degrees, both directions",
        preset: "bmw-320i",
        course: banked,
    },
    CarScenario {
        name: "car-mixed",
        description: "BMW 320i: grades, banked curves, braking and re-accelerating together",
        preset: "bmw-320i",
        course: mixed,
    },
];

/// Look a car scenario up by name.
pub fn find(name: &str) -> Option<&'static CarScenario> {
    CAR_SCENARIOS.iter().find(|s| s.name == name)
}

/// Opening calibration straight: 12 s at `v` on level road.
fn opening(v: f64) -> RoadBuilder {
    RoadBuilder::new(0.0, v).straight(12.0 * v)
}

fn hills() -> Course {
    opening(20.0)
        .straight(100.0)
        .grade(6.0, 60.0)
        .straight(300.0)
        .grade(12.0, 80.0)
        .speed(15.0)
        .straight(400.0)
        .grade(0.0, 80.0)
        .speed(25.0)
        .straight(300.0)
        .grade(-8.0, 80.0)
        .straight(350.0)
        .grade(-12.0, 60.0)
        .speed(18.0)
        .straight(350.0)
        .grade(0.0, 80.0)
        .speed(22.0)
        .straight(300.0)
        .build()
}

fn banked() -> Course {
    opening(22.0)
        .straight(100.0)
        .turn_banked(200.0, 90.0, 40.0, 8.0)
        .straight(200.0)
        .turn_banked(150.0, -120.0, 40.0, 6.0)
        .speed(18.0)
        .straight(150.0)
        .turn_banked(120.0, 180.0, 50.0, 8.0)
        .straight(250.0)
        .turn(100.0, -60.0, 30.0)
        .speed(22.0)
        .straight(200.0)
        .turn_banked(180.0, -90.0, 40.0, 5.0)
        .straight(200.0)
        .build()
}

fn mixed() -> Course {
    opening(18.0)
        .straight(80.0)
        .grade(8.0, 60.0)
        .turn_banked(150.0, 90.0, 40.0, 6.0)
        .speed(25.0)
        .straight(300.0)
        .grade(0.0, 60.0)
        .speed(12.0)
        .straight(200.0)
        .grade(-10.0, 60.0)
        .turn_banked(120.0, -120.0, 40.0, 8.0)
        .speed(20.0)
        .straight(250.0)
        .grade(4.0, 80.0)
        .turn(90.0, 70.0, 30.0)
        .straight(250.0)
        .grade(0.0, 60.0)
        .speed(15.0)
        .straight(250.0)
        .build()
}
