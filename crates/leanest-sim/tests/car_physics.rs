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
