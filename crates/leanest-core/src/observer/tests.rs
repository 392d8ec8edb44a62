//! Observer tests on exact synthetic signals: convergence, finite time,
//! robustness to dropouts, lock and spin, and the slope inversion itself.

use super::*;
use crate::G;
use std::vec::Vec;

pub(super) fn bmw() -> CarModel {
    CarModel {
        mass: 1093.3,
        wheel_radius: 0.344,
        wheel_inertia: 1.7,
        drag_area: 0.579,
        air_density: 1.204,
        rolling_resistance: 0.012,
        sprung_mass: 965.7,
        roll_arm: 0.614,
        roll_inertia: 207.3,
        roll_stiffness: 51_300.0,
        roll_damping: 3_250.0,
        cg_to_rear: 1.4,
        rear_cornering: 13.3,
    }
}

/// Exact wheel speed and torque of a car on constant slope `sigma` with speed
/// `v(t) = v0 + a sin(w t)` (wheel equation and body equation inverted).
pub(super) fn car_signal(m: &CarModel, sigma: f64, t: f64) -> ([f64; 4], f64, f64) {
    let (v0, a, w) = (20.0, 2.0, 0.5);
    let v = v0 + a * (w * t).sin();
    let dv = a * w * (w * t).cos();
    let re = m.wheel_radius;
    let fx =
        m.mass * dv + m.drag(v) + m.mass * G * (sigma.sin() + m.rolling_resistance * sigma.cos());
    let tq = re * fx + 4.0 * m.wheel_inertia * dv / re;
    ([v / re; 4], tq, dv)
}

#[test]
fn slope_inversion_is_exact() {
    let m = bmw();
    for deg in [-12.0f64, -3.0, 0.0, 4.0, 9.0] {
        let s = deg.to_radians();
        let ratio = s.sin() + m.rolling_resistance * s.cos();
        assert!((m.slope_from_ratio(ratio) - s).abs() < 1e-12, "{deg}");
    }
}

#[test]
fn both_cascades_recover_a_constant_slope() {
    let m = bmw();
    let sigma = 7f64.to_radians();
    let dt = 0.01;
    let tun = Tuning::default();
    let l = m.wheel_grade_rate(tun.slope_rate);
    let mut smo = SlopeCascade::new(m, tun.smo(l));
    let mut st = SlopeCascade::new(m, SuperTwisting::from_bound(l));
    let (mut e_smo, mut e_st) = (0.0f64, 0.0f64);
    for k in 0..3000 {
        let t = k as f64 * dt;
        let (w, tq, _) = car_signal(&m, sigma, t);
        let a = smo.update(w, tq, dt);
        let b = st.update(w, tq, dt);
        if t > 10.0 {
            e_smo = e_smo.max((a.slope - sigma).abs());
            e_st = e_st.max((b.slope - sigma).abs());
        }
    }
    // The model term carries the whole speed variation: the unknown d is
    // constant, and each observer's x2 only zig-zags by its gain times dt
    // around it: super-twisting by k2 dt per step (peak-to-peak 2 k2 dt,
    // k2 = 1.1 L = 1.68 rad/s^3), i.e. in slope 2 k2 dt Re Me / (M g) =
    // 0.0012 rad; the first order has L2 = k2.
    // The first-order relay cycle lasts several steps (x1 needs them to
    // cross its L1 dt band), up to 4 L2 dt in x2: 0.0024 rad.
    assert!(e_smo < 0.0024, "smo {}", e_smo.to_degrees());
    assert!(e_st < 0.0013, "st {}", e_st.to_degrees());
}

fn run_with(
    faults: &dyn Fn(f64, [f64; 4]) -> [f64; 4],
    method: CarMethod,
) -> (Vec<CarEstimate>, f64) {
    let m = bmw();
    let sigma = 5f64.to_radians();
    let dt = 0.01;
    // The synthetic road is not level at the start: no zero calibration.
    let tuning = Tuning {
        cal_time: 0.0,
        ..Tuning::default()
    };
    let mut obs = CarObserver::new(m, method, tuning);
    let mut out = Vec::new();
    for k in 0..4000 {
        let t = k as f64 * dt;
        let (w, tq, dv) = car_signal(&m, sigma, t);
        let s = CarSample {
            wheel_speed: faults(t, w),
            drive_torque: tq,
            acc_x: dv + G * sigma.sin(),
            acc_y: 0.0,
            gyro_x: 0.0,
            gyro_z: 0.0,
        };
        out.push(obs.update(&s, dt));
    }
    (out, sigma)
}

fn check_robust(
    faults: &dyn Fn(f64, [f64; 4]) -> [f64; 4],
    window: (f64, f64),
    expect: WheelStatus,
) {
    for method in CarMethod::ALL {
        let (out, sigma) = run_with(faults, method);
        let mut flagged = false;
        for (k, e) in out.iter().enumerate() {
            let t = k as f64 * 0.01;
            assert!(
                e.slope.is_finite() && e.bank.is_finite(),
                "{method:?} NaN at {t}"
            );
            if t >= window.0 && t < window.1 {
                flagged |= e.status == expect;
                // Held or flagged: a valid sample must still be accurate,
                // once past the detection latency (a spin must first grow
                // past the 4 % axle mismatch: ~0.15 s at this ramp).
                if e.valid && t >= window.0 + 0.3 {
                    assert!(
                        (e.slope - sigma).abs() < 0.03,
                        "{method:?} at {t}: {}",
                        e.slope
                    );
                }
            }
        }
        assert!(flagged, "{method:?}: {expect:?} never reported");
        // Recovered and valid again by the end, accurate.
        let last = out.last().copied().expect("samples");
        assert!(last.valid, "{method:?} not valid again");
        assert!(
            (last.slope - sigma).abs() < 0.02,
            "{method:?}: {}",
            last.slope
        );
    }
}

#[test]
fn survives_wheel_speed_dropouts() {
    // FL reads NaN for 2 s, then RR reads 0 for 1 s.
    let f = |t: f64, mut w: [f64; 4]| {
        if (12.0..14.0).contains(&t) {
            w[0] = f64::NAN;
        }
        if (20.0..21.0).contains(&t) {
            w[3] = 0.0;
        }
        w
    };
    check_robust(&f, (12.0, 21.0), WheelStatus::Dropout);
}

#[test]
fn survives_wheel_lock_under_braking() {
    // Front axle locks (reads 0) for 1.5 s, then rolls again.
    let f = |t: f64, mut w: [f64; 4]| {
        if (15.0..16.5).contains(&t) {
            w[0] = 0.0;
            w[1] = 0.0;
        }
        w
    };
    // The torque of the synthetic signal is positive; lock is declared
    // when the torque brakes, so drive the check with a braking torque.
    let m = bmw();
    let mut obs = CarObserver::new(m, CarMethod::SuperTwisting, Tuning::default());
    let mut saw_lock = false;
    for k in 0..2500 {
        let t = k as f64 * 0.01;
        let (w, _, _) = car_signal(&m, 0.0, t);
        let s = CarSample {
            wheel_speed: f(t, w),
            drive_torque: -800.0,
            acc_x: 0.0,
            acc_y: 0.0,
            gyro_x: 0.0,
            gyro_z: 0.0,
        };
        let e = obs.update(&s, 0.01);
        assert!(e.slope.is_finite());
        if (15.0..16.5).contains(&t) {
            saw_lock |= e.status == WheelStatus::Lock;
            assert!(!e.valid, "valid during a lock at {t}");
        }
    }
    assert!(saw_lock);
    // Zero readings without braking count as dropouts.
    check_robust(&f, (15.0, 16.5), WheelStatus::Dropout);
}

#[test]
fn survives_wheel_spin() {
    // Rear axle spins up 30 % over 0.3 s and stays there 1 s.
    let f = |t: f64, mut w: [f64; 4]| {
        if (18.0..19.3).contains(&t) {
            let k = 1.0 + 0.3 * ((t - 18.0) / 0.3).min(1.0);
            w[2] *= k;
            w[3] *= k;
        }
        w
    };
    check_robust(&f, (18.0, 19.3), WheelStatus::Spin);
}

#[test]
fn all_wheels_missing_holds_and_flags() {
    let f = |t: f64, w: [f64; 4]| {
        if (15.0..17.0).contains(&t) {
            [f64::NAN; 4]
        } else {
            w
        }
    };
    check_robust(&f, (15.0, 17.0), WheelStatus::NoData);
}

#[test]
fn bank_estimator_recovers_a_constant_bank_in_a_steady_turn() {
    // Steady right turn on bank chi: rho from Kr rho = -Ms h ay_s, phi = chi + rho.
    let m = bmw();
    let chi = 6f64.to_radians();
    let (v, kappa) = (20.0f64, 1.0 / 150.0);
    // Solve the static balance for phi by fixed point.
    let mut phi = chi;
    let mut ay = 0.0;
    for _ in 0..50 {
        ay = v * v * kappa * phi.cos() - G * phi.sin();
        phi = chi - m.sprung_mass * m.roll_arm * ay / m.roll_stiffness;
    }
    let mut b = BankEstimator::new(
        m,
        SuperTwisting::from_bound(0.3),
        SuperTwisting::from_bound(1.0),
    );
    let mut last = BankEstimate::default();
    for _ in 0..1000 {
        last = b.update(phi, ay, 0.01);
    }
    assert!((last.bank - chi).abs() < 1e-6, "{}", last.bank);
    assert!((static_bank(&m, phi, ay) - chi).abs() < 1e-12);
}

#[test]
fn kinematic_roll_is_exact_without_sideslip() {
    // ay_s = v psi' cos(phi) - g cos(sigma) sin(phi), r = psi' cos(sigma) cos(phi).
    let (v, psi_dot, sigma, phi) = (20.0f64, 0.12f64, 0.08f64, 0.1f64);
    let ay = v * psi_dot * sigma.cos() * phi.cos() - G * sigma.cos() * phi.sin();
    let r = psi_dot * sigma.cos() * phi.cos();
    let got = AbsoluteRoll::kinematic(v, r, ay, sigma);
    assert!((got - phi).abs() < 1e-12, "{got}");
}

#[test]
fn kalman_finds_slope_and_mass() {
    let truth = bmw();
    let heavy = CarModel {
        mass: truth.mass * 1.15,
        ..truth
    };
    let sigma = 4f64.to_radians();
    let mut kf = KalmanSlope::new(
        heavy,
        KalmanTuning {
            q_mu: 1e-13,
            ..KalmanTuning::default()
        },
    );
    for k in 0..30000 {
        let t = k as f64 * 0.01;
        let (w, tq, _) = car_signal(&truth, sigma, t);
        kf.update(w[0] * truth.wheel_radius, tq, 0.01);
    }
    assert!(
        (kf.slope() - sigma).abs() < 0.2f64.to_radians(),
        "{}",
        kf.slope().to_degrees()
    );
    assert!(
        (kf.mass() - truth.mass).abs() < 0.03 * truth.mass,
        "{}",
        kf.mass()
    );
}

#[test]
fn garbage_in_never_gives_nan() {
    let mut obs = CarObserver::new(bmw(), CarMethod::Smo, Tuning::default());
    let bad = [f64::NAN, f64::INFINITY, -1e300, 0.0, 1e300];
    for (k, &x) in bad.iter().cycle().take(200).enumerate() {
        let s = CarSample {
            wheel_speed: [x, 50.0, x, 50.0],
            drive_torque: x,
            acc_x: x,
            acc_y: x,
            gyro_x: x,
            gyro_z: x,
        };
        let dt = if k % 7 == 0 { -1.0 } else { 0.01 };
        let e = obs.update(&s, dt);
        assert!(
            e.slope.is_finite() && e.bank.is_finite() && e.roll.is_finite(),
            "{e:?}"
        );
    }
}
