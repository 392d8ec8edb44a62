//! Shared truth trajectories and the fine-grid driver of the sensor tests.
#![allow(dead_code)] // each test binary uses a different subset

use leanest_core::geodesy::Geodetic;
use leanest_core::kinematics::{body_rates, Attitude, AttitudeRates, Ned};
use leanest_core::G;
use leanest_sim::sensors::{SensorConfig, SensorRow, Sensors};
use leanest_sim::truth::TruthSample;

pub const DT: f64 = 1e-3;
pub const ORIGIN: Geodetic = Geodetic {
    lat_deg: 45.6,
    lon_deg: 9.3,
    alt: 200.0,
};

/// A steady right-hand turn at speed `v` and yaw rate `r`, balanced lean,
/// level road, starting north from the origin.
pub fn turn(t: f64, v: f64, r: f64) -> TruthSample {
    let roll = (v * r / G).atan();
    let att = Attitude {
        yaw: r * t,
        roll,
        pitch: 0.0,
    };
    let rates = AttitudeRates {
        yaw: r,
        roll: 0.0,
        pitch: 0.0,
    };
    let (s, c) = (r * t).sin_cos();
    let rad = if r != 0.0 { v / r } else { 0.0 };
    let (pos, acc) = if r != 0.0 {
        (
            Ned {
                n: rad * s,
                e: rad * (1.0 - c),
                d: 0.0,
            },
            Ned {
                n: -v * r * s,
                e: v * r * c,
                d: 0.0,
            },
        )
    } else {
        (
            Ned {
                n: v * t,
                e: 0.0,
                d: 0.0,
            },
            Ned::default(),
        )
    };
    TruthSample {
        t,
        pos,
        vel: Ned {
            n: v * c,
            e: v * s,
            d: 0.0,
        },
        acc,
        att,
        att_rates: rates,
        omega: body_rates(att, rates),
        speed: v,
        distance: v * t,
        curvature: if v > 0.0 { r / v } else { 0.0 },
        road_roll: roll,
        ..Default::default()
    }
}

/// Run `secs` seconds of `truth` on the 1 kHz grid, reading every `every`
/// steps (from step 0, like the simulator).
pub fn run(
    cfg: &SensorConfig,
    seed: u64,
    secs: f64,
    every: usize,
    truth: impl Fn(f64) -> TruthSample,
) -> Vec<(TruthSample, SensorRow)> {
    let mut s = Sensors::new(cfg, seed, DT, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    let n = (secs / DT).round() as usize;
    let mut out = Vec::new();
    for k in 0..=n {
        let tr = truth(k as f64 * DT);
        s.step(&tr);
        if k % every == 0 {
            out.push((tr, s.read(&tr)));
        }
    }
    out
}

pub fn only_noise() -> SensorConfig {
    let mut c = SensorConfig::motorcycle();
    for p in [&mut c.gyro.misalignment_sigma, &mut c.gyro.scale_sigma] {
        *p = 0.0;
    }
    c.gyro.turn_on_bias_max = 0.0;
    c.gyro.bias_random_walk = 0.0;
    c.accel.misalignment_sigma = 0.0;
    c.accel.scale_sigma = 0.0;
    c.accel.turn_on_bias_sigma = 0.0;
    c.accel.bias_random_walk = 0.0;
    c
}
