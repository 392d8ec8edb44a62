//! The simulator's physics, checked against the kinematics and the balance.

mod common;

use common::attitude_error;
use leanest_core::kinematics::{Attitude, Body};
use leanest_core::G;
use leanest_sim::config::SimConfig;
use leanest_sim::motion::tyre_correction;
use leanest_sim::ride::{simulate, SimulatedRide};
use leanest_sim::scenario::{find, SCENARIOS};

fn ride(name: &str, overrides: &str) -> SimulatedRide {
    let sc = find(name).expect("scenario exists");
    let cfg = SimConfig::for_scenario(sc)
        .with_overrides(overrides)
        .expect("valid overrides");
    simulate(sc, &cfg, 7, 100.0, &mut |_| {}).expect("simulates")
}

fn col<'a>(r: &'a SimulatedRide, name: &str) -> &'a [f64] {
    r.column(name).unwrap_or_else(|| panic!("column {name}"))
}

/// Integrating the error-free body rates through the attitude kinematics
/// reproduces the attitude (see `common::attitude_error` for why the only
/// error left is RK4's O(h^4)): far below 0.05 deg.
#[test]
fn body_rates_integrate_to_the_true_attitude_in_every_scenario() {
    for sc in SCENARIOS {
        let r = ride(sc.name, "");
        let worst = attitude_error(&r);
        assert!(
            worst.to_degrees() < 0.05,
            "{}: attitude error {:.4} deg",
            sc.name,
            worst.to_degrees()
        );
    }
}

/// In a steady circle the lean satisfies the balance: thin-disc
/// `tan(phi0) = v * psi_dot / g` with the absolute yaw rate
/// `psi_dot = wz / (cos(phi) cos(theta))`, plus the toroidal-tyre correction.
/// With the rider's oscillation off, the smoothing and lead change nothing in
/// a steady state, so the only error is the speed controller's exponential
/// settling: 1e-6 rad is generous.
#[test]
fn steady_circles_satisfy_the_balance_with_the_tyre_correction() {
    let r = ride(
        "motorcycle-circles",
        "[rider]\nroll_oscillation_deg = 0.0\n",
    );
    let sc = find("motorcycle-circles").unwrap();
    let veh = sc.vehicle();
    let (t, v, kappa, acc) = (
        col(&r, "t"),
        col(&r, "speed_ref"),
        col(&r, "curvature_ref"),
        col(&r, "acc_long_ref"),
    );
    let (roll, pitch, wz) = (
        col(&r, "roll_ref"),
        col(&r, "pitch_ref"),
        col(&r, "gyro_z_ref"),
    );
    let window = 300; // 3 s either side
    let mut checked = 0;
    let mut leans = Vec::new();
    for k in window..t.len() - window {
        let steady = (k - window..k + window)
            .all(|j| (kappa[j] - kappa[k]).abs() < 1e-12 && acc[j].abs() < 1e-9);
        if !steady || kappa[k].abs() < 1e-6 {
            continue;
        }
        let psi_dot = wz[k] / (roll[k].cos() * pitch[k].cos());
        let phi0 = (v[k] * psi_dot / G).atan();
        let want = phi0 + tyre_correction(phi0, 0.0, &veh);
        assert!(
            (roll[k] - want).abs() < 1e-6,
            "t = {}: roll {} vs balance {}",
            t[k],
            roll[k],
            want
        );
        // and the yaw rate is the path's: psi_dot = v * kappa
        assert!((psi_dot - v[k] * kappa[k]).abs() < 1e-6);
        checked += 1;
        leans.push(roll[k].to_degrees().abs().round() as i64);
    }
    leans.sort();
    leans.dedup();
    assert!(checked > 10_000, "only {checked} steady samples");
    // Several distinct leans from ~11 to ~56 degrees (the tyre adds a few).
    assert!(
        leans.first().is_some_and(|&l| l <= 12) && leans.last().is_some_and(|&l| l >= 54),
        "{leans:?}"
    );
}

/// Error-free accelerometers read the specific force at the mounting point:
/// the second time derivative of the mounting point's position, minus
/// gravity, in body axes. The mounting point is `p + R r`. A central second
/// difference at 500 Hz has truncation error `dt^2/12 * |p''''|`, about 4e-5
/// m/s^2 for the rider's 2 Hz, 0.4 degree roll oscillation at a 0.7 m lever
/// arm: so 1e-3 wherever the motion is smooth. The few samples next to a
/// step in angular acceleration (clothoid joints, where the yaw acceleration
/// steps by `v^2 dkappa/ds`) may be off by up to that step times the lever
/// arm: at most 25^2 m^2/s^2 * (1/60 m / 35 m) / m * 0.63 m ~ 0.19 m/s^2 on this road.
#[test]
fn ideal_accelerometers_read_gravity_plus_the_path_acceleration() {
    let sc = find("motorcycle-country").unwrap();
    let cfg = SimConfig::for_scenario(sc);
    let r = simulate(sc, &cfg, 3, 500.0, &mut |_| {}).unwrap();
    let lever = cfg.sensors.mount.imu_lever_arm;
    let (t, pn, pe, pd) = (
        col(&r, "t"),
        col(&r, "pos_n_ref"),
        col(&r, "pos_e_ref"),
        col(&r, "pos_d_ref"),
    );
    let (roll, pitch, yaw) = (
        col(&r, "roll_ref"),
        col(&r, "pitch_ref"),
        col(&r, "yaw_ref"),
    );
    let (ax, ay, az) = (
        col(&r, "acc_x_ref"),
        col(&r, "acc_y_ref"),
        col(&r, "acc_z_ref"),
    );
    let att = |k: usize| Attitude {
        roll: roll[k],
        pitch: pitch[k],
        yaw: yaw[k],
    };
    let mount = |k: usize| {
        let m = leanest_core::kinematics::body_to_world(att(k), Body::from_array(lever));
        [pn[k] + m.n, pe[k] + m.e, pd[k] + m.d]
    };
    let (mut good, mut total, mut worst) = (0usize, 0usize, 0.0f64);
    for k in 1..t.len() - 1 {
        let h = t[k + 1] - t[k];
        let (a, b, c) = (mount(k - 1), mount(k), mount(k + 1));
        let acc: Vec<f64> = (0..3)
            .map(|i| (a[i] - 2.0 * b[i] + c[i]) / (h * h))
            .collect();
        let f = leanest_core::kinematics::world_to_body(
            att(k),
            leanest_core::kinematics::Ned {
                n: acc[0],
                e: acc[1],
                d: acc[2] - G,
            },
        );
        let err = (f.x - ax[k])
            .abs()
            .max((f.y - ay[k]).abs())
            .max((f.z - az[k]).abs());
        total += 1;
        if err < 1e-3 {
            good += 1;
        }
        worst = worst.max(err);
    }
    assert!(
        good as f64 > 0.995 * total as f64,
        "{good} of {total} within 1e-3 m/s^2"
    );
    assert!(worst < 0.25, "worst {worst} m/s^2");
}

/// Slope shows up as pitch, bank as the difference between absolute and road
/// roll, and the velocity never leaves the body x-z plane (no side slip).
#[test]
fn slope_gives_pitch_and_bank_separates_absolute_and_road_roll() {
    let r = ride(
        "motorcycle-country",
        "[rider]\nroll_oscillation_deg = 0.0\n",
    );
    let (roll, road_roll, bank) = (
        col(&r, "roll_ref"),
        col(&r, "road_roll_ref"),
        col(&r, "bank_ref"),
    );
    let (pitch, slope, acc, kappa) = (
        col(&r, "pitch_ref"),
        col(&r, "slope_ref"),
        col(&r, "acc_long_ref"),
        col(&r, "curvature_ref"),
    );
    let (yaw, pn, pe, pd) = (
        col(&r, "yaw_ref"),
        col(&r, "pos_n_ref"),
        col(&r, "pos_e_ref"),
        col(&r, "pos_d_ref"),
    );
    let mut on_slope = 0;
    let mut banked = 0;
    for k in 1..roll.len() - 1 {
        assert!((roll[k] - road_roll[k] - bank[k]).abs() < 1e-12);
        if bank[k].abs() > 4f64.to_radians() {
            banked += 1;
        }
        // Straight, steady, sloped: pitch equals the slope (suspension at rest,
        // asin(sin(sigma)/cos(0)) = sigma).
        if slope[k].abs() > 0.05 && kappa[k] == 0.0 && acc[k].abs() < 1e-6 && roll[k].abs() < 1e-9 {
            assert!(
                (pitch[k] - slope[k]).abs() < 1e-6,
                "pitch {} slope {}",
                pitch[k],
                slope[k]
            );
            on_slope += 1;
        }
        // No side slip: the velocity (central difference of position) has no body-y component.
        let v = leanest_core::kinematics::Ned {
            n: pn[k + 1] - pn[k - 1],
            e: pe[k + 1] - pe[k - 1],
            d: pd[k + 1] - pd[k - 1],
        };
        let b = leanest_core::kinematics::world_to_body(
            Attitude {
                roll: roll[k],
                pitch: pitch[k],
                yaw: yaw[k],
            },
            v,
        );
        let norm = (v.n * v.n + v.e * v.e + v.d * v.d).sqrt();
        if norm > 0.05 {
            assert!(
                (b.y / norm).abs() < 1e-3,
                "side slip {} at row {k}",
                b.y / norm
            );
        }
    }
    assert!(
        on_slope > 500 && banked > 500,
        "{on_slope} sloped, {banked} banked samples"
    );
}

#[test]
fn same_seed_same_ride_and_different_seed_different_ride() {
    let sc = find("motorcycle-slalom").unwrap();
    let cfg = SimConfig::for_scenario(sc);
    let a = simulate(sc, &cfg, 5, 100.0, &mut |_| {}).unwrap();
    let b = simulate(sc, &cfg, 5, 100.0, &mut |_| {}).unwrap();
    let c = simulate(sc, &cfg, 6, 100.0, &mut |_| {}).unwrap();
    let bits = |r: &SimulatedRide| {
        r.columns
            .iter()
            .flatten()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(col(&a, "gyro_x"), col(&c, "gyro_x"));
}

#[test]
fn every_scenario_opens_with_ten_seconds_straight_at_constant_speed() {
    for sc in SCENARIOS {
        let r = ride(sc.name, "");
        let (t, kappa, v, slope) = (
            col(&r, "t"),
            col(&r, "curvature_ref"),
            col(&r, "speed_ref"),
            col(&r, "slope_ref"),
        );
        let n = t.iter().take_while(|&&x| x <= 10.0).count();
        // The wheel is already turning at t = 0: the first encoder reading is a
        // full-window one (within one count, 0.19 m/s, and the drawn radius
        // error of a few tenths of a percent), not a start-up transient.
        let wheel = col(&r, "speed");
        assert!(
            (wheel[0] - v[0]).abs() < 0.2 + 0.01 * v[0],
            "{}: first wheel speed {} vs {}",
            sc.name,
            wheel[0],
            v[0]
        );
        for k in 0..n {
            assert_eq!(kappa[k], 0.0, "{}", sc.name);
            assert_eq!(slope[k], 0.0, "{}", sc.name);
            assert!(
                (v[k] - v[0]).abs() < 1e-9,
                "{}: speed {} at t = {}",
                sc.name,
                v[k],
                t[k]
            );
        }
    }
}
