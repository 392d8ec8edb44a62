//! Populations (issue 20): the car families draw within their ranges, drive,
//! and are kinematically consistent with side slip and suspension.

mod common;
mod populations_common;

use common::attitude_error;
use leanest_core::kinematics::{body_to_world, Attitude, Body};
use leanest_core::G;
use leanest_sim::population::{Split, TEST_SEEDS, TUNE_SEEDS};
use populations_common::{bits, col, unevenness_slope_bound};

// ---------------------------------------------------------------- cars

#[test]
fn car_families_draw_deterministically_within_their_ranges_and_drive() {
    use leanest_sim::car::CAR_SCENARIOS;
    use leanest_sim::population::{
        car_family, CAR_CORNERING_COEFFICIENT, CAR_CORNERING_PEAK_RATIO, CAR_FAMILIES, CAR_PAYLOAD,
        CAR_PRESETS, CAR_SLIP_STIFFNESS, CAR_TORQUE_BIAS,
    };
    assert_eq!(CAR_FAMILIES.len(), CAR_SCENARIOS.len());
    for sc in CAR_SCENARIOS {
        let f = car_family(sc.name).unwrap_or_else(|| panic!("{}", sc.name));
        for seed in Split::Tune.seeds(30) {
            let (a, b) = (f.draw(seed), f.draw(seed));
            assert_eq!(a.config, b.config);
            assert_eq!(a.course.speed_targets, b.course.speed_targets);
            let base = leanest_sim::car::CarParams::preset(a.preset).unwrap();
            assert!(CAR_PRESETS.contains(&a.preset));
            assert!(CAR_PAYLOAD.contains(a.payload));
            assert!((a.config.vehicle.mass - base.mass - a.payload).abs() < 1e-9);
            assert!(a.config.vehicle.check().is_ok());
            // The tyre: `set_cornering`'s inverse. `C(Fz) = c1 Fz - c2 Fz^2`
            // peaks at `Fz = c1 / (2 c2)`, drawn as `q F0` for the unladen
            // car's mean wheel load `F0`; at `F0` its coefficient is
            // `c1 - c2 F0`.
            let v = &a.config.vehicle;
            let f0 = 0.25 * base.mass * G;
            let q = v.cornering_c1 / (2.0 * v.cornering_c2 * f0);
            let coeff = v.cornering_c1 - v.cornering_c2 * f0;
            assert!(CAR_CORNERING_PEAK_RATIO.contains(q), "peak ratio {q}");
            assert!(
                CAR_CORNERING_COEFFICIENT.contains(coeff),
                "coefficient {coeff}"
            );
            assert!(CAR_SLIP_STIFFNESS.contains(v.tyre.slip_stiffness));
            let s = &a.config.sensors;
            assert!(s.check(1e-3).is_ok());
            let g = a.grade.ranges();
            assert!(
                g.accel_bias.contains(s.accel.bias_max) && g.gyro_bias.contains(s.gyro.bias_max)
            );
            assert!(g.accel_noise.contains(s.accel.noise) && g.gyro_noise.contains(s.gyro.noise));
            assert!(CAR_TORQUE_BIAS.contains(s.torque.bias_max));
            let road = &a.course.road;
            let v0 = a.course.speed_targets[0].1;
            let mut x = 0.0;
            while x <= 10.0 * v0 {
                assert_eq!(
                    (road.curvature(x), road.slope(x), road.bank(x)),
                    (0.0, 0.0, 0.0)
                );
                x += 0.5;
            }
            let mut x = 0.0;
            while x <= road.length() {
                assert!(road.bank(x).abs() <= 8f64.to_radians() + 1e-12);
                assert!(road.slope(x).abs() <= 0.12f64.atan() + unevenness_slope_bound());
                x += 1.0;
            }
        }
        // Every family drives to the end; same seed, same samples.
        let d = f.draw(TEST_SEEDS.start);
        let ride = |d: &leanest_sim::population::CarDraw| {
            d.simulate(20.0, &mut |_| {})
                .unwrap_or_else(|e| panic!("{}: {e}", sc.name))
        };
        let (r1, r2) = (ride(&d), ride(&f.draw(TEST_SEEDS.start)));
        assert_eq!(r1.scenario, sc.name);
        assert_eq!(bits(&r1), bits(&r2));
        let dist = col(&r1, "distance_ref");
        assert!(dist[dist.len() - 1] >= d.course.road.length() - 1.0);
    }
}

/// `R v` for the project's `Rz Rx Ry` attitude.
fn to_world(roll: f64, pitch: f64, yaw: f64, v: [f64; 3]) -> [f64; 3] {
    let att = Attitude { roll, pitch, yaw };
    body_to_world(
        att,
        Body {
            x: v[0],
            y: v[1],
            z: v[2],
        },
    )
    .to_array()
}

/// Kinematic consistency of the car (issue 20's Tests), every family, with
/// side slip, suspension roll and pitch, ideal sensors at the 1 kHz fine
/// step `h`:
///
/// - **Gyros.** RK4 over `2h` on the error-free body rates, from the first
///   attitude, against `roll_ref`, `pitch_ref`, `yaw_ref`. The simulator's
///   rates are the central differences of its sampled angles (ride.rs), so
///   each RK4 step errs by `O(h^3 |x'''|)` and a ride of `T` s by about
///   `T h^2 |x'''| / 3`: under 1e-5 rad for 200 s and `|x'''|` < 0.1 rad/s^3
///   (roll and pitch jerks of the suspension's 10-16 rad/s modes at
///   0.01 rad). Bound 1e-4 rad.
/// - **Accelerometers.** The IMU's position `p_O(s) + R r` (`p_O` from a
///   three-point Gauss rule on the road tangent over each step, exact to
///   `O(ds^6)`; `r = (0, 0, -h_s)`) has the central second difference
///   `(p[k+1] - 2 p[k] + p[k-1]) / h^2`; against `R f + g` at sample `k`. The
///   path part matches the simulator's step exactly up to
///   `(h a)^2 / 4` and `h^2 v^2 |a| / 2` (ride.rs takes the forward
///   acceleration and the mean speed), the lever-arm part to
///   `h^2 |r| |x''''| / 12` and the angular acceleration's central
///   difference to `h^2 |r| |w'''| / 6`: a few 1e-5 m/s^2 for the modes
///   above. Bound 1e-3 m/s^2, skipping the first 10 ms (the ride starts
///   at rest relative to the road's profile: the wheels take up the
///   driver's first torque in a step of `a` the stencils cannot resolve)
///   and the last two samples.
///
/// Where the angular acceleration steps within a fine step the two stencils
/// differ by a bounded amount (the slack in the loop).
///
/// It cannot pass without the new motion: each family must show body pitch
/// over 0.1 deg, and each with curves side slip and body roll over 0.1 deg
/// and a yaw rate that leaves `v kappa` by over 0.05 deg/s somewhere.
#[test]
fn every_car_family_is_kinematically_consistent_with_slip_and_suspension() {
    use leanest_sim::car::CarSensorConfig;
    use leanest_sim::population::CAR_FAMILIES;
    for f in CAR_FAMILIES {
        let mut d = f.draw(TUNE_SEEDS.start);
        d.config.sensors = CarSensorConfig::ideal();
        let r = d
            .simulate(1000.0, &mut |_| {})
            .unwrap_or_else(|e| panic!("{}: {e}", f.name));
        let c = |n: &str| col(&r, n);
        let (t, roll, pitch, yaw) = (c("t"), c("roll_ref"), c("pitch_ref"), c("yaw_ref"));
        let (wx, wy, wz) = (c("gyro_x_ref"), c("gyro_y_ref"), c("gyro_z_ref"));
        let n = t.len();
        let h = t[1] - t[0];
        // The measured channels are the truth with ideal sensors.
        for (m, tr) in [("gyro_x", wx), ("gyro_z", wz)] {
            assert!(
                c(m).iter().zip(tr).all(|(a, b)| (a - b).abs() < 1e-12),
                "{m}"
            );
        }
        for (m, tr) in [("acc_x", "acc_x_ref"), ("acc_y", "acc_y_ref")] {
            assert!(
                c(m).iter().zip(c(tr)).all(|(a, b)| (a - b).abs() < 1e-12),
                "{m}"
            );
        }
        // Gyros against attitude.
        let att_err = attitude_error(&r);
        // Accelerometers against the second difference of position.
        let road = &d.course.road;
        let hs = d.config.vehicle.sprung_cg_height;
        let s = c("distance_ref");
        let gauss = |a: f64, b: f64| {
            let (m, w) = (0.5 * (a + b), 0.5 * (b - a));
            let x = (0.6f64).sqrt() * w;
            let d = |s: f64| road.tangent(s).to_array();
            let (d0, d1, d2) = (d(m - x), d(m), d(m + x));
            [0, 1, 2].map(|i| w / 9.0 * (5.0 * d0[i] + 8.0 * d1[i] + 5.0 * d2[i]))
        };
        let arm = |k: usize| to_world(roll[k], pitch[k], yaw[k], [0.0, 0.0, -hs]);
        let (ax, ay, az) = (c("acc_x_ref"), c("acc_y_ref"), c("acc_z_ref"));
        // Where the angular acceleration steps inside a sample (the torque
        // split switches between the driven axle and the brakes, the wheels
        // spin up at the start: the tyre passes the step to the body's pitch
        // within a fine step), the second difference weights it by a
        // triangle and the simulator's central difference of the rate by a
        // box over the same two steps: they differ by at most `|r| D / 8`
        // for a step `D`, which the rate's second differences at `k-1..k+1`
        // bound from above (`sum |w[j+1] - 2 w[j] + w[j-1]| / h >= D`).
        let jump = |j: usize| {
            [wx, wy]
                .iter()
                .map(|w| (w[j + 1] - 2.0 * w[j] + w[j - 1]).abs() / h)
                .fold(0.0f64, f64::max)
        };
        let step_slack = |k: usize| hs * (jump(k - 1) + jump(k) + jump(k + 1)) / 8.0;
        let mut acc_err = 0.0f64;
        for k in 10..n - 2 {
            let (dp0, dp1) = (gauss(s[k - 1], s[k]), gauss(s[k], s[k + 1]));
            let (r0, r1, r2) = (arm(k - 1), arm(k), arm(k + 1));
            let f = to_world(roll[k], pitch[k], yaw[k], [ax[k], ay[k], az[k]]);
            for i in 0..3 {
                let d2 = (dp1[i] - dp0[i] + r2[i] - 2.0 * r1[i] + r0[i]) / (h * h);
                let g = if i == 2 { G } else { 0.0 };
                acc_err = acc_err.max((d2 - (f[i] + g)).abs() - step_slack(k));
            }
        }
        let max = |n: &str| c(n).iter().fold(0.0f64, |m, x| m.max(x.abs())).to_degrees();
        let (v, kappa) = (c("speed_ref"), c("curvature_ref"));
        let yaw_gap = (0..n)
            .map(|k| (wz[k] - v[k] * kappa[k]).abs())
            .fold(0.0f64, f64::max)
            .to_degrees();
        println!(
            "{:12} attitude {:.2e} rad, accel {:.2e} m/s^2; max slip {:.3} deg, body pitch {:.3} deg, body roll {:.3} deg, |r - v kappa| {:.3} deg/s",
            f.name,
            att_err,
            acc_err,
            max("sideslip_ref"),
            max("body_pitch_ref"),
            max("body_roll_ref"),
            yaw_gap
        );
        assert!(att_err < 1e-4, "{}: attitude {att_err:.3e} rad", f.name);
        assert!(
            acc_err < 1e-3,
            "{}: accelerometer {acc_err:.3e} m/s^2",
            f.name
        );
        assert!(max("body_pitch_ref") > 0.1, "{}: no body pitch", f.name);
        if max("curvature_ref") > 0.0 {
            assert!(max("sideslip_ref") > 0.1, "{}: no side slip", f.name);
            assert!(max("body_roll_ref") > 0.1, "{}: no body roll", f.name);
            assert!(yaw_gap > 0.05, "{}: yaw rate is v kappa", f.name);
        }
    }
}
