//! Car physics invariants: steady state on a constant slope, steady roll on
//! a banked curve, wheel speed without slip, determinism.

use leanest_core::G;
use leanest_sim::car::dynamics::{distribute, lateral_specific_force, step, CarState};
use leanest_sim::car::sensors::CarSensorConfig;
use leanest_sim::car::{simulate_course, simulate_named, CarConfig, CarParams};
use leanest_sim::road::RoadBuilder;

#[test]
fn steady_state_on_a_constant_slope_balances_drag_and_grade() {
    let p = CarParams::bmw_320i();
    let course = RoadBuilder::new(0.0, 20.0)
        .grade(8.0, 0.0)
        .straight(3000.0)
        .build();
    let mut x = CarState::rolling(&p, 20.0);
    let sigma = 0.08f64.atan();
    let drag = 0.5 * p.air_density * p.drag_area * 400.0;
    let need = drag + p.mass * G * (sigma.sin() + p.rolling_resistance * sigma.cos());
    for _ in 0..20_000 {
        step(
            &p,
            &course.road,
            &mut x,
            distribute(&p, p.wheel_radius * need),
            1e-3,
        );
    }
    // Constant torque Re*need: the body equation holds at every step, and
    // v' decays (time constant M / (rho Cx A v) ~ 80 s from the small start
    // mismatch the wheels' spin-up leaves) while Fx -> need.
    let grade = p.mass * G * (sigma.sin() + p.rolling_resistance * sigma.cos());
    assert!(x.accel.abs() < 1e-3, "{}", x.accel);
    assert!((x.fx - need).abs() < 2e-3 * need, "{} vs {need}", x.fx);
    assert!(grade < need);
    // Rear-driven: the front wheels roll free, omega = v / Re to the
    // rolling-resistance slip of a free wheel (0).
    assert!((x.omega[0] * p.wheel_radius - x.v).abs() < 1e-6 * x.v);
}

#[test]
fn steady_roll_on_a_banked_curve_is_the_static_solution() {
    let p = CarParams::bmw_320i();
    let (r, chi) = (150.0f64, 6f64.to_radians());
    let course = RoadBuilder::new(0.0, 20.0)
        .turn_banked(r, 340.0, 0.1, 6.0)
        .build();
    let mut x = CarState::rolling(&p, 20.0);
    x.s = 10.0;
    let drag = 0.5 * p.air_density * p.drag_area * 400.0;
    let hold = p.wheel_radius * (drag + p.mass * G * p.rolling_resistance);
    for _ in 0..15_000 {
        step(&p, &course.road, &mut x, distribute(&p, hold), 1e-3);
    }
    // Static roll: Kr rho = -Ms h f_y(chi + rho), solved by fixed point.
    let kappa = 1.0 / r;
    let mut rho = 0.0;
    for _ in 0..100 {
        let fy = lateral_specific_force(x.v, kappa, 0.0, 0.0, chi + rho);
        rho = -p.sprung_mass * p.sprung_cg_height * fy / p.roll_stiffness;
    }
    assert!(x.rho_rate.abs() < 1e-6, "{}", x.rho_rate);
    assert!((x.rho - rho).abs() < 1e-6, "{} vs {rho}", x.rho);
}

#[test]
fn ideal_wheel_speed_is_v_over_re_on_an_undriven_wheel() {
    let course = RoadBuilder::new(0.0, 15.0).straight(400.0).build();
    let mut cfg = CarConfig::new(CarParams::bmw_320i());
    cfg.sensors = CarSensorConfig::ideal();
    let ride = simulate_course(&course, &cfg, 1, 100.0, &mut |_| {}).expect("ride");
    let fl = ride.column("wheel_speed_fl").expect("fl");
    let v = ride.column("speed_ref").expect("v");
    for (w, v) in fl.iter().zip(v).skip(10) {
        assert!((w * 0.344 - v).abs() < 1e-3 * v, "{w} {v}");
    }
}

#[test]
fn rides_are_deterministic_and_seeds_differ() {
    let a = simulate_named("car-banked", None, 3, 50.0, &mut |_| {}).expect("a");
    let b = simulate_named("car-banked", None, 3, 50.0, &mut |_| {}).expect("b");
    let c = simulate_named("car-banked", None, 4, 50.0, &mut |_| {}).expect("c");
    assert_eq!(a.columns, b.columns);
    assert_ne!(a.column("acc_y"), c.column("acc_y"));
    // Truth does not depend on the seed.
    assert_eq!(a.column("bank_ref"), c.column("bank_ref"));
    let bank = a.column("bank_ref").expect("bank");
    assert!(bank.iter().any(|b| b.abs() > 7.9f64.to_radians()));
}

#[test]
fn scenarios_open_level_and_straight_for_ten_seconds() {
    for sc in leanest_sim::car::CAR_SCENARIOS {
        let ride = simulate_named(sc.name, None, 1, 50.0, &mut |_| {}).expect("ride");
        let t = ride.column("t").expect("t");
        let n = t.partition_point(|&x| x < 10.0);
        for c in ["slope_ref", "bank_ref", "curvature_ref"] {
            let col = ride.column(c).expect(c);
            assert!(col[..n].iter().all(|v| *v == 0.0), "{} {c}", sc.name);
        }
    }
}

#[test]
fn toml_overrides_reach_the_vehicle_and_bad_keys_are_refused() {
    let cfg = CarConfig::new(CarParams::bmw_320i());
    let heavier = cfg
        .with_overrides("[vehicle]\nmass = 1400.0\n")
        .expect("ok");
    assert_eq!(heavier.vehicle.mass, 1400.0);
    assert!(cfg.with_overrides("[vehicle]\nmas = 1.0\n").is_err());
    // The BMW's derived roll stiffness and damping match the figures.
    let p = CarParams::bmw_320i();
    assert!(
        (p.roll_stiffness - 51_300.0).abs() < 100.0,
        "{}",
        p.roll_stiffness
    );
    assert!(
        (p.roll_damping - 3_250.0).abs() < 10.0,
        "{}",
        p.roll_damping
    );
}

/// Faults on `car-hills`: FL lost (NaN) 25-27 s, RR reading 0 50-51 s, a
/// hard brake 40-41 s and a hard launch 70-71.5 s (shared with the
/// `car_fault_trace` example).
const FAULTS: &str = include_str!("data/car_faults.toml");

fn in_window(t: f64, a: f64, b: f64) -> bool {
    t >= a && t < b
}

#[test]
fn hard_braking_locks_and_a_hard_launch_spins_the_wheels() {
    let ride = simulate_named("car-hills", Some(FAULTS), 1, 100.0, &mut |_| {}).expect("ride");
    let col = |n: &str| ride.column(n).expect(n);
    let (t, v) = (col("t"), col("speed_ref"));
    let w = [
        col("wheel_speed_fl"),
        col("wheel_speed_fr"),
        col("wheel_speed_rl"),
        col("wheel_speed_rr"),
    ];
    let re = CarParams::bmw_320i().wheel_radius;
    let (mut locked, mut spun) = (false, false);
    for k in 0..t.len() {
        // 9 kN m of brake is twice what the tyres transmit at mu ~ 1.17
        // (mu M g Re ~ 4.4 kN m): the wheels stop while the car slides on.
        if in_window(t[k], 40.3, 41.0) {
            assert!(v[k] > 5.0, "the car stopped at {}", t[k]);
            locked |= w[1][k] * re < 0.1 * v[k];
        }
        // 5 kN m on the rear axle (rear load ~ 5.3 kN, mu Fz Re ~ 2.1 kN m):
        // the driven wheels run away from the road speed.
        if in_window(t[k], 70.5, 71.5) {
            spun |= w[2][k] * re > 1.2 * v[k];
            // The undriven front wheels still roll with the car.
            assert!((w[0][k] * re - v[k]).abs() < 0.05 * v[k] + 0.2, "{}", t[k]);
        }
        if in_window(t[k], 25.0, 27.0) {
            assert!(w[0][k].is_nan());
        } else {
            assert!(w[0][k].is_finite());
        }
        if in_window(t[k], 50.0, 51.0) {
            assert_eq!(w[3][k], 0.0);
        }
    }
    assert!(locked, "no lock under 9 kN m of brake");
    assert!(spun, "no spin under 5 kN m of drive");
    // The rest of the ride is still a ride: it ends on the road's end.
    assert!(col("distance_ref").last().copied().unwrap_or(0.0) > 2000.0);
}

#[test]
fn every_observer_holds_or_flags_through_dropouts_lock_and_spin_and_recovers() {
    use leanest_core::observer::{CarMethod, CarObserver, CarSample, Tuning};
    let ride = simulate_named("car-hills", Some(FAULTS), 1, 100.0, &mut |_| {}).expect("ride");
    let clean = simulate_named("car-hills", None, 1, 100.0, &mut |_| {}).expect("ride");
    let model = CarParams::bmw_320i().model();
    let run = |r: &leanest_sim::ride::SimulatedRide, m: CarMethod| {
        let col = |n: &str| r.column(n).expect(n).to_vec();
        let (t, tq, ax, ay, gx, gz) = (
            col("t"),
            col("drive_torque"),
            col("acc_x"),
            col("acc_y"),
            col("gyro_x"),
            col("gyro_z"),
        );
        let w = [
            col("wheel_speed_fl"),
            col("wheel_speed_fr"),
            col("wheel_speed_rl"),
            col("wheel_speed_rr"),
        ];
        let mut obs = CarObserver::new(model, m, Tuning::default());
        let mut out = Vec::new();
        for k in 0..t.len() {
            let dt = if k == 0 { 0.0 } else { t[k] - t[k - 1] };
            let s = CarSample {
                wheel_speed: [w[0][k], w[1][k], w[2][k], w[3][k]],
                drive_torque: tq[k],
                acc_x: ax[k],
                acc_y: ay[k],
                gyro_x: gx[k],
                gyro_z: gz[k],
            };
            out.push((t[k], obs.update(&s, dt)));
        }
        out
    };
    let slope_ref = ride.column("slope_ref").expect("slope_ref");
    for m in CarMethod::ALL {
        let est = run(&ride, m);
        // Worst error of the fault-free ride past calibration: the scale of
        // this method's normal accuracy.
        let normal = run(&clean, m)
            .iter()
            .zip(clean.column("slope_ref").expect("ref"))
            .filter(|((t, _), _)| *t > 10.0)
            .map(|((_, e), r)| (e.slope - r).abs())
            .fold(0.0f64, f64::max);
        let (mut flagged_lock, mut flagged_spin) = (false, false);
        for ((t, e), r) in est.iter().zip(slope_ref) {
            assert!(
                e.slope.is_finite() && e.bank.is_finite() && e.speed.is_finite(),
                "{m:?} NaN at {t}: {e:?}"
            );
            flagged_lock |= in_window(*t, 40.0, 41.5) && !e.valid;
            flagged_spin |= in_window(*t, 70.0, 72.0) && !e.valid;
            // Whatever is flagged valid is as good as on the clean ride
            // (plus 0.5 deg: the faults change the speed profile).
            if e.valid && *t > 10.0 {
                assert!(
                    (e.slope - r).abs() < normal + 0.5f64.to_radians(),
                    "{m:?} valid but off at {t}: {} vs {}",
                    e.slope.to_degrees(),
                    r.to_degrees()
                );
            }
        }
        assert!(flagged_lock, "{m:?}: lock never flagged");
        assert!(flagged_spin, "{m:?}: spin never flagged");
        // Recovered: valid for most of the last 30 s.
        let tail: Vec<_> = est
            .iter()
            .filter(|(t, _)| *t > est.last().map_or(0.0, |l| l.0) - 30.0)
            .collect();
        let share = tail.iter().filter(|(_, e)| e.valid).count() as f64 / tail.len().max(1) as f64;
        assert!(share > 0.95, "{m:?}: valid {share}");
    }
}

/// Steady cornering on a level curve: the side slip settles on the
/// single-track model's `beta = lr kappa - M lf v^2 kappa / (L Cr)` with the
/// rear axle's load-sensitive stiffness at the steady loads (car/lateral.rs),
/// and the yaw rate on `v kappa`. Tolerance: the slip's and roll's modes are
/// damped (zeta ~ 0.3 at 20 m/s, ~ 10 rad/s), so after 15 s their transients
/// are below 1e-12 of the step; what is left is the slow speed drift.
#[test]
fn steady_side_slip_is_the_single_track_solution() {
    use leanest_sim::car::lateral::{axle_stiffness, lateral_transfer};
    let p = CarParams::bmw_320i();
    let r = 150.0f64;
    let course = RoadBuilder::new(0.0, 20.0).turn(r, 340.0, 0.1).build();
    let mut x = CarState::rolling(&p, 20.0);
    x.s = 10.0;
    let drag = 0.5 * p.air_density * p.drag_area * 400.0;
    let hold = p.wheel_radius * (drag + p.mass * G * p.rolling_resistance);
    for _ in 0..15_000 {
        step(&p, &course.road, &mut x, distribute(&p, hold), 1e-3);
    }
    let kappa = 1.0 / r;
    let (lf, lr) = (p.cg_to_front, p.cg_to_rear);
    let wb = lf + lr;
    let transfer = p.mass * x.accel * p.cg_height / wb;
    let rear = (p.mass * G * lf / wb + transfer) / 2.0;
    let cr = axle_stiffness(&p, rear, lateral_transfer(&p, x.v * x.v * kappa)[1]);
    let beta = lr * kappa - p.mass * lf * x.v * x.v * kappa / (wb * cr);
    assert!(beta < 0.0, "nose in at 20 m/s: {beta}");
    assert!(
        (x.slip.beta - beta).abs() < 1e-4 * beta.abs(),
        "{} vs {beta}",
        x.slip.beta
    );
    assert!(x.slip.rate.abs() < 1e-6, "{}", x.slip.rate);
    // Load sensitivity: the transfer lowers the rear axle's stiffness.
    assert!(cr < axle_stiffness(&p, rear, 0.0));
}

/// The simulator's spring setting from a roll gradient and the estimators'
/// one compliance formula (`leanest_core::observer::roll_gradient`) are the
/// same steady roll, `G = Ms g h / (Kr - Ms g h)` and `k = Ms h / Kr =
/// G / (g (1 + G))`: each way round they agree to rounding (a few ulp of
/// a handful of operations: 1e-12 relative is far above it and far below
/// any physical difference). The simulator keeps its own arithmetic, so
/// its drawn cars stay bit-identical.
#[test]
fn the_simulators_roll_gradient_is_the_cores_compliance() {
    use leanest_core::observer::roll_gradient::{
        compliance_from_gradient, gradient_from_compliance,
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let cars = [
        CarParams::bmw_320i(),
        CarParams::ford_escort(),
        CarParams::vw_vanagon(),
    ];
    for base in cars {
        // The preset's own springs, read both ways.
        let k = base.model().roll_compliance();
        assert!(
            close(gradient_from_compliance(k), base.roll_gradient_deg()),
            "{}: {} vs {}",
            base.name,
            gradient_from_compliance(k),
            base.roll_gradient_deg()
        );
        // Springs set from a gradient over the drawn range and beyond.
        for g in [1.0, 2.5, 5.5, 7.3, 10.0, 15.0] {
            let mut p = base.clone();
            p.set_roll_gradient(g, 0.3);
            let k = p.model().roll_compliance();
            assert!(close(k, compliance_from_gradient(g)), "{}: {g}", p.name);
            assert!(close(gradient_from_compliance(k), g), "{}: {g}", p.name);
            assert!(close(p.roll_gradient_deg(), g), "{}: {g}", p.name);
        }
    }
}

/// Steady pitch on a constant grade at constant speed: `Kp theta = Ms h f_x`
/// with `f_x = cos(theta) (a + g sin(sigma)) + sin(theta) g cos(sigma)` (the
/// specific force along the pitched body x), solved by fixed point; and the
/// gradient helpers invert each other.
#[test]
fn steady_pitch_on_a_grade_is_the_static_solution() {
    let mut p = CarParams::bmw_320i();
    p.set_roll_gradient(5.0, 0.3);
    assert!((p.roll_gradient_deg() - 5.0).abs() < 1e-9);
    assert!((p.pitch_gradient_deg() - 2.0).abs() < 1e-9);
    let course = RoadBuilder::new(0.0, 20.0)
        .grade(8.0, 0.0)
        .straight(3000.0)
        .build();
    let sigma = 0.08f64.atan();
    let mut x = CarState::rolling(&p, 20.0);
    let drag = 0.5 * p.air_density * p.drag_area * 400.0;
    let need = drag + p.mass * G * (sigma.sin() + p.rolling_resistance * sigma.cos());
    for _ in 0..20_000 {
        step(
            &p,
            &course.road,
            &mut x,
            distribute(&p, p.wheel_radius * need),
            1e-3,
        );
    }
    let ms_h = p.sprung_mass * p.sprung_cg_height;
    let mut theta = 0.0f64;
    for _ in 0..100 {
        let fx = theta.cos() * (x.accel + G * sigma.sin()) + theta.sin() * G * sigma.cos();
        theta = ms_h * fx / p.pitch_stiffness;
    }
    assert!(theta > 0.0, "nose up on the climb");
    assert!((x.theta - theta).abs() < 1e-6, "{} vs {theta}", x.theta);
}

/// The observers' single-track side slip
/// ([`leanest_core::observer::LateralVelocity::steady`], `v beta = r (lr -
/// v^2 / (kr g))`) against the simulator's own truth (`sideslip_ref`) in a
/// steady level curve, read from a simulated ride's columns, with the car's
/// own rear cornering coefficient `kr` at its static load.
///
/// What the observers' model leaves out, and so the tolerance: the
/// simulator's rear axle has its lateral load transfer `dF`, which lowers
/// its stiffness to `kr' = (C(F + dF) + C(F - dF)) / (2 F)` (module docs of
/// `leanest_sim::car::lateral`). So the two differ by exactly
/// `truth - model = r v^2 / g (1 / kr - 1 / kr')`; the rest is `gyro_z_ref` being the yaw
/// rate in the rolled and pitched body's axes, `r cos(roll) cos(pitch)`
/// (roll under 2 deg here: relative 1e-3), and the 1 kHz integration's
/// `O(dt)`. So: with `kr'` the two agree to 1 %, with `kr` they differ by
/// the transfer's share to within that 1 %.
#[test]
fn the_observers_steady_side_slip_matches_the_simulators_truth() {
    use leanest_core::observer::{CarModel, LateralVelocity};
    use leanest_sim::car::lateral::{axle_stiffness, lateral_transfer};
    let p = CarParams::bmw_320i();
    let r = 150.0f64;
    let v = 20.0;
    let course = RoadBuilder::new(0.0, v)
        .straight(100.0)
        .turn(r, 300.0, 30.0)
        .straight(100.0)
        .build();
    let mut cfg = CarConfig::new(p.clone());
    cfg.sensors = CarSensorConfig::ideal();
    let ride = simulate_course(&course, &cfg, 1, 100.0, &mut |_| {}).expect("ride");
    let col = |n: &str| ride.column(n).unwrap_or_else(|| panic!("{n}"));
    let (s, beta, speed, gz, kappa) = (
        col("distance_ref"),
        col("sideslip_ref"),
        col("speed_ref"),
        col("gyro_z_ref"),
        col("curvature_ref"),
    );
    let kr = p.rear_cornering_coefficient();
    let exact = CarModel {
        rear_cornering: kr,
        ..p.model()
    };
    let lr = p.cg_to_rear;
    let fz = p.static_wheel_load(1);
    // Steady: a third of the way into the arc to two thirds (the
    // oscillator at ~10 rad/s, zeta ~ 0.3, has settled seconds before).
    let arc = r * 300f64.to_radians();
    let (a, b) = (100.0 + 30.0 + arc / 3.0, 100.0 + 30.0 + 2.0 * arc / 3.0);
    let mut n = 0;
    for i in 0..s.len() {
        if !(s[i] > a && s[i] < b) {
            continue;
        }
        n += 1;
        let (vi, ri) = (speed[i], gz[i]);
        let truth = vi * beta[i];
        let model = LateralVelocity::new(&exact).steady(vi, ri);
        let dfz = lateral_transfer(&p, vi * vi * kappa[i])[1];
        let kr_t = axle_stiffness(&p, fz, dfz) / (2.0 * fz);
        assert!(kr_t < kr);
        let with_transfer = ri * (lr - vi * vi / (kr_t * G));
        let share = ri * vi * vi / G * (1.0 / kr - 1.0 / kr_t);
        assert!(
            (truth - with_transfer).abs() < 0.01 * truth.abs(),
            "s {:.0}: truth {truth:.5} m/s, single track with the transfer {with_transfer:.5}",
            s[i]
        );
        assert!(
            ((truth - model) - share).abs() < 0.01 * truth.abs(),
            "s {:.0}: truth {truth:.5}, observers' model {model:.5}, transfer's share {share:.5}",
            s[i]
        );
    }
    assert!(n > 100, "{n} steady samples");
}
