//! The inertial sensors against the physics they claim: determinism, noise
//! statistics, bias truth, bandwidth, specific force, ADC, config errors.

mod sensors_common;

use leanest_core::kinematics::{Attitude, Body};
use leanest_core::G;
use leanest_sim::sensors::noise::mean_std;
use leanest_sim::sensors::{SensorConfig, SensorError, Sensors};
use leanest_sim::truth::TruthSample;
use sensors_common::{only_noise, run, turn, DT, ORIGIN};

#[test]
fn same_seed_same_rows_other_seed_other_rows() {
    let cfg = SensorConfig::motorcycle();
    let a = run(&cfg, 42, 3.0, 10, |t| turn(t, 15.0, 0.3));
    let b = run(&cfg, 42, 3.0, 10, |t| turn(t, 15.0, 0.3));
    let c = run(&cfg, 43, 3.0, 10, |t| turn(t, 15.0, 0.3));
    assert!(a.iter().zip(&b).all(|(x, y)| x.1 == y.1));
    let differ = a
        .iter()
        .zip(&c)
        .filter(|(x, y)| x.1.gyro_z != y.1.gyro_z)
        .count();
    assert!(differ > a.len() / 2, "only {differ} of {} differ", a.len());
    assert!(a.iter().filter(|r| r.1.gnss.is_some()).count() >= 29);
}

#[test]
fn one_sensor_config_does_not_shift_another_sensors_noise() {
    let cfg = SensorConfig::motorcycle();
    let mut other = cfg;
    other.accel.noise_density *= 3.0;
    other.gnss.horizontal_sigma = 0.0;
    let a = run(&cfg, 7, 1.0, 10, |t| turn(t, 15.0, 0.3));
    let b = run(&other, 7, 1.0, 10, |t| turn(t, 15.0, 0.3));
    let mut acc_differ = 0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.1.gyro_x, y.1.gyro_x);
        assert_eq!(x.1.gyro_z45, y.1.gyro_z45);
        assert_eq!(x.1.speed, y.1.speed);
        // Small noise draws round to the same ADC code at both densities.
        acc_differ += usize::from(x.1.acc_x != y.1.acc_x);
    }
    assert!(acc_differ > a.len() / 2, "{acc_differ} of {}", a.len());
}

#[test]
fn white_noise_sigma_is_density_times_root_output_rate() {
    // 100 Hz output: sigma = nd * 10, plus the quantisation variance lsb^2/12.
    // Sample std of N normals: relative sigma 1/sqrt(2N); bound 5 of those.
    let cfg = only_noise();
    let rows = run(&cfg, 3, 60.0, 10, |t| turn(t, 0.0, 0.0));
    let n = rows.len() as f64;
    let tol = 5.0 / (2.0 * n).sqrt();
    let check = |x: Vec<f64>, nd: f64, lsb: f64| {
        let want = ((nd * 10.0).powi(2) + lsb * lsb / 12.0).sqrt();
        let (m, s) = mean_std(&x);
        assert!((s / want - 1.0).abs() < tol, "std {s} vs {want}");
        m
    };
    let m = check(
        rows.iter().map(|r| r.1.gyro_y45).collect(),
        cfg.gyro.noise_density,
        cfg.gyro.lsb(),
    );
    assert!(m.abs() < 5.0 * cfg.gyro.noise_density * 10.0 / n.sqrt() + cfg.gyro.lsb());
    let m = check(
        rows.iter().map(|r| r.1.acc_z).collect(),
        cfg.accel.noise_density,
        cfg.accel.lsb(),
    );
    assert!((m + G).abs() < 5.0 * cfg.accel.noise_density * 10.0 / n.sqrt() + cfg.accel.lsb());
}

#[test]
fn reported_bias_is_what_the_gyro_reads_at_rest() {
    // Noise off, biases on: the reading is ADC(bias), so within half a step.
    let mut cfg = SensorConfig::motorcycle();
    cfg.gyro.noise_density = 0.0;
    cfg.gyro.bias_random_walk = 0.05_f64.to_radians(); // make the walk visible
    let rows = run(&cfg, 9, 20.0, 100, |t| turn(t, 0.0, 0.0));
    let lsb = cfg.gyro.lsb();
    for (_, r) in &rows {
        let g = [r.gyro_x, r.gyro_y, r.gyro_z, r.gyro_y45, r.gyro_z45];
        for (gi, bi) in g.iter().zip(r.bias) {
            assert!((gi - bi).abs() <= lsb / 2.0 + 1e-12);
            let bound = cfg.gyro.turn_on_bias_max + 0.05f64.to_radians() * 6.0 * 20f64.sqrt();
            assert!(bi.abs() < bound);
        }
    }
    let (first, last) = (rows[0].1.bias[0], rows[rows.len() - 1].1.bias[0]);
    assert_ne!(first, last);
}

#[test]
fn gyro_bandwidth_is_ten_hertz() {
    // Errors off: a 10 Hz roll-rate sine of 1 rad/s must come out at
    // 1/sqrt(2) (prewarped bilinear Butterworth). Peak picking on the 1 kHz
    // grid loses at most 1 - cos(pi * 10/1000) = 5e-4; quantisation 1e-4.
    let cfg = SensorConfig::ideal();
    let f = 10.0;
    let sine = |t: f64| TruthSample {
        t,
        omega: Body {
            x: (2.0 * std::f64::consts::PI * f * t).sin(),
            y: 0.0,
            z: 0.0,
        },
        ..Default::default()
    };
    let rows = run(&cfg, 1, 5.0, 1, sine);
    let peak = rows
        .iter()
        .filter(|r| r.0.t > 3.0)
        .map(|r| r.1.gyro_x.abs())
        .fold(0.0, f64::max);
    assert!((peak / 0.5f64.sqrt() - 1.0).abs() < 0.02, "gain {peak}");
    // The ideal columns are unfiltered.
    assert!(rows.iter().all(|r| r.1.ideal.gyro_x == r.0.omega.x));
}

#[test]
fn errors_off_outputs_match_ideal_to_a_quantisation_step() {
    let cfg = SensorConfig::ideal();
    let rows = run(&cfg, 1, 2.0, 10, |t| turn(t, 20.0, 0.4));
    let (gl, al) = (cfg.gyro.lsb(), cfg.accel.lsb());
    for (_, r) in rows.iter().skip(50) {
        let i = &r.ideal;
        for (m, w) in [
            (r.gyro_x, i.gyro_x),
            (r.gyro_y, i.gyro_y),
            (r.gyro_z, i.gyro_z),
            (r.gyro_y45, i.gyro_y45),
            (r.gyro_z45, i.gyro_z45),
        ] {
            assert!((m - w).abs() <= gl / 2.0 + 1e-9, "{m} vs {w}");
        }
        for (m, w) in [(r.acc_x, i.acc_x), (r.acc_y, i.acc_y), (r.acc_z, i.acc_z)] {
            // The specific force of a balanced steady turn is constant in
            // the body, so the filter passes it untouched.
            assert!((m - w).abs() <= al / 2.0 + 1e-9, "{m} vs {w}");
        }
        assert_eq!(r.bias, [0.0; 5]);
    }
}

#[test]
fn balanced_turn_specific_force_at_the_contact_point() {
    // Lean tan(phi) = v r / G: the resultant of gravity and the centripetal
    // force lies in the bike's plane, so f_y = 0 and f_z = -G / cos(phi).
    let mut cfg = SensorConfig::ideal();
    cfg.mount.imu_lever_arm = [0.0; 3];
    let (v, r) = (20.0, 0.4);
    let phi = (v * r / G).atan();
    let rows = run(&cfg, 1, 0.5, 10, |t| turn(t, v, r));
    let lsb = cfg.accel.lsb();
    for (_, row) in rows {
        let i = row.ideal;
        assert!(i.acc_x.abs() < 1e-12 && i.acc_y.abs() < 1e-12, "{i:?}");
        assert!((i.acc_z + G / phi.cos()).abs() < 1e-12);
        assert!((row.acc_z - i.acc_z).abs() <= lsb / 2.0);
    }
}

#[test]
fn at_rest_and_level_the_accelerometer_reads_minus_g() {
    let mut cfg = SensorConfig::ideal();
    cfg.mount.imu_lever_arm = [0.2, 0.1, -0.6];
    let rows = run(&cfg, 1, 0.5, 10, |t| turn(t, 0.0, 0.0));
    let lsb = cfg.accel.lsb();
    for (_, r) in rows {
        assert!(r.acc_x.abs() <= lsb / 2.0 && r.acc_y.abs() <= lsb / 2.0);
        assert!((r.acc_z + G).abs() <= lsb / 2.0);
        assert_eq!(
            [r.ideal.acc_x, r.ideal.acc_y, r.ideal.acc_z],
            [0.0, 0.0, -G]
        );
    }
}

#[test]
fn spinning_in_place_reads_the_centripetal_lever_arm_term() {
    // Yaw rate w about the reference point, level: f = omega x (omega x r) +
    // (0, 0, -G) = (-w^2 r_x, -w^2 r_y, -G).
    let mut cfg = SensorConfig::ideal();
    let r = [0.5, -0.2, -0.6];
    cfg.mount.imu_lever_arm = r;
    let w = 2.0;
    let spin = |t: f64| {
        let att = Attitude {
            yaw: w * t,
            ..Default::default()
        };
        TruthSample {
            t,
            att,
            omega: Body {
                x: 0.0,
                y: 0.0,
                z: w,
            },
            ..Default::default()
        }
    };
    let rows = run(&cfg, 1, 0.5, 10, spin);
    let lsb = cfg.accel.lsb();
    for (_, row) in rows {
        assert!((row.ideal.acc_x + w * w * r[0]).abs() < 1e-12);
        assert!((row.ideal.acc_y + w * w * r[1]).abs() < 1e-12);
        assert!((row.acc_x + w * w * r[0]).abs() <= lsb / 2.0);
        assert!((row.acc_y + w * w * r[1]).abs() <= lsb / 2.0);
        assert!((row.acc_z + G).abs() <= lsb / 2.0);
    }
}

#[test]
fn saturation_and_quantisation_bounds() {
    let cfg = SensorConfig::ideal();
    let lsb = cfg.gyro.lsb();
    let range = cfg.gyro.range;
    let fast = |t: f64| TruthSample {
        t,
        omega: Body {
            x: 0.123_456,
            y: 2.0 * range,
            z: -2.0 * range,
        },
        ..Default::default()
    };
    for (_, r) in run(&cfg, 1, 0.2, 10, fast) {
        assert_eq!(r.gyro_y, range - lsb);
        assert_eq!(r.gyro_z, -range);
        assert!((r.gyro_x - 0.123_456).abs() <= lsb / 2.0);
        for g in [r.gyro_x, r.gyro_y, r.gyro_z, r.gyro_y45, r.gyro_z45] {
            assert!(
                ((g / lsb) - (g / lsb).round()).abs() < 1e-9,
                "{g} off the grid"
            );
        }
    }
}

#[test]
fn absurd_configs_are_typed_errors() {
    let mut cfg = SensorConfig::motorcycle();
    cfg.gnss.rate = -1.0;
    assert!(matches!(
        Sensors::new(&cfg, 1, DT, ORIGIN),
        Err(SensorError::Parameter {
            name: "gnss.rate",
            ..
        })
    ));
    assert!(matches!(
        Sensors::new(&SensorConfig::bicycle(), 1, f64::NAN, ORIGIN),
        Err(SensorError::TimeStep(_))
    ));
    assert!(Sensors::new(&SensorConfig::bicycle(), 1, DT, ORIGIN).is_ok());
}
