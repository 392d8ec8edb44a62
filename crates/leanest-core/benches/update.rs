//! Cost of one `update` per roll estimator, with Madgwick in the same run as
//! the yardstick. Run: `cargo bench -p leanest-core --bench update`.
//!
//! The stream is a 60 s ride at 100 Hz (straight, then a slow weave of
//! turns at 12-40 degrees with noise and 1 deg/s gyro biases), replayed in a
//! loop, so branch predictors see realistic variation rather than a constant.

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use leanest_core::ahrs::{FusionAhrs, FusionConfig, Madgwick, Mahony, NaiveIntegration};
use leanest_core::kinematics::{body_rates, to_45, Attitude, AttitudeRates, Body};
use leanest_core::roll::{
    BlendConfig, BlendedRoll, GyroLfMode, GyroRoll, ImuSample, LeanLeadMode, RollEstimate,
    RollEstimator, SpeedRoll, SplitConfig, WarpingFunction,
};
use leanest_core::G;
use std::hint::black_box;

fn stream() -> Vec<ImuSample> {
    let dt = 0.01;
    let v = 20.0;
    let mut out = Vec::with_capacity(6000);
    let mut noise = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        noise ^= noise << 13;
        noise ^= noise >> 7;
        noise ^= noise << 17;
        (noise as f64 / u64::MAX as f64 - 0.5) * 0.02
    };
    for k in 0..6000 {
        let t = k as f64 * dt;
        let w = 0.4;
        let (roll, roll_dot) = if t < 10.0 {
            (0.0, 0.0)
        } else {
            (0.5 * (w * t).sin(), 0.5 * w * (w * t).cos())
        };
        let yaw_rate = G * roll.tan() / v;
        let att = Attitude {
            yaw: 0.0,
            roll,
            pitch: 0.0,
        };
        let b = body_rates(
            att,
            AttitudeRates {
                yaw: yaw_rate,
                roll: roll_dot,
                pitch: 0.0,
            },
        );
        let (y45, z45) = to_45(b.y, b.z);
        let bias = 1f64.to_radians();
        out.push(ImuSample {
            dt,
            gyro_x: b.x + bias + rnd(),
            gyro_y: Some(b.y + bias + rnd()),
            gyro_z: Some(b.z + bias + rnd()),
            gyro_y45: Some(y45 + bias + rnd()),
            gyro_z45: Some(z45 + bias + rnd()),
            acc: Some(Body {
                x: rnd(),
                y: rnd(),
                z: -G / roll.cos() + rnd(),
            }),
            speed: Some(v + rnd()),
        });
    }
    out
}

fn bench(c: &mut Criterion) {
    let samples = stream();
    let mut group = c.benchmark_group("update");
    group.throughput(Throughput::Elements(1));
    let mut run = |name: &str, est: &mut dyn RollEstimator| {
        let mut k = 0;
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let e = est.update(black_box(&samples[k]));
                k = (k + 1) % samples.len();
                black_box(e.roll)
            })
        });
    };
    // The yardstick: the `ahrs` crate's Madgwick, with and without the
    // roll out of its quaternion.
    run("ahrs-crate-madgwick", &mut AhrsCrate::new(true));
    run("ahrs-crate-madgwick-no-euler", &mut AhrsCrate::new(false));
    run("madgwick", &mut Madgwick::new(0.1));
    run("mahony", &mut Mahony::new(0.5, 0.0));
    run("fusion", &mut FusionAhrs::new(FusionConfig::default()));
    run("naive", &mut NaiveIntegration::new(0.0));
    run(
        "speed",
        &mut SpeedRoll::new(SplitConfig::default(), WarpingFunction::Ideal),
    );
    // The plain steady balance (no lead correction), as before session 3.
    run(
        "speed-steady",
        &mut SpeedRoll::new(
            SplitConfig {
                lean_lead: LeanLeadMode::Fixed(0.0),
                ..SplitConfig::default()
            },
            WarpingFunction::Ideal,
        ),
    );
    run(
        "gyro",
        &mut GyroRoll::new(SplitConfig::default(), GyroLfMode::LeastSquares),
    );
    run("blend", &mut BlendedRoll::new(BlendConfig::default()));
    run(
        "blend-roll-share",
        &mut BlendedRoll::new(blend_roll_share()),
    );
    group.finish();
}

/// The blend with the roll gyro's share of the pitch rate learnt (its
/// ninth state; prior 0.03, as `roll_share`'s test), off by default.
fn blend_roll_share() -> BlendConfig {
    BlendConfig {
        roll_share_std: 0.03,
        ..BlendConfig::default()
    }
}

/// The `ahrs` crate's Madgwick (f64, sample period 0.01 s, its usual beta
/// 0.1) behind the same streaming trait, so it is timed the same way.
/// `euler: false` skips the roll out of the quaternion (`euler_angles`) and
/// returns a quaternion component instead, to time the filter step alone.
struct AhrsCrate {
    m: ahrs::Madgwick<f64>,
    euler: bool,
}

impl AhrsCrate {
    fn new(euler: bool) -> Self {
        AhrsCrate {
            m: ahrs::Madgwick::new(0.01, 0.1),
            euler,
        }
    }
}

impl RollEstimator for AhrsCrate {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        use ahrs::Ahrs;
        let acc = s.acc.unwrap_or_default();
        let g =
            nalgebra_ahrs::Vector3::new(s.gyro_x, s.gyro_y.unwrap_or(0.0), s.gyro_z.unwrap_or(0.0));
        let a = nalgebra_ahrs::Vector3::new(acc.x, acc.y, acc.z);
        let roll = match self.m.update_imu(&g, &a) {
            Ok(q) if self.euler => q.euler_angles().0,
            Ok(q) => q.i,
            Err(_) => f64::NAN,
        };
        RollEstimate {
            roll,
            ..Default::default()
        }
    }
    fn name(&self) -> &'static str {
        if self.euler {
            "ahrs-crate-madgwick"
        } else {
            "ahrs-crate-madgwick-no-euler"
        }
    }
}

/// Every estimator of the bench by name, for the fixed-count mode.
fn by_name(name: &str) -> Option<Box<dyn RollEstimator>> {
    Some(match name {
        "ahrs-crate-madgwick" => Box::new(AhrsCrate::new(true)),
        "ahrs-crate-madgwick-no-euler" => Box::new(AhrsCrate::new(false)),
        "madgwick" => Box::new(Madgwick::new(0.1)),
        "mahony" => Box::new(Mahony::new(0.5, 0.0)),
        "fusion" => Box::new(FusionAhrs::new(FusionConfig::default())),
        "naive" => Box::new(NaiveIntegration::new(0.0)),
        "speed" => Box::new(SpeedRoll::new(
            SplitConfig::default(),
            WarpingFunction::Ideal,
        )),
        "speed-steady" => Box::new(SpeedRoll::new(
            SplitConfig {
                lean_lead: LeanLeadMode::Fixed(0.0),
                ..SplitConfig::default()
            },
            WarpingFunction::Ideal,
        )),
        "gyro" => Box::new(GyroRoll::new(
            SplitConfig::default(),
            GyroLfMode::LeastSquares,
        )),
        "blend" => Box::new(BlendedRoll::new(BlendConfig::default())),
        "blend-roll-share" => Box::new(BlendedRoll::new(blend_roll_share())),
        _ => return None,
    })
}

criterion_group!(benches, bench);

/// `UPDATE_ONLY=NAME UPDATE_N=N`: just `N` updates of one estimator, for an
/// outside CPU-time measurement (`perf stat -e task-clock`) that a loaded,
/// shared machine does not distort the way it distorts wall time.
fn main() {
    if let (Ok(name), Ok(n)) = (std::env::var("UPDATE_ONLY"), std::env::var("UPDATE_N")) {
        let n: usize = n.parse().unwrap_or(0);
        let samples = stream();
        let Some(mut est) = by_name(&name) else {
            eprintln!("unknown estimator {name}");
            std::process::exit(2);
        };
        let mut acc = 0.0;
        for k in 0..n {
            acc += est.update(black_box(&samples[k % samples.len()])).roll;
        }
        println!("{name} {n} {acc}");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
