//! The car families: sensor grades, payload, torque offset and roads
//! drawn for the car scenarios.

use super::roads::{unevenness, OPENING_S};
use super::{draw_log, pick, salt, sign, u, Span, DEG, RIDER, UNEVENNESS_GD};
use crate::ride::SimulatedRide;
use crate::road::{Course, RoadBuilder};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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

/// Steady body roll per g of lateral specific force, degrees (typical
/// passenger cars 3-7 deg/g: Gillespie, *Fundamentals of Vehicle Dynamics*,
/// 1992, ch. 8; the BMW's CommonRoad springs give 6.5). Drawn for the
/// unladen car; the payload then adds to it.
pub const CAR_ROLL_GRADIENT_DEG: Span = Span::new(3.0, 7.0);
/// Steady body pitch per g of longitudinal specific force, degrees
/// (passenger cars 1-3 deg/g under braking: Gillespie ch. 5; anti-dive and
/// anti-squat geometry not modelled).
pub const CAR_PITCH_GRADIENT_DEG: Span = Span::new(1.0, 3.0);
/// Damping ratio of the body's roll and of its pitch (assumed; passenger
/// cars' ride damping ratios are 0.2-0.4, Gillespie ch. 5, and roll is
/// damped a little more by the anti-roll bars' share).
pub const CAR_BODY_DAMPING_RATIO: Span = Span::new(0.2, 0.5);
/// Cornering coefficient `C / Fz` of one wheel at the static wheel load,
/// 1/rad. Source: Gillespie, *Fundamentals of Vehicle Dynamics* (1992),
/// ch. 6, gives passenger-car radials about 0.2-0.3 per degree of slip
/// angle (11-17 /rad) and bias-ply tyres less; Pacejka's Magic Formula
/// fits of passenger-car tyres (*Tyre and Vehicle Dynamics*, 2012, the
/// 205/60R15 example's `PKY1 sin(2 atan(1/PKY2))` at the nominal load) sit
/// near the top of that. Range 10-18: Gillespie's span, widened a little
/// downwards for worn or touring tyres (the widening is assumed).
pub const CAR_CORNERING_COEFFICIENT: Span = Span::new(10.0, 18.0);
/// Load sensitivity of the cornering stiffness: the load at which a
/// wheel's `c1 Fz - c2 Fz^2` peaks, relative to the static wheel load. It
/// plays the Magic Formula's `PKY2` (the load, in nominal loads, where the
/// cornering stiffness `PKY1 Fz0 sin(2 atan(Fz / (PKY2 Fz0)))` peaks);
/// published passenger-car fits have `PKY2` of about 1.5-2.5 (Pacejka,
/// *Tyre and Vehicle Dynamics*, 2012, ch. 4 and its appendix tyre;
/// the range's ends are assumed).
pub const CAR_CORNERING_PEAK_RATIO: Span = Span::new(1.5, 2.5);
/// Longitudinal slip stiffness per unit load `Kx = (dFx/dk) / Fz` of the
/// tyres (the Magic Formula's `PKX1`, all four wheels alike). Sources:
/// CommonRoad's pure-slip set (the ADAMS handbook tyre) has 22.3, the
/// 205/60R15 example tyre of Pacejka, *Tyre and Vehicle Dynamics* (2012),
/// about 21.7 (its `PKX1`); the brush model (Pacejka ch. 3) puts the
/// longitudinal stiffness at the order of the cornering stiffness, a
/// little above it (the carcass is stiffer along than across), so at
/// least the coefficient's range above. Range 15-30: around those two
/// fits, with room above for low-profile tyres (the ends are assumed).
pub const CAR_SLIP_STIFFNESS: Span = Span::new(15.0, 30.0);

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

/// Every car family, in `CAR_SCENARIOS`' order: roll and pitch gradients,
/// body damping, the load-sensitive cornering stiffness and the
/// longitudinal slip stiffness are drawn per car
/// (the constants above), with side slip and suspension pitch and roll in
/// the car simulator.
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
        // Suspension and tyres of the unladen car (their own stream, so the
        // other draws are those of the car without them).
        let mut r_susp = sub(5);
        let zeta = [0, 1].map(|_| CAR_BODY_DAMPING_RATIO.draw(&mut r_susp));
        vehicle.set_roll_gradient(CAR_ROLL_GRADIENT_DEG.draw(&mut r_susp), zeta[0]);
        vehicle.set_pitch_gradient(CAR_PITCH_GRADIENT_DEG.draw(&mut r_susp), zeta[1]);
        vehicle.set_cornering(
            CAR_CORNERING_COEFFICIENT.draw(&mut r_susp),
            CAR_CORNERING_PEAK_RATIO.draw(&mut r_susp),
        );
        // Drawn last on this stream, so the draws before it are those of
        // the cars before the longitudinal tyre was drawn.
        vehicle.tyre.slip_stiffness = CAR_SLIP_STIFFNESS.draw(&mut r_susp);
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

pub(super) fn road_car_hills(rng: &mut ChaCha8Rng, pace: f64) -> Course {
    let mut b = car_opening(20.0 * pace);
    for _ in 0..rng.random_range(6..=9) {
        b = b
            .grade(u(rng, -12.0, 12.0), u(rng, 60.0, 100.0))
            .speed(u(rng, 15.0, 25.0) * pace)
            .straight(u(rng, 250.0, 400.0));
    }
    b.grade(0.0, 80.0).straight(300.0).build()
}

pub(super) fn road_car_banked(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_car_mixed(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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
