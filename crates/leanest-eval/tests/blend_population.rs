//! The blend against its own speed input on a population draw (issue 20,
//! part 3): on a mountain pass the machine's lean differs from the balance
//! by the tyre and the rider's body lean, which the blend learns (its lean
//! gain) and the speed method cannot.

use leanest_eval::bench::imu::run_on_ride;
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuMethod};
use leanest_sim::population::{family, Split};

mod common;
use common::rmse_after_warmup;

#[test]
fn blend_beats_its_speed_input_on_a_mountain_draw() {
    // Tune seed 1002 of motorcycle-mountain: a tactical IMU, so the error
    // left is the model's, not the sensor's. Its speed input (ideal
    // warping) is 2.62 deg RMSE, mostly a lean scale: one gain `kappa` in
    // `phi = phi_s + kappa*sin(phi_s)` takes its quasi-steady error from
    // 2.3 to 1.1 deg. The blend scored 1.66 deg (ratio 0.63) before it
    // learnt that gain and 0.68 (0.26) with it (`cargo run --release -p
    // leanest-eval --example blend_population -- --families
    // motorcycle-mountain --seeds 12 --per-draw`). Half the speed
    // method's RMSE fails the old filter and leaves the new one 2x room.
    let seed = 1002;
    assert_eq!(Split::of(seed), Some(Split::Tune));
    let r = family("motorcycle-mountain")
        .unwrap()
        .draw(seed)
        .simulate(100.0, &mut |_| {})
        .unwrap();
    let run = |method: ImuMethod| {
        let opts = EstimatorOptions {
            method,
            ..EstimatorOptions::default()
        };
        rmse_after_warmup(&r, &run_on_ride(&r, opts).unwrap())
    };
    let (blend, speed) = (run(ImuMethod::Blend), run(ImuMethod::Speed));
    assert!(
        blend < 0.5 * speed,
        "blend {:.2} deg vs speed {:.2} deg",
        blend.to_degrees(),
        speed.to_degrees()
    );
}
