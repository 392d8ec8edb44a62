//! Populations (issue 20): the car families.

mod populations_common;

use leanest_sim::population::{Split, TEST_SEEDS};
use populations_common::{bits, col, unevenness_slope_bound};

// ---------------------------------------------------------------- cars

#[test]
fn car_families_draw_deterministically_within_their_ranges_and_drive() {
    use leanest_sim::car::CAR_SCENARIOS;
    use leanest_sim::population::{
        car_family, CAR_FAMILIES, CAR_PAYLOAD, CAR_PRESETS, CAR_TORQUE_BIAS,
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
