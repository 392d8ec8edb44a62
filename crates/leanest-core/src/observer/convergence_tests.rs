//! Convergence tests: finite-time reaching and settling from a wrong
//! state, and what the super-twisting observer's exactness buys at equal
//! chattering.

use super::tests::{bmw, car_signal};
use super::*;
use crate::G;

/// A car on a slope that ramps at `rate` rad/s from 0 after `t0`, at
/// constant speed: wheel speed and torque, and the slope.
fn ramp_signal(m: &CarModel, rate: f64, t0: f64, t: f64) -> ([f64; 4], f64, f64) {
    let v = 20.0;
    let sigma = rate * (t - t0).max(0.0);
    let fx = m.drag(v) + m.mass * G * (sigma.sin() + m.rolling_resistance * sigma.cos());
    ([v / m.wheel_radius; 4], m.wheel_radius * fx, sigma)
}

#[test]
fn at_equal_chattering_super_twisting_tracks_a_grade_change_the_first_order_lags() {
    // Both observers get the same bound L on |d'| (slope rate 0.05 rad/s)
    // and so the same discontinuous gain (k2 = 1.1 L = L2): the same total
    // variation L per second on noisy data. On a grade ramping at that
    // rate the first-order observer's x2 is a low-pass of d with time
    // constant tau = L1/L2 = 0.3 s: a lag of tau * sigma' = 0.015 rad in
    // slope; super-twisting is exact up to the O(L dt) discretisation band.
    let m = bmw();
    let rate = 0.05;
    let l = m.wheel_grade_rate(rate);
    let tun = Tuning::default();
    let smo_gains = tun.smo(l);
    let mut smo = SlopeCascade::new(m, smo_gains);
    let mut st = SlopeCascade::new(m, SuperTwisting::from_bound(l));
    assert!((smo_gains.gains().1 - SuperTwisting::from_bound(l).gains().1).abs() < 1e-12);
    let dt = 0.01;
    let (mut lag_smo, mut lag_st) = (0.0f64, 0.0f64);
    for k in 0..1000 {
        let t = k as f64 * dt;
        let (w, tq, sigma) = ramp_signal(&m, rate, 2.0, t);
        let a = smo.update(w, tq, dt);
        let b = st.update(w, tq, dt);
        if t > 6.0 {
            lag_smo = lag_smo.max((a.slope - sigma).abs());
            lag_st = lag_st.max((b.slope - sigma).abs());
        }
    }
    let tau = tun.smo_tau;
    // First order: the steady lag tau*sigma' (cos and Crr terms: within 2 %).
    assert!((lag_smo - tau * rate).abs() < 0.1 * tau * rate, "{lag_smo}");
    // Super-twisting: below a tenth of that.
    assert!(lag_st < 0.1 * tau * rate, "{lag_st}");
}

#[test]
fn cascades_converge_in_finite_time_from_a_wrong_slope_and_speed() {
    // Start 5 deg too steep and 2 m/s too fast on a 3 deg slope.
    // Reaching phase: e = omega_hat - omega > 0 and Delta = x2 - d < 0
    // (too steep = too much grade deceleration); while e > 0, Delta' =
    // -c2 < 0, so e' = Delta - c1 <= Delta0 - c1 <= Delta0: the surface
    // e = 0 is reached before |e0| / (|Delta0| + L1) (first order) or
    // |e0| / |Delta0| (super-twisting).
    let m = bmw();
    let tun = Tuning::default();
    let l = m.wheel_grade_rate(tun.slope_rate);
    let sigma = 3f64.to_radians();
    let wrong = sigma + 5f64.to_radians();
    let re = m.wheel_radius;
    let e0 = 2.0 / re;
    let delta0 = (m.wheel_grade(wrong) - m.wheel_grade(sigma)).abs();
    let smo_g = tun.smo(l);
    let bound_smo = e0 / (delta0 + smo_g.gains().0);
    let bound_st = e0 / delta0;
    let dt = 0.001;
    let run = |mut c: SlopeCascade<FirstOrderSmo>, mut d: SlopeCascade<SuperTwisting>| {
        let (mut reach, mut settle) = ([f64::NAN; 2], [0.0f64; 2]);
        for k in 1..=30_000 {
            let t = k as f64 * dt;
            let (w, tq, _) = car_signal(&m, sigma, t);
            let v = w[0] * re;
            let a = c.update(w, tq, dt);
            let b = d.update(w, tq, dt);
            for (i, e) in [a, b].iter().enumerate() {
                if reach[i].is_nan() && e.speed - v <= 0.0 {
                    reach[i] = t;
                }
                // Band: the discretisation zig-zag of the constant-slope test.
                if (e.slope - sigma).abs() > 0.0013 {
                    settle[i] = t;
                }
            }
        }
        (reach, settle)
    };
    let v0 = car_signal(&m, sigma, 0.0).0[0] * re;
    let (reach, settle) = run(
        SlopeCascade::new(m, smo_g).with_state(wrong, v0 + 2.0),
        SlopeCascade::new(m, SuperTwisting::from_bound(l)).with_state(wrong, v0 + 2.0),
    );
    assert!(
        reach[0] <= bound_smo,
        "smo reached at {} > {bound_smo}",
        reach[0]
    );
    assert!(
        reach[1] <= bound_st,
        "st reached at {} > {bound_st}",
        reach[1]
    );
    // Both end inside the band and stay there well before the 30 s end.
    assert!(settle[0] < 25.0 && settle[1] < 25.0, "{settle:?}");
}

#[test]
fn super_twisting_converges_in_finite_time_from_a_wrong_state() {
    // y = sin(t): |y''| <= 1; gains for L = 2.
    let dt = 1e-3;
    let mut st = SuperTwisting::from_bound(2.0).with_state(0.5, 3.0);
    let mut smo = FirstOrderSmo::new(1.0, 2.0).with_state(0.5, 3.0);
    let mut settled = 0.0;
    let mut smo_err_at_3 = 0.0;
    let mut final_err = 0.0;
    for k in 1..=6000 {
        let t = k as f64 * dt;
        let a = st.update(t.sin(), dt);
        let b = smo.update(t.sin(), dt);
        let err = (a.rate - t.cos()).abs();
        // Discretisation floor of super-twisting: O(L dt) ~ 2e-3.
        if err > 0.01 {
            settled = t;
        }
        final_err = err;
        if (t - 3.0).abs() < dt / 2.0 {
            smo_err_at_3 = (b.rate - t.cos()).abs();
        }
    }
    let t_in = settled;
    assert!(final_err < 0.01, "{final_err}");
    assert!(t_in < 4.0, "super-twisting took {t_in} s");
    // The first-order observer's rate only decays exponentially (tau = L1/L2
    // = 0.5 s) and lags by tau |y''|: still off by ~ 0.5 * 0.14 at t = 3 s.
    assert!(smo_err_at_3 > 0.02, "{smo_err_at_3}");
}

#[test]
fn first_order_smo_reaches_the_surface_in_finite_time() {
    // e reaches 0 within |e0| / (L1 - max|x2 - y'|).
    let dt = 1e-3;
    let mut smo = FirstOrderSmo::new(4.0, 2.0).with_state(1.0, 0.0);
    let mut reached = f64::NAN;
    for k in 1..=3000 {
        let t = k as f64 * dt;
        let d = smo.update(t.sin(), dt);
        if (d.value - t.sin()).abs() < 4.0 * dt && reached.is_nan() {
            reached = t;
        }
    }
    // |x2 - y'| <= 1 + 2 t early on: bound 1 / (4 - 2) = 0.5 s (+ margin).
    assert!(reached <= 0.6, "{reached}");
}
