//! The bank observers' roll gradient, learnt from a drive with speed
//! changes inside a long constant-radius curve
//! (`leanest_core::observer::roll_gradient`).

use leanest_core::observer::{CarColumns, CarMethod, CarObserver, Tuning};
use leanest_sim::car::{simulate_course, CarConfig, CarParams};
use leanest_sim::road::RoadBuilder;

/// A BMW 320i whose springs give 3.5 deg/g (its preset's, which the
/// observer is given, 7.3) accelerates from 12 to 22 m/s inside a 120 m
/// radius curve banked 3 deg and brakes back before leaving it. At
/// constant curvature the bank is constant, so the body's roll changes by
/// `-G d(a_lat) / g`: 0.29 g from 12 to 22 m/s, so 1.0 deg of roll at 3.5
/// deg/g against 2.1 at the model's 7.3, what the fit separates. Its
/// posterior sigma comes from the information `sum x^2 dt / q`
/// (`x = -a_lat'/g` about 0.04 while the speed changes, `q` = 1e-6; the
/// gate's 2.4 s hold after the entry transition cuts into the
/// acceleration, and the braking falls on the exit transition, where the
/// gate is shut): under 1.2 deg/g (0.97 measured), so the prior (sigma 2
/// deg/g) pulls `(sigma / 2)^2`, a quarter, of the way back (4.4 deg/g
/// expected). The learnt gradient must be within 3 sigma of the drawn
/// one, and the bank error with it smaller than with the model's.
#[test]
fn the_roll_gradient_is_learnt_from_speed_changes_in_a_curve() {
    let preset = CarParams::bmw_320i();
    let mut p = preset.clone();
    p.set_roll_gradient(3.5, 0.3);
    let truth = p.roll_gradient_deg();
    let prior = preset.roll_gradient_deg();
    assert!((truth - 3.5).abs() < 1e-9 && prior > 7.0);
    let course = RoadBuilder::new(0.0, 12.0)
        .straight(150.0)
        .speed(22.0)
        .turn_banked(120.0, 600.0, 30.0, 3.0)
        .speed(12.0)
        .straight(200.0)
        .build();
    let cfg = CarConfig::new(p.clone());
    let ride = simulate_course(&course, &cfg, 7, 100.0, &mut |_| {}).expect("ride");
    let cols = CarColumns::from_fn(&|n| ride.column(n)).expect("columns");
    let t = ride.column("t").expect("t");
    let bank_ref = ride.column("bank_ref").expect("bank_ref");
    let run = |tuning: Tuning| {
        let mut obs = CarObserver::new(preset.model(), CarMethod::Levant, tuning);
        let mut sq = 0.0;
        let mut n = 0;
        for k in 0..t.len() {
            let dt = if k == 0 { 0.0 } else { t[k] - t[k - 1] };
            let e = obs.update(&cols.sample(k), dt);
            if t[k] > 10.0 {
                sq += (e.bank - bank_ref[k]).powi(2);
                n += 1;
            }
        }
        let g = *obs.roll_gradient();
        ((sq / n as f64).sqrt().to_degrees(), g)
    };
    // From the model's own gradient, so the fit has the whole way to go.
    let from_model = Tuning {
        roll_gradient_prior: f64::NAN,
        roll_gradient_noise: leanest_core::observer::roll_gradient::FIT_NOISE,
        ..Tuning::default()
    };
    let (fit_rmse, g) = run(from_model);
    let (fixed_rmse, fixed) = run(Tuning {
        roll_gradient_noise: 0.0,
        ..from_model
    });
    assert!((fixed.gradient_deg() - prior).abs() < 1e-9);
    let (est, sigma) = (g.gradient_deg(), g.sigma_deg());
    assert!((g.prior_deg() - prior).abs() < 1e-9);
    assert!(sigma < 1.2, "posterior sigma {sigma:.3} deg/g");
    assert!(
        (est - truth).abs() < 3.0 * sigma,
        "learnt {est:.2} deg/g, drawn {truth:.2}, model {prior:.2}, sigma {sigma:.2}"
    );
    assert!(
        fit_rmse < fixed_rmse,
        "bank RMSE {fit_rmse:.3} deg learnt, {fixed_rmse:.3} with the model's"
    );
    eprintln!(
        "learnt {est:.2} +- {sigma:.2} deg/g (drawn {truth:.2}, model {prior:.2}); bank RMSE {fit_rmse:.3} against {fixed_rmse:.3} deg"
    );
}
