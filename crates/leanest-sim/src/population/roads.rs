//! The two-wheeler families' road generators, the opening straight they
//! share, and the ISO 8608 unevenness laid over every drawn road.

use super::{sign, u, Span};
use crate::road::{Course, RoadBuilder, Unevenness};
use leanest_core::G;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Range of the ISO 8608 unevenness coefficient `Gd(n0)`, m^3 (log-uniform).
pub const UNEVENNESS_GD: Span = Span::new(4e-6, 256e-6);
/// Spatial-frequency band of the unevenness, cycles/m (wavelengths 20-100 m).
pub const UNEVENNESS_BAND: Span = Span::new(0.01, 0.05);

/// The ISO 8608 unevenness as a slope perturbation after the opening (see
/// module docs): the slope PSD of `Gd(n) = Gd(n0) (n/n0)^-2` is flat,
/// `(2 pi n0)^2 Gd(n0)`, so 16 cosines, one at a random frequency in each of
/// 16 equal sub-bands of width `dn`, carry amplitude `sqrt(2 G_slope dn)`
/// each. Faded in over 50 m after the opening.
pub(super) fn unevenness(rng: &mut impl Rng, course: &Course, gd: f64) -> Unevenness {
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
pub(super) fn opening_length(course: &Course) -> f64 {
    (OPENING_S * course.speed_targets[0].1).min(course.road.length())
}

/// Opening calibration straight, s.
pub(super) const OPENING_S: f64 = 12.0;

/// Opening straight at `v`, then enough straight at `v` for any machine to
/// brake to the first corner's speed without braking inside the opening.
pub(super) fn opening(rng: &mut impl Rng, v: f64) -> RoadBuilder {
    RoadBuilder::new(rng.random_range(0.0..360.0), v)
        .straight(OPENING_S * v)
        .straight(v * v / (2.0 * 2.0) + 20.0)
}

pub(super) fn road_track(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_country(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_circles(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_slalom(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_city(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_descent(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_criterium(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_motorcycle_mountain(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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

pub(super) fn road_bicycle_mountain(rng: &mut ChaCha8Rng, pace: f64) -> Course {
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
